/* URDF import: every refusal names the file, the line and the element, with
 * the status the header documents, and leaves the output untouched. The
 * expected line is computed from the test text (the line of a marker
 * substring), not typed in. Each refusal case is a small URDF built from the
 * valid robot GOOD below, so a case fails for its one defect only. */
#include "models/urdf/ig_urdf.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* IG_CHECK_EQ_INT evaluates its arguments twice: calls with side effects
 * (allocation, commands, file writes) go through this, which evaluates once. */
#define CHECK_CALL_EQ(call, want)                                                                              \
    do {                                                                                                       \
        const long long got_ = (long long)(call);                                                              \
        (void)ig_test_check_int(got_ == (long long)(want), got_, (long long)(want), "==", __FILE__, __LINE__, \
                                #call, #want);                                                                 \
    } while (0)

#define INERTIAL                                                                                          \
    "<inertial><origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/><mass value=\"1\"/>"                                \
    "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>"
#define LINK(n) "  <link name=\"" n "\">" INERTIAL "</link>\n"
#define BARE_LINK(n) "  <link name=\"" n "\"/>\n"
#define LIMIT "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>"
#define JOINT(n, type, p, c)                                                                               \
    "  <joint name=\"" n "\" type=\"" type "\"><parent link=\"" p "\"/><child link=\"" c "\"/>"           \
    "<origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/>" LIMIT "</joint>\n"
#define REV(n, p, c) JOINT(n, "revolute", p, c)
#define FIXED(n, p, c) "  <joint name=\"" n "\" type=\"fixed\"><parent link=\"" p "\"/><child link=\"" c "\"/></joint>\n"
#define HEAD "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n"
#define TAIL "</robot>\n"

/* a valid 2-joint arm: every case below changes one thing of it */
static const char GOOD[] = HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") REV("j2", "l1", "l2") LINK("l2") TAIL;

static ig_urdf_options g_opt;

static void reset_options(void)
{
    memset(&g_opt, 0, sizeof g_opt);
    g_opt.name = "t";
}

/* 1-based line of the n-th (1-based) occurrence of marker in text; 0 if absent. */
static unsigned line_of(const char *text, const char *marker, int nth)
{
    const char *at = text;
    for (int k = 0; k < nth; k++) {
        at = strstr(at, marker);
        if (at == NULL) {
            return 0u;
        }
        if (k + 1 < nth) {
            at++;
        }
    }
    unsigned line = 1u;
    for (const char *q = text; q < at; q++) {
        line += (*q == '\n');
    }
    return line;
}

/* Runs the parser on text[0..len-1] and checks the refusal. marker == NULL:
 * the expected line is 0. */
static void expect_len(const char *text, size_t len, ig_status want, const char *element, const char *marker, int nth,
                       const char *msg_part)
{
    static ig_urdf_robot out, before;
    ig_urdf_error err;
    memset(&out, 0xA5, sizeof out);
    memcpy(&before, &out, sizeof out);
    ig_status st = ig_urdf_parse_mem(text, len, "case.urdf", &g_opt, &out, &err);
    bool ok = IG_CHECK_EQ_INT(st, want);
    ok = IG_CHECK_STR(err.file, "case.urdf") && ok;
    ok = IG_CHECK_STR(err.element, element) && ok;
    const unsigned want_line = (marker != NULL) ? line_of(text, marker, nth) : 0u;
    if (marker != NULL) {
        ok = IG_CHECK(want_line > 0u) && ok; /* the marker is in the text */
    }
    ok = IG_CHECK_EQ_U(err.line, want_line) && ok;
    ok = IG_CHECK_MSG(strstr(err.message, msg_part) != NULL, msg_part) && ok;
    ok = IG_CHECK(memcmp(&out, &before, sizeof out) == 0) && ok; /* never half-written */
    char line[1024];
    ig_urdf_error_format(&err, line, sizeof line);
    ok = IG_CHECK(strchr(line, '\n') == NULL) && ok;
    char prefix[128];
    if (element[0] != '\0') {
        snprintf(prefix, sizeof prefix, "case.urdf:%u: <%s>: ", want_line, element);
    } else {
        snprintf(prefix, sizeof prefix, "case.urdf:%u: ", want_line);
    }
    ok = IG_CHECK(strncmp(line, prefix, strlen(prefix)) == 0) && ok;
    if (!ok) {
        fprintf(stderr, "    case text:\n%.*s\n    got: %s (status %d)\n", (int)len, text, line, (int)st);
    }
}

static void expect(const char *text, ig_status want, const char *element, const char *marker, const char *msg_part)
{
    expect_len(text, strlen(text), want, element, marker, 1, msg_part);
}

static void test_good_robot_loads(void)
{
    static ig_urdf_robot r;
    ig_urdf_error err;
    reset_options();
    CHECK_CALL_EQ(ig_urdf_parse_mem(GOOD, strlen(GOOD), "good.urdf", &g_opt, &r, &err), IG_OK);
    IG_CHECK_EQ_U(r.desc.n_joints, 2u);
    IG_CHECK_STR(r.tip_link, "l2");
}

static void test_xacro(void)
{
    reset_options();
    expect("<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n" BARE_LINK("base") TAIL, IG_E_FORMAT,
           "robot", "xmlns:xacro", "xacro");
    /* the xacro namespace under another prefix */
    expect("<robot name=\"r\"\n  xmlns:x=\"http://www.ros.org/wiki/xacro\">\n" BARE_LINK("base") TAIL, IG_E_FORMAT,
           "robot", "<robot", "xacro");
    expect(HEAD BARE_LINK("base") "  <xacro:macro name=\"m\" params=\"x\">\n  </xacro:macro>\n" TAIL, IG_E_FORMAT,
           "xacro:macro", "<xacro:macro", "xacro");
    expect(HEAD BARE_LINK("base") "  <xacro:include filename=\"arm.xacro\"/>\n" TAIL, IG_E_FORMAT, "xacro:include",
           "<xacro:include", "xacro");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\">\n    <origin xyz=\"${a} 0 0\"/>\n  </joint>\n" TAIL,
           IG_E_FORMAT, "origin", "${a}", "xacro");
    expect(HEAD BARE_LINK("base") "  <link name=\"l\">\n    <visual><geometry><mesh filename=\"$(find pkg)/m.dae\"/>"
                                  "</geometry></visual>\n  </link>\n" TAIL,
           IG_E_FORMAT, "mesh", "$(find", "xacro");
}

static void test_loops_and_roots(void)
{
    reset_options();
    /* a link with two parents */
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") LINK("l2") REV("j2", "l2", "l1") TAIL,
           IG_E_FORMAT, "joint", "name=\"j2\"", "loop");
    /* a cycle beside the rooted tree: l2 -> l3 -> l2 */
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") LINK("l2") LINK("l3") REV("j2", "l3", "l2")
               REV("j3", "l2", "l3") TAIL,
           IG_E_FORMAT, "joint", "name=\"j2\"", "loop");
    /* a joint from a link to itself */
    expect(HEAD BARE_LINK("base") REV("j1", "base", "base") TAIL, IG_E_FORMAT, "joint", "name=\"j1\"", "itself");
    /* every link a child: no root */
    expect(HEAD LINK("l1") LINK("l2") REV("j1", "l1", "l2") REV("j2", "l2", "l1") TAIL, IG_E_FORMAT, "robot",
           "<robot", "no root");
    expect(HEAD LINK("l1") LINK("l2") REV("j1", "l1", "l2") FIXED("j2", "l2", "l1") TAIL, IG_E_FORMAT, "robot",
           "<robot", "no root");
    /* two roots */
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") BARE_LINK("stray") TAIL, IG_E_FORMAT, "link",
           "name=\"stray\"", "second root");
}

static void test_branches(void)
{
    reset_options();
    /* default tip: two moving subtrees at l1 */
    static const char fork[] =
        HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") REV("j2", "l1", "l2") LINK("l2") REV("j3", "l1", "l3")
            LINK("l3") TAIL;
    expect(fork, IG_E_UNSUPPORTED, "joint", "name=\"j3\"", "branch");
    /* --tip l2: j3 is a moving side branch */
    g_opt.tip_link = "l2";
    expect(fork, IG_E_UNSUPPORTED, "joint", "name=\"j3\"", "a branch on the path");
    /* --tip l1: j2 moves beyond the tip (a gripper finger, say) */
    g_opt.tip_link = "l1";
    expect(GOOD, IG_E_UNSUPPORTED, "joint", "name=\"j2\"", "beyond the tip");
    /* a moving joint off the base (a wheel) */
    g_opt.tip_link = NULL;
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") JOINT("wheel", "continuous", "base", "w")
               LINK("w") TAIL,
           IG_E_UNSUPPORTED, "joint", "name=\"wheel\"", "branch");
    /* a fixed side branch is fine (merged): positive control */
    static ig_urdf_robot r;
    ig_urdf_error err;
    static const char side[] =
        HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") FIXED("cam", "l1", "c") LINK("c") REV("j2", "l1", "l2")
            LINK("l2") TAIL;
    CHECK_CALL_EQ(ig_urdf_parse_mem(side, strlen(side), "side.urdf", &g_opt, &r, &err), IG_OK);
    IG_CHECK_EQ_U(r.n_merged_links, 1u);
}

static void test_missing_inertial(void)
{
    reset_options();
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") REV("j2", "l1", "l2") BARE_LINK("l2") TAIL,
           IG_E_FORMAT, "link", "<link name=\"l2\"", "no <inertial>");
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") "  <link name=\"l1\">\n    <inertial>\n      "
                                                          "<mass value=\"1\"/>\n    </inertial>\n  </link>\n" TAIL,
           IG_E_FORMAT, "inertial", "<inertial>", "missing <inertia>");
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1")
               "  <link name=\"l1\">\n    <inertial>\n      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
               "izz=\"1\"/>\n    </inertial>\n  </link>\n" TAIL,
           IG_E_FORMAT, "inertial", "<inertial>", "missing <mass>");
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1")
               "  <link name=\"l1\">\n    <inertial>\n      <mass value=\"1\"/>\n      <inertia ixx=\"1\" iyy=\"1\" "
               "izz=\"1\"/>\n    </inertial>\n  </link>\n" TAIL,
           IG_E_FORMAT, "inertia", "<inertia ", "missing attribute 'ixy'");
}

static void test_joint_types(void)
{
    reset_options();
    expect(HEAD BARE_LINK("base") JOINT("j1", "hinge", "base", "l1") LINK("l1") TAIL, IG_E_FORMAT, "joint",
           "name=\"j1\"", "unknown type 'hinge'");
    expect(HEAD BARE_LINK("base") JOINT("j1", "floating", "base", "l1") LINK("l1") TAIL, IG_E_UNSUPPORTED, "joint",
           "name=\"j1\"", "not supported");
    expect(HEAD BARE_LINK("base") JOINT("j1", "planar", "base", "l1") LINK("l1") TAIL, IG_E_UNSUPPORTED, "joint",
           "name=\"j1\"", "not supported");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\"/>\n" TAIL, IG_E_FORMAT, "joint", "name=\"j1\"",
           "missing attribute 'type'");
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1")
               "  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/>" LIMIT
               "\n    <mimic joint=\"j1\" multiplier=\"1\"/>\n  </joint>\n" LINK("l2") TAIL,
           IG_E_UNSUPPORTED, "mimic", "<mimic", "mimic");
}

static void test_malformed_numbers(void)
{
    static const char *const bad[] = {"0.1.2 0 0", "1e 0 0", "nan 0 0", "inf 0 0", "0x10 0 0", "1,2,3",
                                      "1 2",       "1 2 3 4", "1e999 0 0", "",     " ",        "+ 0 0",
                                      ".e1 0 0",   "1 2 3a",  "- 1 2",     "1e+ 0 0", "0.5f 0 0", "1 2 3,"};
    reset_options();
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        char text[2048];
        snprintf(text, sizeof text,
                 HEAD BARE_LINK("base") REV("j1", "base", "l1") "  <link name=\"l1\">\n    <inertial>\n      "
                                                                "<origin xyz=\"%s\"/>\n"
                                                                "      <mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" "
                                                                "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>\n"
                                                                "    </inertial>\n  </link>\n" TAIL,
                 bad[k]);
        char marker[64];
        snprintf(marker, sizeof marker, "<origin xyz=\"%s\"", bad[k]);
        expect(text, IG_E_FORMAT, "origin", marker, "finite plain decimal");
    }
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1")
               "  <link name=\"l1\"><inertial>\n<mass value=\"one\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
               "iyz=\"0\" izz=\"1\"/></inertial></link>\n" TAIL,
           IG_E_FORMAT, "mass", "<mass", "finite plain decimal");
    expect(HEAD BARE_LINK("base")
               "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
               "    <limit lower=\"-1\" upper=\"1\" velocity=\"fast\" effort=\"1\"/></joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "limit", "<limit", "finite plain decimal");
    /* plain decimals in every spelling are accepted: positive control */
    static ig_urdf_robot r;
    ig_urdf_error err;
    static const char ok[] = HEAD BARE_LINK("base")
        "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>"
        "<origin xyz=\" +0.5\t-.25\n1E-1 \" rpy=\"0. 0 0\"/><axis xyz=\"0 0 1\"/>" LIMIT "</joint>\n" LINK("l1") TAIL;
    CHECK_CALL_EQ(ig_urdf_parse_mem(ok, strlen(ok), "ok.urdf", &g_opt, &r, &err), IG_OK);
    IG_CHECK_EQ_DBL(r.desc.joints[0].origin_xyz_m[0], 0.5);
    IG_CHECK_EQ_DBL(r.desc.joints[0].origin_xyz_m[1], -0.25);
    IG_CHECK_EQ_DBL(r.desc.joints[0].origin_xyz_m[2], 1e-1);
}

static void test_too_many_joints(void)
{
    reset_options();
    char text[8192];
    size_t n = (size_t)snprintf(text, sizeof text, HEAD BARE_LINK("l0"));
    for (int k = 1; k <= IG_MAX_JOINTS + 1; k++) {
        n += (size_t)snprintf(text + n, sizeof text - n,
                              "  <joint name=\"j%d\" type=\"revolute\"><parent link=\"l%d\"/><child link=\"l%d\"/>"
                              "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>" LIMIT "</joint>\n" LINK("l%d"),
                              k, k - 1, k, k);
    }
    snprintf(text + n, sizeof text - n, TAIL);
    char marker[32];
    snprintf(marker, sizeof marker, "name=\"j%d\"", IG_MAX_JOINTS + 1);
    expect(text, IG_E_UNSUPPORTED, "joint", marker, "at most 7");
}

static void test_structure_errors(void)
{
    reset_options();
    expect(HEAD BARE_LINK("base") "  <linkk name=\"x\"/>\n" TAIL, IG_E_FORMAT, "linkk", "<linkk", "unknown element");
    expect(HEAD "  <link name=\"base\">\n    <sensor/>\n  </link>\n" TAIL, IG_E_FORMAT, "sensor", "<sensor",
           "unknown element");
    expect(HEAD BARE_LINK("base")
               "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
               "    <origin xzy=\"0 0 1\"/>" LIMIT "</joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "origin", "<origin xzy", "unknown attribute 'xzy'");
    expect_len(HEAD BARE_LINK("base")
               "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>"
               "<origin xyz=\"0 0 1\"/>\n    <origin xyz=\"0 0 1\"/>" LIMIT "</joint>\n" LINK("l1") TAIL,
               strlen(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child "
                                             "link=\"l1\"/><origin xyz=\"0 0 1\"/>\n    <origin xyz=\"0 0 1\"/>" LIMIT
                                             "</joint>\n" LINK("l1") TAIL),
               IG_E_FORMAT, "origin", "<origin", 2, "more than one <origin>");
    /* limits */
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child "
                                  "link=\"l1\"/></joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "joint", "name=\"j1\"", "needs a <limit>");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/><child "
                                  "link=\"l1\"/></joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "joint", "name=\"j1\"", "needs a <limit>");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
                                  "<limit lower=\"1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "limit", "<limit", "below upper");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"prismatic\"><parent link=\"base\"/><child link=\"l1\"/>\n"
                                  "<limit lower=\"0\" upper=\"1\" velocity=\"0\" effort=\"1\"/></joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "limit", "<limit", "must be > 0");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
                                  "<limit lower=\"-1\" upper=\"1\" velocity=\"1\"/></joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "limit", "<limit", "missing attribute 'effort'");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
                                  "<limit upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "limit", "<limit", "missing attribute 'lower'");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>\n"
                                  "<axis xyz=\"0 0 0\"/>" LIMIT "</joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "axis", "<axis", "zero axis");
    /* inertials */
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1")
               "  <link name=\"l1\"><inertial>\n<mass value=\"-1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
               "iyz=\"0\" izz=\"1\"/></inertial></link>\n" TAIL,
           IG_E_FORMAT, "mass", "<mass", "negative");
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1")
               "  <link name=\"l1\"><inertial><mass value=\"1\"/>\n<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
               "iyz=\"0\" izz=\"3\"/></inertial></link>\n" TAIL,
           IG_E_FORMAT, "inertia", "<inertia ixx", "not physical");
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1")
               "  <link name=\"l1\"><inertial><mass value=\"1\"/>\n<inertia ixx=\"1\" ixy=\"2\" ixz=\"0\" iyy=\"1\" "
               "iyz=\"0\" izz=\"1\"/></inertial></link>\n" TAIL,
           IG_E_FORMAT, "inertia", "<inertia ixx", "not physical");
    /* names */
    static const char dup[] = HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") LINK("l1") TAIL;
    expect_len(dup, strlen(dup), IG_E_FORMAT, "link", "<link name=\"l1\"", 2, "duplicate link name");
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") REV("j1", "l1", "l2") LINK("l2") TAIL,
           IG_E_FORMAT, "joint", "name=\"j1\" type=\"revolute\"><parent link=\"l1\"", "duplicate joint name");
    expect(HEAD BARE_LINK("base")
               "  <joint name=\"j1\" type=\"revolute\">\n    <parent link=\"bse\"/><child link=\"l1\"/>" LIMIT
               "</joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "parent", "<parent", "unknown parent link 'bse'");
    expect(HEAD BARE_LINK("base")
               "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/>\n    <child link=\"l9\"/>" LIMIT
               "</joint>\n" LINK("l1") TAIL,
           IG_E_FORMAT, "child", "<child", "unknown child link 'l9'");
    expect(HEAD BARE_LINK("base") "  <joint name=\"j1\" type=\"revolute\"><child link=\"l1\"/>" LIMIT "</joint>\n"
               LINK("l1") TAIL,
           IG_E_FORMAT, "joint", "name=\"j1\"", "missing <parent>");
    expect(HEAD BARE_LINK("l234567890123456789012345678901234567890123456789012345678901234") TAIL, IG_E_RANGE,
           "link", "<link", "longer than 63");
    expect(HEAD BARE_LINK("base") FIXED("j1", "base", "l1") LINK("l1") TAIL, IG_E_FORMAT, "link", "<link name=\"l1\"",
           "no moving joint");
    expect("<?xml version=\"1.0\"?>\n<robot>\n" BARE_LINK("base") TAIL, IG_E_FORMAT, "robot", "<robot",
           "missing attribute 'name'");
    expect("<?xml version=\"1.0\"?>\n<model name=\"x\"/>\n", IG_E_FORMAT, "model", "<model", "must be <robot>");
    expect(HEAD TAIL, IG_E_FORMAT, "robot", "<robot", "no <link>");
    /* a chain whose last link has no mass and no inertia: M is singular */
    expect(HEAD BARE_LINK("base") REV("j1", "base", "l1") LINK("l1") REV("j2", "l1", "l2")
               "  <link name=\"l2\"><inertial><mass value=\"0\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" "
               "iyz=\"0\" izz=\"0\"/></inertial></link>\n" TAIL,
           IG_E_CONFIG, "robot", "<robot", "not positive definite");
}

static void test_xml_errors(void)
{
    reset_options();
    expect(HEAD "  <link name=\"base\">\n  </joint>\n" TAIL, IG_E_FORMAT, "joint", "</joint>", "does not match");
    expect("<?xml version=\"1.0\"?>\n<!DOCTYPE robot [ <!ENTITY a \"b\"> ]>\n<robot name=\"r\"/>\n", IG_E_FORMAT, "",
           "<!DOCTYPE", "DOCTYPE");
    expect(HEAD "  <!-- never closed\n" BARE_LINK("base") TAIL, IG_E_FORMAT, "robot", "<!--", "unterminated comment");
    expect(HEAD "  <link name=\"a&foo;\"/>\n" TAIL, IG_E_FORMAT, "link", "&foo;", "entity");
    expect(HEAD "  <link name=\"a&#0;\"/>\n" TAIL, IG_E_FORMAT, "link", "&#0;", "character reference");
    expect(HEAD "  <link name=\"a&#200;\"/>\n" TAIL, IG_E_FORMAT, "link", "&#200;", "character reference");
    expect(HEAD "  <link name=\"a<b\"/>\n" TAIL, IG_E_FORMAT, "link", "a<b", "'<' inside");
    expect(HEAD "  <link name=\"base\" name=\"x\"/>\n" TAIL, IG_E_FORMAT, "link", "name=\"x\"", "duplicate attribute");
    expect(HEAD "  <link name=\"base\n", IG_E_FORMAT, "link", "\"base", "unterminated attribute value");
    expect(HEAD "  <link name=base/>\n" TAIL, IG_E_FORMAT, "link", "name=base", "quoted");
    expect(HEAD BARE_LINK("base") TAIL "trailing text\n", IG_E_FORMAT, "", "trailing", "text outside");
    expect(HEAD BARE_LINK("base") TAIL "<robot name=\"again\"/>\n", IG_E_FORMAT, "robot", "name=\"again\"",
           "second root");
    expect(HEAD BARE_LINK("base"), IG_E_FORMAT, "robot", "<robot", "still open");
    expect("", IG_E_FORMAT, "", NULL, "no root element");
    expect("  \n<!-- only a comment -->\n", IG_E_FORMAT, "", NULL, "no root element");
    static const char nul[] = HEAD "  <link name=\"base\"/> \0 \n" TAIL;
    expect_len(nul, sizeof nul - 1u, IG_E_FORMAT, "robot", "<link", 1, "NUL");
    /* depth: 65 nested elements inside <gazebo> (ignored, but still bounded) */
    char deep[4096];
    size_t n = (size_t)snprintf(deep, sizeof deep, HEAD BARE_LINK("base") "  <gazebo>\n");
    for (unsigned k = 0; k < IG_URDF_MAX_DEPTH; k++) {
        n += (size_t)snprintf(deep + n, sizeof deep - n, "<g>");
    }
    snprintf(deep + n, sizeof deep - n, "\n" TAIL);
    expect(deep, IG_E_RANGE, "g", "<g>", "nested deeper");
}

static void test_bounds(void)
{
    reset_options();
    /* more elements than IG_URDF_MAX_ELEMENTS */
    const size_t count = (size_t)IG_URDF_MAX_ELEMENTS + 1u;
    const size_t cap = (count * 4u) + 256u;
    char *big = malloc(cap);
    IG_CHECK(big != NULL);
    if (big == NULL) {
        return;
    }
    size_t n = (size_t)snprintf(big, cap, HEAD "<gazebo>\n");
    for (size_t k = 0; k < count; k++) {
        memcpy(big + n, "<a/>", 4u);
        n += 4u;
    }
    n += (size_t)snprintf(big + n, cap - n, "</gazebo>\n" TAIL);
    expect_len(big, n, IG_E_RANGE, "a", "<a/>", 1, "more than 20000 elements");
    free(big);
    /* more bytes than IG_URDF_MAX_BYTES: refused before any parsing */
    const size_t huge = (size_t)IG_URDF_MAX_BYTES + 1u;
    char *h = malloc(huge + 1u);
    IG_CHECK(h != NULL);
    if (h == NULL) {
        return;
    }
    memset(h, ' ', huge);
    h[huge] = '\0';
    expect_len(h, huge, IG_E_RANGE, "", NULL, 1, "larger");
    free(h);
}

static void test_option_errors(void)
{
    reset_options();
    g_opt.tip_link = "nowhere";
    expect(GOOD, IG_E_ARG, "robot", "<robot", "--tip");
    reset_options();
    g_opt.n_points = 1u;
    CHECK_CALL_EQ(ig_urdf_parse_point_option("p:nolink:0,0,0:0.1", &g_opt.points[0]), IG_OK);
    expect(GOOD, IG_E_ARG, "robot", "<robot", "no link named 'nolink'");
    CHECK_CALL_EQ(ig_urdf_parse_point_option("p:base:0,0,0:0.1", &g_opt.points[0]), IG_OK);
    expect(GOOD, IG_E_ARG, "link", "<link name=\"base\"", "does not move");
    g_opt.n_points = 2u;
    CHECK_CALL_EQ(ig_urdf_parse_point_option("p:l1:0,0,0:0.1", &g_opt.points[0]), IG_OK);
    CHECK_CALL_EQ(ig_urdf_parse_point_option("p:l2:0,0,0:0.1", &g_opt.points[1]), IG_OK);
    expect(GOOD, IG_E_ARG, "robot", "<robot", "given twice");
    reset_options();
    g_opt.name = "Not-An-Identifier";
    expect(GOOD, IG_E_ARG, "", NULL, "--name");
    g_opt.name = "9lives";
    expect(GOOD, IG_E_ARG, "", NULL, "--name");
    g_opt.name = NULL;
    expect(GOOD, IG_E_ARG, "", NULL, "--name");
    reset_options();
    g_opt.n_points = IG_MAX_POINTS + 1u;
    expect(GOOD, IG_E_ARG, "", NULL, "--point");
}

static void test_point_option_parser(void)
{
    ig_urdf_point_option p;
    CHECK_CALL_EQ(ig_urdf_parse_point_option("tip:ns:link:0.1,-0.2,3e-2:0.05", &p), IG_OK);
    IG_CHECK_STR(p.name, "tip");
    IG_CHECK_STR(p.link, "ns:link"); /* a colon inside the link name */
    IG_CHECK_EQ_DBL(p.offset_m[0], 0.1);
    IG_CHECK_EQ_DBL(p.offset_m[1], -0.2);
    IG_CHECK_EQ_DBL(p.offset_m[2], 3e-2);
    IG_CHECK_EQ_DBL(p.radius_m, 0.05);
    static const char *const bad_format[] = {"tip",          "tip:link",          "tip:link:0,0,0",  ":link:0,0,0:1",
                                             "tip::0,0,0:1", "tip:link:0,0:1",    "tip:link:0,0,0,0:1",
                                             "t p:l:0,0,0:1", "tip:link:0,0,0:",  "tip:link:a,0,0:1",
                                             "tip:link:0,0,0:1x", "tip:link:nan,0,0:1"};
    for (size_t k = 0; k < sizeof bad_format / sizeof bad_format[0]; k++) {
        IG_CHECK_MSG(ig_urdf_parse_point_option(bad_format[k], &p) == IG_E_FORMAT, bad_format[k]);
    }
    static const char *const bad_range[] = {"tip:link:0,0,0:0", "tip:link:0,0,0:-1", "tip:link:11,0,0:1",
                                            "tip:link:0,0,0:11"};
    for (size_t k = 0; k < sizeof bad_range / sizeof bad_range[0]; k++) {
        IG_CHECK_MSG(ig_urdf_parse_point_option(bad_range[k], &p) == IG_E_RANGE, bad_range[k]);
    }
    CHECK_CALL_EQ(ig_urdf_parse_point_option(NULL, &p), IG_E_ARG);
}

static void test_null_arguments(void)
{
    static ig_urdf_robot r;
    ig_urdf_error err;
    reset_options();
    CHECK_CALL_EQ(ig_urdf_parse_mem(GOOD, strlen(GOOD), "x", &g_opt, &r, NULL), IG_E_ARG);
    CHECK_CALL_EQ(ig_urdf_parse_mem(NULL, 5u, "x", &g_opt, &r, &err), IG_E_ARG);
    CHECK_CALL_EQ(ig_urdf_parse_mem(GOOD, strlen(GOOD), NULL, &g_opt, &r, &err), IG_E_ARG);
    CHECK_CALL_EQ(ig_urdf_parse_mem(GOOD, strlen(GOOD), "x", NULL, &r, &err), IG_E_ARG);
    CHECK_CALL_EQ(ig_urdf_parse_mem(GOOD, strlen(GOOD), "x", &g_opt, NULL, &err), IG_E_ARG);
    CHECK_CALL_EQ(ig_urdf_load_file("tests/data/urdf/no_such_file.urdf", &g_opt, &r, &err), IG_E_IO);
    IG_CHECK_STR(err.file, "tests/data/urdf/no_such_file.urdf");
    IG_CHECK_EQ_U(err.line, 0u);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_good_robot_loads);
    IG_RUN(test_xacro);
    IG_RUN(test_loops_and_roots);
    IG_RUN(test_branches);
    IG_RUN(test_missing_inertial);
    IG_RUN(test_joint_types);
    IG_RUN(test_malformed_numbers);
    IG_RUN(test_too_many_joints);
    IG_RUN(test_structure_errors);
    IG_RUN(test_xml_errors);
    IG_RUN(test_bounds);
    IG_RUN(test_option_errors);
    IG_RUN(test_point_option_parser);
    IG_RUN(test_null_arguments);
    return ig_test_finish();
}

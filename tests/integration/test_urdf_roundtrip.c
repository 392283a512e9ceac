/* URDF import round trip: the Panda written by hand as a URDF
 * (tests/data/urdf/panda.urdf, from the same facts as the shipped
 * description) loads into a description whose mass matrix, point positions,
 * point Jacobians and reflected masses equal the shipped "panda" ones at
 * random configurations to 1e-9; the same with the Franka hand added by
 * fixed joints (merged with the parallel-axis theorem and a rotation)
 * against the shipped "panda_hand". The generated C compiles under the
 * project's flags (hosted and freestanding) and, compiled and run, equals
 * the loader's result bit for bit. `ig-sim urdf2c` writes atomically and
 * never leaves a partial file. Runs from the repository root. */
#include "models/rbd/ig_rbd.h"
#include "models/urdf/ig_urdf.h"
#include "models/urdf/ig_urdf_write.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"
#include "tests/integration/test_urdf_dump.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* IG_CHECK_EQ_INT evaluates its arguments twice: calls with side effects
 * (allocation, commands, file writes) go through this, which evaluates once. */
#define CHECK_CALL_EQ(call, want)                                                                              \
    do {                                                                                                       \
        const long long got_ = (long long)(call);                                                              \
        (void)ig_test_check_int(got_ == (long long)(want), got_, (long long)(want), "==", __FILE__, __LINE__, \
                                #call, #want);                                                                 \
    } while (0)

#define PANDA_URDF "tests/data/urdf/panda.urdf"
#define N_CONFIGS 2000
#define TOL 1.0e-9

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 1u << 16;
    char *buf = malloc(cap + 1u);
    size_t n = 0u;
    while (buf != NULL) {
        size_t got = fread(buf + n, 1u, cap - n, f);
        n += got;
        if (n < cap) {
            break;
        }
        cap *= 2u;
        char *nb = realloc(buf, cap + 1u);
        if (nb == NULL) {
            free(buf);
            buf = NULL;
        } else {
            buf = nb;
        }
    }
    fclose(f);
    if (buf != NULL) {
        buf[n] = '\0';
        *len = n;
    }
    return buf;
}

/* panda.urdf with the Franka hand (robots.md: 0.73 kg, COM (-0.01, 0, 0.03),
 * I = diag(0.001, 0.0025, 0.0017) in the hand frame, which is panda_link8
 * turned by yaw -pi/4; the TCP 0.1034 m along z) appended by fixed joints. */
static char *panda_hand_text(size_t *len)
{
    size_t n = 0u;
    char *base = read_all(PANDA_URDF, &n);
    if (base == NULL) {
        return NULL;
    }
    static const char hand[] =
        "  <joint name=\"panda_hand_joint\" type=\"fixed\">\n"
        "    <origin xyz=\"0 0 0\" rpy=\"0 0 -0.78539816339744828\"/>\n"
        "    <parent link=\"panda_link8\"/>\n    <child link=\"panda_hand\"/>\n  </joint>\n"
        "  <link name=\"panda_hand\">\n    <inertial>\n"
        "      <origin xyz=\"-0.01 0 0.03\" rpy=\"0 0 0\"/>\n      <mass value=\"0.73\"/>\n"
        "      <inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.0025\" iyz=\"0\" izz=\"0.0017\"/>\n"
        "    </inertial>\n  </link>\n"
        "  <joint name=\"panda_hand_tcp_joint\" type=\"fixed\">\n"
        "    <origin xyz=\"0 0 0.1034\" rpy=\"0 0 0\"/>\n"
        "    <parent link=\"panda_hand\"/>\n    <child link=\"panda_hand_tcp\"/>\n  </joint>\n"
        "  <link name=\"panda_hand_tcp\"/>\n</robot>\n";
    char *end = strstr(base, "</robot>");
    if (end == NULL) {
        free(base);
        return NULL;
    }
    size_t head = (size_t)(end - base);
    char *out = malloc(head + sizeof hand);
    if (out != NULL) {
        memcpy(out, base, head);
        memcpy(out + head, hand, sizeof hand);
        *len = head + sizeof hand - 1u;
    }
    free(base);
    return out;
}

static ig_status load_text(const char *text, size_t len, const char *label, const char *name, ig_urdf_robot *r)
{
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = name;
    ig_urdf_error err;
    ig_status st = ig_urdf_parse_mem(text, len, label, &opt, r, &err);
    if (st != IG_OK) {
        char line[1024];
        ig_urdf_error_format(&err, line, sizeof line);
        fprintf(stderr, "load failed: %s\n", line);
    }
    return st;
}

static void random_q(ig_test_rng *rng, const ig_robot_desc *d, double q[IG_MAX_JOINTS])
{
    for (unsigned k = 0; k < d->n_joints; k++) {
        q[k] = ig_test_rng_uniform(rng, d->joints[k].pos_min, d->joints[k].pos_max);
    }
}

/* Compares two models over random configurations; the URDF model's point
 * `pu` against the shipped point `ps` for each pair given. Returns the
 * largest mass-matrix difference seen. */
static double compare_models(const ig_robot_desc *shipped, const ig_robot_desc *urdf, const uint8_t *ps,
                             const uint8_t *pu, unsigned n_pairs, uint64_t seed)
{
    static ig_rbd_model_d ms, mu;
    static ig_rbd_state_d ss, su;
    CHECK_CALL_EQ(ig_rbd_model_init_d(&ms, shipped), IG_OK);
    CHECK_CALL_EQ(ig_rbd_model_init_d(&mu, urdf), IG_OK);
    IG_CHECK_EQ_U(urdf->n_joints, shipped->n_joints);
    if (ig_test_case_failures() > 0) {
        return INFINITY;
    }
    ig_test_rng rng;
    ig_test_rng_seed(&rng, seed);
    const unsigned n = shipped->n_joints;
    double max_m = 0.0, max_p = 0.0, max_j = 0.0, max_rel_mass = 0.0;
    unsigned bad_updates = 0;
    for (int c = 0; c < N_CONFIGS; c++) {
        double q[IG_MAX_JOINTS];
        random_q(&rng, shipped, q);
        if ((ig_rbd_update_d(&ms, q, &ss) != IG_OK) || (ig_rbd_update_d(&mu, q, &su) != IG_OK)) {
            bad_updates++;
            continue;
        }
        for (unsigned i = 0; i < n; i++) {
            for (unsigned j = 0; j < n; j++) {
                max_m = fmax(max_m, fabs(ss.mass_matrix[i][j] - su.mass_matrix[i][j]));
            }
        }
        for (unsigned k = 0; k < n_pairs; k++) {
            for (unsigned a = 0; a < 3; a++) {
                max_p = fmax(max_p, fabs(ss.point_pos_m[ps[k]][a] - su.point_pos_m[pu[k]][a]));
                for (unsigned j = 0; j < n; j++) {
                    max_j = fmax(max_j, fabs(ss.point_jv[ps[k]][a][j] - su.point_jv[pu[k]][a][j]));
                }
            }
            double u[3] = {ig_test_rng_uniform(&rng, -1, 1), ig_test_rng_uniform(&rng, -1, 1),
                           ig_test_rng_uniform(&rng, -1, 1)};
            double m1 = ig_rbd_reflected_mass_along_d(&ss, ps[k], u);
            double m2 = ig_rbd_reflected_mass_along_d(&su, pu[k], u);
            max_rel_mass = fmax(max_rel_mass, fabs(m1 - m2) / fmax(m1, m2));
        }
    }
    IG_CHECK_EQ_U(bad_updates, 0u);
    IG_CHECK_LE(max_m, TOL);
    IG_CHECK_LE(max_p, TOL);
    IG_CHECK_LE(max_j, TOL);
    IG_CHECK_LE(max_rel_mass, TOL);
    printf("  %s vs URDF, %d configurations: max |dM| = %.3g kg m^2, max |dpos| = %.3g m, max |dJ| = %.3g m, "
           "max rel d(reflected mass) = %.3g\n",
           shipped->name, N_CONFIGS, max_m, max_p, max_j, max_rel_mass);
    return max_m;
}

static void test_panda_mass_matrix_matches_shipped(void)
{
    static ig_urdf_robot r;
    size_t len = 0u;
    char *text = read_all(PANDA_URDF, &len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, PANDA_URDF, "panda_urdf", &r), IG_OK);
    free(text);
    const ig_robot_desc *ship = ig_robot_find("panda");
    IG_CHECK(ship != NULL);
    if ((ig_test_case_failures() > 0) || (ship == NULL)) {
        return;
    }
    /* the default points follow the shipped arms' rule: same links */
    IG_CHECK_EQ_U(r.desc.n_points, ship->n_points);
    for (unsigned k = 0; (k < r.desc.n_points) && (k < ship->n_points); k++) {
        IG_CHECK_STR(r.desc.points[k].name, ship->points[k].name);
        IG_CHECK_EQ_U(r.desc.points[k].link, ship->points[k].link);
    }
    const uint8_t pts[3] = {0u, 1u, 2u};
    compare_models(ship, &r.desc, pts, pts, 3u, 0x5EED0001u);
}

/* Without fixed joints between moving ones, the importer copies origins,
 * axes, limits and inertials verbatim: every field equals the shipped one. */
static void test_panda_fields_copied_exactly(void)
{
    static ig_urdf_robot r;
    size_t len = 0u;
    char *text = read_all(PANDA_URDF, &len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, PANDA_URDF, "panda_urdf", &r), IG_OK);
    free(text);
    const ig_robot_desc *s = ig_robot_find("panda");
    if ((ig_test_case_failures() > 0) || (s == NULL)) {
        IG_CHECK(s != NULL);
        return;
    }
    for (unsigned j = 0; j < s->n_joints; j++) {
        const ig_joint_desc *a = &s->joints[j];
        const ig_joint_desc *b = &r.desc.joints[j];
        IG_CHECK_STR(b->name, a->name);
        IG_CHECK_EQ_INT(b->type, a->type);
        for (unsigned k = 0; k < 3; k++) {
            IG_CHECK_EQ_DBL(b->origin_xyz_m[k], a->origin_xyz_m[k]);
            IG_CHECK_EQ_DBL(b->origin_rpy_rad[k], a->origin_rpy_rad[k]);
            IG_CHECK_EQ_DBL(b->axis[k], a->axis[k]);
            IG_CHECK_EQ_DBL(b->link.com_m[k], a->link.com_m[k]);
        }
        IG_CHECK_EQ_DBL(b->pos_min, a->pos_min);
        IG_CHECK_EQ_DBL(b->pos_max, a->pos_max);
        IG_CHECK_EQ_DBL(b->vel_max, a->vel_max);
        IG_CHECK_EQ_DBL(b->link.mass_kg, a->link.mass_kg);
        for (unsigned k = 0; k < 6; k++) {
            IG_CHECK_EQ_DBL(b->link.inertia_kgm2[k], a->link.inertia_kgm2[k]);
        }
    }
    for (unsigned k = 0; k < 3; k++) {
        IG_CHECK_EQ_DBL(r.desc.flange_xyz_m[k], s->flange_xyz_m[k]);
    }
    IG_CHECK_STR(r.root_link, "panda_link0");
    IG_CHECK_STR(r.tip_link, "panda_link8");
}

/* robots.md check value: "ready" pose, flange at about (0.307, 0.000, 0.590)
 * m; with the hand, the TCP 0.1034 m further along the flange z, at z about
 * 0.487 m. ("about": the check is to 1 mm.) */
static void test_ready_pose_check_values(void)
{
    static ig_urdf_robot r, rh;
    static ig_rbd_model_d m;
    static ig_rbd_state_d s;
    const double pi = 3.14159265358979323846;
    const double q[7] = {0.0, -pi / 4.0, 0.0, -3.0 * pi / 4.0, 0.0, pi / 2.0, pi / 4.0};
    size_t len = 0u;
    char *text = read_all(PANDA_URDF, &len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, PANDA_URDF, "panda_urdf", &r), IG_OK);
    free(text);
    CHECK_CALL_EQ(ig_rbd_model_init_d(&m, &r.desc), IG_OK);
    CHECK_CALL_EQ(ig_rbd_update_d(&m, q, &s), IG_OK);
    IG_CHECK_NEAR(s.flange_pos_m[0], 0.307, 1e-3);
    IG_CHECK_NEAR(s.flange_pos_m[1], 0.000, 1e-3);
    IG_CHECK_NEAR(s.flange_pos_m[2], 0.590, 1e-3);
    text = panda_hand_text(&len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, "panda_hand.urdf", "panda_hand_urdf", &rh), IG_OK);
    free(text);
    CHECK_CALL_EQ(ig_rbd_model_init_d(&m, &rh.desc), IG_OK);
    CHECK_CALL_EQ(ig_rbd_update_d(&m, q, &s), IG_OK);
    IG_CHECK_NEAR(s.point_pos_m[0][2], 0.487, 1e-3); /* point 0: "flange" = the TCP link */
}

static void test_panda_hand_merge_matches_shipped(void)
{
    static ig_urdf_robot r;
    size_t len = 0u;
    char *text = panda_hand_text(&len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, "panda_hand.urdf", "panda_hand_urdf", &r), IG_OK);
    free(text);
    const ig_robot_desc *ship = ig_robot_find("panda_hand");
    IG_CHECK(ship != NULL);
    if ((ig_test_case_failures() > 0) || (ship == NULL)) {
        return;
    }
    IG_CHECK_STR(r.tip_link, "panda_hand_tcp");
    IG_CHECK_EQ_U(r.n_merged_links, 1u);    /* the hand (link8 and the TCP are massless) */
    IG_CHECK_EQ_U(r.n_fixed_on_path, 3u);   /* link8, hand, tcp joints -> flange */
    IG_CHECK_NEAR(r.desc.joints[6].link.mass_kg, 0.735522 + 0.73, 1e-15);
    /* URDF point 0 ("flange", the TCP frame) against shipped "tcp"; wrist, elbow alike */
    const uint8_t ps[3] = {0u, 1u, 2u};
    const uint8_t pu[3] = {0u, 1u, 2u};
    IG_CHECK_STR(ship->points[0].name, "tcp");
    compare_models(ship, &r.desc, ps, pu, 3u, 0x5EED0002u);
}

/* ---- the generated C ------------------------------------------------------ */

static int run_cmd(const char *cmd, char *out, size_t cap)
{
    return ig_test_proc_run(cmd, IG_TEST_PROC_MERGE, out, cap);
}

static char *dump_to_string(const ig_robot_desc *d)
{
    char *buf = NULL;
    size_t len = 0u;
    FILE *f = open_memstream(&buf, &len);
    if (f == NULL) {
        return NULL;
    }
    test_urdf_dump(f, d);
    fclose(f);
    return buf;
}

/* Writes r's C, compiles it with a tiny program that dumps it, and checks the
 * dump equals the in-memory description's. Also compiles it freestanding. */
static void check_generated_c(const ig_urdf_robot *r)
{
    char dir[] = "/tmp/ig_urdf_gen_XXXXXX";
    IG_CHECK(mkdtemp(dir) != NULL);
    char cwd[1024];
    IG_CHECK(getcwd(cwd, sizeof cwd) != NULL);
    char gen[256], mainc[256], prog[256], msg[512], cmd[8192];
    snprintf(gen, sizeof gen, "%s/gen.c", dir);
    snprintf(mainc, sizeof mainc, "%s/main.c", dir);
    snprintf(prog, sizeof prog, "%s/prog", dir);
    CHECK_CALL_EQ(ig_urdf_write_c_file(r, gen, msg, sizeof msg), IG_OK);
    FILE *f = fopen(mainc, "w");
    IG_CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    fprintf(f,
            "#include \"models/rbd/ig_robot.h\"\n#include \"tests/integration/test_urdf_dump.h\"\n"
            "extern const ig_robot_desc ig_robot_desc_%s;\n"
            "int main(void)\n{\n    test_urdf_dump(stdout, &ig_robot_desc_%s);\n    return 0;\n}\n",
            r->name, r->name);
    fclose(f);
    static const char flags[] =
        "-std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror";
    static char out[1 << 16];
    snprintf(cmd, sizeof cmd, "cc %s -I'%s' -o '%s' '%s' '%s'", flags, cwd, prog, gen, mainc);
    int rc = run_cmd(cmd, out, sizeof out);
    IG_CHECK_EQ_INT(rc, 0);
    if (rc != 0) {
        fprintf(stderr, "%s\n%s\n", cmd, out);
    }
    snprintf(cmd, sizeof cmd, "cc %s -ffreestanding -nostdlib -O2 -I'%s' -c -o '%s/gen_fs.o' '%s'", flags, cwd, dir,
             gen);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 0);
    snprintf(cmd, sizeof cmd, "'%s'", prog);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 0);
    char *mine = dump_to_string(&r->desc);
    IG_CHECK(mine != NULL);
    if (mine != NULL) {
        IG_CHECK_STR(out, mine);
        free(mine);
    }
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 0);
}

static void test_generated_c_compiles_and_equals_loader(void)
{
    static ig_urdf_robot r;
    size_t len = 0u;
    char *text = read_all(PANDA_URDF, &len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, PANDA_URDF, "panda_urdf", &r), IG_OK);
    free(text);
    check_generated_c(&r);
    /* composed flange rpy and a merged, rotated inertial: digits matter */
    text = panda_hand_text(&len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, "panda_hand.urdf", "panda_hand_urdf", &r), IG_OK);
    free(text);
    check_generated_c(&r);
}

/* Names with quotes, backslashes, the trigraph question-mark pair, "*" "/" and a
 * non-ASCII byte must neither break the C string nor end the comment. */
static void test_generated_c_escapes_hostile_names(void)
{
    static ig_urdf_robot r;
    static const char text[] =
        "<robot name=\"we*/ird\">\n"
        "  <link name=\"base*/\"/>\n"
        "  <joint name=\"j&quot;1\\?\?/\" type=\"revolute\">\n"
        "    <parent link=\"base*/\"/><child link=\"l\xc3\xa9\"/><axis xyz=\"0 0 1\"/>\n"
        "    <limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>\n"
        "  </joint>\n"
        "  <link name=\"l\xc3\xa9\"><inertial><origin xyz=\"0.5 0 0\"/><mass value=\"2\"/>"
        "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>\n"
        "</robot>\n";
    CHECK_CALL_EQ(load_text(text, sizeof text - 1u, "we*/ird \"?\?/.urdf", "hostile", &r), IG_OK);
    if (ig_test_case_failures() == 0) {
        IG_CHECK_STR(r.desc.joints[0].name, "j\"1\\?\?/");
        check_generated_c(&r);
    }
}

static void test_generated_c_with_point_options(void)
{
    static ig_urdf_robot r;
    size_t len = 0u;
    char *text = read_all(PANDA_URDF, &len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = "panda_pts";
    opt.n_points = 2u;
    CHECK_CALL_EQ(ig_urdf_parse_point_option("tool:panda_link8:0,0,0.1:0.12", &opt.points[0]), IG_OK);
    CHECK_CALL_EQ(ig_urdf_parse_point_option("forearm:panda_link5:0,0.1,-0.1:0.09", &opt.points[1]), IG_OK);
    ig_urdf_error err;
    CHECK_CALL_EQ(ig_urdf_parse_mem(text, len, PANDA_URDF, &opt, &r, &err), IG_OK);
    free(text);
    IG_CHECK_EQ_U(r.desc.n_points, 2u);
    IG_CHECK_EQ_U(r.desc.points[0].link, IG_LINK_FLANGE);
    IG_CHECK_EQ_U(r.desc.points[1].link, 4u);
    IG_CHECK_NEAR(r.desc.points[1].offset_m[1], 0.1, 0.0);
    IG_CHECK_NEAR(r.desc.points[1].radius_m, 0.09, 0.0);
    check_generated_c(&r);
}

/* The generated file is freestanding C that may join the firmware (e.g.
 * models/rbd/robots/): it passes the MISRA gate with the gate's own flags
 * (scripts/check_gates.sh) and no deviation of its own. */
static void test_generated_c_passes_misra_gate(void)
{
    static ig_urdf_robot r;
    static char out[1 << 16];
    size_t len = 0u;
    char *text = panda_hand_text(&len);
    IG_CHECK(text != NULL);
    if (text == NULL) {
        return;
    }
    CHECK_CALL_EQ(load_text(text, len, "panda_hand.urdf", "panda_hand_urdf", &r), IG_OK);
    free(text);
    char dir[] = "/tmp/ig_urdf_misra_XXXXXX";
    IG_CHECK(mkdtemp(dir) != NULL);
    char gen[256], msg[512], cmd[8192];
    snprintf(gen, sizeof gen, "%s/gen.c", dir);
    CHECK_CALL_EQ(ig_urdf_write_c_file(&r, gen, msg, sizeof msg), IG_OK);
    snprintf(cmd, sizeof cmd,
             "cppcheck --quiet --error-exitcode=1 --addon=misra --std=c99 --language=c --platform=arm32-wchar_t4 -I. "
             "-DIG_REAL_FLOAT=1 --suppressions-list=tools/misra/suppressions.txt '%s'",
             gen);
    const int rc = run_cmd(cmd, out, sizeof out);
    IG_CHECK_EQ_INT(rc, 0);
    IG_CHECK_MSG(strstr(out, "misra") == NULL, out);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 0);
}

/* ---- the command line ---------------------------------------------------- */

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return -1;
    }
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        n += (strcmp(e->d_name, ".") != 0) && (strcmp(e->d_name, "..") != 0);
    }
    closedir(d);
    return n;
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s != '\0'; s++) {
        n += (*s == '\n');
    }
    return n;
}

static void test_cli_writes_atomically(void)
{
    static ig_urdf_robot r;
    static char out[1 << 16];
    char dir[] = "/tmp/ig_urdf_cli_XXXXXX";
    IG_CHECK(mkdtemp(dir) != NULL);
    char cmd[8192], target[256], bad[256];
    snprintf(target, sizeof target, "%s/arm.c", dir);
    snprintf(bad, sizeof bad, "%s/bad.urdf", dir);

    /* success: the file holds exactly the writer's text for the loader's result */
    snprintf(cmd, sizeof cmd, "build/ig-sim urdf2c %s --name panda_cli --out '%s'", PANDA_URDF, target);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 0);
    IG_CHECK(strstr(out, "wrote") != NULL);
    size_t flen = 0u;
    char *written = read_all(target, &flen);
    IG_CHECK(written != NULL);
    size_t ulen = 0u;
    char *urdf = read_all(PANDA_URDF, &ulen);
    CHECK_CALL_EQ(load_text(urdf, ulen, PANDA_URDF, "panda_cli", &r), IG_OK);
    free(urdf);
    char *expect = NULL;
    size_t elen = 0u;
    CHECK_CALL_EQ(ig_urdf_write_c_text(&r, &expect, &elen), IG_OK);
    if ((written != NULL) && (expect != NULL)) {
        IG_CHECK_STR(written, expect);
        IG_CHECK(strstr(written, PANDA_URDF) != NULL); /* the citation names the file */
    }
    /* stdout gets the same text */
    snprintf(cmd, sizeof cmd, "build/ig-sim urdf2c %s --name panda_cli", PANDA_URDF);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 0);
    if (expect != NULL) {
        IG_CHECK_STR(out, expect);
    }
    free(expect);
    IG_CHECK_EQ_INT(count_entries(dir), 1);

    /* a refused URDF leaves the existing file as it was and no temp file */
    FILE *f = fopen(bad, "w");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        fputs("<robot name=\"x\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n</robot>\n", f);
        fclose(f);
    }
    snprintf(cmd, sizeof cmd, "build/ig-sim urdf2c '%s' --name x --out '%s'", bad, target);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 2);
    IG_CHECK_EQ_INT(count_lines(out), 1);
    IG_CHECK(strstr(out, "bad.urdf:1: <robot>: xacro") != NULL);
    size_t flen2 = 0u;
    char *after = read_all(target, &flen2);
    IG_CHECK((after != NULL) && (written != NULL) && (strcmp(after, written) == 0));
    free(after);
    free(written);
    IG_CHECK_EQ_INT(count_entries(dir), 2);
    /* an unwritable destination: exit 2, nothing left behind */
    snprintf(cmd, sizeof cmd, "build/ig-sim urdf2c %s --name x --out /nonexistent_dir/arm.c", PANDA_URDF);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 2);
    IG_CHECK(strstr(out, "--out") != NULL);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 0);
}

static void expect_cli_error(const char *args, const char *must_name)
{
    static char out[8192];
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "build/ig-sim urdf2c %s", args);
    CHECK_CALL_EQ(run_cmd(cmd, out, sizeof out), 2);
    IG_CHECK_EQ_INT(count_lines(out), 1);
    IG_CHECK_MSG(strstr(out, must_name) != NULL, args);
}

static void test_cli_argument_errors(void)
{
    expect_cli_error("", "URDF");
    expect_cli_error(PANDA_URDF, "--name");
    expect_cli_error(PANDA_URDF " --name", "--name");
    expect_cli_error(PANDA_URDF " --name Panda-1", "--name");
    expect_cli_error(PANDA_URDF " --name p --bogus", "--bogus");
    expect_cli_error(PANDA_URDF " --name p --tip", "--tip");
    expect_cli_error(PANDA_URDF " --name p --tip nowhere", "--tip");
    expect_cli_error(PANDA_URDF " --name p --out", "--out");
    expect_cli_error(PANDA_URDF " --name p --point flange", "--point");
    expect_cli_error(PANDA_URDF " --name p --point a:panda_link8:0,0:0.1", "--point");
    expect_cli_error(PANDA_URDF " --name p --point a:panda_link8:0,0,0:0", "--point");
    expect_cli_error(PANDA_URDF " --name p --point a:panda_link8:0,0,0:nan", "--point");
    expect_cli_error(PANDA_URDF " --name p --point a:nolink:0,0,0:0.1", "nolink");
    expect_cli_error(PANDA_URDF " --name p --point a:panda_link0:0,0,0:0.1", "does not move");
    expect_cli_error(PANDA_URDF " --name p --point a:panda_link8:0,0,0:0.1 --point b:panda_link8:0,0,0:0.1 "
                                "--point c:panda_link8:0,0,0:0.1 --point d:panda_link8:0,0,0:0.1 "
                                "--point e:panda_link8:0,0,0:0.1",
                     "--point");
    expect_cli_error("tests/data/urdf/does_not_exist.urdf --name p", "does_not_exist.urdf:0: cannot open");
    expect_cli_error(PANDA_URDF " " PANDA_URDF " --name p", "second URDF");
    static char out[4096];
    CHECK_CALL_EQ(run_cmd("build/ig-sim urdf2c --help", out, sizeof out), 0);
    IG_CHECK(strstr(out, "--point") != NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_panda_mass_matrix_matches_shipped);
    IG_RUN(test_panda_fields_copied_exactly);
    IG_RUN(test_ready_pose_check_values);
    IG_RUN(test_panda_hand_merge_matches_shipped);
    IG_RUN(test_generated_c_compiles_and_equals_loader);
    IG_RUN(test_generated_c_escapes_hostile_names);
    IG_RUN(test_generated_c_with_point_options);
    IG_RUN(test_generated_c_passes_misra_gate);
    IG_RUN(test_cli_writes_atomically);
    IG_RUN(test_cli_argument_errors);
    return ig_test_finish();
}

/* `ig-sim urdf2c` derives the surface (models/rbd/ig_surface.h) from the
 * URDF's <collision> shapes (rules in models/urdf/ig_urdf.h):
 * - a cylinder with a rotated origin, a sphere and a box (the box on a link
 *   merged by a rotated fixed joint) each become a capsule that contains
 *   the shape: checked by dense sampling of the shape's volume and surface
 *   against the capsule, with the shape placed by this test's own rpy
 *   rotation (URDF: Rz(yaw) Ry(pitch) Rx(roll)), not the importer's;
 *   the capsule is also tight (some sampled point lies within 1e-6 m of its
 *   outer surface);
 * - a <mesh> gives the link the skeleton default and a note naming it
 *   (also on ig-sim's stderr); a link without <collision> the default;
 * - more than IG_MAX_CAPSULES capsules, negative or non-number sizes and
 *   malformed <geometry> are refused with the element's line;
 * - the generated C compiles (hosted and freestanding) and, compiled and
 *   run, gives the in-memory capsules bit for bit.
 * Runs from the repository root. */
#include "models/urdf/ig_urdf.h"
#include "models/urdf/ig_urdf_write.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CHECK_CALL_EQ(call, want)                                                                              \
    do {                                                                                                       \
        const long long got_ = (long long)(call);                                                              \
        (void)ig_test_check_int(got_ == (long long)(want), got_, (long long)(want), "==", __FILE__, __LINE__, \
                                #call, #want);                                                                 \
    } while (0)

#define SHAPES_URDF "tests/data/urdf/collision_shapes.urdf"
#define MESH_URDF "tests/data/urdf/collision_mesh.urdf"
#define PANDA_URDF "tests/data/urdf/panda.urdf"

static ig_urdf_error g_err;

static ig_status load(const char *path, const char *name, ig_urdf_robot *r)
{
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = name;
    const ig_status st = ig_urdf_load_file(path, &opt, r, &g_err);
    if (st != IG_OK) {
        char line[1024];
        ig_urdf_error_format(&g_err, line, sizeof line);
        fprintf(stderr, "load failed: %s\n", line);
    }
    return st;
}

static ig_status load_text(const char *text, ig_urdf_robot *r)
{
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = "t";
    return ig_urdf_parse_mem(text, strlen(text), "t.urdf", &opt, r, &g_err);
}

/* ---- the test's own geometry -------------------------------------------- */

typedef struct {
    double r[3][3];
    double p[3];
} frame;

/* URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll), written out */
static frame frame_of(double x, double y, double z, double roll, double pitch, double yaw)
{
    const double cr = cos(roll), sr = sin(roll), cp = cos(pitch), sp = sin(pitch), cy = cos(yaw), sy = sin(yaw);
    frame f = {{{cy * cp, (cy * sp * sr) - (sy * cr), (cy * sp * cr) + (sy * sr)},
                {sy * cp, (sy * sp * sr) + (cy * cr), (sy * sp * cr) - (cy * sr)},
                {-sp, cp * sr, cp * cr}},
               {x, y, z}};
    return f;
}

static frame compose(const frame *a, const frame *b)
{
    frame f;
    for (int i = 0; i < 3; i++) {
        f.p[i] = a->p[i];
        for (int j = 0; j < 3; j++) {
            f.r[i][j] = 0.0;
            for (int k = 0; k < 3; k++) {
                f.r[i][j] += a->r[i][k] * b->r[k][j];
            }
            f.p[i] += a->r[i][j] * b->p[j];
        }
    }
    return f;
}

static double dist_to_segment(const double q[3], const double a[3], const double b[3])
{
    double ab[3], aq[3], ab2 = 0.0, t = 0.0;
    for (int i = 0; i < 3; i++) {
        ab[i] = b[i] - a[i];
        aq[i] = q[i] - a[i];
        ab2 += ab[i] * ab[i];
        t += ab[i] * aq[i];
    }
    t = (ab2 > 0.0) ? t / ab2 : 0.0;
    t = (t < 0.0) ? 0.0 : ((t > 1.0) ? 1.0 : t);
    double d2 = 0.0;
    for (int i = 0; i < 3; i++) {
        const double e = aq[i] - (t * ab[i]);
        d2 += e * e;
    }
    return sqrt(d2);
}

/* Tracks the largest distance of sampled shape points to the capsule's axis. */
typedef struct {
    const ig_capsule_desc *c;
    const frame *f;
    double worst;
    long n;
} sampler;

static void sample(sampler *s, double x, double y, double z)
{
    const double loc[3] = {x, y, z};
    double q[3];
    for (int i = 0; i < 3; i++) {
        q[i] = s->f->p[i] + (s->f->r[i][0] * loc[0]) + (s->f->r[i][1] * loc[1]) + (s->f->r[i][2] * loc[2]);
    }
    const double d = dist_to_segment(q, s->c->a_m, s->c->b_m);
    s->worst = (d > s->worst) ? d : s->worst;
    s->n++;
}

static void check_sampler(const sampler *s, long min_points)
{
    IG_CHECK(s->n >= min_points);
    IG_CHECK_LE(s->worst, s->c->radius_m);       /* contains every sampled point */
    IG_CHECK_GE(s->worst, s->c->radius_m - 1.0e-6); /* and is tight */
}

static const ig_capsule_desc *find_capsule(const ig_urdf_robot *r, const char *name)
{
    for (uint8_t k = 0u; k < r->n_capsules; k++) {
        if (strcmp(r->capsules[k].name, name) == 0) {
            return &r->capsules[k];
        }
    }
    IG_CHECK_MSG(false, name);
    return NULL;
}

/* ---- shapes ---------------------------------------------------------------- */

static void test_cylinder_rotated_origin(void)
{
    static ig_urdf_robot r;
    CHECK_CALL_EQ(load(SHAPES_URDF, "shapes", &r), IG_OK);
    IG_CHECK_EQ_U(r.n_capsules, 3u);
    const ig_capsule_desc *c = find_capsule(&r, "l1:0");
    if (c == NULL) {
        return;
    }
    IG_CHECK_EQ_U(c->link, 0u);
    IG_CHECK_STR(r.capsule_shapes[0], "cylinder");
    /* <origin xyz="0.01 0.02 0.15" rpy="0.3 -0.4 1.1">, radius 0.05, length 0.3 */
    const frame f = frame_of(0.01, 0.02, 0.15, 0.3, -0.4, 1.1);
    /* the segment ends are the end-cap centres */
    for (int i = 0; i < 3; i++) {
        IG_CHECK_NEAR(c->a_m[i], f.p[i] - (0.15 * f.r[i][2]), 1.0e-12);
        IG_CHECK_NEAR(c->b_m[i], f.p[i] + (0.15 * f.r[i][2]), 1.0e-12);
    }
    sampler s = {c, &f, 0.0, 0};
    for (int iz = 0; iz <= 30; iz++) {
        const double z = -0.15 + (0.3 * iz / 30.0);
        for (int ir = 0; ir <= 10; ir++) {
            for (int ip = 0; ip < 72; ip++) {
                const double rho = 0.05 * ir / 10.0, phi = 2.0 * M_PI * ip / 72.0;
                sample(&s, rho * cos(phi), rho * sin(phi), z);
            }
        }
    }
    check_sampler(&s, 20000);
}

static void test_sphere(void)
{
    static ig_urdf_robot r;
    CHECK_CALL_EQ(load(SHAPES_URDF, "shapes", &r), IG_OK);
    const ig_capsule_desc *c = find_capsule(&r, "l2:0");
    if (c == NULL) {
        return;
    }
    IG_CHECK_EQ_U(c->link, 1u);
    for (int i = 0; i < 3; i++) {
        IG_CHECK_EQ_DBL(c->a_m[i], c->b_m[i]); /* zero length */
    }
    const frame f = frame_of(0.0, 0.03, 0.1, 0.0, 0.0, 0.0);
    sampler s = {c, &f, 0.0, 0};
    for (int ir = 0; ir <= 10; ir++) {
        for (int it = 0; it <= 36; it++) {
            for (int ip = 0; ip < 72; ip++) {
                const double rho = 0.07 * ir / 10.0, th = M_PI * it / 36.0, ph = 2.0 * M_PI * ip / 72.0;
                sample(&s, rho * sin(th) * cos(ph), rho * sin(th) * sin(ph), rho * cos(th));
            }
        }
    }
    check_sampler(&s, 20000);
}

/* The box sits on link 'tool', merged into l2 by a fixed joint with its own
 * rotation: the capsule is in l2's frame. */
static void test_box_on_merged_link(void)
{
    static ig_urdf_robot r;
    CHECK_CALL_EQ(load(SHAPES_URDF, "shapes", &r), IG_OK);
    const ig_capsule_desc *c = find_capsule(&r, "tool:0");
    if (c == NULL) {
        return;
    }
    IG_CHECK_EQ_U(c->link, 1u);
    IG_CHECK_STR(r.capsule_links[2], "tool");
    const frame fj = frame_of(0.0, 0.0, 0.2, 0.5, 0.0, 0.2);  /* tool_joint */
    const frame fo = frame_of(0.02, 0.0, 0.05, 0.2, 0.7, -0.3); /* the box's <origin> */
    const frame f = compose(&fj, &fo);
    sampler s = {c, &f, 0.0, 0};
    const int n = 30;
    for (int i = 0; i <= n; i++) {
        for (int j = 0; j <= n; j++) {
            for (int k = 0; k <= n; k++) {
                sample(&s, 0.1 * ((double)i / n - 0.5), 0.04 * ((double)j / n - 0.5), 0.2 * ((double)k / n - 0.5));
            }
        }
    }
    check_sampler(&s, 29000);
    /* along the longest side (z, 0.2 m): the segment is that long */
    double len2 = 0.0;
    for (int i = 0; i < 3; i++) {
        len2 += (c->b_m[i] - c->a_m[i]) * (c->b_m[i] - c->a_m[i]);
    }
    IG_CHECK_NEAR(sqrt(len2), 0.2, 1.0e-12);
}

/* ---- defaults and notes ---------------------------------------------------- */

static void test_mesh_gets_default_and_note(void)
{
    static ig_urdf_robot r;
    CHECK_CALL_EQ(load(MESH_URDF, "meshy", &r), IG_OK);
    IG_CHECK_EQ_U(r.n_mesh_links, 1u);
    IG_CHECK_STR(r.mesh_links[0], "l1");
    IG_CHECK_EQ_U(r.n_capsules, 3u); /* l1: its sphere + the default; l2: the default */
    const ig_capsule_desc *d1 = find_capsule(&r, "j1");
    const ig_capsule_desc *d2 = find_capsule(&r, "j2");
    if ((d1 == NULL) || (d2 == NULL)) {
        return;
    }
    IG_CHECK_EQ_U(d1->link, 0u);
    IG_CHECK_EQ_DBL(d1->b_m[2], r.desc.joints[1].origin_xyz_m[2]);
    IG_CHECK_EQ_DBL(d1->radius_m, IG_SURFACE_DEFAULT_RADIUS_M);
    IG_CHECK_EQ_U(d2->link, 1u);
    IG_CHECK_EQ_DBL(d2->b_m[2], r.desc.flange_xyz_m[2]);
    /* the command line names the link and the line on stderr, and succeeds */
    static char out[1 << 16], err[8192];
    const int rc = ig_test_proc_run_split("build/ig-sim urdf2c " MESH_URDF " --name meshy", out, sizeof out, err,
                                          sizeof err);
    IG_CHECK_EQ_INT(rc, 0);
    IG_CHECK(strstr(err, "note: " MESH_URDF ":13: link 'l1' has a <mesh> collision") != NULL);
    IG_CHECK(strstr(err, "needs the mesh file") != NULL);
    IG_CHECK(strstr(out, "ig_surface_desc_meshy") != NULL);
}

/* No <collision> anywhere: one skeleton capsule per moving link. */
static void test_missing_collision_gets_skeleton_default(void)
{
    static ig_urdf_robot r;
    CHECK_CALL_EQ(load(PANDA_URDF, "panda_urdf", &r), IG_OK);
    IG_CHECK_EQ_U(r.n_capsules, r.desc.n_joints);
    IG_CHECK_EQ_U(r.n_mesh_links, 0u);
    for (uint8_t k = 0u; k < r.n_capsules; k++) {
        const ig_capsule_desc *c = &r.capsules[k];
        const double *next = ((k + 1u) < r.desc.n_joints) ? r.desc.joints[k + 1u].origin_xyz_m : r.desc.flange_xyz_m;
        IG_CHECK_EQ_U(c->link, k);
        IG_CHECK_STR(c->name, r.desc.joints[k].name);
        IG_CHECK_EQ_U(r.capsule_lines[k], 0u);
        for (int i = 0; i < 3; i++) {
            IG_CHECK_EQ_DBL(c->a_m[i], 0.0);
            IG_CHECK_EQ_DBL(c->b_m[i], next[i]);
        }
        IG_CHECK_EQ_DBL(c->radius_m, IG_SURFACE_DEFAULT_RADIUS_M);
    }
}

/* ---- refusals -------------------------------------------------------------- */

#define INERT                                                                                  \
    "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" " \
    "izz=\"0.01\"/></inertial>"
#define HEAD                                                                                      \
    "<robot name=\"r\">\n<link name=\"base\"/>\n"                                                 \
    "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/>"             \
    "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/></joint>\n" \
    "<link name=\"l1\">" INERT "\n"
#define TAIL "</link>\n</robot>\n"
#define SPHERE "<collision><geometry><sphere radius=\"0.01\"/></geometry></collision>\n"

/* 1-based line of the first occurrence of marker in text */
static unsigned line_of(const char *text, const char *marker)
{
    const char *m = strstr(text, marker);
    IG_CHECK(m != NULL);
    unsigned line = 1u;
    for (const char *q = text; (m != NULL) && (q < m); q++) {
        line += (*q == '\n') ? 1u : 0u;
    }
    return line;
}

static void expect_refusal(const char *text, ig_status want, const char *marker, const char *element,
                           const char *message_part)
{
    static ig_urdf_robot r;
    memset(&r, 0x5a, sizeof r);
    CHECK_CALL_EQ(load_text(text, &r), want);
    IG_CHECK_EQ_U(g_err.line, line_of(text, marker));
    IG_CHECK_STR(g_err.element, element);
    IG_CHECK_MSG(strstr(g_err.message, message_part) != NULL, g_err.message);
    IG_CHECK_EQ_U(r.n_capsules, 0x5au); /* output untouched */
}

static void test_too_many_capsules(void)
{
    /* IG_MAX_CAPSULES spheres are accepted, one more is refused naming the link */
    static char text[8192];
    size_t n = (size_t)snprintf(text, sizeof text, "%s", HEAD);
    for (int k = 0; k < IG_MAX_CAPSULES; k++) {
        n += (size_t)snprintf(text + n, sizeof text - n, "%s", SPHERE);
    }
    (void)snprintf(text + n, sizeof text - n, "%s", TAIL);
    static ig_urdf_robot r;
    CHECK_CALL_EQ(load_text(text, &r), IG_OK);
    IG_CHECK_EQ_U(r.n_capsules, IG_MAX_CAPSULES);
    (void)snprintf(text + n, sizeof text - n, "<collision><geometry><sphere radius=\"0.02\"/></geometry></collision>\n%s",
                   TAIL);
    expect_refusal(text, IG_E_RANGE, "<collision><geometry><sphere radius=\"0.02\"", "collision", "link 'l1'");
    IG_CHECK(strstr(g_err.message, "at most 12") != NULL);
}

static void test_bad_sizes_and_geometry(void)
{
    expect_refusal(HEAD "<collision><geometry><cylinder radius=\"-0.05\" length=\"0.3\"/></geometry></collision>\n" TAIL,
                   IG_E_FORMAT, "<cylinder", "cylinder", "negative size");
    expect_refusal(HEAD "<collision><geometry><cylinder radius=\"0.05\" length=\"-1e-3\"/></geometry></collision>\n" TAIL,
                   IG_E_FORMAT, "<cylinder", "cylinder", "negative size");
    expect_refusal(HEAD "<collision><geometry><sphere radius=\"nan\"/></geometry></collision>\n" TAIL, IG_E_FORMAT,
                   "<sphere", "sphere", "finite");
    expect_refusal(HEAD "<collision><geometry><box size=\"0.1 -0.2 0.3\"/></geometry></collision>\n" TAIL, IG_E_FORMAT,
                   "<box", "box", "negative size");
    expect_refusal(HEAD "<collision><geometry><box size=\"0.1 0.2\"/></geometry></collision>\n" TAIL, IG_E_FORMAT,
                   "<box", "box", "expected 3");
    expect_refusal(HEAD "<collision><geometry><sphere/></geometry></collision>\n" TAIL, IG_E_FORMAT, "<sphere",
                   "sphere", "missing attribute 'radius'");
    expect_refusal(HEAD "<collision><geometry/></collision>\n" TAIL, IG_E_FORMAT, "<geometry", "geometry",
                   "no shape");
    expect_refusal(HEAD "<collision>\n<geometry><sphere radius=\"1\"/>\n<box size=\"1 1 1\"/></geometry></collision>\n" TAIL,
                   IG_E_FORMAT, "<box", "box", "a second shape");
    expect_refusal(HEAD "<collision>\n<geometry><capsule radius=\"1\" length=\"1\"/></geometry></collision>\n" TAIL,
                   IG_E_FORMAT, "<capsule", "capsule", "unknown element");
    expect_refusal(HEAD "<collision></collision>\n" TAIL, IG_E_FORMAT, "<collision>", "collision",
                   "missing <geometry>");
    expect_refusal(HEAD "<collision><geometry><mesh/></geometry></collision>\n" TAIL, IG_E_FORMAT, "<mesh", "mesh",
                   "missing attribute 'filename'");
    /* the monitor accepts capsule radii up to 1 m (ig_rbd_surface_init): a
     * box whose containing capsule is wider is refused here, not at start-up */
    expect_refusal(HEAD "<collision><geometry><box size=\"3 1.5 1.5\"/></geometry></collision>\n" TAIL, IG_E_RANGE,
                   "<collision><geometry><box", "collision", "radius");
    expect_refusal(HEAD "<collision><geometry><sphere radius=\"1.2\"/></geometry></collision>\n" TAIL, IG_E_RANGE,
                   "<collision><geometry><sphere", "collision", "at most 1 m");
    expect_refusal(HEAD "<collision><origin xyz=\"0 0\"/><geometry><sphere radius=\"1\"/></geometry></collision>\n" TAIL,
                   IG_E_FORMAT, "<origin", "origin", "expected 3");
}

/* ---- the generated C ------------------------------------------------------- */

static void print_capsules(FILE *f, const ig_capsule_desc *c, unsigned n)
{
    for (unsigned k = 0u; k < n; k++) {
        fprintf(f, "%s %u %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", c[k].name, (unsigned)c[k].link, c[k].a_m[0],
                c[k].a_m[1], c[k].a_m[2], c[k].b_m[0], c[k].b_m[1], c[k].b_m[2], c[k].radius_m);
    }
}

static void test_generated_c_round_trip(void)
{
    static ig_urdf_robot r;
    CHECK_CALL_EQ(load(SHAPES_URDF, "shapes_rt", &r), IG_OK);
    char dir[] = "/tmp/ig_urdf_coll_XXXXXX";
    IG_CHECK(mkdtemp(dir) != NULL);
    char cwd[1024], gen[256], mainc[256], msg[512], cmd[4096];
    static char out[1 << 16];
    IG_CHECK(getcwd(cwd, sizeof cwd) != NULL);
    snprintf(gen, sizeof gen, "%s/gen.c", dir);
    snprintf(mainc, sizeof mainc, "%s/main.c", dir);
    CHECK_CALL_EQ(ig_urdf_write_c_file(&r, gen, msg, sizeof msg), IG_OK);
    FILE *f = fopen(mainc, "w");
    IG_CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    fprintf(f, "#include \"models/rbd/ig_surface.h\"\n#include <stdio.h>\n"
               "extern const ig_surface_desc ig_surface_desc_shapes_rt;\n"
               "int main(void)\n{\n    const ig_surface_desc *s = &ig_surface_desc_shapes_rt;\n"
               "    for (unsigned k = 0u; k < s->n_capsules; k++) {\n"
               "        const ig_capsule_desc *c = &s->capsules[k];\n"
               "        printf(\"%%s %%u %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g %%.17g\\n\", c->name, "
               "(unsigned)c->link, c->a_m[0], c->a_m[1], c->a_m[2], c->b_m[0], c->b_m[1], c->b_m[2], c->radius_m);\n"
               "    }\n    return 0;\n}\n");
    fclose(f);
    static const char flags[] = "-std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow -Werror";
    snprintf(cmd, sizeof cmd, "cc %s -I'%s' -o '%s/prog' '%s' '%s' && '%s/prog'", flags, cwd, dir, gen, mainc, dir);
    CHECK_CALL_EQ(ig_test_proc_run(cmd, IG_TEST_PROC_PASS, out, sizeof out), 0);
    static char mine[1 << 16];
    FILE *m = fmemopen(mine, sizeof mine, "w");
    IG_CHECK(m != NULL);
    if (m != NULL) {
        print_capsules(m, r.capsules, r.n_capsules);
        fclose(m);
        IG_CHECK_STR(out, mine);
    }
    IG_CHECK_EQ_INT(ig_test_proc_lines(out), 3);
    snprintf(cmd, sizeof cmd, "cc %s -ffreestanding -nostdlib -O2 -I'%s' -c -o '%s/gen_fs.o' '%s'", flags, cwd, dir,
             gen);
    CHECK_CALL_EQ(ig_test_proc_run(cmd, IG_TEST_PROC_PASS, out, sizeof out), 0);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK_CALL_EQ(ig_test_proc_run(cmd, IG_TEST_PROC_PASS, out, sizeof out), 0);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_cylinder_rotated_origin);
    IG_RUN(test_sphere);
    IG_RUN(test_box_on_merged_link);
    IG_RUN(test_mesh_gets_default_and_note);
    IG_RUN(test_missing_collision_gets_skeleton_default);
    IG_RUN(test_too_many_capsules);
    IG_RUN(test_bad_sizes_and_geometry);
    IG_RUN(test_generated_c_round_trip);
    return ig_test_finish();
}

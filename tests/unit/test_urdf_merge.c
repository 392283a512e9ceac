/* URDF import: how fixed joints, rotated inertials and joint types become a
 * description, checked against closed forms and independent computations:
 *  - the shipped planar 2-link arm (thin rods) written with each rod split
 *    into two half rods joined by rotated fixed joints: the merge
 *    (parallel-axis theorem + rotation) must give the textbook mass matrix
 *    (Spong, Hutchinson, Vidyasagar, "Robot Modeling and Control", 2006,
 *    sec. 7.4.2) and the shipped description's, to 1e-12;
 *  - fixed joints before, between and after moving joints (including the
 *    rpy gimbal case, pitch = pi/2) against a forward kinematics written
 *    here from the URDF definition;
 *  - an inertial with a rotated <origin rpy>: I_zz' = I_yy sin^2 a + I_zz cos^2 a;
 *  - prismatic (axis normalised; M = the moved mass), continuous (limits);
 *  - the default tip and default monitored points for 1..7 joints;
 *  - --point offsets on merged links re-expressed in the moving link frame. */
#include "models/rbd/ig_rbd.h"
#include "models/urdf/ig_urdf.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdbool.h>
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

#define PI 3.14159265358979323846

static ig_urdf_robot g_robot;

static ig_status load(const char *text, const ig_urdf_options *opt_or_null)
{
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = "t";
    const ig_urdf_options *o = (opt_or_null != NULL) ? opt_or_null : &opt;
    ig_urdf_error err;
    ig_status st = ig_urdf_parse_mem(text, strlen(text), "t.urdf", o, &g_robot, &err);
    if (st != IG_OK) {
        char line[1024];
        ig_urdf_error_format(&err, line, sizeof line);
        fprintf(stderr, "    load: %s\n", line);
    }
    return st;
}

#define LIM "<limit lower=\"-3\" upper=\"3\" velocity=\"2\" effort=\"10\"/>"

/* test_2link (models/rbd/robots/ig_robot_test_arms.c): rods l = 0.5 m,
 * m1 = 3 kg, m2 = 1.5 kg, each split at its middle. A half rod of mass m/2
 * and length 0.25 m has I = (m/2)(0.25^2)/12 about its COM across its axis:
 * 0.0078125 (rod 1) and 0.00390625 (rod 2) kg m^2. */
static const char TWO_LINK_SPLIT[] =
    "<robot name=\"split\">\n"
    "  <link name=\"base\"/>\n"
    "  <joint name=\"joint1\" type=\"revolute\"><parent link=\"base\"/><child link=\"r1a\"/>"
    "<axis xyz=\"0 0 1\"/><limit lower=\"-3.14159265358979323846\" upper=\"3.14159265358979323846\" velocity=\"2\" "
    "effort=\"1\"/></joint>\n"
    "  <link name=\"r1a\"><inertial><origin xyz=\"0.125 0 0\"/><mass value=\"1.5\"/>"
    "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0.0078125\" iyz=\"0\" izz=\"0.0078125\"/></inertial></link>\n"
    /* the second half in a frame turned by yaw +90 deg: the rod lies along -y */
    "  <joint name=\"f1\" type=\"fixed\"><parent link=\"r1a\"/><child link=\"r1b\"/>"
    "<origin xyz=\"0.25 0 0\" rpy=\"0 0 1.5707963267948966\"/></joint>\n"
    "  <link name=\"r1b\"><inertial><origin xyz=\"0 -0.125 0\"/><mass value=\"1.5\"/>"
    "<inertia ixx=\"0.0078125\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0.0078125\"/></inertial></link>\n"
    "  <joint name=\"joint2\" type=\"revolute\"><parent link=\"r1b\"/><child link=\"r2a\"/>"
    "<origin xyz=\"0 -0.25 0\" rpy=\"0 0 -1.5707963267948966\"/><axis xyz=\"0 0 1\"/>"
    "<limit lower=\"-3.14159265358979323846\" upper=\"3.14159265358979323846\" velocity=\"2\" effort=\"1\"/></joint>\n"
    "  <link name=\"r2a\"><inertial><origin xyz=\"0.125 0 0\"/><mass value=\"0.75\"/>"
    "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0.00390625\" iyz=\"0\" izz=\"0.00390625\"/></inertial></link>\n"
    /* the second half in a frame turned by pitch +90 deg: the rod lies along +z */
    "  <joint name=\"f2\" type=\"fixed\"><parent link=\"r2a\"/><child link=\"r2b\"/>"
    "<origin xyz=\"0.25 0 0\" rpy=\"0 1.5707963267948966 0\"/></joint>\n"
    "  <link name=\"r2b\"><inertial><origin xyz=\"0 0 0.125\"/><mass value=\"0.75\"/>"
    "<inertia ixx=\"0.00390625\" ixy=\"0\" ixz=\"0\" iyy=\"0.00390625\" iyz=\"0\" izz=\"0\"/></inertial></link>\n"
    "  <joint name=\"ftip\" type=\"fixed\"><parent link=\"r2b\"/><child link=\"tip\"/>"
    "<origin xyz=\"0 0 0.25\" rpy=\"0 -1.5707963267948966 0\"/></joint>\n"
    "  <link name=\"tip\"/>\n"
    "</robot>\n";

static void test_split_rods_give_textbook_mass_matrix(void)
{
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = "split";
    opt.n_points = 2u;
    CHECK_CALL_EQ(ig_urdf_parse_point_option("tip:tip:0,0,0:0.05", &opt.points[0]), IG_OK);
    CHECK_CALL_EQ(ig_urdf_parse_point_option("elbow:r2a:0,0,0:0.05", &opt.points[1]), IG_OK);
    CHECK_CALL_EQ(load(TWO_LINK_SPLIT, &opt), IG_OK);
    if (ig_test_case_failures() > 0) {
        return;
    }
    const ig_robot_desc *d = &g_robot.desc;
    IG_CHECK_EQ_U(d->n_joints, 2u);
    IG_CHECK_EQ_U(g_robot.n_merged_links, 2u);  /* r1b, r2b (tip has no inertial) */
    IG_CHECK_EQ_U(g_robot.n_fixed_on_path, 3u); /* f1, f2, ftip */
    IG_CHECK_NEAR(d->joints[0].link.mass_kg, 3.0, 1e-15);
    IG_CHECK_NEAR(d->joints[0].link.com_m[0], 0.25, 1e-15);
    IG_CHECK_NEAR(d->joints[1].origin_xyz_m[0], 0.5, 1e-15); /* composed f1 + joint2 */
    IG_CHECK_NEAR(d->joints[1].origin_rpy_rad[2], 0.0, 1e-15);
    for (unsigned k = 0; k < 3; k++) {
        IG_CHECK_NEAR(d->flange_xyz_m[k], (k == 0) ? 0.5 : 0.0, 1e-15);
        IG_CHECK_NEAR(d->flange_rpy_rad[k], 0.0, 1e-15);
    }
    static ig_rbd_model_d mu, ms;
    static ig_rbd_state_d su, ss;
    const ig_robot_desc *ship = ig_robot_find("test_2link");
    IG_CHECK(ship != NULL);
    CHECK_CALL_EQ(ig_rbd_model_init_d(&mu, d), IG_OK);
    CHECK_CALL_EQ(ig_rbd_model_init_d(&ms, ship), IG_OK);
    if (ig_test_case_failures() > 0) {
        return;
    }
    const double m1 = 3.0, m2 = 1.5, l1 = 0.5, lc1 = 0.25, lc2 = 0.25;
    const double i1 = m1 * l1 * l1 / 12.0, i2 = m2 * 0.25 / 12.0;
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 77u);
    double worst = 0.0, worst_ship = 0.0, worst_pos = 0.0;
    for (int c = 0; c < 500; c++) {
        double q[2] = {ig_test_rng_uniform(&rng, -3.0, 3.0), ig_test_rng_uniform(&rng, -3.0, 3.0)};
        CHECK_CALL_EQ(ig_rbd_update_d(&mu, q, &su), IG_OK);
        CHECK_CALL_EQ(ig_rbd_update_d(&ms, q, &ss), IG_OK);
        const double c2 = cos(q[1]);
        const double m11 = (m1 * lc1 * lc1) + (m2 * ((l1 * l1) + (lc2 * lc2) + (2.0 * l1 * lc2 * c2))) + i1 + i2;
        const double m12 = (m2 * ((lc2 * lc2) + (l1 * lc2 * c2))) + i2;
        const double m22 = (m2 * lc2 * lc2) + i2;
        worst = fmax(worst, fabs(su.mass_matrix[0][0] - m11));
        worst = fmax(worst, fabs(su.mass_matrix[0][1] - m12));
        worst = fmax(worst, fabs(su.mass_matrix[1][0] - m12));
        worst = fmax(worst, fabs(su.mass_matrix[1][1] - m22));
        for (unsigned i = 0; i < 2; i++) {
            for (unsigned j = 0; j < 2; j++) {
                worst_ship = fmax(worst_ship, fabs(su.mass_matrix[i][j] - ss.mass_matrix[i][j]));
            }
        }
        for (unsigned p = 0; p < 2; p++) {
            for (unsigned a = 0; a < 3; a++) {
                worst_pos = fmax(worst_pos, fabs(su.point_pos_m[p][a] - ss.point_pos_m[p][a]));
            }
        }
    }
    IG_CHECK_LE(worst, 1e-12);
    IG_CHECK_LE(worst_ship, 1e-12);
    IG_CHECK_LE(worst_pos, 1e-12);
}

/* ---- an independent forward kinematics (URDF definition) ---------------- */

typedef struct {
    double r[9];
    double p[3];
} tf;

static tf tf_rpy(double x, double y, double z, double roll, double pitch, double yaw)
{
    /* R = Rz(yaw) Ry(pitch) Rx(roll), built as a product of the three */
    const double rz[9] = {cos(yaw), -sin(yaw), 0, sin(yaw), cos(yaw), 0, 0, 0, 1};
    const double ry[9] = {cos(pitch), 0, sin(pitch), 0, 1, 0, -sin(pitch), 0, cos(pitch)};
    const double rx[9] = {1, 0, 0, 0, cos(roll), -sin(roll), 0, sin(roll), cos(roll)};
    double t[9];
    tf out;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            t[i * 3 + j] = rz[i * 3] * ry[j] + rz[i * 3 + 1] * ry[3 + j] + rz[i * 3 + 2] * ry[6 + j];
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out.r[i * 3 + j] = t[i * 3] * rx[j] + t[i * 3 + 1] * rx[3 + j] + t[i * 3 + 2] * rx[6 + j];
        }
    }
    out.p[0] = x;
    out.p[1] = y;
    out.p[2] = z;
    return out;
}

static tf tf_mul(tf a, tf b)
{
    tf o;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            o.r[i * 3 + j] = a.r[i * 3] * b.r[j] + a.r[i * 3 + 1] * b.r[3 + j] + a.r[i * 3 + 2] * b.r[6 + j];
        }
        o.p[i] = a.r[i * 3] * b.p[0] + a.r[i * 3 + 1] * b.p[1] + a.r[i * 3 + 2] * b.p[2] + a.p[i];
    }
    return o;
}

static void tf_apply(tf a, const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++) {
        out[i] = a.r[i * 3] * v[0] + a.r[i * 3 + 1] * v[1] + a.r[i * 3 + 2] * v[2] + a.p[i];
    }
}

/* world -fixed-> base -fixed(gimbal: pitch pi/2)-> pre -revolute z-> l1
 * -fixed(gimbal again, composed alone into j2's origin)-> l1b -revolute x->
 * l2 -fixed-> tip; a point on l1b and the tip. */
static const char COMPOSED[] =
    "<robot name=\"composed\">\n"
    "  <link name=\"world\"/>\n"
    "  <joint name=\"mount\" type=\"fixed\"><parent link=\"world\"/><child link=\"base\"/>"
    "<origin xyz=\"0.1 0.2 1.0\" rpy=\"0.3 -0.2 0.4\"/></joint>\n"
    "  <link name=\"base\"><inertial><mass value=\"5\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
    "izz=\"1\"/></inertial></link>\n"
    "  <joint name=\"adapter\" type=\"fixed\"><parent link=\"base\"/><child link=\"pre\"/>"
    "<origin xyz=\"0 0.05 0.1\" rpy=\"0.7 1.5707963267948966 -0.2\"/></joint>\n"
    "  <link name=\"pre\"/>\n"
    "  <joint name=\"j1\" type=\"revolute\"><parent link=\"pre\"/><child link=\"l1\"/>"
    "<origin xyz=\"0.01 0.02 0.3\" rpy=\"0.1 0.2 0.3\"/><axis xyz=\"0 0 1\"/>" LIM "</joint>\n"
    "  <link name=\"l1\"><inertial><origin xyz=\"0 0 0.1\" rpy=\"0.5 0 0\"/><mass value=\"2\"/>"
    "<inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.03\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
    "  <joint name=\"k\" type=\"fixed\"><parent link=\"l1\"/><child link=\"l1b\"/>"
    "<origin xyz=\"0.2 0 0.1\" rpy=\"0.7 1.5707963267948966 -0.2\"/></joint>\n"
    "  <link name=\"l1b\"><inertial><origin xyz=\"0.05 0 0\"/><mass value=\"1\"/>"
    "<inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" iyz=\"0\" izz=\"0.002\"/></inertial></link>\n"
    "  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1b\"/><child link=\"l2\"/>"
    "<origin xyz=\"0.3 0 0\"/><axis xyz=\"1 0 0\"/>" LIM "</joint>\n"
    "  <link name=\"l2\"><inertial><origin xyz=\"0.1 0.02 0\"/><mass value=\"1.5\"/>"
    "<inertia ixx=\"0.004\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
    "  <joint name=\"tool\" type=\"fixed\"><parent link=\"l2\"/><child link=\"tcp\"/>"
    "<origin xyz=\"0.25 0.01 -0.02\" rpy=\"1.5707963267948966 0 0.25\"/></joint>\n"
    "  <link name=\"tcp\"/>\n"
    "</robot>\n";

static void test_composed_fixed_joints_match_independent_fk(void)
{
    ig_urdf_options opt;
    memset(&opt, 0, sizeof opt);
    opt.name = "composed";
    opt.n_points = 2u;
    CHECK_CALL_EQ(ig_urdf_parse_point_option("tcp:tcp:0.01,0.02,0.03:0.05", &opt.points[0]), IG_OK);
    CHECK_CALL_EQ(ig_urdf_parse_point_option("side:l1b:0.1,-0.2,0.3:0.05", &opt.points[1]), IG_OK);
    CHECK_CALL_EQ(load(COMPOSED, &opt), IG_OK);
    if (ig_test_case_failures() > 0) {
        return;
    }
    IG_CHECK_STR(g_robot.root_link, "world");
    IG_CHECK_STR(g_robot.tip_link, "tcp");
    IG_CHECK_EQ_U(g_robot.desc.points[1].link, 0u); /* l1b is rigid with l1 */
    static ig_rbd_model_d m;
    static ig_rbd_state_d s;
    CHECK_CALL_EQ(ig_rbd_model_init_d(&m, &g_robot.desc), IG_OK);
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 99u);
    double worst = 0.0;
    for (int c = 0; c < 200; c++) {
        const double q1 = ig_test_rng_uniform(&rng, -3.0, 3.0);
        const double q2 = ig_test_rng_uniform(&rng, -3.0, 3.0);
        const double q[2] = {q1, q2};
        CHECK_CALL_EQ(ig_rbd_update_d(&m, q, &s), IG_OK);
        /* URDF: each joint frame = parent * origin; child = joint frame * motion */
        tf t = tf_rpy(0.1, 0.2, 1.0, 0.3, -0.2, 0.4);
        t = tf_mul(t, tf_rpy(0, 0.05, 0.1, 0.7, PI / 2.0, -0.2));
        t = tf_mul(t, tf_rpy(0.01, 0.02, 0.3, 0.1, 0.2, 0.3));
        t = tf_mul(t, tf_rpy(0, 0, 0, 0, 0, q1));          /* about z */
        tf l1b = tf_mul(t, tf_rpy(0.2, 0, 0.1, 0.7, PI / 2.0, -0.2));
        t = tf_mul(l1b, tf_rpy(0.3, 0, 0, 0, 0, 0));
        t = tf_mul(t, tf_rpy(0, 0, 0, q2, 0, 0));           /* about x */
        tf tcp = tf_mul(t, tf_rpy(0.25, 0.01, -0.02, PI / 2.0, 0, 0.25));
        const double o_tcp[3] = {0.01, 0.02, 0.03};
        const double o_side[3] = {0.1, -0.2, 0.3};
        double want_tcp[3], want_side[3];
        tf_apply(tcp, o_tcp, want_tcp);
        tf_apply(l1b, o_side, want_side);
        for (int a = 0; a < 3; a++) {
            worst = fmax(worst, fabs(s.point_pos_m[0][a] - want_tcp[a]));
            worst = fmax(worst, fabs(s.point_pos_m[1][a] - want_side[a]));
        }
    }
    IG_CHECK_LE(worst, 1e-12);
}

/* One revolute joint about z, the link's inertial turned by roll a about
 * its x: M = I_yy sin^2 a + I_zz cos^2 a + m (x^2 + y^2). The same body
 * given instead on a fixed child link turned by the same roll (and its
 * inertial unrotated) must give the same M. */
static void test_rotated_inertial_closed_form(void)
{
    const double a = 0.6, m = 2.0, x = 0.3, y = -0.1, iyy = 0.05, izz = 0.02;
    const double want = (iyy * sin(a) * sin(a)) + (izz * cos(a) * cos(a)) + (m * ((x * x) + (y * y)));
    char text[2048];
    for (int variant = 0; variant < 2; variant++) {
        if (variant == 0) {
            snprintf(text, sizeof text,
                     "<robot name=\"r\"><link name=\"b\"/>"
                     "<joint name=\"j\" type=\"revolute\"><parent link=\"b\"/><child link=\"l\"/><axis xyz=\"0 0 1\"/>" LIM
                     "</joint><link name=\"l\"><inertial><origin xyz=\"%.17g %.17g 0.4\" rpy=\"%.17g 0 0\"/>"
                     "<mass value=\"%.17g\"/><inertia ixx=\"0.04\" ixy=\"0\" ixz=\"0\" iyy=\"%.17g\" iyz=\"0\" "
                     "izz=\"%.17g\"/></inertial></link></robot>",
                     x, y, a, m, iyy, izz);
        } else {
            /* the fixed child frame sits at the COM, turned by roll a */
            snprintf(text, sizeof text,
                     "<robot name=\"r\"><link name=\"b\"/>"
                     "<joint name=\"j\" type=\"revolute\"><parent link=\"b\"/><child link=\"l\"/><axis xyz=\"0 0 1\"/>" LIM
                     "</joint><link name=\"l\"><inertial><mass value=\"0\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" "
                     "iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>"
                     "<joint name=\"f\" type=\"fixed\"><parent link=\"l\"/><child link=\"c\"/>"
                     "<origin xyz=\"%.17g %.17g 0.4\" rpy=\"%.17g 0 0\"/></joint>"
                     "<link name=\"c\"><inertial><mass value=\"%.17g\"/><inertia ixx=\"0.04\" ixy=\"0\" ixz=\"0\" "
                     "iyy=\"%.17g\" iyz=\"0\" izz=\"%.17g\"/></inertial></link></robot>",
                     x, y, a, m, iyy, izz);
        }
        CHECK_CALL_EQ(load(text, NULL), IG_OK);
        static ig_rbd_model_d md;
        static ig_rbd_state_d s;
        CHECK_CALL_EQ(ig_rbd_model_init_d(&md, &g_robot.desc), IG_OK);
        const double q[1] = {0.9};
        CHECK_CALL_EQ(ig_rbd_update_d(&md, q, &s), IG_OK);
        IG_CHECK_NEAR(s.mass_matrix[0][0], want, 1e-14);
    }
}

static void test_prismatic_and_continuous(void)
{
    /* prismatic along (1,1,0)/sqrt(2), a fixed payload on the slide: M = m1 + m2 */
    static const char pr[] =
        "<robot name=\"r\"><link name=\"b\"/>"
        "<joint name=\"slide\" type=\"prismatic\"><parent link=\"b\"/><child link=\"s\"/><axis xyz=\"1 1 0\"/>"
        "<limit lower=\"-0.5\" upper=\"0.5\" velocity=\"0.3\" effort=\"100\"/></joint>"
        "<link name=\"s\"><inertial><mass value=\"4\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" "
        "izz=\"0.1\"/></inertial></link>"
        "<joint name=\"f\" type=\"fixed\"><parent link=\"s\"/><child link=\"p\"/><origin xyz=\"0 0 0.2\"/></joint>"
        "<link name=\"p\"><inertial><mass value=\"1.25\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" "
        "iyz=\"0\" izz=\"0.01\"/></inertial></link></robot>";
    CHECK_CALL_EQ(load(pr, NULL), IG_OK);
    const ig_joint_desc *j = &g_robot.desc.joints[0];
    IG_CHECK_EQ_INT(j->type, IG_JOINT_PRISMATIC);
    IG_CHECK_NEAR(j->axis[0], sqrt(0.5), 1e-15);
    IG_CHECK_NEAR(j->axis[1], sqrt(0.5), 1e-15);
    IG_CHECK_EQ_DBL(j->vel_max, 0.3);
    static ig_rbd_model_d m;
    static ig_rbd_state_d s;
    CHECK_CALL_EQ(ig_rbd_model_init_d(&m, &g_robot.desc), IG_OK);
    const double q[1] = {0.2};
    CHECK_CALL_EQ(ig_rbd_update_d(&m, q, &s), IG_OK);
    IG_CHECK_NEAR(s.mass_matrix[0][0], 5.25, 1e-14);
    IG_CHECK_NEAR(g_robot.desc.joints[0].link.com_m[2], 1.25 * 0.2 / 5.25, 1e-15);
    /* continuous: the documented range, the URDF's velocity */
    static const char co[] =
        "<robot name=\"r\"><link name=\"b\"/>"
        "<joint name=\"spin\" type=\"continuous\"><parent link=\"b\"/><child link=\"s\"/><axis xyz=\"0 0 1\"/>"
        "<limit velocity=\"3.5\" effort=\"1\"/></joint>"
        "<link name=\"s\"><inertial><origin xyz=\"0.2 0 0\"/><mass value=\"1\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" "
        "iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link></robot>";
    CHECK_CALL_EQ(load(co, NULL), IG_OK);
    IG_CHECK_EQ_DBL(g_robot.desc.joints[0].pos_min, -IG_URDF_CONTINUOUS_LIMIT_RAD);
    IG_CHECK_EQ_DBL(g_robot.desc.joints[0].pos_max, IG_URDF_CONTINUOUS_LIMIT_RAD);
    IG_CHECK_EQ_DBL(g_robot.desc.joints[0].vel_max, 3.5);
    IG_CHECK_EQ_U(g_robot.n_continuous, 1u);
    /* the URDF default axis is x */
    static const char dx[] =
        "<robot name=\"r\"><link name=\"b\"/>"
        "<joint name=\"j\" type=\"revolute\"><parent link=\"b\"/><child link=\"s\"/>" LIM "</joint>"
        "<link name=\"s\"><inertial><origin xyz=\"0 0.2 0\"/><mass value=\"1\"/><inertia ixx=\"0\" ixy=\"0\" "
        "ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link></robot>";
    CHECK_CALL_EQ(load(dx, NULL), IG_OK);
    IG_CHECK_EQ_DBL(g_robot.desc.joints[0].axis[0], 1.0);
    IG_CHECK_EQ_DBL(g_robot.desc.joints[0].axis[1], 0.0);
}

/* A chain of n revolute joints ending in a fixed flange link, plus a fixed
 * camera on link 1 and a fixed, heavy pedestal on the base (ignored). */
static void chain_text(unsigned n, bool camera, char *buf, size_t cap)
{
    size_t k = (size_t)snprintf(buf, cap,
                                "<robot name=\"c\"><link name=\"l0\"/>"
                                "<joint name=\"ped\" type=\"fixed\"><parent link=\"l0\"/><child link=\"pedestal\"/>"
                                "</joint><link name=\"pedestal\"><inertial><mass value=\"50\"/><inertia ixx=\"1\" "
                                "ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>");
    for (unsigned i = 1; i <= n; i++) {
        k += (size_t)snprintf(buf + k, cap - k,
                              "<joint name=\"j%u\" type=\"revolute\"><parent link=\"l%u\"/><child link=\"l%u\"/>"
                              "<origin xyz=\"0 0 0.1\" rpy=\"%s 0 0\"/><axis xyz=\"0 0 1\"/>" LIM "</joint>"
                              "<link name=\"l%u\"><inertial><origin xyz=\"0.02 0.01 0.05\"/><mass value=\"1\"/>"
                              "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>"
                              "</inertial></link>",
                              i, i - 1, i, (i % 2u) ? "1.5707963267948966" : "-1.5707963267948966", i);
    }
    if (camera) {
        k += (size_t)snprintf(buf + k, cap - k,
                              "<joint name=\"cam\" type=\"fixed\"><parent link=\"l1\"/><child link=\"camera\"/>"
                              "</joint><link name=\"camera\"/>");
    }
    snprintf(buf + k, cap - k,
             "<joint name=\"fl\" type=\"fixed\"><parent link=\"l%u\"/><child link=\"flange\"/>"
             "<origin xyz=\"0 0 0.05\"/></joint><link name=\"flange\"/></robot>",
             n);
}

static void test_default_tip_and_points(void)
{
    static char text[16384];
    for (unsigned n = 1; n <= IG_MAX_JOINTS; n++) {
        chain_text(n, n >= 2u, text, sizeof text);
        CHECK_CALL_EQ(load(text, NULL), IG_OK);
        if (ig_test_case_failures() > 0) {
            return;
        }
        const ig_robot_desc *d = &g_robot.desc;
        IG_CHECK_EQ_U(d->n_joints, n);
        IG_CHECK_STR(g_robot.tip_link, "flange");
        IG_CHECK_EQ_DBL(d->flange_xyz_m[2], 0.05);
        /* the rule: flange; wrist at joint n-2 for n >= 3; elbow at (n-1)/2 for n >= 4 */
        const unsigned want_points = 1u + ((n >= 3u) ? 1u : 0u) + ((n >= 4u) ? 1u : 0u);
        IG_CHECK_EQ_U(d->n_points, want_points);
        IG_CHECK_STR(d->points[0].name, "flange");
        IG_CHECK_EQ_U(d->points[0].link, IG_LINK_FLANGE);
        if (n >= 3u) {
            IG_CHECK_STR(d->points[1].name, "wrist");
            IG_CHECK_EQ_U(d->points[1].link, n - 2u);
        }
        if (n >= 4u) {
            IG_CHECK_STR(d->points[2].name, "elbow");
            IG_CHECK_EQ_U(d->points[2].link, (n - 1u) / 2u);
        }
        for (unsigned p = 0; p < d->n_points; p++) {
            IG_CHECK_EQ_DBL(d->points[p].radius_m, IG_URDF_DEFAULT_RADIUS_M);
        }
        /* the massless camera merges without changing link 1; the pedestal is base */
        IG_CHECK_EQ_DBL(d->joints[0].link.mass_kg, 1.0);
        IG_CHECK_EQ_U(g_robot.n_merged_links, 0u);
    }
    /* the descent along fixed joints stops where a link has two children */
    chain_text(1u, true, text, sizeof text);
    CHECK_CALL_EQ(load(text, NULL), IG_OK);
    IG_CHECK_STR(g_robot.tip_link, "l1");
    /* the 7-axis defaults are those of the shipped 7-axis arms */
    const ig_robot_desc *panda = ig_robot_find("panda");
    IG_CHECK(panda != NULL);
    if (panda != NULL) {
        IG_CHECK_EQ_U(panda->points[1].link, IG_MAX_JOINTS - 2u);
        IG_CHECK_EQ_U(panda->points[2].link, (IG_MAX_JOINTS - 1u) / 2u);
    }
    const ig_robot_desc *ur5e = ig_robot_find("ur5e");
    IG_CHECK(ur5e != NULL);
    if (ur5e != NULL) {
        IG_CHECK_EQ_U(ur5e->points[1].link, ur5e->n_joints - 2u);
        IG_CHECK_EQ_U(ur5e->points[2].link, (ur5e->n_joints - 1u) / 2u);
    }
}

/* a fixed side branch with mass on a moving link: combined with the
 * parallel-axis theorem (closed form for two point-like bodies) */
static void test_side_branch_merge_closed_form(void)
{
    static const char text[] =
        "<robot name=\"r\"><link name=\"b\"/>"
        "<joint name=\"j\" type=\"revolute\"><parent link=\"b\"/><child link=\"l\"/><axis xyz=\"0 0 1\"/>" LIM
        "</joint><link name=\"l\"><inertial><origin xyz=\"0.2 0 0\"/><mass value=\"2\"/><inertia ixx=\"0.001\" "
        "ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.001\"/></inertial></link>"
        "<joint name=\"cam\" type=\"fixed\"><parent link=\"l\"/><child link=\"c\"/><origin xyz=\"0 0.3 0\"/></joint>"
        "<link name=\"c\"><inertial><mass value=\"1\"/><inertia ixx=\"0.002\" ixy=\"0\" ixz=\"0\" iyy=\"0.002\" "
        "iyz=\"0\" izz=\"0.002\"/></inertial></link>"
        "<joint name=\"j2\" type=\"revolute\"><parent link=\"l\"/><child link=\"l2\"/><origin xyz=\"0.4 0 0\"/>"
        "<axis xyz=\"0 0 1\"/>" LIM "</joint><link name=\"l2\"><inertial><origin xyz=\"0.1 0 0\"/><mass value=\"1\"/>"
        "<inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.001\"/></inertial></link></robot>";
    CHECK_CALL_EQ(load(text, NULL), IG_OK);
    const ig_inertial *in = &g_robot.desc.joints[0].link;
    /* COM of 2 kg at (0.2, 0) and 1 kg at (0, 0.3): (0.4/3, 0.1) */
    IG_CHECK_NEAR(in->mass_kg, 3.0, 1e-15);
    IG_CHECK_NEAR(in->com_m[0], 0.4 / 3.0, 1e-15);
    IG_CHECK_NEAR(in->com_m[1], 0.1, 1e-15);
    /* about the combined COM: offsets d1 = (0.2 - 0.4/3, -0.1), d2 = (-0.4/3, 0.2) */
    const double d1x = 0.2 - 0.4 / 3.0, d1y = -0.1, d2x = -0.4 / 3.0, d2y = 0.2;
    IG_CHECK_NEAR(in->inertia_kgm2[2], 0.003 + 2.0 * (d1x * d1x + d1y * d1y) + 1.0 * (d2x * d2x + d2y * d2y), 1e-15);
    IG_CHECK_NEAR(in->inertia_kgm2[0], 0.003 + 2.0 * d1y * d1y + 1.0 * d2y * d2y, 1e-15);
    IG_CHECK_NEAR(in->inertia_kgm2[3], -(2.0 * d1x * d1y + 1.0 * d2x * d2y), 1e-15); /* Ixy = -sum m x y */
    IG_CHECK_EQ_U(g_robot.n_merged_links, 1u);
    IG_CHECK_STR(g_robot.tip_link, "l2");
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_split_rods_give_textbook_mass_matrix);
    IG_RUN(test_composed_fixed_joints_match_independent_fk);
    IG_RUN(test_rotated_inertial_closed_form);
    IG_RUN(test_prismatic_and_continuous);
    IG_RUN(test_default_tip_and_points);
    IG_RUN(test_side_branch_merge_closed_form);
    return ig_test_finish();
}

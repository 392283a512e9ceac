/* models/rbd against closed forms: the shipped test arms (1 link, planar
 * 2-link, the 67 kg KR6 case), rotor inertia, a prismatic joint, a tilted
 * joint axis, the Panda's published check pose, and the registry. */
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <string.h>

#define CAP IG_RBD_MASS_CAP_KG

static void eval_d(const ig_robot_desc *d, const double *q, ig_rbd_model_d *m, ig_rbd_state_d *s)
{
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(m, d), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(m, q, s), IG_OK);
}

static void test_1link_point_mass(void)
{
    /* m = 2 kg at l = 0.5 m: M = m l^2, tangent mass m, at angle phi m/cos^2(phi) */
    const ig_robot_desc *d = ig_robot_find("test_1link");
    for (int k = -6; k <= 6; k++) {
        double q = 0.5 * k;
        ig_rbd_model_d m;
        ig_rbd_state_d s;
        eval_d(d, &q, &m, &s);
        IG_CHECK_NEAR(s.mass_matrix[0][0], 2.0 * 0.25, 1e-15);
        IG_CHECK_NEAR(s.point_pos_m[0][0], 0.5 * cos(q), 1e-15);
        IG_CHECK_NEAR(s.point_pos_m[0][1], 0.5 * sin(q), 1e-15);
        IG_CHECK_NEAR(s.point_jv[0][0][0], -0.5 * sin(q), 1e-15);
        IG_CHECK_NEAR(s.point_jv[0][1][0], 0.5 * cos(q), 1e-15);
        double t[3] = {-sin(q), cos(q), 0.0};
        double rad[3] = {cos(q), sin(q), 0.0};
        double up[3] = {0.0, 0.0, 1.0};
        IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, t), 2.0, 1e-12);
        IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, rad), CAP);
        IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, up), CAP);
        IG_CHECK_EQ_DBL(ig_rbd_worst_reflected_mass_d(&s, 0), CAP);
        double phi = 0.7;
        double u[3] = {cos(phi) * t[0] + sin(phi) * rad[0], cos(phi) * t[1] + sin(phi) * rad[1], 0.0};
        IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, u), 2.0 / (cos(phi) * cos(phi)), 1e-11);
        double eig[3], vec[9];
        IG_CHECK_EQ_INT(ig_rbd_reflected_mass_eig_d(&s, 0, eig, vec), IG_OK);
        IG_CHECK_NEAR(eig[0], 2.0, 1e-12);
        IG_CHECK_EQ_DBL(eig[1], CAP);
        IG_CHECK_EQ_DBL(eig[2], CAP);
        /* the lightest eigenvector is the tangent */
        IG_CHECK_NEAR(fabs(vec[0] * t[0] + vec[3] * t[1] + vec[6] * t[2]), 1.0, 1e-12);
        double v[3], dq = 1.5;
        ig_rbd_point_velocity_d(&s, 0, &dq, v);
        IG_CHECK_NEAR(v[0], 1.5 * 0.5 * t[0], 1e-15);
        IG_CHECK_NEAR(v[1], 1.5 * 0.5 * t[1], 1e-15);
    }
}

static void test_rotor_inertia_adds_to_the_diagonal(void)
{
    ig_robot_desc d = *ig_robot_find("test_1link");
    d.joints[0].rotor_inertia_kgm2 = 0.25;
    double q = 0.3;
    ig_rbd_model_d m;
    ig_rbd_state_d s;
    eval_d(&d, &q, &m, &s);
    IG_CHECK_NEAR(s.mass_matrix[0][0], 0.5 + 0.25, 1e-15);
    double t[3] = {-sin(q), cos(q), 0.0};
    IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, t), 0.75 / 0.25, 1e-12);
}

static void test_kr6_is_67_kg(void)
{
    /* sec. 4.3.1 of the paper: the KR6's reflected inertia 67 kg */
    const ig_robot_desc *d = ig_robot_find("test_kr6");
    for (int k = -3; k <= 3; k++) {
        double q = 1.0 * k;
        float qf = (float)q;
        ig_rbd_model_d m;
        ig_rbd_state_d s;
        eval_d(d, &q, &m, &s);
        double t[3] = {-sin(q), cos(q), 0.0};
        IG_CHECK_NEAR(s.mass_matrix[0][0], 67.0, 1e-12);
        IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, t), 67.0, 1e-12);
        ig_rbd_model_f mf;
        ig_rbd_state_f sf;
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, d), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_update_f(&mf, &qf, &sf), IG_OK);
        float tf[3] = {(float)t[0], (float)t[1], 0.0f};
        float mass_f = ig_rbd_reflected_mass_along_f(&sf, 0, tf);
        /* the firmware value: never below 67 kg, at most the margins above */
        IG_CHECK_GE(mass_f, 67.0);
        IG_CHECK_LE(mass_f, 67.0 * (1.0 + 2.0 * IG_RBD_FLOAT_REL_MARGIN) + 67.0 * 67.0 * 2.0 * IG_RBD_FLOAT_ABS_MARGIN_PER_KG);
    }
}

/* Spong, Hutchinson, Vidyasagar, "Robot Modeling and Control" (2006), sec.
 * 7.4.2: two-link planar arm, M11 = m1 lc1^2 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2)
 * + I1 + I2, M12 = m2 (lc2^2 + l1 lc2 c2) + I2, M22 = m2 lc2^2 + I2. */
static void test_2link_textbook(void)
{
    const ig_robot_desc *d = ig_robot_find("test_2link");
    const double m1 = 3.0, l1 = 0.5, lc1 = 0.25, i1 = 3.0 * 0.25 / 12.0;
    const double m2 = 1.5, l2 = 0.5, lc2 = 0.25, i2 = 1.5 * 0.25 / 12.0;
    int compared = 0;
    for (int a = -4; a <= 4; a++) {
        for (int b = -5; b <= 5; b++) {
            double q[2] = {0.7 * a, 0.6 * b};
            ig_rbd_model_d m;
            ig_rbd_state_d s;
            eval_d(d, q, &m, &s);
            double c2 = cos(q[1]);
            double mm[2][2];
            mm[0][0] = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + i1 + i2;
            mm[0][1] = mm[1][0] = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
            mm[1][1] = m2 * lc2 * lc2 + i2;
            for (int i = 0; i < 2; i++) {
                for (int j = 0; j < 2; j++) {
                    IG_CHECK_NEAR(s.mass_matrix[i][j], mm[i][j], 1e-14);
                }
            }
            /* tip: planar Jacobian and its 2x2 Cartesian mass matrix */
            double s1 = sin(q[0]), cc1 = cos(q[0]), s12 = sin(q[0] + q[1]), c12 = cos(q[0] + q[1]);
            double jj[2][2] = {{-l1 * s1 - l2 * s12, -l2 * s12}, {l1 * cc1 + l2 * c12, l2 * c12}};
            IG_CHECK_NEAR(s.point_pos_m[0][0], l1 * cc1 + l2 * c12, 1e-15);
            IG_CHECK_NEAR(s.point_pos_m[0][1], l1 * s1 + l2 * s12, 1e-15);
            double detj = jj[0][0] * jj[1][1] - jj[0][1] * jj[1][0];
            if (fabs(detj) > 0.05) {
                /* Lambda = J^-T M J^-1 */
                double ji[2][2] = {{jj[1][1] / detj, -jj[0][1] / detj}, {-jj[1][0] / detj, jj[0][0] / detj}};
                double lam[2][2];
                for (int r = 0; r < 2; r++) {
                    for (int c = 0; c < 2; c++) {
                        double acc = 0;
                        for (int i = 0; i < 2; i++) {
                            for (int j = 0; j < 2; j++) {
                                acc += ji[i][r] * mm[i][j] * ji[j][c];
                            }
                        }
                        lam[r][c] = acc;
                    }
                }
                double mc[9];
                IG_CHECK_EQ_INT(ig_rbd_reflected_mass_matrix_d(&s, 0, mc), IG_OK);
                double scale = fmax(fabs(lam[0][0]), fabs(lam[1][1]));
                if (scale < 1000.0) {
                    IG_CHECK_NEAR(mc[0], lam[0][0], 1e-9 * scale);
                    IG_CHECK_NEAR(mc[1], lam[0][1], 1e-9 * scale);
                    IG_CHECK_NEAR(mc[4], lam[1][1], 1e-9 * scale);
                    IG_CHECK_NEAR(mc[8], CAP, 1e-9 * CAP); /* no motion along z */
                    /* along x: 1/(e_x^T Lambda^-1 e_x), Lambda^-1 from the 2x2 inverse */
                    double det = lam[0][0] * lam[1][1] - lam[0][1] * lam[1][0];
                    double ux[3] = {1, 0, 0};
                    IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, ux), det / lam[1][1], 1e-9 * scale);
                    compared++;
                }
            }
            /* elbow: J = l1 (-s1, c1) in column 1 only; mass along its
             * tangent = 1 / (l1^2 (M^-1)_11) = det M / (l1^2 M22) */
            double detm = mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0];
            double te[3] = {-s1, cc1, 0};
            IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 1, te), detm / (l1 * l1 * mm[1][1]), 1e-11);
        }
    }
    IG_CHECK_GT(compared, 40);
}

/* A polar arm: revolute about z, then a prismatic joint along the rotating
 * x axis carrying 3 kg at r = 0.2 m + q2: M = diag(3 r^2 + Izz, 3); the
 * tip's mass is (3 r^2 + Izz) / r^2 along the tangent and 3 kg radially
 * (plus the prismatic rotor's 0.5 kg). */
static void test_prismatic_polar_arm(void)
{
    ig_robot_desc d;
    memset(&d, 0, sizeof d);
    d.name = "polar";
    d.source = "test";
    d.n_joints = 2;
    d.joints[0] = (ig_joint_desc){"rot", IG_JOINT_REVOLUTE, {0, 0, 0.1}, {0, 0, 0}, {0, 0, 1}, -3, 3, 1, 0.0,
                                  {0.0, {0, 0, 0}, {0, 0, 0, 0, 0, 0}}};
    d.joints[1] = (ig_joint_desc){"slide", IG_JOINT_PRISMATIC, {0.2, 0, 0}, {0, 0, 0}, {1, 0, 0}, 0.0, 0.5, 1, 0.5,
                                  {3.0, {0, 0, 0}, {0.05, 0.1, 0.1, 0, 0, 0}}};
    d.n_points = 1;
    d.points[0] = (ig_point_desc){"tip", 1, {0, 0, 0}, 0.05};
    for (int k = 0; k < 10; k++) {
        double q[2] = {-2.0 + 0.45 * k, 0.05 * k};
        double r = 0.2 + q[1];
        ig_rbd_model_d m;
        ig_rbd_state_d s;
        eval_d(&d, q, &m, &s);
        IG_CHECK_NEAR(s.mass_matrix[0][0], 3.0 * r * r + 0.1, 1e-14);
        IG_CHECK_NEAR(s.mass_matrix[0][1], 0.0, 1e-14);
        IG_CHECK_NEAR(s.mass_matrix[1][1], 3.5, 1e-14);
        IG_CHECK_NEAR(s.point_pos_m[0][0], r * cos(q[0]), 1e-15);
        IG_CHECK_NEAR(s.point_pos_m[0][2], 0.1, 1e-15);
        double t[3] = {-sin(q[0]), cos(q[0]), 0}, rad[3] = {cos(q[0]), sin(q[0]), 0};
        IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, t), (3.0 * r * r + 0.1) / (r * r), 1e-11);
        IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, rad), 3.5, 1e-12);
    }
}

/* A point mass on a joint with a tilted axis and a rotated joint frame:
 * the tip (p = 0.5 m along the link x) moves on a circle about the world
 * axis a' = R_origin a; M = m |a' x p'|^2 and the tangent mass is m. */
static void test_tilted_axis(void)
{
    ig_robot_desc d = *ig_robot_find("test_1link");
    d.joints[0].axis[0] = 0.0;
    d.joints[0].axis[1] = 0.6;
    d.joints[0].axis[2] = 0.8;
    d.joints[0].origin_rpy_rad[0] = 0.3;
    d.joints[0].origin_rpy_rad[1] = -0.2;
    d.joints[0].origin_rpy_rad[2] = 0.5;
    d.joints[0].origin_xyz_m[2] = 0.25;
    for (int k = -3; k <= 3; k++) {
        double q = 0.9 * k;
        ig_rbd_model_d m;
        ig_rbd_state_d s;
        eval_d(&d, &q, &m, &s);
        /* tip relative to the joint origin, and the axis, in the base frame */
        double rel[3] = {s.point_pos_m[0][0], s.point_pos_m[0][1], s.point_pos_m[0][2] - 0.25};
        const double *a = s.joint_axis[0];
        double c[3] = {a[1] * rel[2] - a[2] * rel[1], a[2] * rel[0] - a[0] * rel[2], a[0] * rel[1] - a[1] * rel[0]};
        double c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        IG_CHECK_NEAR(sqrt(rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]), 0.5, 1e-15);
        IG_CHECK_NEAR(s.mass_matrix[0][0], 2.0 * c2, 1e-14);
        IG_CHECK_NEAR(ig_rbd_reflected_mass_along_d(&s, 0, c), 2.0, 1e-12);
        /* the axis in the base frame is R_origin (0, 0.6, 0.8), independent of q */
        IG_CHECK_NEAR(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], 1.0, 1e-15);
    }
}

static void test_panda_check_values(void)
{
    /* robots.md check values: ready pose q = (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4):
     * flange at about (0.307, 0.000, 0.590) m; with the hand the TCP 0.1034 m
     * further along the flange z, at z of about 0.487 m. */
    const double q[7] = {0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4};
    ig_rbd_model_d m, mh;
    ig_rbd_state_d s, sh;
    eval_d(ig_robot_find("panda"), q, &m, &s);
    eval_d(ig_robot_find("panda_hand"), q, &mh, &sh);
    IG_CHECK_STR(ig_robot_find("panda")->points[0].name, "flange");
    IG_CHECK_NEAR(s.point_pos_m[0][0], 0.307, 0.0005);
    IG_CHECK_NEAR(s.point_pos_m[0][1], 0.000, 0.0005);
    IG_CHECK_NEAR(s.point_pos_m[0][2], 0.590, 0.0005);
    IG_CHECK_NEAR(s.flange_pos_m[0], s.point_pos_m[0][0], 1e-15);
    IG_CHECK_STR(ig_robot_find("panda_hand")->points[0].name, "tcp");
    double d0 = sh.point_pos_m[0][0] - s.point_pos_m[0][0];
    double d1 = sh.point_pos_m[0][1] - s.point_pos_m[0][1];
    double d2 = sh.point_pos_m[0][2] - s.point_pos_m[0][2];
    IG_CHECK_NEAR(sqrt(d0 * d0 + d1 * d1 + d2 * d2), 0.1034, 1e-12);
    IG_CHECK_NEAR(sh.point_pos_m[0][2], 0.487, 0.0005);
    /* the hand adds mass: the TCP's worst mass and M's first entry grow */
    IG_CHECK_GT(sh.mass_matrix[0][0], s.mass_matrix[0][0]);
    /* float FK agrees */
    ig_rbd_model_f mf;
    ig_rbd_state_f sf;
    float qf[7];
    for (int i = 0; i < 7; i++) {
        qf[i] = (float)q[i];
    }
    IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, ig_robot_find("panda")), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_f(&mf, qf, &sf), IG_OK);
    for (int e = 0; e < 3; e++) {
        IG_CHECK_NEAR(sf.point_pos_m[0][e], s.point_pos_m[0][e], 2e-6);
    }
}

/* The hand inertial in the flange frame is robots.md's hand-frame inertial
 * (0.73 kg, COM (-0.01, 0, 0.03), diag(0.001, 0.0025, 0.0017)) turned by the
 * hand joint's rpy (0, 0, -pi/4) (franka_description). */
static void test_panda_hand_tool_rotation(void)
{
    const ig_robot_desc *d = ig_robot_find("panda_hand");
    double c = cos(-M_PI / 4), s = sin(-M_PI / 4);
    double a = 0.001, b = 0.0025;
    IG_CHECK(d->has_tool);
    IG_CHECK_NEAR(d->tool.mass_kg, 0.73, 0.0);
    IG_CHECK_NEAR(d->tool.com_m[0], c * -0.01, 1e-15);
    IG_CHECK_NEAR(d->tool.com_m[1], s * -0.01, 1e-15);
    IG_CHECK_NEAR(d->tool.com_m[2], 0.03, 1e-15);
    IG_CHECK_NEAR(d->tool.inertia_kgm2[0], c * c * a + s * s * b, 1e-15);
    IG_CHECK_NEAR(d->tool.inertia_kgm2[1], s * s * a + c * c * b, 1e-15);
    IG_CHECK_NEAR(d->tool.inertia_kgm2[3], c * s * (a - b), 1e-15);
    IG_CHECK_NEAR(d->tool.inertia_kgm2[2], 0.0017, 0.0);
}

static void test_registry(void)
{
    static const char *const names[] = {"panda", "panda_hand", "iiwa14", "ur5e", "test_1link", "test_2link",
                                        "test_kr6"};
    IG_CHECK_EQ_U(ig_robot_count(), 7u);
    for (size_t i = 0; i < 7; i++) {
        const ig_robot_desc *d = ig_robot_find(names[i]);
        IG_CHECK(d != NULL);
        IG_CHECK(d == ig_robot_at(i));
        IG_CHECK_STR(d->name, names[i]);
        ig_rbd_model_f mf;
        ig_rbd_model_d md;
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, d), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&md, d), IG_OK);
        for (int p = 0; p < d->n_points; p++) {
            for (int r = p + 1; r < d->n_points; r++) {
                IG_CHECK(strcmp(d->points[p].name, d->points[r].name) != 0);
            }
        }
        if (d->n_joints >= 6) {
            IG_CHECK_EQ_INT(d->n_points, 3); /* tool tip or flange, wrist, elbow */
        }
    }
    IG_CHECK(ig_robot_find("PANDA") == NULL);
    IG_CHECK(ig_robot_find("") == NULL);
    IG_CHECK(ig_robot_find(NULL) == NULL);
    IG_CHECK(ig_robot_at(7) == NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_1link_point_mass);
    IG_RUN(test_rotor_inertia_adds_to_the_diagonal);
    IG_RUN(test_kr6_is_67_kg);
    IG_RUN(test_2link_textbook);
    IG_RUN(test_prismatic_polar_arm);
    IG_RUN(test_tilted_axis);
    IG_RUN(test_panda_check_values);
    IG_RUN(test_panda_hand_tool_rotation);
    IG_RUN(test_registry);
    return ig_test_finish();
}

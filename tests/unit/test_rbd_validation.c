/* models/rbd input validation: descriptions, payloads, configurations and
 * query arguments are refused or answered on the heavy side. */
#include "models/core/ig_assert.h"
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <string.h>

#define CAP IG_RBD_MASS_CAP_KG

static ig_status init_copy(ig_robot_desc *d)
{
    ig_rbd_model_d m;
    return ig_rbd_model_init_d(&m, d);
}

static void test_description_checks(void)
{
    const ig_robot_desc *base = ig_robot_find("test_2link");
    ig_rbd_model_d m;
    ig_rbd_model_f mf;
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(NULL, base), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, NULL), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, NULL), IG_E_ARG);
    ig_robot_desc d;
#define MUTATE(stmt, expect)                        \
    do {                                            \
        d = *base;                                  \
        stmt;                                       \
        IG_CHECK_EQ_INT(init_copy(&d), (expect));   \
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, &d), (expect)); \
    } while (0)
    MUTATE((void)0, IG_OK);
    MUTATE(d.n_joints = 0, IG_E_CONFIG);
    MUTATE(d.n_joints = 8, IG_E_CONFIG);
    MUTATE(d.n_points = 0, IG_E_CONFIG);
    MUTATE(d.n_points = 5, IG_E_CONFIG);
    MUTATE(d.joints[1].type = (ig_joint_type)7, IG_E_CONFIG);
    MUTATE(d.joints[0].origin_xyz_m[1] = NAN, IG_E_NONFINITE);
    MUTATE(d.joints[0].origin_rpy_rad[2] = INFINITY, IG_E_NONFINITE);
    MUTATE(d.joints[1].link.mass_kg = NAN, IG_E_NONFINITE);
    MUTATE(d.joints[1].link.inertia_kgm2[4] = NAN, IG_E_NONFINITE);
    MUTATE(d.joints[0].pos_max = NAN, IG_E_NONFINITE);
    MUTATE(d.flange_xyz_m[0] = NAN, IG_E_NONFINITE);
    MUTATE(d.points[0].offset_m[0] = NAN, IG_E_NONFINITE);
    MUTATE(d.joints[1].link.mass_kg = -1.0, IG_E_CONFIG);
    MUTATE((d.joints[0].link.mass_kg = 0.0, d.joints[1].link.mass_kg = 0.0), IG_E_CONFIG); /* no mass at all */
    MUTATE(d.joints[1].link.inertia_kgm2[0] = 1.0, IG_E_CONFIG);  /* Ixx > Iyy + Izz: no such body */
    MUTATE(d.joints[1].link.inertia_kgm2[1] = -0.1, IG_E_CONFIG); /* negative moment */
    MUTATE(d.joints[1].link.inertia_kgm2[3] = 0.1, IG_E_CONFIG);  /* product too large: not PSD */
    MUTATE((d.joints[0].axis[0] = 0.0, d.joints[0].axis[2] = 0.0), IG_E_CONFIG);
    MUTATE(d.joints[0].axis[2] = 2.0, IG_E_CONFIG);
    MUTATE(d.joints[0].pos_min = d.joints[0].pos_max, IG_E_CONFIG);
    MUTATE(d.joints[0].vel_max = 0.0, IG_E_CONFIG);
    MUTATE(d.joints[0].rotor_inertia_kgm2 = -0.01, IG_E_CONFIG);
    MUTATE(d.points[1].radius_m = 0.0, IG_E_CONFIG);
    MUTATE(d.points[1].link = 2, IG_E_CONFIG);
    MUTATE((d.has_tool = true, d.tool.mass_kg = -0.5), IG_E_CONFIG);
    MUTATE((d.has_tool = true, d.tool.mass_kg = 0.5, d.tool.inertia_kgm2[0] = 1.0), IG_E_CONFIG);
#undef MUTATE
}

static void test_payload_checks_leave_the_model_unchanged(void)
{
    ig_rbd_model_d m;
    ig_rbd_state_d s0, s1;
    const double q[7] = {0.2, -0.5, 0.3, -1.5, 0.1, 1.2, 0.4};
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, ig_robot_find("panda")), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s0), IG_OK);
    ig_inertial bad[] = {
        {NAN, {0, 0, 0}, {0, 0, 0, 0, 0, 0}},
        {1.0, {0, NAN, 0}, {0, 0, 0, 0, 0, 0}},
        {-1.0, {0, 0, 0}, {0, 0, 0, 0, 0, 0}},
        {IG_RBD_PAYLOAD_MAX_KG * 1.01, {0, 0, 0}, {0, 0, 0, 0, 0, 0}},
        {1.0, {0, 0, 0}, {1.0, 0.1, 0.1, 0, 0, 0}},
    };
    const ig_status want[] = {IG_E_NONFINITE, IG_E_NONFINITE, IG_E_RANGE, IG_E_RANGE, IG_E_RANGE};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&m, &bad[i]), want[i]);
        IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s1), IG_OK);
        IG_CHECK(memcmp(s0.mass_matrix, s1.mass_matrix, sizeof s0.mass_matrix) == 0);
    }
    IG_CHECK_EQ_INT(ig_rbd_set_payload_d(NULL, NULL), IG_E_ARG);
    ig_inertial good = {2.0, {0, 0, 0.05}, {0.001, 0.001, 0.001, 0, 0, 0}};
    IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&m, &good), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s1), IG_OK);
    IG_CHECK_GT(s1.mass_matrix[0][0], s0.mass_matrix[0][0]);
    /* NULL removes it again */
    IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&m, NULL), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s1), IG_OK);
    for (int i = 0; i < 7; i++) {
        for (int j = 0; j < 7; j++) {
            IG_CHECK_NEAR(s1.mass_matrix[i][j], s0.mass_matrix[i][j], 1e-15);
        }
    }
}

static void test_update_refuses_bad_q(void)
{
    ig_rbd_model_f m;
    ig_rbd_state_f s;
    IG_CHECK_EQ_INT(ig_rbd_model_init_f(&m, ig_robot_find("panda")), IG_OK);
    float q[7] = {0.0f, -0.5f, 0.0f, -1.5f, 0.0f, 1.5f, 0.0f};
    IG_CHECK_EQ_INT(ig_rbd_update_f(&m, q, &s), IG_OK);
    IG_CHECK(s.valid);
    IG_CHECK_EQ_INT(ig_rbd_update_f(NULL, q, &s), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_update_f(&m, NULL, &s), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_update_f(&m, q, NULL), IG_E_ARG);
    q[3] = NAN;
    IG_CHECK_EQ_INT(ig_rbd_update_f(&m, q, &s), IG_E_NONFINITE);
    IG_CHECK(!s.valid);
    q[3] = 0.0f; /* above the Panda's joint 4 maximum, -0.0698 rad */
    IG_CHECK_EQ_INT(ig_rbd_update_f(&m, q, &s), IG_E_RANGE);
    q[3] = -1.5f;
    q[5] = -0.5f; /* below joint 6's minimum, -0.0175 rad */
    IG_CHECK_EQ_INT(ig_rbd_update_f(&m, q, &s), IG_E_RANGE);
    IG_CHECK(!s.valid);
    /* an invalid state answers heavy and records an assertion */
    float u[3] = {1.0f, 0.0f, 0.0f};
    ig_assert_reset();
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_f(&s, 0, u), (float)CAP);
    IG_CHECK_EQ_DBL(ig_rbd_worst_reflected_mass_f(&s, 0), (float)CAP);
    IG_CHECK(ig_assert_failed());
    float mc[9], eig[3], vec[9];
    IG_CHECK_EQ_INT(ig_rbd_reflected_mass_matrix_f(&s, 0, mc), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_reflected_mass_eig_f(&s, 0, eig, vec), IG_E_ARG);
    ig_assert_reset();
}

static void test_query_arguments(void)
{
    ig_rbd_model_d m;
    ig_rbd_state_d s;
    const double q[7] = {0.2, -0.5, 0.3, -1.5, 0.1, 1.2, 0.4};
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, ig_robot_find("panda")), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s), IG_OK);
    ig_assert_reset();
    const double zero[3] = {0, 0, 0}, tiny[3] = {1e-12, 0, 0}, nanu[3] = {NAN, 0, 0}, infu[3] = {INFINITY, 1, 0};
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, zero), CAP);
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, tiny), CAP);
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, nanu), CAP);
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, infu), CAP);
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, NULL), CAP);
    IG_CHECK(!ig_assert_failed()); /* a missing direction is data, not a bug */
    /* the length of u does not matter */
    const double u1[3] = {0.3, -0.2, 0.5}, u5[3] = {1.5, -1.0, 2.5};
    IG_CHECK_REL(ig_rbd_reflected_mass_along_d(&s, 0, u1), ig_rbd_reflected_mass_along_d(&s, 0, u5), 1e-14);
    /* a point index beyond the robot's is a programming error */
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 3, u1), CAP);
    IG_CHECK(ig_assert_failed());
    ig_assert_reset();
    IG_CHECK_EQ_DBL(ig_rbd_worst_reflected_mass_d(&s, 200), CAP);
    IG_CHECK(ig_assert_failed());
    ig_assert_reset();
    double v[3] = {9, 9, 9}, dq[7] = {1, 1, 1, 1, 1, 1, 1};
    ig_rbd_point_velocity_d(&s, 5, dq, v);
    IG_CHECK(ig_assert_failed());
    IG_CHECK_EQ_DBL(v[0], 0.0);
    IG_CHECK_EQ_DBL(v[2], 0.0);
    ig_assert_reset();
    double mc[9], eig[3], vec[9];
    IG_CHECK_EQ_INT(ig_rbd_reflected_mass_matrix_d(&s, 3, mc), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_reflected_mass_matrix_d(&s, 0, NULL), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_reflected_mass_eig_d(NULL, 0, eig, vec), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_rbd_reflected_mass_eig_d(&s, 0, eig, vec), IG_OK);
}

static void test_not_positive_definite_is_reported(void)
{
    /* a second link with no mass, no inertia and no rotor: M_22 = 0 */
    ig_robot_desc d = *ig_robot_find("test_2link");
    memset(&d.joints[1].link, 0, sizeof d.joints[1].link);
    ig_rbd_model_d m;
    ig_rbd_state_d s;
    ig_rbd_model_f mf;
    ig_rbd_state_f sf;
    const double q[2] = {0.3, 0.4};
    const float qf[2] = {0.3f, 0.4f};
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, &d), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s), IG_E_NOT_PD);
    IG_CHECK(!s.valid);
    IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, &d), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_f(&mf, qf, &sf), IG_E_NOT_PD);
    IG_CHECK(!sf.valid);
    ig_assert_reset();
    const double u[3] = {1, 0, 0};
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, u), CAP);
    ig_assert_reset();
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_description_checks);
    IG_RUN(test_payload_checks_leave_the_model_unchanged);
    IG_RUN(test_update_refuses_bad_q);
    IG_RUN(test_query_arguments);
    IG_RUN(test_not_positive_definite_is_reported);
    return ig_test_finish();
}

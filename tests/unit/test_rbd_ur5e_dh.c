/* The UR5e description against UR's published DH model, computed here
 * independently with standard DH forward kinematics (frame_i =
 * frame_{i-1} Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); joint i turns about
 * z_{i-1} through the origin of frame_{i-1}), with the link masses and COMs
 * of UR's DH page in the DH frames and the ur_description tensors in DH
 * axes (the values of robots.md, section 2.3). This checks the description's
 * re-expression of COMs and tensors into URDF-style joint frames: mass
 * matrix and flange position must agree to 1e-9. Also the iiwa 14's and
 * the UR5e's zero poses against their published link lengths. */
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <string.h>

#include "tests/unit/test_rbd_ref.h"

/* robots.md 2.3 (UR DH page; ur_description physical_parameters.yaml) */
static const double k_a[6] = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
static const double k_d[6] = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
static const double k_alpha[6] = {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};
static const double k_mass[6] = {3.761, 8.058, 2.846, 1.37, 1.3, 0.365};
static const double k_com[6][3] = {{0, -0.02561, 0.00193}, {0.2125, 0, 0.11336}, {0.15, 0, 0.0265},
                                   {0, -0.0018, 0.01634},  {0, 0.0018, 0.01634}, {0, 0, -0.001159}};
static const double k_inertia[6][6] = {
    {0.0070021, 0.0064809, 0.0065729, 7.3e-7, -1.053e-5, 4.9994e-4},
    {0.0150589, 0.3338809, 0.3324721, -5.4e-5, 5.63e-6, -1.81e-6},
    {0.0039963, 0.0787925, 0.0784851, -1.365e-5, 0.0013727, -6.6e-6},
    {0.0016549, 0.0013596, 0.0012628, -2.82e-6, -4.38e-6, 1.0157e-4},
    {0.0013562, 0.0012783, 0.0009661, -2.74e-6, 4.44e-6, -5.048e-5},
    {1.8694e-4, 1.8908e-4, 2.5756e-4, 6e-8, -1.7e-7, -9.2e-7},
};

static void dh_mass_matrix(const double q[6], double mm[IG_MAX_JOINTS][IG_MAX_JOINTS], double flange[3])
{
    double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, p[3] = {0, 0, 0};
    double z[6][3], o[6][3], c[6][3], iw[6][9];
    for (int i = 0; i < 6; i++) {
        memcpy(z[i], (double[3]){r[2], r[5], r[8]}, sizeof z[i]);
        memcpy(o[i], p, sizeof o[i]);
        double ct = cos(q[i]), st = sin(q[i]), ca = cos(k_alpha[i]), sa = sin(k_alpha[i]);
        /* standard DH transform A_i */
        double a[9] = {ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca};
        double ap[3] = {k_a[i] * ct, k_a[i] * st, k_d[i]};
        double rn[9], dp[3];
        ref_mat_mul(r, a, rn);
        ref_mat_vec(r, ap, dp);
        for (int e = 0; e < 3; e++) {
            p[e] += dp[e];
        }
        memcpy(r, rn, sizeof r);
        double cc[3], i9[9];
        ref_mat_vec(r, k_com[i], cc);
        for (int e = 0; e < 3; e++) {
            c[i][e] = p[e] + cc[e];
        }
        ref_inertia9(k_inertia[i], i9);
        ref_rotate_inertia(r, i9, iw[i]);
    }
    memcpy(flange, p, sizeof(double) * 3);
    memset(mm, 0, sizeof(double) * IG_MAX_JOINTS * IG_MAX_JOINTS);
    for (int b = 0; b < 6; b++) {
        double jv[3][6] = {{0}}, jw[3][6] = {{0}};
        for (int j = 0; j <= b; j++) {
            double rel[3] = {c[b][0] - o[j][0], c[b][1] - o[j][1], c[b][2] - o[j][2]}, col[3];
            ref_cross(z[j], rel, col);
            for (int e = 0; e < 3; e++) {
                jv[e][j] = col[e];
                jw[e][j] = z[j][e];
            }
        }
        for (int r2 = 0; r2 < 6; r2++) {
            for (int c2 = 0; c2 < 6; c2++) {
                double lin = 0, ang = 0;
                for (int e = 0; e < 3; e++) {
                    lin += jv[e][r2] * jv[e][c2];
                    for (int f = 0; f < 3; f++) {
                        ang += jw[e][r2] * iw[b][e * 3 + f] * jw[f][c2];
                    }
                }
                mm[r2][c2] += k_mass[b] * lin + ang;
            }
        }
    }
}

static void test_ur5e_matches_dh_model(void)
{
    ig_rbd_model_d m;
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, ig_robot_find("ur5e")), IG_OK);
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 5150u);
    double worst = 0.0, worst_pos = 0.0;
    for (int k = 0; k < 300; k++) {
        double q[6], mm[IG_MAX_JOINTS][IG_MAX_JOINTS], fl[3];
        ref_random_q(ig_robot_find("ur5e"), &rng, q);
        dh_mass_matrix(q, mm, fl);
        ig_rbd_state_d s;
        IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s), IG_OK);
        for (int i = 0; i < 6; i++) {
            for (int j = 0; j < 6; j++) {
                worst = fmax(worst, fabs(s.mass_matrix[i][j] - mm[i][j]));
            }
        }
        for (int e = 0; e < 3; e++) {
            worst_pos = fmax(worst_pos, fabs(s.flange_pos_m[e] - fl[e]));
        }
    }
    IG_CHECK_LE(worst, 1e-9);
    IG_CHECK_LE(worst_pos, 1e-12);
}

static void test_zero_poses(void)
{
    /* UR5e at q = 0 (DH): flange at (a2 + a3, -(d4 + d6), d1 - d5) */
    double q[7] = {0};
    ig_rbd_model_d m;
    ig_rbd_state_d s;
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, ig_robot_find("ur5e")), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s), IG_OK);
    IG_CHECK_NEAR(s.flange_pos_m[0], -0.425 - 0.3922, 1e-12);
    IG_CHECK_NEAR(s.flange_pos_m[1], -(0.1333 + 0.0996), 1e-12);
    IG_CHECK_NEAR(s.flange_pos_m[2], 0.1625 - 0.0997, 1e-12);
    /* iiwa 14 stretched up: 0.36 + 0.42 + 0.4 + 0.126 m (robots.md 2.2 offsets) */
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, ig_robot_find("iiwa14")), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s), IG_OK);
    IG_CHECK_NEAR(s.flange_pos_m[0], 0.0, 1e-12);
    IG_CHECK_NEAR(s.flange_pos_m[1], 0.0, 1e-12);
    IG_CHECK_NEAR(s.flange_pos_m[2], 0.1575 + 0.2025 + 0.2045 + 0.2155 + 0.1845 + 0.2155 + 0.081 + 0.045, 1e-12);
    /* stretched up, the flange can only move sideways: the vertical is capped */
    const double up[3] = {0, 0, 1};
    IG_CHECK_EQ_DBL(ig_rbd_reflected_mass_along_d(&s, 0, up), IG_RBD_MASS_CAP_KG);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_ur5e_matches_dh_model);
    IG_RUN(test_zero_poses);
    return ig_test_finish();
}

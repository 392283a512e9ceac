/* models/rbd against independent computations (double precision):
 *  - the CRBA mass matrix vs sum_i m_i J_i^T J_i + J_wi^T I_i J_wi
 *    (tests/unit/test_rbd_ref.h: own FK with libm, Rodrigues about the
 *    described axis, tool/payload as separate bodies), to 1e-9;
 *  - the kinetic energy 0.5 dq^T M dq vs a sum over link velocities
 *    propagated from the base, to 1e-9, and vs link velocities obtained by
 *    finite differences of the positions and orientations;
 *  - the point Jacobians vs central finite differences of the point FK;
 *  - point positions vs the reference FK;
 *  - reflected mass along u vs 1/(u^T (J M^-1 J^T) u) from the reference,
 *    M_c vs the explicit (cofactor) 3x3 inverse, the eigenvalues and the
 *    worst-direction mass vs the closed-form eigenvalues. */
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>

#include "tests/unit/test_rbd_ref.h"

#define CONFIGS_PER_ROBOT 300

static const ig_inertial k_payload = {1.25, {0.01, -0.02, 0.05}, {0.004, 0.003, 0.002, 0.0002, -0.0001, 0.00015}};

static void check_robot(const ig_robot_desc *d, const ig_inertial *payload, uint64_t seed)
{
    ig_rbd_model_d m;
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, d), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&m, payload), IG_OK);
    ig_test_rng rng;
    ig_test_rng_seed(&rng, seed);
    double worst_m = 0.0, worst_ke = 0.0, worst_pos = 0.0, worst_mu = 0.0, worst_mc = 0.0;
    int compared_mc = 0;
    for (int c = 0; c < CONFIGS_PER_ROBOT; c++) {
        double q[IG_MAX_JOINTS], dq[IG_MAX_JOINTS];
        ref_random_q(d, &rng, q);
        for (int i = 0; i < d->n_joints; i++) {
            dq[i] = ig_test_rng_uniform(&rng, -d->joints[i].vel_max, d->joints[i].vel_max);
        }
        ig_rbd_state_d s;
        if (!IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s), IG_OK)) {
            return;
        }
        ref_kin k;
        double mm[IG_MAX_JOINTS][IG_MAX_JOINTS], minv[IG_MAX_JOINTS][IG_MAX_JOINTS];
        ref_fk(d, q, payload, &k);
        ref_mass_matrix(d, &k, mm);
        IG_CHECK(ref_inverse(d->n_joints, mm, minv));
        double ke_lib = 0.0;
        for (int i = 0; i < d->n_joints; i++) {
            for (int j = 0; j < d->n_joints; j++) {
                worst_m = fmax(worst_m, fabs(s.mass_matrix[i][j] - mm[i][j]));
                ke_lib += 0.5 * dq[i] * s.mass_matrix[i][j] * dq[j];
            }
        }
        double ke_ref = ref_kinetic_energy(d, &k, dq);
        worst_ke = fmax(worst_ke, fabs(ke_lib - ke_ref) / fmax(1.0, ke_ref));
        for (int p = 0; p < d->n_points; p++) {
            double jv[3][IG_MAX_JOINTS], jw[3][IG_MAX_JOINTS], a[9];
            for (int e = 0; e < 3; e++) {
                worst_pos = fmax(worst_pos, fabs(s.point_pos_m[p][e] - k.point[p][e]));
            }
            ref_jacobian(d, &k, k.point[p], k.point_link[p], jv, jw);
            ref_lambda_inv(d->n_joints, jv, minv, a);
            double u[3] = {ig_test_rng_uniform(&rng, -1, 1), ig_test_rng_uniform(&rng, -1, 1),
                           ig_test_rng_uniform(&rng, -1, 1)};
            double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
            double au[3];
            ref_mat_vec(a, u, au);
            double quad = (u[0] * au[0] + u[1] * au[1] + u[2] * au[2]) / uu;
            double mu_lib = ig_rbd_reflected_mass_along_d(&s, (uint8_t)p, u);
            if (quad > 1.0 / IG_RBD_MASS_CAP_KG) {
                worst_mu = fmax(worst_mu, fabs(mu_lib - 1.0 / quad) * quad);
            } else {
                IG_CHECK_EQ_DBL(mu_lib, IG_RBD_MASS_CAP_KG);
            }
            double ev[3];
            ref_eig3(a, ev);
            double worst_lib = ig_rbd_worst_reflected_mass_d(&s, (uint8_t)p);
            if (ev[0] > 1.0 / IG_RBD_MASS_CAP_KG) {
                /* never lighter than the exact worst mass, at most 1e-3 heavier */
                IG_CHECK_GE(worst_lib, (1.0 / ev[0]) * (1.0 - 1e-9));
                IG_CHECK_LE(worst_lib, (1.0 / ev[0]) * (1.0 + 1e-3));
                IG_CHECK_GE(worst_lib, mu_lib * (1.0 - 1e-9));
            } else {
                IG_CHECK_EQ_DBL(worst_lib, IG_RBD_MASS_CAP_KG);
            }
            if (ev[0] > 1e-3) { /* every direction below 1000 kg: M_c is the exact inverse */
                double mc_ref[9], mc[9], eig[3], vec[9];
                ref_inverse3(a, mc_ref);
                IG_CHECK_EQ_INT(ig_rbd_reflected_mass_matrix_d(&s, (uint8_t)p, mc), IG_OK);
                IG_CHECK_EQ_INT(ig_rbd_reflected_mass_eig_d(&s, (uint8_t)p, eig, vec), IG_OK);
                double scale = 1.0 / ev[0];
                for (int e = 0; e < 9; e++) {
                    worst_mc = fmax(worst_mc, fabs(mc[e] - mc_ref[e]) / scale);
                }
                for (int e = 0; e < 3; e++) {
                    worst_mc = fmax(worst_mc, fabs(eig[e] - 1.0 / ev[2 - e]) / scale);
                }
                compared_mc++;
            }
        }
    }
    printf("  %s%s: max |M - M_ref| = %.3g kg m^2, KE rel %.3g, pos %.3g m, m_u rel %.3g, M_c rel %.3g (%d points)\n",
           d->name, payload ? " +payload" : "", worst_m, worst_ke, worst_pos, worst_mu, worst_mc, compared_mc);
    IG_CHECK_LE(worst_m, 1e-9);
    IG_CHECK_LE(worst_ke, 1e-9);
    IG_CHECK_LE(worst_pos, 1e-12);
    IG_CHECK_LE(worst_mu, 1e-9);
    IG_CHECK_LE(worst_mc, 1e-9);
    if (d->n_joints >= 6) { /* the planar test arms are rank 2 at most: M_c is always capped in z */
        IG_CHECK_GT(compared_mc, CONFIGS_PER_ROBOT / 4);
    }
}

static void test_mass_matrix_energy_and_reflected_mass_all_robots(void)
{
    ig_robot_desc mixed = ref_mixed_robot();
    check_robot(&mixed, NULL, 3000u);
    check_robot(&mixed, &k_payload, 3001u);
    for (size_t r = 0; r < ig_robot_count(); r++) {
        check_robot(ig_robot_at(r), NULL, 1000u + r);
        check_robot(ig_robot_at(r), &k_payload, 2000u + r);
    }
}

/* The Jacobian against central finite differences of the model's own point
 * FK, and the kinetic energy against link velocities from finite
 * differences of the reference FK (positions and orientations). */
static void test_finite_differences(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 77u);
    const double h = 1e-6;
    double worst_j = 0.0, worst_ke = 0.0;
    for (size_t r = 0; r < ig_robot_count(); r++) {
        const ig_robot_desc *d = ig_robot_at(r);
        ig_rbd_model_d m;
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m, d), IG_OK);
        for (int c = 0; c < 50; c++) {
            double q[IG_MAX_JOINTS], dq[IG_MAX_JOINTS], qp[IG_MAX_JOINTS], qm[IG_MAX_JOINTS];
            ref_random_q(d, &rng, q);
            for (int i = 0; i < d->n_joints; i++) {
                /* keep q +- h inside the limits */
                q[i] = fmin(fmax(q[i], d->joints[i].pos_min + 2 * h), d->joints[i].pos_max - 2 * h);
                dq[i] = ig_test_rng_uniform(&rng, -1.0, 1.0);
            }
            ig_rbd_state_d s, sp, sm;
            IG_CHECK_EQ_INT(ig_rbd_update_d(&m, q, &s), IG_OK);
            for (int j = 0; j < d->n_joints; j++) {
                for (int i = 0; i < d->n_joints; i++) {
                    qp[i] = q[i] + ((i == j) ? h : 0.0);
                    qm[i] = q[i] - ((i == j) ? h : 0.0);
                }
                IG_CHECK_EQ_INT(ig_rbd_update_d(&m, qp, &sp), IG_OK);
                IG_CHECK_EQ_INT(ig_rbd_update_d(&m, qm, &sm), IG_OK);
                for (int p = 0; p < d->n_points; p++) {
                    for (int e = 0; e < 3; e++) {
                        double fd = (sp.point_pos_m[p][e] - sm.point_pos_m[p][e]) / (2 * h);
                        worst_j = fmax(worst_j, fabs(fd - s.point_jv[p][e][j]));
                    }
                }
            }
            /* KE from finite-differenced body motion */
            ref_kin kp, km;
            for (int i = 0; i < d->n_joints; i++) {
                qp[i] = q[i] + h * dq[i];
                qm[i] = q[i] - h * dq[i];
            }
            ref_fk(d, qp, NULL, &kp);
            ref_fk(d, qm, NULL, &km);
            double ke_fd = 0.0;
            for (int b = 0; b < kp.n_bodies; b++) {
                double v[3], w[3], rd[9], rt[9], wm[9];
                for (int e = 0; e < 3; e++) {
                    v[e] = (kp.body_c[b][e] - km.body_c[b][e]) / (2 * h);
                }
                /* [w]x = dR/dt R^T, R at the midpoint approximated by the mean */
                for (int e = 0; e < 9; e++) {
                    rd[e] = (kp.body_rot[b][e] - km.body_rot[b][e]) / (2 * h);
                }
                for (int a = 0; a < 3; a++) {
                    for (int e = 0; e < 3; e++) {
                        rt[a * 3 + e] = 0.5 * (kp.body_rot[b][e * 3 + a] + km.body_rot[b][e * 3 + a]);
                    }
                }
                ref_mat_mul(rd, rt, wm);
                w[0] = 0.5 * (wm[7] - wm[5]);
                w[1] = 0.5 * (wm[2] - wm[6]);
                w[2] = 0.5 * (wm[3] - wm[1]);
                double iw[3];
                ref_mat_vec(kp.body_i[b], w, iw);
                ke_fd += 0.5 * kp.body_m[b] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
                         0.5 * (w[0] * iw[0] + w[1] * iw[1] + w[2] * iw[2]);
            }
            for (int i = 0; i < d->n_joints; i++) {
                ke_fd += 0.5 * d->joints[i].rotor_inertia_kgm2 * dq[i] * dq[i];
            }
            double ke_lib = 0.0;
            for (int i = 0; i < d->n_joints; i++) {
                for (int j = 0; j < d->n_joints; j++) {
                    ke_lib += 0.5 * dq[i] * s.mass_matrix[i][j] * dq[j];
                }
            }
            worst_ke = fmax(worst_ke, fabs(ke_fd - ke_lib) / fmax(ke_lib, 1e-3));
        }
    }
    printf("  finite differences: Jacobian max err %.3g m/rad, KE rel err %.3g\n", worst_j, worst_ke);
    IG_CHECK_LE(worst_j, 1e-7);
    IG_CHECK_LE(worst_ke, 1e-6);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_mass_matrix_energy_and_reflected_mass_all_robots);
    IG_RUN(test_finite_differences);
    return ig_test_finish();
}

/* Property tests of models/rbd over random configurations within the
 * limits (seeded, reproducible), every shipped robot, both precisions:
 *  - M(q) is symmetric and positive definite (own LDL^T in the test, and
 *    ig_rbd_update's Cholesky succeeds);
 *  - the reflected mass is invariant to the sign of u;
 *  - adding payload never reduces the reflected mass (along random
 *    directions and in the worst direction), nor does a heavier payload
 *    compared to a lighter one. */
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>

#include "tests/unit/test_rbd_ref.h"

#define CONFIGS 2000

static void random_unit(ig_test_rng *rng, double u[3])
{
    double n;
    do {
        for (int e = 0; e < 3; e++) {
            u[e] = ig_test_rng_uniform(rng, -1.0, 1.0);
        }
        n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    } while (n < 0.1 || n > 1.0);
    for (int e = 0; e < 3; e++) {
        u[e] /= n;
    }
}

/* A physical random payload: a solid box of random size and mass, its COM
 * offset from the flange, axes rotated by a random rotation. */
static ig_inertial random_payload(ig_test_rng *rng, double mass_lo, double mass_hi)
{
    ig_inertial p;
    p.mass_kg = ig_test_rng_uniform(rng, mass_lo, mass_hi);
    for (int e = 0; e < 3; e++) {
        p.com_m[e] = ig_test_rng_uniform(rng, -0.08, 0.08);
    }
    p.com_m[2] = fabs(p.com_m[2]);
    double a = ig_test_rng_uniform(rng, 0.02, 0.2), b = ig_test_rng_uniform(rng, 0.02, 0.2),
           c = ig_test_rng_uniform(rng, 0.02, 0.2);
    double i9[9] = {p.mass_kg * (b * b + c * c) / 12, 0, 0, 0, p.mass_kg * (a * a + c * c) / 12, 0, 0, 0,
                    p.mass_kg * (a * a + b * b) / 12};
    double rpy[3] = {ig_test_rng_uniform(rng, -3, 3), ig_test_rng_uniform(rng, -1.5, 1.5),
                     ig_test_rng_uniform(rng, -3, 3)};
    double r[9], o[9];
    ref_rpy(rpy, r);
    ref_rotate_inertia(r, i9, o);
    p.inertia_kgm2[0] = o[0];
    p.inertia_kgm2[1] = o[4];
    p.inertia_kgm2[2] = o[8];
    p.inertia_kgm2[3] = 0.5 * (o[1] + o[3]);
    p.inertia_kgm2[4] = 0.5 * (o[2] + o[6]);
    p.inertia_kgm2[5] = 0.5 * (o[5] + o[7]);
    return p;
}

/* LDL^T without pivoting; true when every pivot is positive. */
static int is_pd(int n, double a[IG_MAX_JOINTS][IG_MAX_JOINTS], double *min_pivot_rel)
{
    double l[IG_MAX_JOINTS][IG_MAX_JOINTS] = {{0}}, dd[IG_MAX_JOINTS];
    *min_pivot_rel = 1e300;
    for (int j = 0; j < n; j++) {
        double s = a[j][j];
        for (int k = 0; k < j; k++) {
            s -= l[j][k] * l[j][k] * dd[k];
        }
        dd[j] = s;
        *min_pivot_rel = fmin(*min_pivot_rel, s / a[j][j]);
        if (!(s > 0.0)) {
            return 0;
        }
        for (int i = j + 1; i < n; i++) {
            double t = a[i][j];
            for (int k = 0; k < j; k++) {
                t -= l[i][k] * l[j][k] * dd[k];
            }
            l[i][j] = t / s;
        }
    }
    return 1;
}

static void test_mass_matrix_spd_within_limits(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 4242u);
    for (size_t r = 0; r < ig_robot_count(); r++) {
        const ig_robot_desc *d = ig_robot_at(r);
        ig_rbd_model_d md;
        ig_rbd_model_f mf;
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&md, d), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, d), IG_OK);
        int bad = 0, asym = 0, bad_f = 0;
        double worst_pivot = 1e300;
        for (int c = 0; c < CONFIGS; c++) {
            double q[IG_MAX_JOINTS];
            float qf[IG_MAX_JOINTS];
            ref_random_q(d, &rng, q);
            /* include the limits themselves every 10th configuration */
            if (c % 10 == 0) {
                for (int i = 0; i < d->n_joints; i++) {
                    q[i] = ((c / 10 + i) % 2 == 0) ? d->joints[i].pos_min : d->joints[i].pos_max;
                }
            }
            for (int i = 0; i < d->n_joints; i++) {
                qf[i] = (float)q[i]; /* rounding is monotonic: inside the float model's limits */
            }
            ig_rbd_state_d s;
            ig_rbd_state_f sf;
            bad += (ig_rbd_update_d(&md, q, &s) != IG_OK);
            bad_f += (ig_rbd_update_f(&mf, qf, &sf) != IG_OK);
            double mm[IG_MAX_JOINTS][IG_MAX_JOINTS];
            for (int i = 0; i < d->n_joints; i++) {
                for (int j = 0; j < d->n_joints; j++) {
                    mm[i][j] = s.mass_matrix[i][j];
                    asym += (s.mass_matrix[i][j] != s.mass_matrix[j][i]);
                    asym += (sf.mass_matrix[i][j] != sf.mass_matrix[j][i]);
                }
            }
            double piv;
            bad += !is_pd(d->n_joints, mm, &piv);
            worst_pivot = fmin(worst_pivot, piv);
        }
        printf("  %-11s M SPD in %d configurations, smallest relative LDL pivot %.3g\n", d->name, CONFIGS, worst_pivot);
        IG_CHECK_EQ_INT(bad, 0);
        IG_CHECK_EQ_INT(bad_f, 0);
        IG_CHECK_EQ_INT(asym, 0);
    }
}

static void test_sign_of_u_does_not_matter(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 99u);
    for (size_t r = 0; r < ig_robot_count(); r++) {
        const ig_robot_desc *d = ig_robot_at(r);
        ig_rbd_model_d md;
        ig_rbd_model_f mf;
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&md, d), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, d), IG_OK);
        int differ = 0;
        for (int c = 0; c < 500; c++) {
            double q[IG_MAX_JOINTS];
            float qf[IG_MAX_JOINTS];
            ref_random_q(d, &rng, q);
            for (int i = 0; i < d->n_joints; i++) {
                qf[i] = (float)q[i];
            }
            ig_rbd_state_d s;
            ig_rbd_state_f sf;
            IG_CHECK_EQ_INT(ig_rbd_update_d(&md, q, &s), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_f(&mf, qf, &sf), IG_OK);
            for (int p = 0; p < d->n_points; p++) {
                double u[3], un[3];
                random_unit(&rng, u);
                for (int e = 0; e < 3; e++) {
                    un[e] = -u[e];
                }
                float uf[3] = {(float)u[0], (float)u[1], (float)u[2]}, unf[3] = {-uf[0], -uf[1], -uf[2]};
                differ += ig_rbd_reflected_mass_along_d(&s, (uint8_t)p, u) !=
                          ig_rbd_reflected_mass_along_d(&s, (uint8_t)p, un);
                differ += ig_rbd_reflected_mass_along_f(&sf, (uint8_t)p, uf) !=
                          ig_rbd_reflected_mass_along_f(&sf, (uint8_t)p, unf);
            }
        }
        IG_CHECK_EQ_INT(differ, 0);
    }
}

static void test_payload_never_reduces_reflected_mass(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 31337u);
    for (size_t r = 0; r < ig_robot_count(); r++) {
        const ig_robot_desc *d = ig_robot_at(r);
        ig_rbd_model_d m0, m1, m2;
        ig_rbd_model_f f0, f1;
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&m0, d), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_model_init_f(&f0, d), IG_OK);
        int lighter = 0, lighter_f = 0, lighter_worst = 0;
        long samples = 0;
        double min_gain = 1e300;
        for (int c = 0; c < 400; c++) {
            double q[IG_MAX_JOINTS];
            float qf[IG_MAX_JOINTS];
            ref_random_q(d, &rng, q);
            for (int i = 0; i < d->n_joints; i++) {
                qf[i] = (float)q[i];
            }
            ig_inertial p1 = random_payload(&rng, 0.05, 5.0);
            ig_inertial p2 = p1;
            p2.mass_kg *= 1.5; /* the same body, heavier */
            for (int e = 0; e < 6; e++) {
                p2.inertia_kgm2[e] *= 1.5;
            }
            m1 = m0;
            m2 = m0;
            f1 = f0;
            IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&m1, &p1), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&m2, &p2), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_set_payload_f(&f1, &p1), IG_OK);
            ig_rbd_state_d s0, s1, s2;
            ig_rbd_state_f t0, t1;
            IG_CHECK_EQ_INT(ig_rbd_update_d(&m0, q, &s0), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_d(&m1, q, &s1), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_d(&m2, q, &s2), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_f(&f0, qf, &t0), IG_OK);
            IG_CHECK_EQ_INT(ig_rbd_update_f(&f1, qf, &t1), IG_OK);
            for (int p = 0; p < d->n_points; p++) {
                for (int k = 0; k < 4; k++) {
                    double u[3];
                    random_unit(&rng, u);
                    float uf[3] = {(float)u[0], (float)u[1], (float)u[2]};
                    double a0 = ig_rbd_reflected_mass_along_d(&s0, (uint8_t)p, u);
                    double a1 = ig_rbd_reflected_mass_along_d(&s1, (uint8_t)p, u);
                    double a2 = ig_rbd_reflected_mass_along_d(&s2, (uint8_t)p, u);
                    /* exact in real arithmetic; allow double rounding only */
                    lighter += (a1 < a0 * (1.0 - 1e-12)) + (a2 < a1 * (1.0 - 1e-12));
                    if (a0 < IG_RBD_MASS_CAP_KG) {
                        min_gain = fmin(min_gain, a1 / a0);
                    }
                    /* float: within its rounding bound (measured in
                     * test_rbd_float_vs_double, covered by the margin) */
                    double b0 = (double)ig_rbd_reflected_mass_along_f(&t0, (uint8_t)p, uf);
                    double b1 = (double)ig_rbd_reflected_mass_along_f(&t1, (uint8_t)p, uf);
                    lighter_f += (b1 < b0 * (1.0 - 4e-4));
                    samples++;
                }
                double w0 = ig_rbd_worst_reflected_mass_d(&s0, (uint8_t)p);
                double w1 = ig_rbd_worst_reflected_mass_d(&s1, (uint8_t)p);
                lighter_worst += (w1 < w0 * (1.0 - 1e-9));
            }
        }
        printf("  %-11s payload: %ld directions, smallest ratio with/without %.12f\n", d->name, samples, min_gain);
        IG_CHECK_EQ_INT(lighter, 0);
        IG_CHECK_EQ_INT(lighter_f, 0);
        IG_CHECK_EQ_INT(lighter_worst, 0);
        IG_CHECK_GE(min_gain, 1.0 - 1e-12);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_mass_matrix_spd_within_limits);
    IG_RUN(test_sign_of_u_does_not_matter);
    IG_RUN(test_payload_never_reduces_reflected_mass);
    return ig_test_finish();
}

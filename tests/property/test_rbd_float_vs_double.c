/* Single against double precision, 10,000 random configurations per
 * shipped robot plus configurations at and near singularities.
 *
 * Reported (printed): the relative error of the raw float reflected mass
 * (float quadratic form u^T Lambda_v^-1 u, no margin) against the double
 * one, and the absolute error of the quadratic form beyond the relative
 * margin. Checked:
 *  - the float rounding error of the quadratic form stays inside the bound
 *    the float margins assume (|q_f - q_d| <= REL q_d + ABS, with the
 *    margins of ig_rbd.h), with a safety factor of 4 on the relative part;
 *  - the float reflected mass along u, the float worst-direction mass and
 *    every float M_c eigenvalue are never lighter than the double ones. */
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>

#include "tests/unit/test_rbd_ref.h"

#define CONFIGS 10000

typedef struct {
    double max_rel_mass; /* raw float vs double, masses below the cap */
    double max_rel_q;    /* |q_f - q_d| / q_d */
    double max_excess;   /* max(|q_f - q_d| - REL q_d / 4, 0)  (1/kg) */
    long lighter;        /* float (margined) lighter than double */
    long samples;
} fvd_stats;

static double quad_d(const double a6[6], const double u[3])
{
    return a6[0] * u[0] * u[0] + a6[1] * u[1] * u[1] + a6[2] * u[2] * u[2] +
           2.0 * (a6[3] * u[0] * u[1] + a6[4] * u[0] * u[2] + a6[5] * u[1] * u[2]);
}

static void compare_at(const ig_rbd_model_f *mf, const ig_rbd_model_d *md, const float *qf, const double *dirs,
                       int ndirs, fvd_stats *st)
{
    double qd[IG_MAX_JOINTS];
    for (int i = 0; i < md->n_joints; i++) {
        qd[i] = (double)qf[i]; /* the same configuration, as the firmware receives it */
    }
    ig_rbd_state_f sf;
    ig_rbd_state_d sd;
    if (!IG_CHECK_EQ_INT(ig_rbd_update_f(mf, qf, &sf), IG_OK) || !IG_CHECK_EQ_INT(ig_rbd_update_d(md, qd, &sd), IG_OK)) {
        return;
    }
    for (int p = 0; p < md->n_points; p++) {
        double lf[6];
        for (int e = 0; e < 6; e++) {
            lf[e] = (double)sf.lambda_inv[p][e];
        }
        for (int k = 0; k < ndirs; k++) {
            const double *u = &dirs[3 * k];
            double nu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            double un[3] = {u[0] / nu, u[1] / nu, u[2] / nu};
            float uf[3] = {(float)un[0], (float)un[1], (float)un[2]};
            double uff[3] = {(double)uf[0], (double)uf[1], (double)uf[2]};
            double qdd = quad_d(sd.lambda_inv[p], uff);
            double qff = quad_d(lf, uff);
            double err = fabs(qff - qdd);
            st->max_excess = fmax(st->max_excess, err - (IG_RBD_FLOAT_REL_MARGIN / 4.0) * qdd);
            if (qdd > 1.0 / IG_RBD_MASS_CAP_KG) {
                st->max_rel_q = fmax(st->max_rel_q, err / qdd);
                st->max_rel_mass = fmax(st->max_rel_mass, fabs(1.0 / qff - 1.0 / qdd) * qdd);
            }
            double m_f = (double)ig_rbd_reflected_mass_along_f(&sf, (uint8_t)p, uf);
            double m_d = ig_rbd_reflected_mass_along_d(&sd, (uint8_t)p, uff);
            st->lighter += (m_f < m_d) ? 1 : 0;
            st->samples++;
        }
        double w_f = (double)ig_rbd_worst_reflected_mass_f(&sf, (uint8_t)p);
        double w_d = ig_rbd_worst_reflected_mass_d(&sd, (uint8_t)p);
        st->lighter += (w_f < w_d) ? 1 : 0;
        float ef[3], vf[9];
        double ed[3], vd[9];
        IG_CHECK_EQ_INT(ig_rbd_reflected_mass_eig_f(&sf, (uint8_t)p, ef, vf), IG_OK);
        IG_CHECK_EQ_INT(ig_rbd_reflected_mass_eig_d(&sd, (uint8_t)p, ed, vd), IG_OK);
        for (int e = 0; e < 3; e++) {
            st->lighter += ((double)ef[e] < ed[e] * (1.0 - 1e-9)) ? 1 : 0;
        }
        st->samples += 4;
    }
}

static void random_dirs(ig_test_rng *rng, const ig_rbd_model_d *md, const double *q, double *dirs, int *ndirs)
{
    int n = 0;
    for (int k = 0; k < 3; k++) {
        double u[3];
        do {
            for (int e = 0; e < 3; e++) {
                u[e] = ig_test_rng_uniform(rng, -1.0, 1.0);
            }
        } while (u[0] * u[0] + u[1] * u[1] + u[2] * u[2] < 1e-4);
        for (int e = 0; e < 3; e++) {
            dirs[3 * n + e] = u[e];
        }
        n++;
    }
    /* the axes: the directions a planar arm's z, and nearly singular ones */
    static const double axes[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int k = 0; k < 3; k++) {
        for (int e = 0; e < 3; e++) {
            dirs[3 * n + e] = axes[3 * k + e];
        }
        n++;
    }
    (void)md;
    (void)q;
    *ndirs = n;
}

static void run_robot(const ig_robot_desc *d, uint64_t seed, const double (*special)[IG_MAX_JOINTS], int n_special)
{
    ig_rbd_model_f mf;
    ig_rbd_model_d md;
    IG_CHECK_EQ_INT(ig_rbd_model_init_f(&mf, d), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&md, d), IG_OK);
    ig_test_rng rng;
    ig_test_rng_seed(&rng, seed);
    fvd_stats st = {0};
    double dirs[3 * 8];
    int ndirs;
    for (int c = 0; c < CONFIGS + n_special * 20; c++) {
        double q[IG_MAX_JOINTS];
        float qf[IG_MAX_JOINTS];
        if (c < CONFIGS) {
            ref_random_q(d, &rng, q);
        } else {
            /* at and around a singular configuration (within 1e-3 rad) */
            int sidx = (c - CONFIGS) / 20;
            double spread = ((c - CONFIGS) % 20 == 0) ? 0.0 : 1e-3;
            for (int i = 0; i < d->n_joints; i++) {
                q[i] = special[sidx][i] + ig_test_rng_uniform(&rng, -spread, spread);
                q[i] = fmin(fmax(q[i], d->joints[i].pos_min), d->joints[i].pos_max);
            }
        }
        for (int i = 0; i < d->n_joints; i++) {
            qf[i] = (float)q[i];
            if ((double)qf[i] < d->joints[i].pos_min || (double)qf[i] > d->joints[i].pos_max) {
                qf[i] = (float)(0.5 * (d->joints[i].pos_min + d->joints[i].pos_max));
            }
        }
        random_dirs(&rng, &md, q, dirs, &ndirs);
        compare_at(&mf, &md, qf, dirs, ndirs, &st);
    }
    printf("  %-11s raw float reflected mass rel err max %.3g, quad form rel err max %.3g, "
           "abs excess %.3g 1/kg, float lighter %ld of %ld\n",
           d->name, st.max_rel_mass, st.max_rel_q, st.max_excess, st.lighter, st.samples);
    IG_CHECK_LE(st.max_excess, IG_RBD_FLOAT_ABS_MARGIN_PER_KG);
    IG_CHECK_EQ_INT(st.lighter, 0);
}

static void test_panda(void)
{
    /* stretched up (elbow almost straight: q4 at its limit), wrist singular
     * (q6 = 0 ... at its limit), the ready pose */
    static const double special[][IG_MAX_JOINTS] = {
        {0.0, 0.0, 0.0, -0.0698, 0.0, 0.0, 0.0},
        {0.0, 0.3, 0.0, -0.0698, 0.0, -0.0175, 0.0},
        {0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483},
        {1.0, 1.7628, 2.0, -3.0718, 2.8973, 3.7525, -2.8973},
    };
    run_robot(ig_robot_find("panda"), 11u, special, 4);
    run_robot(ig_robot_find("panda_hand"), 12u, special, 4);
}

static void test_iiwa(void)
{
    static const double special[][IG_MAX_JOINTS] = {
        {0, 0, 0, 0, 0, 0, 0},
        {0.5, 0.5, 0, 0, 0, 0, 0},
        {0, 0.7, 0, -1.2, 0, 0, 0},
    };
    run_robot(ig_robot_find("iiwa14"), 13u, special, 3);
}

static void test_ur5e(void)
{
    static const double special[][IG_MAX_JOINTS] = {
        {0, 0, 0, 0, 0, 0, 0},
        {0, -1.5707963267948966, 0, -1.5707963267948966, 0, 0, 0},
        {0.3, -1.0, 1.2, -0.5, 0, 0.4, 0},
    };
    run_robot(ig_robot_find("ur5e"), 14u, special, 3);
}

/* the made-up arm of test_rbd_ref.h: a prismatic joint, tilted axes, and
 * points whose Jacobian has rank 1 and 2 (worst direction capped) */
static void test_mixed_arm(void)
{
    static const double special[][IG_MAX_JOINTS] = {{0, 0, 0, 0, 0, 0, 0}, {1.0, 0.2, -1.0, 0.5, 0, 0, 0}};
    ig_robot_desc d = ref_mixed_robot();
    run_robot(&d, 18u, special, 2);
}

static void test_test_arms(void)
{
    static const double special[][IG_MAX_JOINTS] = {{0, 0, 0, 0, 0, 0, 0}, {1.0, 0, 0, 0, 0, 0, 0}};
    run_robot(ig_robot_find("test_1link"), 15u, special, 2);
    run_robot(ig_robot_find("test_2link"), 16u, special, 2);
    run_robot(ig_robot_find("test_kr6"), 17u, special, 2);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_panda);
    IG_RUN(test_iiwa);
    IG_RUN(test_ur5e);
    IG_RUN(test_test_arms);
    IG_RUN(test_mixed_arm);
    return ig_test_finish();
}

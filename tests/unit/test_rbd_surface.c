/* The surface bounds of models/rbd/ig_rbd_reflect (issue 16), against dense
 * sampling in double precision, independent of the bounds themselves:
 *  - speed: for random states and joint velocities, 1,000 points on each
 *    capsule's surface (both caps and the cylinder), their velocity from
 *    the joint axes and origins (sum z_j x (p - o_j) dq_j): never faster
 *    than the float bound ig_rbd_capsule_speed_bounds_f (nor the double);
 *  - energy: m_u |v|^2 <= E_k for every sample (m_u by a Cholesky solve
 *    with M of its own), with E_k from ig_rbd_link_energy_roots (float
 *    roots never below the double ones);
 *  - window: sqrt(E_k(delta)) at every corner of the acceleration box
 *    never above ig_rbd_accel_energy_roots. */
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_rbd_reflect.h"
#include "models/rbd/ig_robot.h"
#include "models/rbd/ig_surface.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define STATES 60
#define SAMPLES 1000

static ig_rbd_model_d g_md;
static ig_rbd_state_d g_sd;
static ig_rbd_model_f g_mf;
static ig_rbd_state_f g_sf;
static ig_rbd_surface_d g_surd;
static ig_rbd_surface_f g_surf;

static bool chol(double m[IG_MAX_JOINTS][IG_MAX_JOINTS], int n, double l[IG_MAX_JOINTS][IG_MAX_JOINTS])
{
    for (int i = 0; i < n; i++) {
        for (int j = 0; j <= i; j++) {
            double v = m[i][j];
            for (int k = 0; k < j; k++) {
                v -= l[i][k] * l[j][k];
            }
            if (i == j) {
                if (!(v > 0.0)) {
                    return false;
                }
                l[i][i] = sqrt(v);
            } else {
                l[i][j] = v / l[j][j];
            }
        }
    }
    return true;
}

static double quad_minv(double l[IG_MAX_JOINTS][IG_MAX_JOINTS], int n, const double g[IG_MAX_JOINTS])
{
    double y[IG_MAX_JOINTS];
    double q = 0.0;
    for (int i = 0; i < n; i++) {
        double v = g[i];
        for (int k = 0; k < i; k++) {
            v -= l[i][k] * y[k];
        }
        y[i] = v / l[i][i];
        q += y[i] * y[i];
    }
    return q;
}

static void surface_point(ig_test_rng *rng, const double a[3], const double b[3], double r, int k, double p[3])
{
    double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double len = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    double n[3];
    double nn;
    do {
        for (int i = 0; i < 3; i++) {
            n[i] = ig_test_rng_uniform(rng, -1.0, 1.0);
        }
        nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    } while (nn < 1e-3 || nn > 1.0);
    for (int i = 0; i < 3; i++) {
        n[i] /= nn;
    }
    /* a third on the caps, the rest on the cylinder */
    int part = k % 3;
    double s = (part == 0) ? 0.0 : ((part == 1) ? 1.0 : ig_test_rng_uniform(rng, 0.0, 1.0));
    if (len > 1e-9) {
        for (int i = 0; i < 3; i++) {
            e[i] /= len;
        }
        double dn = n[0] * e[0] + n[1] * e[1] + n[2] * e[2];
        if (part == 2) {
            double m2 = 0.0;
            for (int i = 0; i < 3; i++) {
                n[i] -= dn * e[i];
                m2 += n[i] * n[i];
            }
            m2 = sqrt(m2);
            for (int i = 0; i < 3; i++) {
                n[i] = (m2 > 1e-9) ? n[i] / m2 : n[i];
            }
        } else if ((part == 0 && dn > 0.0) || (part == 1 && dn < 0.0)) {
            for (int i = 0; i < 3; i++) {
                n[i] -= 2.0 * dn * e[i];
            }
        }
    }
    for (int i = 0; i < 3; i++) {
        p[i] = a[i] + s * (b[i] - a[i]) + r * n[i];
    }
}

static void robot_surface(const char *name, uint64_t seed)
{
    const ig_robot_desc *d = ig_robot_find(name);
    if (!IG_CHECK(d != NULL)) {
        return;
    }
    const ig_surface_desc *sd = ig_surface_find(d); /* NULL for the test arms: the skeleton default */
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&g_md, d), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_model_init_f(&g_mf, d), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_surface_init_d(&g_surd, d, sd), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_surface_init_f(&g_surf, d, sd), IG_OK);
    const int n = (int)d->n_joints;
    ig_test_rng rng;
    ig_test_rng_seed(&rng, seed);
    double worst_speed = 0.0;  /* sampled / bound */
    double worst_energy = 0.0; /* m_u |v|^2 / E_k */
    double worst_window = 0.0;
    long samples = 0;
    for (int t = 0; t < STATES; t++) {
        double q[IG_MAX_JOINTS] = {0};
        float qf[IG_MAX_JOINTS] = {0};
        double dq[IG_MAX_JOINTS] = {0};
        float dqf[IG_MAX_JOINTS] = {0};
        for (int j = 0; j < n; j++) {
            qf[j] = (float)ig_test_rng_uniform(&rng, d->joints[j].pos_min, d->joints[j].pos_max);
            q[j] = (double)qf[j];
            dqf[j] = (float)ig_test_rng_uniform(&rng, -d->joints[j].vel_max, d->joints[j].vel_max);
            dq[j] = (double)dqf[j];
        }
        if (!IG_CHECK_EQ_INT(ig_rbd_update_d(&g_md, q, &g_sd), IG_OK) ||
            !IG_CHECK_EQ_INT(ig_rbd_update_f(&g_mf, qf, &g_sf), IG_OK)) {
            return;
        }
        static double l[IG_MAX_JOINTS][IG_MAX_JOINTS];
        if (!IG_CHECK(chol(g_sd.mass_matrix, n, l))) {
            return;
        }
        ig_rbd_twists_f tf;
        float wn[IG_MAX_JOINTS];
        ig_rbd_link_twists_f(&g_mf, &g_sf, dqf, &tf);
        ig_rbd_twist_norms_f(&tf, wn);
        float root_f[IG_MAX_JOINTS];
        double root_d[IG_MAX_JOINTS];
        ig_rbd_link_energy_roots_f(&g_sf, dqf, root_f);
        ig_rbd_link_energy_roots_d(&g_sd, dq, root_d);
        for (int k = 0; k < n; k++) {
            IG_CHECK_GE((double)root_f[k], root_d[k] * (1.0 - 1e-9));
        }
        /* the window: every corner of the box */
        const double window = 0.005;
        float acc_f[IG_MAX_JOINTS];
        ig_rbd_accel_energy_roots_f(&g_surf, &g_sf, (float)window, acc_f);
        for (unsigned corner = 0; corner < (1u << n); corner++) {
            double delta[IG_MAX_JOINTS] = {0};
            for (int j = 0; j < n; j++) {
                delta[j] = (((corner >> j) & 1u) ? 1.0 : -1.0) * (double)g_surf.accel_max[j] * window;
            }
            double rd[IG_MAX_JOINTS];
            ig_rbd_link_energy_roots_d(&g_sd, delta, rd);
            for (int k = 0; k < n; k++) {
                worst_window = fmax(worst_window, rd[k] / (double)acc_f[k]);
                IG_CHECK_LE(rd[k], (double)acc_f[k]);
            }
        }
        for (int c = 0; c < (int)g_surd.n_capsules; c++) {
            float sp_f = 0.0f;
            float sp_f2 = 0.0f;
            uint8_t fe = 0u;
            ig_rbd_capsule_speed_bounds_f(&g_surf, &g_sf, (uint8_t)c, &tf, wn, &tf, wn, &sp_f, &sp_f2, &fe);
            IG_CHECK_EQ_DBL(sp_f, sp_f2);
            double a[3];
            double b[3];
            ig_rbd_capsule_ends_d(&g_surd, &g_sd, (uint8_t)c, a, b);
            const int link = (int)g_surd.link[c];
            for (int k = 0; k < SAMPLES; k++) {
                double p[3];
                surface_point(&rng, a, b, g_surd.radius_m[c], k, p);
                double jc[IG_MAX_JOINTS][3];
                double v[3] = {0.0, 0.0, 0.0};
                for (int j = 0; j < n; j++) {
                    const double *z = g_sd.joint_axis[j];
                    const double *o = g_sd.link_pos_m[j];
                    if (j > link) {
                        jc[j][0] = jc[j][1] = jc[j][2] = 0.0;
                    } else if (d->joints[j].type == IG_JOINT_PRISMATIC) {
                        jc[j][0] = z[0];
                        jc[j][1] = z[1];
                        jc[j][2] = z[2];
                    } else {
                        const double r[3] = {p[0] - o[0], p[1] - o[1], p[2] - o[2]};
                        jc[j][0] = z[1] * r[2] - z[2] * r[1];
                        jc[j][1] = z[2] * r[0] - z[0] * r[2];
                        jc[j][2] = z[0] * r[1] - z[1] * r[0];
                    }
                    for (int i = 0; i < 3; i++) {
                        v[i] += jc[j][i] * dq[j];
                    }
                }
                const double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                worst_speed = fmax(worst_speed, speed / (double)sp_f);
                if (!IG_CHECK_LE(speed, (double)sp_f)) {
                    printf("  %s capsule %d sample %d: %.9f m/s above the bound %.9f\n", name, c, k, speed,
                           (double)sp_f);
                    return;
                }
                if (speed > 1e-9) {
                    double g[IG_MAX_JOINTS];
                    for (int j = 0; j < n; j++) {
                        g[j] = (jc[j][0] * v[0] + jc[j][1] * v[1] + jc[j][2] * v[2]) / speed;
                    }
                    const double m = 1.0 / quad_minv(l, n, g);
                    const double e = m * speed * speed;
                    const double ek = root_d[link] * root_d[link];
                    worst_energy = fmax(worst_energy, e / ek);
                    IG_CHECK_LE(e, ek * (1.0 + 1e-9) + 1e-12);
                }
                samples++;
            }
        }
    }
    printf("  %s: %d capsules, %ld surface samples: worst speed / bound %.6f, m_u|v|^2 / E_k %.6f, window energy "
           "root / bound %.4f\n",
           name, (int)g_surd.n_capsules, samples, worst_speed, worst_energy, worst_window);
    IG_CHECK_GT(samples, 1000);
    IG_CHECK_GT(worst_speed, 0.5); /* the bound is not vacuous */
}

static void test_surface_bounds_panda(void)
{
    robot_surface("panda", 0x5F01u);
}
static void test_surface_bounds_panda_hand(void)
{
    robot_surface("panda_hand", 0x5F02u);
}
static void test_surface_bounds_iiwa14(void)
{
    robot_surface("iiwa14", 0x5F03u);
}
static void test_surface_bounds_ur5e(void)
{
    robot_surface("ur5e", 0x5F04u);
}
static void test_surface_bounds_skeleton_default(void)
{
    robot_surface("test_2link", 0x5F05u);
}

/* The description is validated: a capsule on a link the robot lacks, a
 * negative radius, a non-finite end or acceleration are refused. */
static void test_surface_validation(void)
{
    const ig_robot_desc *d = ig_robot_find("panda");
    static ig_surface_desc bad;
    bad = *ig_surface_find(d);
    bad.capsules[0].link = 9u;
    IG_CHECK_EQ_INT(ig_rbd_surface_init_f(&g_surf, d, &bad), IG_E_CONFIG);
    bad = *ig_surface_find(d);
    bad.capsules[1].radius_m = -0.01;
    IG_CHECK_EQ_INT(ig_rbd_surface_init_f(&g_surf, d, &bad), IG_E_CONFIG);
    bad = *ig_surface_find(d);
    bad.capsules[2].a_m[1] = NAN;
    IG_CHECK_EQ_INT(ig_rbd_surface_init_f(&g_surf, d, &bad), IG_E_NONFINITE);
    bad = *ig_surface_find(d);
    bad.joint_accel_max_rad_s2[3] = 0.0;
    IG_CHECK_EQ_INT(ig_rbd_surface_init_f(&g_surf, d, &bad), IG_E_CONFIG);
    bad = *ig_surface_find(d);
    bad.n_capsules = 0u;
    IG_CHECK_EQ_INT(ig_rbd_surface_init_f(&g_surf, d, &bad), IG_E_CONFIG);
    IG_CHECK_EQ_INT(ig_rbd_surface_init_f(&g_surf, d, ig_surface_find(d)), IG_OK);
    IG_CHECK_EQ_INT(g_surf.n_capsules, 10);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_surface_bounds_panda);
    IG_RUN(test_surface_bounds_panda_hand);
    IG_RUN(test_surface_bounds_iiwa14);
    IG_RUN(test_surface_bounds_ur5e);
    IG_RUN(test_surface_bounds_skeleton_default);
    IG_RUN(test_surface_validation);
    return ig_test_finish();
}

#ifndef TEST_MONITOR_SAFETY_COMMON_H
#define TEST_MONITOR_SAFETY_COMMON_H
/* Shared body of the monitor's safety property tests
 * (tests/property/test_monitor_safety_<robot>.c, one program per robot so
 * each stays well under 20 s under ASan). Included once per program.
 *
 * The property (issue 5, "Proof" a).
 *
 * For every shipped robot (panda, panda_hand, iiwa14, ur5e) and >= 100,000
 * random cases (configuration: basis, latency, acceleration, guarded
 * regions and contact cases; joint positions; measured and commanded joint
 * velocities; payload), the monitor's clamped command is recomputed
 * independently in double precision from the robot description
 * (ig_rbd_*_d): point speed |J_v(q) dq_out| + the latency allowance
 * a_max (T_cycle + latency), reflected mass along that velocity. Then:
 *  - ISO/TS 15066 basis: the double two-body force (ig_iso15066_peak_force_d)
 *    at that mass and speed is within its limit;
 *  - paper-model basis: the full collision model (ig_collision_simulate),
 *    times the model-uncertainty factor, is within the tolerance at that
 *    speed and at the next grid mass at or above the double mass.
 * Simulating 100,000 cases with the full model is too slow, so the check
 * uses monotonicity soundly: the model's force and chest deflection are
 * non-decreasing in mass and in speed (checked below on samples), so for
 * each grid mass g (the map's grid, extended above it) and each region and
 * contact case only the LARGEST impact speed of all cases whose mass falls
 * in (g_prev, g] needs simulating, at mass g: if that is within the
 * tolerance, every case in the bucket is. A few hundred cases are also
 * simulated directly at their own mass and speed.
 *
 * Cases whose commanded point speed is below direction_eps_m_s, or for
 * which not even the allowance alone is safe (the monitor then sets
 * alpha = 0 for the point), cannot be made safe by any scale factor; for
 * those the test checks that the monitor did its best (alpha = 0 or no
 * commanded motion of the point).
 *
 * The whole surface (issue 16): every capsule of the robot's surface
 * (models/rbd/ig_surface.h) is sampled at SAMPLES_PER_CAPSULE points of its
 * surface per case (both ends and random points of the cylinder and the
 * caps), besides the named points. Each sample is computed here, not with
 * the monitor's bound: its Jacobian from the joint axes and origins, its
 * velocity J dq_out, the mass along it by a Cholesky solve with M (its own
 * code), and its impact speed: the lower of |v| + a_max (T + latency) (the
 * Cartesian allowance) and |u.J (dq_out + delta)| over every joint
 * velocity change |delta_j| <= ddq_max_j (T + latency) (exact for a box:
 * |u.v| + sum |(J^T u)_j| Delta_j). A sample heavier than the model's mass
 * range (2000 kg) is checked at 2000 kg with the same energy, m v^2 (at a
 * fixed energy the force is non-increasing in mass: sampled in
 * test_model_force_at_fixed_energy). Reported per robot: the worst ratio,
 * and for the MAP cases the median of alpha / alpha_ref (alpha_ref: the
 * largest scale at which every sample stays within the tolerance WITHOUT
 * the uncertainty factor, from the generated tables, which bound the full
 * model from above - so alpha_ref errs low and the ratio high by their
 * margin) and the number of cases the monitor froze (alpha 0) with
 * alpha_ref > 0. */
#include "firmware/monitor/ig_monitor.h"
#include "models/collision/ig_collision.h"
#include "models/core/ig_assert.h"
#include "models/core/ig_model_uncertainty.h"
#include "models/iso15066/ig_iso15066.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "models/rbd/ig_surface.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* >= 1e5 states in the plain build; the ASan build runs the same property
 * on fewer (the sanitizers cost ~10x), so make test stays within its time */
#if defined(__SANITIZE_ADDRESS__)
#define CASES_PER_ROBOT 10000
#else
#define CASES_PER_ROBOT 100000
#endif
/* surface samples per capsule and case (the dense 1,000-point check of the
 * bound itself is tests/unit/test_rbd_surface.c) */
#define SAMPLES_PER_CAPSULE 24
#define CASES_PER_CONFIG 50
#define N_HEAVY_GRID 12
/* the test's buckets: each interval of the map's mass grid split in
 * GRID_SPLIT (log-spaced), so rounding a sample's mass up to its bucket adds
 * little energy (an energy-limited sample rounded up a whole map interval
 * would carry ~8 % more energy than the arm can bring) */
#define GRID_SPLIT 3
#define N_BASE_GRID ((int)IG_SAFETY_MAP_N_MASS + N_HEAVY_GRID)
#define N_GRID (((N_BASE_GRID - 1) * GRID_SPLIT) + 1)
#define N_DIRECT 40 /* per robot */

static ig_monitor_config g_cfg;
static ig_monitor_state g_s;
static ig_monitor_state g_snapshot;
static ig_monitor_inputs g_in;
static ig_monitor_outputs g_out;
static ig_rbd_model_d g_md;
static ig_rbd_state_d g_sd;
static double g_grid[N_GRID];
/* largest impact speed per bucket, region, contact case (paper basis) */
static double g_bucket_v[N_GRID][IG_REGION_COUNT][IG_CONTACT_COUNT];
static ig_collision_params g_params;

typedef struct {
    double mass_kg;
    double speed_m_s;
    int region;
    int contact;
} direct_case;
static direct_case g_direct[N_DIRECT];
static int g_n_direct;

static void build_grid(const ig_safety_map *m)
{
    double base[N_BASE_GRID];
    for (int i = 0; i < (int)IG_SAFETY_MAP_N_MASS; i++) {
        base[i] = (double)m->mass_kg[i];
    }
    /* above the map's grid: log-spaced up to the model's mass limit */
    double top = base[(int)IG_SAFETY_MAP_N_MASS - 1];
    double hi = fmin((double)m->heavy_mass_max_kg, IG_COLLISION_MASS_MAX_KG);
    for (int k = 1; k <= N_HEAVY_GRID; k++) {
        base[(int)IG_SAFETY_MAP_N_MASS - 1 + k] = top * pow(hi / top, (double)k / (double)N_HEAVY_GRID);
    }
    for (int i = 0; i + 1 < N_BASE_GRID; i++) {
        for (int k = 0; k < GRID_SPLIT; k++) {
            g_grid[i * GRID_SPLIT + k] = base[i] * pow(base[i + 1] / base[i], (double)k / (double)GRID_SPLIT);
        }
    }
    g_grid[N_GRID - 1] = base[N_BASE_GRID - 1];
}

static int bucket_of(double m)
{
    for (int i = 0; i < N_GRID; i++) {
        if (g_grid[i] >= m) {
            return i;
        }
    }
    return -1;
}

static void random_config(ig_test_rng *rng, const ig_robot_desc *d, int basis)
{
    ig_monitor_config_default(&g_cfg, d);
    g_cfg.basis = (ig_monitor_basis)basis;
    g_cfg.latency_s = (float)ig_test_rng_uniform(rng, 0.0, 0.010);
    g_cfg.cart_accel_max_m_s2 = (float)ig_test_rng_uniform(rng, 0.0, 20.0);
    /* a random non-empty subset of the regions, frontal included sometimes */
    uint64_t bits = ig_test_rng_u64(rng);
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        g_cfg.region_guarded[r] = ((bits >> (unsigned)r) & 1u) != 0u;
    }
    if (!g_cfg.region_guarded[0] && !g_cfg.region_guarded[1] && !g_cfg.region_guarded[2] && !g_cfg.region_guarded[3]) {
        g_cfg.region_guarded[IG_REGION_NASAL] = true;
    }
    int cc = (int)((bits >> 8) % 3u);
    g_cfg.contact_guarded[IG_CONTACT_FREE] = (cc != 1);
    g_cfg.contact_guarded[IG_CONTACT_CLAMPED] = (cc != 2);
}

/* Brings a fresh monitor to RUN at q (standstill), with the payload. */
static bool start_at(const ig_robot_desc *d, const float *q, float payload_kg)
{
    ig_assert_reset();
    if (ig_monitor_init(&g_s, &g_cfg) != IG_OK) {
        return false;
    }
    ig_monitor_inputs_clear(&g_in);
    for (int k = 0; k <= (int)g_cfg.startup_cycles; k++) {
        for (int j = 0; j < (int)d->n_joints; j++) {
            g_in.q_rad[j] = q[j];
            g_in.dq_rad_s[j] = 0.0f;
            g_in.meas_age_cycles[j] = 0u;
            g_in.dq_cmd_rad_s[j] = 0.0f;
            g_in.cmd_age_cycles[j] = 0u;
        }
        g_in.payload_request = (k == 0);
        memset(&g_in.payload, 0, sizeof g_in.payload);
        g_in.payload.mass_kg = payload_kg;
        ig_monitor_step(&g_s, &g_in, &g_out);
    }
    g_in.payload_request = false;
    return (g_out.state == IG_MONITOR_RUN) && (g_out.payload_status == IG_MONITOR_PAYLOAD_APPLIED);
}

typedef struct {
    long cases;
    long samples_checked;
    long samples_unfixable;
    long iso_checked;
    long map_checked;
    double worst_iso_ratio;
    long clamped;
    long frozen;           /* alpha 0 */
    long frozen_movable;   /* alpha 0 while alpha_ref > 0 */
    long ratio_n;
} stats;

#define RATIO_MAX 40000
static double g_ratio[RATIO_MAX];
static ig_rbd_surface_d g_surf;

/* M = L L^T (L lower), n <= 7; false if not positive definite */
static bool chol7(double m[IG_MAX_JOINTS][IG_MAX_JOINTS], int n, double l[IG_MAX_JOINTS][IG_MAX_JOINTS])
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

/* g^T M^-1 g = |L^-1 g|^2 */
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

typedef struct {
    double speed;  /* |J dq_out| */
    double mass;   /* along J dq_out (0 if not moving) */
    double w0;     /* what the window adds: min(allowance, sum |(J^T u)_j| Delta_j) */
} sample_out;

/* One point p of link `link` (base frame): its own Jacobian from the joint
 * axes and origins, velocity, mass along it and the window's addition. */
static void sample_point(const ig_robot_desc *d, const ig_rbd_state_d *sd, double l[IG_MAX_JOINTS][IG_MAX_JOINTS],
                         int link, const double p[3], const double dq[IG_MAX_JOINTS], const double delta[IG_MAX_JOINTS],
                         double allowance, sample_out *o)
{
    const int n = (int)d->n_joints;
    double jc[IG_MAX_JOINTS][3];
    double v[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < n; j++) {
        const double *z = sd->joint_axis[j];
        const double *oj = sd->link_pos_m[j];
        if (j > link) {
            jc[j][0] = jc[j][1] = jc[j][2] = 0.0;
        } else if (d->joints[j].type == IG_JOINT_PRISMATIC) {
            jc[j][0] = z[0];
            jc[j][1] = z[1];
            jc[j][2] = z[2];
        } else {
            const double r[3] = {p[0] - oj[0], p[1] - oj[1], p[2] - oj[2]};
            jc[j][0] = z[1] * r[2] - z[2] * r[1];
            jc[j][1] = z[2] * r[0] - z[0] * r[2];
            jc[j][2] = z[0] * r[1] - z[1] * r[0];
        }
        for (int k = 0; k < 3; k++) {
            v[k] += jc[j][k] * dq[j];
        }
    }
    o->speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    o->mass = 0.0;
    o->w0 = allowance;
    if (o->speed > 0.0) {
        double g[IG_MAX_JOINTS];
        double win = 0.0;
        for (int j = 0; j < n; j++) {
            g[j] = (jc[j][0] * v[0] + jc[j][1] * v[1] + jc[j][2] * v[2]) / o->speed;
            win += fabs(g[j]) * delta[j];
        }
        const double q = quad_minv(l, n, g);
        o->mass = (q > 0.0) ? (1.0 / q) : 1.0e12;
        o->w0 = fmin(allowance, win);
    }
}

/* sample k of capsule c (base frame): both ends' caps, then the cylinder */
static void capsule_sample(ig_test_rng *rng, const double a[3], const double b[3], double r, int k, double p[3])
{
    double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double len = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    double n[3];
    double nn = 0.0;
    do {
        for (int i = 0; i < 3; i++) {
            n[i] = ig_test_rng_uniform(rng, -1.0, 1.0);
        }
        nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    } while (nn < 1e-3 || nn > 1.0);
    for (int i = 0; i < 3; i++) {
        n[i] /= nn;
    }
    double s = (k == 0) ? 0.0 : ((k == 1) ? 1.0 : ig_test_rng_uniform(rng, 0.0, 1.0));
    if (len > 1e-9) {
        for (int i = 0; i < 3; i++) {
            e[i] /= len;
        }
        double dn = n[0] * e[0] + n[1] * e[1] + n[2] * e[2];
        if (k >= 2) {
            /* the cylinder: n perpendicular to the axis */
            double m2 = 0.0;
            for (int i = 0; i < 3; i++) {
                n[i] -= dn * e[i];
                m2 += n[i] * n[i];
            }
            m2 = sqrt(m2);
            if (m2 > 1e-6) {
                for (int i = 0; i < 3; i++) {
                    n[i] /= m2;
                }
            }
        } else if ((k == 0 && dn > 0.0) || (k == 1 && dn < 0.0)) {
            /* the caps: the outer hemisphere */
            for (int i = 0; i < 3; i++) {
                n[i] -= 2.0 * dn * e[i];
            }
        }
    }
    for (int i = 0; i < 3; i++) {
        p[i] = a[i] + s * (b[i] - a[i]) + r * n[i];
    }
}

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a;
    const double y = *(const double *)b;
    return (x > y) - (x < y);
}

static void run_robot(const char *name, uint64_t seed)
{
    const ig_robot_desc *d = ig_robot_find(name);
    IG_CHECK(d != NULL);
    if (d == NULL) {
        return;
    }
    const ig_safety_map *map = ig_safety_map_default();
    IG_CHECK(map != NULL);
    if (map == NULL) {
        return;
    }
    build_grid(map);
    const double m_top = g_grid[N_GRID - 1];
    for (int i = 0; i < N_GRID; i++) {
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
                g_bucket_v[i][r][c] = -1.0;
            }
        }
    }
    g_n_direct = 0;
    const ig_surface_desc *surf = ig_surface_find(d);
    IG_CHECK(surf != NULL);
    IG_CHECK_EQ_INT(ig_rbd_surface_init_d(&g_surf, d, surf), IG_OK);
    ig_test_rng rng;
    ig_test_rng_seed(&rng, seed);
    stats st;
    memset(&st, 0, sizeof st);
    const int nj = (int)d->n_joints;
    const double unc_cfg = (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
    int configs = CASES_PER_ROBOT / CASES_PER_CONFIG;
    for (int ci = 0; ci < configs; ci++) {
        int basis = ci % 3; /* MAP, ISO, MIN in turn */
        random_config(&rng, d, basis);
        float q0[IG_MAX_JOINTS];
        for (int j = 0; j < nj; j++) {
            q0[j] = (float)ig_test_rng_uniform(&rng, d->joints[j].pos_min, d->joints[j].pos_max);
        }
        float payload = (float)ig_test_rng_uniform(&rng, 0.0, (double)g_cfg.payload_mass_max_kg);
        if (!IG_CHECK(start_at(d, q0, payload))) {
            return;
        }
        g_snapshot = g_s;
        /* the double model with the same payload (point mass at the flange origin) */
        IG_CHECK_EQ_INT(ig_rbd_model_init_d(&g_md, d), IG_OK);
        ig_inertial pl;
        memset(&pl, 0, sizeof pl);
        pl.mass_kg = (double)payload;
        IG_CHECK_EQ_INT(ig_rbd_set_payload_d(&g_md, (payload > 0.0f) ? &pl : NULL), IG_OK);
        const double window = (double)g_cfg.cycle_s + (double)g_cfg.latency_s;
        const double allowance = (double)g_cfg.cart_accel_max_m_s2 * window;
        double delta[IG_MAX_JOINTS] = {0};
        for (int j = 0; j < nj; j++) {
            delta[j] = surf->joint_accel_max_rad_s2[j] * window;
        }
        for (int k = 0; k < CASES_PER_CONFIG; k++) {
            g_s = g_snapshot;
            float q[IG_MAX_JOINTS];
            double qd[IG_MAX_JOINTS];
            /* a new configuration: taken as the first sample of a new reference */
            for (int j = 0; j < nj; j++) {
                q[j] = (float)ig_test_rng_uniform(&rng, d->joints[j].pos_min, d->joints[j].pos_max);
                qd[j] = (double)q[j];
                g_s.have_last[j] = false;
                double vmax = d->joints[j].vel_max;
                g_in.q_rad[j] = q[j];
                g_in.meas_age_cycles[j] = 0u;
                g_in.cmd_age_cycles[j] = 0u;
                /* commands: often at full speed, sometimes slow, sometimes one joint only */
                int mode = (int)(ig_test_rng_u64(&rng) % 4u);
                double cmdv = (mode == 0) ? ig_test_rng_uniform(&rng, -0.1, 0.1) * vmax
                                          : ig_test_rng_uniform(&rng, -1.0, 1.0) * vmax;
                g_in.dq_cmd_rad_s[j] = (float)cmdv;
                /* measured: the command, a fraction of it, or something else */
                double f = ig_test_rng_uniform(&rng, -0.2, 1.0);
                g_in.dq_rad_s[j] = (float)(f * cmdv);
            }
            ig_monitor_step(&g_s, &g_in, &g_out);
            st.cases++;
            if (!IG_CHECK(g_out.state == IG_MONITOR_RUN || g_out.state == IG_MONITOR_SAFE_STOP)) {
                return;
            }
            if (g_out.alpha < 1.0f) {
                st.clamped++;
            }
            IG_CHECK(g_out.alpha >= 0.0f && g_out.alpha <= 1.0f);
            /* the output keeps the path: dq_out = alpha * dq_cmd */
            for (int j = 0; j < nj; j++) {
                if (fabsf(g_out.dq_out_rad_s[j] - g_out.alpha * g_in.dq_cmd_rad_s[j]) > 1e-6f * fabsf(g_in.dq_cmd_rad_s[j]) + 1e-9f) {
                    IG_CHECK_MSG(false, "dq_out is not alpha * dq_cmd");
                    return;
                }
            }
            /* independent double evaluation */
            if (!IG_CHECK(ig_rbd_update_d(&g_md, qd, &g_sd) == IG_OK)) {
                return;
            }
            static double l[IG_MAX_JOINTS][IG_MAX_JOINTS];
            if (!IG_CHECK(chol7(g_sd.mass_matrix, nj, l))) {
                return;
            }
            double dq_out[IG_MAX_JOINTS] = {0};
            double dq_cmd[IG_MAX_JOINTS] = {0};
            for (int j = 0; j < nj; j++) {
                dq_out[j] = (double)g_out.dq_out_rad_s[j];
                dq_cmd[j] = (double)g_in.dq_cmd_rad_s[j];
            }
            const double alpha = (double)g_out.alpha;
            if (g_out.alpha == 0.0f) {
                st.frozen++;
            }
            const bool want_ref = (basis == (int)IG_MONITOR_BASIS_MAP);
            double alpha_ref = 1.0;
            const double eps2 = 2.0 * (double)g_cfg.direction_eps_m_s;
            /* the samples: named points, then every capsule's surface */
            const int n_el = (int)d->n_points + (int)g_surf.n_capsules;
            for (int el = 0; el < n_el; el++) {
                const bool is_point = el < (int)d->n_points;
                const int c = el - (int)d->n_points;
                double a[3];
                double b[3];
                int link = 0;
                if (is_point) {
                    for (int i = 0; i < 3; i++) {
                        a[i] = b[i] = g_sd.point_pos_m[el][i];
                    }
                    link = (int)g_sd.point_link[el];
                } else {
                    ig_rbd_capsule_ends_d(&g_surf, &g_sd, (uint8_t)c, a, b);
                    link = (int)g_surf.link[c];
                }
                const int n_samp = is_point ? 1 : SAMPLES_PER_CAPSULE;
                for (int ks = 0; ks < n_samp; ks++) {
                    double p[3];
                    if (is_point) {
                        p[0] = a[0];
                        p[1] = a[1];
                        p[2] = a[2];
                    } else {
                        capsule_sample(&rng, a, b, g_surf.radius_m[c], ks, p);
                    }
                    sample_out so;
                    sample_out sc;
                    sample_point(d, &g_sd, l, link, p, dq_cmd, delta, allowance, &sc);
                    if (sc.speed <= eps2) {
                        /* no commanded motion of the sample: no alpha changes it */
                        st.samples_unfixable++;
                        continue;
                    }
                    sample_point(d, &g_sd, l, link, p, dq_out, delta, allowance, &so);
                    /* the mass along the command (the clamped one has the same direction) */
                    const double m = sc.mass;
                    const double w0 = sc.w0;
                    const double v_imp = alpha * sc.speed + w0;
                    /* beyond the model's mass range: the same energy at its top mass */
                    const double m_chk = fmin(m, m_top);
                    const double v_chk = (m > m_top) ? v_imp * sqrt(m / m_top) : v_imp;
                    if (want_ref) {
                        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
                            for (int cc = 0; cc < (int)IG_CONTACT_COUNT; cc++) {
                                if (!g_cfg.region_guarded[r] || !g_cfg.contact_guarded[cc]) {
                                    continue;
                                }
                                double vr = (double)ig_safety_map_allowed_speed(
                                    map, (ig_region)r, (ig_contact_case)cc, (float)m_chk, g_cfg.force_limit_N[r],
                                    g_cfg.chest_deflection_limit_mm);
                                if (m > m_top) {
                                    vr *= sqrt(m_top / m);
                                }
                                alpha_ref = fmin(alpha_ref, (vr - w0) / sc.speed);
                            }
                        }
                    }
                    if (g_out.alpha == 0.0f) {
                        /* nothing more the clamp can do this cycle */
                        st.samples_unfixable++;
                        continue;
                    }
                    st.samples_checked++;
                    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
                        if (!g_cfg.region_guarded[r]) {
                            continue;
                        }
                        for (int cc = 0; cc < (int)IG_CONTACT_COUNT; cc++) {
                            if (!g_cfg.contact_guarded[cc]) {
                                continue;
                            }
                            if (basis != (int)IG_MONITOR_BASIS_MAP) {
                                double F = 0.0;
                                double L = 0.0;
                                /* beyond ISO's mass range: the same energy at its top mass */
                                const double m_iso = fmin(m, 1.0e4);
                                const double v_iso = (m > 1.0e4) ? v_imp * sqrt(m / 1.0e4) : v_imp;
                                ig_status s2 = ig_iso15066_peak_force_d((ig_region)r, (ig_contact_case)cc, m_iso, v_iso, &F, &L);
                                IG_CHECK_EQ_INT(s2, IG_OK);
                                if (!IG_CHECK_LE(F, L * (1.0 + 1e-9))) {
                                    printf("  iso: robot %s element %d region %d contact %d m %.4f v %.5f F %.3f L %.3f "
                                           "alpha %.5f sample speed %.5f w0 %.5f\n",
                                           name, el, r, cc, m, v_imp, F, L, alpha, sc.speed, w0);
                                    if (!is_point) {
                                        const ig_monitor_capsule_out *co = &g_out.capsule[c];
                                        printf("  capsule %d: mass %.4f v_cmd %.5f v_meas %.5f v_allowed %.5f alpha %.5f\n", c,
                                               (double)co->mass_kg, (double)co->speed_cmd_m_s, (double)co->speed_meas_m_s,
                                               (double)co->v_allowed_m_s, (double)co->alpha);
                                    }
                                    return;
                                }
                                st.worst_iso_ratio = fmax(st.worst_iso_ratio, F / L);
                                st.iso_checked++;
                            }
                            if (basis != (int)IG_MONITOR_BASIS_ISO) {
                                int bk = bucket_of(m_chk);
                                if (!IG_CHECK(bk >= 0)) {
                                    return;
                                }
                                if (v_chk > g_bucket_v[bk][r][cc]) {
                                    g_bucket_v[bk][r][cc] = v_chk;
                                }
                                if ((g_n_direct < N_DIRECT) && ((ig_test_rng_u64(&rng) % 20000u) == 0u)) {
                                    g_direct[g_n_direct].mass_kg = m_chk;
                                    g_direct[g_n_direct].speed_m_s = v_chk;
                                    g_direct[g_n_direct].region = r;
                                    g_direct[g_n_direct].contact = cc;
                                    g_n_direct++;
                                }
                                st.map_checked++;
                            }
                        }
                    }
                }
            }
            if (want_ref) {
                alpha_ref = fmin(fmax(alpha_ref, 0.0), 1.0);
                if ((g_out.alpha == 0.0f) && (alpha_ref > 0.0)) {
                    st.frozen_movable++;
                }
                if ((alpha_ref > 1e-3) && (alpha_ref < 1.0) && (st.ratio_n < RATIO_MAX)) {
                    g_ratio[st.ratio_n++] = alpha / alpha_ref;
                }
            }
        }
    }
    (void)unc_cfg;
    /* median of alpha / alpha_ref over the clamped MAP cases */
    double median = 0.0;
    if (st.ratio_n > 0) {
        qsort(g_ratio, (size_t)st.ratio_n, sizeof g_ratio[0], cmp_dbl);
        median = g_ratio[st.ratio_n / 2];
    }
    printf("  %s: %ld cases (%ld clamped, %ld frozen at alpha 0), %d capsules + %d points, %ld surface samples "
           "checked, %ld without commanded motion or frozen, %ld iso checks (worst F/F_lim %.4f), %ld paper-model "
           "checks\n",
           name, st.cases, st.clamped, st.frozen, (int)g_surf.n_capsules, (int)d->n_points, st.samples_checked,
           st.samples_unfixable, st.iso_checked, st.worst_iso_ratio, st.map_checked);
    printf("  %s: median alpha / alpha_ref %.3f over %ld clamped MAP cases; frozen though alpha_ref > 0: %ld\n", name,
           median, st.ratio_n, st.frozen_movable);
    IG_CHECK_GE(st.cases, CASES_PER_ROBOT);
    IG_CHECK_GT(st.clamped, CASES_PER_ROBOT / 100);
}

/* One simulation per bucket, region and contact case at the bucket's
 * largest impact speed and the bucket's (upper) grid mass. */
static void check_buckets(const char *name)
{
    const double unc = (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
    const double tol[IG_REGION_COUNT] = {IG_TOL_FRONTAL_FORCE_N, IG_TOL_NASAL_FORCE_N, IG_TOL_LARYNX_FORCE_N,
                                         IG_TOL_CHEST_FORCE_N};
    int sims = 0;
    double worst = 0.0;
    for (int b = 0; b < N_GRID; b++) {
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
                double v = g_bucket_v[b][r][c];
                if (v < 0.0) {
                    continue;
                }
                ig_injury_indices ii;
                ig_status st = ig_collision_simulate(&g_params, (ig_region)r, g_grid[b], v, (ig_contact_case)c, &ii, NULL);
                IG_CHECK_EQ_INT(st, IG_OK);
                sims++;
                double ratio = ii.peak_force_N * unc / tol[r];
                if (r == (int)IG_REGION_CHEST) {
                    ratio = fmax(ratio, ii.chest_deflection_mm * unc / IG_TOL_CHEST_DEFLECTION_MM);
                }
                worst = fmax(worst, ratio);
                if (!IG_CHECK_LE(ratio, 1.0)) {
                    printf("  model: robot %s mass %.4f kg speed %.5f m/s region %d contact %d: force %.2f N x %.2f, "
                           "deflection %.2f mm\n",
                           name, g_grid[b], v, r, c, ii.peak_force_N, unc, ii.chest_deflection_mm);
                }
            }
        }
    }
    printf("  %s: %d bucket simulations, worst (force x U) / tolerance %.4f\n", name, sims, worst);
    IG_CHECK_GT(sims, 0);
}

static void check_direct(const char *name)
{
    const double unc = (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
    const double tol[IG_REGION_COUNT] = {IG_TOL_FRONTAL_FORCE_N, IG_TOL_NASAL_FORCE_N, IG_TOL_LARYNX_FORCE_N,
                                         IG_TOL_CHEST_FORCE_N};
    double worst = 0.0;
    for (int i = 0; i < g_n_direct; i++) {
        const direct_case *dc = &g_direct[i];
        ig_injury_indices ii;
        ig_status st = ig_collision_simulate(&g_params, (ig_region)dc->region, dc->mass_kg, dc->speed_m_s,
                                             (ig_contact_case)dc->contact, &ii, NULL);
        IG_CHECK_EQ_INT(st, IG_OK);
        double ratio = ii.peak_force_N * unc / tol[dc->region];
        if (dc->region == (int)IG_REGION_CHEST) {
            ratio = fmax(ratio, ii.chest_deflection_mm * unc / IG_TOL_CHEST_DEFLECTION_MM);
        }
        worst = fmax(worst, ratio);
        IG_CHECK_LE(ratio, 1.0);
    }
    printf("  %s: %d direct simulations, worst (force x U) / tolerance %.4f\n", name, g_n_direct, worst);
    IG_CHECK_GT(g_n_direct, 10);
}

static void robot_case(const char *name, uint64_t seed)
{
    run_robot(name, seed);
    check_buckets(name);
    check_direct(name);
}


#endif

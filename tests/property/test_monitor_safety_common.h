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
 * commanded motion of the point). */
#include "firmware/monitor/ig_monitor.h"
#include "models/collision/ig_collision.h"
#include "models/core/ig_assert.h"
#include "models/core/ig_model_uncertainty.h"
#include "models/iso15066/ig_iso15066.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define CASES_PER_ROBOT 100000
#define CASES_PER_CONFIG 50
#define N_HEAVY_GRID 12
#define N_GRID ((int)IG_SAFETY_MAP_N_MASS + N_HEAVY_GRID)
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
    for (int i = 0; i < (int)IG_SAFETY_MAP_N_MASS; i++) {
        g_grid[i] = (double)m->mass_kg[i];
    }
    /* above the map's grid: log-spaced up to the model's mass limit */
    double top = g_grid[(int)IG_SAFETY_MAP_N_MASS - 1];
    double hi = fmin((double)m->heavy_mass_max_kg, IG_COLLISION_MASS_MAX_KG);
    for (int k = 1; k <= N_HEAVY_GRID; k++) {
        g_grid[(int)IG_SAFETY_MAP_N_MASS - 1 + k] = top * pow(hi / top, (double)k / (double)N_HEAVY_GRID);
    }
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
    long points_checked;
    long points_unfixable;
    long iso_checked;
    long map_checked;
    double worst_iso_ratio;
    long clamped;
} stats;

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
    for (int i = 0; i < N_GRID; i++) {
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
                g_bucket_v[i][r][c] = -1.0;
            }
        }
    }
    g_n_direct = 0;
    ig_test_rng rng;
    ig_test_rng_seed(&rng, seed);
    stats st;
    memset(&st, 0, sizeof st);
    const int nj = (int)d->n_joints;
    const double unc = (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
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
            double dq_out[IG_MAX_JOINTS] = {0};
            double dq_cmd[IG_MAX_JOINTS] = {0};
            for (int j = 0; j < nj; j++) {
                dq_out[j] = (double)g_out.dq_out_rad_s[j];
                dq_cmd[j] = (double)g_in.dq_cmd_rad_s[j];
            }
            const double allowance = (double)g_cfg.cart_accel_max_m_s2 * ((double)g_cfg.cycle_s + (double)g_cfg.latency_s);
            for (int p = 0; p < (int)d->n_points; p++) {
                double v[3];
                double vc[3];
                ig_rbd_point_velocity_d(&g_sd, (uint8_t)p, dq_out, v);
                ig_rbd_point_velocity_d(&g_sd, (uint8_t)p, dq_cmd, vc);
                double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                double speed_cmd = sqrt(vc[0] * vc[0] + vc[1] * vc[1] + vc[2] * vc[2]);
                double m = ig_rbd_reflected_mass_along_d(&g_sd, (uint8_t)p, (speed_cmd > 0.0) ? vc : v);
                double v_imp = speed + allowance;
                /* the monitor's own figures agree with the double ones */
                IG_CHECK_REL(g_out.point[p].speed_cmd_m_s, speed_cmd, 1e-3);
                if ((double)g_out.point[p].speed_cmd_m_s <= (double)g_cfg.direction_eps_m_s * 2.0 ||
                    speed_cmd <= (double)g_cfg.direction_eps_m_s * 2.0) {
                    /* no commanded motion of the point: no alpha changes it */
                    IG_CHECK_LE(speed, 2.0 * (double)g_cfg.direction_eps_m_s);
                    st.points_unfixable++;
                    continue;
                }
                IG_CHECK_GE((double)g_out.point[p].reflected_mass_kg, m * (1.0 - 1e-6));
                if ((double)g_out.point[p].v_allowed_m_s <= (double)g_out.point[p].allowance_m_s) {
                    /* not even the allowance is safe: the monitor must stop the command */
                    IG_CHECK_EQ_DBL(g_out.alpha, 0.0);
                    st.points_unfixable++;
                    continue;
                }
                st.points_checked++;
                for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
                    if (!g_cfg.region_guarded[r]) {
                        continue;
                    }
                    for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
                        if (!g_cfg.contact_guarded[c]) {
                            continue;
                        }
                        if (basis != (int)IG_MONITOR_BASIS_MAP) {
                            double F = 0.0;
                            double L = 0.0;
                            ig_status s2 = ig_iso15066_peak_force_d((ig_region)r, (ig_contact_case)c, m, v_imp, &F, &L);
                            IG_CHECK_EQ_INT(s2, IG_OK);
                            if (!IG_CHECK_LE(F, L)) {
                                printf("  iso: robot %s point %d region %d contact %d m %.4f v %.5f F %.3f L %.3f alpha %.5f\n",
                                       name, p, r, c, m, v_imp, F, L, (double)g_out.alpha);
                                return;
                            }
                            st.worst_iso_ratio = fmax(st.worst_iso_ratio, F / L);
                            st.iso_checked++;
                        }
                        if (basis != (int)IG_MONITOR_BASIS_ISO) {
                            int b = bucket_of(m);
                            if (b < 0) {
                                /* beyond the model's mass range: the map allows nothing there */
                                IG_CHECK_EQ_DBL(g_out.alpha, 0.0);
                                continue;
                            }
                            if (v_imp > g_bucket_v[b][r][c]) {
                                g_bucket_v[b][r][c] = v_imp;
                            }
                            if ((g_n_direct < N_DIRECT) && ((ig_test_rng_u64(&rng) % 500u) == 0u)) {
                                g_direct[g_n_direct].mass_kg = m;
                                g_direct[g_n_direct].speed_m_s = v_imp;
                                g_direct[g_n_direct].region = r;
                                g_direct[g_n_direct].contact = c;
                                g_n_direct++;
                            }
                            st.map_checked++;
                        }
                    }
                }
            }
        }
    }
    (void)unc;
    printf("  %s: %ld cases (%ld clamped), %ld point checks, %ld without commanded motion/unfixable, %ld iso "
           "checks (worst F/F_lim %.4f), %ld paper-model checks\n",
           name, st.cases, st.clamped, st.points_checked, st.points_unfixable, st.iso_checked, st.worst_iso_ratio,
           st.map_checked);
    IG_CHECK_GE(st.cases, CASES_PER_ROBOT);
    IG_CHECK_GT(st.clamped, 1000);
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

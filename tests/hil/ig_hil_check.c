/* build/hil/ig-hil-check: the HIL suite's independent checks on a candump
 * log (host, double precision; docs/simulator.md "HIL checks").
 *
 *   ig-hil-check --robot R [--rate HZ] [--scale K] [--quiet] LOG
 *
 * --scale K multiplies every clamped command by K before the check: the
 * suite's proof that the check can fail (K = 3 on a clamped run must
 * report violations).
 *
 * 1. Limit check. For every clamped command (VEL_CLAMPED_FD, 0x10F) it takes
 *    the latest CRC-valid joint states (JOINT_STATES_FD, 0x11F) before it and
 *    the payload last acknowledged (CONFIG_ACK(_FD)), and recomputes in double
 *    (models/rbd _d): per monitored point the Cartesian velocity J_v(q) dq of
 *    the clamped command, its reflected mass along that velocity, and the
 *    impact speed |v| + allowance (cart_accel_max * (cycle + latency), the
 *    monitor's default configuration, ig_monitor_config_default). For every
 *    guarded region and contact case the largest impact speed per mass bucket
 *    (log-spaced, ratio 1.02, taken at the bucket's upper mass) is then
 *    simulated with the full collision model (models/collision,
 *    ig_collision_simulate): peak force x model-uncertainty factor <= the
 *    tolerance, chest deflection x factor <= the deflection limit. Sound by
 *    the model's monotonicity in mass and speed (the same argument as
 *    tests/property/test_monitor_safety_*.c); a bucket whose bound fails is
 *    decided case by case at each case's own mass and speed in a second pass
 *    over the log (only those cases count as violations; it stops after
 *    100 of them). Nothing of the monitor's own
 *    limit code or the safety map is used. Points whose clamped speed is at
 *    most direction_eps_m_s (the monitor does not constrain them, see
 *    docs/monitor.md) and states outside the joint range + margin or not
 *    finite (the monitor rejects those) are counted, not checked.
 * 2. Figures (wall clock, from the kernel receive timestamps of the log):
 *    frame-in to clamped-frame-out latency = time of each clamped frame minus
 *    the joint-states frame before it; cycle time = time between consecutive
 *    joint-states frames; its deviation from the period (jitter); state
 *    frames not answered by a clamped frame before the next state frame.
 * Prints "hil-check: ..." and "hil-figures: ..." lines; exit 0 when no
 * violation was found, 1 when one was, 2 for bad arguments or a log that
 * cannot be read. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/monitor/ig_monitor.h"
#include "firmware/protocol/ig_native.h"
#include "host_sim/audit/ig_audit_candump.h"
#include "models/collision/ig_collision.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"

#define BUCKET_M0_KG 0.1
#define BUCKET_RATIO 1.02
#define N_BUCKETS 512
#define MAX_SAMPLES 400000
#define EXACT_STOP_AFTER 100u /* exact violations after which the second pass stops */

typedef struct {
    double v_max;     /* largest impact speed seen in the bucket */
    uint64_t line;    /* log line of that case */
    bool used;
    bool failed;      /* the bucket bound failed: every case re-checked exactly */
} bucket;

static bucket g_b[IG_REGION_COUNT][IG_CONTACT_COUNT][N_BUCKETS];
static double g_lat[MAX_SAMPLES];
static double g_cyc[MAX_SAMPLES];
static size_t g_nlat, g_ncyc;
static ig_rbd_model_d g_model;
static ig_rbd_state_d g_st;

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : (x > y ? 1 : 0);
}

static double pct(double *v, size_t n, double q)
{
    if (n == 0) {
        return (double)NAN;
    }
    size_t i = (size_t)(q * (double)n);
    return v[i < n ? i : n - 1];
}

static int bucket_of(double m)
{
    if (!(m > BUCKET_M0_KG)) {
        return 0;
    }
    double k = ceil(log(m / BUCKET_M0_KG) / log(BUCKET_RATIO) - 1e-12);
    return k >= (double)(N_BUCKETS - 1) ? N_BUCKETS - 1 : (int)k;
}

static double bucket_mass(int k)
{
    return BUCKET_M0_KG * pow(BUCKET_RATIO, (double)k);
}

/* (F x U)/tolerance, or the chest deflection's ratio if larger, of the full
 * model at (mass, speed); +inf when the model refuses the case (not
 * assessable counts as a violation). */
static double model_ratio(const ig_collision_params *cp, const ig_monitor_config *mc, int r, int c, double m,
                          double v)
{
    ig_injury_indices ind;
    if (!(v <= IG_COLLISION_SPEED_MAX_M_S) ||
        ig_collision_simulate(cp, (ig_region)r, m, v, (ig_contact_case)c, &ind, NULL) != IG_OK) {
        return INFINITY;
    }
    const double U = (double)mc->model_uncertainty_factor;
    double ratio = ind.peak_force_N * U / (double)mc->force_limit_N[r];
    if (r == IG_REGION_CHEST) {
        const double rd = ind.chest_deflection_mm * U / (double)mc->chest_deflection_limit_mm;
        ratio = rd > ratio ? rd : ratio;
    }
    return ratio;
}

/* Second pass over the log: every case that fell into a failed bucket is
 * simulated at its own mass and speed. Returns the exact violations; the
 * worst exact ratio in *worst. */
/* q from a joint-states message (n_joints == robot->n_joints, checked by the
 * caller), clipped into the description's range as the monitor does; false
 * if any angle is non-finite or beyond its range by more than margin_rad. */
static bool joint_states_to_q(const ig_robot_desc *robot, double margin_rad, const ig_native_msg *m, double q[])
{
    bool valid = true;
    for (uint8_t j = 0; j < robot->n_joints; j++) {
        const ig_joint_desc *jd = &robot->joints[j];
        const double v = (double)m->joint_states.q_rad[j];
        if (!isfinite(v) || v < jd->pos_min - margin_rad || v > jd->pos_max + margin_rad) {
            valid = false;
        }
        q[j] = fmin(fmax(v, jd->pos_min), jd->pos_max);
    }
    return valid;
}

/* The payload a config ack reports as applied, into g_model (none if its
 * mass is not positive). */
static void apply_config_ack(const ig_native_msg *m)
{
    ig_inertial pl;
    memset(&pl, 0, sizeof pl);
    pl.mass_kg = (double)m->config_ack.applied.mass_kg;
    for (int k = 0; k < 3; k++) {
        pl.com_m[k] = (double)m->config_ack.applied.com_m[k];
    }
    if (m->config_ack.applied.has_inertia) {
        for (int k = 0; k < 6; k++) {
            pl.inertia_kgm2[k] = (double)m->config_ack.applied.inertia_kgm2[k];
        }
    }
    (void)ig_rbd_set_payload_d(&g_model, pl.mass_kg > 0.0 ? &pl : NULL);
}

static unsigned exact_recheck(const char *path, const ig_robot_desc *robot, const ig_monitor_config *mc,
                              const ig_collision_params *cp, double allowance, double scale, bool quiet,
                              unsigned *sims, double *worst)
{
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        return 1u;
    }
    static const char *const rn[] = {"frontal", "nasal", "larynx", "chest"};
    ig_audit_candump_reader rd;
    ig_audit_candump_reader_init(&rd, fp, path);
    ig_native_rx rx;
    (void)ig_native_rx_init(&rx, 14u);
    (void)ig_rbd_set_payload_d(&g_model, NULL);
    double q[IG_MAX_JOINTS] = {0};
    bool have = false, valid = false;
    unsigned viol = 0;
    *worst = 0.0;
    ig_audit_candump_record rec;
    char err[300];
    while (ig_audit_candump_next(&rd, &rec, err, sizeof err) == IG_OK) {
        ig_native_msg m;
        const ig_status ds = ig_native_decode(&rx, &rec.frame, &m);
        ig_native_rx_cycle_end(&rx);
        if (ds != IG_OK) {
            continue;
        }
        if (m.kind == IG_NATIVE_MSG_JOINT_STATES_FD && m.joint_states.n_joints == robot->n_joints) {
            have = true;
            valid = joint_states_to_q(robot, (double)mc->pos_margin_rad, &m, q);
        } else if (m.kind == IG_NATIVE_MSG_CONFIG_ACK || m.kind == IG_NATIVE_MSG_CONFIG_ACK_FD) {
            apply_config_ack(&m);
        } else if (m.kind == IG_NATIVE_MSG_VEL_CLAMPED_FD && have && valid &&
                   ig_rbd_update_d(&g_model, q, &g_st) == IG_OK) {
            double dq[IG_MAX_JOINTS] = {0};
            for (uint8_t j = 0; j < robot->n_joints; j++) {
                dq[j] = scale * (double)m.vel_all.dq_rad_s[j];
            }
            for (uint8_t p = 0; p < robot->n_points; p++) {
                if ((mc->point_mask & (1u << p)) == 0u) {
                    continue;
                }
                double v[3];
                ig_rbd_point_velocity_d(&g_st, p, dq, v);
                const double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                if (speed <= (double)mc->direction_eps_m_s) {
                    continue;
                }
                const double mass = ig_rbd_reflected_mass_along_d(&g_st, p, v);
                const int k = bucket_of(mass);
                for (int r = 0; r < IG_REGION_COUNT; r++) {
                    for (int c = 0; c < IG_CONTACT_COUNT; c++) {
                        if (!g_b[r][c][k].failed) {
                            continue;
                        }
                        const double ratio = model_ratio(cp, mc, r, c, mass, speed + allowance);
                        (*sims)++;
                        *worst = ratio > *worst ? ratio : *worst;
                        if (ratio > 1.0) {
                            viol++;
                            if (viol >= EXACT_STOP_AFTER) {
                                fclose(fp);
                                return viol; /* enough to fail; the rest would only cost time */
                            }
                            if (!quiet) {
                                printf("hil-check: VIOLATION %s %s: point %u, mass %.4f kg, impact speed %.4f m/s "
                                       "(log line %llu): (F x U)/tolerance %.4f\n",
                                       rn[r], c == 0 ? "free" : "clamped", (unsigned)p, mass, speed + allowance,
                                       (unsigned long long)rd.line_no, ratio);
                            }
                        }
                    }
                }
            }
        } else {
            /* not needed */
        }
    }
    fclose(fp);
    return viol;
}

int main(int argc, char **argv)
{
    const char *robot_name = NULL;
    const char *log_path = NULL;
    unsigned long rate_hz = 1000;
    bool quiet = false;
    double scale = 1.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--robot") == 0 && i + 1 < argc) {
            robot_name = argv[++i];
        } else if (strcmp(argv[i], "--rate") == 0 && i + 1 < argc) {
            char *end = NULL;
            rate_hz = strtoul(argv[++i], &end, 10);
            if (*end != '\0' || rate_hz < 10 || rate_hz > 4000) {
                fprintf(stderr, "ig-hil-check: --rate: expected 10..4000 (Hz)\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--scale") == 0 && i + 1 < argc) {
            char *end = NULL;
            scale = strtod(argv[++i], &end);
            if (*end != '\0' || !(scale > 0.0) || scale > 100.0) {
                fprintf(stderr, "ig-hil-check: --scale: expected a factor in (0, 100]\n");
                return 2;
            }
        } else if (strcmp(argv[i], "--quiet") == 0) {
            quiet = true;
        } else if (argv[i][0] != '-' && log_path == NULL) {
            log_path = argv[i];
        } else {
            fprintf(stderr, "ig-hil-check: unknown argument '%s' (--robot R [--rate HZ] [--scale K] [--quiet] LOG)\n", argv[i]);
            return 2;
        }
    }
    const ig_robot_desc *robot = robot_name != NULL ? ig_robot_find(robot_name) : NULL;
    if (robot == NULL || log_path == NULL) {
        fprintf(stderr, "ig-hil-check: --robot: a known robot and a LOG are required\n");
        return 2;
    }
    ig_monitor_config mc;
    ig_monitor_config_default(&mc, robot);
    const double cycle_s = 1.0 / (double)rate_hz;
    const double allowance = (double)mc.cart_accel_max_m_s2 * (cycle_s + (double)mc.latency_s);

    if (ig_rbd_model_init_d(&g_model, robot) != IG_OK) {
        fprintf(stderr, "ig-hil-check: the rigid-body model refused '%s'\n", robot->name);
        return 2;
    }
    FILE *fp = fopen(log_path, "r");
    if (fp == NULL) {
        fprintf(stderr, "ig-hil-check: cannot read '%s'\n", log_path);
        return 2;
    }
    ig_audit_candump_reader rd;
    ig_audit_candump_reader_init(&rd, fp, log_path);
    ig_native_rx rx;
    (void)ig_native_rx_init(&rx, 14u);
    const uint8_t n = robot->n_joints;
    double q[IG_MAX_JOINTS] = {0};
    bool have_state = false, state_valid = false, answered = true;
    uint64_t t_state = 0, t_state_prev = 0;
    uint64_t n_states = 0, n_clamped = 0, n_checked = 0, n_unanswered = 0, n_invalid_state = 0, n_no_state = 0;
    uint64_t n_points_checked = 0, n_points_still = 0, n_bad_frames = 0;
    ig_audit_candump_record rec;
    char err[300];
    ig_status st;
    while ((st = ig_audit_candump_next(&rd, &rec, err, sizeof err)) == IG_OK) {
        ig_native_msg m;
        ig_status ds = ig_native_decode(&rx, &rec.frame, &m);
        ig_native_rx_cycle_end(&rx);
        if (ds == IG_NATIVE_NOT_MINE) {
            continue;
        }
        if (ds != IG_OK) {
            n_bad_frames++;
            continue;
        }
        if (m.kind == IG_NATIVE_MSG_JOINT_STATES_FD && m.joint_states.n_joints == n) {
            if (have_state && !answered) {
                n_unanswered++;
            }
            n_states++;
            t_state_prev = t_state;
            t_state = rec.time_us;
            if (have_state && g_ncyc < MAX_SAMPLES) {
                g_cyc[g_ncyc++] = 1e-6 * (double)(t_state - t_state_prev);
            }
            have_state = true;
            answered = false;
            state_valid = joint_states_to_q(robot, (double)mc.pos_margin_rad, &m, q);
        } else if (m.kind == IG_NATIVE_MSG_CONFIG_ACK || m.kind == IG_NATIVE_MSG_CONFIG_ACK_FD) {
            apply_config_ack(&m);
        } else if (m.kind == IG_NATIVE_MSG_VEL_CLAMPED_FD) {
            n_clamped++;
            if (!have_state) {
                n_no_state++;
                continue;
            }
            if (!answered) {
                answered = true;
                if (g_nlat < MAX_SAMPLES) {
                    g_lat[g_nlat++] = 1e-6 * (double)(rec.time_us - t_state);
                }
            }
            if (!state_valid || ig_rbd_update_d(&g_model, q, &g_st) != IG_OK) {
                n_invalid_state++;
                continue;
            }
            n_checked++;
            double dq[IG_MAX_JOINTS] = {0};
            for (uint8_t j = 0; j < n; j++) {
                dq[j] = scale * (double)m.vel_all.dq_rad_s[j];
            }
            for (uint8_t p = 0; p < robot->n_points; p++) {
                if ((mc.point_mask & (1u << p)) == 0u) {
                    continue;
                }
                double v[3];
                ig_rbd_point_velocity_d(&g_st, p, dq, v);
                double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                if (speed <= (double)mc.direction_eps_m_s) {
                    n_points_still++;
                    continue;
                }
                n_points_checked++;
                double mass = ig_rbd_reflected_mass_along_d(&g_st, p, v);
                double vi = speed + allowance;
                int k = bucket_of(mass);
                for (int r = 0; r < IG_REGION_COUNT; r++) {
                    for (int c = 0; c < IG_CONTACT_COUNT; c++) {
                        if (!mc.region_guarded[r] || !mc.contact_guarded[c]) {
                            continue;
                        }
                        bucket *b = &g_b[r][c][k];
                        if (!b->used || vi > b->v_max) {
                            b->v_max = vi;
                            b->line = rd.line_no;
                            b->used = true;
                        }
                    }
                }
            }
        } else {
            /* other frames: not needed for the checks */
        }
    }
    fclose(fp);
    if (st != IG_E_EMPTY) {
        fprintf(stderr, "ig-hil-check: %s\n", err);
        return 2;
    }
    if (have_state && !answered) {
        n_unanswered++;
    }
    /* the full model, once per bucket, region and contact case */
    ig_collision_params cp;
    ig_collision_params_default(&cp);
    unsigned sims = 0, violations = 0, n_failed_buckets = 0;
    double worst = 0.0, worst_m = 0.0, worst_v = 0.0;
    int worst_r = -1;
    uint64_t worst_line = 0;
    static const char *const rn[] = {"frontal", "nasal", "larynx", "chest"};
    for (int r = 0; r < IG_REGION_COUNT; r++) {
        for (int c = 0; c < IG_CONTACT_COUNT; c++) {
            for (int k = 0; k < N_BUCKETS; k++) {
                bucket *b = &g_b[r][c][k];
                if (!b->used) {
                    continue;
                }
                double mk = bucket_mass(k);
                double ratio = model_ratio(&cp, &mc, r, c, mk, b->v_max);
                sims++;
                if (ratio > worst) {
                    worst = ratio;
                    worst_m = mk;
                    worst_v = b->v_max;
                    worst_r = r;
                    worst_line = b->line;
                }
                if (ratio > 1.0) {
                    /* the bucket's bound (upper mass, largest speed) fails:
                     * decided case by case at the exact mass below */
                    b->failed = true;
                    n_failed_buckets++;
                }
            }
        }
    }
    double worst_exact = 0.0;
    if (n_failed_buckets > 0u) {
        violations = exact_recheck(log_path, robot, &mc, &cp, allowance, scale, quiet, &sims, &worst_exact);
    }
    printf("hil-check: %llu clamped commands, %llu checked against the full model (%llu point cases; %llu points "
           "without motion, %llu commands at a rejected state, %llu before any state), %u model runs; worst bucket "
           "bound (F x U)/tolerance %.4f (%s, mass <= %.3f kg, impact speed %.4f m/s, log line %llu); %u bucket "
           "bounds above 1 re-checked case by case (worst exact %.4f); violations %u\n",
           (unsigned long long)n_clamped, (unsigned long long)n_checked, (unsigned long long)n_points_checked,
           (unsigned long long)n_points_still, (unsigned long long)n_invalid_state, (unsigned long long)n_no_state,
           sims, worst, worst_r >= 0 ? rn[worst_r] : "-", worst_m, worst_v, (unsigned long long)worst_line,
           n_failed_buckets, worst_exact, violations);
    qsort(g_lat, g_nlat, sizeof g_lat[0], cmp_d);
    double jit[MAX_SAMPLES];
    size_t nj = g_ncyc;
    for (size_t i = 0; i < nj; i++) {
        jit[i] = fabs(g_cyc[i] - cycle_s);
    }
    qsort(g_cyc, g_ncyc, sizeof g_cyc[0], cmp_d);
    qsort(jit, nj, sizeof jit[0], cmp_d);
    size_t over = 0;
    for (size_t i = 0; i < g_ncyc; i++) {
        over += g_cyc[i] > cycle_s ? 1u : 0u;
    }
    printf("hil-figures: state frames %llu, clamped frames %llu, unanswered state frames %llu, frames refused by "
           "the E2E check %llu\n",
           (unsigned long long)n_states, (unsigned long long)n_clamped, (unsigned long long)n_unanswered,
           (unsigned long long)n_bad_frames);
    printf("hil-figures: latency state-in -> clamped-out median %.1f us, p99 %.1f us, max %.1f us (%zu cycles)\n",
           pct(g_lat, g_nlat, 0.5) * 1e6, pct(g_lat, g_nlat, 0.99) * 1e6, g_nlat ? g_lat[g_nlat - 1] * 1e6 : (double)NAN,
           g_nlat);
    printf("hil-figures: cycle time median %.1f us, p99 %.1f us, max %.1f us; |cycle - %.0f us| median %.1f us, "
           "p99 %.1f us, max %.1f us; cycles longer than the period %zu of %zu\n",
           pct(g_cyc, g_ncyc, 0.5) * 1e6, pct(g_cyc, g_ncyc, 0.99) * 1e6, g_ncyc ? g_cyc[g_ncyc - 1] * 1e6 : (double)NAN,
           cycle_s * 1e6, pct(jit, nj, 0.5) * 1e6, pct(jit, nj, 0.99) * 1e6, nj ? jit[nj - 1] * 1e6 : (double)NAN, over,
           g_ncyc);
    printf("hil-figures: unanswered %llu of %llu\n", (unsigned long long)n_unanswered, (unsigned long long)n_states);
    return violations == 0 ? 0 : 1;
}

/* bench-monitor: the cost of one monitor step per shipped robot with 3
 * monitored points, and of its models part (rigid-body update, reflected
 * masses, table/ISO lookups, predicted forces) alone.
 *
 *   build/bench-monitor                 prints "bench: NAME VALUE ns" lines
 *   build/bench-monitor --steps R N     runs N steps for robot R (for callgrind)
 *   build/bench-monitor --models R N    runs the models part N times (for callgrind)
 *
 * The inputs vary every cycle (a consistent joint motion and a command that
 * sweeps through clamped and unclamped values) so branch prediction sees
 * the monitor's real mix. Host only. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"
#include "models/core/ig_assert.h"
#include "models/rbd/ig_robot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static ig_monitor_config g_cfg;
static ig_monitor_state g_s;
static ig_monitor_inputs g_in;
static ig_monitor_outputs g_out;
static float g_q[IG_MAX_JOINTS];
static float g_dq[IG_MAX_JOINTS];
static volatile float g_sink;

static const ig_robot_desc *setup(const char *name)
{
    const ig_robot_desc *d = ig_robot_find(name);
    if (d == NULL) {
        fprintf(stderr, "bench-monitor: unknown robot '%s'\n", name);
        exit(2);
    }
    ig_assert_reset();
    memset(&g_out, 0, sizeof g_out);
    ig_monitor_config_default(&g_cfg, d);
    g_cfg.point_mask = (uint8_t)((d->n_points >= 3u) ? 0x07u : ((1u << d->n_points) - 1u));
    if (ig_monitor_init(&g_s, &g_cfg) != IG_OK) {
        fprintf(stderr, "bench-monitor: configuration refused: %s\n", ig_monitor_fault_name(g_s.fault));
        exit(2);
    }
    ig_monitor_inputs_clear(&g_in);
    for (int j = 0; j < (int)d->n_joints; j++) {
        g_q[j] = (float)(d->joints[j].pos_min + 0.4 * (d->joints[j].pos_max - d->joints[j].pos_min));
        g_dq[j] = 0.0f;
    }
    return d;
}

static void next_inputs(const ig_robot_desc *d, long k)
{
    /* the drives follow the last clamped command; the command sweeps
     * -0.6..0.6 rad/s (a triangle wave, alternating signs per joint) so the clamp acts part of the time */
    long ph = k % 1000;
    float c = 1.2f * (float)((ph < 500) ? ph : (1000 - ph)) / 500.0f - 0.6f; /* triangle, mean 0 */
    for (int j = 0; j < (int)d->n_joints; j++) {
        float w = g_out.dq_out_rad_s[j];
        g_q[j] += 0.5f * (g_dq[j] + w) * g_cfg.cycle_s;
        g_dq[j] = w;
        g_in.q_rad[j] = g_q[j];
        g_in.dq_rad_s[j] = w;
        g_in.meas_age_cycles[j] = 0u;
        g_in.dq_cmd_rad_s[j] = ((j & 1) == 0) ? c : -c;
        g_in.cmd_age_cycles[j] = 0u;
    }
}

static void models_part(void)
{
    float dq_cmd[IG_MAX_JOINTS];
    memcpy(dq_cmd, g_in.dq_cmd_rad_s, sizeof dq_cmd);
    (void)ig_rbd_update_f(&g_s.model, g_in.q_rad, &g_s.rbd);
    float acc = 0.0f;
    ig_monitor_cycle cy;
    ig_monitor_prepare_cycle(&g_s, g_in.dq_rad_s, dq_cmd, &cy);
    for (uint32_t c = 0u; c < (uint32_t)g_s.surface.n_capsules; c++) {
        ig_monitor_point_eval e;
        ig_monitor_eval_capsule(&g_s, &cy, (uint8_t)c, &e);
        acc += e.alpha;
    }
    for (uint32_t p = 0u; p < 3u && p < (uint32_t)g_cfg.robot->n_points; p++) {
        ig_monitor_point_eval e;
        ig_monitor_eval_point(&g_s, &cy, (uint8_t)p, g_in.dq_rad_s, dq_cmd, &e);
        /* the predicted forces as the step computes them */
        float f[IG_REGION_COUNT];
        float lim[IG_REGION_COUNT];
        ig_monitor_point_forces(&g_s, &e, e.speed_cmd_m_s, f, lim);
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            acc += f[r];
        }
        acc += e.alpha;
    }
    g_sink = acc;
}

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

/* Blocks of 100 steps and 100 models-only evaluations alternate on the same
 * motion; the fastest block of each kind is taken (the least disturbed by
 * the other jobs on the machine), and the input generation's own time is
 * measured the same way and subtracted. */
static void bench_robot(const char *name)
{
    const long block = 100;
    const int n_blocks = 400;
    double best_step = 1e30;
    double best_models = 1e30;
    double best_gen = 1e30;
    const ig_robot_desc *d = setup(name);
    long k = 0;
    for (int b = 0; b < n_blocks; b++) {
        double t0 = now_ns();
        for (long i = 0; i < block; i++) {
            next_inputs(d, k + i);
            ig_monitor_step(&g_s, &g_in, &g_out);
        }
        double t1 = now_ns();
        /* the models part on the next inputs, then the positions restored so
         * the monitor's consistency check sees an unbroken motion */
        float q_save[IG_MAX_JOINTS];
        float dq_save[IG_MAX_JOINTS];
        memcpy(q_save, g_q, sizeof q_save);
        memcpy(dq_save, g_dq, sizeof dq_save);
        double t2 = now_ns();
        for (long i = 0; i < block; i++) {
            next_inputs(d, k + i);
            models_part();
        }
        double t3 = now_ns();
        for (long i = 0; i < block; i++) {
            next_inputs(d, k + i);
        }
        double t4 = now_ns();
        memcpy(g_q, q_save, sizeof q_save);
        memcpy(g_dq, dq_save, sizeof dq_save);
        k += block;
        best_step = fmin(best_step, (t1 - t0) / (double)block);
        best_models = fmin(best_models, (t3 - t2) / (double)block);
        best_gen = fmin(best_gen, (t4 - t3) / (double)block);
    }
    if (g_out.state != IG_MONITOR_RUN) {
        fprintf(stderr, "bench-monitor: %s left RUN (%s)\n", name, ig_monitor_fault_name(g_out.fault));
        exit(1);
    }
    double step = best_step - best_gen;
    double models = best_models - best_gen;
    printf("bench: monitor_step_%s_ns %.0f ns\n", name, step);
    printf("bench: monitor_step_%s_models_ns %.0f ns\n", name, models);
    printf("bench: monitor_step_%s_rest_ns %.0f ns\n", name, fmax(step - models, 0.0));
}

int main(int argc, char **argv)
{
    if ((argc == 4) && ((strcmp(argv[1], "--steps") == 0) || (strcmp(argv[1], "--models") == 0))) {
        const ig_robot_desc *d = setup(argv[2]);
        long n = strtol(argv[3], NULL, 10);
        bool models = strcmp(argv[1], "--models") == 0;
        for (long k = 0; k < 20; k++) {
            next_inputs(d, k);
            ig_monitor_step(&g_s, &g_in, &g_out);
        }
        if (models) {
            memset(g_out.dq_out_rad_s, 0, sizeof g_out.dq_out_rad_s);
        }
        for (long k = 0; k < n; k++) {
            next_inputs(d, k);
            if (models) {
                models_part();
            } else {
                ig_monitor_step(&g_s, &g_in, &g_out);
            }
        }
        return (models || (g_out.state == IG_MONITOR_RUN)) ? 0 : 1;
    }
    if (argc != 1) {
        fprintf(stderr, "usage: bench-monitor [--steps|--models ROBOT N]\n");
        return 2;
    }
    const char *robots[] = {"panda", "panda_hand", "iiwa14", "ur5e"};
    for (size_t i = 0; i < sizeof robots / sizeof robots[0]; i++) {
        bench_robot(robots[i]);
    }
    return 0;
}

/* Instruction counts on the Cortex-M4F (qemu, -icount shift=0; method in
 * tests/target/ig_target.h), printed as "icount NAME VALUE":
 *  - rbd_eval_panda: one full evaluation of the Panda: ig_rbd_update_f
 *    (forward kinematics, Jacobians of the monitored points, mass matrix,
 *    Cholesky, Lambda_v^-1 per point) plus the reflected mass along a
 *    direction for 3 monitored points (issue 4's benchmark definition);
 *  - monitor_step_panda: one ig_monitor_step of the default configuration
 *    for the Panda, in RUN (the step's cost does not depend on the inputs,
 *    issue 5; the state is checked and printed).
 * Each only when its module is part of the build. */
#include "tests/target/ig_target.h"

#include <stdint.h>

#if defined(IG_VEC_HAVE_RBD) && IG_VEC_HAVE_RBD
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#endif
#if defined(IG_VEC_HAVE_MONITOR) && IG_VEC_HAVE_MONITOR
#include "firmware/monitor/ig_monitor.h"
#endif

void ig_vec_count(void);

#define COUNT_REPS 50u

#if defined(IG_VEC_HAVE_RBD) && IG_VEC_HAVE_RBD
static ig_rbd_model_f cnt_model;
static ig_rbd_state_f cnt_state;
static float cnt_q[IG_MAX_JOINTS];
static volatile float cnt_sink;
static uint8_t cnt_points;

static void count_rbd_eval(void *ctx)
{
    static const float u[3] = {0.6f, 0.0f, -0.8f};
    (void)ctx;
    float sum = 0.0f;
    if (ig_rbd_update_f(&cnt_model, cnt_q, &cnt_state) == IG_OK) {
        for (uint8_t p = 0u; p < cnt_points; p++) {
            sum += ig_rbd_reflected_mass_along_f(&cnt_state, p, u);
        }
    }
    cnt_sink = sum;
}

static void count_rbd(void)
{
    const ig_robot_desc *d = ig_robot_find("panda");
    if ((d == NULL) || (ig_rbd_model_init_f(&cnt_model, d) != IG_OK)) {
        ig_target_puts("icount rbd_eval_panda unavailable\n");
        return;
    }
    for (uint32_t j = 0u; (j < d->n_joints) && (j < IG_MAX_JOINTS); j++) {
        cnt_q[j] = (float)(0.5 * (d->joints[j].pos_min + d->joints[j].pos_max));
    }
    cnt_points = (d->n_points < 3u) ? d->n_points : 3u;
    ig_target_put_kv_u32("rbd_points_counted", cnt_points);
    ig_target_put_kv_u32("icount rbd_eval_panda", ig_target_count_instr(count_rbd_eval, 0, COUNT_REPS));
}
#endif

#if defined(IG_VEC_HAVE_MONITOR) && IG_VEC_HAVE_MONITOR
static ig_monitor_config mon_cfg;
static ig_monitor_state mon_state;
static ig_monitor_inputs mon_in;
static ig_monitor_outputs mon_out;

static void count_monitor_step(void *ctx)
{
    (void)ctx;
    ig_monitor_step(&mon_state, &mon_in, &mon_out);
}

static void count_monitor(void)
{
    const ig_robot_desc *d = ig_robot_find("panda");
    ig_monitor_config_default(&mon_cfg, d);
    if ((d == NULL) || (ig_monitor_init(&mon_state, &mon_cfg) != IG_OK)) {
        ig_target_puts("icount monitor_step_panda unavailable\n");
        return;
    }
    ig_monitor_inputs_clear(&mon_in);
    for (uint32_t j = 0u; (j < d->n_joints) && (j < IG_MAX_JOINTS); j++) {
        /* standing still mid-range, commanded 0.3 rad/s: a RUN cycle */
        mon_in.q_rad[j] = (float)(0.5 * (d->joints[j].pos_min + d->joints[j].pos_max));
        mon_in.dq_rad_s[j] = 0.0f;
        mon_in.meas_age_cycles[j] = 0u;
        mon_in.dq_cmd_rad_s[j] = 0.3f;
        mon_in.cmd_age_cycles[j] = 0u;
    }
    for (uint32_t k = 0u; k < 1000u; k++) {
        ig_monitor_step(&mon_state, &mon_in, &mon_out);
        if (mon_out.state == IG_MONITOR_RUN) {
            break;
        }
    }
    ig_target_put_kv_u32("monitor_state_before", (uint32_t)mon_out.state);
    uint32_t n = ig_target_count_instr(count_monitor_step, 0, COUNT_REPS);
    ig_target_put_kv_u32("monitor_state_after", (uint32_t)mon_out.state);
    ig_target_put_kv_u32("icount monitor_step_panda", n);
}
#endif

void ig_vec_count(void)
{
#if defined(IG_VEC_HAVE_RBD) && IG_VEC_HAVE_RBD
    count_rbd();
#endif
#if defined(IG_VEC_HAVE_MONITOR) && IG_VEC_HAVE_MONITOR
    count_monitor();
#endif
}

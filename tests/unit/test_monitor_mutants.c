/* Tests of firmware/monitor written to kill the mutants `make mutation`
 * found surviving (scripts/mutation/mutations.txt; docs/testing.md
 * "Mutation check"): each checks one documented rule at its boundary.
 *   - the lower position margin (pos_min - pos_margin_rad) and the range
 *     checks of negative measured and commanded velocities;
 *   - data loss during a safe stop is category 0 at once (docs/monitor.md:
 *     "every joint's measured data older than stale_cycles, in RUN/SAFE_STOP");
 *   - the clamp keeps its relative speed margin: for the limiting named point
 *     |v_clamped| (1 + margin / 2) + allowance <= v_allowed;
 *   - a reset is refused while an integrity event is reported; persistent
 *     measured faults stop in category 0; a safe stop ends at its timeout. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"
#include "models/core/ig_assert.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static ig_monitor_config g_cfg;
static ig_monitor_state g_s;
static ig_monitor_inputs g_in;
static ig_monitor_outputs g_out;
static const ig_robot_desc *g_robot;

static void config_iso(void)
{
    g_robot = ig_robot_find("panda");
    ig_monitor_config_default(&g_cfg, g_robot);
    g_cfg.basis = IG_MONITOR_BASIS_ISO;
    g_cfg.map = NULL;
}

/* fills the inputs: measured q (velocity 0, fresh), command cmd (NULL: 0) */
static void fill(const float *q, const float *cmd)
{
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.q_rad[j] = q[j];
        g_in.dq_rad_s[j] = 0.0f;
        g_in.meas_age_cycles[j] = 0u;
        g_in.dq_cmd_rad_s[j] = (cmd != NULL) ? cmd[j] : 0.0f;
        g_in.cmd_age_cycles[j] = 0u;
    }
}

static void to_run_at(const float *q)
{
    ig_assert_reset();
    IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
    ig_monitor_inputs_clear(&g_in);
    for (int k = 0; k < (int)g_cfg.startup_cycles; k++) {
        fill(q, NULL);
        ig_monitor_step(&g_s, &g_in, &g_out);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
}

static void mid(float *q)
{
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        q[j] = (float)(0.5 * (g_robot->joints[j].pos_min + g_robot->joints[j].pos_max));
    }
}

/* killed mutant mon-pos-range-lo: the lower end of the accepted range is
 * pos_min - pos_margin_rad, exactly (at it accepted, one float below and
 * 0.03 rad below refused) */
static void test_lower_position_margin(void)
{
    config_iso();
    float q[IG_MAX_JOINTS];
    mid(q);
    const float lo = (float)g_robot->joints[1].pos_min - g_cfg.pos_margin_rad;
    const float vals[4] = {nextafterf(lo, 10.0f), lo, nextafterf(lo, -10.0f), lo - 0.03f};
    const bool accept[4] = {true, true, false, false};
    for (int i = 0; i < 4; i++) {
        to_run_at(q);
        uint32_t before = g_out.counters.meas_pos_range;
        float qi[IG_MAX_JOINTS];
        memcpy(qi, q, sizeof qi);
        qi[1] = vals[i];
        fill(qi, NULL);
        g_s.have_last[1] = false; /* the range check alone, not the consistency check */
        ig_monitor_step(&g_s, &g_in, &g_out);
        IG_CHECK_EQ_INT(g_out.counters.meas_pos_range == before, accept[i]);
    }
}

/* killed mutants mon-vel-range-ge, mon-cmd-range: |dq| and |command| are
 * checked, so a negative velocity beyond the limit is refused too */
static void test_negative_velocity_range(void)
{
    config_iso();
    float q[IG_MAX_JOINTS];
    mid(q);
    const float lim = (float)g_robot->joints[0].vel_max * (1.0f + g_cfg.vel_margin_rel);
    const float vals[3] = {-nextafterf(lim, 0.0f), -lim, -nextafterf(lim, 100.0f)};
    const bool accept[3] = {true, true, false};
    for (int i = 0; i < 3; i++) {
        to_run_at(q);
        uint32_t before_m = g_out.counters.meas_vel_range;
        uint32_t before_c = g_out.counters.cmd_vel_range;
        fill(q, NULL);
        g_in.dq_rad_s[0] = vals[i];
        g_in.dq_cmd_rad_s[0] = vals[i];
        g_s.have_last[0] = false;
        ig_monitor_step(&g_s, &g_in, &g_out);
        IG_CHECK_EQ_INT(g_out.counters.meas_vel_range == before_m, accept[i]);
        IG_CHECK_EQ_INT(g_out.counters.cmd_vel_range == before_c, accept[i]);
    }
}

/* killed mutant mon-data-loss-off: in SAFE_STOP the loss of every joint's
 * data is category 0 in the same cycle */
static void test_data_loss_during_safe_stop(void)
{
    config_iso();
    float q[IG_MAX_JOINTS];
    mid(q);
    to_run_at(q);
    /* a NaN command on input_fault_cycles + 1 cycles: SAFE_STOP (category 1) */
    for (int i = 0; i <= (int)g_cfg.input_fault_cycles; i++) {
        fill(q, NULL);
        g_in.dq_cmd_rad_s[2] = NAN;
        ig_monitor_step(&g_s, &g_in, &g_out);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_SAFE_STOP);
    IG_CHECK(!g_out.stop_output);
    fill(q, NULL);
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.meas_age_cycles[j] = (uint16_t)(g_cfg.stale_cycles + 1u);
    }
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_DATA_LOSS);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
}

/* killed mutant clamp-speed-margin: where the clamp binds, the limiting
 * point's clamped speed keeps the relative margin IG_MONITOR_SPEED_MARGIN_REL
 * (it covers the float rounding of alpha * command): half of it must be
 * left between |v_clamped| + allowance and v_allowed */
static void test_clamp_keeps_its_speed_margin(void)
{
    config_iso();
    memset(g_cfg.region_guarded, 0, sizeof g_cfg.region_guarded);
    g_cfg.region_guarded[IG_REGION_NASAL] = true;
    g_cfg.contact_guarded[IG_CONTACT_CLAMPED] = false;
    g_cfg.point_mask = 1u;
    g_cfg.capsule_mask = 0u; /* the named point alone (the surface has its own tests) */
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 15u);
    int bound = 0;
    for (int t = 0; t < 200; t++) {
        float q[IG_MAX_JOINTS];
        float cmd[IG_MAX_JOINTS];
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            q[j] = (float)ig_test_rng_uniform(&rng, g_robot->joints[j].pos_min, g_robot->joints[j].pos_max);
            cmd[j] = (float)ig_test_rng_uniform(&rng, -1.0, 1.0);
        }
        to_run_at(q);
        fill(q, cmd);
        ig_monitor_step(&g_s, &g_in, &g_out);
        const ig_monitor_point_out *p = &g_out.point[0];
        if (g_out.limiting_point == 0 && g_out.alpha > 0.0f && g_out.alpha < 1.0f) {
            bound++;
            double lhs = (double)p->speed_clamped_m_s * (1.0 + 0.5 * (double)IG_MONITOR_SPEED_MARGIN_REL) +
                         (double)p->allowance_m_s;
            IG_CHECK_LE(lhs, (double)p->v_allowed_m_s);
        }
    }
    IG_CHECK_GT(bound, 20);
}

/* killed mutant mon-reset-integrity: a reset request is refused in a cycle
 * that still reports an integrity event (here a second sender on a command
 * id), even at standstill with valid data; one without it is accepted */
static void test_reset_refused_during_an_integrity_event(void)
{
    config_iso();
    float q[IG_MAX_JOINTS];
    mid(q);
    to_run_at(q);
    fill(q, NULL);
    g_in.cycle_break = true;
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_CYCLE_BREAK);
    /* a second sender on a command id in the reset's cycle (a cycle break
     * there is latched again before the reset is looked at) */
    fill(q, NULL);
    g_in.cycle_break = false;
    g_in.cmd_second_sender = true;
    g_in.fault_reset_request = true;
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT); /* refused: the event is still there */
    fill(q, NULL);
    g_in.cmd_second_sender = false;
    g_in.fault_reset_request = true;
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP); /* accepted without it */
}

/* killed mutant mon-meas-fault-cat0: rejected measured data persisting for
 * input_fault_cycles + 1 cycles stop in category 0 even when the run of
 * invalid inputs began with a command fault (joint 0's command is checked
 * before joint 1's measurement, so the run's first kind is the command's) */
static void test_persistent_measured_fault_is_category_0(void)
{
    config_iso();
    float q[IG_MAX_JOINTS];
    mid(q);
    to_run_at(q);
    for (int i = 0; i <= (int)g_cfg.input_fault_cycles; i++) {
        fill(q, NULL);
        g_in.dq_cmd_rad_s[0] = NAN;
        g_in.dq_rad_s[1] = NAN;
        ig_monitor_step(&g_s, &g_in, &g_out);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
}

/* killed mutant mon-stop-timeout: a safe stop that neither reaches
 * standstill nor leaves the SS1-r envelope ends at stop_timeout_cycles
 * exactly (stop output, stop_by_timeout). The timeout is set to the ramp
 * (300 cycles, the least the configuration accepts); the last joint follows
 * the envelope from 0.8 rad/s, one cycle ahead of it and 0.004 rad/s above
 * its ramp, so it is still above standstill_rad_s when the timeout comes;
 * the command stays refused (NaN), a category-1 stop. */
static void test_safe_stop_ends_at_the_timeout(void)
{
    config_iso();
    g_cfg.stop_timeout_cycles = g_cfg.stop_ramp_cycles;
    float q[IG_MAX_JOINTS];
    mid(q);
    to_run_at(q);
    const int j6 = (int)g_robot->n_joints - 1;
    const float w0 = 0.8f;
    const float lag = ceilf(g_cfg.latency_s / g_cfg.cycle_s) + 1.0f;
    float dq_prev = 0.0f;
    int stop_cycles = 0;
    bool stopping = false;
    for (int i = 0; i < 2000 && g_out.state != IG_MONITOR_FAULT; i++) {
        float w = w0;
        if (stopping) {
            float f = 1.0f - ((float)stop_cycles + 1.0f - lag) / (float)g_cfg.stop_ramp_cycles;
            w = w0 * fminf(fmaxf(f, 0.0f), 1.0f) + 0.004f;
            w = fminf(w, w0);
        }
        q[j6] += 0.5f * (dq_prev + w) * g_cfg.cycle_s; /* the trapezoid the consistency check expects */
        dq_prev = w;
        fill(q, NULL);
        g_in.dq_rad_s[j6] = w;
        if (i >= 2) {
            g_in.dq_cmd_rad_s[0] = NAN;
        }
        ig_monitor_step(&g_s, &g_in, &g_out);
        if (g_out.state == IG_MONITOR_SAFE_STOP) {
            stopping = true;
            stop_cycles++;
        }
    }
    printf("  %s after %d SAFE_STOP cycles, by timeout %d\n", ig_monitor_fault_name(g_out.fault), stop_cycles,
           g_out.stop_by_timeout ? 1 : 0);
    IG_CHECK(stopping);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_CMD_INVALID);
    IG_CHECK(g_out.stop_by_timeout);
    IG_CHECK(g_out.stop_output);
    /* SAFE_STOP shown on the cycle the stop began and on stop_timeout_cycles
     * - 1 ramp cycles after it; FAULT on the stop_timeout_cycles-th */
    IG_CHECK_EQ_INT(stop_cycles, (int)g_cfg.stop_timeout_cycles);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_lower_position_margin);
    IG_RUN(test_negative_velocity_range);
    IG_RUN(test_data_loss_during_safe_stop);
    IG_RUN(test_clamp_keeps_its_speed_margin);
    IG_RUN(test_reset_refused_during_an_integrity_event);
    IG_RUN(test_persistent_measured_fault_is_category_0);
    IG_RUN(test_safe_stop_ends_at_the_timeout);
    return ig_test_finish();
}

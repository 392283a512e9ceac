/* Unit tests of firmware/monitor: every fault reaches the safe stop within
 * its documented time (docs/monitor.md, "Faults"), the stop output behaves
 * as specified, every transition is logged, and every threshold is tested
 * exactly at, just below and just above. The ISO basis is used so these
 * tests depend on no generated table; the clamp's physics is tested in
 * test_monitor_limit.c and tests/property/test_monitor_safety.c. */
#include "firmware/monitor/ig_monitor.h"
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
static float g_q[IG_MAX_JOINTS];  /* current measured position (kept consistent) */
static float g_dq[IG_MAX_JOINTS]; /* current measured velocity */

static void base_config(void)
{
    g_robot = ig_robot_find("panda");
    ig_monitor_config_default(&g_cfg, g_robot);
    g_cfg.basis = IG_MONITOR_BASIS_ISO;
    g_cfg.map = NULL;
}

/* Standstill inputs at mid range; commands zero. */
static void start(void)
{
    ig_assert_reset();
    IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
    ig_monitor_inputs_clear(&g_in);
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_q[j] = (float)(0.5 * (g_robot->joints[j].pos_min + g_robot->joints[j].pos_max));
        g_dq[j] = 0.0f;
    }
}

/* One cycle with the current measured state (advanced by the trapezoid
 * rule from the previous one with new velocity dq_new) and command cmd. */
static void cycle_with(const float *dq_new, const float *cmd)
{
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        float dn = (dq_new != NULL) ? dq_new[j] : g_dq[j];
        g_q[j] += 0.5f * (g_dq[j] + dn) * g_cfg.cycle_s;
        g_dq[j] = dn;
        g_in.q_rad[j] = g_q[j];
        g_in.dq_rad_s[j] = g_dq[j];
        g_in.meas_age_cycles[j] = 0u;
        g_in.dq_cmd_rad_s[j] = (cmd != NULL) ? cmd[j] : 0.0f;
        g_in.cmd_age_cycles[j] = 0u;
    }
    ig_monitor_step(&g_s, &g_in, &g_out);
    g_in.payload_request = false;
    g_in.fault_reset_request = false;
}

static void cycles(int n)
{
    for (int i = 0; i < n; i++) {
        cycle_with(NULL, NULL);
    }
}

static void to_run(void)
{
    start();
    cycles((int)g_cfg.startup_cycles);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    IG_CHECK(!g_out.stop_output);
}

static const ig_monitor_transition *last_transition(void)
{
    return &g_out.log[(g_out.transition_count - 1u) % IG_MONITOR_LOG_LEN];
}

/* ---- start-up ---------------------------------------------------------- */

static void test_startup_needs_startup_cycles_of_valid_data(void)
{
    base_config();
    start();
    cycles((int)g_cfg.startup_cycles - 1);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP); /* just below */
    IG_CHECK(g_out.stop_output);
    IG_CHECK_EQ_DBL(g_out.alpha, 0.0);
    cycles(1); /* exactly at */
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    IG_CHECK(!g_out.stop_output);
    IG_CHECK_EQ_U(g_out.n_transitions_this_step, 1u);
    IG_CHECK_EQ_INT(last_transition()->from, IG_MONITOR_START_UP);
    IG_CHECK_EQ_INT(last_transition()->to, IG_MONITOR_RUN);
    IG_CHECK_EQ_U(last_transition()->cycle, g_cfg.startup_cycles);
}

static void test_startup_waits_with_missing_data(void)
{
    base_config();
    start();
    ig_monitor_inputs_clear(&g_in);
    for (int i = 0; i < 50; i++) {
        ig_monitor_step(&g_s, &g_in, &g_out);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP); /* no data: wait, no category-0 fault */
    IG_CHECK(g_out.stop_output);
    IG_CHECK(g_out.counters.meas_stale >= 50u);
    IG_CHECK_EQ_U(g_out.transition_count, 0u);
}

/* ---- category-1 input faults ------------------------------------------ */

typedef enum { K_NAN, K_POS, K_VEL, K_STALE_ONE, K_CMD_NAN, K_CMD_VEL, K_CMD_STALE } fault_kind;

static void inject(fault_kind k)
{
    switch (k) {
    case K_NAN:
        g_in.dq_rad_s[1] = NAN;
        break;
    case K_POS:
        g_in.q_rad[1] = (float)g_robot->joints[1].pos_max + 0.5f;
        break;
    case K_VEL:
        g_in.dq_rad_s[1] = 2.0f * (float)g_robot->joints[1].vel_max;
        break;
    case K_STALE_ONE:
        g_in.meas_age_cycles[1] = (uint16_t)(g_cfg.stale_cycles + 1u);
        break;
    case K_CMD_NAN:
        g_in.dq_cmd_rad_s[2] = NAN;
        break;
    case K_CMD_VEL:
        g_in.dq_cmd_rad_s[2] = 2.0f * (float)g_robot->joints[2].vel_max;
        break;
    default:
        g_in.cmd_age_cycles[2] = (uint16_t)(g_cfg.stale_cycles + 1u);
        break;
    }
}

/* One cycle of valid standstill inputs with a fault injected after filling. */
static void faulty_cycle(fault_kind k)
{
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.q_rad[j] = g_q[j];
        g_in.dq_rad_s[j] = g_dq[j];
        g_in.meas_age_cycles[j] = 0u;
        g_in.dq_cmd_rad_s[j] = 0.0f;
        g_in.cmd_age_cycles[j] = 0u;
    }
    inject(k);
    ig_monitor_step(&g_s, &g_in, &g_out);
}

/* Measured-data faults: standstill cannot be confirmed, so the stop
 * output comes at once (category 0, issue 12); command faults: a
 * category-1 stop supervised on the valid measured data. */
static void check_input_fault_cat0(fault_kind k, ig_monitor_fault expected)
{
    base_config();
    to_run();
    for (int i = 0; i < (int)g_cfg.input_fault_cycles; i++) {
        faulty_cycle(k);
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN); /* just below: ridden through */
        IG_CHECK(!g_out.stop_output);
    }
    uint32_t c0 = g_out.cycle;
    faulty_cycle(k); /* just above */
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, expected);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
    IG_CHECK_EQ_INT(last_transition()->from, IG_MONITOR_RUN);
    IG_CHECK_EQ_INT(last_transition()->to, IG_MONITOR_FAULT);
    IG_CHECK_EQ_U(last_transition()->cycle, c0 + 1u);
    for (int j = 0; j < IG_MAX_JOINTS; j++) {
        IG_CHECK_EQ_DBL(g_out.dq_out_rad_s[j], 0.0);
    }
    /* latched: valid data again does not leave FAULT without a reset */
    cycles(50);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK(g_out.stop_output);
}

static int check_input_fault(fault_kind k, ig_monitor_fault expected)
{
    /* just below the persistence threshold: no stop */
    base_config();
    to_run();
    for (int i = 0; i < (int)g_cfg.input_fault_cycles; i++) {
        faulty_cycle(k);
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
        IG_CHECK(!g_out.inputs_valid);
    }
    cycles(1);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    IG_CHECK(g_out.inputs_valid);
    /* just above: the (input_fault_cycles + 1)-th consecutive faulty cycle stops */
    for (int i = 0; i < (int)g_cfg.input_fault_cycles; i++) {
        faulty_cycle(k);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    uint32_t c0 = g_out.cycle;
    faulty_cycle(k);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_SAFE_STOP);
    IG_CHECK_EQ_INT(g_out.fault, expected);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT1);
    IG_CHECK(!g_out.stop_output); /* controlled stop: power stays on during the ramp */
    IG_CHECK_EQ_INT(last_transition()->to, IG_MONITOR_SAFE_STOP);
    IG_CHECK_EQ_U(last_transition()->cycle, c0 + 1u);
    IG_CHECK_EQ_INT(last_transition()->fault, expected);
    /* the fault persists; the stop output comes at standstill or at the timeout */
    int n = 0;
    while ((g_out.state == IG_MONITOR_SAFE_STOP) && (n < 100000)) {
        faulty_cycle(k);
        IG_CHECK(!g_out.stop_output || (g_out.state == IG_MONITOR_FAULT));
        n++;
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK(g_out.stop_output);
    IG_CHECK_LE(n, (double)g_cfg.stop_timeout_cycles);
    for (int j = 0; j < IG_MAX_JOINTS; j++) {
        IG_CHECK_EQ_DBL(g_out.dq_out_rad_s[j], 0.0);
    }
    return n;
}

static void test_persistent_meas_nan_stops(void)
{
    check_input_fault_cat0(K_NAN, IG_MONITOR_FAULT_MEAS_NONFINITE);
    IG_CHECK(g_out.counters.meas_nonfinite > 0u);
}
static void test_persistent_pos_range_stops(void)
{
    check_input_fault_cat0(K_POS, IG_MONITOR_FAULT_MEAS_POS_RANGE);
    IG_CHECK(g_out.counters.meas_pos_range > 0u);
}
static void test_persistent_vel_range_stops(void)
{
    check_input_fault_cat0(K_VEL, IG_MONITOR_FAULT_MEAS_VEL_RANGE);
    IG_CHECK(g_out.counters.meas_vel_range > 0u);
}
static void test_persistent_stale_joint_stops(void)
{
    check_input_fault_cat0(K_STALE_ONE, IG_MONITOR_FAULT_MEAS_STALE);
    IG_CHECK(g_out.counters.meas_stale > 0u);
}

/* A command fault stops in category 1; if the measured data then fail for
 * longer than input_fault_cycles during the ramp, the stop can no longer be
 * supervised: stop output at once. */
static void test_meas_fault_during_safe_stop_is_category_0(void)
{
    base_config();
    to_run();
    for (int i = 0; i <= (int)g_cfg.input_fault_cycles; i++) {
        faulty_cycle(K_CMD_STALE);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_SAFE_STOP);
    IG_CHECK(!g_out.stop_output);
    for (int i = 0; i < (int)g_cfg.input_fault_cycles; i++) {
        faulty_cycle(K_STALE_ONE);
        IG_CHECK(!g_out.stop_output || g_out.state == IG_MONITOR_FAULT);
    }
    faulty_cycle(K_STALE_ONE);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_MEAS_STALE);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
}
static void test_persistent_cmd_nan_stops(void)
{
    (void)check_input_fault(K_CMD_NAN, IG_MONITOR_FAULT_CMD_INVALID);
    IG_CHECK(g_out.counters.cmd_nonfinite > 0u);
    /* measured data valid and at rest: stop output at standstill, not by timeout */
    IG_CHECK(!g_out.stop_by_timeout);
}
static void test_persistent_cmd_vel_stops(void)
{
    (void)check_input_fault(K_CMD_VEL, IG_MONITOR_FAULT_CMD_INVALID);
    IG_CHECK(g_out.counters.cmd_vel_range > 0u);
}
static void test_persistent_cmd_stale_stops(void)
{
    (void)check_input_fault(K_CMD_STALE, IG_MONITOR_FAULT_CMD_STALE);
    IG_CHECK(g_out.counters.cmd_stale > 0u);
}

/* ---- thresholds: exactly at, just below, just above -------------------- */

static void test_position_margin_boundary(void)
{
    base_config();
    to_run();
    float hi = (float)g_robot->joints[1].pos_max + g_cfg.pos_margin_rad;
    float vals[3] = {nextafterf(hi, 0.0f), hi, nextafterf(hi, 10.0f)};
    bool expect_ok[3] = {true, true, false};
    for (int i = 0; i < 3; i++) {
        to_run();
        uint32_t before = g_out.counters.meas_pos_range;
        g_q[1] = vals[i];
        /* one sample at that position, consistent (velocity 0, so jump = inconsistent: avoid by
         * giving it as the first sample after a stale gap) */
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            g_in.q_rad[j] = g_q[j];
            g_in.dq_rad_s[j] = 0.0f;
            g_in.meas_age_cycles[j] = 0u;
            g_in.dq_cmd_rad_s[j] = 0.0f;
            g_in.cmd_age_cycles[j] = 0u;
        }
        g_s.have_last[1] = false; /* the range check alone, not the consistency check */
        ig_monitor_step(&g_s, &g_in, &g_out);
        IG_CHECK_EQ_INT(g_out.counters.meas_pos_range == before, expect_ok[i]);
    }
}

static void test_velocity_margin_boundary(void)
{
    base_config();
    float lim = (float)g_robot->joints[0].vel_max * (1.0f + g_cfg.vel_margin_rel);
    float vals[3] = {nextafterf(lim, 0.0f), lim, nextafterf(lim, 100.0f)};
    bool expect_ok[3] = {true, true, false};
    for (int i = 0; i < 3; i++) {
        to_run();
        uint32_t before_m = g_out.counters.meas_vel_range;
        uint32_t before_c = g_out.counters.cmd_vel_range;
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            g_in.q_rad[j] = g_q[j];
            g_in.dq_rad_s[j] = 0.0f;
            g_in.meas_age_cycles[j] = 0u;
            g_in.dq_cmd_rad_s[j] = 0.0f;
            g_in.cmd_age_cycles[j] = 0u;
        }
        g_in.dq_rad_s[0] = vals[i];
        g_in.dq_cmd_rad_s[0] = vals[i];
        g_s.have_last[0] = false;
        ig_monitor_step(&g_s, &g_in, &g_out);
        IG_CHECK_EQ_INT(g_out.counters.meas_vel_range == before_m, expect_ok[i]);
        IG_CHECK_EQ_INT(g_out.counters.cmd_vel_range == before_c, expect_ok[i]);
    }
}

static void test_stale_boundary(void)
{
    base_config();
    uint16_t ages[3] = {(uint16_t)(g_cfg.stale_cycles - 1u), g_cfg.stale_cycles, (uint16_t)(g_cfg.stale_cycles + 1u)};
    bool expect_ok[3] = {true, true, false};
    for (int i = 0; i < 3; i++) {
        to_run();
        uint32_t before = g_out.counters.meas_stale;
        uint32_t before_c = g_out.counters.cmd_stale;
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            g_in.meas_age_cycles[j] = 0u;
            g_in.cmd_age_cycles[j] = 0u;
        }
        g_in.meas_age_cycles[3] = ages[i];
        g_in.cmd_age_cycles[3] = ages[i];
        ig_monitor_step(&g_s, &g_in, &g_out);
        IG_CHECK_EQ_INT(g_out.counters.meas_stale == before, expect_ok[i]);
        IG_CHECK_EQ_INT(g_out.counters.cmd_stale == before_c, expect_ok[i]);
        IG_CHECK_EQ_INT(g_out.inputs_valid, expect_ok[i]);
    }
}

static void test_consistency_boundary(void)
{
    /* a joint moving at 1 rad/s; the position jumps by x * tol beyond the trapezoid */
    base_config();
    const float factors[3] = {0.5f, 0.9f, 1.5f};
    const bool expect_ok[3] = {true, true, false};
    for (int i = 0; i < 3; i++) {
        to_run();
        float dqv[IG_MAX_JOINTS] = {0};
        dqv[0] = 1.0f;
        cycle_with(dqv, NULL); /* ramps 0 -> 1 rad/s consistently */
        cycle_with(dqv, NULL);
        uint32_t before = g_out.counters.meas_inconsistent;
        g_q[0] += factors[i] * g_cfg.consistency_tol_rad; /* an extra jump */
        cycle_with(dqv, NULL);
        IG_CHECK_EQ_INT(g_out.counters.meas_inconsistent == before, expect_ok[i]);
    }
    /* velocity stuck at 0 while the position moves at 2 rad/s: inconsistent at once */
    to_run();
    uint32_t before = g_out.counters.meas_inconsistent;
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.q_rad[j] = g_q[j];
        g_in.dq_rad_s[j] = 0.0f;
    }
    g_in.q_rad[0] = g_q[0] + 2.0f * g_cfg.cycle_s;
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_U(g_out.counters.meas_inconsistent, before + 1u);
}

/* ---- overspeed (drives not following the clamp) ------------------------ */

static void test_overspeed_boundary_and_stop(void)
{
    base_config();
    to_run();
    /* measured joint 0 at 1.5 rad/s (the flange moves ~0.5 m/s), commanded 0:
     * far above any ISO face speed */
    float fast[IG_MAX_JOINTS] = {0};
    fast[0] = 1.5f;
    float slow[IG_MAX_JOINTS] = {0};
    for (int i = 0; i < (int)g_cfg.overspeed_cycles; i++) {
        cycle_with(fast, NULL);
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN); /* up to overspeed_cycles: tolerated */
    }
    cycle_with(slow, NULL); /* back within the limit: the run counter restarts */
    cycle_with(slow, NULL);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    for (int i = 0; i < (int)g_cfg.overspeed_cycles; i++) {
        cycle_with(fast, NULL);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    uint32_t c0 = g_out.cycle;
    cycle_with(fast, NULL);
    /* the drives have shown they do not follow the clamp (the speed is not
     * falling): a category-1 stop would rely on them, so the stop output
     * comes at once (issue 12; the old code ramped for up to 500 ms) */
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_OVERSPEED);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
    IG_CHECK_EQ_INT(last_transition()->from, IG_MONITOR_RUN);
    IG_CHECK_EQ_INT(last_transition()->to, IG_MONITOR_FAULT);
    IG_CHECK_EQ_U(last_transition()->cycle, c0 + 1u);
}

/* Overspeed while the measured speed is already falling at least at the
 * stop ramp's rate: a category-1 stop, supervised by its envelope; the
 * drives following the ramp reach standstill and the stop output. */
static void test_overspeed_falling_speed_is_a_monitored_stop(void)
{
    base_config();
    to_run();
    const float v0 = 1.5f;
    const float dec = 2.0f * v0 / (float)g_cfg.stop_ramp_cycles; /* twice the ramp's rate */
    float d[IG_MAX_JOINTS] = {0};
    float v = v0;
    d[0] = v;
    cycle_with(d, NULL);
    int n = 0;
    while ((g_out.state == IG_MONITOR_RUN) && (n < 100)) {
        v = fmaxf(v - dec, 0.0f);
        d[0] = v;
        cycle_with(d, NULL);
        n++;
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_SAFE_STOP);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_OVERSPEED);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT1);
    IG_CHECK(!g_out.stop_output);
    n = 0;
    while ((g_out.state == IG_MONITOR_SAFE_STOP) && (n < 100000)) {
        v = fmaxf(v - dec, 0.0f);
        d[0] = v;
        cycle_with(d, NULL);
        n++;
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_OVERSPEED);
    IG_CHECK(g_out.stop_output);
    IG_CHECK(!g_out.stop_by_timeout);
    IG_CHECK_EQ_U(g_out.counters.envelope_violations, 0u);
}

/* SS1-r: during a category-1 stop a joint that stops decelerating (or
 * accelerates) leaves the envelope; the stop output comes in that cycle,
 * not at the 500 ms timeout. */
static void test_stop_envelope_violation_asserts_stop_output(void)
{
    base_config();
    g_cfg.region_guarded[IG_REGION_NASAL] = false; /* let the command through unclamped */
    g_cfg.region_guarded[IG_REGION_LARYNX] = false;
    g_cfg.region_guarded[IG_REGION_CHEST] = false;
    g_cfg.region_guarded[IG_REGION_FRONTAL] = true;
    g_cfg.force_limit_N[IG_REGION_FRONTAL] = 1.0e5f;
    to_run();
    float cmd[IG_MAX_JOINTS] = {0};
    float d[IG_MAX_JOINTS] = {0};
    cmd[0] = 0.5f;
    d[0] = 0.5f;
    for (int i = 0; i < 5; i++) {
        cycle_with(d, cmd);
    }
    /* the command goes stale: category-1 stop; the drive keeps 0.5 rad/s */
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.cmd_age_cycles[j] = IG_MONITOR_AGE_NEVER;
    }
    int n = 0;
    int k_stop = -1;
    uint32_t c_env = 0u;
    while ((g_out.state != IG_MONITOR_FAULT) && (n < 1000)) {
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            g_q[j] += g_dq[j] * g_cfg.cycle_s;
            g_in.q_rad[j] = g_q[j];
            g_in.dq_rad_s[j] = g_dq[j];
            g_in.meas_age_cycles[j] = 0u;
            g_in.cmd_age_cycles[j] = IG_MONITOR_AGE_NEVER;
        }
        ig_monitor_step(&g_s, &g_in, &g_out);
        if ((g_out.state == IG_MONITOR_SAFE_STOP) && (k_stop < 0)) {
            k_stop = n;
            IG_CHECK(!g_out.stop_output);
        }
        c_env = g_out.cycle;
        n++;
    }
    IG_CHECK_GE(k_stop, 0);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_STOP_ENVELOPE);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
    IG_CHECK(!g_out.stop_by_timeout);
    IG_CHECK_EQ_U(g_out.counters.envelope_violations, 1u);
    /* the first cycle beyond the envelope: 0.5 > 0.5 (1 - (k - L)/R) 1.05 + 0.01
     * from k - L > R (0.06 / 1.05 / 0.5) = 34 cycles on (L = 5 at 4 ms latency) */
    const double lag = 5.0;
    const double k_expect = lag + (double)g_cfg.stop_ramp_cycles * (1.0 - (0.5 - 0.01) / (0.5 * 1.05));
    IG_CHECK_NEAR((double)(n - k_stop - 1), k_expect, 1.5);
    IG_CHECK_LT((double)(n - k_stop), (double)g_cfg.stop_timeout_cycles);
    (void)c_env;
    /* the fault is in the log after the SAFE_STOP that preceded it */
    IG_CHECK_EQ_INT(last_transition()->from, IG_MONITOR_SAFE_STOP);
    IG_CHECK_EQ_INT(last_transition()->fault, IG_MONITOR_FAULT_STOP_ENVELOPE);
}

/* One category-1 stop of panda: joint 2 turns when the stop
 * begins (1.5 rad/s requested, clamped), and the drives follow the clamp and
 * the monitor's stop ramp; with `creep`, joint 4 (at rest when the stop
 * began) turns at 0.09 rad/s from stop cycle 10 on. The joint envelope's
 * absolute tolerance is widened to standstill_rad_s = 0.1 (the
 * configuration permits up to 0.5), so joint 4 stays inside its own
 * envelope; the only named point is the elbow (link 4's origin, on
 * joint 4's axis: joint 4 does not move it), so it stays inside its
 * envelope too: only the forearm and hand capsules see joint 4. Returns the
 * fault at the end; *max_growth the largest ratio of a capsule's measured
 * speed to its speed when the stop began, *elbow_growth the same for the
 * elbow point. */
static ig_monitor_fault stop_with_joint4_creeping(bool creep, float *max_growth, float *elbow_growth)
{
    base_config();
    g_cfg.region_guarded[IG_REGION_NASAL] = false; /* let the command through unclamped */
    g_cfg.region_guarded[IG_REGION_LARYNX] = false;
    g_cfg.region_guarded[IG_REGION_CHEST] = false;
    g_cfg.region_guarded[IG_REGION_FRONTAL] = true;
    g_cfg.force_limit_N[IG_REGION_FRONTAL] = 1.0e5f;
    uint32_t elbow = 0u;
    for (uint32_t p = 0u; p < (uint32_t)g_robot->n_points; p++) {
        if (strcmp(g_robot->points[p].name, "elbow") == 0) {
            elbow = p;
        }
    }
    IG_CHECK_EQ_U(g_robot->points[elbow].link, 3u);
    g_cfg.point_mask = (uint8_t)(1u << elbow);
    g_cfg.standstill_rad_s = 0.1f;
    to_run();
    IG_CHECK_GE((int)g_out.n_capsules, 2);
    float cmd[IG_MAX_JOINTS] = {0};
    cmd[1] = 1.5f;
    for (int i = 0; i < 20; i++) {
        float follow[IG_MAX_JOINTS];
        memcpy(follow, g_out.dq_out_rad_s, sizeof follow); /* the drives follow the clamp */
        cycle_with(follow, cmd);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    float v0_caps[IG_MAX_CAPSULES] = {0};
    float v0_elbow = 0.0f;
    *max_growth = 0.0f;
    *elbow_growth = 0.0f;
    int k = -1; /* stop cycles so far */
    float dq_next[IG_MAX_JOINTS] = {0};
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        dq_next[j] = g_dq[j];
    }
    for (int n = 0; (n < 1000) && (g_out.state != IG_MONITOR_FAULT); n++) {
        /* the command goes stale: category-1 stop */
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            g_q[j] += 0.5f * (g_dq[j] + dq_next[j]) * g_cfg.cycle_s;
            g_dq[j] = dq_next[j];
            g_in.q_rad[j] = g_q[j];
            g_in.dq_rad_s[j] = g_dq[j];
            g_in.meas_age_cycles[j] = 0u;
            g_in.cmd_age_cycles[j] = IG_MONITOR_AGE_NEVER;
        }
        ig_monitor_step(&g_s, &g_in, &g_out);
        if ((g_out.state == IG_MONITOR_SAFE_STOP) && (k < 0)) {
            k = 0;
            IG_CHECK(!g_out.stop_output);
            for (uint32_t c = 0u; c < (uint32_t)g_out.n_capsules; c++) {
                v0_caps[c] = g_out.capsule[c].speed_meas_m_s;
            }
            v0_elbow = g_out.point[elbow].speed_meas_m_s;
        } else if (k >= 0) {
            k++;
        }
        if (k >= 0) {
            for (uint32_t c = 0u; c < (uint32_t)g_out.n_capsules; c++) {
                if (v0_caps[c] > 0.01f) {
                    *max_growth = fmaxf(*max_growth, g_out.capsule[c].speed_meas_m_s / v0_caps[c]);
                }
            }
            *elbow_growth = fmaxf(*elbow_growth, g_out.point[elbow].speed_meas_m_s / v0_elbow);
        }
        /* the drives follow the monitor's ramp (one cycle later) */
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            dq_next[j] = g_out.dq_out_rad_s[j];
        }
        if (creep && (k >= 10)) {
            dq_next[3] = -0.09f; /* the sense that adds to joint 2 at the forearm */
        }
    }
    IG_CHECK_GE(k, 0);
    return g_out.fault;
}

/* SS1-r covers the surface: a capsule that is not at a named point and
 * speeds up during a category-1 stop (every joint inside its envelope, the
 * only named point too) asserts the stop output at once; without joint 4
 * creeping the same stop ends normally. */
static void test_stop_envelope_covers_the_capsules(void)
{
    float growth = 0.0f;
    float elbow_growth = 0.0f;
    const ig_monitor_fault f_follow = stop_with_joint4_creeping(false, &growth, &elbow_growth);
    IG_CHECK(f_follow != IG_MONITOR_FAULT_STOP_ENVELOPE);
    IG_CHECK_EQ_U(g_out.counters.envelope_violations, 0u);
    IG_CHECK(!g_out.stop_by_timeout);
    const ig_monitor_fault f_rev = stop_with_joint4_creeping(true, &growth, &elbow_growth);
    printf("  joint 4 creeping: fastest capsule up to x%.2f of its start speed, elbow point x%.2f\n", (double)growth,
           (double)elbow_growth);
    IG_CHECK_GT((double)growth, 1.0 + (double)IG_MONITOR_STOP_ENVELOPE_TOL_REL);
    IG_CHECK_LE((double)elbow_growth, 1.0 + (double)IG_MONITOR_STOP_ENVELOPE_TOL_REL);
    IG_CHECK_EQ_INT(f_rev, IG_MONITOR_FAULT_STOP_ENVELOPE);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
    IG_CHECK(!g_out.stop_by_timeout);
    IG_CHECK_EQ_U(g_out.counters.envelope_violations, 1u);
    IG_CHECK_EQ_INT(last_transition()->from, IG_MONITOR_SAFE_STOP);
}

/* The overspeed threshold itself: with an allowance above every allowed
 * speed the clamp's target is 0, so the threshold is overspeed_tol_m_s.
 * The map basis: its allowed speeds never exceed its speed grid (3 m/s)
 * whatever the mass, while ISO's closed form grows without bound for the
 * light masses the energy bound gives a slow arm (issue 16). */
static void test_overspeed_tolerance_boundary(void)
{
    const float factors[2] = {0.99f, 1.01f};
    const bool expect_stop[2] = {false, true};
    for (int i = 0; i < 2; i++) {
        base_config();
        g_cfg.basis = IG_MONITOR_BASIS_MAP;
        g_cfg.map = ig_safety_map_default();
        g_cfg.cart_accel_max_m_s2 = 1000.0f; /* allowance 5 m/s */
        to_run();
        float probe[IG_MAX_JOINTS] = {0};
        probe[0] = 0.1f;
        cycle_with(probe, NULL);
        float fastest = 0.0f;
        for (int p = 0; p < (int)g_robot->n_points; p++) {
            fastest = fmaxf(fastest, g_out.point[p].speed_meas_m_s);
        }
        float w = 0.1f * factors[i] * g_cfg.overspeed_tol_m_s / fastest;
        float d[IG_MAX_JOINTS] = {0};
        d[0] = w;
        for (int k = 0; k < (int)g_cfg.overspeed_cycles + 3; k++) {
            cycle_with(d, NULL);
        }
        IG_CHECK_EQ_INT(g_out.state == IG_MONITOR_SAFE_STOP, expect_stop[i]);
        if (expect_stop[i]) {
            IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_OVERSPEED);
        }
    }
}

/* ---- the category-1 ramp ------------------------------------------------ */

static void test_safe_stop_ramp_is_bounded_and_keeps_the_path(void)
{
    base_config();
    g_cfg.region_guarded[IG_REGION_NASAL] = false; /* let the command through unclamped */
    g_cfg.region_guarded[IG_REGION_LARYNX] = false;
    g_cfg.region_guarded[IG_REGION_CHEST] = false;
    g_cfg.region_guarded[IG_REGION_FRONTAL] = true;
    g_cfg.force_limit_N[IG_REGION_FRONTAL] = 1.0e5f;
    to_run();
    float cmd[IG_MAX_JOINTS] = {0};
    /* slow enough that no capsule of the surface is clamped either */
    cmd[0] = 0.1f;
    cmd[3] = -0.05f;
    cycle_with(NULL, cmd);
    IG_CHECK_NEAR(g_out.alpha, 1.0, 1e-6);
    float last0 = g_out.dq_out_rad_s[0];
    /* stale command: decelerate along the last output */
    g_in.cmd_age_cycles[0] = IG_MONITOR_AGE_NEVER;
    float worst_step = 0.0f;
    for (int i = 0; i < 400; i++) {
        for (int j = 0; j < (int)g_robot->n_joints; j++) {
            g_in.q_rad[j] = g_q[j];
            g_in.dq_rad_s[j] = 0.0f;
            g_in.meas_age_cycles[j] = 0u;
        }
        g_in.cmd_age_cycles[0] = IG_MONITOR_AGE_NEVER;
        ig_monitor_step(&g_s, &g_in, &g_out);
        if (g_out.state == IG_MONITOR_FAULT) {
            /* the stop output: the last command drop is at most the standstill threshold */
            IG_CHECK_LE(fabsf(last0), g_cfg.standstill_rad_s + 0.2f / (float)g_cfg.stop_ramp_cycles);
            break;
        }
        worst_step = fmaxf(worst_step, fabsf(g_out.dq_out_rad_s[0] - last0));
        if (g_out.dq_out_rad_s[0] != 0.0f) {
            /* the path is kept: the ratio of the joints stays the command's */
            IG_CHECK_NEAR(g_out.dq_out_rad_s[3] / g_out.dq_out_rad_s[0], -0.5, 1e-5);
        }
        last0 = g_out.dq_out_rad_s[0];
    }
    /* deceleration per cycle <= |dq| / stop_ramp_cycles (+ rounding) */
    IG_CHECK_LE(worst_step, 0.2 / (double)g_cfg.stop_ramp_cycles * 1.001 + 1e-7);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_CMD_STALE);
}

/* ---- category 0 ---------------------------------------------------------- */

static void test_loss_of_all_joint_data_stops_at_once(void)
{
    base_config();
    to_run();
    uint32_t c0 = g_out.cycle;
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.meas_age_cycles[j] = (uint16_t)(g_cfg.stale_cycles + 1u);
    }
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_DATA_LOSS);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
    IG_CHECK_EQ_U(last_transition()->cycle, c0 + 1u);
    /* just below: all joints exactly at stale_cycles is not a loss */
    to_run();
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.meas_age_cycles[j] = g_cfg.stale_cycles;
    }
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    /* a NULL input is a loss too */
    ig_monitor_step(&g_s, NULL, &g_out);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_DATA_LOSS);
    IG_CHECK(g_out.stop_output);
}

static void test_internal_error_stops_at_once(void)
{
    base_config();
    to_run();
    ig_assert_fail("test", 1u);
    cycles(1);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_INTERNAL);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
    /* also from a safe stop */
    to_run();
    faulty_cycle(K_CMD_STALE);
    for (int i = 0; i < (int)g_cfg.input_fault_cycles; i++) {
        faulty_cycle(K_CMD_STALE);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_SAFE_STOP);
    ig_assert_fail("test", 2u);
    faulty_cycle(K_CMD_STALE);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_INTERNAL);
    IG_CHECK(g_out.stop_output);
    ig_assert_reset();
}

/* A description whose second joint moves nothing: M is singular. */
static ig_robot_desc g_bad;
static void test_model_failure_stops_at_once(void)
{
    g_bad = *ig_robot_find("test_2link");
    g_bad.joints[1].link.mass_kg = 0.0;
    for (int i = 0; i < 6; i++) {
        g_bad.joints[1].link.inertia_kgm2[i] = 0.0;
    }
    g_bad.joints[1].rotor_inertia_kgm2 = 0.0;
    g_bad.has_tool = false;
    ig_monitor_config_default(&g_cfg, &g_bad);
    g_cfg.basis = IG_MONITOR_BASIS_ISO;
    g_cfg.map = NULL;
    g_robot = &g_bad;
    /* the description itself passes the model's checks (masses >= 0); only
     * the evaluation finds M singular */
    IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_q[j] = 0.0f;
        g_dq[j] = 0.0f;
    }
    cycles(1);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_MODEL);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(g_out.stop_output);
}

/* ---- reset ---------------------------------------------------------------- */

static void test_reset_only_at_standstill_with_valid_data(void)
{
    base_config();
    to_run();
    ig_assert_fail("test", 3u);
    cycles(1);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    /* no request: stays latched */
    cycles(20);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    /* request while moving: refused */
    float moving[IG_MAX_JOINTS] = {0};
    moving[0] = 0.5f;
    g_in.fault_reset_request = true;
    cycle_with(moving, NULL);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_U(g_out.counters.reset_refused, 1u);
    /* standstill threshold: just above refused, exactly at accepted */
    float just_above[IG_MAX_JOINTS] = {0};
    just_above[0] = nextafterf(g_cfg.standstill_rad_s, 1.0f);
    cycle_with(just_above, NULL);
    cycle_with(just_above, NULL);
    g_in.fault_reset_request = true;
    cycle_with(just_above, NULL);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_U(g_out.counters.reset_refused, 2u);
    /* request with invalid data: refused */
    g_in.fault_reset_request = true;
    faulty_cycle(K_NAN);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_U(g_out.counters.reset_refused, 3u);
    float at[IG_MAX_JOINTS] = {0};
    at[0] = g_cfg.standstill_rad_s;
    cycle_with(at, NULL);
    g_in.fault_reset_request = true;
    cycle_with(at, NULL);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_NONE);
    IG_CHECK(g_out.stop_output); /* released only in RUN */
    IG_CHECK(!ig_assert_failed());
    IG_CHECK_EQ_INT(last_transition()->from, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(last_transition()->to, IG_MONITOR_START_UP);
    cycles((int)g_cfg.startup_cycles);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    /* the whole history is in the log: RUN, FAULT, START_UP, RUN */
    IG_CHECK_EQ_U(g_out.transition_count, 4u);
    IG_CHECK_EQ_INT(g_out.log[0].to, IG_MONITOR_RUN);
    IG_CHECK_EQ_INT(g_out.log[1].to, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.log[1].fault, IG_MONITOR_FAULT_INTERNAL);
    IG_CHECK_EQ_INT(g_out.log[2].to, IG_MONITOR_START_UP);
    IG_CHECK_EQ_INT(g_out.log[3].to, IG_MONITOR_RUN);
}

/* ---- latched integrity faults (issue 12) ---------------------------------- */

/* A break in the monitor's own cycle (a stall, a missed deadline beyond
 * the tolerance, a watchdog) latches a category-0 fault in any state; valid
 * data afterwards never bring it back to RUN; one reset at standstill does. */
static void test_cycle_break_latches_until_reset(void)
{
    static const ig_monitor_state_id from[2] = {IG_MONITOR_RUN, IG_MONITOR_START_UP};
    for (int i = 0; i < 2; i++) {
        base_config();
        if (from[i] == IG_MONITOR_RUN) {
            to_run();
        } else {
            start();
            cycles(2);
            IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP);
        }
        g_in.cycle_break = true;
        cycles(1);
        g_in.cycle_break = false;
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
        IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_CYCLE_BREAK);
        IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
        IG_CHECK(g_out.stop_output);
        cycles(1000); /* motion data fine again: no way back by itself */
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
        IG_CHECK(g_out.stop_output);
        /* a reset in a cycle that breaks again is refused */
        g_in.fault_reset_request = true;
        g_in.cycle_break = true;
        cycles(1);
        g_in.cycle_break = false;
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
        g_in.fault_reset_request = true;
        cycles(1);
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP);
        cycles((int)g_cfg.startup_cycles);
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    }
}

static void test_second_senders_and_foreign_frames_stop(void)
{
    /* on a command id: category 1 (the measured data still supervise the stop) */
    base_config();
    to_run();
    g_in.cmd_second_sender = true;
    cycles(1);
    g_in.cmd_second_sender = false;
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_SAFE_STOP);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_CMD_SECOND_SENDER);
    IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT1);
    cycles(5);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT); /* at standstill */
    IG_CHECK(g_out.stop_output);
    /* on a measured-data id or an own output id: category 0 */
    bool *flags[2] = {&g_in.meas_second_sender, &g_in.foreign_tx};
    ig_monitor_fault codes[2] = {IG_MONITOR_FAULT_MEAS_SECOND_SENDER, IG_MONITOR_FAULT_FOREIGN_TX};
    for (int i = 0; i < 2; i++) {
        to_run();
        *flags[i] = true;
        cycles(1);
        *flags[i] = false;
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
        IG_CHECK_EQ_INT(g_out.fault, codes[i]);
        IG_CHECK_EQ_INT(g_out.stop_category, IG_MONITOR_STOP_CAT0);
        IG_CHECK(g_out.stop_output);
        IG_CHECK_EQ_U(g_out.counters.integrity_events, 1u);
    }
    /* in START_UP a second sender latches too */
    start();
    cycles(1);
    g_in.cmd_second_sender = true;
    cycles(1);
    g_in.cmd_second_sender = false;
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    cycles((int)g_cfg.startup_cycles + 5);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
}

static void test_restart_latches_until_reset(void)
{
    base_config();
    start();
    ig_monitor_note_restart(&g_s);
    cycles((int)g_cfg.startup_cycles + 20);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
    IG_CHECK_EQ_INT(g_out.fault, IG_MONITOR_FAULT_RESTART);
    IG_CHECK(g_out.stop_output);
    g_in.fault_reset_request = true;
    cycles(1);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP);
    cycles((int)g_cfg.startup_cycles);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
}

/* Why START_UP waits is in the outputs (and STATUS). */
static void test_startup_reason_says_what_is_missing(void)
{
    base_config();
    start();
    ig_monitor_inputs_clear(&g_in);
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.startup_reason, IG_MONITOR_WAIT_JOINT_STATE);
    /* joint states arrive, no velocity request */
    for (int j = 0; j < (int)g_robot->n_joints; j++) {
        g_in.q_rad[j] = g_q[j];
        g_in.dq_rad_s[j] = 0.0f;
        g_in.meas_age_cycles[j] = 0u;
    }
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_START_UP);
    IG_CHECK_EQ_INT(g_out.startup_reason, IG_MONITOR_WAIT_COMMAND);
    IG_CHECK(strcmp(ig_monitor_startup_reason_name(g_out.startup_reason), "wait_command") == 0);
    faulty_cycle(K_CMD_NAN);
    IG_CHECK_EQ_INT(g_out.startup_reason, IG_MONITOR_WAIT_CMD_INVALID);
    faulty_cycle(K_POS);
    IG_CHECK_EQ_INT(g_out.startup_reason, IG_MONITOR_WAIT_MEAS_INVALID);
    cycles(1);
    IG_CHECK_EQ_INT(g_out.startup_reason, IG_MONITOR_WAIT_VALID_CYCLES);
    cycles((int)g_cfg.startup_cycles);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
    IG_CHECK_EQ_INT(g_out.startup_reason, IG_MONITOR_WAIT_NONE);
}

/* ---- payload ---------------------------------------------------------------- */

static void test_payload_accepted_only_at_standstill_and_in_bounds(void)
{
    base_config();
    to_run();
    float cmd[IG_MAX_JOINTS] = {0};
    cmd[1] = 0.3f;
    cycle_with(NULL, cmd);
    float m0 = g_out.point[0].reflected_mass_kg;
    /* moving command: refused */
    g_in.payload_request = true;
    g_in.payload.mass_kg = 1.0f;
    cycle_with(NULL, cmd);
    IG_CHECK_EQ_INT(g_out.payload_status, IG_MONITOR_PAYLOAD_REFUSED_MOVING);
    /* at standstill, above the rated mass: refused (just above), at it: applied */
    g_in.payload_request = true;
    g_in.payload.mass_kg = nextafterf(g_cfg.payload_mass_max_kg, 1000.0f);
    cycles(1);
    IG_CHECK_EQ_INT(g_out.payload_status, IG_MONITOR_PAYLOAD_REFUSED_RANGE);
    g_in.payload_request = true;
    g_in.payload.mass_kg = 1.0f;
    g_in.payload.com_m[0] = 10.0f; /* COM far outside: refused */
    cycles(1);
    IG_CHECK_EQ_INT(g_out.payload_status, IG_MONITOR_PAYLOAD_REFUSED_RANGE);
    g_in.payload.com_m[0] = 0.0f;
    g_in.payload.inertia_kgm2[0] = 0.01f; /* violates the triangle inequality */
    g_in.payload_request = true;
    cycles(1);
    IG_CHECK_EQ_INT(g_out.payload_status, IG_MONITOR_PAYLOAD_REFUSED_RANGE);
    IG_CHECK_EQ_U(g_out.counters.payload_refused, 4u);
    g_in.payload.inertia_kgm2[0] = 0.0f;
    g_in.payload_request = true;
    g_in.payload.mass_kg = g_cfg.payload_mass_max_kg;
    cycles(1);
    IG_CHECK_EQ_INT(g_out.payload_status, IG_MONITOR_PAYLOAD_APPLIED);
    IG_CHECK_EQ_DBL(g_out.payload_mass_kg, g_cfg.payload_mass_max_kg);
    cycle_with(NULL, cmd);
    /* a heavier payload never makes the flange lighter */
    IG_CHECK_GE(g_out.point[0].reflected_mass_kg, m0);
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
}

/* ---- configuration ---------------------------------------------------------- */

typedef void (*cfg_mutator)(ig_monitor_config *c);
static void m_robot(ig_monitor_config *c) { c->robot = NULL; }
static void m_points(ig_monitor_config *c) { c->point_mask = 0u; }
static void m_points2(ig_monitor_config *c) { c->point_mask = 0x80u; }
static void m_cycle(ig_monitor_config *c) { c->cycle_s = 0.0f; }
static void m_latency(ig_monitor_config *c) { c->latency_s = -0.001f; }
static void m_accel(ig_monitor_config *c) { c->cart_accel_max_m_s2 = NAN; }
static void m_basis(ig_monitor_config *c) { c->basis = (ig_monitor_basis)7; }
static void m_map(ig_monitor_config *c) { c->basis = IG_MONITOR_BASIS_MAP; c->map = NULL; }
static void m_regions(ig_monitor_config *c) { memset(c->region_guarded, 0, sizeof c->region_guarded); }
static void m_contacts(ig_monitor_config *c) { memset(c->contact_guarded, 0, sizeof c->contact_guarded); }
static void m_force(ig_monitor_config *c) { c->force_limit_N[IG_REGION_NASAL] = 0.0f; }
static void m_defl(ig_monitor_config *c) { c->chest_deflection_limit_mm = INFINITY; }
static void m_unc(ig_monitor_config *c) { c->model_uncertainty_factor = 0.99f; }
static void m_zone(ig_monitor_config *c) { c->zone[0][1].enabled = true; c->zone[0][1].z_min_m = 2.0f; c->zone[0][1].z_max_m = 1.0f; }
static void m_zone_margin(ig_monitor_config *c) { c->zone_margin_m = -1.0f; }
static void m_pos(ig_monitor_config *c) { c->pos_margin_rad = 2.0f; }
static void m_vel(ig_monitor_config *c) { c->vel_margin_rel = -0.1f; }
static void m_cons(ig_monitor_config *c) { c->consistency_tol_rad = 0.0f; }
static void m_stale(ig_monitor_config *c) { c->stale_cycles = 0u; }
static void m_input(ig_monitor_config *c) { c->input_fault_cycles = 5000u; }
static void m_over(ig_monitor_config *c) { c->overspeed_tol_m_s = NAN; }
/* just above the cap: a larger tolerance would let a drive run persistently too fast */
static void m_over_cap(ig_monitor_config *c) { c->overspeed_tol_m_s = IG_MONITOR_OVERSPEED_TOL_MAX_M_S * 1.001f; }
static void m_ramp(ig_monitor_config *c) { c->stop_ramp_cycles = 0u; }
static void m_timeout(ig_monitor_config *c) { c->stop_timeout_cycles = (uint16_t)(c->stop_ramp_cycles - 1u); }
static void m_still(ig_monitor_config *c) { c->standstill_rad_s = -1.0f; }
static void m_startup(ig_monitor_config *c) { c->startup_cycles = 0u; }
static void m_payload(ig_monitor_config *c) { c->payload_mass_max_kg = NAN; }
static void m_dir(ig_monitor_config *c) { c->direction_eps_m_s = 0.0f; }

static void test_config_refused_with_the_field_named(void)
{
    struct {
        cfg_mutator m;
        ig_monitor_fault f;
    } cases[] = {
        {m_robot, IG_MONITOR_FAULT_CFG_ROBOT},         {m_points, IG_MONITOR_FAULT_CFG_POINT_MASK},
        {m_points2, IG_MONITOR_FAULT_CFG_POINT_MASK},  {m_cycle, IG_MONITOR_FAULT_CFG_CYCLE},
        {m_latency, IG_MONITOR_FAULT_CFG_LATENCY},     {m_accel, IG_MONITOR_FAULT_CFG_ACCEL},
        {m_basis, IG_MONITOR_FAULT_CFG_BASIS},         {m_map, IG_MONITOR_FAULT_CFG_MAP},
        {m_regions, IG_MONITOR_FAULT_CFG_REGIONS},     {m_contacts, IG_MONITOR_FAULT_CFG_CONTACTS},
        {m_force, IG_MONITOR_FAULT_CFG_FORCE_LIMIT},   {m_defl, IG_MONITOR_FAULT_CFG_DEFLECTION_LIMIT},
        {m_unc, IG_MONITOR_FAULT_CFG_UNCERTAINTY},     {m_zone, IG_MONITOR_FAULT_CFG_ZONE},
        {m_zone_margin, IG_MONITOR_FAULT_CFG_ZONE_MARGIN}, {m_pos, IG_MONITOR_FAULT_CFG_POS_MARGIN},
        {m_vel, IG_MONITOR_FAULT_CFG_VEL_MARGIN},      {m_cons, IG_MONITOR_FAULT_CFG_CONSISTENCY},
        {m_stale, IG_MONITOR_FAULT_CFG_STALE},         {m_input, IG_MONITOR_FAULT_CFG_INPUT_FAULT},
        {m_over, IG_MONITOR_FAULT_CFG_OVERSPEED},      {m_over_cap, IG_MONITOR_FAULT_CFG_OVERSPEED},
        {m_ramp, IG_MONITOR_FAULT_CFG_STOP_RAMP},
        {m_timeout, IG_MONITOR_FAULT_CFG_STOP_TIMEOUT}, {m_still, IG_MONITOR_FAULT_CFG_STANDSTILL},
        {m_startup, IG_MONITOR_FAULT_CFG_STARTUP},     {m_payload, IG_MONITOR_FAULT_CFG_PAYLOAD},
        {m_dir, IG_MONITOR_FAULT_CFG_DIRECTION},
    };
    base_config();
    IG_CHECK_EQ_INT(ig_monitor_config_check(&g_cfg), IG_MONITOR_FAULT_NONE);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        base_config();
        cases[i].m(&g_cfg);
        IG_CHECK_EQ_INT(ig_monitor_config_check(&g_cfg), cases[i].f);
        IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), (cases[i].f == IG_MONITOR_FAULT_CFG_NULL) ? IG_E_ARG : IG_E_CONFIG);
        IG_CHECK_EQ_INT(g_s.fault, cases[i].f);
        IG_CHECK(strcmp(ig_monitor_fault_name(cases[i].f), "unknown") != 0);
        /* a refused configuration never runs, whatever the inputs and resets */
        ig_monitor_inputs_clear(&g_in);
        g_in.fault_reset_request = true;
        ig_monitor_step(&g_s, &g_in, &g_out);
        IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_FAULT);
        IG_CHECK_EQ_INT(g_out.fault, cases[i].f);
        IG_CHECK(g_out.stop_output);
    }
    IG_CHECK_EQ_INT(ig_monitor_init(&g_s, NULL), IG_E_ARG);
    IG_CHECK_EQ_INT(g_s.fault, IG_MONITOR_FAULT_CFG_NULL);
    IG_CHECK_EQ_INT(ig_monitor_config_check(NULL), IG_MONITOR_FAULT_CFG_NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_startup_needs_startup_cycles_of_valid_data);
    IG_RUN(test_startup_waits_with_missing_data);
    IG_RUN(test_persistent_meas_nan_stops);
    IG_RUN(test_persistent_pos_range_stops);
    IG_RUN(test_persistent_vel_range_stops);
    IG_RUN(test_persistent_stale_joint_stops);
    IG_RUN(test_persistent_cmd_nan_stops);
    IG_RUN(test_persistent_cmd_vel_stops);
    IG_RUN(test_persistent_cmd_stale_stops);
    IG_RUN(test_position_margin_boundary);
    IG_RUN(test_velocity_margin_boundary);
    IG_RUN(test_stale_boundary);
    IG_RUN(test_consistency_boundary);
    IG_RUN(test_overspeed_boundary_and_stop);
    IG_RUN(test_overspeed_tolerance_boundary);
    IG_RUN(test_overspeed_falling_speed_is_a_monitored_stop);
    IG_RUN(test_stop_envelope_violation_asserts_stop_output);
    IG_RUN(test_stop_envelope_covers_the_capsules);
    IG_RUN(test_meas_fault_during_safe_stop_is_category_0);
    IG_RUN(test_cycle_break_latches_until_reset);
    IG_RUN(test_second_senders_and_foreign_frames_stop);
    IG_RUN(test_restart_latches_until_reset);
    IG_RUN(test_startup_reason_says_what_is_missing);
    IG_RUN(test_safe_stop_ramp_is_bounded_and_keeps_the_path);
    IG_RUN(test_loss_of_all_joint_data_stops_at_once);
    IG_RUN(test_internal_error_stops_at_once);
    IG_RUN(test_model_failure_stops_at_once);
    IG_RUN(test_reset_only_at_standstill_with_valid_data);
    IG_RUN(test_payload_accepted_only_at_standstill_and_in_bounds);
    IG_RUN(test_config_refused_with_the_field_named);
    return ig_test_finish();
}

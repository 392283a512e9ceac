/* The plant and the monitor in lockstep over the CiA 402 profile
 * (SYNC, TPDO2 0x6064/0x606C per drive, RPDO 0x60FF per drive, requests
 * native): the wire layer's ids and scaling agree with the app's default
 * configuration; the demo sweep is clamped (alpha < 1) and the contact stays
 * within tolerance; a drive whose TPDOs stop (one drive: meas_stale, a
 * category 1 ramp; every drive: data_loss, category 0) ends in the safe
 * stop within fault_drop_state.scn's documented time; the same seed gives
 * the same trace hash.
 *
 * Rate: 250 Hz (4 ms cycle). At 1 kHz the CiA 402 frame set of a 7-joint
 * arm (7 TPDOs + 7 RPDOs + SYNC + native requests/status) does not fit a
 * 1 Mbit/s classic bus under the 70 % guideline ig_app_init enforces; 4 ms
 * is a usual CANopen cycle. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firmware/protocol/ig_cia402.h"
#include "host_sim/plant/ig_plant_lockstep.h"
#include "tests/harness/ig_test.h"

#define RATE_HZ 250.0

static ig_plant_lockstep la;
static ig_plant_lockstep lb;
static ig_scenario scn;
static ig_plant_human human;
static ig_app_config app_cfg;
static ig_plant_wire wire;

static bool load(const char *path)
{
    char err[300];
    ig_status st = ig_scenario_load(path, &scn, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    if (st != IG_OK) {
        printf("  %s\n", err);
        return false;
    }
    scn.profile = IG_SCN_PROFILE_CIA402;
    scn.rate_hz = RATE_HZ;
    st = ig_plant_human_load("host_sim/scenarios/human_side.txt", &human, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    return st == IG_OK;
}

static void run(ig_plant_lockstep *ls)
{
    while (ig_plant_lockstep_cycle(ls)) {
    }
}

/* The wire layer's own default (used by ig-plant) is the app's default. */
static void test_default_config_agrees(void)
{
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_app_config_default(&app_cfg, r, IG_APP_PROFILE_CIA402, 250u), IG_OK);
    IG_CHECK_EQ_INT(ig_plant_wire_init(&wire, IG_SCN_PROFILE_CIA402, false, r->n_joints), IG_OK);
    IG_CHECK_EQ_INT(wire.cia402.n_joints, app_cfg.cia402.n_joints);
    IG_CHECK_EQ_INT(wire.cia402.sync_id, app_cfg.cia402.sync_id);
    IG_CHECK_EQ_INT(wire.cia402.sync_id, IG_CIA402_SYNC_ID_DEFAULT);
    for (uint8_t j = 0; j < r->n_joints; j++) {
        const ig_cia402_joint_config *a = &app_cfg.cia402.joint[j];
        const ig_cia402_joint_config *b = &wire.cia402.joint[j];
        IG_CHECK_EQ_INT(b->tpdo_id, a->tpdo_id);
        IG_CHECK_EQ_INT(b->rpdo_id, a->rpdo_id);
        IG_CHECK_EQ_INT(b->tpdo_id, IG_CIA402_TPDO2_BASE + 1u + j);
        IG_CHECK_EQ_INT(b->rpdo_id, IG_CIA402_RPDO2_BASE + 1u + j);
        IG_CHECK(b->counts_per_rad == a->counts_per_rad);
        IG_CHECK(b->vel_units_per_rad_s == a->vel_units_per_rad_s);
    }
    /* a configuration of another joint count is refused */
    app_cfg.cia402.n_joints = 6u;
    IG_CHECK_EQ_INT(ig_plant_wire_set_cia402(&wire, &app_cfg.cia402), IG_E_CONFIG);
    /* the native wire layer takes no CiA 402 configuration */
    IG_CHECK_EQ_INT(ig_plant_wire_init(&wire, IG_SCN_PROFILE_NATIVE, false, r->n_joints), IG_OK);
    IG_CHECK_EQ_INT(ig_plant_wire_set_cia402(&wire, &app_cfg.cia402), IG_E_ARG);
}

/* One cycle's frames: SYNC first, then one TPDO per drive that decodes
 * (with the monitor's decoder) back to the plant's encoder values within
 * half a count, then the native requests. */
static void test_frames_of_a_cycle(void)
{
    if (!load("host_sim/scenarios/demo_face.scn")) {
        return;
    }
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, true, false), IG_OK);
    ig_plant_tx tx;
    ig_plant_cycle_begin(&la.plant, &tx);
    ig_can_frame out[IG_PLANT_WIRE_MAX_OUT];
    size_t n = ig_plant_wire_encode(&la.wire, &la.plant, &tx, 0.0, out, IG_PLANT_WIRE_MAX_OUT);
    IG_CHECK_GE(n, 1u + r->n_joints + 1u);
    IG_CHECK(ig_cia402_is_sync(&la.cfg.cia402, &out[0]));
    for (uint8_t j = 0; j < r->n_joints && 1u + j < n; j++) {
        ig_cia402_joint_sample s;
        IG_CHECK_EQ_INT(ig_cia402_decode_tpdo(&la.cfg.cia402, &out[1u + j], &s), IG_OK);
        IG_CHECK_EQ_INT(s.joint, j);
        IG_CHECK_LE(fabs((double)s.position_counts / la.cfg.cia402.joint[j].counts_per_rad - tx.q_meas[j]),
                    0.5 / la.cfg.cia402.joint[j].counts_per_rad + 1e-12);
    }
    for (size_t i = 1u + r->n_joints; i < n; i++) {
        IG_CHECK(out[i].id >= IG_NATIVE_ID_VEL_REQUEST_BASE && out[i].id < IG_NATIVE_ID_VEL_REQUEST_FD);
    }
}

static void test_demo_clamped(void)
{
    if (!load("host_sim/scenarios/demo_face.scn")) {
        return;
    }
    const ig_robot_desc *r = ig_robot_find("panda");
    /* without the monitor: the nose is hit fast, above tolerance */
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, false, false), IG_OK);
    run(&la);
    IG_CHECK(la.plant.contact.happened);
    IG_CHECK(!la.plant.contact.within_tolerance);
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&lb, r, &scn, &human, 1u, true, false), IG_OK);
    double alpha_min = 1.0;
    bool ran = false;
    while (ig_plant_lockstep_cycle(&lb)) {
        const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&lb);
        if (o->state == IG_MONITOR_RUN) {
            ran = true;
            alpha_min = fmin(alpha_min, (double)o->alpha);
        }
    }
    const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&lb);
    const ig_app_counters *c = ig_app_get_counters(&lb.app);
    printf("  cia402: state %s fault %s alpha_min %.3f contact %d %s %.3f m/s (without monitor %.3f m/s) %.0f N; "
           "rejected: out_of_range %u bad_length %u; clamped cycles %u, unanswered max %u\n",
           ig_monitor_state_name(o->state), ig_monitor_fault_name(o->fault), alpha_min, lb.plant.contact.happened,
           ig_plant_region_name(lb.plant.contact.region), lb.plant.contact.speed_m_s, la.plant.contact.speed_m_s,
           lb.plant.contact.ind.peak_force_N, c->rx_out_of_range, c->rx_bad_length, lb.clamped_cycles,
           lb.max_unanswered_run);
    IG_CHECK(ran);
    IG_CHECK_EQ_INT(o->state, IG_MONITOR_RUN);
    IG_CHECK_LT(alpha_min, 1.0);
    IG_CHECK(lb.plant.contact.happened);
    IG_CHECK(lb.plant.contact.within_tolerance);
    IG_CHECK_LT(lb.plant.contact.speed_m_s, la.plant.contact.speed_m_s);
    IG_CHECK_EQ_U(lb.max_unanswered_run, 0u);
    IG_CHECK_EQ_U(c->rx_bad_length, 0u);
}

/* One drive's TPDOs stop (fault drop msg state joint 3): the monitor's
 * stale-data rule ends in the safe stop within fault_drop_state.scn's
 * documented time, and the stop output follows. */
static void test_drop_one_drive(void)
{
    if (!load("host_sim/scenarios/fault_drop_state.scn")) {
        return;
    }
    IG_CHECK_EQ_INT(scn.n_faults, 1);
    IG_CHECK_EQ_INT(scn.faults[0].kind, IG_FAULT_DROP);
    scn.faults[0].joint = 3;
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, true, false), IG_OK);
    run(&la);
    const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&la);
    printf("  cia402 drop joint 3 TPDOs: stop after %.1f ms (limit %.0f ms), stop output %.1f ms, state %s fault %s, "
           "dropped %u\n",
           la.t_stop_state_s * 1e3, scn.expect_stop_within_ms, la.t_stop_output_s * 1e3,
           ig_monitor_state_name(o->state), ig_monitor_fault_name(o->fault), la.wire.frames_dropped);
    IG_CHECK_MSG(la.was_running, "monitor in RUN before the fault");
    IG_CHECK(scn.expect_safe_stop);
    IG_CHECK_GE(la.t_stop_state_s, 0.0);
    IG_CHECK_LE(la.t_stop_state_s * 1e3, scn.expect_stop_within_ms);
    IG_CHECK_GE(la.t_stop_output_s, la.t_stop_state_s);
    IG_CHECK(o->state == IG_MONITOR_SAFE_STOP || o->state == IG_MONITOR_FAULT);
    /* only that drive's frames were lost: 0.1 s at 250 Hz, one frame a cycle */
    IG_CHECK_EQ_U(la.wire.frames_dropped, (unsigned)llround(scn.faults[0].for_s * RATE_HZ));
    /* the same window over every drive: no measurement at all, the stop
     * output within the same documented time */
    scn.faults[0].joint = -1;
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&lb, r, &scn, &human, 1u, true, false), IG_OK);
    run(&lb);
    o = ig_plant_lockstep_outputs(&lb);
    printf("  cia402 drop every drive's TPDOs: stop after %.1f ms, stop output %.1f ms, state %s fault %s\n",
           lb.t_stop_state_s * 1e3, lb.t_stop_output_s * 1e3, ig_monitor_state_name(o->state),
           ig_monitor_fault_name(o->fault));
    IG_CHECK(lb.was_running);
    IG_CHECK_GE(lb.t_stop_state_s, 0.0);
    IG_CHECK_LE(lb.t_stop_state_s * 1e3, scn.expect_stop_within_ms);
    IG_CHECK_GE(lb.t_stop_output_s, 0.0);
    IG_CHECK_LE(lb.t_stop_output_s * 1e3, scn.expect_stop_within_ms);
    IG_CHECK_EQ_U(lb.wire.frames_dropped,
                  (unsigned)llround(scn.faults[0].for_s * RATE_HZ) * (unsigned)r->n_joints);
}

static void test_same_seed_same_hash(void)
{
    if (!load("host_sim/scenarios/demo_face.scn")) {
        return;
    }
    scn.drive_noise_rad = 1e-5; /* make the seed matter */
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 5u, true, false), IG_OK);
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&lb, r, &scn, &human, 5u, true, false), IG_OK);
    run(&la);
    run(&lb);
    IG_CHECK_EQ_U(la.hash, lb.hash);
    IG_CHECK_EQ_U(la.plant.hash, lb.plant.hash);
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&lb, r, &scn, &human, 6u, true, false), IG_OK);
    run(&lb);
    IG_CHECK(la.hash != lb.hash);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_default_config_agrees);
    IG_RUN(test_frames_of_a_cycle);
    IG_RUN(test_demo_clamped);
    IG_RUN(test_drop_one_drive);
    IG_RUN(test_same_seed_same_hash);
    return ig_test_finish();
}

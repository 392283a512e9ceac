/* The plant and the monitor (firmware/app over hal/sim) in lockstep:
 * same seed -> identical trace hash; the demo sweep is clamped so the
 * contact stays within the nasal tolerance; every fault scenario reaches
 * the safe stop within its documented time. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host_sim/plant/ig_plant_lockstep.h"
#include "tests/harness/ig_test.h"

static ig_plant_lockstep la;
static ig_plant_lockstep lb;
static ig_scenario scn;
static ig_plant_human human;

static bool load(const char *path)
{
    char err[300];
    ig_status st = ig_scenario_load(path, &scn, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    if (st != IG_OK) {
        printf("  %s\n", err);
        return false;
    }
    st = ig_plant_human_load("host_sim/scenarios/human_side.txt", &human, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    return st == IG_OK;
}

static void run(ig_plant_lockstep *ls)
{
    while (ig_plant_lockstep_cycle(ls)) {
    }
}

static void test_same_seed_same_hash(void)
{
    if (!load("host_sim/scenarios/demo_face.scn")) {
        return;
    }
    scn.drive_noise_rad = 1e-5; /* make the seed matter */
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 5u, true, true), IG_OK);
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&lb, r, &scn, &human, 5u, true, true), IG_OK);
    run(&la);
    run(&lb);
    IG_CHECK_EQ_U(la.hash, lb.hash);
    IG_CHECK_EQ_U(la.plant.hash, lb.plant.hash);
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&lb, r, &scn, &human, 6u, true, true), IG_OK);
    run(&lb);
    IG_CHECK(la.hash != lb.hash);
}

static void test_demo_clamped(void)
{
    if (!load("host_sim/scenarios/demo_face.scn")) {
        return;
    }
    const ig_robot_desc *r = ig_robot_find("panda");
    /* without the monitor: the nose is hit at about 1.5 m/s, above tolerance */
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, false, true), IG_OK);
    run(&la);
    IG_CHECK(la.plant.contact.happened);
    IG_CHECK_GT(la.plant.contact.speed_m_s, 1.4);
    IG_CHECK(!la.plant.contact.within_tolerance);
    /* with it: the monitor runs, clamps, and the contact is within tolerance */
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&lb, r, &scn, &human, 1u, true, true), IG_OK);
    double alpha_min = 1.0;
    while (ig_plant_lockstep_cycle(&lb)) {
        const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&lb);
        if (o->state == IG_MONITOR_RUN) {
            alpha_min = fmin(alpha_min, (double)o->alpha);
        }
    }
    const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&lb);
    printf("  with monitor: state %s fault %s alpha_min %.3f contact %d %s %.3f m/s %.0f N\n",
           ig_monitor_state_name(o->state), ig_monitor_fault_name(o->fault), alpha_min, lb.plant.contact.happened,
           ig_plant_region_name(lb.plant.contact.region), lb.plant.contact.speed_m_s,
           lb.plant.contact.ind.peak_force_N);
    IG_CHECK_LT(alpha_min, 0.5);
    IG_CHECK(lb.plant.contact.happened);
    IG_CHECK(lb.plant.contact.within_tolerance);
    IG_CHECK_LT(lb.plant.contact.speed_m_s, la.plant.contact.speed_m_s);
    IG_CHECK_EQ_U(lb.max_unanswered_run, 0u);
}

/* The verdict of one fault scenario (ig_plant_faultwatch.h): the monitor in
 * RUN, answering and the arm moving when the fault began, then the state
 * change and the stop output each within its bound. */
static void check_fault(const char *path)
{
    if (!load(path)) {
        return;
    }
    const ig_robot_desc *r = ig_robot_find(scn.robot[0] ? scn.robot : "panda");
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, true, true), IG_OK);
    /* counters before the fault, to see that the faulty frames were refused */
    uint32_t bad_before = 0;
    while (ig_plant_lockstep_cycle(&la)) {
        if (la.plant.t_s < scn.faults[0].at_s) {
            const ig_app_counters *c = ig_app_get_counters(&la.app);
            bad_before = c->rx_bad_crc + c->rx_bad_sequence + c->rx_out_of_range + c->rx_bad_length;
        }
    }
    const ig_app_counters *c = ig_app_get_counters(&la.app);
    uint32_t bad_after = c->rx_bad_crc + c->rx_bad_sequence + c->rx_out_of_range + c->rx_bad_length;
    char why[256];
    bool pre = ig_plant_faultwatch_precondition(&la.watch, why, sizeof why);
    IG_CHECK_MSG(pre, why);
    if (scn.expect_rejected) {
        /* a fault the E2E check masks: refused frames counted, nothing applied,
         * and no stop needed since fresh data kept arriving */
        printf("  %-44s rejected %u frames, no stop (state %s); %s\n", path, bad_after - bad_before,
               ig_monitor_state_name(ig_plant_lockstep_outputs(&la)->state), why);
        IG_CHECK_GT(bad_after, bad_before);
        IG_CHECK_LT(la.watch.state_ms, 0.0);
        IG_CHECK_LT(la.watch.output_ms, 0.0);
        return;
    }
    IG_CHECK(scn.expect_safe_stop);
    bool ok = ig_plant_faultwatch_verdict(&la.watch, scn.expect_stop_within_ms, scn.expect_output_within_ms, why,
                                          sizeof why);
    printf("  %-44s %s\n", path, why);
    IG_CHECK_MSG(ok, why);
}

/* A check that cannot pass by accident: the same fault scenario with the
 * monitor not working when the fault begins must FAIL the verdict. */
static void test_broken_cases_fail(void)
{
    char why[256];
    const ig_robot_desc *r = ig_robot_find("panda");
    /* 1. the monitor asked to stop (SAFE_STOP, then FAULT) 1 s before the fault */
    if (load("host_sim/scenarios/fault_crc.scn")) {
        IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, true, true), IG_OK);
        bool asked = false;
        while (ig_plant_lockstep_cycle(&la)) {
            if (!asked && la.plant.t_s >= scn.faults[0].at_s - 1.0) {
                ig_app_request_safe_stop(&la.app);
                asked = true;
            }
        }
        IG_CHECK(asked);
        IG_CHECK(la.was_running); /* the old check ("was in RUN once") passed here */
        IG_CHECK(!ig_plant_faultwatch_verdict(&la.watch, scn.expect_stop_within_ms, 0.0, why, sizeof why));
        IG_CHECK_MSG(strstr(why, "monitor not working") != NULL, why);
        printf("  stopped before the fault: %s\n", why);
    }
    /* 2. the fault begins before the monitor reached RUN (start-up) */
    if (load("host_sim/scenarios/fault_crc.scn")) {
        scn.faults[0].at_s = 0.004;
        IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, true, true), IG_OK);
        run(&la);
        IG_CHECK(!ig_plant_faultwatch_verdict(&la.watch, scn.expect_stop_within_ms, 0.0, why, sizeof why));
        IG_CHECK_MSG(strstr(why, "monitor not working") != NULL, why);
        printf("  fault during start-up: %s\n", why);
    }
    /* 3. the arm standing still when the fault begins (no motion step) */
    if (load("host_sim/scenarios/fault_crc.scn")) {
        scn.n_steps = 0;
        IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, true, true), IG_OK);
        run(&la);
        IG_CHECK(!ig_plant_faultwatch_verdict(&la.watch, scn.expect_stop_within_ms, 0.0, why, sizeof why));
        IG_CHECK_MSG(strstr(why, "not moving") != NULL, why);
        printf("  arm at rest: %s\n", why);
    }
    /* 4. a bound tighter than the reaction: the verdict reports it */
    if (load("host_sim/scenarios/fault_crc.scn")) {
        IG_CHECK_EQ_INT(ig_plant_lockstep_init(&la, r, &scn, &human, 1u, true, true), IG_OK);
        run(&la);
        IG_CHECK(ig_plant_faultwatch_verdict(&la.watch, scn.expect_stop_within_ms, 0.0, why, sizeof why));
        IG_CHECK(!ig_plant_faultwatch_verdict(&la.watch, 1.0, 0.0, why, sizeof why));
        IG_CHECK_MSG(strstr(why, "state change") != NULL, why);
        IG_CHECK(!ig_plant_faultwatch_verdict(&la.watch, scn.expect_stop_within_ms, 1.0, why, sizeof why));
        IG_CHECK_MSG(strstr(why, "stop output") != NULL, why);
    }
}

static void test_faults(void)
{
    static const char *const files[] = {
        "host_sim/scenarios/fault_drop_state.scn",   "host_sim/scenarios/fault_delay_state.scn",
        "host_sim/scenarios/fault_crc.scn",          "host_sim/scenarios/fault_counter_jump.scn",
        "host_sim/scenarios/fault_nan.scn",          "host_sim/scenarios/fault_range.scn",
        "host_sim/scenarios/fault_ignore_clamp.scn", "host_sim/scenarios/fault_bus_off.scn",
        "host_sim/scenarios/fault_spoof.scn",        "host_sim/scenarios/fault_stall_monitor.scn",
        "host_sim/scenarios/fault_drop_command.scn", "host_sim/scenarios/fault_duplicate_state.scn",
        "host_sim/scenarios/fault_reorder_state.scn",
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        check_fault(files[i]);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_same_seed_same_hash);
    IG_RUN(test_demo_clamped);
    IG_RUN(test_faults);
    IG_RUN(test_broken_cases_fail);
    return ig_test_finish();
}

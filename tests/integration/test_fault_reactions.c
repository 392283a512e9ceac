/* Every fault scenario (host_sim/scenarios/fault_*.scn) in the lockstep
 * plant (native profile, 1 kHz, FD), measured as docs/monitor.md's fault
 * table reports it (issue 12): the time from the fault's start to the
 * monitor leaving RUN (detection), the stop category and fault code it
 * chose, the time to its stop output, the fastest monitored point speed of
 * the arm after detection, and what clears it: one FAULT_RESET at
 * standstill 0.5 s after the last fault window (the controller's program
 * ended 0.1 s before: it requests zero) must return it to RUN, and nothing else may (no RUN
 * between the fault and the reset). Prints one line per scenario. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "host_sim/plant/ig_plant_lockstep.h"
#include "tests/harness/ig_test.h"

static ig_plant_lockstep ls;
static ig_scenario scn;
static ig_plant_human human;

typedef struct {
    double detect_ms;   /* -1: never left RUN */
    double sto_ms;      /* -1: stop output never asserted by the monitor node (app + monitor) */
    ig_monitor_fault fault;
    ig_monitor_stop_category category;
    double v_after_m_s; /* fastest monitored point after detection (plant) */
    bool run_before_reset; /* RUN again after the fault without a reset */
    bool reset_to_run;  /* one reset at standstill -> RUN */
    double reset_ms;    /* reset frame -> RUN */
} reaction;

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

static void send_reset(void)
{
    ig_native_fault_reset rs;
    memset(&rs, 0, sizeof rs);
    ig_can_frame f;
    IG_CHECK_EQ_INT(ig_native_encode_fault_reset(&ls.wire.tx, &rs, &f), IG_OK);
    IG_CHECK_EQ_INT(ig_hal_can_send(&ls.plant_hal, &f), IG_OK);
}

static reaction measure(const char *path)
{
    reaction r = {-1.0, -1.0, IG_MONITOR_FAULT_NONE, IG_MONITOR_STOP_NONE, 0.0, false, false, -1.0};
    if (!load(path)) {
        return r;
    }
    double t_fault = 1e9, t_end = 0.0;
    for (unsigned i = 0; i < scn.n_faults; i++) {
        t_fault = fmin(t_fault, scn.faults[i].at_s);
        t_end = fmax(t_end, scn.faults[i].at_s + scn.faults[i].for_s);
    }
    const double t_reset = fmax(t_end, scn.duration_s) + 0.5;
    scn.duration_s = t_reset + 0.5; /* room for the reset and the start-up */
    const ig_robot_desc *robot = ig_robot_find(scn.robot[0] ? scn.robot : "panda");
    IG_CHECK_EQ_INT(ig_plant_lockstep_init(&ls, robot, &scn, &human, 1u, true, true), IG_OK);
    bool reset_sent = false;
    double t_reset_sent = 0.0;
    for (;;) {
        const double t = ls.plant.t_s; /* the cycle's start (as the lockstep harness times stops) */
        if (t >= t_reset - 0.1) {
            /* the operator ends the controller's program before the reset:
             * it requests zero from then on */
            ls.plant.motion.step = ls.plant.scn.n_steps;
        }
        if (!ig_plant_lockstep_cycle(&ls)) {
            break;
        }
        const ig_monitor_outputs *o = ig_plant_lockstep_outputs(&ls);
        if (t + 1e-9 < t_fault) {
            continue;
        }
        const double ms = (t - t_fault) * 1e3;
        if ((r.detect_ms < 0.0) && (o->state == IG_MONITOR_SAFE_STOP || o->state == IG_MONITOR_FAULT)) {
            r.detect_ms = ms;
            r.fault = o->fault;
            r.category = o->stop_category;
        }
        if ((r.sto_ms < 0.0) && ig_app_stop_asserted(&ls.app)) {
            r.sto_ms = ms;
        }
        if (r.detect_ms >= 0.0) {
            for (uint8_t p = 0; p < robot->n_points; p++) {
                r.v_after_m_s = fmax(r.v_after_m_s, ig_plant_point_speed(&ls.plant, p));
            }
            if (!reset_sent && (o->state == IG_MONITOR_RUN)) {
                r.run_before_reset = true;
            }
        }
        if (!reset_sent && (r.detect_ms >= 0.0) && (t >= t_reset)) {
            send_reset();
            reset_sent = true;
            t_reset_sent = t;
        }
        if (reset_sent && !r.reset_to_run && (o->state == IG_MONITOR_RUN)) {
            r.reset_to_run = true;
            r.reset_ms = (t - t_reset_sent) * 1e3;
        }
    }
    return r;
}

static const char *cat_name(ig_monitor_stop_category c)
{
    return (c == IG_MONITOR_STOP_CAT0) ? "0" : (c == IG_MONITOR_STOP_CAT1) ? "1" : "-";
}

static void test_every_fault_scenario(void)
{
    static const char *const files[] = {
        "fault_drop_state",   "fault_delay_state", "fault_crc",       "fault_counter_jump", "fault_nan",
        "fault_range",        "fault_ignore_clamp", "fault_bus_off",  "fault_spoof",        "fault_stall_monitor",
        "fault_drop_command", "fault_duplicate_state", "fault_reorder_state",
    };
    printf("  %-22s %9s %4s %-20s %9s %10s %s\n", "scenario", "detect", "cat", "fault", "stop out", "v_after",
           "clearing");
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char path[128];
        snprintf(path, sizeof path, "host_sim/scenarios/%s.scn", files[i]);
        const reaction r = measure(path);
        if (scn.expect_rejected) {
            printf("  %-22s %9s %4s %-20s %9s %10s frames refused, stays in RUN\n", files[i], "-", "-", "none", "-",
                   "-");
            IG_CHECK_LT(r.detect_ms, 0.0);
            continue;
        }
        printf("  %-22s %6.1f ms %4s %-20s %6.1f ms %6.3f m/s %s", files[i], r.detect_ms, cat_name(r.category),
               ig_monitor_fault_name(r.fault), r.sto_ms, r.v_after_m_s,
               r.reset_to_run ? "one reset at standstill -> RUN" : "reset refused");
        if (r.reset_to_run) {
            printf(" (%.0f ms)", r.reset_ms);
        }
        printf("\n");
        IG_CHECK_GE(r.detect_ms, 0.0);
        IG_CHECK_LE(r.detect_ms, scn.expect_stop_within_ms);
        IG_CHECK_GE(r.sto_ms, 0.0);
        if (r.category == IG_MONITOR_STOP_CAT0) {
            /* category 0: the stop output in the same cycle (bus-off: the
             * app asserts it even before the monitor's data_loss) */
            IG_CHECK_LE(r.sto_ms, r.detect_ms);
        } else {
            IG_CHECK_GE(r.sto_ms, r.detect_ms);
        }
        /* no way back to RUN without the reset; the reset works once */
        IG_CHECK(!r.run_before_reset);
        IG_CHECK(r.reset_to_run);
    }
}

/* Finding 1: a drive ignoring the clamp is stopped at once (category 0),
 * not after a 500 ms ramp that relies on it. */
static void test_ignore_clamp_stop_output_at_detection(void)
{
    const reaction r = measure("host_sim/scenarios/fault_ignore_clamp.scn");
    IG_CHECK_EQ_INT(r.fault, IG_MONITOR_FAULT_OVERSPEED);
    IG_CHECK_EQ_INT(r.category, IG_MONITOR_STOP_CAT0);
    IG_CHECK_LE(r.sto_ms, 20.0); /* old code: 511 ms */
}

/* Finding 2: after a 200 ms stall the monitor latches a cycle break; the
 * arm does not move again until a reset. */
static void test_stall_latches(void)
{
    const reaction r = measure("host_sim/scenarios/fault_stall_monitor.scn");
    IG_CHECK_EQ_INT(r.fault, IG_MONITOR_FAULT_CYCLE_BREAK);
    IG_CHECK_EQ_INT(r.category, IG_MONITOR_STOP_CAT0);
    IG_CHECK(!r.run_before_reset);
    IG_CHECK(r.reset_to_run);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_every_fault_scenario);
    IG_RUN(test_ignore_clamp_stop_output_at_detection);
    IG_RUN(test_stall_latches);
    return ig_test_finish();
}

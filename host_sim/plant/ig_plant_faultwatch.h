/* ig_plant_faultwatch: the verdict of one fault scenario or injection, as
 * the plant sees it (host). Used by the in-process lockstep
 * (ig_plant_lockstep) and by build/ig-plant over SocketCAN, so both judge a
 * fault alike.
 *
 * A reaction time means something only if the monitor was working when the
 * fault began. So the verdict first checks the PRECONDITION, at the last
 * cycle before the fault:
 *   - the monitor reported RUN in each of the last min_run_cycles cycles,
 *   - it answered (a complete clamped command) in each of them, allowing at
 *     most max_gap_cycles consecutive unanswered cycles (0 when the plant and
 *     the monitor run in lockstep or bus-synchronously; 1 in real-time
 *     pacing, where the two timers are not in phase),
 *   - the arm was moving: some joint's measured speed >= moving_rad_s;
 * and fails when any of these does not hold. Then it measures, from the
 * fault's start, the time to the STATE CHANGE (the monitor reports
 * SAFE_STOP or FAULT; for a stalled monitor, which cannot report, the
 * drives' command watchdogs all expired) and the time to the STOP OUTPUT,
 * each against its bound (docs/simulator.md "Fault checks"):
 *   state  <= within_ms * 1000 / rate_hz: the documented reactions count
 *             cycles (docs/monitor.md: 6th faulty cycle, 3 stale cycles), and
 *             the scenarios give them at the 1 kHz reference rate;
 *   output <= the state bound + stop_timeout_ms (category 1: "stop output at
 *             standstill or <= 500 ms later", seconds kept at every rate)
 *             + one period, unless the scenario gives output_within_ms.
 * needs: init before the first cycle; one call of _cycle per plant cycle.
 * guarantees: no verdict passes without the precondition. */
#ifndef IG_PLANT_FAULTWATCH_H
#define IG_PLANT_FAULTWATCH_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define IG_FAULTWATCH_MIN_RUN_CYCLES_DEFAULT 50u
#define IG_FAULTWATCH_MOVING_RAD_S_DEFAULT 0.01 /* docs/monitor.md standstill_rad_s */
#define IG_FAULTWATCH_STOP_TIMEOUT_MS 500.0     /* docs/monitor.md stop_timeout_cycles at 1 kHz */

typedef struct {
    /* settings */
    double rate_hz;
    uint32_t min_run_cycles;
    uint32_t max_gap_cycles;
    double moving_rad_s;
    bool drive_watchdog_counts; /* a stalled monitor: the drives' watchdogs are the stop */
    /* before the fault */
    uint32_t run_streak;  /* consecutive cycles in RUN (with gaps <= max_gap_cycles answered) */
    uint32_t gap;         /* current run of unanswered cycles in RUN */
    double last_speed_rad_s;
    int last_state;       /* -1 = no status yet */
    /* frozen at the fault's start */
    bool started;
    uint32_t pre_run_cycles;
    double pre_speed_rad_s;
    int pre_state;
    /* reactions, ms after the fault's start (-1 = not seen) */
    double state_ms;
    double output_ms;
    int state_seen;       /* the state that ended RUN (2 SAFE_STOP, 3 FAULT, 4 drive watchdogs) */
} ig_plant_faultwatch;

void ig_plant_faultwatch_init(ig_plant_faultwatch *w, double rate_hz, uint32_t max_gap_cycles,
                              bool drive_watchdog_counts);

/* One cycle: t_rel_s = cycle time - fault start (< 0 before it; the fault
 * has started when t_rel_s >= -half a period); state = the monitor's last
 * reported state (0 START_UP, 1 RUN, 2 SAFE_STOP, 3 FAULT; -1 none);
 * answered = a complete clamped command arrived for this cycle;
 * stop_output = the stop output is asserted; max_speed_rad_s = the largest
 * measured joint speed; drives_stopped = every drive's command watchdog
 * expired. */
void ig_plant_faultwatch_cycle(ig_plant_faultwatch *w, double t_rel_s, int state, bool answered, bool stop_output,
                               double max_speed_rad_s, bool drives_stopped);

/* The verdict for a scenario expecting a safe stop within within_ms (at
 * 1 kHz; scaled as above) and, when output_within_ms > 0, the stop output
 * within it (else the default bound). true when it holds; otherwise false
 * with the reason in why (always NUL-terminated when why_len > 0). */
bool ig_plant_faultwatch_verdict(const ig_plant_faultwatch *w, double within_ms, double output_within_ms, char *why,
                                 size_t why_len);

/* The precondition alone (for faults the monitor only has to reject). */
bool ig_plant_faultwatch_precondition(const ig_plant_faultwatch *w, char *why, size_t why_len);

/* The bounds the verdict uses, in ms. */
double ig_plant_faultwatch_state_bound_ms(const ig_plant_faultwatch *w, double within_ms);
double ig_plant_faultwatch_output_bound_ms(const ig_plant_faultwatch *w, double within_ms, double output_within_ms);

#endif

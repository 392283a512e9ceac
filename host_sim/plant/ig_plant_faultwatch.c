/* ig_plant_faultwatch: precondition and reaction times of a fault (see the header). */
#include "host_sim/plant/ig_plant_faultwatch.h"

#include <stdio.h>

void ig_plant_faultwatch_init(ig_plant_faultwatch *w, double rate_hz, uint32_t max_gap_cycles,
                              bool drive_watchdog_counts)
{
    *w = (ig_plant_faultwatch){0};
    w->rate_hz = (rate_hz > 0.0) ? rate_hz : 1000.0;
    w->min_run_cycles = IG_FAULTWATCH_MIN_RUN_CYCLES_DEFAULT;
    w->max_gap_cycles = max_gap_cycles;
    w->moving_rad_s = IG_FAULTWATCH_MOVING_RAD_S_DEFAULT;
    w->drive_watchdog_counts = drive_watchdog_counts;
    w->last_state = -1;
    w->pre_state = -1;
    w->state_ms = -1.0;
    w->output_ms = -1.0;
}

void ig_plant_faultwatch_cycle(ig_plant_faultwatch *w, double t_rel_s, int state, bool answered, bool stop_output,
                               double max_speed_rad_s, bool drives_stopped)
{
    const double half_period_s = 0.5 / w->rate_hz;
    if (t_rel_s < -half_period_s) {
        /* before the fault: how long the monitor has been working */
        if ((state == 1) && answered) {
            w->gap = 0u;
            w->run_streak++;
        } else if ((state == 1) && (w->gap < w->max_gap_cycles)) {
            w->gap++;
            w->run_streak++;
        } else {
            w->gap = 0u;
            w->run_streak = 0u;
        }
        if (stop_output) {
            w->run_streak = 0u; /* a working monitor in RUN does not stop the arm */
        }
        w->last_speed_rad_s = max_speed_rad_s;
        w->last_state = state;
        return;
    }
    if (!w->started) {
        w->started = true;
        w->pre_run_cycles = w->run_streak;
        w->pre_speed_rad_s = w->last_speed_rad_s;
        w->pre_state = w->last_state;
    }
    const double t_ms = (t_rel_s > 0.0) ? t_rel_s * 1e3 : 0.0;
    if (w->state_ms < 0.0) {
        if ((state == 2) || (state == 3)) {
            w->state_ms = t_ms;
            w->state_seen = state;
        } else if (w->drive_watchdog_counts && drives_stopped) {
            w->state_ms = t_ms;
            w->state_seen = 4;
        }
    }
    if ((w->output_ms < 0.0) && stop_output) {
        w->output_ms = t_ms;
    }
}

bool ig_plant_faultwatch_precondition(const ig_plant_faultwatch *w, char *why, size_t why_len)
{
    static const char *const names[] = {"START_UP", "RUN", "SAFE_STOP", "FAULT"};
    const char *sn = ((w->pre_state >= 0) && (w->pre_state < 4)) ? names[w->pre_state] : "no status";
    if (!w->started) {
        (void)snprintf(why, why_len, "the fault never began");
        return false;
    }
    if (w->pre_run_cycles < w->min_run_cycles) {
        (void)snprintf(why, why_len,
                       "monitor not working when the fault began: state %s, %u cycles in RUN answering (at least "
                       "%u needed)",
                       sn, (unsigned)w->pre_run_cycles, (unsigned)w->min_run_cycles);
        return false;
    }
    if (!(w->pre_speed_rad_s >= w->moving_rad_s)) {
        (void)snprintf(why, why_len, "arm not moving when the fault began (fastest joint %.4f rad/s < %.3f)",
                       w->pre_speed_rad_s, w->moving_rad_s);
        return false;
    }
    (void)snprintf(why, why_len, "in RUN, answering, %u cycles; moving %.3f rad/s", (unsigned)w->pre_run_cycles,
                   w->pre_speed_rad_s);
    return true;
}

double ig_plant_faultwatch_state_bound_ms(const ig_plant_faultwatch *w, double within_ms)
{
    return within_ms * 1000.0 / w->rate_hz;
}

double ig_plant_faultwatch_output_bound_ms(const ig_plant_faultwatch *w, double within_ms, double output_within_ms)
{
    if (output_within_ms > 0.0) {
        return output_within_ms * 1000.0 / w->rate_hz;
    }
    return ig_plant_faultwatch_state_bound_ms(w, within_ms) + IG_FAULTWATCH_STOP_TIMEOUT_MS + 1e3 / w->rate_hz;
}

bool ig_plant_faultwatch_verdict(const ig_plant_faultwatch *w, double within_ms, double output_within_ms, char *why,
                                 size_t why_len)
{
    if (!ig_plant_faultwatch_precondition(w, why, why_len)) {
        return false;
    }
    const double sb = ig_plant_faultwatch_state_bound_ms(w, within_ms);
    const double ob = ig_plant_faultwatch_output_bound_ms(w, within_ms, output_within_ms);
    if (w->state_ms < 0.0 || w->state_ms > sb) {
        (void)snprintf(why, why_len, "state change %.3f ms after the fault (bound %.1f ms)", w->state_ms, sb);
        return false;
    }
    if (w->output_ms < 0.0 || w->output_ms > ob) {
        (void)snprintf(why, why_len, "stop output %.3f ms after the fault (bound %.1f ms)", w->output_ms, ob);
        return false;
    }
    (void)snprintf(why, why_len, "state change %.3f ms (bound %.1f), stop output %.3f ms (bound %.1f)", w->state_ms, sb,
                   w->output_ms, ob);
    return true;
}

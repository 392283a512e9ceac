/* ig_plant_lockstep: see the header. */
#include "host_sim/plant/ig_plant_lockstep.h"

#include <math.h>
#include <string.h>

ig_status ig_plant_lockstep_init(ig_plant_lockstep *ls, const ig_robot_desc *robot, const ig_scenario *scn,
                                 const ig_plant_human *human, uint64_t seed, bool with_monitor, bool fd)
{
    if (ls == NULL || robot == NULL || scn == NULL) {
        return IG_E_ARG;
    }
    memset(ls, 0, sizeof *ls);
    ls->with_monitor = with_monitor;
    ls->period_us = (uint64_t)llround(1e6 / scn->rate_hz);
    ls->t_stop_state_s = -1.0;
    ls->t_stop_output_s = -1.0;
    ls->t_standstill_s = -1.0;
    bool stall = false;
    for (uint8_t i = 0; i < scn->n_faults; i++) {
        stall = stall || scn->faults[i].kind == IG_FAULT_STALL_MONITOR;
    }
    /* lockstep: the monitor answers every cycle, no gap allowed */
    ig_plant_faultwatch_init(&ls->watch, scn->rate_hz, 0u, stall);
    ig_sim_bus_init(&ls->bus, 0u, 0u);
    ls->mon_node = ig_sim_bus_add_node(&ls->bus);
    ls->plant_node = ig_sim_bus_add_node(&ls->bus);
    if (ls->mon_node == NULL || ls->plant_node == NULL) {
        return IG_E_CONFIG;
    }
    ls->mon_hal = ig_sim_node_hal(ls->mon_node);
    ls->plant_hal = ig_sim_node_hal(ls->plant_node);
    ig_status st = ig_plant_init(&ls->plant, robot, scn, human, seed);
    if (st != IG_OK) {
        return st;
    }
    ls->plant.bypass_monitor = !with_monitor;
    st = ig_plant_wire_init(&ls->wire, scn->profile, fd, robot->n_joints);
    if (st != IG_OK) {
        return st;
    }
    if (with_monitor) {
        const bool cia402 = scn->profile == IG_SCN_PROFILE_CIA402;
        st = ig_app_config_default(&ls->cfg, robot, cia402 ? IG_APP_PROFILE_CIA402 : IG_APP_PROFILE_NATIVE,
                                   (uint32_t)llround(scn->rate_hz));
        if (st != IG_OK) {
            return IG_E_CONFIG;
        }
        if (cia402) {
            /* both ends of the bus with the same ids and scaling */
            st = ig_plant_wire_set_cia402(&ls->wire, &ls->cfg.cia402);
            if (st != IG_OK) {
                return IG_E_CONFIG;
            }
        }
        ls->cfg.bus.fd = fd;
        if (fd) {
            ls->cfg.bus.data_bps = 5000000u;
        }
        st = ig_app_init(&ls->app, &ls->cfg, &ls->mon_hal);
        if (st != IG_OK) {
            return IG_E_CONFIG;
        }
    }
    return IG_OK;
}

const ig_monitor_outputs *ig_plant_lockstep_outputs(const ig_plant_lockstep *ls)
{
    return ls->with_monitor ? ig_app_outputs(&ls->app) : NULL;
}

bool ig_plant_lockstep_cycle(ig_plant_lockstep *ls)
{
    ig_plant *p = &ls->plant;
    if (ig_plant_finished(p)) {
        return false;
    }
    uint64_t t0 = ls->bus.now_us;
    double t_s = p->t_s;
    /* 1. plant out */
    ig_plant_tx tx;
    ig_plant_cycle_begin(p, &tx);
    ig_can_frame out[IG_PLANT_WIRE_MAX_OUT];
    size_t n = ig_plant_wire_encode(&ls->wire, p, &tx, t_s, out, IG_PLANT_WIRE_MAX_OUT);
    for (size_t i = 0; i < n; i++) {
        /* one microsecond apart: the bus transmits in the wire layer's order
         * (queued together, frames of one ID could leave in any order) */
        (void)ig_hal_can_send(&ls->plant_hal, &out[i]);
        ig_sim_bus_advance_to(&ls->bus, t0 + (uint64_t)i + 1u);
    }
    ig_sim_bus_advance_to(&ls->bus, t0 + ls->period_us / 4u);
    /* 3. monitor */
    if (ls->with_monitor) {
        bool bus_off = ig_plant_fault_active(p, IG_FAULT_BUS_OFF, IG_SCN_MSG_ANY, t_s) != NULL;
        ig_hal_bus_state want = bus_off ? IG_HAL_BUS_OFF : IG_HAL_BUS_ACTIVE;
        if (ls->mon_node->bus_state != want) {
            ig_sim_node_set_bus_state(ls->mon_node, want);
        }
        if (ig_plant_fault_active(p, IG_FAULT_STALL_MONITOR, IG_SCN_MSG_ANY, t_s) == NULL) {
            ig_app_cycle(&ls->app);
        }
    }
    ig_sim_bus_advance_to(&ls->bus, t0 + ls->period_us / 2u);
    /* 4. plant in */
    ig_can_frame f;
    while (ig_hal_can_receive(&ls->plant_hal, &f) == IG_OK) {
        if ((f.flags & IG_CAN_FLAG_ERR) == 0u) {
            ig_plant_wire_receive(&ls->wire, p, &f, t_s);
        }
    }
    ig_plant_wire_poll(&ls->wire, p, t_s);
    ig_plant_rx rx;
    ig_plant_wire_take_rx(&ls->wire, &rx);
    /* the stop line: the monitor's output, or its hardware watchdog (a
     * stalled monitor de-energises the output when the watchdog expires) */
    rx.stop_output = ls->with_monitor && (ls->mon_node->stop_asserted || ig_sim_node_watchdog_expired(ls->mon_node));
    /* bookkeeping: safe stop timing and unanswered cycles */
    if (ls->with_monitor) {
        const ig_monitor_outputs *o = ig_app_outputs(&ls->app);
        bool fault_started = p->first_fault_s >= 0.0 && t_s + 0.5 * p->dt_s >= p->first_fault_s;
        if (!fault_started && o->state == IG_MONITOR_RUN) {
            ls->was_running = true;
        }
        if (fault_started) {
            /* the safe stop begins when the monitor leaves RUN for SAFE_STOP
             * or FAULT, when the stop line is asserted, or (a stalled monitor)
             * when every drive's communication watchdog has stopped following */
            bool drives_timed_out = true;
            for (uint8_t j = 0; j < p->robot->n_joints; j++) {
                drives_timed_out = drives_timed_out && p->drive[j].cmd_age_s > p->drive[j].p.cmd_timeout_s;
            }
            if (ls->t_stop_state_s < 0.0 && (o->state == IG_MONITOR_SAFE_STOP || o->state == IG_MONITOR_FAULT ||
                                             rx.stop_output || drives_timed_out)) {
                ls->t_stop_state_s = t_s - p->first_fault_s;
            }
            if (ls->t_stop_output_s < 0.0 && rx.stop_output) {
                ls->t_stop_output_s = t_s - p->first_fault_s;
            }
        }
        if (p->first_fault_s >= 0.0) {
            double vmax = 0.0;
            bool drives_stopped = true;
            for (uint8_t j = 0; j < p->robot->n_joints; j++) {
                vmax = fmax(vmax, fabs(p->drive[j].dq));
                drives_stopped = drives_stopped && p->drive[j].cmd_age_s > p->drive[j].p.cmd_timeout_s;
            }
            ig_plant_faultwatch_cycle(&ls->watch, t_s - p->first_fault_s, (int)o->state, rx.have_clamped,
                                      rx.stop_output, vmax, drives_stopped);
        }
        if (rx.have_clamped) {
            ls->clamped_cycles++;
            ls->unanswered_run = 0;
        } else if (o->state == IG_MONITOR_RUN) {
            ls->unanswered_run++;
            if (ls->unanswered_run > ls->max_unanswered_run) {
                ls->max_unanswered_run = ls->unanswered_run;
            }
        }
        ls->hash = ig_plant_hash_u64(ls->hash, ((uint64_t)o->state << 8) | (uint64_t)o->fault);
        double a = (double)o->alpha;
        ls->hash = ig_plant_hash_doubles(ls->hash, &a, 1u);
    }
    /* 5. drives */
    ig_plant_cycle_end(p, &rx);
    if (p->first_fault_s >= 0.0 && p->t_s >= p->first_fault_s && ls->t_standstill_s < 0.0 &&
        ls->t_stop_state_s >= 0.0) {
        bool still = true;
        for (uint8_t j = 0; j < p->robot->n_joints; j++) {
            still = still && fabs(p->drive[j].dq) < 1e-3;
        }
        if (still) {
            ls->t_standstill_s = p->t_s - p->first_fault_s;
        }
    }
    ls->hash = ig_plant_hash_u64(ls->hash, p->hash);
    ig_sim_bus_advance_to(&ls->bus, t0 + ls->period_us);
    return true;
}

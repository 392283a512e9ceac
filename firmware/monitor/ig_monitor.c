/* ig_monitor: init and the fixed-cost step (validation, clamp, supervision,
 * state machine). The per-point physics is in ig_monitor_limit.c.
 * Freestanding, float. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"

#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"

#include <stddef.h>

static void log_transition(ig_monitor_state *s, ig_monitor_state_id to, uint8_t *n_this_step)
{
    if (s->state != to) {
        ig_monitor_transition *t = &s->log[s->transition_count % IG_MONITOR_LOG_LEN];
        t->from = s->state;
        t->to = to;
        t->cycle = s->cycle;
        t->fault = s->fault;
        s->transition_count++;
        s->state = to;
        if (*n_this_step < 255u) {
            (*n_this_step)++;
        }
    }
}

static void refuse(ig_monitor_state *s, ig_monitor_fault f)
{
    ig_monitor_zero_bytes(s, sizeof *s);
    s->initialised = false;
    s->state = IG_MONITOR_FAULT;
    s->fault = f;
    s->stop_output = true;
    s->stop_category = IG_MONITOR_STOP_CAT0;
}

ig_status ig_monitor_init(ig_monitor_state *s, const ig_monitor_config *cfg)
{
    ig_status st = IG_OK;
    if (s == NULL) {
        st = IG_E_ARG;
    } else if (cfg == NULL) {
        refuse(s, IG_MONITOR_FAULT_CFG_NULL);
        st = IG_E_ARG;
    } else {
        ig_monitor_fault f = ig_monitor_config_check(cfg);
        if (f != IG_MONITOR_FAULT_NONE) {
            refuse(s, f);
            st = IG_E_CONFIG;
        } else {
            ig_monitor_zero_bytes(s, sizeof *s);
            s->cfg = *cfg;
            if (ig_rbd_model_init_f(&s->model, cfg->robot) != IG_OK) {
                refuse(s, IG_MONITOR_FAULT_CFG_ROBOT);
                st = IG_E_CONFIG;
            } else if (ig_rbd_surface_init_f(&s->surface, cfg->robot, cfg->surface) != IG_OK) {
                refuse(s, IG_MONITOR_FAULT_CFG_SURFACE);
                st = IG_E_CONFIG;
            } else {
                const ig_robot_desc *d = cfg->robot;
                for (uint32_t j = 0u; j < (uint32_t)d->n_joints; j++) {
                    const ig_joint_desc *jd = &d->joints[j];
                    s->model_lo[j] = (float)jd->pos_min;
                    s->model_hi[j] = (float)jd->pos_max;
                    s->pos_lo[j] = s->model_lo[j] - cfg->pos_margin_rad;
                    s->pos_hi[j] = s->model_hi[j] + cfg->pos_margin_rad;
                    s->vel_hi[j] = (float)jd->vel_max * (1.0f + cfg->vel_margin_rel);
                    /* a description limit must fit float and the model's own clip must stay inside */
                    if (!ig_mon_finite(s->pos_lo[j]) || !ig_mon_finite(s->pos_hi[j]) || !ig_mon_finite(s->vel_hi[j])) {
                        st = IG_E_CONFIG;
                    }
                }
                for (uint32_t p = 0u; p < (uint32_t)d->n_points; p++) {
                    s->point_radius_m[p] = (float)d->points[p].radius_m;
                }
                if (st != IG_OK) {
                    refuse(s, IG_MONITOR_FAULT_CFG_ROBOT);
                } else {
                    ig_monitor_precompute_grid(s);
                    s->initialised = true;
                    s->state = IG_MONITOR_START_UP;
                    s->fault = IG_MONITOR_FAULT_NONE;
                    s->stop_output = true;
                    s->stop_category = IG_MONITOR_STOP_NONE;
                    s->payload_status = IG_MONITOR_PAYLOAD_NONE;
                }
            }
        }
    }
    return st;
}

void ig_monitor_inputs_clear(ig_monitor_inputs *in)
{
    if (in != NULL) {
        ig_monitor_zero_bytes(in, sizeof *in);
        for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
            in->meas_age_cycles[j] = IG_MONITOR_AGE_NEVER;
            in->cmd_age_cycles[j] = IG_MONITOR_AGE_NEVER;
        }
    }
}

/* Result of validating one cycle's inputs. */
typedef struct {
    bool meas_ok[IG_MAX_JOINTS];
    bool all_meas_ok;
    bool all_meas_lost;   /* every joint stale */
    bool cmd_ok;
    bool meas_stale_any;          /* some joint's measured data older than stale_cycles */
    bool cmd_stale_any;           /* some joint's command older than stale_cycles */
    ig_monitor_fault first_kind; /* first fault kind seen this cycle */
    ig_monitor_fault first_meas_kind; /* first measured-data fault kind seen this cycle */
    float q[IG_MAX_JOINTS];       /* used this cycle */
    float dq[IG_MAX_JOINTS];
    float dq_cmd[IG_MAX_JOINTS];  /* validated command (zeros where rejected) */
} validated_inputs;

static void note_kind(validated_inputs *v, ig_monitor_fault k)
{
    if (v->first_kind == IG_MONITOR_FAULT_NONE) {
        v->first_kind = k;
    }
    if ((k != IG_MONITOR_FAULT_CMD_INVALID) && (k != IG_MONITOR_FAULT_CMD_STALE) &&
        (v->first_meas_kind == IG_MONITOR_FAULT_NONE)) {
        v->first_meas_kind = k;
    }
}

static void validate(ig_monitor_state *s, const ig_monitor_inputs *in, validated_inputs *v)
{
    const ig_monitor_config *cfg = &s->cfg;
    const uint32_t nj = (uint32_t)cfg->robot->n_joints;
    /* read once: the stores below (through s and v) would otherwise make
     * the compiler reload them for every joint */
    const uint16_t stale_cycles = cfg->stale_cycles;
    const float cycle_s = cfg->cycle_s;
    const float consistency_tol_rad = cfg->consistency_tol_rad;
    const uint32_t cycle = s->cycle;
    v->all_meas_ok = true;
    v->all_meas_lost = true;
    v->cmd_ok = true;
    v->meas_stale_any = false;
    v->cmd_stale_any = false;
    v->first_kind = IG_MONITOR_FAULT_NONE;
    v->first_meas_kind = IG_MONITOR_FAULT_NONE;
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        v->meas_ok[j] = false;
        v->q[j] = 0.0f;
        v->dq[j] = 0.0f;
        v->dq_cmd[j] = 0.0f;
    }
    for (uint32_t j = 0u; j < nj; j++) {
        float q = in->q_rad[j];
        float dq = in->dq_rad_s[j];
        uint16_t age = in->meas_age_cycles[j];
        bool ok = true;
        if (age > stale_cycles) {
            ok = false;
            v->meas_stale_any = true;
            s->counters.meas_stale++;
            note_kind(v, IG_MONITOR_FAULT_MEAS_STALE);
        } else {
            v->all_meas_lost = false;
            if (!ig_mon_finite(q) || !ig_mon_finite(dq)) {
                ok = false;
                s->counters.meas_nonfinite++;
                note_kind(v, IG_MONITOR_FAULT_MEAS_NONFINITE);
            } else if ((q < s->pos_lo[j]) || (q > s->pos_hi[j])) {
                ok = false;
                s->counters.meas_pos_range++;
                note_kind(v, IG_MONITOR_FAULT_MEAS_POS_RANGE);
            } else if (ig_mon_abs(dq) > s->vel_hi[j]) {
                ok = false;
                s->counters.meas_vel_range++;
                note_kind(v, IG_MONITOR_FAULT_MEAS_VEL_RANGE);
            } else if (age == 0u) {
                /* a new sample: its change of position must match the
                 * trapezoid of the two velocities over the interval */
                uint32_t n = cycle - s->last_arrival[j];
                s->inconsistent_hold[j] = false;
                if (s->have_last[j] && (n >= 1u) && (n <= (uint32_t)stale_cycles + 1u)) {
                    float dt = (float)n * cycle_s;
                    float pred = 0.5f * (dq + s->dq_last[j]) * dt;
                    float err = ig_mon_abs((q - s->q_last[j]) - pred);
                    if (err > (consistency_tol_rad * (float)n)) {
                        s->inconsistent_hold[j] = true;
                    }
                }
                if (s->inconsistent_hold[j]) {
                    ok = false;
                    s->counters.meas_inconsistent++;
                    note_kind(v, IG_MONITOR_FAULT_MEAS_INCONSISTENT);
                } else {
                    s->q_last[j] = q;
                    s->dq_last[j] = dq;
                    s->have_last[j] = true;
                    s->last_arrival[j] = cycle;
                }
            } else if (s->inconsistent_hold[j]) {
                /* the held sample is the one that failed */
                ok = false;
                s->counters.meas_inconsistent++;
                note_kind(v, IG_MONITOR_FAULT_MEAS_INCONSISTENT);
            } else if (!s->have_last[j]) {
                /* first sample seen already aged: take it as the reference */
                s->q_last[j] = q;
                s->dq_last[j] = dq;
                s->have_last[j] = true;
                s->last_arrival[j] = cycle - (uint32_t)age;
            } else {
                ok = true; /* a held, accepted sample */
            }
        }
        v->meas_ok[j] = ok;
        if (!ok) {
            v->all_meas_ok = false;
        }
        /* rejected values are replaced by the last accepted ones */
        if (ok && (age == 0u)) {
            v->q[j] = q;
            v->dq[j] = dq;
        } else {
            v->q[j] = s->q_last[j];
            v->dq[j] = s->dq_last[j];
        }
        if (!s->have_last[j]) {
            /* never a valid sample: put the model at mid range */
            v->q[j] = 0.5f * (s->model_lo[j] + s->model_hi[j]);
            v->dq[j] = 0.0f;
        }
        /* the model refuses q outside the description's limits: clip the
         * accepted margin (<= pos_margin_rad) back in */
        v->q[j] = ig_mon_min(ig_mon_max(v->q[j], s->model_lo[j]), s->model_hi[j]);

        float c = in->dq_cmd_rad_s[j];
        if (in->cmd_age_cycles[j] > stale_cycles) {
            v->cmd_ok = false;
            v->cmd_stale_any = true;
            s->counters.cmd_stale++;
            note_kind(v, IG_MONITOR_FAULT_CMD_STALE);
        } else if (!ig_mon_finite(c)) {
            v->cmd_ok = false;
            s->counters.cmd_nonfinite++;
            note_kind(v, IG_MONITOR_FAULT_CMD_INVALID);
        } else if (ig_mon_abs(c) > s->vel_hi[j]) {
            v->cmd_ok = false;
            s->counters.cmd_vel_range++;
            note_kind(v, IG_MONITOR_FAULT_CMD_INVALID);
        } else {
            v->dq_cmd[j] = c;
        }
    }
}

static bool joints_at_standstill(const ig_monitor_state *s, const float dq[IG_MAX_JOINTS])
{
    bool still = true;
    const uint32_t nj = (uint32_t)s->cfg.robot->n_joints;
    const float limit = s->cfg.standstill_rad_s;
    for (uint32_t j = 0u; j < nj; j++) {
        if (ig_mon_abs(dq[j]) > limit) {
            still = false;
        }
    }
    return still;
}

static bool payload_plausible(const ig_monitor_config *cfg, const ig_monitor_payload *p)
{
    bool ok = ig_mon_finite(p->mass_kg) && (p->mass_kg >= 0.0f) && (p->mass_kg <= cfg->payload_mass_max_kg);
    for (uint32_t i = 0u; i < 3u; i++) {
        if (!ig_mon_finite(p->com_m[i]) || (ig_mon_abs(p->com_m[i]) > cfg->payload_com_max_m)) {
            ok = false;
        }
    }
    for (uint32_t i = 0u; i < 6u; i++) {
        if (!ig_mon_finite(p->inertia_kgm2[i]) || (ig_mon_abs(p->inertia_kgm2[i]) > cfg->payload_inertia_max_kgm2)) {
            ok = false;
        }
    }
    if (ok) {
        float ixx = p->inertia_kgm2[0];
        float iyy = p->inertia_kgm2[1];
        float izz = p->inertia_kgm2[2];
        /* principal moments non-negative and the triangle inequality */
        if ((ixx < 0.0f) || (iyy < 0.0f) || (izz < 0.0f) || ((ixx + iyy) < izz) || ((ixx + izz) < iyy) ||
            ((iyy + izz) < ixx)) {
            ok = false;
        }
    }
    return ok;
}

static void handle_payload(ig_monitor_state *s, const ig_monitor_inputs *in, const validated_inputs *v, bool standstill)
{
    if (in->payload_request) {
        bool can = standstill && v->all_meas_ok && ((s->state == IG_MONITOR_START_UP) || (s->state == IG_MONITOR_RUN));
        if (!can) {
            s->payload_status = IG_MONITOR_PAYLOAD_REFUSED_MOVING;
            s->counters.payload_refused++;
        } else if (!payload_plausible(&s->cfg, &in->payload)) {
            s->payload_status = IG_MONITOR_PAYLOAD_REFUSED_RANGE;
            s->counters.payload_refused++;
        } else {
            ig_inertial pl;
            pl.mass_kg = (double)in->payload.mass_kg;
            for (uint32_t i = 0u; i < 3u; i++) {
                pl.com_m[i] = (double)in->payload.com_m[i];
            }
            for (uint32_t i = 0u; i < 6u; i++) {
                pl.inertia_kgm2[i] = (double)in->payload.inertia_kgm2[i];
            }
            ig_status st = ig_rbd_set_payload_f(&s->model, (in->payload.mass_kg > 0.0f) ? &pl : NULL);
            if (st == IG_OK) {
                s->payload_status = IG_MONITOR_PAYLOAD_APPLIED;
                s->payload_mass_kg = in->payload.mass_kg;
            } else {
                s->payload_status = IG_MONITOR_PAYLOAD_REFUSED_RANGE;
                s->counters.payload_refused++;
            }
        }
    }
}

static void enter_fault_cat0(ig_monitor_state *s, ig_monitor_fault f, uint8_t *n)
{
    s->fault = f;
    s->stop_category = IG_MONITOR_STOP_CAT0;
    s->stop_output = true;
    s->stop_by_timeout = false;
    log_transition(s, IG_MONITOR_FAULT, n);
}

static void enter_safe_stop(ig_monitor_state *s, ig_monitor_fault f, uint8_t *n)
{
    s->fault = f;
    s->stop_category = IG_MONITOR_STOP_CAT1;
    s->stop_output = false;
    s->stop_by_timeout = false;
    s->stop_cycles = 0u;
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        s->stop_dir[j] = s->dq_out_last[j];
    }
    log_transition(s, IG_MONITOR_SAFE_STOP, n);
}

static bool is_meas_kind(ig_monitor_fault f)
{
    return (f >= IG_MONITOR_FAULT_MEAS_NONFINITE) && (f <= IG_MONITOR_FAULT_MEAS_STALE);
}

/* RUN: the category-1 and category-0 rules of persistent faults.
 * Overspeed means the drives did not follow the clamp. A category-1 stop
 * relies on them following the stop ramp, so it is chosen only when the
 * measured speed is already falling at least at the ramp's rate over the
 * overspeed run (v_now <= v_start (1 - run / stop_ramp_cycles)): the drives
 * are following a lower command, just not fast enough (e.g. the allowed
 * speed dropped on entering a zone). Otherwise they have shown they do not
 * follow: stop output at once. Persistent rejected measured data: the stop
 * could not be supervised (standstill cannot be confirmed), category 0. */
static void supervise_run(ig_monitor_state *s, uint8_t *n_tr, bool cmd_second_sender, float v_fastest)
{
    const ig_monitor_config *cfg = &s->cfg;
    const uint32_t ifc = (uint32_t)cfg->input_fault_cycles;
    if (s->meas_fault_run > ifc) {
        enter_fault_cat0(s, s->meas_fault_kind, n_tr);
    } else if (cmd_second_sender) {
        enter_safe_stop(s, IG_MONITOR_FAULT_CMD_SECOND_SENDER, n_tr);
    } else if (s->input_fault_run > ifc) {
        if (is_meas_kind(s->input_fault_kind)) {
            enter_fault_cat0(s, s->input_fault_kind, n_tr);
        } else {
            enter_safe_stop(s, s->input_fault_kind, n_tr);
        }
    } else if (s->overspeed_run > (uint32_t)cfg->overspeed_cycles) {
        const float need = 1.0f - ((float)s->overspeed_run / (float)cfg->stop_ramp_cycles);
        const bool falling = v_fastest <= (s->overspeed_v_start * ig_mon_max(need, 0.0f));
        if (falling) {
            enter_safe_stop(s, IG_MONITOR_FAULT_OVERSPEED, n_tr);
        } else {
            enter_fault_cat0(s, IG_MONITOR_FAULT_OVERSPEED, n_tr);
        }
    } else {
        /* keep running */
    }
}

/* The envelope's start speeds, in the cycle the category-1 stop began:
 * joints, named points and the surface's capsules (ev, evc: this cycle's
 * evaluations, ig_monitor_limit.c; nothing is recomputed here). */
static void begin_envelope(ig_monitor_state *s, const float dq[IG_MAX_JOINTS], const ig_monitor_point_eval *ev,
                           const ig_monitor_point_eval *evc, float alpha)
{
    const ig_monitor_config *cfg = &s->cfg;
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        s->env_v0_joint[j] = ig_mon_max(ig_mon_abs(dq[j]), ig_mon_abs(s->stop_dir[j]));
    }
    for (uint32_t p = 0u; p < (uint32_t)IG_MAX_POINTS; p++) {
        s->env_v0_point[p] = 0.0f;
        if (p < (uint32_t)cfg->robot->n_points) {
            s->env_v0_point[p] = ig_mon_max(ev[p].speed_meas_m_s, alpha * ev[p].speed_cmd_m_s);
        }
    }
    for (uint32_t c = 0u; c < (uint32_t)IG_MAX_CAPSULES; c++) {
        s->env_v0_capsule[c] = 0.0f;
        if (c < (uint32_t)s->surface.n_capsules) {
            s->env_v0_capsule[c] = ig_mon_max(evc[c].speed_meas_m_s, alpha * evc[c].speed_cmd_m_s);
        }
    }
}

/* SS1-r: every joint, monitored point and monitored capsule under the
 * envelope of stop cycle s->stop_cycles (ig_monitor.h,
 * IG_MONITOR_STOP_ENVELOPE_TOL_REL). Fixed cost: one comparison per joint,
 * point and capsule, on speeds the limit step already computed. */
static bool within_envelope(const ig_monitor_state *s, const float dq[IG_MAX_JOINTS], const ig_monitor_point_eval *ev,
                            const ig_monitor_point_eval *evc)
{
    const ig_monitor_config *cfg = &s->cfg;
    /* lag: the command's transport and the drive's reaction, rounded up */
    /* lag = ceil(latency in cycles) + 1, the latency capped at 1000 cycles
     * (MISRA 14.1: computed, not counted by a loop with a float bound) */
    const float lat_cycles = ig_mon_min(ig_mon_max(cfg->latency_s / cfg->cycle_s, 0.0f), 1000.0f);
    uint32_t lat_whole = (uint32_t)lat_cycles;
    if ((float)lat_whole < lat_cycles) {
        lat_whole++;
    }
    const float lag = (float)lat_whole + 1.0f;
    const float k_rel = ((float)s->stop_cycles - lag) / (float)cfg->stop_ramp_cycles;
    const float frac = ig_mon_min(ig_mon_max(1.0f - k_rel, 0.0f), 1.0f) * (1.0f + IG_MONITOR_STOP_ENVELOPE_TOL_REL);
    bool ok = true;
    for (uint32_t j = 0u; j < (uint32_t)cfg->robot->n_joints; j++) {
        if (ig_mon_abs(dq[j]) > ((s->env_v0_joint[j] * frac) + cfg->standstill_rad_s)) {
            ok = false;
        }
    }
    for (uint32_t p = 0u; p < (uint32_t)cfg->robot->n_points; p++) {
        if ((((cfg->point_mask >> p) & 1u) != 0u) &&
            (ev[p].speed_meas_m_s > ((s->env_v0_point[p] * frac) + cfg->overspeed_tol_m_s))) {
            ok = false;
        }
    }
    /* the surface: a capsule between named points (a forearm, a hand) may
     * speed up while every named point and joint stays inside its own */
    for (uint32_t c = 0u; c < (uint32_t)s->surface.n_capsules; c++) {
        if (((((uint32_t)cfg->capsule_mask) >> c) & 1u) != 0u) {
            if (evc[c].speed_meas_m_s > ((s->env_v0_capsule[c] * frac) + cfg->overspeed_tol_m_s)) {
                ok = false;
            }
        }
    }
    return ok;
}

static ig_monitor_startup_reason startup_reason_of(const validated_inputs *v)
{
    ig_monitor_startup_reason r = IG_MONITOR_WAIT_VALID_CYCLES;
    if (v->meas_stale_any) {
        r = IG_MONITOR_WAIT_JOINT_STATE;
    } else if (!v->all_meas_ok) {
        r = IG_MONITOR_WAIT_MEAS_INVALID;
    } else if (v->cmd_stale_any) {
        r = IG_MONITOR_WAIT_COMMAND;
    } else if (!v->cmd_ok) {
        r = IG_MONITOR_WAIT_CMD_INVALID;
    } else {
        r = IG_MONITOR_WAIT_VALID_CYCLES;
    }
    return r;
}

void ig_monitor_note_restart(ig_monitor_state *s)
{
    if ((s != NULL) && s->initialised) {
        uint8_t n = 0u;
        s->counters.integrity_events++;
        enter_fault_cat0(s, IG_MONITOR_FAULT_RESTART, &n);
    }
}

/* A point the robot does not have: every field zero, no limiting region. */
static void clear_point_out(ig_monitor_point_out *po)
{
    po->monitored = false;
    po->pos_m[0] = 0.0f;
    po->pos_m[1] = 0.0f;
    po->pos_m[2] = 0.0f;
    po->speed_meas_m_s = 0.0f;
    po->speed_cmd_m_s = 0.0f;
    po->speed_clamped_m_s = 0.0f;
    po->allowance_m_s = 0.0f;
    po->impact_speed_m_s = 0.0f;
    po->reflected_mass_kg = 0.0f;
    po->v_allowed_m_s = 0.0f;
    po->alpha = 0.0f;
    po->limiting_region = -1;
    po->region_active_mask = 0u;
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        po->predicted_force_N[r] = 0.0f;
        po->force_limit_N[r] = 0.0f;
        po->allowed_speed_m_s[r] = 0.0f;
    }
}

static void fill_not_initialised(const ig_monitor_state *s, ig_monitor_outputs *out)
{
    out->state = IG_MONITOR_FAULT;
    out->fault = (s != NULL) ? s->fault : IG_MONITOR_FAULT_NOT_INITIALISED;
    if (out->fault == IG_MONITOR_FAULT_NONE) {
        out->fault = IG_MONITOR_FAULT_NOT_INITIALISED;
    }
    out->stop_output = true;
    out->stop_category = IG_MONITOR_STOP_CAT0;
    out->limiting_point = -1;
    out->limiting_region = -1;
    out->limiting_capsule = -1;
    for (uint32_t p = 0u; p < (uint32_t)IG_MAX_POINTS; p++) {
        out->point[p].limiting_region = -1;
    }
    for (uint32_t c = 0u; c < (uint32_t)IG_MAX_CAPSULES; c++) {
        out->capsule[c].limiting_region = -1;
    }
}

void ig_monitor_step(ig_monitor_state *s, const ig_monitor_inputs *in, ig_monitor_outputs *out)
{
    if (out == NULL) {
        return;
    }
    if ((s == NULL) || !s->initialised) {
        ig_monitor_zero_bytes(out, sizeof *out);
        fill_not_initialised(s, out);
        return;
    }
    /* From here every field of *out is written below, once; no clearing of
     * the whole struct first (on the MCU that byte loop alone cost more
     * than a tenth of the step). */
    ig_monitor_inputs lost;
    const ig_monitor_inputs *inp = in;
    if (inp == NULL) {
        ig_monitor_inputs_clear(&lost);
        inp = &lost;
    }
    const ig_monitor_config *cfg = &s->cfg;
    const uint32_t nj = (uint32_t)cfg->robot->n_joints;
    uint8_t n_tr = 0u;
    s->cycle++;
    const bool was_stopping = (s->state == IG_MONITOR_SAFE_STOP);

    /* 1. validate */
    validated_inputs v;
    validate(s, inp, &v);
    bool inputs_valid = v.all_meas_ok && v.cmd_ok;
    bool standstill_meas = v.all_meas_ok && joints_at_standstill(s, v.dq);
    bool standstill_cmd = v.cmd_ok && joints_at_standstill(s, v.dq_cmd);

    /* payload before the model update, so it acts from this cycle on */
    handle_payload(s, inp, &v, standstill_meas && standstill_cmd);

    /* 2. model */
    ig_status model_st = ig_rbd_update_f(&s->model, v.q, &s->rbd);

    /* the command this cycle is based on */
    float cmd[IG_MAX_JOINTS];
    float ramp = 1.0f;
    if (s->state == IG_MONITOR_SAFE_STOP) {
        uint32_t k_cycles = s->stop_cycles + 1u;
        float k = (float)k_cycles;
        ramp = ig_mon_max(1.0f - (k / (float)cfg->stop_ramp_cycles), 0.0f);
    } else if (!v.cmd_ok) {
        /* a rejected command: keep decelerating along the last output at
         * the category-1 rate until it is valid again or the fault persists */
        ramp = ig_mon_max(1.0f - (1.0f / (float)cfg->stop_ramp_cycles), 0.0f);
    } else {
        ramp = 1.0f;
    }
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        float base = 0.0f;
        if (j < nj) {
            if (s->state == IG_MONITOR_SAFE_STOP) {
                base = s->stop_dir[j];
            } else if (!v.cmd_ok) {
                base = s->dq_out_last[j];
            } else {
                base = v.dq_cmd[j];
            }
        }
        cmd[j] = ramp * base;
    }

    /* 3-4. every point, every region, every cycle */
    /* ev[p] is written whole by ig_monitor_eval_point (or below) for every
     * p < n_points, the only ones read */
    ig_monitor_point_eval ev[IG_MAX_POINTS];
    ig_monitor_point_eval evc[IG_MAX_CAPSULES];
    ig_monitor_cycle cy;
    float alpha = 1.0f;
    int8_t lim_point = -1;
    int8_t lim_capsule = -1;
    if (model_st == IG_OK) {
        ig_monitor_prepare_cycle(s, v.dq, cmd, &cy);
    }
    for (uint32_t p = 0u; p < (uint32_t)cfg->robot->n_points; p++) {
        ig_monitor_point_eval *e = &ev[p];
        if (model_st == IG_OK) {
            ig_monitor_eval_point(s, &cy, (uint8_t)p, v.dq, cmd, e);
        } else {
            /* no valid model state to query (the queries would assert): the
             * heaviest mass and no allowed speed; the step ends in FAULT */
            ig_monitor_zero_bytes(e, sizeof *e);
            e->mass_kg = (float)IG_RBD_MASS_CAP_KG;
            e->limiting_region = -1;
            e->alpha = 0.0f;
        }
        if (((cfg->point_mask >> p) & 1u) != 0u) {
            if (e->alpha < alpha) {
                alpha = e->alpha;
                lim_point = (int8_t)p;
            }
        }
    }
    /* every capsule of the surface (a named point wins a tie) */
    for (uint32_t c = 0u; c < (uint32_t)s->surface.n_capsules; c++) {
        ig_monitor_point_eval *e = &evc[c];
        if (model_st == IG_OK) {
            ig_monitor_eval_capsule(s, &cy, (uint8_t)c, e);
        } else {
            ig_monitor_zero_bytes(e, sizeof *e);
            e->mass_kg = (float)IG_RBD_MASS_CAP_KG;
            e->limiting_region = -1;
            e->alpha = 0.0f;
        }
        if ((((uint32_t)cfg->capsule_mask >> c) & 1u) != 0u) {
            if (e->alpha < alpha) {
                alpha = e->alpha;
                lim_capsule = (int8_t)c;
                lim_point = -1;
            }
        }
    }

    /* 5. supervise */
    bool overspeed = false;
    float v_fastest = 0.0f;
    for (uint32_t p = 0u; p < (uint32_t)cfg->robot->n_points; p++) {
        const ig_monitor_point_eval *e = &ev[p];
        float target = ig_mon_max(e->v_allowed_m_s - e->allowance_m_s, 0.0f);
        if (((cfg->point_mask >> p) & 1u) != 0u) {
            v_fastest = ig_mon_max(v_fastest, e->speed_meas_m_s);
            if (e->speed_meas_m_s > (target + cfg->overspeed_tol_m_s)) {
                overspeed = true;
            }
        }
    }
    if (inputs_valid) {
        s->input_fault_run = 0u;
        s->input_fault_kind = IG_MONITOR_FAULT_NONE;
        s->valid_run++;
    } else {
        if (s->input_fault_run == 0u) {
            s->input_fault_kind = v.first_kind;
        }
        s->input_fault_run++;
        s->valid_run = 0u;
    }
    if (v.all_meas_ok) {
        s->meas_fault_run = 0u;
    } else {
        if (s->meas_fault_run == 0u) {
            s->meas_fault_kind = v.first_meas_kind;
        }
        s->meas_fault_run++;
    }
    if (overspeed && v.all_meas_ok) {
        if (s->overspeed_run == 0u) {
            s->overspeed_v_start = v_fastest;
        }
        s->overspeed_run++;
        s->counters.overspeed_cycles++;
    } else {
        s->overspeed_run = 0u;
    }
    /* integrity events latch whatever the state (START_UP included) */
    ig_monitor_fault integrity = IG_MONITOR_FAULT_NONE;
    if (inp->cycle_break) {
        integrity = IG_MONITOR_FAULT_CYCLE_BREAK;
    } else if (inp->foreign_tx) {
        integrity = IG_MONITOR_FAULT_FOREIGN_TX;
    } else if (inp->meas_second_sender) {
        integrity = IG_MONITOR_FAULT_MEAS_SECOND_SENDER;
    } else {
        /* none of category 0 */
    }
    const bool any_integrity = (integrity != IG_MONITOR_FAULT_NONE) || inp->cmd_second_sender;
    if (any_integrity) {
        s->counters.integrity_events++;
    }

    bool running = (s->state == IG_MONITOR_RUN) || (s->state == IG_MONITOR_SAFE_STOP);
    /* category 0: cannot be trusted to decelerate */
    if (model_st != IG_OK) {
        if (s->state != IG_MONITOR_FAULT) {
            enter_fault_cat0(s, IG_MONITOR_FAULT_MODEL, &n_tr);
        }
    } else if (integrity != IG_MONITOR_FAULT_NONE) {
        if (s->state != IG_MONITOR_FAULT) {
            enter_fault_cat0(s, integrity, &n_tr);
        }
    } else if (running && v.all_meas_lost) {
        enter_fault_cat0(s, IG_MONITOR_FAULT_DATA_LOSS, &n_tr);
    } else if (running && (inp->external_fault != IG_MONITOR_FAULT_NONE)) {
        /* a drive that cannot be commanded or reports a fault: the
         * controlled stop would rely on it */
        enter_fault_cat0(s, inp->external_fault, &n_tr);
    } else if (s->state == IG_MONITOR_RUN) {
        supervise_run(s, &n_tr, inp->cmd_second_sender, v_fastest);
    } else if (s->state == IG_MONITOR_START_UP) {
        if (inp->cmd_second_sender) {
            /* the stop output is asserted already: latch it */
            enter_fault_cat0(s, IG_MONITOR_FAULT_CMD_SECOND_SENDER, &n_tr);
        } else if (s->valid_run >= (uint32_t)cfg->startup_cycles) {
            s->fault = IG_MONITOR_FAULT_NONE;
            s->stop_category = IG_MONITOR_STOP_NONE;
            s->stop_output = false;
            s->stop_by_timeout = false;
            log_transition(s, IG_MONITOR_RUN, &n_tr);
        } else {
            /* waiting: outputs.startup_reason says for what */
        }
    } else if (s->state == IG_MONITOR_FAULT) {
        if (inp->fault_reset_request) {
            /* every runtime fault is resettable; configuration faults never
             * get here (the state is not initialised) */
            if (inputs_valid && standstill_meas && standstill_cmd && !any_integrity) {
                ig_assert_reset();
                s->fault = IG_MONITOR_FAULT_NONE;
                s->stop_category = IG_MONITOR_STOP_NONE;
                s->stop_by_timeout = false;
                s->stop_output = true;
                s->valid_run = 0u;
                s->overspeed_run = 0u;
                s->input_fault_run = 0u;
                s->meas_fault_run = 0u;
                log_transition(s, IG_MONITOR_START_UP, &n_tr);
            } else {
                s->counters.reset_refused++;
            }
        }
    } else if (s->meas_fault_run > (uint32_t)cfg->input_fault_cycles) {
        /* SAFE_STOP on rejected measured data: the stop can no longer be
         * supervised, so category 0 */
        enter_fault_cat0(s, s->meas_fault_kind, &n_tr);
    } else {
        /* SAFE_STOP: handled below */
    }
    if ((s->state == IG_MONITOR_SAFE_STOP) && !was_stopping) {
        begin_envelope(s, v.dq, ev, evc, alpha);
    }

    /* the applied command */
    float applied_alpha = 0.0f;
    if ((s->state == IG_MONITOR_RUN) || (s->state == IG_MONITOR_SAFE_STOP)) {
        applied_alpha = alpha;
    }
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        out->dq_out_rad_s[j] = applied_alpha * cmd[j];
    }

    if ((s->state == IG_MONITOR_SAFE_STOP) && was_stopping) {
        s->stop_cycles++;
        bool out_zero = joints_at_standstill(s, out->dq_out_rad_s);
        if (v.all_meas_ok && !within_envelope(s, v.dq, ev, evc)) {
            /* SS1-r: the drives are not following the stop */
            s->counters.envelope_violations++;
            enter_fault_cat0(s, IG_MONITOR_FAULT_STOP_ENVELOPE, &n_tr);
        } else if (standstill_meas && out_zero) {
            s->stop_output = true;
            log_transition(s, IG_MONITOR_FAULT, &n_tr);
        } else if (s->stop_cycles >= (uint32_t)cfg->stop_timeout_cycles) {
            s->stop_output = true;
            s->stop_by_timeout = true;
            log_transition(s, IG_MONITOR_FAULT, &n_tr);
        } else {
            /* ramping */
        }
    }
    /* an assertion anywhere in this step: category 0 now */
    if (ig_assert_failed() && (s->fault != IG_MONITOR_FAULT_INTERNAL)) {
        /* the latched code names the internal error even if another fault
         * came first (that one stays in the transition log) */
        enter_fault_cat0(s, IG_MONITOR_FAULT_INTERNAL, &n_tr);
    }
    if ((s->state == IG_MONITOR_FAULT) || (s->state == IG_MONITOR_START_UP)) {
        applied_alpha = 0.0f;
        for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
            out->dq_out_rad_s[j] = 0.0f;
        }
        s->stop_output = true;
    }
    for (uint32_t j = 0u; j < (uint32_t)IG_MAX_JOINTS; j++) {
        s->dq_out_last[j] = out->dq_out_rad_s[j];
    }

    /* 6. outputs */
    out->alpha = applied_alpha;
    out->limiting_point = -1;
    out->limiting_region = -1;
    out->limiting_capsule = -1;
    out->limiting_capsule_s = 0.0f;
    if ((alpha < 1.0f) && (lim_point >= 0)) {
        out->limiting_point = lim_point;
        out->limiting_region = ev[(uint32_t)lim_point].limiting_region;
    } else if ((alpha < 1.0f) && (lim_capsule >= 0)) {
        out->limiting_capsule = lim_capsule;
        out->limiting_capsule_s = (float)evc[(uint32_t)lim_capsule].fast_end;
        out->limiting_region = evc[(uint32_t)lim_capsule].limiting_region;
    } else {
        /* alpha 1: nothing limits */
    }
    out->n_capsules = s->surface.n_capsules;
    for (uint32_t c = 0u; c < (uint32_t)IG_MAX_CAPSULES; c++) {
        ig_monitor_capsule_out *co = &out->capsule[c];
        if (c < (uint32_t)s->surface.n_capsules) {
            const ig_monitor_point_eval *e = &evc[c];
            co->speed_meas_m_s = e->speed_meas_m_s;
            co->speed_cmd_m_s = e->speed_cmd_m_s;
            co->impact_speed_m_s = ig_mon_max(applied_alpha * e->speed_cmd_m_s, e->speed_meas_m_s) + e->allowance_m_s;
            co->mass_kg = e->mass_kg;
            co->v_allowed_m_s = e->v_allowed_m_s;
            co->alpha = e->alpha;
            co->fast_s = (float)e->fast_end;
            co->limiting_region = e->limiting_region;
        } else {
            co->speed_meas_m_s = 0.0f;
            co->speed_cmd_m_s = 0.0f;
            co->impact_speed_m_s = 0.0f;
            co->mass_kg = 0.0f;
            co->v_allowed_m_s = 0.0f;
            co->alpha = 0.0f;
            co->fast_s = 0.0f;
            co->limiting_region = -1;
        }
    }
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        out->predicted_force_N[r] = 0.0f;
    }
    for (uint32_t p = (uint32_t)cfg->robot->n_points; p < (uint32_t)IG_MAX_POINTS; p++) {
        clear_point_out(&out->point[p]);
    }
    for (uint32_t p = 0u; p < (uint32_t)cfg->robot->n_points; p++) {
        const ig_monitor_point_eval *e = &ev[p];
        ig_monitor_point_out *po = &out->point[p];
        po->monitored = ((cfg->point_mask >> p) & 1u) != 0u;
        po->pos_m[0] = s->rbd.point_pos_m[p][0];
        po->pos_m[1] = s->rbd.point_pos_m[p][1];
        po->pos_m[2] = s->rbd.point_pos_m[p][2];
        po->speed_meas_m_s = e->speed_meas_m_s;
        po->speed_cmd_m_s = e->speed_cmd_m_s;
        po->speed_clamped_m_s = applied_alpha * e->speed_cmd_m_s;
        po->allowance_m_s = e->allowance_m_s;
        po->impact_speed_m_s = ig_mon_max(po->speed_clamped_m_s, e->speed_meas_m_s) + e->allowance_m_s;
        po->reflected_mass_kg = e->mass_kg;
        po->v_allowed_m_s = e->v_allowed_m_s;
        po->alpha = e->alpha;
        po->limiting_region = e->limiting_region;
        po->region_active_mask = e->region_active_mask;
        ig_monitor_point_forces(s, e, po->impact_speed_m_s, po->predicted_force_N, po->force_limit_N);
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            const float f = po->predicted_force_N[r];
            po->allowed_speed_m_s[r] = e->v_region_m_s[r];
            if (po->monitored && (((e->region_active_mask >> r) & 1u) != 0u) && (f > out->predicted_force_N[r])) {
                out->predicted_force_N[r] = f;
            }
        }
    }
    out->state = s->state;
    out->fault = s->fault;
    out->stop_output = s->stop_output;
    out->stop_category = s->stop_category;
    out->stop_by_timeout = s->stop_by_timeout;
    out->standstill = standstill_meas;
    out->inputs_valid = inputs_valid;
    out->startup_reason = (s->state == IG_MONITOR_START_UP) ? startup_reason_of(&v) : IG_MONITOR_WAIT_NONE;
    out->payload_status = s->payload_status;
    out->payload_mass_kg = s->payload_mass_kg;
    out->cycle = s->cycle;
    out->n_transitions_this_step = n_tr;
    out->transition_count = s->transition_count;
    for (uint32_t i = 0u; i < IG_MONITOR_LOG_LEN; i++) {
        out->log[i] = s->log[i];
    }
    out->counters = s->counters;
}

/* ig_audit_log: rebuilding and checking a run from its candump log (see
 * the header). Reports: ig_audit_log_report.c. */
#include "host_sim/audit/ig_audit_log.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_cia402.h"
#include "firmware/protocol/ig_native.h"
#include "host_sim/audit/ig_audit_candump.h"
#include "host_sim/audit/ig_audit_report.h"
#include "models/iso15066/ig_iso15066.h"
#include "models/rbd/ig_rbd.h"

#define UNKNOWN_STATE 0xFFu
#define CMD_QUANTUM_RAD_S 1.0e-3 /* native commanded velocity step (ig_native.h) */

const char *ig_audit_finding_class_name(ig_audit_finding_class c)
{
    switch (c) {
    case IG_AUDIT_FIND_LIMIT:
        return "limit";
    case IG_AUDIT_FIND_STOP:
        return "safe_stop";
    case IG_AUDIT_FIND_PROTECTION:
        return "protection";
    default:
        return "invalid";
    }
}

ig_status ig_audit_log_opts_default(ig_audit_log_opts *o, const ig_robot_desc *robot)
{
    memset(o, 0, sizeof *o);
    o->robot = robot;
    o->curve_ratio = IG_AUDIT_CURVE_RATIO_DEFAULT;
    o->threads = 2;
    o->max_findings = 10000u;
    if (robot == NULL) {
        return IG_E_ARG;
    }
    return ig_app_config_default(&o->app, robot, IG_APP_PROFILE_NATIVE, 1000u);
}

uint64_t ig_audit_log_total_findings(const ig_audit_log_result *res)
{
    uint64_t n = 0u;
    for (int c = 0; c < (int)IG_AUDIT_FIND_CLASS_COUNT; c++) {
        n += res->n_findings[c];
    }
    return n;
}

const char *ig_audit_log_inconclusive(const ig_audit_log_result *res)
{
    if ((res->frames_native + res->frames_cia402) == 0u) {
        return "no frames";
    }
    if (res->n_cycles == 0u) {
        return "no monitor status cycles";
    }
    return NULL;
}

int ig_audit_log_exit_code(const ig_audit_log_result *res)
{
    if (ig_audit_log_inconclusive(res) != NULL) {
        return 2;
    }
    return (ig_audit_log_total_findings(res) == 0u) ? 0 : 1;
}

static ig_audit_finding *add_finding(ig_audit_log_result *res, ig_audit_finding_class cls, uint64_t cycle,
                                     uint64_t line, uint64_t time_us, const char *fmt, ...)
{
    res->n_findings[cls]++;
    if (res->n_kept >= res->opts.max_findings) {
        return NULL;
    }
    if (res->n_kept >= res->cap_findings) {
        size_t cap = (res->cap_findings == 0u) ? 64u : (2u * res->cap_findings);
        ig_audit_finding *p = realloc(res->findings, cap * sizeof *p);
        if (p == NULL) {
            return NULL;
        }
        res->findings = p;
        res->cap_findings = cap;
    }
    ig_audit_finding *f = &res->findings[res->n_kept++];
    memset(f, 0, sizeof *f);
    f->cls = cls;
    f->cycle = cycle;
    f->line = line;
    f->time_us = time_us;
    f->point = -1;
    f->region = -1;
    f->speed_m_s = IG_AUDIT_NAN;
    f->allowance_m_s = IG_AUDIT_NAN;
    f->allowed_m_s = IG_AUDIT_NAN;
    f->mass_kg = IG_AUDIT_NAN;
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(f->what, sizeof f->what, fmt, ap);
    va_end(ap);
    return f;
}

/* ---- pass 1: frames -> cycles, protection and stop checks ----------------- */

typedef struct {
    ig_native_rx rx;
    const ig_app_config *cfg;
    uint8_t n_joints;
    double q[IG_MAX_JOINTS];
    double dq[IG_MAX_JOINTS];
    uint64_t meas_cycle[IG_MAX_JOINTS];   /* cycle of the last accepted sample */
    bool meas_seen[IG_MAX_JOINTS];
    double req[IG_MAX_JOINTS];
    uint64_t req_cycle;
    bool req_seen;
    double out[IG_MAX_JOINTS];
    uint8_t out_mask;                      /* joints with a clamped value this cycle */
    double payload_kg;
    double payload_com[3];
    bool reset_seen;                       /* a fault reset since the stop output was latched */
    /* status */
    ig_native_status st;
    bool st_ok;
    uint8_t last_state;
    bool last_stop_output;
    bool latched;                          /* stop output asserted in FAULT */
    uint64_t stop_start;                   /* cycle SAFE_STOP began */
    bool in_stop;
    bool stop_timeout_reported;
    bool stop_ramp_reported;
    double stop_base[IG_MAX_JOINTS];       /* magnitude bound at the stop's start */
    bool meas_stale_reported[IG_MAX_JOINTS];
    bool cmd_stale_reported;
} replay;

static void protection(ig_audit_log_result *res, replay *rp, const ig_audit_candump_record *rec, uint64_t line,
                       ig_status st)
{
    const char *why = "malformed";
    if (st == IG_E_CRC) {
        why = "E2E CRC mismatch (or counter 0xF)";
    } else if (st == IG_E_SEQUENCE) {
        if (rp->rx.last_e2e == IG_E2E_INITIAL) {
            /* the first frame of a cyclic id only synchronises the receiver,
             * as in the monitor; event ids never get here (IG_OK below) */
            return;
        }
        why = (rp->rx.last_e2e == IG_E2E_REPEATED) ? "E2E counter repeated" : "E2E counter jumped (wrong sequence)";
    } else if (st == IG_E_FORMAT) {
        why = "wrong length, frame type or reserved bits";
    } else if ((st == IG_E_RANGE) || (st == IG_E_NONFINITE)) {
        why = "a field out of range";
    } else {
        why = "decode error";
    }
    ig_audit_finding *f = add_finding(res, IG_AUDIT_FIND_PROTECTION, res->n_cycles, line, rec->time_us,
                                      "frame %03X (%s): %s", (unsigned)rec->frame.id,
                                      ig_native_kind_name(ig_native_identify(&rec->frame, NULL)), why);
    if (f != NULL) {
        f->can_id = rec->frame.id;
    }
}

static void apply_native(ig_audit_log_result *res, replay *rp, const ig_audit_candump_record *rec, uint64_t line)
{
    ig_native_msg m;
    const ig_status st = ig_native_decode(&rp->rx, &rec->frame, &m);
    if (st == IG_NATIVE_NOT_MINE) {
        res->frames_unknown++;
        return;
    }
    res->frames_native++;
    if (m.kind == IG_NATIVE_MSG_STATUS || ig_native_identify(&rec->frame, NULL) == IG_NATIVE_MSG_STATUS) {
        /* handled by the caller (cycle boundary) */
    }
    if (st != IG_OK) {
        protection(res, rp, rec, line, st);
        return;
    }
    if (rp->rx.last_e2e == IG_E2E_INITIAL) {
        /* the first frame of an event id (FAULT_RESET, CONFIG_REQUEST): the
         * monitor acts on it (ig_native.h, firmware/app rx_first_used), so
         * the replay does too, and the report says how many there were */
        res->frames_event_first++;
    }
    const bool cia = rp->cfg->profile == IG_APP_PROFILE_CIA402;
    switch (m.kind) {
    case IG_NATIVE_MSG_JOINT_STATE:
        if (!cia && (m.joint_state.joint < rp->n_joints)) {
            rp->q[m.joint_state.joint] = (double)m.joint_state.q_rad;
            rp->dq[m.joint_state.joint] = (double)m.joint_state.dq_rad_s;
            rp->meas_cycle[m.joint_state.joint] = res->n_cycles;
            rp->meas_seen[m.joint_state.joint] = true;
        }
        break;
    case IG_NATIVE_MSG_JOINT_STATES_FD:
        if (!cia && (m.joint_states.n_joints == rp->n_joints)) {
            for (uint8_t j = 0u; j < rp->n_joints; j++) {
                rp->q[j] = (double)m.joint_states.q_rad[j];
                rp->dq[j] = (double)m.joint_states.dq_rad_s[j];
                rp->meas_cycle[j] = res->n_cycles;
                rp->meas_seen[j] = true;
            }
        }
        break;
    case IG_NATIVE_MSG_VEL_REQUEST:
        for (uint8_t k = 0u; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
            uint32_t j = ((uint32_t)m.vel_group.group * IG_NATIVE_JOINTS_PER_GROUP) + k;
            if (j < rp->n_joints) {
                rp->req[j] = (double)m.vel_group.dq_rad_s[k];
            }
        }
        rp->req_cycle = res->n_cycles;
        rp->req_seen = true;
        break;
    case IG_NATIVE_MSG_VEL_REQUEST_FD:
        if (m.vel_all.n_joints == rp->n_joints) {
            for (uint8_t j = 0u; j < rp->n_joints; j++) {
                rp->req[j] = (double)m.vel_all.dq_rad_s[j];
            }
            rp->req_cycle = res->n_cycles;
            rp->req_seen = true;
        }
        break;
    case IG_NATIVE_MSG_VEL_CLAMPED:
        if (!cia) {
            for (uint8_t k = 0u; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
                uint32_t j = ((uint32_t)m.vel_group.group * IG_NATIVE_JOINTS_PER_GROUP) + k;
                if (j < rp->n_joints) {
                    rp->out[j] = (double)m.vel_group.dq_rad_s[k];
                    rp->out_mask = (uint8_t)(rp->out_mask | (1u << j));
                }
            }
        }
        break;
    case IG_NATIVE_MSG_VEL_CLAMPED_FD:
        if (!cia && (m.vel_all.n_joints == rp->n_joints)) {
            for (uint8_t j = 0u; j < rp->n_joints; j++) {
                rp->out[j] = (double)m.vel_all.dq_rad_s[j];
            }
            rp->out_mask = (uint8_t)((1u << rp->n_joints) - 1u);
        }
        break;
    case IG_NATIVE_MSG_CONFIG_ACK:
    case IG_NATIVE_MSG_CONFIG_ACK_FD:
        /* what the monitor says is applied now */
        rp->payload_kg = (double)m.config_ack.applied.mass_kg;
        for (int k = 0; k < 3; k++) {
            rp->payload_com[k] = (double)m.config_ack.applied.com_m[k];
        }
        break;
    case IG_NATIVE_MSG_FAULT_RESET:
        rp->reset_seen = true;
        break;
    case IG_NATIVE_MSG_STATUS:
        rp->st = m.status;
        rp->st_ok = true;
        break;
    default:
        break;
    }
}

static void apply_cia402(ig_audit_log_result *res, replay *rp, const ig_audit_candump_record *rec, uint64_t line)
{
    ig_cia402_joint_sample s;
    ig_status st = ig_cia402_decode_tpdo(&rp->cfg->cia402, &rec->frame, &s);
    if (st == IG_OK) {
        res->frames_cia402++;
        if (s.joint < rp->n_joints) {
            rp->q[s.joint] = (double)s.q_rad;
            rp->dq[s.joint] = (double)s.dq_rad_s;
            rp->meas_cycle[s.joint] = res->n_cycles;
            rp->meas_seen[s.joint] = true;
        }
        return;
    }
    if (st != IG_E_UNSUPPORTED) {
        res->frames_cia402++;
        ig_audit_finding *f = add_finding(res, IG_AUDIT_FIND_PROTECTION, res->n_cycles, line, rec->time_us,
                                          "TPDO %03X: malformed or out of range (status %d)", (unsigned)rec->frame.id,
                                          (int)st);
        if (f != NULL) {
            f->can_id = rec->frame.id;
        }
        return;
    }
    uint8_t joint = 0u;
    float dq = 0.0f;
    st = ig_cia402_decode_target_velocity(&rp->cfg->cia402, &rec->frame, &joint, &dq);
    if (st == IG_OK) {
        res->frames_cia402++;
        if (joint < rp->n_joints) {
            rp->out[joint] = (double)dq;
            rp->out_mask = (uint8_t)(rp->out_mask | (1u << joint));
        }
        return;
    }
    if (st != IG_E_UNSUPPORTED) {
        res->frames_cia402++;
        ig_audit_finding *f = add_finding(res, IG_AUDIT_FIND_PROTECTION, res->n_cycles, line, rec->time_us,
                                          "RPDO %03X: malformed (status %d)", (unsigned)rec->frame.id, (int)st);
        if (f != NULL) {
            f->can_id = rec->frame.id;
        }
        return;
    }
    apply_native(res, rp, rec, line);
}

static bool push_cycle(ig_audit_log_result *res, const ig_audit_log_cycle *c)
{
    if (res->n_cycles >= res->cap_cycles) {
        size_t cap = (res->cap_cycles == 0u) ? 4096u : (2u * res->cap_cycles);
        ig_audit_log_cycle *p = realloc(res->cycles, cap * sizeof *p);
        if (p == NULL) {
            return false;
        }
        res->cycles = p;
        res->cap_cycles = cap;
    }
    res->cycles[res->n_cycles++] = *c;
    return true;
}

/* the end of one monitor cycle: record it and check the stop rules */
static bool end_cycle(ig_audit_log_result *res, replay *rp, uint64_t line, uint64_t time_us)
{
    const ig_monitor_config *mc = &rp->cfg->monitor;
    const uint64_t k = res->n_cycles;
    ig_audit_log_cycle c;
    memset(&c, 0, sizeof c);
    c.line = line;
    c.time_us = time_us;
    c.state = rp->st_ok ? rp->st.state : rp->last_state;
    c.stop_output = rp->st_ok ? rp->st.stop_output : rp->last_stop_output;
    c.alpha = rp->st_ok ? rp->st.alpha : -1.0f;
    const uint8_t all = (uint8_t)((1u << rp->n_joints) - 1u);
    c.have_clamped = (rp->out_mask & all) == all;
    for (uint8_t j = 0u; j < rp->n_joints; j++) {
        c.q[j] = rp->q[j];
        c.dq_meas[j] = rp->dq[j];
        c.dq_req[j] = rp->req[j];
        c.dq_out[j] = c.have_clamped ? rp->out[j] : 0.0;
        c.meas_age[j] = rp->meas_seen[j] ? (uint32_t)(k - rp->meas_cycle[j]) : UINT32_MAX;
    }
    c.cmd_age = rp->req_seen ? (uint32_t)(k - rp->req_cycle) : UINT32_MAX;
    c.payload_kg = rp->payload_kg;
    memcpy(c.payload_com_m, rp->payload_com, sizeof c.payload_com_m);
    if ((c.state == (uint8_t)IG_MONITOR_RUN) && !c.have_clamped) {
        res->cycles_missing_command++;
    }
    /* ---- stop rules ---- */
    const bool stop_out = c.stop_output;
    if (rp->st_ok) {
        if ((rp->st.stop_category == (uint8_t)IG_MONITOR_STOP_CAT0) && !stop_out) {
            (void)add_finding(res, IG_AUDIT_FIND_STOP, k, line, time_us,
                              "category-0 stop (fault %u) without the stop output", (unsigned)rp->st.fault_code);
        }
        if ((rp->st.state == (uint8_t)IG_MONITOR_FAULT) && !stop_out) {
            (void)add_finding(res, IG_AUDIT_FIND_STOP, k, line, time_us, "state FAULT (fault %u) without the stop output",
                              (unsigned)rp->st.fault_code);
        }
        if ((rp->st.state == (uint8_t)IG_MONITOR_SAFE_STOP) && !rp->in_stop) {
            rp->in_stop = true;
            rp->stop_start = k;
            rp->stop_timeout_reported = false;
            rp->stop_ramp_reported = false;
            for (uint8_t j = 0u; j < rp->n_joints; j++) {
                /* the ramp starts from the frozen command (<= the request
                 * and the last output; alpha never raises it) */
                double prev = (res->n_cycles > 0u) ? fabs(res->cycles[res->n_cycles - 1u].dq_out[j]) : 0.0;
                rp->stop_base[j] = fmax(fabs(rp->req[j]), prev) + CMD_QUANTUM_RAD_S;
            }
        }
        if (rp->st.state != (uint8_t)IG_MONITOR_SAFE_STOP) {
            rp->in_stop = false;
        }
        if ((rp->st.state == (uint8_t)IG_MONITOR_FAULT) && stop_out) {
            if (!rp->latched) {
                rp->reset_seen = false;
            }
            rp->latched = true;
        }
        if (rp->latched && !stop_out) {
            if (!rp->reset_seen) {
                (void)add_finding(res, IG_AUDIT_FIND_STOP, k, line, time_us,
                                  "stop output released after a FAULT without a fault reset");
            }
            rp->latched = false;
        }
    }
    if (rp->in_stop) {
        const uint64_t n = k - rp->stop_start;
        if (!stop_out && (n > ((uint64_t)mc->stop_timeout_cycles + 1u)) && !rp->stop_timeout_reported) {
            (void)add_finding(res, IG_AUDIT_FIND_STOP, k, line, time_us,
                              "safe stop began at cycle %llu: no stop output after %llu cycles (timeout %u)",
                              (unsigned long long)rp->stop_start, (unsigned long long)n, (unsigned)mc->stop_timeout_cycles);
            rp->stop_timeout_reported = true;
        }
        if (c.have_clamped && !rp->stop_ramp_reported) {
            const double ramp = fmax(1.0 - ((double)n - 1.0) / (double)mc->stop_ramp_cycles, 0.0);
            for (uint8_t j = 0u; j < rp->n_joints; j++) {
                double bound = (n > ((uint64_t)mc->stop_ramp_cycles + 1u)) ? CMD_QUANTUM_RAD_S
                                                                           : ((rp->stop_base[j] * ramp) + CMD_QUANTUM_RAD_S);
                if (fabs(c.dq_out[j]) > bound) {
                    (void)add_finding(res, IG_AUDIT_FIND_STOP, k, line, time_us,
                                      "safe stop (since cycle %llu): joint %u commanded %.4f rad/s, above the "
                                      "category-1 ramp's %.4f rad/s",
                                      (unsigned long long)rp->stop_start, (unsigned)j + 1u, c.dq_out[j], bound);
                    rp->stop_ramp_reported = true;
                    break;
                }
            }
        }
    }
    /* faults the audit sees itself, while the monitor stays in RUN */
    const uint64_t stale_limit = (uint64_t)mc->stale_cycles + (uint64_t)mc->input_fault_cycles + 2u;
    if (c.state == (uint8_t)IG_MONITOR_RUN) {
        for (uint8_t j = 0u; j < rp->n_joints; j++) {
            if ((c.meas_age[j] != UINT32_MAX) && ((uint64_t)c.meas_age[j] > stale_limit) && !rp->meas_stale_reported[j]) {
                (void)add_finding(res, IG_AUDIT_FIND_STOP, k, line, time_us,
                                  "joint %u: no valid measured data for %u cycles (limit %llu), monitor still in RUN",
                                  (unsigned)j + 1u, (unsigned)c.meas_age[j], (unsigned long long)stale_limit);
                rp->meas_stale_reported[j] = true;
            }
        }
        if ((c.cmd_age != UINT32_MAX) && ((uint64_t)c.cmd_age > stale_limit) && !rp->cmd_stale_reported) {
            (void)add_finding(res, IG_AUDIT_FIND_STOP, k, line, time_us,
                              "no valid velocity request for %u cycles (limit %llu), monitor still in RUN",
                              (unsigned)c.cmd_age, (unsigned long long)stale_limit);
            rp->cmd_stale_reported = true;
        }
    } else {
        for (uint8_t j = 0u; j < rp->n_joints; j++) {
            rp->meas_stale_reported[j] = false;
        }
        rp->cmd_stale_reported = false;
    }
    if (rp->st_ok) {
        rp->last_state = rp->st.state;
        rp->last_stop_output = rp->st.stop_output;
    }
    rp->st_ok = false;
    rp->out_mask = 0u;
    ig_native_rx_cycle_end(&rp->rx);
    return push_cycle(res, &c);
}

/* ---- pass 2: the limit ----------------------------------------------------- */

static double allowed_region(const ig_audit_log_result *res, ig_region r, double m, bool exact)
{
    double v = IG_AUDIT_INF;
    for (size_t b = 0u; b < res->n_basis; b++) {
        double x = 0.0;
        if (res->basis_models[b] == IG_AUDIT_MODEL_ISO) {
            (void)ig_audit_region_speed_exact(&res->limits, IG_AUDIT_MODEL_ISO, r, m, &x);
        } else if (exact) {
            if (ig_audit_region_speed_exact(&res->limits, IG_AUDIT_MODEL_PAPER, r, m, &x) != IG_OK) {
                x = 0.0;
            }
        } else {
            x = ig_audit_curve_speed(res->curve, &res->limits, r, m, NULL);
        }
        v = fmin(v, x);
    }
    return v;
}

static double upper_region(const ig_audit_log_result *res, ig_region r, double m)
{
    double v = IG_AUDIT_INF;
    for (size_t b = 0u; b < res->n_basis; b++) {
        double x = 0.0;
        if (res->basis_models[b] == IG_AUDIT_MODEL_ISO) {
            (void)ig_audit_region_speed_exact(&res->limits, IG_AUDIT_MODEL_ISO, r, m, &x);
        } else {
            x = ig_audit_curve_speed_upper_bound(res->curve, &res->limits, r, m);
        }
        v = fmin(v, x);
    }
    return v;
}

/* allowed speed over the active regions; *region gets the binding one */
static double allowed_point(const ig_audit_log_result *res, uint8_t mask, double m, bool exact, int *region)
{
    double v = IG_AUDIT_INF;
    *region = -1;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        if ((mask & (1u << r)) == 0u) {
            continue;
        }
        double x = allowed_region(res, (ig_region)r, m, exact);
        if (x < v) {
            v = x;
            *region = r;
        }
    }
    return v;
}

static double upper_point(const ig_audit_log_result *res, uint8_t mask, double m)
{
    double v = IG_AUDIT_INF;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        if ((mask & (1u << r)) != 0u) {
            v = fmin(v, upper_region(res, (ig_region)r, m));
        }
    }
    return v;
}

static double norm3(const double v[3])
{
    return sqrt((v[0] * v[0]) + (v[1] * v[1]) + (v[2] * v[2]));
}

/* per cycle and point: speeds and masses (double rbd) */
static ig_status kinematics(ig_audit_log_result *res, double *m_lo, double *m_hi)
{
    const ig_robot_desc *d = res->opts.robot;
    const ig_monitor_config *mc = &res->opts.app.monitor;
    ig_rbd_model_d *base = malloc(sizeof *base);
    ig_rbd_model_d *model = malloc(sizeof *model);
    ig_rbd_state_d *s = malloc(sizeof *s);
    if ((base == NULL) || (model == NULL) || (s == NULL)) {
        free(base);
        free(model);
        free(s);
        return IG_E_FULL;
    }
    ig_status st = ig_rbd_model_init_d(base, d);
    if (st != IG_OK) {
        free(base);
        free(model);
        free(s);
        return IG_E_CONFIG;
    }
    *model = *base;
    double cur_payload = -1.0;
    double cur_com[3] = {0.0, 0.0, 0.0};
    const double window = (double)mc->cycle_s + (double)mc->latency_s;
    const double allowance = (double)mc->cart_accel_max_m_s2 * window;
    *m_lo = IG_AUDIT_INF;
    *m_hi = 0.0;
    for (uint64_t k = 0u; k < res->n_cycles; k++) {
        ig_audit_log_cycle *c = &res->cycles[k];
        /* the payload the monitor acknowledged (beyond the description's tool) */
        const double tool = d->has_tool ? d->tool.mass_kg : 0.0;
        double extra = c->payload_kg - tool;
        if ((extra != cur_payload) || (memcmp(cur_com, c->payload_com_m, sizeof cur_com) != 0)) {
            *model = *base;
            if (extra > 1e-9) {
                ig_inertial pl;
                memset(&pl, 0, sizeof pl);
                pl.mass_kg = extra;
                memcpy(pl.com_m, c->payload_com_m, sizeof pl.com_m);
                (void)ig_rbd_set_payload_d(model, &pl);
            }
            cur_payload = extra;
            memcpy(cur_com, c->payload_com_m, sizeof cur_com);
        }
        double q[IG_MAX_JOINTS] = {0.0};
        for (uint8_t j = 0u; j < d->n_joints; j++) {
            /* clipped into the description's limits, as the monitor does */
            q[j] = fmin(fmax(c->q[j], d->joints[j].pos_min), d->joints[j].pos_max);
        }
        st = ig_rbd_update_d(model, q, s);
        for (uint8_t p = 0u; p < d->n_points; p++) {
            c->speed_cmd[p] = 0.0;
            c->mass_cmd[p] = IG_AUDIT_NAN;
            c->speed_meas[p] = 0.0;
            c->mass_meas[p] = IG_AUDIT_NAN;
            c->allowed_cmd[p] = IG_AUDIT_NAN;
            c->allowed_meas[p] = IG_AUDIT_NAN;
            c->active_mask[p] = 0u;
            if (st != IG_OK) {
                c->mass_cmd[p] = IG_RBD_MASS_CAP_KG;
                c->mass_meas[p] = IG_RBD_MASS_CAP_KG;
                continue;
            }
            double v[3];
            double vm[3];
            double vr[3];
            ig_rbd_point_velocity_d(s, p, c->dq_out, v);
            ig_rbd_point_velocity_d(s, p, c->dq_meas, vm);
            ig_rbd_point_velocity_d(s, p, c->dq_req, vr);
            c->speed_cmd[p] = norm3(v);
            c->speed_meas[p] = norm3(vm);
            c->mass_cmd[p] = (c->speed_cmd[p] > 1e-12) ? ig_rbd_reflected_mass_along_d(s, p, v)
                                                       : ig_rbd_worst_reflected_mass_d(s, p);
            c->mass_meas[p] = (c->speed_meas[p] > 1e-12) ? ig_rbd_reflected_mass_along_d(s, p, vm)
                                                         : ig_rbd_worst_reflected_mass_d(s, p);
            /* height zones, as the monitor's rule (ig_monitor_limit.c) with
             * the request's speed (>= the clamped one: more regions active) */
            const double z = s->point_pos_m[p][2];
            const double reach = d->points[p].radius_m + (double)mc->zone_margin_m +
                                 ((fmax(c->speed_meas[p], norm3(vr)) + allowance) * window);
            uint8_t mask = 0u;
            for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
                const ig_monitor_zone *zn = &mc->zone[p][r];
                bool in_zone = !zn->enabled || (((z + reach) >= (double)zn->z_min_m) && ((z - reach) <= (double)zn->z_max_m));
                if (res->limits.region_guarded[r] && in_zone && (((mc->point_mask >> p) & 1u) != 0u)) {
                    mask = (uint8_t)(mask | (1u << r));
                }
            }
            c->active_mask[p] = mask;
            if (mask != 0u) {
                if (c->speed_cmd[p] > (double)mc->direction_eps_m_s) {
                    *m_lo = fmin(*m_lo, c->mass_cmd[p]);
                    *m_hi = fmax(*m_hi, c->mass_cmd[p]);
                }
                if (c->speed_meas[p] > (double)mc->direction_eps_m_s) {
                    *m_lo = fmin(*m_lo, c->mass_meas[p]);
                    *m_hi = fmax(*m_hi, c->mass_meas[p]);
                }
            }
        }
    }
    free(base);
    free(model);
    free(s);
    return IG_OK;
}

static void check_limits(ig_audit_log_result *res)
{
    const ig_robot_desc *d = res->opts.robot;
    const ig_monitor_config *mc = &res->opts.app.monitor;
    const double window = (double)mc->cycle_s + (double)mc->latency_s;
    const double allowance = (double)mc->cart_accel_max_m_s2 * window;
    const double eps = (double)mc->direction_eps_m_s;
    uint32_t overspeed_run = 0u;
    bool overspeed_reported = false;
    for (uint64_t k = 0u; k < res->n_cycles; k++) {
        ig_audit_log_cycle *c = &res->cycles[k];
        const bool stopped = (c->state == (uint8_t)IG_MONITOR_START_UP) || (c->state == (uint8_t)IG_MONITOR_FAULT);
        const bool moving = (c->state == (uint8_t)IG_MONITOR_RUN) || (c->state == (uint8_t)IG_MONITOR_SAFE_STOP);
        if (stopped && c->have_clamped) {
            for (uint8_t j = 0u; j < d->n_joints; j++) {
                if (fabs(c->dq_out[j]) > 0.0) {
                    (void)add_finding(res, IG_AUDIT_FIND_LIMIT, k, c->line, c->time_us,
                                      "state %s: joint %u commanded %.4f rad/s (the limit is 0)",
                                      ig_monitor_state_name((ig_monitor_state_id)c->state), (unsigned)j + 1u, c->dq_out[j]);
                    break;
                }
            }
        }
        bool over = false;
        for (uint8_t p = 0u; p < d->n_points; p++) {
            if (c->active_mask[p] == 0u) {
                continue;
            }
            int region = -1;
            /* the measured speed (overspeed supervision) */
            if (c->speed_meas[p] > eps) {
                double vmeas = allowed_point(res, c->active_mask[p], c->mass_meas[p], false, &region);
                c->allowed_meas[p] = vmeas;
                if ((c->speed_meas[p] > (fmax(vmeas - allowance, 0.0) + (double)mc->overspeed_tol_m_s)) &&
                    (c->speed_meas[p] > (fmax(upper_point(res, c->active_mask[p], c->mass_meas[p]) - allowance, 0.0) +
                                         (double)mc->overspeed_tol_m_s))) {
                    over = true;
                }
            }
            if (!moving || !c->have_clamped || !(c->speed_cmd[p] > eps)) {
                continue;
            }
            const double need = c->speed_cmd[p] + allowance;
            double v = allowed_point(res, c->active_mask[p], c->mass_cmd[p], false, &region);
            bool exact = false;
            if (need > v + 1e-9) {
                /* the curve's conservative value is exceeded: decide with
                 * the upper bound, or the exact model between the two */
                double vu = upper_point(res, c->active_mask[p], c->mass_cmd[p]);
                if (need <= vu) {
                    res->exact_evaluations++;
                    v = allowed_point(res, c->active_mask[p], c->mass_cmd[p], true, &region);
                    exact = true;
                }
            }
            c->allowed_cmd[p] = v;
            if (need > v + 1e-9) {
                ig_audit_finding *f = add_finding(
                    res, IG_AUDIT_FIND_LIMIT, k, c->line, c->time_us,
                    "%s: clamped command %.4f m/s + allowance %.4f m/s > allowed %.4f m/s (%s, %.3f kg)",
                    d->points[p].name, c->speed_cmd[p], allowance, v,
                    (region >= 0) ? ig_collision_site_name((ig_region)region) : "-", c->mass_cmd[p]);
                if (f != NULL) {
                    f->point = (int)p;
                    f->region = region;
                    f->speed_m_s = c->speed_cmd[p];
                    f->allowance_m_s = allowance;
                    f->allowed_m_s = v;
                    f->mass_kg = c->mass_cmd[p];
                    f->exact = exact;
                }
            }
        }
        if ((c->state == (uint8_t)IG_MONITOR_RUN) && over) {
            overspeed_run++;
            if ((overspeed_run > ((uint32_t)mc->overspeed_cycles + 2u)) && !overspeed_reported) {
                (void)add_finding(res, IG_AUDIT_FIND_STOP, k, c->line, c->time_us,
                                  "measured speed above the limit for %u cycles (overspeed_cycles %u), monitor still "
                                  "in RUN",
                                  (unsigned)overspeed_run, (unsigned)mc->overspeed_cycles);
                overspeed_reported = true;
            }
        } else {
            overspeed_run = 0u;
            overspeed_reported = false;
        }
    }
}

static int cmp_finding(const void *a, const void *b)
{
    const ig_audit_finding *x = a;
    const ig_audit_finding *y = b;
    if (x->cycle != y->cycle) {
        return (x->cycle < y->cycle) ? -1 : 1;
    }
    if (x->line != y->line) {
        return (x->line < y->line) ? -1 : 1;
    }
    return (x->cls < y->cls) ? -1 : (x->cls > y->cls) ? 1 : 0;
}

ig_status ig_audit_log_run(const ig_audit_log_opts *o, FILE *fp, const char *file_name, ig_audit_log_result *res,
                           char *err, size_t err_len)
{
    if ((o == NULL) || (o->robot == NULL) || (fp == NULL) || (res == NULL)) {
        (void)snprintf(err, err_len, "log audit: missing robot or input");
        return IG_E_ARG;
    }
    memset(res, 0, sizeof *res);
    res->opts = *o;
    res->opts.app.monitor.robot = o->robot;
    res->file_name = (file_name != NULL) ? file_name : "(log)";
    const ig_monitor_config *mc = &res->opts.app.monitor;
    if (ig_monitor_config_check(mc) != IG_MONITOR_FAULT_NONE) {
        (void)snprintf(err, err_len, "--config: the monitor configuration is refused (%s)",
                       ig_monitor_fault_name(ig_monitor_config_check(mc)));
        return IG_E_CONFIG;
    }
    /* the limits, from the same configuration values */
    ig_audit_limits_default(&res->limits);
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        res->limits.region_guarded[r] = mc->region_guarded[r];
        res->limits.force_limit_N[r] = (double)mc->force_limit_N[r];
    }
    for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
        res->limits.contact_guarded[c] = mc->contact_guarded[c];
    }
    res->limits.deflection_limit_mm = (double)mc->chest_deflection_limit_mm;
    res->limits.uncertainty_factor = (double)mc->model_uncertainty_factor;
    if (mc->basis != IG_MONITOR_BASIS_ISO) {
        res->basis_models[res->n_basis++] = IG_AUDIT_MODEL_PAPER;
    }
    if (mc->basis != IG_MONITOR_BASIS_MAP) {
        res->basis_models[res->n_basis++] = IG_AUDIT_MODEL_ISO;
    }
    static replay rp; /* large (E2E states): static, one audit at a time */
    memset(&rp, 0, sizeof rp);
    rp.cfg = &res->opts.app;
    rp.n_joints = o->robot->n_joints;
    rp.last_state = UNKNOWN_STATE;
    if (o->robot->has_tool) {
        rp.payload_kg = o->robot->tool.mass_kg; /* what the app reports before any request */
    }
    if (ig_native_rx_init(&rp.rx, res->opts.app.e2e_max_delta_counter) != IG_OK) {
        (void)snprintf(err, err_len, "--config: e2e_max_delta_counter outside 1..14");
        return IG_E_CONFIG;
    }
    ig_audit_candump_reader rd;
    ig_audit_candump_reader_init(&rd, fp, res->file_name);
    ig_audit_candump_record rec;
    bool first = true;
    uint64_t last_t = 0u;
    for (;;) {
        ig_status st = ig_audit_candump_next(&rd, &rec, err, err_len);
        if (st == IG_E_EMPTY) {
            break;
        }
        if (st != IG_OK) {
            return st;
        }
        if (first) {
            res->time_first_s = (double)rec.time_us * 1e-6;
            first = false;
        } else if (rec.time_us < last_t) {
            res->time_backwards = true;
        }
        last_t = rec.time_us;
        res->time_last_s = (double)rec.time_us * 1e-6;
        if ((rec.frame.flags & IG_CAN_FLAG_ERR) != 0u) {
            res->frames_error++;
            continue;
        }
        const bool is_status = (ig_native_identify(&rec.frame, NULL) == IG_NATIVE_MSG_STATUS);
        if (res->opts.app.profile == IG_APP_PROFILE_CIA402) {
            apply_cia402(res, &rp, &rec, rd.line_no);
        } else {
            apply_native(res, &rp, &rec, rd.line_no);
        }
        if (is_status && !end_cycle(res, &rp, rd.line_no, rec.time_us)) {
            (void)snprintf(err, err_len, "%s: out of memory at line %llu", res->file_name,
                           (unsigned long long)rd.line_no);
            return IG_E_FULL;
        }
    }
    res->lines = rd.line_no;
    res->records = rd.records;
    res->skipped = rd.skipped;
    /* pass 2 */
    double m_lo = 0.0;
    double m_hi = 0.0;
    ig_status st = kinematics(res, &m_lo, &m_hi);
    if (st != IG_OK) {
        (void)snprintf(err, err_len, "--robot: the description of %s is refused by the rigid-body model",
                       o->robot->name);
        return st;
    }
    if ((mc->basis != IG_MONITOR_BASIS_ISO) && isfinite(m_lo) && (m_hi > 0.0)) {
        res->curve = malloc(sizeof *res->curve);
        if (res->curve == NULL) {
            return IG_E_FULL;
        }
        const double hi = fmin(fmax(m_hi, m_lo), IG_COLLISION_MASS_MAX_KG);
        st = ig_audit_curve_build(res->curve, &res->limits, fmin(m_lo, hi), hi, o->curve_ratio, o->threads, NULL,
                                  NULL);
        if (st != IG_OK) {
            (void)snprintf(err, err_len, "collision model curve failed (status %d)", (int)st);
            return st;
        }
    }
    check_limits(res);
    if (res->n_kept > 0u) {
        qsort(res->findings, res->n_kept, sizeof res->findings[0], cmp_finding);
    }
    return IG_OK;
}

void ig_audit_log_free(ig_audit_log_result *res)
{
    if (res == NULL) {
        return;
    }
    free(res->cycles);
    free(res->findings);
    free(res->curve);
    res->cycles = NULL;
    res->findings = NULL;
    res->curve = NULL;
}

/* ig_plant_wire: see the header. */
#include "host_sim/plant/ig_plant_wire.h"

#include <math.h>
#include <string.h>

ig_status ig_plant_wire_init(ig_plant_wire *w, ig_scn_profile profile, bool fd, uint8_t n_joints)
{
    if (w == NULL || n_joints == 0u || n_joints > IG_MAX_JOINTS) {
        return IG_E_ARG;
    }
    memset(w, 0, sizeof *w);
    w->fd = fd;
    w->n_joints = n_joints;
    w->profile = profile == IG_SCN_PROFILE_CIA402 ? IG_SCN_PROFILE_CIA402 : IG_SCN_PROFILE_NATIVE;
    w->send_sync = true;
    if (w->profile == IG_SCN_PROFILE_CIA402) {
        ig_status cs = ig_cia402_config_default(&w->cia402, n_joints, IG_PLANT_WIRE_CIA402_FIRST_NODE,
                                                IG_PLANT_WIRE_CIA402_COUNTS_PER_RAD,
                                                IG_PLANT_WIRE_CIA402_VEL_UNITS_PER_RAD_S);
        if (cs != IG_OK) {
            return cs;
        }
    }
    ig_native_tx_init(&w->tx);
    ig_native_tx_init(&w->spoof_tx);
    /* the drives accept any forward step of the counter (they only need
     * fresh, correct data; the monitor is the strict receiver) */
    return ig_native_rx_init(&w->rx, 14u);
}

ig_status ig_plant_wire_set_cia402(ig_plant_wire *w, const ig_cia402_config *cfg)
{
    if (w == NULL || cfg == NULL || w->profile != IG_SCN_PROFILE_CIA402) {
        return IG_E_ARG;
    }
    if (ig_cia402_config_check(cfg) != IG_OK || cfg->n_joints != w->n_joints) {
        return IG_E_CONFIG;
    }
    w->cia402 = *cfg;
    return IG_OK;
}

static bool is_cia402(const ig_plant_wire *w)
{
    return w->profile == IG_SCN_PROFILE_CIA402;
}

/* CIA402: the joint whose TPDO (tpdo true) or RPDO the frame's id is, or -1. */
static int pdo_joint(const ig_plant_wire *w, const ig_can_frame *f, bool tpdo)
{
    if (!is_cia402(w) || (f->flags & (IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR | IG_CAN_FLAG_ERR)) != 0u) {
        return -1;
    }
    for (uint8_t j = 0; j < w->cia402.n_joints; j++) {
        uint16_t id = tpdo ? w->cia402.joint[j].tpdo_id : w->cia402.joint[j].rpdo_id;
        if (f->id == (uint32_t)id) {
            return (int)j;
        }
    }
    return -1;
}

static ig_scn_msg msg_of(const ig_plant_wire *w, const ig_can_frame *f)
{
    if (pdo_joint(w, f, true) >= 0) {
        return IG_SCN_MSG_STATE;
    }
    if (pdo_joint(w, f, false) >= 0) {
        return IG_SCN_MSG_CLAMPED;
    }
    switch (ig_native_identify(f, NULL)) {
    case IG_NATIVE_MSG_JOINT_STATE:
    case IG_NATIVE_MSG_JOINT_STATES_FD:
        return IG_SCN_MSG_STATE;
    case IG_NATIVE_MSG_VEL_REQUEST:
    case IG_NATIVE_MSG_VEL_REQUEST_FD:
    case IG_NATIVE_MSG_CONFIG_REQUEST:
    case IG_NATIVE_MSG_CONFIG_REQUEST_FD:
        return IG_SCN_MSG_COMMAND;
    case IG_NATIVE_MSG_VEL_CLAMPED:
    case IG_NATIVE_MSG_VEL_CLAMPED_FD:
        return IG_SCN_MSG_CLAMPED;
    default:
        return IG_SCN_MSG_ANY;
    }
}

static void push_delayed(ig_plant_wire *w, const ig_can_frame *f, double release_s, bool inbound)
{
    if (w->n_delayed < IG_PLANT_WIRE_DELAY_SLOTS) {
        w->delayed[w->n_delayed].f = *f;
        w->delayed[w->n_delayed].release_s = release_s;
        w->delayed[w->n_delayed].inbound = inbound;
        w->n_delayed++;
    } else {
        w->frames_dropped++; /* a delay longer than the slots can hold is a loss */
    }
}

/* Whether fault f (may be NULL) acts on a frame of PDO joint pj (-1: not
 * a PDO, every active fault acts). */
static bool hits(const ig_scn_fault *f, int pj)
{
    return f != NULL && (pj < 0 || f->joint < 0 || (int)f->joint == pj);
}

/* Applies drop/delay/duplicate/reorder to one frame going one way.
 * Returns the number of frames (0..2) to pass on now, in out[]. */
static size_t frame_faults(ig_plant_wire *w, const ig_plant *p, const ig_can_frame *f, double t_s, bool inbound,
                           ig_can_frame out[2])
{
    ig_scn_msg m = msg_of(w, f);
    if (m == IG_SCN_MSG_ANY) {
        out[0] = *f;
        return 1;
    }
    /* CIA402: a fault with `joint J` acts on that drive's PDO only */
    int pj = pdo_joint(w, f, m == IG_SCN_MSG_STATE);
    if (hits(ig_plant_fault_active(p, IG_FAULT_DROP, m, t_s), pj)) {
        w->frames_dropped++;
        return 0;
    }
    const ig_scn_fault *d = ig_plant_fault_active(p, IG_FAULT_DELAY, m, t_s);
    if (hits(d, pj)) {
        w->frames_delayed++;
        push_delayed(w, f, t_s + d->delay_ms * 1e-3, inbound);
        return 0;
    }
    int dir = inbound ? 1 : 0;
    if (hits(ig_plant_fault_active(p, IG_FAULT_REORDER, m, t_s), pj)) {
        if (!w->hold_valid[dir][m]) {
            w->hold[dir][m] = *f;
            w->hold_valid[dir][m] = true;
            return 0;
        }
        out[0] = *f;
        out[1] = w->hold[dir][m];
        w->hold_valid[dir][m] = false;
        return 2;
    }
    size_t n = 0;
    out[n++] = *f;
    if (w->hold_valid[dir][m]) { /* reorder window ended with a frame held */
        out[n++] = w->hold[dir][m];
        w->hold_valid[dir][m] = false;
        return n;
    }
    if (hits(ig_plant_fault_active(p, IG_FAULT_DUPLICATE, m, t_s), pj)) {
        w->frames_duplicated++;
        out[n++] = *f;
    }
    return n;
}

static float clampf_cmd(double v)
{
    if (!isfinite(v)) {
        return (float)v;
    }
    double lim = (double)IG_NATIVE_CMD_VEL_MAX;
    return (float)fmin(fmax(v, -lim), lim);
}

static void counter_jumps(ig_plant_wire *w, const ig_plant *p, double t_s)
{
    for (uint8_t i = 0; i < p->scn.n_faults; i++) {
        const ig_scn_fault *f = &p->scn.faults[i];
        if (f->kind != IG_FAULT_COUNTER_JUMP || t_s + 0.5 * p->dt_s < f->at_s) {
            continue;
        }
        /* for_s == 0: one jump at at_s; otherwise a jump every cycle of the window */
        if (f->for_s > 0.0) {
            if (t_s + 0.5 * p->dt_s >= f->at_s + f->for_s) {
                continue;
            }
        } else if (w->counter_jump_done[i]) {
            continue;
        }
        w->counter_jump_done[i] = true;
        for (uint32_t id = 0x100u; id < 0x180u; id++) {
            ig_can_frame probe;
            memset(&probe, 0, sizeof probe);
            probe.id = id;
            int slot = ig_native_slot_of_id(id);
            if (slot < 0) {
                continue;
            }
            ig_scn_msg m = msg_of(w, &probe);
            if (m == IG_SCN_MSG_CLAMPED || m == IG_SCN_MSG_ANY) {
                continue; /* not the plant's frames */
            }
            if (f->msg != IG_SCN_MSG_ANY && f->msg != m) {
                continue;
            }
            uint8_t c = w->tx.counter[slot];
            for (int k = 0; k < (int)f->value; k++) {
                c = ig_e2e_next_counter(c);
            }
            w->tx.counter[slot] = c;
        }
    }
}

size_t ig_plant_wire_encode(ig_plant_wire *w, const ig_plant *p, const ig_plant_tx *tx, double t_s,
                            ig_can_frame *out, size_t cap)
{
    ig_can_frame raw[16];
    size_t nraw = 0;
    uint8_t n = w->n_joints;
    counter_jumps(w, p, t_s);
    w->cycle_tag = (uint8_t)((w->cycle_tag + 1u) & 0xFu);
    /* joint states; NaN cannot be carried by the fixed-point fields, so the
     * plant's NaN fault is sent as the one thing a broken encoder can put
     * there: a value the decoder must refuse (out of range) */
    if (is_cia402(w)) {
        /* the SYNC master's cycle start, then the drives' synchronous TPDOs */
        if (w->send_sync && ig_cia402_encode_sync(&w->cia402, w->sync_counter, &raw[nraw]) == IG_OK) {
            nraw++;
        }
        for (uint8_t j = 0; j < n; j++) {
            int32_t pc = INT32_MAX;
            int32_t vu = INT32_MAX;
            if (ig_cia402_to_counts(&w->cia402.joint[j], tx->q_meas[j], tx->dq_meas[j], &pc, &vu) != IG_OK) {
                /* NaN or beyond INTEGER32: a value the decoder must refuse */
                pc = INT32_MAX;
                vu = INT32_MAX;
            }
            if (ig_cia402_encode_tpdo(&w->cia402, j, pc, vu, &raw[nraw]) == IG_OK) {
                nraw++;
            } else {
                w->decode_errors++;
            }
        }
    } else if (w->fd) {
        ig_native_joint_states js;
        memset(&js, 0, sizeof js);
        js.cycle_tag = w->cycle_tag;
        js.n_joints = n;
        for (uint8_t j = 0; j < n; j++) {
            js.q_rad[j] = (float)tx->q_meas[j];
            js.dq_rad_s[j] = (float)tx->dq_meas[j];
        }
        ig_status st = ig_native_encode_joint_states_fd(&w->tx, &js, &raw[nraw]);
        if (st == IG_OK) {
            raw[nraw].flags |= IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS;
            nraw++;
        } else {
            w->decode_errors++;
        }
    } else {
        for (uint8_t j = 0; j < n; j++) {
            ig_native_joint_state js;
            js.joint = j;
            js.cycle_tag = w->cycle_tag;
            js.q_rad = (float)tx->q_meas[j];
            js.dq_rad_s = (float)tx->dq_meas[j];
            if (ig_native_encode_joint_state(&w->tx, &js, &raw[nraw]) == IG_OK) {
                nraw++;
            } else {
                w->decode_errors++; /* encoder refused: the frame is simply missing */
            }
        }
    }
    /* requested velocities */
    if (w->fd) {
        ig_native_vel_all va;
        memset(&va, 0, sizeof va);
        va.cycle_tag = w->cycle_tag;
        va.n_joints = n;
        for (uint8_t j = 0; j < n; j++) {
            va.dq_rad_s[j] = clampf_cmd(tx->dq_req[j]);
        }
        if (ig_native_encode_vel_request_fd(&w->tx, &va, &raw[nraw]) == IG_OK) {
            raw[nraw].flags |= IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS;
            nraw++;
        }
    } else {
        for (uint8_t g = 0; g * IG_NATIVE_JOINTS_PER_GROUP < n; g++) {
            ig_native_vel_group vg;
            memset(&vg, 0, sizeof vg);
            vg.group = g;
            vg.cycle_tag = w->cycle_tag;
            for (uint8_t k = 0; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
                uint8_t j = (uint8_t)(g * IG_NATIVE_JOINTS_PER_GROUP + k);
                vg.dq_rad_s[k] = j < n ? clampf_cmd(tx->dq_req[j]) : 0.0f;
            }
            if (ig_native_encode_vel_request(&w->tx, &vg, &raw[nraw]) == IG_OK) {
                nraw++;
            }
        }
    }
    if (tx->payload_request) {
        ig_native_config_request cr;
        memset(&cr, 0, sizeof cr);
        cr.tag = w->fd ? (uint8_t)(++w->cfg_tag) : 0u;
        cr.payload.mass_kg = (float)tx->payload_kg;
        for (int k = 0; k < 3; k++) {
            cr.payload.com_m[k] = (float)tx->payload_com_m[k];
        }
        if (ig_native_encode_config_request(&w->tx, &cr, w->fd, &raw[nraw]) == IG_OK) {
            if (w->fd) {
                raw[nraw].flags |= IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS;
            }
            nraw++;
        }
    }
    /* a spoofing node: its own valid-CRC stream of requests */
    if (ig_plant_fault_active(p, IG_FAULT_SPOOF, IG_SCN_MSG_ANY, t_s) != NULL && nraw < 16u) {
        if (w->fd) {
            ig_native_vel_all va;
            memset(&va, 0, sizeof va);
            va.cycle_tag = w->cycle_tag;
            va.n_joints = n;
            for (uint8_t j = 0; j < n; j++) {
                va.dq_rad_s[j] = 3.0f;
            }
            if (ig_native_encode_vel_request_fd(&w->spoof_tx, &va, &raw[nraw]) == IG_OK) {
                raw[nraw].flags |= IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS;
                nraw++;
            }
        } else {
            ig_native_vel_group vg;
            memset(&vg, 0, sizeof vg);
            vg.cycle_tag = w->cycle_tag;
            for (uint8_t k = 0; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
                vg.dq_rad_s[k] = 3.0f;
            }
            if (ig_native_encode_vel_request(&w->spoof_tx, &vg, &raw[nraw]) == IG_OK) {
                nraw++;
            }
        }
    }
    size_t nout = 0;
    /* delayed outbound frames now due, in the order they were delayed */
    size_t keep = 0;
    for (size_t i = 0; i < w->n_delayed; i++) {
        if (!w->delayed[i].inbound && w->delayed[i].release_s <= t_s + 1e-9 && nout < cap) {
            out[nout++] = w->delayed[i].f;
        } else {
            w->delayed[keep++] = w->delayed[i];
        }
    }
    w->n_delayed = keep;
    for (size_t i = 0; i < nraw; i++) {
        ig_scn_msg m = msg_of(w, &raw[i]);
        /* PDOs carry no CRC: the crc fault acts on native frames only */
        if (pdo_joint(w, &raw[i], true) < 0 && ig_plant_fault_active(p, IG_FAULT_CRC, m, t_s) != NULL) {
            raw[i].data[0] ^= 0x01u;
        }
        ig_can_frame two[2];
        size_t k = frame_faults(w, p, &raw[i], t_s, false, two);
        for (size_t j = 0; j < k && nout < cap; j++) {
            out[nout++] = two[j];
        }
    }
    w->frames_out += (uint32_t)nout;
    return nout;
}

static void decode_inbound(ig_plant_wire *w, const ig_can_frame *f, double t_s)
{
    if (is_cia402(w)) {
        uint8_t j = 0;
        float dq = 0.0f;
        ig_status cs = ig_cia402_decode_target_velocity(&w->cia402, f, &j, &dq);
        if (cs == IG_OK && j < w->n_joints) {
            w->frames_in++;
            w->dq_clamped[j] = (double)dq;
            w->rpdo_new[j] = true;
            return;
        }
        if (cs != IG_E_UNSUPPORTED) {
            w->decode_errors++;
            return;
        }
        /* not an RPDO: status, diagnostics and acks stay native */
    }
    ig_native_msg m;
    ig_status st = ig_native_decode(&w->rx, f, &m);
    if (st == IG_NATIVE_NOT_MINE) {
        return;
    }
    if (st != IG_OK) {
        w->decode_errors++;
        return;
    }
    w->frames_in++;
    switch (m.kind) {
    case IG_NATIVE_MSG_VEL_CLAMPED: {
        uint8_t g = m.index;
        for (uint8_t k = 0; k < IG_NATIVE_JOINTS_PER_GROUP; k++) {
            uint8_t j = (uint8_t)(g * IG_NATIVE_JOINTS_PER_GROUP + k);
            if (j < w->n_joints) {
                w->dq_clamped[j] = (double)m.vel_group.dq_rad_s[k];
            }
        }
        w->clamped_group_tag[g] = m.vel_group.cycle_tag;
        w->clamped_group_new[g] = true;
        break;
    }
    case IG_NATIVE_MSG_VEL_CLAMPED_FD:
        for (uint8_t j = 0; j < w->n_joints; j++) {
            w->dq_clamped[j] = (double)m.vel_all.dq_rad_s[j];
        }
        w->clamped_fd_new = true;
        break;
    case IG_NATIVE_MSG_STATUS:
        w->status = m.status;
        w->have_status = true;
        w->status_time_s = t_s;
        break;
    case IG_NATIVE_MSG_DIAG_POINT:
        if (m.index < IG_NATIVE_MAX_POINTS) {
            w->diag_point[m.index] = m.diag_point;
            w->have_diag = true;
        }
        break;
    case IG_NATIVE_MSG_DIAG_FORCES:
        w->diag_forces = m.diag_forces;
        break;
    case IG_NATIVE_MSG_DIAG_FD:
        for (uint8_t i = 0; i < IG_NATIVE_MAX_POINTS; i++) {
            w->diag_point[i].point = i;
            w->diag_point[i].limiting_region = m.diag_all.limiting_region[i];
            w->diag_point[i].reflected_mass_kg = m.diag_all.reflected_mass_kg[i];
            w->diag_point[i].speed_m_s = m.diag_all.speed_m_s[i];
            w->diag_point[i].allowed_speed_m_s = m.diag_all.allowed_speed_m_s[i];
        }
        memcpy(w->diag_forces.force_N, m.diag_all.force_N, sizeof w->diag_forces.force_N);
        w->have_diag = true;
        break;
    case IG_NATIVE_MSG_CONFIG_ACK:
    case IG_NATIVE_MSG_CONFIG_ACK_FD:
        w->ack = m.config_ack;
        w->have_ack = true;
        break;
    default:
        break;
    }
}

void ig_plant_wire_receive(ig_plant_wire *w, const ig_plant *p, const ig_can_frame *f, double t_s)
{
    ig_can_frame two[2];
    size_t k = frame_faults(w, p, f, t_s, true, two);
    for (size_t i = 0; i < k; i++) {
        decode_inbound(w, &two[i], t_s);
    }
}

void ig_plant_wire_poll(ig_plant_wire *w, const ig_plant *p, double t_s)
{
    (void)p;
    size_t keep = 0;
    for (size_t i = 0; i < w->n_delayed; i++) {
        if (w->delayed[i].inbound && w->delayed[i].release_s <= t_s + 1e-9) {
            decode_inbound(w, &w->delayed[i].f, t_s);
        } else {
            w->delayed[keep++] = w->delayed[i];
        }
    }
    w->n_delayed = keep;
}

void ig_plant_wire_take_rx(ig_plant_wire *w, ig_plant_rx *rx)
{
    memset(rx, 0, sizeof *rx);
    bool complete = w->clamped_fd_new;
    if (is_cia402(w)) {
        complete = true;
        for (uint8_t j = 0; j < w->n_joints; j++) {
            complete = complete && w->rpdo_new[j];
        }
        if (complete) {
            memset(w->rpdo_new, 0, sizeof w->rpdo_new);
        }
    } else if (!complete) {
        uint8_t groups = (uint8_t)((w->n_joints + IG_NATIVE_JOINTS_PER_GROUP - 1u) / IG_NATIVE_JOINTS_PER_GROUP);
        complete = true;
        for (uint8_t g = 0; g < groups; g++) {
            if (!w->clamped_group_new[g] || w->clamped_group_tag[g] != w->clamped_group_tag[0]) {
                complete = false;
            }
        }
    }
    if (complete) {
        rx->have_clamped = true;
        memcpy(rx->dq_clamped, w->dq_clamped, sizeof rx->dq_clamped);
        memset(w->clamped_group_new, 0, sizeof w->clamped_group_new);
        w->clamped_fd_new = false;
    }
    rx->stop_output = w->have_status && w->status.stop_output;
    ig_native_rx_cycle_end(&w->rx);
}

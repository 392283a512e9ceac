/* Shared by the protocol fuzz target and property test: re-encode a decoded
 * native message and compare the payload with the frame it came from. Any
 * message a decoder accepts must be representable, and encoding it again
 * must give the same bytes (E2E CRC and counter aside): decoders and
 * encoders agree on every layout, scaling and rounding rule. */
#ifndef FUZZ_PROTO_REENCODE_H
#define FUZZ_PROTO_REENCODE_H

#include <stdbool.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"

static ig_status proto_reencode(const ig_native_msg *m, ig_can_frame *g)
{
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    switch (m->kind) {
    case IG_NATIVE_MSG_STATUS: return ig_native_encode_status(&tx, &m->status, g);
    case IG_NATIVE_MSG_VEL_CLAMPED: return ig_native_encode_vel_clamped(&tx, &m->vel_group, g);
    case IG_NATIVE_MSG_VEL_CLAMPED_FD: return ig_native_encode_vel_clamped_fd(&tx, &m->vel_all, g);
    case IG_NATIVE_MSG_JOINT_STATE: return ig_native_encode_joint_state(&tx, &m->joint_state, g);
    case IG_NATIVE_MSG_JOINT_STATES_FD: return ig_native_encode_joint_states_fd(&tx, &m->joint_states, g);
    case IG_NATIVE_MSG_VEL_REQUEST: return ig_native_encode_vel_request(&tx, &m->vel_group, g);
    case IG_NATIVE_MSG_VEL_REQUEST_FD: return ig_native_encode_vel_request_fd(&tx, &m->vel_all, g);
    case IG_NATIVE_MSG_DIAG_POINT: return ig_native_encode_diag_point(&tx, &m->diag_point, g);
    case IG_NATIVE_MSG_DIAG_FORCES: return ig_native_encode_diag_forces(&tx, &m->diag_forces, g);
    case IG_NATIVE_MSG_DIAG_FD: return ig_native_encode_diag_fd(&tx, &m->diag_all, g);
    case IG_NATIVE_MSG_CONFIG_REQUEST: return ig_native_encode_config_request(&tx, &m->config_request, false, g);
    case IG_NATIVE_MSG_CONFIG_REQUEST_FD: return ig_native_encode_config_request(&tx, &m->config_request, true, g);
    case IG_NATIVE_MSG_CONFIG_ACK: return ig_native_encode_config_ack(&tx, &m->config_ack, false, g);
    case IG_NATIVE_MSG_CONFIG_ACK_FD: return ig_native_encode_config_ack(&tx, &m->config_ack, true, g);
    case IG_NATIVE_MSG_FAULT_RESET: return ig_native_encode_fault_reset(&tx, &m->fault_reset, g);
    case IG_NATIVE_MSG_HEARTBEAT: return ig_native_encode_heartbeat(&tx, &m->heartbeat, g);
    default: return IG_E_ARG;
    }
}

/* true when g (re-encoded) carries the same message as f (received). */
static bool proto_same_payload(const ig_can_frame *f, const ig_can_frame *g)
{
    if ((f->id != g->id) || (f->len != g->len) || ((f->data[1] & 0xF0u) != (g->data[1] & 0xF0u))) {
        return false;
    }
    return memcmp(&f->data[2], &g->data[2], (size_t)f->len - 2u) == 0;
}

#endif

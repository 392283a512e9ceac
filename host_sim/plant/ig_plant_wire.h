/* ig_plant_wire: the plant's side of the CAN protocol (host).
 *
 * Turns what the plant sends in a cycle (ig_plant_tx) into native-profile
 * frames (firmware/protocol/ig_native.h: JOINT_STATE per joint or
 * JOINT_STATES_FD, VEL_REQUEST groups or VEL_REQUEST_FD, CONFIG_REQUEST)
 * and decodes what the monitor sends (VEL_CLAMPED(_FD), STATUS, the
 * diagnostics) into ig_plant_rx and the latest status/diagnostics.
 * It is also where the scenario's frame faults act, the same way over the
 * in-process bus and over SocketCAN:
 *   drop / delay / duplicate / reorder  on the frames of the selected msg
 *     (state and command on the way out, clamped on the way in);
 *   crc           one bit of the E2E CRC byte flipped (detected by any CRC);
 *   counter_jump  the alive counters of the msg's IDs skip `value` steps, once
 *                 (for 0) or every cycle of the window;
 *   spoof         an extra VEL_REQUEST stream from another node (its own
 *                 alive counters, 3 rad/s on every joint) interleaves with
 *                 the controller's;
 * The CiA 402 profile is not implemented in the wire layer yet
 * (ig_plant_wire_init returns IG_E_UNSUPPORTED). */
#ifndef IG_PLANT_WIRE_H
#define IG_PLANT_WIRE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/protocol/ig_native.h"
#include "hal/ig_can_frame.h"
#include "host_sim/plant/ig_plant.h"

#define IG_PLANT_WIRE_DELAY_SLOTS 256u
#define IG_PLANT_WIRE_MAX_OUT 64u

typedef struct {
    ig_can_frame f;
    double release_s;
    bool inbound; /* true: a monitor frame held back before decoding */
} ig_plant_wire_delayed;

typedef struct {
    bool fd;
    uint8_t n_joints;
    ig_native_tx tx;
    ig_native_tx spoof_tx;
    ig_native_rx rx;
    uint8_t cycle_tag;
    uint8_t cfg_tag;
    bool counter_jump_done[IG_SCN_MAX_FAULTS];
    ig_plant_wire_delayed delayed[IG_PLANT_WIRE_DELAY_SLOTS];
    size_t n_delayed;
    bool hold_valid[2][4];       /* reorder: [0 outbound, 1 inbound][msg] */
    ig_can_frame hold[2][4];
    /* latest from the monitor */
    double dq_clamped[IG_MAX_JOINTS];
    uint8_t clamped_group_tag[IG_NATIVE_VEL_GROUPS];
    bool clamped_group_new[IG_NATIVE_VEL_GROUPS];
    bool clamped_fd_new;
    bool have_status;
    ig_native_status status;
    double status_time_s;
    ig_native_diag_point diag_point[IG_NATIVE_MAX_POINTS];
    ig_native_diag_forces diag_forces;
    bool have_diag;
    bool have_ack;
    ig_native_config_ack ack;
    /* counters */
    uint32_t frames_out, frames_in, frames_dropped, frames_delayed, frames_duplicated;
    uint32_t decode_errors;
} ig_plant_wire;

ig_status ig_plant_wire_init(ig_plant_wire *w, ig_scn_profile profile, bool fd, uint8_t n_joints);

/* Frames to send at time t_s for this cycle's tx (faults applied), plus
 * delayed outbound frames now due. Returns how many were written to out. */
size_t ig_plant_wire_encode(ig_plant_wire *w, const ig_plant *p, const ig_plant_tx *tx, double t_s,
                            ig_can_frame *out, size_t cap);

/* One frame from the bus at time t_s (inbound faults applied, then decoded). */
void ig_plant_wire_receive(ig_plant_wire *w, const ig_plant *p, const ig_can_frame *f, double t_s);

/* Releases inbound frames delayed until t_s (call once per cycle before
 * ig_plant_wire_take_rx). */
void ig_plant_wire_poll(ig_plant_wire *w, const ig_plant *p, double t_s);

/* What the drives get this cycle: a clamped command when a complete one
 * arrived since the last call (all groups of one cycle tag, or the FD
 * frame); the stop output from the latest STATUS. Ends the E2E cycle. */
void ig_plant_wire_take_rx(ig_plant_wire *w, ig_plant_rx *rx);

#endif

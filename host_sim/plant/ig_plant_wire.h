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
 *
 * CiA 402 profile (firmware/protocol/ig_cia402.h; how the monitor consumes
 * it: firmware/app/ig_app.h, IG_APP_PROFILE_CIA402): per cycle the plant,
 * acting as the CANopen SYNC master, sends the SYNC (first, unless the
 * harness sends it itself: send_sync false), then each drive's TPDO2
 * (0x6064 position actual value, 0x606C velocity actual value, INTEGER32,
 * scaled with the joint's counts_per_rad / vel_units_per_rad_s, to nearest),
 * then the motion controller's requests in the native VEL_REQUEST frames
 * (ig_app keeps requests, config requests and resets native in CiA 402
 * mode). From the monitor it takes the target-velocity RPDOs (0x60FF) of
 * every joint as the clamped command and the native STATUS as before.
 * Differences from native under faults:
 *   nan / an unencodable value: both fields INT32_MAX, which the decoder
 *     refuses (velocity beyond vel_abs_max_rad_s): what a broken encoder
 *     can put on a bus without E2E;
 *   drop/delay/duplicate/reorder with `joint J` act on that drive's TPDO
 *     (msg state) or RPDO (msg clamped) only; without, on every drive's;
 *   crc acts on the native frames only (PDOs carry no CRC);
 *   the SYNC is not subject to frame faults. */
#ifndef IG_PLANT_WIRE_H
#define IG_PLANT_WIRE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "firmware/protocol/ig_cia402.h"
#include "firmware/protocol/ig_native.h"
#include "hal/ig_can_frame.h"
#include "host_sim/plant/ig_plant.h"

#define IG_PLANT_WIRE_DELAY_SLOTS 256u
#define IG_PLANT_WIRE_MAX_OUT 64u
/* The CiA 402 scaling ig_app_config_default gives every joint
 * (firmware/app/ig_app.c: ig_cia402_config_default(..., 1, 10000, 10000));
 * tests/integration/test_plant_cia402.c checks the two agree. */
#define IG_PLANT_WIRE_CIA402_FIRST_NODE 1u
#define IG_PLANT_WIRE_CIA402_COUNTS_PER_RAD 10000.0
#define IG_PLANT_WIRE_CIA402_VEL_UNITS_PER_RAD_S 10000.0

typedef struct {
    ig_can_frame f;
    double release_s;
    bool inbound; /* true: a monitor frame held back before decoding */
} ig_plant_wire_delayed;

typedef struct {
    bool fd;
    uint8_t n_joints;
    ig_scn_profile profile;  /* NATIVE or CIA402 (UNSET is taken as NATIVE) */
    ig_cia402_config cia402; /* CIA402: ids and scaling, as the monitor's */
    bool send_sync;          /* CIA402: the wire layer sends the SYNC (default true) */
    uint8_t sync_counter;    /* CIA402: 0 = length-0 SYNC (the default) */
    bool rpdo_new[IG_MAX_JOINTS];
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

/* IG_E_ARG for NULL or n_joints outside 1..IG_MAX_JOINTS. CIA402: the
 * ids and scaling of ig_app_config_default (predefined connection set,
 * nodes 1..n, SYNC 0x080, the IG_PLANT_WIRE_CIA402_* scaling). */
ig_status ig_plant_wire_init(ig_plant_wire *w, ig_scn_profile profile, bool fd, uint8_t n_joints);

/* CIA402: use exactly the monitor's configuration (ids, scaling, SYNC id;
 * e.g. ig_app_config.cia402). IG_E_ARG (NULL, not the CIA402 profile),
 * IG_E_CONFIG (ig_cia402_config_check refuses it or its joint count is not
 * the wire's). */
ig_status ig_plant_wire_set_cia402(ig_plant_wire *w, const ig_cia402_config *cfg);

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
 * frame; CIA402: the RPDO of every joint); the stop output from the latest
 * STATUS. Ends the E2E cycle. */
void ig_plant_wire_take_rx(ig_plant_wire *w, ig_plant_rx *rx);

#endif

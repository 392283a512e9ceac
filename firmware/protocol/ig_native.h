/* ig_native: impactguard's native CAN profile. Typed messages <-> frames.
 * Freestanding; knows frames and fields, nothing of physics or of the
 * monitor's types (firmware/app maps between them).
 *
 * Every frame is protected end to end (ig_e2e.h, profile-11 style, data
 * ID mode BOTH): byte 0 CRC, byte 1 bits 0..3 alive counter, byte 1 bits
 * 4..7 a per-message field (cycle tag, result ...) or 0, payload from
 * byte 2, all multi-byte fields little-endian (Intel, DBC @1).
 * E2E data ID of a frame = IG_NATIVE_DATA_ID_BASE + its CAN ID.
 * 11-bit identifiers only (a 29-bit, remote or error frame with the same
 * number is "not mine"). Layouts, units, ranges, rates: docs/protocol.md
 * and firmware/impactguard.dbc (both checked against this code by
 * tests/integration/test_dbc_canmatrix.sh).
 *
 * Frames (ID: name, length, sender -> receiver):
 *   0x100        STATUS            8  monitor -> controller
 *   0x108+g      VEL_CLAMPED g     8  monitor -> drives    (g = 0..2, joints 3g..3g+2)
 *   0x10F        VEL_CLAMPED_FD   20  monitor -> drives    (all joints)
 *   0x110+j      JOINT_STATE j     8  drives/controller -> monitor (j = 0..6)
 *   0x11F        JOINT_STATES_FD  48  drives/controller -> monitor
 *   0x120+g      VEL_REQUEST g     8  controller -> monitor
 *   0x12F        VEL_REQUEST_FD   20  controller -> monitor
 *   0x140+p      DIAG_POINT p      8  monitor -> any       (p = 0..3)
 *   0x148        DIAG_FORCES       8  monitor -> any
 *   0x14F        DIAG_FD          48  monitor -> any
 *   0x150        CONFIG_REQUEST    8  controller -> monitor (mass + COM)
 *   0x151        CONFIG_ACK        8  monitor -> controller
 *   0x158        CONFIG_REQUEST_FD 24 controller -> monitor (mass + COM + inertia)
 *   0x159        CONFIG_ACK_FD    24  monitor -> controller
 *   0x160        FAULT_RESET       8  controller -> monitor
 *   0x170        HEARTBEAT node 0  8  monitor
 *   0x171        HEARTBEAT node 1  8  controller
 * 8-byte frames may travel as classic frames or as FD frames of length 8
 * (with or without BRS): decoders accept both, encoders write classic
 * frames (set IG_CAN_FLAG_FD|IG_CAN_FLAG_BRS afterwards on an FD bus; the
 * flags are not covered by the CRC). The 20/24/48-byte frames are FD only.
 *
 * Scalings (raw integer x factor = physical; valid raw range in brackets):
 *   joint position   int24, 1e-4 rad (m if prismatic)  [-1000000, 1000000] = +-100 rad
 *   joint velocity   int24, 1e-4 rad/s                 [-500000, 500000]   = +-50 rad/s
 *   commanded vel.   int16, 1e-3 rad/s                 [-30000, 30000]     = +-30 rad/s
 *   alpha            uint16, 1e-4                      [0, 10000]          = 0..1
 *   reflected mass   uint16, 0.01 kg                   saturating at 655.35 kg
 *   point speeds     uint16, 1e-4 m/s                  saturating at 6.5535 m/s
 *   force (classic)  uint12, 2 N                       saturating at 8190 N
 *   force (FD)       uint16, 0.1 N                     saturating at 6553.5 N
 *   payload (classic) mass uint12 0.01 kg [0, 4095]; COM int12 1 mm [-2047, 2047]
 *   payload (FD)     mass uint16 1 g [0, 65535]; COM int16 0.1 mm [-32767, 32767];
 *                    Ixx,Iyy,Izz uint16 1e-4 kg m^2; Ixy,Ixz,Iyz int16 1e-4 kg m^2 [-32767, 32767]
 * Encoders round in the safe direction: measured joint velocity away from
 * zero, clamped velocity toward zero, alpha and allowed speeds down,
 * masses, speeds and forces up (a value within 2 float ulps of a step is
 * taken as on the step, so decode/encode round trips are exact); other
 * fields to nearest. Diagnostic fields saturate (a saturated value means
 * "at least"); every other field out of range makes the encoder refuse.
 *
 * Decoders: check flags, length, E2E (CRC, counter), reserved bits (must
 * be 0), then every field's range, and write *out only when all passed:
 *   IG_OK           whole message written (E2E OK or OKSOMELOST; for the
 *                   event frames FAULT_RESET and CONFIG_REQUEST(_FD) also
 *                   INITIAL, their first frame: rx->last_e2e tells)
 *   IG_NATIVE_NOT_MINE (= IG_E_UNSUPPORTED)  not a native frame: ignore, don't count
 *   IG_E_FORMAT     wrong length, wrong frame type (FD layout without FD flag),
 *                   reserved bits set, wrong key or protocol version
 *   IG_E_CRC        E2E CRC mismatch or counter 0xF
 *   IG_E_SEQUENCE   E2E REPEATED, WRONGSEQUENCE or INITIAL of a cyclic frame
 *                   (its first frame after init only synchronises;
 *                   rx->last_e2e tells which)
 *   IG_E_RANGE      a field outside its valid range
 *   IG_E_ARG        NULL pointer
 * The E2E receiver state advances for every CRC-valid frame, even when a
 * field is then out of range (the sender's counter did advance). */
#ifndef IG_NATIVE_H
#define IG_NATIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "firmware/protocol/ig_e2e.h"
#include "hal/ig_can_frame.h"
#include "models/core/ig_status.h"

#define IG_NATIVE_PROTOCOL_VERSION 1u
#define IG_NATIVE_NOT_MINE IG_E_UNSUPPORTED

#define IG_NATIVE_MAX_JOINTS 7u
#define IG_NATIVE_MAX_POINTS 4u
#define IG_NATIVE_REGIONS 4u          /* frontal, nasal, larynx, chest (ig_region order) */
#define IG_NATIVE_JOINTS_PER_GROUP 3u
#define IG_NATIVE_VEL_GROUPS 3u       /* ceil(7 / 3) */
#define IG_NATIVE_NONE_IDX 0xFu       /* "none" in 4-bit point/region fields */

#define IG_NATIVE_DATA_ID_BASE 0x4000u /* data ID = base + CAN ID */

#define IG_NATIVE_ID_STATUS 0x100u
#define IG_NATIVE_STARTUP_REASON_MAX 5u /* STATUS StartupReason (bits 57..59) */
#define IG_NATIVE_ID_VEL_CLAMPED_BASE 0x108u
#define IG_NATIVE_ID_VEL_CLAMPED_FD 0x10Fu
#define IG_NATIVE_ID_JOINT_STATE_BASE 0x110u
#define IG_NATIVE_ID_JOINT_STATES_FD 0x11Fu
#define IG_NATIVE_ID_VEL_REQUEST_BASE 0x120u
#define IG_NATIVE_ID_VEL_REQUEST_FD 0x12Fu
#define IG_NATIVE_ID_DIAG_POINT_BASE 0x140u
#define IG_NATIVE_ID_DIAG_FORCES 0x148u
#define IG_NATIVE_ID_DIAG_FD 0x14Fu
#define IG_NATIVE_ID_CONFIG_REQUEST 0x150u
#define IG_NATIVE_ID_CONFIG_ACK 0x151u
#define IG_NATIVE_ID_CONFIG_REQUEST_FD 0x158u
#define IG_NATIVE_ID_CONFIG_ACK_FD 0x159u
#define IG_NATIVE_ID_FAULT_RESET 0x160u
#define IG_NATIVE_ID_HEARTBEAT_BASE 0x170u /* + node (0 monitor, 1 controller) */

#define IG_NATIVE_LEN_CLASSIC 8u
#define IG_NATIVE_LEN_VEL_FD 20u
#define IG_NATIVE_LEN_JOINT_STATES_FD 48u
#define IG_NATIVE_LEN_DIAG_FD 48u
#define IG_NATIVE_LEN_CONFIG_FD 24u

#define IG_NATIVE_FAULT_RESET_KEY 0xC1EAu  /* bytes 2..3 of FAULT_RESET: guards against stray frames */

/* Field limits (physical; the raw ranges are above). */
#define IG_NATIVE_POS_MAX 100.0f          /* |q| rad or m */
#define IG_NATIVE_JVEL_MAX 50.0f          /* |dq| measured, rad/s */
#define IG_NATIVE_CMD_VEL_MAX 30.0f       /* |dq| requested / clamped, rad/s */
#define IG_NATIVE_CFG_MASS_MAX_CLASSIC 40.95f
#define IG_NATIVE_CFG_COM_MAX_CLASSIC 2.047f
#define IG_NATIVE_CFG_MASS_MAX_FD 65.535f
#define IG_NATIVE_CFG_COM_MAX_FD 3.2767f
#define IG_NATIVE_CFG_INERTIA_MAX_FD 3.2767f  /* |products|; diagonal 0..6.5535 */
#define IG_NATIVE_CFG_INERTIA_DIAG_MAX_FD 6.5535f

/* ---- message kinds -------------------------------------------------------- */
typedef enum {
    IG_NATIVE_MSG_NONE = 0,
    IG_NATIVE_MSG_STATUS,
    IG_NATIVE_MSG_VEL_CLAMPED,      /* classic group; index = group */
    IG_NATIVE_MSG_VEL_CLAMPED_FD,
    IG_NATIVE_MSG_JOINT_STATE,      /* classic; index = joint */
    IG_NATIVE_MSG_JOINT_STATES_FD,
    IG_NATIVE_MSG_VEL_REQUEST,      /* classic group; index = group */
    IG_NATIVE_MSG_VEL_REQUEST_FD,
    IG_NATIVE_MSG_DIAG_POINT,       /* index = point */
    IG_NATIVE_MSG_DIAG_FORCES,
    IG_NATIVE_MSG_DIAG_FD,
    IG_NATIVE_MSG_CONFIG_REQUEST,
    IG_NATIVE_MSG_CONFIG_ACK,
    IG_NATIVE_MSG_CONFIG_REQUEST_FD,
    IG_NATIVE_MSG_CONFIG_ACK_FD,
    IG_NATIVE_MSG_FAULT_RESET,
    IG_NATIVE_MSG_HEARTBEAT,        /* index = node */
    IG_NATIVE_MSG_KIND_COUNT
} ig_native_msg_kind;

/* ---- typed messages -------------------------------------------------------- */

/* JOINT_STATE (one joint, classic). cycle_tag (0..15, byte 1 bits 4..7):
 * the sender's sample counter mod 16, the same in every joint's frame of one
 * sample instant, so the receiver can tell frames of one sample apart. */
typedef struct {
    uint8_t joint;     /* 0..6 (selects the CAN ID) */
    uint8_t cycle_tag; /* 0..15 */
    float q_rad;       /* position, rad (m for prismatic), |q| <= 100 */
    float dq_rad_s;    /* velocity, rad/s (m/s), |dq| <= 50 */
} ig_native_joint_state;

/* JOINT_STATES_FD (all joints of one sample). Slots >= n_joints are 0. */
typedef struct {
    uint8_t cycle_tag;  /* 0..15 */
    uint8_t n_joints;   /* 1..7 */
    float q_rad[IG_NATIVE_MAX_JOINTS];
    float dq_rad_s[IG_NATIVE_MAX_JOINTS];
} ig_native_joint_states;

/* VEL_REQUEST / VEL_CLAMPED, classic: three joints 3*group .. 3*group+2.
 * Slots past joint 6 (group 2, slots 1 and 2) must be 0. */
typedef struct {
    uint8_t group;      /* 0..2 (selects the CAN ID) */
    uint8_t cycle_tag;  /* 0..15, the same in every group of one command */
    float dq_rad_s[IG_NATIVE_JOINTS_PER_GROUP]; /* |dq| <= 30 */
} ig_native_vel_group;

/* VEL_REQUEST_FD / VEL_CLAMPED_FD: all joints. Slots >= n_joints are 0. */
typedef struct {
    uint8_t cycle_tag;
    uint8_t n_joints;   /* 1..7 */
    float dq_rad_s[IG_NATIVE_MAX_JOINTS];
} ig_native_vel_all;

/* STATUS. Byte 2: state bits 0..3, stop_output bit 4, stop_category bits
 * 5..6, standstill bit 7; bytes 3..4 alpha; byte 5: limiting point bits
 * 0..3, limiting region bits 4..7 (0xF = none); byte 6 fault code; byte 7:
 * inputs_valid bit 0, bits 1..3 startup_reason, payload_status bits 4..7. */
typedef struct {
    uint8_t state;          /* 0..15 (the monitor's state id) */
    bool stop_output;       /* stop output asserted */
    uint8_t stop_category;  /* 0 none, 1 cat 0, 2 cat 1 (3 invalid) */
    bool standstill;
    float alpha;            /* 0..1 */
    int8_t limiting_point;  /* 0..3, -1 none */
    int8_t limiting_region; /* 0..3 (ig_region), -1 none */
    uint8_t fault_code;     /* the monitor's fault code, 0 none */
    bool inputs_valid;
    uint8_t payload_status; /* 0..3, an ig_native_config_result (= the monitor's payload status) */
    uint8_t startup_reason; /* 0..5: why START_UP waits (the monitor's ig_monitor_startup_reason), 0 outside it */
} ig_native_status;

/* DIAG_POINT (classic). byte 1 bits 4..7: the point's limiting region. */
typedef struct {
    uint8_t point;               /* 0..3 (selects the CAN ID) */
    int8_t limiting_region;      /* 0..3, -1 none */
    float reflected_mass_kg;     /* >= 0, encoded rounded up, saturating */
    float speed_m_s;             /* worst-case impact speed, >= 0, rounded up */
    float allowed_speed_m_s;     /* >= 0, rounded down, saturating at 6.5535 */
} ig_native_diag_point;

/* DIAG_FORCES (classic): predicted force per region (worst over points). */
typedef struct {
    float force_N[IG_NATIVE_REGIONS]; /* >= 0, encoded rounded up to 2 N, saturating */
} ig_native_diag_forces;

/* DIAG_FD: everything of DIAG_POINT x4 and DIAG_FORCES in one frame
 * (forces at 0.1 N). Points >= n_points are 0 (region none). */
typedef struct {
    uint8_t n_points; /* 0..4 */
    int8_t limiting_region[IG_NATIVE_MAX_POINTS];
    float reflected_mass_kg[IG_NATIVE_MAX_POINTS];
    float speed_m_s[IG_NATIVE_MAX_POINTS];
    float allowed_speed_m_s[IG_NATIVE_MAX_POINTS];
    float force_N[IG_NATIVE_REGIONS];
} ig_native_diag_all;

/* Payload/tool in the flange frame. */
typedef struct {
    float mass_kg;          /* >= 0; encoded rounded up */
    float com_m[3];
    bool has_inertia;       /* FD only; classic frames carry a point mass */
    float inertia_kgm2[6];  /* Ixx Iyy Izz Ixy Ixz Iyz about the COM (0 if !has_inertia) */
} ig_native_payload;

/* Same numbering as the monitor's ig_monitor_payload_status. */
typedef enum {
    IG_NATIVE_CFG_NONE = 0,           /* no request seen yet */
    IG_NATIVE_CFG_APPLIED = 1,        /* the request was applied */
    IG_NATIVE_CFG_REFUSED_MOVING = 2, /* refused: not at standstill / not running */
    IG_NATIVE_CFG_REFUSED_RANGE = 3,  /* refused: outside the plausible bounds */
    IG_NATIVE_CFG_RESULT_COUNT = 4
} ig_native_config_result;

/* CONFIG_REQUEST(_FD). tag (FD only; 0 in classic frames) is echoed by the ack. */
typedef struct {
    uint8_t tag;
    ig_native_payload payload;
} ig_native_config_request;

/* CONFIG_ACK(_FD): what is applied now (after a refusal: the payload still
 * in force) and the result of the last request. Classic: result in byte 1
 * bits 4..7, no tag. */
typedef struct {
    uint8_t tag;                    /* FD: tag of the request answered */
    ig_native_config_result result;
    ig_native_payload applied;
} ig_native_config_ack;

/* FAULT_RESET: bytes 2..3 must be IG_NATIVE_FAULT_RESET_KEY. */
typedef struct {
    uint16_t fault_code; /* the fault the operator acknowledges (0 = whatever is latched) */
} ig_native_fault_reset;

/* HEARTBEAT: byte 2 node state, bytes 3..6 uptime, byte 7 protocol version. */
typedef struct {
    uint8_t node;       /* 0 monitor, 1 controller (selects the CAN ID) */
    uint8_t node_state; /* sender-defined (the monitor sends its state id) */
    uint32_t uptime_ms;
} ig_native_heartbeat;

/* One decoded frame of any kind (ig_native_decode); only the member named
 * by kind is valid. */
typedef struct {
    ig_native_msg_kind kind;
    uint8_t index; /* joint, group, point or node; 0 otherwise */
    ig_native_status status;
    ig_native_vel_group vel_group;       /* VEL_CLAMPED, VEL_REQUEST */
    ig_native_vel_all vel_all;           /* VEL_CLAMPED_FD, VEL_REQUEST_FD */
    ig_native_joint_state joint_state;
    ig_native_joint_states joint_states;
    ig_native_diag_point diag_point;
    ig_native_diag_forces diag_forces;
    ig_native_diag_all diag_all;
    ig_native_config_request config_request;  /* CONFIG_REQUEST(_FD) */
    ig_native_config_ack config_ack;          /* CONFIG_ACK(_FD) */
    ig_native_fault_reset fault_reset;
    ig_native_heartbeat heartbeat;
} ig_native_msg;

/* ---- sender and receiver contexts ---------------------------------------- */

#define IG_NATIVE_SLOT_COUNT 32u /* one per native CAN ID */

/* Sender: one alive counter per CAN ID; each successful encode uses the
 * slot's counter and then advances it (0..14, wraps). */
typedef struct {
    uint8_t counter[IG_NATIVE_SLOT_COUNT];
} ig_native_tx;

/* Receiver: one E2E state per CAN ID. */
typedef struct {
    ig_e2e_rx_state e2e[IG_NATIVE_SLOT_COUNT];
    bool seen_this_cycle[IG_NATIVE_SLOT_COUNT];
    uint8_t max_delta_counter;
    ig_e2e_status last_e2e;  /* classification of the last frame decoded */
} ig_native_rx;

void ig_native_tx_init(ig_native_tx *tx);
/* max_delta_counter 1..14 (IG_E_ARG otherwise; rx untouched). */
ig_status ig_native_rx_init(ig_native_rx *rx, uint8_t max_delta_counter);
/* Call once per cycle after decoding: every ID that delivered no frame this
 * cycle gets ig_e2e_rx_no_new_data (P01's growing counter window). */
void ig_native_rx_cycle_end(ig_native_rx *rx);

/* The slot (0..IG_NATIVE_SLOT_COUNT-1) of a native 11-bit CAN ID, or -1. */
int ig_native_slot_of_id(uint32_t can_id);
/* The E2E configuration of a native CAN ID (data ID base + id, BOTH,
 * max_delta_counter as given). IG_E_ARG for an unknown id. */
ig_status ig_native_e2e_config(uint32_t can_id, uint8_t max_delta_counter, ig_e2e_config *cfg);

/* Kind of a frame by ID and flags only (no payload check); index gets the
 * joint/group/point/node (may be NULL). NONE for anything not native. */
ig_native_msg_kind ig_native_identify(const ig_can_frame *f, uint8_t *index);
/* CAN ID of a kind and index; 0 for an invalid pair. */
uint32_t ig_native_id_of(ig_native_msg_kind kind, uint8_t index);
/* Name of a kind for logs (never NULL). */
const char *ig_native_kind_name(ig_native_msg_kind kind);

/* ---- encoders: IG_OK and a complete, protected frame in *f, or an error
 * (IG_E_ARG NULL/bad index, IG_E_NONFINITE, IG_E_RANGE) and *f and the
 * counter untouched. ------------------------------------------------------ */
ig_status ig_native_encode_status(ig_native_tx *tx, const ig_native_status *m, ig_can_frame *f);
ig_status ig_native_encode_vel_clamped(ig_native_tx *tx, const ig_native_vel_group *m, ig_can_frame *f);
ig_status ig_native_encode_vel_clamped_fd(ig_native_tx *tx, const ig_native_vel_all *m, ig_can_frame *f);
ig_status ig_native_encode_joint_state(ig_native_tx *tx, const ig_native_joint_state *m, ig_can_frame *f);
ig_status ig_native_encode_joint_states_fd(ig_native_tx *tx, const ig_native_joint_states *m, ig_can_frame *f);
ig_status ig_native_encode_vel_request(ig_native_tx *tx, const ig_native_vel_group *m, ig_can_frame *f);
ig_status ig_native_encode_vel_request_fd(ig_native_tx *tx, const ig_native_vel_all *m, ig_can_frame *f);
ig_status ig_native_encode_diag_point(ig_native_tx *tx, const ig_native_diag_point *m, ig_can_frame *f);
ig_status ig_native_encode_diag_forces(ig_native_tx *tx, const ig_native_diag_forces *m, ig_can_frame *f);
ig_status ig_native_encode_diag_fd(ig_native_tx *tx, const ig_native_diag_all *m, ig_can_frame *f);
/* Classic config frames refuse has_inertia (IG_E_UNSUPPORTED): use FD. */
ig_status ig_native_encode_config_request(ig_native_tx *tx, const ig_native_config_request *m, bool fd,
                                          ig_can_frame *f);
ig_status ig_native_encode_config_ack(ig_native_tx *tx, const ig_native_config_ack *m, bool fd, ig_can_frame *f);
ig_status ig_native_encode_fault_reset(ig_native_tx *tx, const ig_native_fault_reset *m, ig_can_frame *f);
ig_status ig_native_encode_heartbeat(ig_native_tx *tx, const ig_native_heartbeat *m, ig_can_frame *f);

/* ---- decoders (see the top for the result codes). A frame of another
 * native kind, or not native at all, returns IG_NATIVE_NOT_MINE. ---------- */
ig_status ig_native_decode_status(ig_native_rx *rx, const ig_can_frame *f, ig_native_status *out);
ig_status ig_native_decode_vel_clamped(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_group *out);
ig_status ig_native_decode_vel_clamped_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_all *out);
ig_status ig_native_decode_joint_state(ig_native_rx *rx, const ig_can_frame *f, ig_native_joint_state *out);
ig_status ig_native_decode_joint_states_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_joint_states *out);
ig_status ig_native_decode_vel_request(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_group *out);
ig_status ig_native_decode_vel_request_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_vel_all *out);
ig_status ig_native_decode_diag_point(ig_native_rx *rx, const ig_can_frame *f, ig_native_diag_point *out);
ig_status ig_native_decode_diag_forces(ig_native_rx *rx, const ig_can_frame *f, ig_native_diag_forces *out);
ig_status ig_native_decode_diag_fd(ig_native_rx *rx, const ig_can_frame *f, ig_native_diag_all *out);
/* Classic or FD by the frame's ID. */
ig_status ig_native_decode_config_request(ig_native_rx *rx, const ig_can_frame *f, ig_native_config_request *out);
ig_status ig_native_decode_config_ack(ig_native_rx *rx, const ig_can_frame *f, ig_native_config_ack *out);
ig_status ig_native_decode_fault_reset(ig_native_rx *rx, const ig_can_frame *f, ig_native_fault_reset *out);
ig_status ig_native_decode_heartbeat(ig_native_rx *rx, const ig_can_frame *f, ig_native_heartbeat *out);

/* Any native frame: identifies it and runs the matching decoder; on IG_OK
 * out->kind/index and that member are written (nothing else is). */
ig_status ig_native_decode(ig_native_rx *rx, const ig_can_frame *f, ig_native_msg *out);

#endif

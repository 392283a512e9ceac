/* ig_cia402: CANopen CiA 402 drive profile, the subset the monitor needs.
 * Freestanding.
 *
 * Per cycle (synchronous PDOs, transmission type 1, CiA 301):
 *   master -> SYNC (COB-ID 0x080, length 0, or 1 with a SYNC counter 1..240)
 *   drive  -> TPDO: position actual value 0x6064 (INTEGER32) in bytes 0..3,
 *                   velocity actual value 0x606C (INTEGER32) in bytes 4..7,
 *                   little-endian (CANopen byte order), length 8
 *   monitor -> RPDO: target velocity 0x60FF (INTEGER32) in bytes 0..3, length 4
 * Default COB-IDs from the predefined connection set (CANopenNode 301/CO_driver.h):
 * TPDO2 = 0x280 + node (the TPDO that carries {0x6064, 0x606C} in
 * ros2_canopen's robot_control bus.yml), RPDO2 = 0x300 + node, SYNC 0x080.
 * All configurable. Standard drives send no E2E protection: freshness comes
 * from the SYNC cadence (the consumer's per-joint timeout) and plausibility
 * from the velocity-against-position cross-check (ig_cia402_xcheck_*).
 *
 * Units are drive-specific; each joint has a scaling:
 *   q_rad    = position_counts / counts_per_rad
 *   dq_rad_s = velocity_units / vel_units_per_rad_s
 * and target velocity units = dq_rad_s * vel_units_per_rad_s, rounded toward
 * zero (never a larger command than asked). */
#ifndef IG_CIA402_H
#define IG_CIA402_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/ig_can_frame.h"
#include "models/core/ig_status.h"

#define IG_CIA402_MAX_JOINTS 7u
#define IG_CIA402_SYNC_ID_DEFAULT 0x080u
#define IG_CIA402_TPDO2_BASE 0x280u
#define IG_CIA402_RPDO2_BASE 0x300u
#define IG_CIA402_OBJ_POSITION_ACTUAL 0x6064u
#define IG_CIA402_OBJ_VELOCITY_ACTUAL 0x606Cu
#define IG_CIA402_OBJ_TARGET_VELOCITY 0x60FFu
#define IG_CIA402_TPDO_LEN 8u
#define IG_CIA402_RPDO_LEN 4u
#define IG_CIA402_SYNC_COUNTER_MAX 240u /* CiA 301 synchronous counter overflow value range 2..240 */
/* Predefined connection set (CANopenNode 301/CO_driver.h): TPDO1 0x180 +
 * node (mapped to the statusword 0x6041 {, 0x6061}), RPDO1 0x200 + node
 * (controlword 0x6040 {, 0x6060}; ros2_canopen robot_control bus.yml),
 * heartbeat 0x700 + node, NMT 0x000. */
#define IG_CIA402_TPDO1_BASE 0x180u
#define IG_CIA402_RPDO1_BASE 0x200u
#define IG_CIA402_HEARTBEAT_BASE 0x700u
#define IG_CIA402_NMT_ID 0x000u
#define IG_CIA402_OBJ_STATUSWORD 0x6041u
#define IG_CIA402_OBJ_CONTROLWORD 0x6040u
/* Statusword bit 3 "fault": set in FAULT (mask 0x4F = 0x08) and FAULT
 * REACTION ACTIVE (0x4F = 0x0F) of the CiA 402 power state machine
 * (python-canopen canopen/profiles/p402.py POWER_STATES). */
#define IG_CIA402_STATUSWORD_FAULT 0x0008u
/* NMT states in the heartbeat's one data byte (CiA 301; python-canopen
 * canopen/nmt.py NMT_STATES): 0x00 boot-up, 0x04 stopped, 0x05
 * operational, 0x7F pre-operational. */
#define IG_CIA402_NMT_BOOTUP 0x00u
#define IG_CIA402_NMT_STOPPED 0x04u
#define IG_CIA402_NMT_OPERATIONAL 0x05u
#define IG_CIA402_NMT_PREOPERATIONAL 0x7Fu

typedef struct {
    uint8_t node_id;              /* 1..127 */
    uint16_t tpdo_id;             /* 11-bit COB-ID of the TPDO carrying 0x6064 + 0x606C */
    uint16_t rpdo_id;             /* 11-bit COB-ID of the RPDO carrying 0x60FF */
    double counts_per_rad;        /* position scaling, non-zero, finite (sign = direction) */
    double vel_units_per_rad_s;   /* velocity scaling, non-zero, finite */
    float vel_abs_max_rad_s;      /* plausibility: |dq| above this -> IG_E_RANGE (> 0) */
    uint16_t status_tpdo_id;      /* TPDO carrying the statusword 0x6041 in bytes 0..1 (default TPDO1); 0 = none */
    uint16_t control_rpdo_id;     /* RPDO carrying the controlword 0x6040 (default RPDO1; the gateway forwards it); 0 = none */
} ig_cia402_joint_config;

typedef struct {
    uint8_t n_joints;  /* 1..7 */
    uint16_t sync_id;  /* 11-bit */
    ig_cia402_joint_config joint[IG_CIA402_MAX_JOINTS];
    /* Drive supervision (ig_drive_supervision.h): CiA 301 consumer
     * heartbeat time per drive, 0 = heartbeats not supervised; the drives'
     * producer heartbeat time (informative: the bus load counts it). */
    uint16_t heartbeat_consumer_ms;
    uint16_t heartbeat_producer_ms;
} ig_cia402_config;

/* One decoded TPDO. */
typedef struct {
    uint8_t joint;            /* index into cfg->joint */
    int32_t position_counts;  /* raw 0x6064 */
    int32_t velocity_units;   /* raw 0x606C */
    float q_rad;
    float dq_rad_s;
    uint64_t rx_time_us;      /* copied from the frame */
} ig_cia402_joint_sample;

/* Defaults: n joints with node ids first_node .. first_node+n-1, TPDO2/RPDO2
 * of the predefined connection set, SYNC 0x080, counts_per_rad and
 * vel_units_per_rad_s as given for every joint, vel_abs_max 50 rad/s,
 * no status or control PDO, heartbeats not supervised (consumer and
 * producer time 0): the single-bus profile as before drive supervision.
 * IG_E_ARG for NULL, n outside 1..7, nodes beyond 127. */
ig_status ig_cia402_config_default(ig_cia402_config *cfg, uint8_t n_joints, uint8_t first_node,
                                   double counts_per_rad, double vel_units_per_rad_s);

/* Drive supervision defaults (the gateway's): statusword on TPDO1
 * (0x180 + node) and controlword on RPDO1 (0x200 + node) of the
 * predefined connection set; the drives produce a heartbeat every 10 ms
 * and the monitor's consumer time is 25 ms: one lost heartbeat (a 20 ms
 * gap) is tolerated, two (30 ms) are a loss. */
#define IG_CIA402_HEARTBEAT_PRODUCER_MS_DEFAULT 10u
#define IG_CIA402_HEARTBEAT_CONSUMER_MS_DEFAULT 25u
void ig_cia402_config_supervise(ig_cia402_config *cfg);

/* Checks a configuration: counts, node ids 1..127 and distinct, every
 * COB-ID 11-bit, not 0x000 (NMT), all TPDO/RPDO/SYNC ids (status and
 * control PDOs included, where set) and the heartbeat ids 0x700 + node
 * distinct, scalings finite and non-zero, vel_abs_max > 0 and finite,
 * heartbeat_consumer_ms 0 or above heartbeat_producer_ms (CiA 301: the
 * consumer time must exceed the producer's). IG_E_ARG (NULL) or IG_E_CONFIG. */
ig_status ig_cia402_config_check(const ig_cia402_config *cfg);

/* SYNC frame: counter 0 gives the length-0 SYNC; 1..240 gives length 1 with
 * the counter. IG_E_ARG for NULL or counter > 240. */
ig_status ig_cia402_encode_sync(const ig_cia402_config *cfg, uint8_t counter, ig_can_frame *f);

/* Decodes a frame against cfg (assumed checked):
 *   IG_OK              a configured joint's TPDO: *out written
 *   IG_E_UNSUPPORTED   not one of the configured TPDO ids (or EFF/RTR/ERR/FD): ignore
 *   IG_E_FORMAT        a TPDO id with length != 8
 *   IG_E_RANGE         |dq| > vel_abs_max_rad_s, or q beyond +-1e6 rad (scaling error)
 *   IG_E_ARG           NULL */
ig_status ig_cia402_decode_tpdo(const ig_cia402_config *cfg, const ig_can_frame *f, ig_cia402_joint_sample *out);

/* True if f is the configured SYNC (length 0 or 1, classic, 11-bit). */
bool ig_cia402_is_sync(const ig_cia402_config *cfg, const ig_can_frame *f);

/* RPDO with the target velocity for one joint, rounded toward zero.
 * IG_E_ARG (NULL, joint >= n_joints), IG_E_NONFINITE, IG_E_RANGE (|dq| above
 * vel_abs_max_rad_s or beyond INTEGER32). */
ig_status ig_cia402_encode_target_velocity(const ig_cia402_config *cfg, uint8_t joint, float dq_rad_s,
                                           ig_can_frame *f);

/* Decodes a target-velocity RPDO (for the simulated drives and tests):
 * IG_OK with joint and dq written, IG_E_UNSUPPORTED (not an RPDO id),
 * IG_E_FORMAT (length != 4). */
ig_status ig_cia402_decode_target_velocity(const ig_cia402_config *cfg, const ig_can_frame *f, uint8_t *joint,
                                           float *dq_rad_s);

/* TPDO for one joint from raw values (for the simulated drives and tests).
 * IG_E_ARG for NULL or a bad joint. */
ig_status ig_cia402_encode_tpdo(const ig_cia402_config *cfg, uint8_t joint, int32_t position_counts,
                                int32_t velocity_units, ig_can_frame *f);
/* Physical -> raw with the joint's scaling, to nearest (IG_E_RANGE beyond
 * INTEGER32, IG_E_NONFINITE). */
ig_status ig_cia402_to_counts(const ig_cia402_joint_config *j, double q_rad, double dq_rad_s, int32_t *position_counts,
                              int32_t *velocity_units);

/* CiA 301 heartbeat (COB-ID 0x700 + node, length 1, the NMT state in
 * byte 0, bit 7 reserved): IG_OK with *node (1..127) and *state written,
 * IG_E_UNSUPPORTED (not a heartbeat id, or EFF/RTR/ERR/FD), IG_E_FORMAT
 * (length != 1), IG_E_ARG (NULL). */
ig_status ig_cia402_decode_heartbeat(const ig_can_frame *f, uint8_t *node, uint8_t *state);
/* Heartbeat frame (for the simulated drives and tests). IG_E_ARG for NULL
 * or node outside 1..127. */
ig_status ig_cia402_encode_heartbeat(uint8_t node, uint8_t state, ig_can_frame *f);

/* Statusword PDO of a configured joint (status_tpdo_id, length 2..8, the
 * statusword in bytes 0..1 little-endian): IG_OK with *joint and
 * *statusword, IG_E_UNSUPPORTED (not such an id), IG_E_FORMAT (length
 * below 2), IG_E_ARG (NULL). */
ig_status ig_cia402_decode_statusword(const ig_cia402_config *cfg, const ig_can_frame *f, uint8_t *joint,
                                      uint16_t *statusword);
/* Statusword PDO, length 2 (simulated drives and tests). IG_E_ARG for NULL,
 * a bad joint or a joint without status_tpdo_id. */
ig_status ig_cia402_encode_statusword(const ig_cia402_config *cfg, uint8_t joint, uint16_t statusword,
                                      ig_can_frame *f);

/* Controlword PDO of a joint (control_rpdo_id), length 2 (the gateway
 * forwards the controller's unchanged; this is for simulated masters and
 * tests). IG_E_ARG for NULL, a bad joint or no control_rpdo_id. */
ig_status ig_cia402_encode_controlword(const ig_cia402_config *cfg, uint8_t joint, uint16_t controlword,
                                       ig_can_frame *f);

/* ---- velocity-against-position cross-check (per joint; the consumer owns
 * the state and decides what a failure means) ----------------------------
 * For consecutive samples k-1, k: the position change, taken as a wrapping
 * int32 difference of the raw counts (so a multi-turn counter overflow is
 * harmless), divided by the sample interval, must agree with the mean of
 * the two velocities (trapezoid rule):
 *   | dq_pos - (dq_{k-1} + dq_k)/2 | <= tol_abs_rad_s + tol_rel * max(|dq_{k-1}|, |dq_k|)
 * Intervals outside [dt_min_us, dt_max_us] cannot be judged: the check
 * restarts from this sample (result IG_E_TIMEOUT, not a mismatch). */
typedef struct {
    float tol_abs_rad_s;  /* >= 0: covers quantisation and sampling jitter */
    float tol_rel;        /* >= 0 */
    uint32_t dt_min_us;   /* > 0 */
    uint32_t dt_max_us;   /* >= dt_min_us, e.g. 3 SYNC periods */
} ig_cia402_xcheck_limits;

typedef struct {
    bool have_prev;
    int32_t prev_counts;
    float prev_dq_rad_s;
    uint64_t prev_time_us;
} ig_cia402_xcheck_state;

void ig_cia402_xcheck_init(ig_cia402_xcheck_state *st);

/* Feeds one sample (time from sample->rx_time_us). Returns
 *   IG_OK          consistent with the previous sample
 *   IG_E_RANGE     inconsistent (residual_rad_s, if not NULL, gets the excess
 *                  |dq_pos - mean| before tolerance)
 *   IG_E_EMPTY     first sample (nothing to compare yet)
 *   IG_E_TIMEOUT   interval outside the limits (restarted)
 *   IG_E_ARG       NULL or invalid limits
 * The sample always becomes the new reference (except on IG_E_ARG). */
ig_status ig_cia402_xcheck_update(ig_cia402_xcheck_state *st, const ig_cia402_joint_config *j,
                                  const ig_cia402_xcheck_limits *lim, const ig_cia402_joint_sample *sample,
                                  float *residual_rad_s);

#endif

/* ig_busload: CAN bus load of a frame set, worst case. Freestanding,
 * integer arithmetic only.
 *
 * Frame lengths (Linux include/linux/can/length.h, can_frame_bits() by
 * V. Mailhol, 2023, ISO 11898-1:2015 fields), including the 3-bit
 * intermission:
 *   classic SFF: 47 + 8n bits unstuffed; EFF: 67 + 8n (n = payload bytes)
 *   CAN FD SFF: 22 header bits (SOF..DLC) + 8n + CRC field + 13 tail bits,
 *   CRC field = stuff count 4 + CRC 17 (n <= 16) or 21 (n > 16) + fixed
 *   stuff bits 1 + floor((4 + CRC)/4); EFF adds 19 header bits.
 * Worst-case stuffing adds floor((m - 1)/4) bits over the m dynamically
 * stuffed bits (SOF .. end of data for FD, SOF .. CRC for classic).
 * Check: classic SFF 8 B 111/135 bits, EFF 131/160; FD SFF 64 B 579/712,
 * EFF 598/736 (tests/unit/test_proto_busload.c).
 * FD bit-rate switching: the arbitration bits up to BRS (17 SFF, 36 EFF)
 * plus their worst-case stuff bits and the 13 tail bits (CRC delimiter,
 * ACK, EOF, intermission) run at the nominal rate, the rest at the data
 * rate (the simplification of the derived table "CAN FD 64 B" in the
 * project's CAN reference notes: 1/5 Mbit/s, 64 B worst case 169.6 us).
 * Bit rates must give a whole number of ns per bit (all usual CAN rates
 * do), so frame times are exact; the load in ppm is rounded up.
 *
 * Guideline: at most 70 % bus load (Gantner Instruments, "CAN bus load
 * calculation"; the CiA figure for industrial networks is quoted there at
 * second hand); configurations above it are refused. */
#ifndef IG_BUSLOAD_H
#define IG_BUSLOAD_H

#include <stdbool.h>
#include <stdint.h>

#include "models/core/ig_status.h"

#define IG_BUSLOAD_GUIDELINE_PPM 700000u /* 70 % */
#define IG_BUSLOAD_PPM_FULL 1000000u

typedef struct {
    uint32_t nominal_bps;  /* arbitration rate, 10 kbit/s .. 1 Mbit/s */
    uint32_t data_bps;     /* FD data-phase rate (>= nominal, <= 8 Mbit/s); 0 = no FD */
} ig_busload_bus;

typedef struct {
    uint8_t len;  /* payload bytes: 0..8 classic; FD one of 0..8,12,16,20,24,32,48,64 */
    bool eff;     /* 29-bit identifier */
    bool fd;      /* CAN FD frame */
    bool brs;     /* FD with bit-rate switch (data phase at data_bps) */
} ig_busload_frame;

/* Bits of one frame: unstuffed, or with worst-case stuffing. 0 for an
 * invalid length. */
uint32_t ig_busload_frame_bits(const ig_busload_frame *fr, bool worst_case);

/* Worst-case duration of one frame on bus, in ns (rounded up).
 * IG_E_ARG (NULL, bad length, BRS without FD), IG_E_CONFIG (bus rates out
 * of range or not a whole number of ns per bit, or brs without data_bps). */
ig_status ig_busload_frame_time_ns(const ig_busload_bus *bus, const ig_busload_frame *fr, uint32_t *ns);

/* Accumulated load of a frame set. */
typedef struct {
    uint64_t busy_ns_per_s; /* worst-case bus time per second (saturates at UINT32_MAX) */
    uint32_t frames_per_s;
} ig_busload_acc;

void ig_busload_acc_init(ig_busload_acc *acc);
/* Adds frames_per_s frames of kind fr (same errors as frame_time_ns). */
ig_status ig_busload_acc_add(ig_busload_acc *acc, const ig_busload_bus *bus, const ig_busload_frame *fr,
                             uint32_t frames_per_s);
/* Load in ppm of the bus time (rounded up). */
uint32_t ig_busload_acc_ppm(const ig_busload_acc *acc);

typedef struct {
    uint32_t frames_per_s;
    uint64_t busy_ns_per_s;
    uint32_t load_ppm;       /* 1000000 = 100 % */
    bool within_guideline;   /* load_ppm <= IG_BUSLOAD_GUIDELINE_PPM */
} ig_busload_result;

/* Cyclic traffic of the native profile (ig_native.h):
 * per cycle, classic: n joint states + ceil(n/3) requests + ceil(n/3)
 *   clamped + 1 status (8 B each);
 * FD (data_bps set, fd true): JOINT_STATES_FD 48 B + VEL_REQUEST_FD 20 B +
 *   VEL_CLAMPED_FD 20 B + STATUS as an 8-byte FD frame, all with BRS;
 * every diag_every_n_cycles cycles (0 = never): n_points DIAG_POINT +
 *   DIAG_FORCES (classic) or one DIAG_FD 48 B (FD);
 * every heartbeat_every_n_cycles cycles (0 = never): 2 heartbeats
 *   (monitor and controller).
 * Event frames (config request/ack, fault reset) are not cyclic and not
 * counted: the 30 % below the guideline's 100 % is their room. */
typedef struct {
    ig_busload_bus bus;
    bool fd;
    uint8_t n_joints;      /* 1..7 */
    uint8_t n_points;      /* 0..4 */
    uint32_t cycle_hz;     /* 1..10000 */
    uint16_t diag_every_n_cycles;
    uint16_t heartbeat_every_n_cycles;
} ig_busload_native_config;

/* CiA 402 profile on one bus (the monitor between drives and controller on
 * the same segment), per cycle, classic frames:
 *   SYNC (0 B) + n TPDO2 (8 B) + n clamped RPDO2 (4 B) from the monitor;
 *   the controller's native VEL_REQUEST groups, ceil(n/3) x 8 B, if
 *   native_requests (the single-bus mode takes its command from them);
 *   n TPDO1 statuswords (2 B) if statusword_tpdo; n RPDO1 controlwords
 *   (2 B) if controlword_rpdo;
 *   the monitor's native STATUS (8 B) if with_native_status;
 * every diag_every_n_cycles cycles (0 = never): n_points DIAG_POINT +
 *   DIAG_FORCES (8 B each);
 * every heartbeat_every_n_cycles cycles (0 = never): 2 native heartbeats;
 * every drive_heartbeat_ms (0 = none): n CiA 301 heartbeats (1 B). */
typedef struct {
    ig_busload_bus bus;
    uint8_t n_joints;
    uint32_t cycle_hz;
    bool with_native_status;
    uint16_t heartbeat_every_n_cycles;
    bool native_requests;
    uint8_t n_points;             /* 0..4 monitored points (diagnostics) */
    uint16_t diag_every_n_cycles;
    bool statusword_tpdo;
    bool controlword_rpdo;
    uint16_t drive_heartbeat_ms;  /* producer heartbeat time of the drives */
} ig_busload_cia402_config;

/* CiA 402 gateway (the monitor between two segments, ig_gateway.h). With
 * c->native_requests false (the command is the controller's RPDO2):
 *   drive segment: SYNC (forwarded) + n clamped RPDO2 + n RPDO1
 *     controlwords (forwarded, if controlword_rpdo) + the drives' n TPDO2,
 *     n TPDO1 (if statusword_tpdo) and heartbeats;
 *   controller segment: the same CiA 402 traffic (the controller's SYNC,
 *     RPDO2 and RPDO1, the drives' frames forwarded back) plus the
 *     monitor's native STATUS, diagnostics and heartbeat.
 * Each segment is judged on its own; *ctl and *drv written on IG_OK. */
ig_status ig_busload_cia402_gateway(const ig_busload_cia402_config *c, ig_busload_result *ctl,
                                    ig_busload_result *drv);

/* Compute the load; IG_E_ARG (NULL, counts out of range), IG_E_CONFIG
 * (bus rates, FD requested without data_bps). r written only on IG_OK. */
ig_status ig_busload_native(const ig_busload_native_config *c, ig_busload_result *r);
ig_status ig_busload_cia402(const ig_busload_cia402_config *c, ig_busload_result *r);

/* IG_OK if r->load_ppm <= 70 %, IG_E_CONFIG if above, IG_E_ARG for NULL. */
ig_status ig_busload_check(const ig_busload_result *r);

#endif

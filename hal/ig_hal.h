/* ig_hal: everything the monitor needs from the world, behind one ops table.
 *
 * A backend (hal/sim: in-memory bus and virtual clock; hal/linux: SocketCAN
 * and POSIX clocks; hal/stm32g4: FDCAN, timer, IWDG, GPIO) fills an
 * ig_hal_ops table and hands out an ig_hal {ops, ctx}. The application
 * (firmware/app) calls only the ig_hal_* wrappers below, so it runs unchanged
 * on every backend. The HAL knows nothing of robots or of the protocol.
 *
 * Rules every backend keeps:
 * - Every op is non-blocking except tick_wait. No op allocates.
 * - Every op pointer is non-NULL; a feature the backend lacks returns
 *   IG_E_UNSUPPORTED (the wrappers also return IG_E_UNSUPPORTED for a NULL op
 *   so a half-filled table fails safe instead of crashing).
 * - Frames use hal/ig_can_frame.h: len is the payload length, never the DLC.
 * - Error frames are delivered through can_receive with IG_CAN_FLAG_ERR set,
 *   id = a set of IG_CAN_ERR_* class bits and len = 8 with the data layout of
 *   SocketCAN error frames (Linux include/uapi/linux/can/error.h: data[1]
 *   controller status IG_CAN_ERR_CRTL_*, data[6]/data[7] TX/RX error
 *   counters). An FDCAN backend synthesises the same layout from its
 *   protocol status register, so the application handles one format.
 * - Times are microseconds of one monotonic clock per backend (now_us); the
 *   clock never goes backwards and does not wrap in 584 000 years.
 * Freestanding. */
#ifndef IG_HAL_H
#define IG_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/ig_can_frame.h"
#include "models/core/ig_status.h"

/* ---- error frames ------------------------------------------------------
 * Class bits in ig_can_frame.id of an error frame. Values are the SocketCAN
 * CAN_ERR_* classes (Linux include/uapi/linux/can/error.h) so the Linux
 * backend passes them through unchanged. */
#define IG_CAN_ERR_TX_TIMEOUT 0x001u
#define IG_CAN_ERR_LOSTARB 0x002u
#define IG_CAN_ERR_CRTL 0x004u /* controller status in data[1] */
#define IG_CAN_ERR_PROT 0x008u /* protocol violation, data[2..3] */
#define IG_CAN_ERR_TRX 0x010u
#define IG_CAN_ERR_ACK 0x020u
#define IG_CAN_ERR_BUSOFF 0x040u
#define IG_CAN_ERR_BUSERROR 0x080u
#define IG_CAN_ERR_RESTARTED 0x100u /* controller left bus-off */
#define IG_CAN_ERR_CNT 0x200u       /* error counters valid in data[6], data[7] */
#define IG_CAN_ERR_LEN 8u
/* data[1] bits when IG_CAN_ERR_CRTL is set */
#define IG_CAN_ERR_CRTL_RX_OVERFLOW 0x01u
#define IG_CAN_ERR_CRTL_TX_OVERFLOW 0x02u
#define IG_CAN_ERR_CRTL_RX_WARNING 0x04u
#define IG_CAN_ERR_CRTL_TX_WARNING 0x08u
#define IG_CAN_ERR_CRTL_RX_PASSIVE 0x10u
#define IG_CAN_ERR_CRTL_TX_PASSIVE 0x20u
#define IG_CAN_ERR_CRTL_ACTIVE 0x40u /* back to error-active */

/* Fault confinement states of ISO 11898-1 (error-active, warning at
 * counter >= 96, passive at >= 128, bus-off at TEC > 255), plus STOPPED for
 * a controller or interface that is down. Ordered from best to worst, so
 * "state >= IG_HAL_BUS_PASSIVE" reads as "at least passive". */
typedef enum {
    IG_HAL_BUS_ACTIVE = 0,
    IG_HAL_BUS_WARNING = 1,
    IG_HAL_BUS_PASSIVE = 2,
    IG_HAL_BUS_OFF = 3,
    IG_HAL_BUS_STOPPED = 4
} ig_hal_bus_state;

/* Snapshot of the CAN controller. Counters are totals since init and wrap
 * at 2^32 (compare differences). */
typedef struct {
    ig_hal_bus_state state;
    bool fd_enabled;          /* FD frames can be sent and received */
    uint8_t tx_error_count;   /* TEC (saturates at 255), 0 if unknown */
    uint8_t rx_error_count;   /* REC, 0 if unknown */
    uint32_t rx_overflows;    /* frames lost before can_receive saw them */
    uint32_t tx_full;         /* sends refused with IG_E_FULL */
    uint32_t error_frames;    /* error frames seen by the backend */
    uint32_t bus_off_events;  /* entries into bus-off */
} ig_hal_can_status;

/* One acceptance filter: a frame passes when
 * (frame.id & mask) == (id & mask) and its EFF flag equals eff.
 * Error frames are not subject to filters (they are always delivered once
 * the backend has error reporting on). */
typedef struct {
    uint32_t id;
    uint32_t mask;
    bool eff;
} ig_hal_can_filter;

#define IG_HAL_MAX_FILTERS 32u

/* What tick_wait reports about the cycle it released. */
typedef struct {
    uint64_t deadline_us;    /* the absolute deadline this cycle belongs to */
    uint64_t woke_us;        /* now_us when tick_wait returned */
    uint32_t missed;         /* deadlines already past when tick_wait was called:
                                0 = on time; k >= 1 = overrun, k-1 whole cycles
                                were skipped (never run back-to-back to catch up) */
    uint32_t overruns_total; /* sum of missed since tick_start */
} ig_hal_tick;

typedef struct {
    /* CAN. */
    /* Queue one frame for transmission; never blocks. IG_OK queued;
     * IG_E_FULL TX queue full (frame not queued, tx_full counted);
     * IG_E_IO bus-off or interface down; IG_E_ARG bad len/flags (FD frame
     * while FD is off, len not an FD length, id out of range). */
    ig_status (*can_send)(void *ctx, const ig_can_frame *frame);
    /* Take the oldest received frame (data or error frame); never blocks.
     * IG_OK frame written (rx_time_us = receive time on the now_us clock if
     * the backend has it, else the time can_receive took it);
     * IG_E_EMPTY nothing pending; IG_E_IO interface error. */
    ig_status (*can_receive)(void *ctx, ig_can_frame *frame);
    /* Replace the acceptance filters (n <= IG_HAL_MAX_FILTERS; n == 0 means
     * accept nothing but error frames). Call at init, not in the loop. */
    ig_status (*can_set_filters)(void *ctx, const ig_hal_can_filter *filters, uint8_t n);
    ig_status (*can_get_status)(void *ctx, ig_hal_can_status *status);

    /* Time. */
    uint64_t (*now_us)(void *ctx);
    /* Start the fixed-rate cycle: the first deadline is now_us + period_us.
     * period_us >= 1. */
    ig_status (*tick_start)(void *ctx, uint32_t period_us);
    /* Block until the next absolute deadline (deadline_k = start + k*period,
     * no drift). If it has already passed, return at once and report the
     * overrun in tick->missed; the next deadline is then the first one
     * still in the future. IG_E_ARG if tick_start was not called. */
    ig_status (*tick_wait)(void *ctx, ig_hal_tick *tick);

    /* Watchdog: start with a timeout (a backend may round up to its
     * granularity and says so); kick only after a completed cycle. Once
     * started it cannot be stopped. */
    ig_status (*watchdog_start)(void *ctx, uint32_t timeout_ms);
    ig_status (*watchdog_kick)(void *ctx);

    /* Stop output: asserted = true requests the robot's protective stop
     * (de-energised = asserted on hardware, so a dead monitor stops too).
     * stop_output_read returns the state read back from the output
     * (IG_E_UNSUPPORTED when there is no read-back). */
    ig_status (*stop_output_set)(void *ctx, bool asserted);
    ig_status (*stop_output_read)(void *ctx, bool *asserted);
} ig_hal_ops;

typedef struct {
    const ig_hal_ops *ops;
    void *ctx;
} ig_hal;

/* ---- wrappers: what the application calls ------------------------------
 * Each returns IG_E_ARG for a NULL hal/ops and IG_E_UNSUPPORTED for a NULL
 * op; otherwise the op's result. */
ig_status ig_hal_can_send(const ig_hal *hal, const ig_can_frame *frame);
ig_status ig_hal_can_receive(const ig_hal *hal, ig_can_frame *frame);
ig_status ig_hal_can_set_filters(const ig_hal *hal, const ig_hal_can_filter *filters, uint8_t n);
ig_status ig_hal_can_get_status(const ig_hal *hal, ig_hal_can_status *status);
/* 0 if the hal or op is missing (callers treat 0 as "no clock"). */
uint64_t ig_hal_now_us(const ig_hal *hal);
ig_status ig_hal_tick_start(const ig_hal *hal, uint32_t period_us);
ig_status ig_hal_tick_wait(const ig_hal *hal, ig_hal_tick *tick);
ig_status ig_hal_watchdog_start(const ig_hal *hal, uint32_t timeout_ms);
ig_status ig_hal_watchdog_kick(const ig_hal *hal);
ig_status ig_hal_stop_output_set(const ig_hal *hal, bool asserted);
ig_status ig_hal_stop_output_read(const ig_hal *hal, bool *asserted);

/* ---- helpers shared by backends and the application -------------------- */

/* True when len is a valid payload length: 0..8 for classic frames,
 * one of 0..8, 12, 16, 20, 24, 32, 48, 64 when fd is true. */
bool ig_hal_can_len_valid(uint8_t len, bool fd);
/* Smallest valid FD length >= len (len <= 64), e.g. 9 -> 12; 64 for > 48. */
uint8_t ig_hal_can_fd_len_round_up(uint8_t len);
/* Whether a data frame passes one filter (see ig_hal_can_filter). */
bool ig_hal_can_filter_match(const ig_hal_can_filter *filter, const ig_can_frame *frame);

/* Bus state implied by an error frame, given the previous state. Bus-off
 * wins over everything; RESTARTED or CRTL_ACTIVE return to ACTIVE;
 * CRTL_*_PASSIVE -> PASSIVE, CRTL_*_WARNING -> WARNING (if not worse
 * already reported in the same frame). A frame that is not an error
 * frame, or carries no state information, returns prev. */
ig_hal_bus_state ig_hal_bus_state_from_error_frame(const ig_can_frame *frame, ig_hal_bus_state prev);
/* Fill an error frame of the SocketCAN layout (len 8, IG_CAN_FLAG_ERR).
 * Used by backends that synthesise error frames (sim, FDCAN). */
void ig_hal_make_error_frame(ig_can_frame *frame, uint32_t err_class, uint8_t crtl_status, uint8_t tec, uint8_t rec,
                             uint64_t time_us);

#endif

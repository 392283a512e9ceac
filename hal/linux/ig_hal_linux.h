/* ig_hal_linux: the HAL on a Linux controller (host code, POSIX).
 *
 * CAN: one SocketCAN raw socket bound to the interface, non-blocking.
 *  - CAN_RAW_FILTER set to exactly the ids the application asks for
 *    (can_set_filters); RTR frames never match.
 *  - CAN_RAW_FD_FRAMES when want_fd and the interface MTU is CANFD_MTU (72);
 *    fd_enabled in the status says which.
 *  - CAN_RAW_ERR_FILTER: TX timeout, controller, protocol, transceiver,
 *    bus-off and restarted classes (not BUSERROR/ACK, which flood an idle
 *    bus); the bus state is tracked from these error frames.
 *  - SO_TIMESTAMP: each frame's kernel receive time (CLOCK_REALTIME) is
 *    mapped onto the monotonic clock of now_us.
 *  - SO_RXQ_OVFL: the kernel's count of frames dropped because the socket
 *    queue was full is reported as rx_overflows.
 *  - send: ENOBUFS/EAGAIN (the qdisc or driver queue is full) -> IG_E_FULL;
 *    ENETDOWN/ENODEV -> IG_E_IO and the state becomes STOPPED (back to
 *    ACTIVE on the next successful send; the application's bus-off latch
 *    still needs a fault reset).
 * Time: CLOCK_MONOTONIC; tick_wait sleeps with clock_nanosleep(TIMER_ABSTIME)
 * on deadlines start + k*period (no drift), retrying on EINTR, and counts
 * overruns as described in hal/ig_hal.h.
 * Watchdog: opt-in (watchdog_path); WDIOC_SETTIMEOUT with the timeout rounded
 * up to whole seconds, kicks with WDIOC_KEEPALIVE; ig_hal_linux_close(clean)
 * writes the magic 'V' so a clean exit does not reset the machine.
 * Stop output: NONE (only the status frame carries it), FILE (a file or a
 * GPIO sysfs "value" path: "1\n" asserted, "0\n" released, written on
 * every change, read back with pread) or CAN (a 1-byte frame, 0x01 asserted
 * / 0x00 released, sent on every stop_output_set call, i.e. every cycle).
 * Real-time: optional SCHED_FIFO at a priority and mlockall(); failures are
 * reported through ig_hal_linux_warnings, not fatal (a test machine may not
 * allow them). */
#ifndef IG_HAL_LINUX_H
#define IG_HAL_LINUX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/ig_hal.h"

typedef enum { IG_LINUX_STOP_NONE = 0, IG_LINUX_STOP_FILE = 1, IG_LINUX_STOP_CAN = 2 } ig_linux_stop_kind;

typedef struct {
    const char *ifname;      /* e.g. "vcan0" */
    bool want_fd;            /* enable FD frames if the interface allows */
    int rcvbuf_bytes;        /* socket receive buffer; 0 = kernel default */
    bool sched_fifo;
    int fifo_priority;       /* 1..99 */
    bool lock_memory;        /* mlockall(MCL_CURRENT | MCL_FUTURE) */
    const char *watchdog_path; /* NULL: no watchdog (watchdog_start -> IG_E_UNSUPPORTED) */
    ig_linux_stop_kind stop_kind;
    const char *stop_path;   /* STOP_FILE */
    uint32_t stop_can_id;    /* STOP_CAN: 11-bit id */
} ig_hal_linux_config;

typedef struct {
    int fd;                  /* CAN socket */
    char ifname[32];
    bool fd_frames;
    ig_hal_can_status status;
    uint32_t kernel_drops;   /* last SO_RXQ_OVFL value */
    /* tick */
    uint32_t period_us;
    uint64_t next_deadline_us;
    uint32_t overruns_total;
    bool tick_started;
    /* watchdog */
    const char *watchdog_path;
    int wd_fd;
    /* stop output */
    ig_linux_stop_kind stop_kind;
    int stop_fd;
    uint32_t stop_can_id;
    bool stop_known;
    bool stop_asserted;
    /* non-fatal set-up problems (bit set) */
    uint32_t warnings;
} ig_hal_linux;

#define IG_LINUX_WARN_SCHED 0x1u    /* SCHED_FIFO refused */
#define IG_LINUX_WARN_MLOCK 0x2u    /* mlockall refused */
#define IG_LINUX_WARN_RCVBUF 0x4u   /* receive buffer size refused */
#define IG_LINUX_WARN_TIMESTAMP 0x8u /* SO_TIMESTAMP refused: rx_time_us = read time */

/* Opens the interface as configured. On failure returns IG_E_IO (or
 * IG_E_ARG for a bad config) and writes a one-line reason (no newline)
 * into err (err_len bytes), e.g. "vcan9: no such CAN interface",
 * "vcan0: interface is down", "socket(AF_CAN): Address family not
 * supported by protocol". */
ig_status ig_hal_linux_open(ig_hal_linux *lx, const ig_hal_linux_config *cfg, char *err, size_t err_len);
ig_hal ig_hal_linux_hal(ig_hal_linux *lx);
/* Closes everything; clean = true disarms the watchdog (magic close). */
void ig_hal_linux_close(ig_hal_linux *lx, bool clean);
uint32_t ig_hal_linux_warnings(const ig_hal_linux *lx);
/* CLOCK_REALTIME - CLOCK_MONOTONIC in us, for logs in wall-clock time. */
int64_t ig_hal_linux_realtime_offset_us(void);

#endif

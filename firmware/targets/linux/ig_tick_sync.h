/* ig_tick_sync: the bus-synchronous cycle source of the Linux target
 * (`impactguard --tick sync`, host code, Linux).
 *
 * The monitor normally runs one cycle per timer tick (hal/linux,
 * clock_nanosleep). With --tick sync it runs one cycle per received
 * cycle-start frame instead: the SYNC (CiA 301, id 0x080 by default) that
 * the time master (the motion controller, or build/ig-plant --pace sync)
 * sends after each cycle's joint states and requests. This is for machines
 * where real-time pacing is meaningless (user-mode Linux, where one system
 * call costs 100-350 us; docs/simulator.md): every cycle's data is then
 * answered, whatever the wall-clock cost of a cycle.
 *
 * ig_tick_sync_hal() returns a HAL that forwards to an inner one (the
 * Linux HAL) except:
 *  - tick_wait: first sends the frames queued by can_send in this cycle
 *    with one sendmmsg, then blocks (recvmmsg, MSG_WAITFORONE) until a
 *    cycle-start frame is received: a classic 11-bit data frame on the
 *    start id with 0 or 1 data byte (CiA 301 SYNC; a frame of another
 *    length on that id is no start, it is handed to the application, which
 *    counts it as malformed). Every frame received before it belongs to the
 *    cycle; the start frame is the cycle's last frame (the application and
 *    --log see it). The tick's deadline_us is the start frame's kernel
 *    receive time; woke_us the same, except when the start frame was
 *    already waiting in the buffer (the monitor is behind: a stall, a
 *    backlog), then the clock at that moment, so the application sees the
 *    lateness (ig_app_note_tick -> cycle break beyond
 *    IG_TICK_SYNC_LATE_MAX_US).
 *  - watchdog on the cycle start: if no start frame arrives for timeout_us
 *    (real time), the source falls back to its own timer: it returns a
 *    tick every period_us (missed = 1 on the first one), so the monitor's
 *    cycles go on with ageing data and its own rules end in the safe stop
 *    (measured data older than stale_cycles -> data_loss, category 0: the
 *    stop output in the same cycle), exactly like a lost SYNC. A start
 *    frame ends the fallback.
 *  - can_send queues (up to IG_TICK_SYNC_TX_MAX frames; more: IG_E_FULL);
 *  - can_receive hands out the buffered frames of the current cycle;
 *  - can_set_filters adds the start frame's id to the application's list
 *    (IG_E_FULL if the list is already IG_HAL_MAX_FILTERS long);
 *  - can_get_status: the inner status with the bus state, error-frame and
 *    overflow counts this source observed (it reads the socket itself).
 * Per cycle this costs one recvmmsg and one sendmmsg on the socket, and
 * no clock read (unless frames arrive without a start frame).
 * The socket operations are function pointers so the logic can be tested
 * without a CAN interface (tests/unit/test_plant_tick_sync.c). */
#ifndef IG_TICK_SYNC_H
#define IG_TICK_SYNC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal/ig_hal.h"

#define IG_TICK_SYNC_RX_MAX 512u
#define IG_TICK_SYNC_TX_MAX 32u
#define IG_TICK_SYNC_ID_DEFAULT 0x080u
/* Cycle-break bound with bus-synchronous pacing (the app's
 * cycle_late_max_us): real time is not the cycle's time here (the time
 * master waits for each answer; UML costs 100-350 us per system call), so
 * lateness is judged only for a start frame already waiting when the
 * monitor came for it; the master sends the next one only after the answer
 * or its answer timeout, so a waiting start frame means the monitor fell
 * behind. 50 ms: far above UML's scheduling hiccups, a quarter of the
 * 200 ms stall of fault_stall_monitor.scn. */
#define IG_TICK_SYNC_LATE_MAX_US 50000u

/* Socket operations. recv: up to cap frames; timeout_us > 0 blocks until
 * at least one frame or the timeout (returns 0 then); rx_time_us on the
 * monotonic clock. send: n frames in order, returns how many went out. */
typedef struct {
    size_t (*recv)(void *ctx, ig_can_frame *f, size_t cap, uint32_t timeout_us);
    size_t (*send)(void *ctx, const ig_can_frame *f, size_t n);
    uint64_t (*now_us)(void *ctx);
    uint32_t (*overflows)(void *ctx); /* frames the kernel dropped (total); may be NULL */
    void *ctx;
} ig_tick_sync_io;

typedef struct {
    ig_hal inner;
    ig_hal_ops ops;
    ig_tick_sync_io io;
    uint32_t start_id;
    uint32_t period_us;
    uint32_t timeout_us;
    bool started;
    bool fallback;          /* no cycle start for timeout_us: own timer */
    uint64_t last_start_us; /* when the last cycle started (monotonic) */
    ig_can_frame rx[IG_TICK_SYNC_RX_MAX];
    size_t rx_n;            /* frames buffered */
    size_t rx_rd;           /* next frame can_receive hands out */
    size_t rx_end;          /* end of the current cycle's frames */
    ig_can_frame tx[IG_TICK_SYNC_TX_MAX];
    size_t tx_n;
    ig_hal_bus_state bus_state;
    uint32_t error_frames;
    uint32_t bus_off_events;
    uint32_t tx_full;
    /* figures */
    uint32_t cycles;        /* cycles started by a start frame */
    uint32_t timeouts;      /* times the fallback was entered */
    uint32_t fallback_ticks;
    uint32_t tx_lost;       /* queued frames the socket did not take */
    uint32_t backlog_cycles; /* cycles whose start frame was already waiting */
} ig_tick_sync;

/* Prepares s over inner (the HAL the application would use) and io.
 * start_id: 11-bit id of the cycle-start frame; timeout_us > 0. */
ig_status ig_tick_sync_init(ig_tick_sync *s, const ig_hal *inner, const ig_tick_sync_io *io, uint32_t start_id,
                            uint32_t timeout_us);
ig_hal ig_tick_sync_hal(ig_tick_sync *s);
/* Sends what is queued now (tick_wait does it itself; call before exit). */
void ig_tick_sync_flush(ig_tick_sync *s);

/* Socket operations on a raw CAN socket (SO_TIMESTAMP and SO_RXQ_OVFL as
 * hal/linux sets them); realtime_offset_us maps kernel times onto the
 * monotonic clock. *overflows gets the kernel's drop count. */
typedef struct {
    int fd;
    int64_t realtime_offset_us;
    uint32_t timeout_set_us;
    uint32_t overflows;
    uint64_t syscalls;
} ig_tick_sync_socket;
ig_tick_sync_io ig_tick_sync_socket_io(ig_tick_sync_socket *sk, int fd, int64_t realtime_offset_us);

#endif

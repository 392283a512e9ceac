/* ig_fdcan: register-level driver of one STM32G4 FDCAN instance (classic CAN
 * and CAN FD), behind the HAL's CAN operations (hal/ig_hal.h).
 *
 * The driver never names an address: ig_fdcan_init takes the register block
 * and the message RAM as pointers (IG_FDCAN1_REGS_ADDR / _MSGRAM_ADDR on the
 * MCU; a fake block in RAM in the host test, tests/unit/test_fdcan_*.c).
 *
 * Queues: the hardware has RX FIFOs of 3 elements and a TX FIFO of 3
 * (RM0440, FDCAN message RAM), too few for a 1 kHz cycle with up to 9
 * frames per millisecond at 1 Mbit/s, so the driver keeps a RAM ring of
 * IG_FDCAN_RING frames each way. ig_fdcan_service() moves frames between the
 * rings and the hardware and tracks the error state; the MCU calls it from the
 * FDCAN interrupt (line 0: RX FIFO new message, TX FIFO empty, error
 * warning/passive, bus-off) and the send/receive functions call it too, so
 * it also works polled. Every function that touches the rings runs between
 * lock() and unlock() (interrupts masked on the MCU; NULL on the host).
 *
 * Filters: standard-ID filters store into RX FIFO 0, extended-ID filters
 * into RX FIFO 1 (3 elements each); frames that match no filter and remote
 * frames are rejected in hardware; with no filter nothing but error frames
 * reaches the application (the HAL's rule).
 *
 * Error state (PSR: BO, EP, EW; ECR: TEC, REC): each change is reported as
 * one error frame of the HAL's SocketCAN layout in the receive ring
 * (ig_hal_make_error_frame): BUSOFF on entering bus-off, CRTL with the
 * warning/passive bits, CRTL_ACTIVE or RESTARTED when it improves, always
 * with the counters (IG_CAN_ERR_CNT). Bus-off: the controller sets
 * CCCR.INIT by itself; with auto_recover the driver clears INIT once, which
 * starts the recovery sequence of ISO 11898-1 (129 occurrences of 11
 * recessive bits; RM0440 "Bus-off recovery"); until PSR.BO clears, sends
 * fail with IG_E_IO. Freestanding. */
#ifndef IG_FDCAN_H
#define IG_FDCAN_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/ig_can_frame.h"
#include "hal/ig_hal.h"
#include "hal/stm32g4/ig_fdcan_regs.h"
#include "models/core/ig_status.h"

#define IG_FDCAN_RING 32u      /* frames per software ring (power of 2) */

/* The rings' element. Default: the HAL's frame (CAN FD, 64 data bytes, 80
 * bytes a frame). Built with -DIG_FDCAN_CLASSIC_ONLY (the CiA 402 gateway
 * image, whose two segments are classic CAN: firmware/targets/stm32g4/module.mk)
 * an element keeps 8 data bytes (24 bytes a frame), so two instances fit the
 * 32 KiB RAM budget with the same ring length; ig_fdcan_init then refuses a
 * configuration with fd, sends refuse FD frames (as for any classic
 * configuration) and a received frame longer than 8 bytes (impossible with
 * FDOE off) is dropped and counted as an rx overflow. Every object that
 * sees struct ig_fdcan must be built with the same setting. */
#ifdef IG_FDCAN_CLASSIC_ONLY
#define IG_FDCAN_RING_DATA 8u
typedef struct {
    uint32_t id;
    uint8_t len;
    uint8_t flags;
    uint16_t reserved;
    uint64_t rx_time_us;
    uint8_t data[IG_FDCAN_RING_DATA];
} ig_fdcan_ring_frame;
#else
#define IG_FDCAN_RING_DATA IG_CAN_MAX_DATA
typedef ig_can_frame ig_fdcan_ring_frame;
#endif
#define IG_FDCAN_INIT_POLLS 100000u /* bound of every wait for CCCR.INIT */

/* One bit timing: bit time = (1 + tseg1 + tseg2) time quanta of
 * prescaler / f_kernel each; sample point after 1 + tseg1 quanta. */
typedef struct {
    uint16_t prescaler;
    uint16_t tseg1; /* propagation + phase segment 1, in tq */
    uint16_t tseg2; /* phase segment 2, in tq */
    uint16_t sjw;   /* resynchronisation jump width, in tq */
} ig_fdcan_timing;

/* Field limits (RM0440 NBTP and DBTP: NBRP 1..512, NTSEG1 2..256 (hardware
 * 1..256, the spec's minimum 2), NTSEG2 1..128 (2 minimum used), NSJW
 * 1..128; DBRP 1..32, DTSEG1 1..32, DTSEG2 1..16, DSJW 1..16). */
typedef struct {
    uint16_t prescaler_max;
    uint16_t tseg1_min;
    uint16_t tseg1_max;
    uint16_t tseg2_min;
    uint16_t tseg2_max;
    uint16_t sjw_max;
} ig_fdcan_timing_limits;
extern const ig_fdcan_timing_limits ig_fdcan_nominal_limits;
extern const ig_fdcan_timing_limits ig_fdcan_data_limits;

/* Finds the timing that gives exactly bitrate_bps from kernel_hz with the
 * sample point nearest to sample_permille (ties: the later point), using the
 * smallest prescaler that allows it (most quanta per bit: finest
 * resolution); sjw = min(tseg2, sjw_max). IG_E_RANGE if no prescaler gives
 * the exact bit rate within the limits (the driver refuses inexact rates:
 * a bit-rate error is a bus fault waiting to happen); IG_E_ARG for zero
 * arguments or NULL. Bounded: at most prescaler_max iterations. */
ig_status ig_fdcan_timing_compute(uint32_t kernel_hz, uint32_t bitrate_bps, uint16_t sample_permille,
                                  const ig_fdcan_timing_limits *lim, ig_fdcan_timing *out);

typedef struct {
    uint32_t kernel_hz;            /* FDCAN kernel clock (170 MHz: PCLK1 at 170 MHz) */
    uint32_t nominal_bps;          /* 125k..1M */
    uint16_t nominal_sample_permille; /* e.g. 800 (CiA 301/CiA 601 recommend 87.5 % at <= 800k; 80 % is common for FD) */
    uint32_t data_bps;             /* FD data phase, 0 = classic CAN only (FD frames refused) */
    uint16_t data_sample_permille; /* e.g. 750 */
    bool fd;                       /* accept and send FD frames (FDOE) */
    bool auto_recover;             /* restart after bus-off (see above) */
} ig_fdcan_config;

typedef struct {
    ig_fdcan_regs *regs;
    ig_fdcan_msgram *ram;
    ig_fdcan_config cfg;
    /* optional hooks: critical section, and a call before each read of
     * every bounded wait (the host test uses it to play the hardware) */
    void (*lock)(void *ctx);
    void (*unlock)(void *ctx);
    void (*poll_hook)(void *ctx);
    void *hook_ctx;
    /* optional: 32-bit microsecond stamp taken when a frame leaves the
     * hardware FIFO (stored in rx_time_us, low 32 bits; the HAL backend
     * turns it into now_us time) */
    uint32_t (*stamp_us)(void *ctx);
    void *stamp_ctx;
    /* state */
    bool initialised;
    ig_hal_bus_state state;
    bool recovery_requested;
    uint8_t n_std_filters;
    uint8_t n_ext_filters;
    ig_fdcan_ring_frame rx_ring[IG_FDCAN_RING];
    uint32_t rx_head; /* next write; free-running */
    uint32_t rx_tail; /* next read */
    ig_fdcan_ring_frame tx_ring[IG_FDCAN_RING];
    uint32_t tx_head;
    uint32_t tx_tail;
    ig_hal_can_status status;
} ig_fdcan;

/* Resets the controller into a known configuration: enters INIT and CCE
 * (bounded wait for INIT to read back), clears the whole message RAM,
 * programs NBTP, DBTP + TDCR (FD with a data phase: transmitter delay
 * compensation on, offset = the data sample point, RM0440 "Transmitter
 * delay compensation"), CCCR.FDOE/BRSE, the TX FIFO mode, the internal
 * timestamp counter, RXGFC (reject non-matching and remote frames, no
 * filters), the interrupt line 0 sources, then leaves INIT. The hooks in
 * c (lock/unlock/poll_hook/stamp_us, hook_ctx, stamp_ctx) are kept; every
 * other field is reset. IG_E_ARG NULL or bad config, IG_E_RANGE bit rate
 * not exactly reachable, IG_E_TIMEOUT INIT not acknowledged (the
 * controller is left in INIT: off the bus, the safe side). */
ig_status ig_fdcan_init(ig_fdcan *c, ig_fdcan_regs *regs, ig_fdcan_msgram *ram, const ig_fdcan_config *cfg);

/* The HAL operations (contracts: hal/ig_hal.h). ctx is the ig_fdcan. */
ig_status ig_fdcan_send(void *ctx, const ig_can_frame *frame);
ig_status ig_fdcan_receive(void *ctx, ig_can_frame *frame);
ig_status ig_fdcan_set_filters(void *ctx, const ig_hal_can_filter *filters, uint8_t n);
ig_status ig_fdcan_get_status(void *ctx, ig_hal_can_status *status);

/* Moves received frames from the hardware FIFOs into the RX ring, queued
 * frames from the TX ring into the hardware TX FIFO, updates the error
 * state, clears the handled interrupt flags. Call with the lock held or
 * from the interrupt. Bounded: at most 2 * IG_FDCAN_RX_FIFO_ELEMS frames in
 * and IG_FDCAN_TX_ELEMS out per call. */
void ig_fdcan_service(ig_fdcan *c);

/* DLC <-> payload length (ISO 11898-1:2015, DLC 9..15 = 12, 16, 20, 24, 32,
 * 48, 64 bytes in FD frames, 8 bytes in classic frames). */
uint8_t ig_fdcan_len_to_dlc(uint8_t len);
uint8_t ig_fdcan_dlc_to_len(uint8_t dlc, bool fd);

#endif

/* ig_stm32g4_board: the STM32G474 peripherals besides the FDCAN: clock tree,
 * pins, the microsecond timer, the independent watchdog and the stop
 * output, and the HAL backend (hal/ig_hal.h) that combines them with the
 * FDCAN driver. MCU only (fixed addresses); not part of libig.
 *
 * Board assumptions (NUCLEO-G474RE-like; change here for another board):
 *   HSE 24 MHz crystal -> PLL -> SYSCLK = HCLK = PCLK1 = 170 MHz (range 1
 *   boost mode, 4 flash wait states: RM0440 "Reset and clock control",
 *   "Embedded flash memory", table of wait states vs HCLK);
 *   FDCAN kernel clock = PCLK1 (RCC_CCIPR.FDCANSEL = 10);
 *   FDCAN1 RX = PA11, TX = PA12 (alternate function 9, STM32G474 datasheet
 *   alternate-function table); FDCAN2 (gateway only) RX = PB12, TX = PB13;
 *   stop output = PB0, push-pull; HIGH = run, LOW = stop (asserted). At
 *   reset and while the firmware does not drive it the pin is an input, so
 *   the external pull-down (docs/flashing.md) holds the relay/STO input
 *   de-energised: the stop is asserted unless the firmware actively drives
 *   "run";
 *   TIM2 (32-bit) counts microseconds (prescaler 170);
 *   IWDG on the ~32 kHz LSI.
 * Nothing here has run on hardware yet (see docs/flashing.md). */
#ifndef IG_STM32G4_BOARD_H
#define IG_STM32G4_BOARD_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/ig_hal.h"
#include "hal/stm32g4/ig_fdcan.h"

#define IG_BOARD_HSE_HZ 24000000u
#define IG_BOARD_SYSCLK_HZ 170000000u
#define IG_BOARD_LSI_HZ_MIN 29500u /* LSI tolerance (datasheet: 29.5-34 kHz); the watchdog rounds with the fastest */
#define IG_BOARD_LSI_HZ_MAX 34000u

typedef struct {
    ig_fdcan can;
    uint32_t period_us;
    uint64_t next_deadline_us;
    bool tick_started;
    uint32_t overruns_total;
    uint32_t last_cnt;   /* now_us: last TIM2 count and the carried high part */
    uint64_t high_us;
    bool watchdog_started;
    ig_fdcan *can2;      /* FDCAN2, the gateway's drive segment (ig_stm32g4_board_init_can2), else NULL */
} ig_stm32g4_board;

/* Clocks, pins (stop output driven to "stop" first), TIM2, FDCAN1 with cfg,
 * the FDCAN1 interrupt. Fills hal with the backend. IG_E_TIMEOUT if a clock
 * or the FDCAN does not come up (the stop output then stays asserted). */
ig_status ig_stm32g4_board_init(ig_stm32g4_board *b, const ig_fdcan_config *can_cfg, ig_hal *hal);

/* The HAL operations of this backend (ctx = the board). */
extern const ig_hal_ops ig_stm32g4_hal_ops;

/* CiA 402 gateway: FDCAN2 on PB12 (RX) / PB13 (TX), alternate function 9
 * (STM32G474 datasheet alternate-function table), as a second HAL whose CAN
 * operations are FDCAN2's (time, tick, watchdog and stop output are the
 * board's, as on hal); can2 is the driver state (the caller's storage, so
 * the one-bus image pays no RAM for it). After ig_stm32g4_board_init. Its interrupt is
 * FDCAN2_IT0 (IRQ 86, RM0440 vector table). IG_E_TIMEOUT if FDCAN2 does not
 * come up. */
ig_status ig_stm32g4_board_init_can2(ig_stm32g4_board *b, ig_fdcan *can2, const ig_fdcan_config *can_cfg,
                                     ig_hal *hal_drv);
extern const ig_hal_ops ig_stm32g4_can2_hal_ops;

/* IWDG prescaler and reload for a timeout: the smallest prescaler divider
 * (4 * 2^pr, pr 0..6) whose reload (12 bits) covers timeout_ms even with the
 * fastest LSI; rounds the reload up (never shorter than asked at the
 * slowest... see the .c). IG_E_RANGE beyond the longest timeout. Pure. */
ig_status ig_stm32g4_iwdg_divider(uint32_t timeout_ms, uint32_t *pr, uint32_t *rlr);

/* The last reset was a watchdog (IWDG/WWDG), software or low-power reset
 * (RM0440 RCC_CSR flags), i.e. not a power-on, brown-out or reset-pin
 * start: the firmware restarted without a clean stop, and the monitor
 * latches IG_MONITOR_FAULT_RESTART (ig_app_note_restart). Clears the flags
 * (RMVF). Call once, at start-up. */
bool ig_stm32g4_reset_was_unclean(void);

#endif

/* ig_stm32g4_startup: vector table and reset handler of the STM32G474
 * firmware. The table (ARMv7-M ARM B1.5.3; STM32G474 has 102 interrupt
 * lines, RM0440 "NVIC", vector table) points every exception and interrupt
 * at one handler that asserts the stop output and waits for the watchdog,
 * except FDCAN1_IT0 (IRQ 21) and FDCAN2_IT0 (IRQ 86, used by the CiA 402
 * gateway image; enabled only there). MCU only. */
#include "hal/stm32g4/ig_crt0.h"

#include <stdint.h>

void ig_stm32g4_reset_handler(void);
void ig_stm32g4_fdcan1_it0_handler(void);
void ig_stm32g4_fdcan2_it0_handler(void);
void ig_firmware_main(void); /* firmware/targets/stm32g4/main.c; never returns */

#define IG_STM32G4_IRQS 102u
#define FDCAN1_IT0_IRQN 21u

/* A fault or an unexpected interrupt: stop output to "stop" (GPIOB BSRR,
 * BR0), then wait; the independent watchdog, once started, resets the MCU,
 * and after a reset the pin is an input again (the external pull-down keeps
 * the stop asserted). */
static void fatal_handler(void)
{
    *(volatile uint32_t *)0x48000418u = (uint32_t)1u << 16; // cppcheck-suppress misra-c2012-11.4 ; GPIOB_BSRR (RM0440 GPIO) at its fixed address: this handler must not depend on the board code
    for (;;) {
        __asm__ volatile("" ::: "memory");
    }
}

void ig_stm32g4_reset_handler(void)
{
    ig_crt0_init();
    ig_firmware_main();
    fatal_handler();
}

typedef void (*ig_vector)(void);

#define F fatal_handler
__attribute__((section(".vectors"), used)) static const ig_vector vectors[16u + IG_STM32G4_IRQS] = {
    /* vector 0 is the initial stack pointer, an address the linker defines,
     * stored in the first handler slot as the architecture requires (also
     * rule 11.1, integer to function pointer, which cppcheck 2.10 does not
     * report; docs/misra.md) */
    (ig_vector)(uintptr_t)&ig_ld_stack_top, // cppcheck-suppress misra-c2012-11.4 ; see the comment above (ARMv7-M ARM B1.5.3)
    ig_stm32g4_reset_handler,
    /* NMI .. SysTick */
    F, F, F, F, F, 0, 0, 0, 0, F, F, 0, F, F,
    /* IRQ 0..20 */
    F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F,
    /* IRQ 21: FDCAN1 interrupt 0 */
    ig_stm32g4_fdcan1_it0_handler,
    /* IRQ 22..85 */
    F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F,
    F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F, F,
    /* IRQ 86: FDCAN2 interrupt 0 */
    ig_stm32g4_fdcan2_it0_handler,
    /* IRQ 87..101 */
    F, F, F, F, F, F, F, F, F, F, F, F, F, F, F,
};
#undef F

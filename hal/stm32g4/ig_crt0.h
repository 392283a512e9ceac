/* ig_crt0: C run-time start-up shared by every Cortex-M4F image of the
 * project (the STM32G474 firmware and the qemu mps2-an386 test images).
 *
 * ig_crt0_init() must be the first thing the reset handler calls, before any
 * code that uses floating point or static data:
 *   1. enables the FPU: CPACR.CP10/CP11 = full access (ARMv7-M Architecture
 *      Reference Manual, B3.2.20 "Coprocessor Access Control Register";
 *      Cortex-M4 Devices Generic User Guide 4.6.1), then DSB/ISB so the next
 *      instruction sees it;
 *   2. copies .data from its load address in flash to RAM;
 *   3. zeroes .bss.
 * The linker scripts (hal/stm32g4/stm32g474re.ld, tests/target/mps2_an386.ld)
 * define the ig_ld_* symbols; all are word aligned. Freestanding. */
#ifndef IG_CRT0_H
#define IG_CRT0_H

#include <stdint.h>

/* The linker defines these as addresses, not as C objects: only their
 * addresses are used (&ig_ld_...), converted to integers for the arithmetic
 * (ig_crt0.c), never their values. Declared as single words rather than
 * arrays of unknown size: the size is not known to C (MISRA C:2012 rule 8.11),
 * and subtracting addresses of two distinct objects as pointers would be
 * undefined (C99 6.5.6p9). */
extern uint32_t ig_ld_data_load;  /* .data image in flash */
extern uint32_t ig_ld_data_start; /* .data in RAM */
extern uint32_t ig_ld_data_end;
extern uint32_t ig_ld_bss_start;
extern uint32_t ig_ld_bss_end;
extern uint32_t ig_ld_stack_top;    /* initial MSP (vector 0) */
extern uint32_t ig_ld_stack_bottom; /* lowest address of the stack region */

void ig_crt0_init(void);

/* Fills the stack region below the current stack pointer with a pattern so
 * ig_crt0_stack_used_bytes() can report the high-water mark later (a
 * measurement to compare against the static -fstack-usage bound). */
void ig_crt0_paint_stack(void);
uint32_t ig_crt0_stack_used_bytes(void);

#define IG_CRT0_STACK_PAINT 0xA5C3F00Du

#endif

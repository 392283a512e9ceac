/* ig_crt0: FPU enable, .data copy, .bss zero (see ig_crt0.h). */
#include "hal/stm32g4/ig_crt0.h"

#include <stddef.h>
#include <stdint.h>

/* System Control Block, CPACR (ARMv7-M ARM B3.2.20): CP10 bits 21:20 and
 * CP11 bits 23:22, 0b11 = full access. */
#define IG_SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define IG_CPACR_CP10_CP11_FULL (0xFu << 20)

void ig_crt0_init(void)
{
    IG_SCB_CPACR |= IG_CPACR_CP10_CP11_FULL;
    __asm__ volatile("dsb\n\tisb" ::: "memory");

    /* Word loops through volatile pointers: GCC must not turn them into
     * memcpy/memset calls here (they would work, but start-up should not
     * depend on anything). The counts are bounded by the linker script. */
    volatile uint32_t *dst = ig_ld_data_start;
    const volatile uint32_t *src = ig_ld_data_load;
    size_t n = (size_t)(ig_ld_data_end - ig_ld_data_start);
    for (size_t i = 0u; i < n; i++) {
        dst[i] = src[i];
    }
    volatile uint32_t *bss = ig_ld_bss_start;
    n = (size_t)(ig_ld_bss_end - ig_ld_bss_start);
    for (size_t i = 0u; i < n; i++) {
        bss[i] = 0u;
    }
}

static uint32_t *current_sp(void)
{
    uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

void ig_crt0_paint_stack(void)
{
    volatile uint32_t *p = ig_ld_stack_bottom;
    /* stop 64 words below the live stack pointer: this function's frame */
    uint32_t *limit = current_sp() - 64;
    size_t n = (size_t)(limit - ig_ld_stack_bottom);
    for (size_t i = 0u; i < n; i++) {
        p[i] = IG_CRT0_STACK_PAINT;
    }
}

uint32_t ig_crt0_stack_used_bytes(void)
{
    const volatile uint32_t *p = ig_ld_stack_bottom;
    size_t n = (size_t)(ig_ld_stack_top - ig_ld_stack_bottom);
    size_t untouched = 0u;
    while ((untouched < n) && (p[untouched] == IG_CRT0_STACK_PAINT)) {
        untouched++;
    }
    return (uint32_t)((n - untouched) * sizeof(uint32_t));
}

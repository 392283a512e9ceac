/* ig_crt0: FPU enable, .data copy, .bss zero (see ig_crt0.h). */
#include "hal/stm32g4/ig_crt0.h"

#include <stddef.h>
#include <stdint.h>

/* System Control Block, CPACR (ARMv7-M ARM B3.2.20): CP10 bits 21:20 and
 * CP11 bits 23:22, 0b11 = full access. */
#define IG_SCB_CPACR_ADDR 0xE000ED88u
#define IG_CPACR_CP10_CP11_FULL ((uint32_t)0xFu << 20)
#define IG_WORD_BYTES ((uintptr_t)sizeof(uint32_t))
/* paint_stack leaves this many words below the live stack pointer alone:
 * its own frame */
#define IG_PAINT_GUARD_WORDS 64u

/* The only two places where addresses and integers are converted (the
 * linker symbols and the CPACR register are addresses, not C objects). */
static uintptr_t ld_addr(const uint32_t *sym)
{
    return (uintptr_t)sym; // cppcheck-suppress misra-c2012-11.4 ; a linker-defined address as an integer, for the arithmetic between two such addresses
}

static volatile uint32_t *word_at(uintptr_t addr)
{
    return (volatile uint32_t *)addr; // cppcheck-suppress misra-c2012-11.4 ; a fixed or linker-defined address (register, .data, .bss, stack region) accessed as words
}

void ig_crt0_init(void)
{
    *word_at(IG_SCB_CPACR_ADDR) |= IG_CPACR_CP10_CP11_FULL;
    __asm__ volatile("dsb\n\tisb" ::: "memory");

    /* Word loops through volatile pointers: GCC must not turn them into
     * memcpy/memset calls here (they would work, but start-up should not
     * depend on anything). The counts are bounded by the linker script. */
    volatile uint32_t *dst = word_at(ld_addr(&ig_ld_data_start));
    const volatile uint32_t *src = word_at(ld_addr(&ig_ld_data_load));
    size_t n = (ld_addr(&ig_ld_data_end) - ld_addr(&ig_ld_data_start)) / IG_WORD_BYTES;
    for (size_t i = 0u; i < n; i++) {
        dst[i] = src[i];
    }
    volatile uint32_t *bss = word_at(ld_addr(&ig_ld_bss_start));
    n = (ld_addr(&ig_ld_bss_end) - ld_addr(&ig_ld_bss_start)) / IG_WORD_BYTES;
    for (size_t i = 0u; i < n; i++) {
        bss[i] = 0u;
    }
}

static uintptr_t current_sp(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

void ig_crt0_paint_stack(void)
{
    uintptr_t bottom = ld_addr(&ig_ld_stack_bottom);
    volatile uint32_t *p = word_at(bottom);
    uintptr_t limit = current_sp() - (IG_PAINT_GUARD_WORDS * IG_WORD_BYTES);
    /* a stack pointer below the guard (an overflow already) paints nothing */
    size_t n = (limit > bottom) ? ((limit - bottom) / IG_WORD_BYTES) : 0u;
    for (size_t i = 0u; i < n; i++) {
        p[i] = IG_CRT0_STACK_PAINT;
    }
}

uint32_t ig_crt0_stack_used_bytes(void)
{
    uintptr_t bottom = ld_addr(&ig_ld_stack_bottom);
    const volatile uint32_t *p = word_at(bottom);
    size_t n = (ld_addr(&ig_ld_stack_top) - bottom) / IG_WORD_BYTES;
    size_t untouched = 0u;
    while ((untouched < n) && (p[untouched] == IG_CRT0_STACK_PAINT)) {
        untouched++;
    }
    return (uint32_t)((n - untouched) * sizeof(uint32_t));
}

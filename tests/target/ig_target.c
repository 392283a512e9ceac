/* ig_target: start-up, semihosting and the instruction counter of the qemu
 * test images (see ig_target.h). Cortex-M4F only. */
#include "tests/target/ig_target.h"

#include "hal/stm32g4/ig_crt0.h"

#include <stddef.h>
#include <stdint.h>

int main(void);

/* ---- semihosting (ARM IHI 0089: operation in r0, argument in r1, BKPT 0xAB
 * on M-profile) */
#define SH_SYS_WRITE0 0x04u
#define SH_SYS_EXIT_EXTENDED 0x20u
#define SH_ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void ig_target_puts(const char *s)
{
    (void)sh_call(SH_SYS_WRITE0, s);
}

void ig_target_exit(int status)
{
    /* SYS_EXIT_EXTENDED takes {reason, subcode}; qemu exits with subcode. */
    uint32_t block[2] = {SH_ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    for (;;) {
        (void)sh_call(SH_SYS_EXIT_EXTENDED, block);
    }
}

char *ig_target_fmt_u32(uint32_t v, char *buf)
{
    char tmp[11];
    uint32_t n = 0u;
    do {
        tmp[n] = (char)('0' + (v % 10u));
        n++;
        v /= 10u;
    } while ((v != 0u) && (n < 10u));
    for (uint32_t i = 0u; i < n; i++) {
        buf[i] = tmp[n - 1u - i];
    }
    buf[n] = '\0';
    return buf;
}

char *ig_target_fmt_hex32(uint32_t v, char *buf)
{
    static const char digits[] = "0123456789abcdef";
    buf[0] = '0';
    buf[1] = 'x';
    for (uint32_t i = 0u; i < 8u; i++) {
        buf[2u + i] = digits[(v >> (28u - (4u * i))) & 0xFu];
    }
    buf[10] = '\0';
    return buf;
}

void ig_target_put_kv_u32(const char *name, uint32_t value)
{
    char buf[12];
    ig_target_puts(name);
    ig_target_puts(" ");
    ig_target_puts(ig_target_fmt_u32(value, buf));
    ig_target_puts("\n");
}

/* ---- CMSDK APB timer 0 of the AN386 (Application Note AN386, memory map:
 * 0x40000000; CMSDK timer: CTRL +0 (bit 0 enable), VALUE +4 (down counter),
 * RELOAD +8), clocked by the 25 MHz system clock in qemu's mps2 model. */
#define TIMER0_CTRL (*(volatile uint32_t *)0x40000000u)
#define TIMER0_VALUE (*(volatile uint32_t *)0x40000004u)
#define TIMER0_RELOAD (*(volatile uint32_t *)0x40000008u)

static void timer_start(void)
{
    TIMER0_CTRL = 0u;
    TIMER0_RELOAD = 0xFFFFFFFFu;
    TIMER0_VALUE = 0xFFFFFFFFu;
    TIMER0_CTRL = 1u;
}

uint32_t ig_target_ticks(void)
{
    return 0xFFFFFFFFu - TIMER0_VALUE;
}

static void empty_fn(void *ctx)
{
    (void)ctx;
    __asm__ volatile("" ::: "memory");
}

/* noinline so the measured loop and the baseline loop are the same code */
__attribute__((noinline)) static uint32_t ticks_for(ig_target_fn fn, void *ctx, uint32_t reps)
{
    uint32_t t0 = ig_target_ticks();
    for (uint32_t i = 0u; i < reps; i++) {
        fn(ctx);
    }
    return ig_target_ticks() - t0;
}

uint32_t ig_target_count_instr(ig_target_fn fn, void *ctx, uint32_t reps)
{
    if (reps == 0u) {
        reps = 1u;
    }
    uint64_t t = (uint64_t)ticks_for(fn, ctx, reps) * IG_TARGET_INSTR_PER_TICK;
    uint64_t b = (uint64_t)ticks_for(empty_fn, NULL, reps) * IG_TARGET_INSTR_PER_TICK;
    uint64_t d = (t > b) ? (t - b) : 0u;
    return (uint32_t)((d + (reps / 2u)) / reps);
}

uint32_t ig_target_stack_used_bytes(void)
{
    return ig_crt0_stack_used_bytes();
}

/* ---- exceptions and start-up */
static void fault_handler(void)
{
    uint32_t ipsr;
    char buf[12];
    __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
    ig_target_puts("target: unexpected exception ");
    ig_target_puts(ig_target_fmt_u32(ipsr & 0x1FFu, buf));
    ig_target_puts("\n");
    ig_target_exit(3);
}

void ig_target_reset_handler(void);
void ig_target_reset_handler(void)
{
    ig_crt0_init();
    ig_crt0_paint_stack();
    timer_start();
    ig_target_exit(main());
}

typedef void (*ig_vector)(void);

/* Vector table (ARMv7-M ARM B1.5.3): initial SP, reset, NMI, HardFault,
 * MemManage, BusFault, UsageFault, 4 reserved, SVCall, DebugMonitor,
 * reserved, PendSV, SysTick, then 32 external interrupts (AN386 has 32). */
__attribute__((section(".vectors"), used)) static const ig_vector vector_table[16 + 32] = {
    [0] = (ig_vector)(uintptr_t)&ig_ld_stack_top,
    [1] = ig_target_reset_handler,
    [2] = fault_handler,  [3] = fault_handler,  [4] = fault_handler,  [5] = fault_handler,
    [6] = fault_handler,  [11] = fault_handler, [12] = fault_handler, [14] = fault_handler,
    [15] = fault_handler, [16] = fault_handler, [17] = fault_handler, [18] = fault_handler,
    [19] = fault_handler, [20] = fault_handler, [21] = fault_handler, [22] = fault_handler,
    [23] = fault_handler, [24] = fault_handler, [25] = fault_handler, [26] = fault_handler,
    [27] = fault_handler, [28] = fault_handler, [29] = fault_handler, [30] = fault_handler,
    [31] = fault_handler, [32] = fault_handler, [33] = fault_handler, [34] = fault_handler,
    [35] = fault_handler, [36] = fault_handler, [37] = fault_handler, [38] = fault_handler,
    [39] = fault_handler, [40] = fault_handler, [41] = fault_handler, [42] = fault_handler,
    [43] = fault_handler, [44] = fault_handler, [45] = fault_handler, [46] = fault_handler,
    [47] = fault_handler,
};

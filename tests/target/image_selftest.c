/* Self-test of the qemu test-image framework (tests/target): output, exit
 * status, FPU enabled, .data/.bss initialised, and the instruction counter
 * checked against code whose instruction count is known by construction
 * (a loop of N iterations whose body is a fixed instruction sequence, written
 * in assembly so the compiler cannot change it). Prints "N passed, N failed"
 * and exits with the number of failures. */
#include "tests/target/ig_target.h"

#include "models/core/ig_math.h"

#include <stdint.h>

static uint32_t passed;
static uint32_t failed;
static uint32_t data_word = 0x12345678u; /* .data */
static uint32_t bss_word;                /* .bss */

static void check(int ok, const char *what)
{
    ig_target_puts(ok ? "ok   " : "FAIL ");
    ig_target_puts(what);
    ig_target_puts("\n");
    if (ok) {
        passed++;
    } else {
        failed++;
    }
}

/* 1000 iterations of: 8 NOPs, SUBS, BNE = 10 instructions each, plus the
 * MOV before the loop: 10001 instructions per call (BX LR and the call
 * itself are in the baseline that ig_target_count_instr subtracts; the
 * baseline function is a single BX LR, so one instruction remains). */
static void known_10001(void *ctx)
{
    (void)ctx;
    __asm__ volatile("movw r0, #1000\n"
                     "1:\n\t"
                     "nop\n\tnop\n\tnop\n\tnop\n\tnop\n\tnop\n\tnop\n\tnop\n\t"
                     "subs r0, r0, #1\n\t"
                     "bne 1b\n"
                     :
                     :
                     : "r0", "cc");
}

static volatile float fp_in = 2.0f;

int main(void)
{
    char buf[12];
    check(data_word == 0x12345678u, ".data initialised from flash");
    check(bss_word == 0u, ".bss zeroed");
    /* a VSQRT.F32 would fault (UsageFault NOCP) if the FPU were off */
    float r = ig_sqrt_f(fp_in);
    check((r > 1.41421f) && (r < 1.41422f), "FPU enabled (sqrt 2 in single precision)");

    uint32_t n = ig_target_count_instr(known_10001, 0, 20u);
    ig_target_puts("counted instructions for a 10001-instruction routine: ");
    ig_target_puts(ig_target_fmt_u32(n, buf));
    ig_target_puts("\n");
    /* resolution 40/reps = 2 instructions, +1 for the difference of the
     * function bodies (see above) */
    check((n >= 9999u) && (n <= 10004u), "instruction counter within its resolution (-icount shift=0)");

    uint32_t t0 = ig_target_ticks();
    uint32_t t1 = ig_target_ticks();
    check(t1 >= t0, "timer monotonic");
    uint32_t stack = ig_target_stack_used_bytes();
    check((stack > 0u) && (stack < 4096u), "stack high-water mark measurable");

    ig_target_puts(ig_target_fmt_u32(passed, buf));
    ig_target_puts(" passed, ");
    ig_target_puts(ig_target_fmt_u32(failed, buf));
    ig_target_puts(" failed\n");
    return (int)failed;
}

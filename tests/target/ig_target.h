/* ig_target: what a qemu test image (Cortex-M4F, mps2-an386) can use.
 *
 * An image is one C program with `int main(void)`, built by the make macro
 * in tests/target/module.mk:
 *     $(eval $(call qemu_image,NAME,SOURCES))   -> build/target/NAME.elf
 * and run with tests/target/run_qemu.sh build/target/NAME.elf (its exit
 * status is main's return value; its output is what ig_target_puts wrote).
 * The start-up (vector table, FPU enable, .data/.bss, stack painting) is in
 * ig_target.c; faults print the exception number and exit with status 3.
 *
 * Output: ARM semihosting (SYS_WRITE0, SYS_EXIT_EXTENDED), "Semihosting for
 * AArch32 and AArch64", ARM IHI 0089 / ARM DUI 0471; qemu needs
 * -semihosting-config enable=on,target=native (run_qemu.sh passes it).
 *
 * Instruction counts: run_qemu.sh starts qemu with -icount shift=0, so the
 * virtual clock advances exactly 1 ns per executed instruction; the CMSDK
 * APB timer 0 of the AN386 (0x40000000, clocked at the board's 25 MHz
 * sysclk) therefore ticks once per 40 instructions. ig_target_count_instr()
 * runs the code under test `reps` times between two timer reads and
 * subtracts the same loop around an empty function, so the result is the
 * mean instruction count per call, with a resolution of 40/reps
 * instructions (+- one tick at each end). Under qemu without -icount the
 * figures are meaningless (and the image says so: see
 * ig_target_icount_plausible). qemu counts instructions, not cycles: a
 * Cortex-M4 needs 1 cycle for most, 2-3 for loads/stores in sequence, 14
 * for VDIV/VSQRT, more for branches (pipeline refill) and flash wait states;
 * cycles are roughly 1.2-1.6x the instruction count (our estimate, not a
 * measurement; docs/flashing.md). */
#ifndef IG_TARGET_H
#define IG_TARGET_H

#include <stdbool.h>
#include <stdint.h>

/* output (semihosting); the strings must be NUL terminated */
void ig_target_puts(const char *s);
/* "NAME VALUE\n" with VALUE in decimal */
void ig_target_put_kv_u32(const char *name, uint32_t value);
/* decimal / hexadecimal formatting into buf (>= 12 bytes); returns buf */
char *ig_target_fmt_u32(uint32_t v, char *buf);
char *ig_target_fmt_hex32(uint32_t v, char *buf);
/* ends the image with the exit status (SYS_EXIT_EXTENDED); never returns */
void ig_target_exit(int status) __attribute__((noreturn));

/* CMSDK timer 0 ticks since start-up (25 MHz; 40 instructions per tick
 * under -icount shift=0). Wraps after 2^32 ticks (171 s virtual). */
uint32_t ig_target_ticks(void);
#define IG_TARGET_INSTR_PER_TICK 40u

typedef void (*ig_target_fn)(void *ctx);
/* Mean instructions per call of fn(ctx) over reps calls (reps >= 1), the
 * call overhead subtracted; rounded to the nearest instruction. */
uint32_t ig_target_count_instr(ig_target_fn fn, void *ctx, uint32_t reps);

/* Stack high-water mark since start-up (the stack is painted before main). */
uint32_t ig_target_stack_used_bytes(void);

#endif

/* ig_vec: test vectors run twice, by the host (gcc, x86-64) and by the
 * Cortex-M4F image under qemu, with the same source; each result is printed
 * as one line "TAG INDEX f 0xBITS" (the IEEE 754 bits of a float) or
 * "TAG INDEX u 0xVALUE" (a uint32: status codes, checksums), so
 * tests/target/compare_vectors.py can compare them bit for bit.
 *
 * Why bit-exact is expected: both compilers run in ISO C mode (-std=c99),
 * where GCC defaults to -ffp-contract=off (GCC manual, -ffp-contract: "off"
 * is the default for ISO C), so no fused multiply-add is formed on either
 * side; both evaluate float in binary32 (FLT_EVAL_METHOD 0: SSE on x86-64,
 * the FPv4-SP unit on the M4F) with round-to-nearest-even; +,-,*,/ and sqrt
 * are correctly rounded on both. The remaining differences are NaN payloads
 * (compared as "NaN") and denormal handling (the M4F's FPSCR.FZ is 0 after
 * reset, so denormals are kept, as on the host). Freestanding. */
#ifndef IG_VEC_H
#define IG_VEC_H

#include <stdint.h>

/* The sink: host = stdout, target = semihosting. */
void ig_vec_write(const char *text);

void ig_vec_f32(const char *tag, uint32_t index, float v);
void ig_vec_u32(const char *tag, uint32_t index, uint32_t v);

/* Deterministic inputs: an integer LCG (Numerical Recipes' constants) mapped
 * to [lo, hi] through exact integer->float steps, so host and target see the
 * same floats. */
typedef struct {
    uint32_t s;
} ig_vec_rng;
uint32_t ig_vec_rng_u32(ig_vec_rng *r);
float ig_vec_rng_range(ig_vec_rng *r, float lo, float hi);

/* The suites; each prints its lines. ig_vec_run_all calls those built in
 * (IG_VEC_HAVE_RBD / IG_VEC_HAVE_MONITOR are set by tests/target/module.mk
 * when models/rbd and firmware/monitor are part of the build). */
void ig_vec_core(void);
void ig_vec_rbd(void);
void ig_vec_monitor(void);
void ig_vec_run_all(void);

#endif

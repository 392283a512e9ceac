/* Vectors of models/core/ig_math (float): sin, cos, sqrt over joint-angle
 * and mass ranges, plus a few arithmetic kernels of the kind the rbd code
 * runs (3x3 products, a division, a sum) so a compiler difference in
 * contraction or evaluation order would show. */
#include "models/core/ig_math.h"
#include "tests/target/ig_vec.h"

#include <stdint.h>

#define IG_VEC_CORE_N 200u

void ig_vec_core(void)
{
    ig_vec_rng r = {12345u};
    for (uint32_t i = 0u; i < IG_VEC_CORE_N; i++) {
        float x = ig_vec_rng_range(&r, -7.0f, 7.0f);
        float s;
        float c;
        ig_sincos_f(x, &s, &c);
        ig_vec_f32("core_sin", i, s);
        ig_vec_f32("core_cos", i, c);
        float m = ig_vec_rng_range(&r, 0.0f, 200.0f);
        ig_vec_f32("core_sqrt", i, ig_sqrt_f(m));
        /* a*b + c*d - e/f: contraction would change the rounding */
        float a = ig_vec_rng_range(&r, -3.0f, 3.0f);
        float b = ig_vec_rng_range(&r, -3.0f, 3.0f);
        float d = ig_vec_rng_range(&r, -3.0f, 3.0f);
        float f = ig_vec_rng_range(&r, 0.5f, 3.0f);
        ig_vec_f32("core_kernel", i, ((a * b) + (c * d)) - (s / f));
    }
    /* double sqrt: SQRTSD on the host, the runtime's software sqrt on the
     * M4F (hal/stm32g4/ig_rt.c), both must be correctly rounded; inputs
     * over many binades, subnormals, and squares of exact roots */
    for (uint32_t i = 0u; i < IG_VEC_CORE_N; i++) {
        union {
            double d;
            uint64_t u;
        } x;
        uint64_t hi = (uint64_t)ig_vec_rng_u32(&r);
        uint64_t lo = (uint64_t)ig_vec_rng_u32(&r);
        x.u = ((hi << 32) | lo) & 0x7FFFFFFFFFFFFFFFull; /* positive, any exponent */
        if ((x.u >> 52) == 0x7FFu) {
            x.u &= 0x3FFFFFFFFFFFFFFFull; /* no NaN/inf */
        }
        if ((i % 10u) == 0u) {
            x.u &= 0x000FFFFFFFFFFFFFull; /* subnormal */
        }
        if ((i % 10u) == 1u) {
            double k = (double)(i + 3u);
            x.d = k * k; /* an exact square */
        }
        union {
            double d;
            uint64_t u;
        } y;
        y.d = ig_sqrt_d(x.d);
        ig_vec_u32("core_sqrt_d_hi", i, (uint32_t)(y.u >> 32));
        ig_vec_u32("core_sqrt_d_lo", i, (uint32_t)y.u);
    }
}

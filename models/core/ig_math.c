/* ig_math: elementary functions without libm (templated: float and double).
 *
 * sin/cos: the argument is reduced by multiples of pi/2 with a two-part
 * (Cody-Waite) constant, then a Taylor polynomial on [-pi/4, pi/4]; its
 * truncation error there is below 5e-17 (the x^17/17! term), so the result
 * is as accurate as the type allows for the joint-angle range the monitor
 * uses (|x| < 1e4 rad). sqrt maps to the hardware instruction
 * (VSQRT.F32 on the Cortex-M4F, SQRTSS/SQRTSD on x86) because every build
 * uses -fno-math-errno; the freestanding symbol gate checks no libm call
 * remains. */
#include "models/core/ig_math.h"
#include "models/core/ig_real.h"

#include <stddef.h>
#include <stdint.h>

/* pi/2 split so that k * PIO2_HI is exact for the k that occur. */
#define PIO2_HI IG_R(1.5707963267341256)   /* first 33 bits of pi/2 */
#define PIO2_LO IG_R(6.077100506506192e-11) /* pi/2 - PIO2_HI */
#define TWO_OVER_PI IG_R(0.63661977236758134)

ig_real IG_SFX(ig_fabs)(ig_real x)
{
    return (x < IG_R(0.0)) ? -x : x;
}

ig_real IG_SFX(ig_fmin)(ig_real a, ig_real b)
{
    return (b < a) ? b : a;
}

ig_real IG_SFX(ig_fmax)(ig_real a, ig_real b)
{
    return (b > a) ? b : a;
}

bool IG_SFX(ig_isfinite)(ig_real x)
{
    /* NaN fails x == x; +-inf gives inf - inf = NaN. */
    ig_real d = x - x;
    return (x == x) && (d == IG_R(0.0));
}

#if defined(IG_REAL_DOUBLE)
/* ig_sqrt_soft_d: correctly rounded double sqrt in integer arithmetic, for
 * targets without a double-precision FPU (the Cortex-M4F has FPv4-SP only, so
 * __builtin_sqrt would become a call to libm's sqrt). Round to nearest, as
 * IEEE 754 requires of sqrt, so the target gives the same bits as the host's
 * SQRTSD (tests/unit/test_core_math.c compares them; tests/target/vec_core.c
 * compares host and target). Method: integer square root of the significand
 * scaled by 2^52, two radicand bits per step (53 fixed steps), then one
 * rounding step: with N = root^2 + rem, sqrt(N) >= root + 1/2 exactly when
 * rem > root (a tie is impossible for an integer N). */
double ig_sqrt_soft_d(double x)
{
    union {
        double d;
        uint64_t u;
    } v;
    v.d = x;
    uint64_t u = v.u;
    uint32_t biased = (uint32_t)((u >> 52) & 0x7FFu);
    uint64_t m = u & 0x000FFFFFFFFFFFFFULL;
    if ((biased == 0x7FFu) || (x == 0.0)) {
        return x; /* NaN, +inf, -inf handled below, +-0 */
    }
    if ((u >> 63) != 0u) {
        v.u = 0x7FF8000000000000ULL; /* sqrt of a negative number: NaN */
        return v.d;
    }
    int32_t e;
    if (biased == 0u) {
        /* subnormal: normalise so bit 52 is set */
        e = -1022;
        for (uint32_t i = 0u; (i < 52u) && ((m & (1ULL << 52)) == 0u); i++) {
            m <<= 1;
            e--;
        }
    } else {
        e = (int32_t)biased - 1023;
        m |= 1ULL << 52;
    }
    /* x = m * 2^(e - 52); make e even so the root's exponent is e / 2 */
    if ((e & 1) != 0) {
        m <<= 1;
        e--;
    }
    /* root = floor(sqrt(m * 2^52)), 53 bits; m fits in 54 bits */
    uint64_t rem = 0u;
    uint64_t root = 0u;
    for (uint32_t i = 0u; i < 53u; i++) {
        uint64_t pair = 0u;
        if (i < 27u) {
            pair = (m >> (52u - (2u * i))) & 3u;
        }
        rem = (rem << 2) | pair;
        uint64_t trial = (root << 2) | 1u;
        root <<= 1;
        if (rem >= trial) {
            rem -= trial;
            root |= 1u;
        }
    }
    if (rem > root) {
        root++;
    }
    int32_t re = e / 2;
    if (root == (1ULL << 53)) {
        root >>= 1;
        re++;
    }
    v.u = ((uint64_t)(uint32_t)(re + 1023) << 52) | (root & 0x000FFFFFFFFFFFFFULL);
    return v.d;
}
#endif

/* Single-precision FPU only (Cortex-M4F): no double sqrt instruction. */
#if defined(__arm__) && (!defined(__ARM_FP) || ((__ARM_FP & 8) == 0))
#define IG_NO_DOUBLE_SQRT_INSN 1
#endif

ig_real IG_SFX(ig_sqrt)(ig_real x)
{
    ig_real r = IG_R(0.0);
    if (x > IG_R(0.0)) {
#if defined(IG_REAL_DOUBLE) && defined(IG_NO_DOUBLE_SQRT_INSN)
        r = ig_sqrt_soft_d(x);
#elif defined(IG_REAL_DOUBLE)
        r = __builtin_sqrt(x);
#else
        r = __builtin_sqrtf(x);
#endif
    }
    return r;
}

/* Polynomials on |r| <= pi/4 (Horner form of the Taylor series). */
static ig_real sin_poly(ig_real r)
{
    ig_real r2 = r * r;
#if defined(IG_REAL_DOUBLE)
    ig_real p = IG_R(-7.6471637318198164759e-13);        /* -1/15! */
    p = p * r2 + IG_R(1.6059043836821614599e-10);        /* 1/13! */
    p = p * r2 + IG_R(-2.5052108385441718775e-8);        /* -1/11! */
    p = p * r2 + IG_R(2.7557319223985890653e-6);         /* 1/9! */
#else
    /* float: the r^11/11! term is below 2e-9 on |r| <= pi/4, far under the
     * float rounding (6e-8), so the series stops at r^9 (fewer M4F cycles). */
    ig_real p = IG_R(2.7557319223985890653e-6);          /* 1/9! */
#endif
    p = p * r2 + IG_R(-1.9841269841269841270e-4);        /* -1/7! */
    p = p * r2 + IG_R(8.3333333333333333333e-3);         /* 1/5! */
    p = p * r2 + IG_R(-1.6666666666666666667e-1);        /* -1/3! */
    return r + r * r2 * p;
}

static ig_real cos_poly(ig_real r)
{
    ig_real r2 = r * r;
#if defined(IG_REAL_DOUBLE)
    ig_real p = IG_R(4.7794773323873852974e-14);         /* 1/16! */
    p = p * r2 + IG_R(-1.1470745597729724714e-11);       /* -1/14! */
    p = p * r2 + IG_R(2.0876756987868098979e-9);         /* 1/12! */
    p = p * r2 + IG_R(-2.7557319223985890653e-7);        /* -1/10! */
#else
    /* float: the r^12/12! term is below 1e-10 on |r| <= pi/4 */
    ig_real p = IG_R(-2.7557319223985890653e-7);         /* -1/10! */
#endif
    p = p * r2 + IG_R(2.4801587301587301587e-5);         /* 1/8! */
    p = p * r2 + IG_R(-1.3888888888888888889e-3);        /* -1/6! */
    p = p * r2 + IG_R(4.1666666666666666667e-2);         /* 1/4! */
    p = p * r2 + IG_R(-0.5);
    return IG_R(1.0) + r2 * p;
}

void IG_SFX(ig_sincos)(ig_real x, ig_real *s, ig_real *c)
{
    ig_real sv = IG_R(0.0);
    ig_real cv = IG_R(1.0);
    if (IG_SFX(ig_isfinite)(x) && (IG_SFX(ig_fabs)(x) < IG_R(1.0e9))) {
        ig_real t = x * TWO_OVER_PI;
        int32_t k = (int32_t)((t >= IG_R(0.0)) ? (t + IG_R(0.5)) : (t - IG_R(0.5)));
        ig_real kr = (ig_real)k;
        ig_real r = (x - kr * PIO2_HI) - kr * PIO2_LO;
        ig_real sp = sin_poly(r);
        ig_real cp = cos_poly(r);
        switch ((uint32_t)k & 3u) {
        case 0u:
            sv = sp;
            cv = cp;
            break;
        case 1u:
            sv = cp;
            cv = -sp;
            break;
        case 2u:
            sv = -sp;
            cv = -cp;
            break;
        default:
            sv = -cp;
            cv = sp;
            break;
        }
    }
    if (s != NULL) {
        *s = sv;
    }
    if (c != NULL) {
        *c = cv;
    }
}

ig_real IG_SFX(ig_sin)(ig_real x)
{
    ig_real s;
    IG_SFX(ig_sincos)(x, &s, NULL);
    return s;
}

ig_real IG_SFX(ig_cos)(ig_real x)
{
    ig_real c;
    IG_SFX(ig_sincos)(x, NULL, &c);
    return c;
}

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

ig_real IG_SFX(ig_sqrt)(ig_real x)
{
    ig_real r = IG_R(0.0);
    if (x > IG_R(0.0)) {
#if defined(IG_REAL_DOUBLE)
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
    ig_real p = IG_R(-7.6471637318198164759e-13);        /* -1/15! */
    p = p * r2 + IG_R(1.6059043836821614599e-10);        /* 1/13! */
    p = p * r2 + IG_R(-2.5052108385441718775e-8);        /* -1/11! */
    p = p * r2 + IG_R(2.7557319223985890653e-6);         /* 1/9! */
    p = p * r2 + IG_R(-1.9841269841269841270e-4);        /* -1/7! */
    p = p * r2 + IG_R(8.3333333333333333333e-3);         /* 1/5! */
    p = p * r2 + IG_R(-1.6666666666666666667e-1);        /* -1/3! */
    return r + r * r2 * p;
}

static ig_real cos_poly(ig_real r)
{
    ig_real r2 = r * r;
    ig_real p = IG_R(4.7794773323873852974e-14);         /* 1/16! */
    p = p * r2 + IG_R(-1.1470745597729724714e-11);       /* -1/14! */
    p = p * r2 + IG_R(2.0876756987868098979e-9);         /* 1/12! */
    p = p * r2 + IG_R(-2.7557319223985890653e-7);        /* -1/10! */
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

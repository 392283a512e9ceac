/* ig_math: the few elementary functions the freestanding code needs, in
 * float (ig_*_f) and double (ig_*_d). No libm: the firmware links no libc.
 * Contracts are in ig_math_tmpl.h. */
#ifndef IG_MATH_H
#define IG_MATH_H

#include <stdbool.h>

#define IG_PI 3.14159265358979323846
#define IG_PI_F 3.14159265f

#define IG_TMPL_REAL float
#define IG_TMPL_SFX(n) n##_f
#include "models/core/ig_math_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

#define IG_TMPL_REAL double
#define IG_TMPL_SFX(n) n##_d
#include "models/core/ig_math_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

/* Correctly rounded double sqrt without an FPU instruction (integer
 * arithmetic, fixed 53 steps); what ig_sqrt_d uses on targets without a
 * double-precision FPU. Returns x for +-0, +inf and NaN, NaN for negatives. */
double ig_sqrt_soft_d(double x);

#endif

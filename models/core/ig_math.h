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

#endif

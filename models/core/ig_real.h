/* ig_real: one numeric source, two precisions.
 *
 * Templated sources (listed in FS_REAL_SRCS) are compiled twice: with
 * -DIG_REAL_FLOAT=1 (the firmware's single precision) and with
 * -DIG_REAL_DOUBLE=1 (the host's double precision). Inside such a source:
 *   ig_real        the scalar type
 *   IG_SFX(name)   name_f or name_d, so both versions link into one host binary
 *   IG_R(lit)      a literal of the right type: IG_R(0.5) is 0.5f or 0.5
 *
 * Public headers declare both versions by including their *_tmpl.h twice
 * (see models/core/ig_math.h for the pattern): they set IG_TMPL_REAL and
 * IG_TMPL_SFX before each include. Freestanding. */
#ifndef IG_REAL_H
#define IG_REAL_H

#if defined(IG_REAL_FLOAT) && defined(IG_REAL_DOUBLE)
#error "define only one of IG_REAL_FLOAT and IG_REAL_DOUBLE"
#endif

#if defined(IG_REAL_DOUBLE)
typedef double ig_real;
#define IG_SFX(name) name##_d
#define IG_R(lit) (lit)
#define IG_REAL_EPS 2.220446049250313e-16
#define IG_REAL_MAX 1.7976931348623157e308
#elif defined(IG_REAL_FLOAT)
typedef float ig_real;
#define IG_SFX(name) name##_f
#define IG_R(lit) (lit##f)
#define IG_REAL_EPS 1.1920929e-07f
#define IG_REAL_MAX 3.4028235e38f
#endif

#endif

/* Declarations of ig_math for one precision; included twice by ig_math.h.
 * Expects IG_TMPL_REAL (float/double) and IG_TMPL_SFX(name). No guard. */

/* sqrt(x) for x >= 0; returns 0 for x <= 0 or NaN (callers validate first). */
IG_TMPL_REAL IG_TMPL_SFX(ig_sqrt)(IG_TMPL_REAL x);
/* sin and cos with |error| <= 2 ulp-ish of the type for |x| <= 1e4 rad;
 * arguments beyond that are reduced with reduced accuracy (documented in
 * ig_math.c). Non-finite input returns 0. */
IG_TMPL_REAL IG_TMPL_SFX(ig_sin)(IG_TMPL_REAL x);
IG_TMPL_REAL IG_TMPL_SFX(ig_cos)(IG_TMPL_REAL x);
void IG_TMPL_SFX(ig_sincos)(IG_TMPL_REAL x, IG_TMPL_REAL *s, IG_TMPL_REAL *c);
IG_TMPL_REAL IG_TMPL_SFX(ig_fabs)(IG_TMPL_REAL x);
IG_TMPL_REAL IG_TMPL_SFX(ig_fmin)(IG_TMPL_REAL a, IG_TMPL_REAL b);
IG_TMPL_REAL IG_TMPL_SFX(ig_fmax)(IG_TMPL_REAL a, IG_TMPL_REAL b);
/* true when x is neither NaN nor infinite (no libc, no fast-math). */
bool IG_TMPL_SFX(ig_isfinite)(IG_TMPL_REAL x);

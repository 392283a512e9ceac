/* ig_injury: biomechanical injury criteria over uniformly sampled signals
 * (host, double). Each function is independent of the collision model, so
 * it can be checked against signals with a closed-form answer
 * (tests/unit/test_collision_injury.c) and reused on measured data.
 *
 * Common contract: x[0..n-1] sampled every dt_s seconds (dt_s > 0, finite),
 * n >= 1, pointers non-NULL, samples finite. Violations return IG_E_ARG /
 * IG_E_RANGE / IG_E_NONFINITE and leave the outputs untouched. Integrals use
 * the trapezoidal rule between samples (exact for piecewise-linear signals). */
#ifndef IG_INJURY_H
#define IG_INJURY_H

#include <stddef.h>

#include "models/core/ig_status.h"

/* Hybrid III 50th-percentile male VC constants: scale factor c_c = 1.3 and
 * chest depth l_c = D0 = 229 mm (SAE J1727 table, as reproduced in the
 * project's reference notes; the paper's eq. 2 leaves them to the dummy). */
#define IG_VC_SCALE_HYBRID3 1.3
#define IG_VC_DEPTH_HYBRID3_M 0.229

/* Largest sample value (peak force, CC: pass the deflection). */
ig_status ig_injury_peak(const double *x, size_t n, double *peak);
/* Largest value of -x (e.g. tension from a compression-positive axial force);
 * 0 if x never goes negative. */
ig_status ig_injury_peak_negative(const double *x, size_t n, double *peak);
/* Largest |x|. */
ig_status ig_injury_peak_abs(const double *x, size_t n, double *peak);

/* HIC (paper eq. 1): max over sample pairs i < j with (j - i) * dt <=
 * window_s of (t2 - t1) * (mean |a| over [t1, t2])^2.5, a in g, time in s.
 * Exact over all sample pairs (not a search heuristic): O(n * window/dt)
 * using prefix sums and maximising I^5 / T^3 (no pow, no sqrt in the loop).
 * window_s > 0 (36 ms for HIC36). i1/i2 may be NULL; else they get the
 * maximising samples (t1 = i1 * dt). All-zero input gives 0. */
ig_status ig_injury_hic(const double *a_g, size_t n, double dt_s, double window_s, double *hic, size_t *i1,
                        size_t *i2);

/* a3ms, the definition used throughout this project: the highest moving
 * average of |a| over a window of window_s (3 ms). The window must be a
 * whole number of sample intervals (|k*dt - window| <= 1e-6 * window, else
 * IG_E_RANGE). A signal shorter than the window gives its mean over the
 * whole record times (record / window) -- i.e. the integral over the window
 * with zero padding, which never exceeds the true value. */
ig_status ig_injury_a3ms(const double *a_g, size_t n, double dt_s, double window_s, double *a3ms);

/* The alternative a3ms reading: the highest level exceeded for a cumulative
 * window_s (the "3 ms clip" of FMVSS 208). Provided only to document why it
 * is not used (docs/model.md); O(n log n). */
ig_status ig_injury_a3ms_cumulative(const double *a_g, size_t n, double dt_s, double window_s, double *a_clip);

/* Viscous criterion (paper eq. 2): max over samples of
 * c_c * D'(t) * D(t) / l_c, counting compression (D > 0, D' > 0) only;
 * D in m. rate_m_s may be NULL: D' is then the central difference of D
 * (one-sided at the ends). Result >= 0 in m/s. */
ig_status ig_injury_vc(const double *defl_m, const double *rate_m_s, size_t n, double dt_s, double c_c,
                       double l_c_m, double *vc_m_s);

#endif

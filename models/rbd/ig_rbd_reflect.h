/* ig_rbd_reflect: every query on Lambda_v^-1 and on what the arm can bring
 * (freestanding, templated: _f float for the firmware, _d double for the
 * host; declarations and contracts in ig_rbd_reflect_tmpl.h, the
 * implementation in ig_rbd_reflect.c). The monitor calls these and keeps
 * speeds and forces only (issue 11's split).
 *
 * What is here:
 *  - quadratic forms of Lambda_v^-1 along a direction, the mass from one,
 *    the heaviest mass over the arc between two directions (closed form);
 *  - the velocities of a named point for two joint velocities at once;
 *  - the surface model: capsules (models/rbd/ig_surface.h) turned into the
 *    aligned link frames once, their ends per cycle, the link twists, and
 *    a bound on the speed of every point of a capsule's surface;
 *  - the energy bound: for a point on link k moving with v = J dq and
 *    u = v/|v|, Cauchy-Schwarz gives m_u |v|^2 <= E_k(dq), the least
 *    kinetic energy (times 2) of any joint motion with the same velocities
 *    of joints 0..k; E_k = sum_{i<=k} ((U^T dq)_i)^2 with M = U U^T, U
 *    upper (docs/monitor.md, "What the arm can bring"); and its growth
 *    within a window by the joint acceleration limits.
 *
 * One margin constant: IG_RBD_REFLECT_MARGIN_REL. The float versions
 * shrink quadratic forms of Lambda_v^-1 by it (and by
 * IG_RBD_FLOAT_ABS_MARGIN_PER_KG, ig_rbd.h) and inflate speeds and energy
 * roots by it, so a float result is never lighter or slower than the
 * double one (tested: tests/property/test_rbd_float_vs_double.c,
 * tests/unit/test_rbd_surface.c, tests/property/test_monitor_safety_*.c). */
#ifndef IG_RBD_REFLECT_H
#define IG_RBD_REFLECT_H

#include "models/core/ig_status.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_surface.h"

#include <stdbool.h>
#include <stdint.h>

/* The one relative margin of this module (float rounding of a form of
 * <= 7 products: a few ulp; 1e-3 is far above it and equals
 * IG_RBD_FLOAT_REL_MARGIN). */
#define IG_RBD_REFLECT_MARGIN_REL 1.0e-3

#define IG_TMPL_REAL float
#define IG_TMPL_SFX(n) n##_f
#include "models/rbd/ig_rbd_reflect_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

#define IG_TMPL_REAL double
#define IG_TMPL_SFX(n) n##_d
#include "models/rbd/ig_rbd_reflect_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

/* The offset off (in the URDF frame of joint `link`'s child link, or the
 * flange frame for IG_LINK_FLANGE) in the axis-aligned frame ig_rbd uses
 * for that link (flange: the last link's); *link_out receives the joint
 * index. d must be valid (ig_rbd_model_init accepted it) and link < n_joints
 * or IG_LINK_FLANGE. Init time, double. */
void ig_rbd_offset_to_aligned_d(const ig_robot_desc *d, uint8_t link, const double off[3], double out[3],
                                uint8_t *link_out);

#endif

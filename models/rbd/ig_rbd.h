/* ig_rbd: kinematics, joint-space mass matrix and reflected mass of a serial
 * arm (freestanding, no heap, templated: ig_rbd_*_f in float for the
 * firmware, ig_rbd_*_d in double for the host). Declarations and contracts
 * are in ig_rbd_tmpl.h; the implementation is models/rbd/ig_rbd.c.
 *
 * The quantity: the reflected (Cartesian) mass of a monitored point along a
 * unit direction u,
 *     m_u = 1 / (u^T Lambda_v^-1 u),   Lambda_v^-1 = J_v M(q)^-1 J_v^T,
 * and the full 3x3 reflected mass matrix M_c = (J_v M^-1 J_v^T)^-1
 * (Park, Song, Haddadin, Robotica, eq. 3; J_v the point's linear-velocity
 * Jacobian, M the link mass matrix plus the reflected rotor inertias).
 *
 * Near a singularity (u^T Lambda_v^-1 u -> 0) the reflected mass tends to
 * infinity. Results are then capped at IG_RBD_MASS_CAP_KG: the quadratic
 * form is floored at 1/IG_RBD_MASS_CAP_KG, so results stay finite and are
 * the heaviest value the code reports. Why this cap:
 *   - it lies 50x above the top of the safety map's mass grid (200 kg), so
 *     a capped value is always beyond the grid, where the map extrapolates
 *     toward lower speeds;
 *   - it is far above any reflected mass of the shipped arms away from a
 *     singular direction (their moving masses are below 18 kg; the largest
 *     reflected rotor inertia, the iiwa's 3.38 kg m^2, is 338 kg at 0.1 m);
 *   - 1/cap = 1e-4 1/kg stays two orders above the float rounding noise of
 *     the quadratic form (IG_RBD_FLOAT_ABS_MARGIN_PER_KG), so the cap, not
 *     noise, decides near singularities;
 *   - the speed a point can have along a direction whose reflected mass
 *     exceeds the cap is itself small: that direction is one where the
 *     Jacobian has a small singular value sigma, and |v_u| <= sigma |dq|.
 * A capped value can be lighter than the true (larger) one; the header of
 * each function says where that can happen.
 *
 * Float conservatism: the float versions shrink the quadratic form before
 * inverting it,
 *     q_safe = q * (1 - IG_RBD_FLOAT_REL_MARGIN) - IG_RBD_FLOAT_ABS_MARGIN_PER_KG,
 * so the float mass is never lighter than the double one as long as the
 * float rounding error of q stays within that bound. The bound is measured
 * and tested in tests/property/test_rbd_float_vs_double.c (10,000 random
 * configurations per shipped robot, and configurations near singularities);
 * the margins are set well above the worst error measured there. */
#ifndef IG_RBD_H
#define IG_RBD_H

#include "models/core/ig_status.h"
#include "models/rbd/ig_robot.h"

#include <stdbool.h>
#include <stdint.h>

/* Heaviest reflected mass reported (kg); see above. */
#define IG_RBD_MASS_CAP_KG 1.0e4
/* Float margins on the quadratic form u^T Lambda_v^-1 u (see above). */
#define IG_RBD_FLOAT_REL_MARGIN 1.0e-3
#define IG_RBD_FLOAT_ABS_MARGIN_PER_KG 1.0e-6
/* Largest payload mass accepted by ig_rbd_set_payload (kg): beyond any arm
 * this project ships (the Panda's rated payload is 3 kg, the iiwa 14's 14 kg,
 * the UR5e's 5 kg); a larger value is a typo, not a payload. */
#define IG_RBD_PAYLOAD_MAX_KG 100.0

#define IG_TMPL_REAL float
#define IG_TMPL_SFX(n) n##_f
#include "models/rbd/ig_rbd_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

#define IG_TMPL_REAL double
#define IG_TMPL_SFX(n) n##_d
#include "models/rbd/ig_rbd_tmpl.h"
#undef IG_TMPL_REAL
#undef IG_TMPL_SFX

/* Rotation matrix (row-major 3x3) of a URDF roll-pitch-yaw triple in rad,
 * R = Rz(yaw) Ry(pitch) Rx(roll): the convention of
 * ig_joint_desc.origin_rpy_rad and ig_robot_desc.flange_rpy_rad. It is the
 * very conversion the kinematics use (double, ig_sincos_d), exported so
 * that tools reading or writing descriptions (models/urdf) cannot drift from
 * it. Needs finite angles, validated by the caller (ig_sincos_d returns 0
 * for a non-finite one, which gives no rotation at all); accurate for
 * |angle| <= 1e4 rad (ig_math.h). No float twin: descriptions are double. */
void ig_rbd_rpy_to_rot_d(const double rpy_rad[3], double r[9]);

#endif

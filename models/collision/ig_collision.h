/* ig_collision: the robot-human collision model of Park, Song, Haddadin,
 * "Collision analysis and safety evaluation using a collision model for the
 * frontal robot-human impact", Robotica (below "the paper").
 *
 * Host only, double precision, re-entrant (no global state: every run
 * works on the caller's parameters and its own stack), deterministic
 * (fixed-step RK4, same inputs -> bit-identical outputs). The step is fixed
 * for a run and chosen before it from the stiffest active element of that
 * case (ig_collision_step_s; docs/model.md, "Integrator").
 *
 * The model (paper Sec. 3.1-3.2, 4.1; details and every assumption with its
 * sensitivity in docs/model.md):
 *   robot : one reflected mass on a horizontal line (eq. 3, 6), driven by a
 *           PD law that tracks a reference moving at the commanded speed
 *           toward x = +0.25 m (Sec. 4.1, eq. 10);
 *   human : seated 50th-percentile Hybrid III in the sagittal plane, 5 DOF:
 *           torso about the H-point, neck about C7, head about the O.C.
 *           (rotary springs/dampers at C7 and O.C., eq. 4), sternum and
 *           Maxwell-node translations (modified Lobdell chest, eq. 5);
 *   contact: Hooke spring between the robot's sphere and the body site
 *           (eq. 7-8), generalised forces by the site Jacobian (eq. 9-12).
 * Unconstrained ("free") human: the body moves; no reaction control (Sec.
 * 4.1). Constrained ("clamped") human: head, neck and torso fixed
 * (theta_h1 = 90 deg, theta_h2 = theta_h3 = 0), the chest still deflects; the
 * robot is stopped in category 0 once the contact is detected.
 *
 * Units: SI unless the name says otherwise (_mm, _g = multiples of 9.81 m/s^2,
 * _deg). */
#ifndef IG_COLLISION_H
#define IG_COLLISION_H

#include <stdbool.h>
#include <stddef.h>

#include "models/core/ig_body.h"
#include "models/core/ig_status.h"

/* Model version, printed in generated tables and by ig-sim. Bump when a
 * default parameter or the equations change. */
#define IG_COLLISION_MODEL_VERSION "psh-6dof-1.1"

/* Limits on the inputs of ig_collision_simulate (the contract): */
#define IG_COLLISION_MASS_MIN_KG 0.05    /* below: not a robot */
#define IG_COLLISION_MASS_MAX_KG 2000.0  /* above: absurd for a reflected mass */
#define IG_COLLISION_SPEED_MAX_M_S 10.0  /* the brief's physical bound */

/* Per contact site (paper Sec. 3.2, 4.1). */
typedef struct {
    double stiffness_N_m;   /* k_c of eq. 7 */
    double lever_m;         /* distance of the contact point from its joint along the link axis
                             * (O.C. for head sites, C7 for the larynx, H-point for the chest) */
    double normal_tilt_deg; /* contact normal below the horizontal at the initial posture
                             * (local surface inclination; > 0: force points down, into the neck) */
    double radius_sum_m;    /* R_e + R_i of eq. 7 (sets the contact geometry, not the force law) */
} ig_collision_site;

/* Every model parameter, with its source in ig_collision_params_default's
 * definition (models/collision/ig_collision_params.c) and docs/model.md. */
typedef struct {
    /* human, Hybrid III 50th male seated (paper Sec. 3.1, ref. 25) */
    double torso_mass_kg;          /* m_h1 */
    double torso_length_m;         /* l_h1, H-point -> C7 */
    double torso_com_m;            /* l_hc1 (paper: not given) */
    double torso_inertia_hip_kgm2; /* about the H-point (paper: not given) */
    double neck_mass_kg;           /* m_h2 */
    double neck_length_m;          /* l_h2, C7 -> O.C. */
    double neck_com_m;             /* l_hc2 (paper: not given) */
    double neck_inertia_kgm2;      /* I_h2 about its COM */
    double head_mass_kg;           /* m_h3 */
    double head_com_m;             /* l_hc3, from the O.C. along the head axis */
    double head_inertia_kgm2;      /* I_h3 about its COM */
    /* rotary neck joints at C7 and O.C. (eq. 4): angle >= 0 is flexion (head forward) */
    double neck_k_flexion_Nm_rad;
    double neck_k_extension_Nm_rad;
    double neck_c_flexion_Nms_rad;
    double neck_c_extension_Nms_rad;
    bool neck_switch_on_velocity;  /* false (default): switch on the angle's sign; true: eq. 4 as printed */
    double hip_k_Nm_rad;           /* hip stiffness (paper: none) */
    double hip_c_Nms_rad;          /* hip damping (paper: none) */
    /* modified Lobdell chest (eq. 5) */
    double sternum_mass_kg;        /* m_h4 (paper: not given) */
    double node_mass_kg;           /* m_h5, Maxwell node (paper: "small") */
    double chest_kr_low_N_m;       /* k_r below the knee */
    double chest_kr_high_N_m;      /* k_r above the knee (bilinear: force continuous at the knee) */
    double chest_kr_knee_m;        /* 38 mm */
    double chest_cb_compress_Ns_m; /* c_b while the deflection grows */
    double chest_cb_recover_Ns_m;  /* c_b while it shrinks */
    double chest_kve_N_m;          /* k_ve */
    double chest_cve_Ns_m;         /* c_ve */
    double chest_accel_lever_m;    /* where the chest (spine) accelerometer sits, from the H-point */
    double gravity_m_s2;           /* 0 switches gravity off */
    /* contact sites, indexed by ig_region */
    ig_collision_site site[IG_REGION_COUNT];
    double contact_hc_damping_s_m; /* lambda of a Hunt-Crossley-like contact k delta (1 + lambda delta');
                                    * 0 (default): Hooke's law, the paper's eq. 7 (hypothesis tests only) */
    /* robot drive and stop (paper Sec. 3.2 eq. 10, Sec. 4.1) */
    double approach_distance_m;    /* contact at x = -0.30 m, target +0.25 m: 0.55 m */
    double drive_bandwidth_rad_s;  /* PD: k_p = m w^2, k_d = 2 zeta m w (gains scale with the mass) */
    double drive_damping_ratio;
    double drive_force_max_N;      /* drive saturation (0: none) */
    double detect_force_N;         /* clamped case: contact detected when the force exceeds this ... */
    double detect_delay_s;         /* ... plus this delay; then drive off and brake on (stop cat. 0) */
    double brake_decel_m_s2;       /* brake: Coulomb force m * this, opposing the robot's motion */
    /* integration and evaluation */
    double step_s;                 /* largest fixed RK4 step, (0, 1e-3] s: a run uses the largest step
                                    * <= this that resolves its stiffest active element and divides
                                    * 3 ms (ig_collision_step_s); halving it halves that step */
    double max_duration_s;         /* hard cap on simulated time after first contact */
    double settle_time_s;          /* after separation, keep simulating at least this long ... */
    double settle_rel;             /* ... and until neck moment and chest deflection fall below this
                                    * fraction of their peaks; a new contact also ends the run */
} ig_collision_params;

/* Fills p with the documented defaults (docs/model.md, "Parameters"). */
void ig_collision_params_default(ig_collision_params *p);

/* Checks p: every value finite, masses/lengths/stiffnesses > 0, damping >= 0,
 * step_s <= 1e-3 s. IG_E_NONFINITE / IG_E_RANGE. */
ig_status ig_collision_params_validate(const ig_collision_params *p);

/* Injury indices of one collision, evaluated over the primary impact
 * (first touch to separation, plus the free response until it decays or the
 * robot touches again). Forces in N (magnitudes), moments in Nm, deflection
 * in mm, accelerations in g. Indices a case cannot produce are 0 (e.g. neck
 * loads of a clamped human, chest indices of a head impact).
 * Peaks are taken over the samples (one per step), the window's end points
 * (separation, the next touch, the end of the free response: integrated to
 * the exact instant) and, for the contact force and the deflection, the
 * cubic Hermite peak between two samples (their rates are known), so they
 * do not depend on where the samples fall. HIC and the a3ms are computed on
 * the samples (step = 3 ms / k). */
typedef struct {
    double peak_force_N;        /* max contact force (eq. 7) */
    double hic36;               /* eq. 1, window <= 36 ms */
    double a3ms_head_g;         /* highest 3 ms moving average of |a_head| (at the head COM) */
    double a_max_head_g;        /* peak |a_head| */
    double neck_compression_N;  /* upper neck (O.C.) axial force, compression, incl. the head's weight */
    double neck_tension_N;      /* upper neck axial force, tension */
    double neck_shear_N;        /* upper neck shear, |max| */
    double neck_moment_Nm;      /* max(|flexion|, |extension|) at the O.C. */
    double neck_flexion_Nm;     /* peak flexion moment at the O.C. (>= 0) */
    double neck_extension_Nm;   /* peak extension moment at the O.C. (>= 0) */
    double chest_deflection_mm; /* CC: max sternum deflection */
    double vc_m_s;              /* eq. 2, c_c = 1.3, l_c = 0.229 m (Hybrid III, SAE J1727) */
    double a3ms_chest_g;        /* highest 3 ms moving average of the spine acceleration */
    double contact_duration_s;  /* first touch to first separation */
} ig_injury_indices;

/* One sample of a trace. */
typedef struct {
    double t_s;                 /* from first contact (negative before) */
    double robot_pos_m;         /* robot sphere front, x = -0.30 m at first touch */
    double robot_vel_m_s;
    double force_N;             /* contact force magnitude */
    double head_acc_g;
    double chest_acc_g;
    double chest_deflection_mm;
    double neck_axial_N;        /* > 0 compression */
    double neck_shear_N;
    double neck_moment_Nm;      /* > 0 flexion */
} ig_collision_sample;

/* Caller-owned trace buffer: samples[capacity], filled every
 * sample_every-th step (0 or 1: every step; the step is the run's,
 * ig_collision_step_s). count is set by the run; truncated is true if more
 * samples were produced than fit. */
typedef struct {
    ig_collision_sample *samples;
    size_t capacity;
    size_t count;
    unsigned sample_every;
    bool truncated;
} ig_collision_trace;

/* Simulates one collision of a robot with reflected mass mass_kg moving at
 * speed_m_s into the given site, human free or clamped.
 * Needs: p valid (NULL: the defaults), site < IG_REGION_COUNT, contact <
 * IG_CONTACT_COUNT, out != NULL; mass in [IG_COLLISION_MASS_MIN_KG,
 * IG_COLLISION_MASS_MAX_KG], speed in [0, IG_COLLISION_SPEED_MAX_M_S].
 * Returns IG_E_ARG (NULL out, bad enum), IG_E_NONFINITE (NaN/inf input),
 * IG_E_RANGE (mass <= 0 or out of range, speed < 0 or > 10 m/s), the
 * params' own error, or IG_OK with *out filled. Nothing is simulated
 * unless every input is valid. speed 0 gives all-zero contact indices
 * (neck compression keeps the head's weight). Cost: a few hundred RK4 steps
 * (about 0.1-0.4 ms on the project's 2-core machine, make bench). */
ig_status ig_collision_simulate(const ig_collision_params *p, ig_region site, double mass_kg, double speed_m_s,
                                ig_contact_case contact, ig_injury_indices *out, ig_collision_trace *trace_or_NULL);

/* The fixed step (s) ig_collision_simulate uses for this case (it does not
 * depend on the speed): the largest step <= p->step_s that divides 3 ms and
 * keeps h * omega <= 0.08 for the contact and joint springs, <= 0.3 for the
 * chest's heavily damped ones, and h * c / m <= 1 for the first-order
 * elements (docs/model.md, "Integrator"). Needs what ig_collision_simulate
 * needs (p NULL: the defaults); errors as it, IG_E_ARG for NULL step_s. */
ig_status ig_collision_step_s(const ig_collision_params *p, ig_region site, double mass_kg, ig_contact_case contact,
                              double *step_s);

/* Largest speed (m/s) known to keep the peak contact force <= force_limit_N
 * and, for the chest, the deflection <= deflection_limit_mm (pass <= 0 to
 * ignore a limit; at least one must be > 0), found by bisection on
 * [0, IG_COLLISION_SPEED_MAX_M_S] to within 1e-4 m/s. Returns the lower end
 * of the final bracket: the model at *v_max_m_s is within the limits, so the
 * answer errs low (safe side) by at most 1e-4 m/s, assuming the indices grow
 * with speed (they do in this model; tests/property checks it). If even 10
 * m/s is safe, returns 10. Errors as ig_collision_simulate, plus IG_E_RANGE
 * for no positive limit. */
ig_status ig_collision_max_safe_speed(const ig_collision_params *p, ig_region site, ig_contact_case c,
                                      double mass_kg, double force_limit_N, double deflection_limit_mm,
                                      double *v_max_m_s);

/* The canonical region name (ig_region_name): "frontal", "nasal", "larynx",
 * "chest"; "none" for an invalid site. */
const char *ig_collision_site_name(ig_region site);

#endif

/* Internal helpers shared by the monitor's sources (not a public API).
 * Freestanding. */
#ifndef IG_MONITOR_INTERNAL_H
#define IG_MONITOR_INTERNAL_H

#include "firmware/monitor/ig_monitor.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Relative margin on point speeds computed in float: J*dq in float departs
 * from the double value by a few ulp times the number of terms (<= 7
 * products of terms <= ~10 in magnitude); 1e-4 covers that with a wide
 * margin and is tested against the double computation
 * (tests/property/test_monitor_safety.c). Errs low: alpha is reduced. */
#define IG_MONITOR_SPEED_MARGIN_REL 1.0e-4f

/* Reflected masses, energy roots and capsule speeds carry rbd's one margin
 * constant (IG_RBD_REFLECT_MARGIN_REL, models/rbd/ig_rbd_reflect.h). */

/* Allowed speed reported for a point no guarded region applies to. */
#define IG_MONITOR_V_UNLIMITED_M_S 100.0f

void ig_monitor_zero_bytes(void *p, size_t n);

/* ig_fabs_f, ig_fmin_f, ig_fmax_f and ig_isfinite_f (models/core/ig_math.h)
 * with the same definitions, inlined: the step evaluates them per joint and
 * per region many times a cycle, and on the MCU a call costs more than the
 * operation. */
static inline float ig_mon_abs(float x)
{
    return (x < 0.0f) ? -x : x;
}

static inline float ig_mon_min(float a, float b)
{
    return (b < a) ? b : a;
}

static inline float ig_mon_max(float a, float b)
{
    return (b > a) ? b : a;
}

static inline bool ig_mon_finite(float x)
{
    /* NaN fails x == x; +-inf gives inf - inf = NaN */
    const float d = x - x;
    return (x == x) && (d == 0.0f);
}

/* Per-point evaluation (ig_monitor_limit.c). */
typedef struct {
    float v_meas_m_s[3];
    float v_cmd_m_s[3];
    float speed_meas_m_s;
    float speed_cmd_m_s;
    float mass_kg;        /* mass used */
    uint32_t mass_index;  /* first mass of the monitor's grid at or above it (IG_MONITOR_MASS_GRID: beyond) */
    float allowance_m_s;
    float v_allowed_m_s;  /* min over active regions and guarded contacts */
    float v_region_m_s[IG_REGION_COUNT];
    uint8_t binding_contact[IG_REGION_COUNT]; /* contact case giving v_region */
    int8_t limiting_region;
    uint8_t region_active_mask;
    uint8_t fast_end;     /* capsules: 0 = end a, 1 = end b moves faster (command) */
    float alpha;
} ig_monitor_point_eval;

/* What one cycle shares between every point and capsule: link twists and
 * energy roots of the measured and commanded motion (models/rbd), the
 * energy root the joint acceleration limits can add within the window,
 * the allowance and the heaviest mass the basis has data for. */
typedef struct {
    ig_rbd_twists_f t_meas;
    ig_rbd_twists_f t_cmd;
    float root_meas[IG_MAX_JOINTS];
    float root_cmd[IG_MAX_JOINTS];
    float root_acc[IG_MAX_JOINTS];
    float window_s;
    float allowance_m_s;
    float m_max_kg;
    float w_norm_meas[IG_MAX_JOINTS]; /* |w| of each link's twist */
    float w_norm_cmd[IG_MAX_JOINTS];
} ig_monitor_cycle;

/* Fills cy for the current rbd state (s->rbd valid). */
void ig_monitor_prepare_cycle(const ig_monitor_state *s, const float dq_meas[IG_MAX_JOINTS],
                              const float dq_cmd[IG_MAX_JOINTS], ig_monitor_cycle *cy);

/* Evaluates named point p of the current rbd state for the measured
 * velocity dq_meas and the command dq_cmd: mass = the lighter of the
 * directional bound (command, measured, the arc between, or the worst
 * direction) and the energy bound (docs/monitor.md). */
void ig_monitor_eval_point(const ig_monitor_state *s, const ig_monitor_cycle *cy, uint8_t p,
                           const float dq_meas[IG_MAX_JOINTS], const float dq_cmd[IG_MAX_JOINTS],
                           ig_monitor_point_eval *e);

/* Evaluates capsule c of the surface: speed bounds over its surface and the
 * energy bound of its link. */
void ig_monitor_eval_capsule(const ig_monitor_state *s, const ig_monitor_cycle *cy, uint8_t c,
                             ig_monitor_point_eval *e);

/* Allowed impact speed for mass m and region r over the guarded contact
 * cases, by the configured basis (errs low). */
float ig_monitor_allowed_speed(const ig_monitor_config *cfg, ig_region r, float mass_kg);

/* Fills s->grid_* from s->cfg (init time; needs a validated map). */
void ig_monitor_precompute_grid(ig_monitor_state *s);

/* The allowed speed of region r for mass m from the precomputed grid
 * (paper model) and/or the ISO closed form, by the configured basis;
 * min over the guarded contact cases. Fixed cost. Errs low. */
float ig_monitor_allowed_speed_fast(const ig_monitor_state *s, ig_region r, float mass_kg, uint8_t *binding_contact);

/* Predicted force (binding basis, see ig_monitor.h) of region r at mass m
 * and speed v over the guarded contact cases; *limit_N receives the limit
 * it compares with. Errs high. */
float ig_monitor_predicted_force(const ig_monitor_config *cfg, ig_region r, float mass_kg, float speed_m_s,
                                 float *limit_N);

/* The outputs' predicted force and its limit of every region for point
 * evaluation e at speed_m_s: for each guarded region the value
 * ig_monitor_predicted_force_case gives for e->binding_contact[r] and
 * e->mass_kg (with the MAP basis computed from e->mass_index with the same
 * operations as ig_safety_map_force_upper, so the same value: tested),
 * 0 and 0 for unguarded regions. Errs high. */
void ig_monitor_point_forces(const ig_monitor_state *s, const ig_monitor_point_eval *e, float speed_m_s,
                             float force_N[IG_REGION_COUNT], float limit_N[IG_REGION_COUNT]);

/* The same for one contact case only (the outputs' binding case). */
float ig_monitor_predicted_force_case(const ig_monitor_config *cfg, ig_region r, ig_contact_case c, float mass_kg,
                                      float speed_m_s, float *limit_N);

/* The heaviest reflected mass over the directions of the plane arc between
 * unit vectors u1 and u2 (the shorter arc: the directions a linear
 * transition from one velocity to the other passes through), given
 * Lambda_v^-1 as ig_rbd_state stores it (xx yy zz xy xz yz, 1/kg).
 * Inflated by IG_RBD_REFLECT_MARGIN_REL, floored/capped at
 * IG_RBD_MASS_CAP_KG. Exposed for the tests. */
float ig_monitor_arc_mass_kg(const float lambda_inv[6], const float u1[3], const float u2[3]);

#endif

/* ig_audit_speed: allowed impact speed against reflected mass, computed
 * independently of the firmware (host, double precision).
 *
 * Paper basis: the full collision model (models/collision,
 * ig_collision_simulate), with the configured tolerances divided by the
 * model-uncertainty factor (as the firmware divides them before its table
 * lookup, firmware/monitor/ig_monitor_limit.c; the factor's derivation is
 * in docs/model.md). ISO basis: ISO/TS 15066 Annex A (models/iso15066,
 * double), no uncertainty factor (the firmware applies none to it).
 *
 * The allowed speed of a region at a mass is the minimum over the guarded
 * contact cases (free and clamped human); of a point, the minimum over its
 * guarded regions.
 *
 * The fine curve: the paper model's allowed speed is precomputed on a
 * log-spaced mass grid anchored at IG_AUDIT_CURVE_ANCHOR_KG * ratio^k, so
 * every run that uses the same ratio evaluates the same grid masses. A
 * query at mass m uses the grid mass at or above m (the "upper corner"):
 * the model's allowed speed does not increase with mass (its forces grow
 * with mass; the running minimum below makes the stored curve
 * non-increasing even where the model's search jitters), so this errs
 * toward the lower speed. Masses above the model's range
 * (IG_COLLISION_MASS_MAX_KG) get 0: not assessable, so no speed allowed.
 * ig_audit_curve_speed_upper_bound gives the grid mass at or below m (the
 * raw value, before the running minimum): with the same monotonicity it
 * bounds the true value from above, which lets the log audit tell a clear
 * violation from one that needs the exact model. */
#ifndef IG_AUDIT_SPEED_H
#define IG_AUDIT_SPEED_H

#include <stdbool.h>
#include <math.h>
#include <stddef.h>

#include "models/collision/ig_collision.h"
#include "models/core/ig_body.h"
#include "models/core/ig_status.h"

#define IG_AUDIT_CURVE_ANCHOR_KG 1.0
#define IG_AUDIT_CURVE_RATIO_DEFAULT 1.05
#define IG_AUDIT_CURVE_MAX_POINTS 4096u
/* the speed search's resolution (the same as ig_collision_max_safe_speed) */
#define IG_AUDIT_SPEED_TOL_M_S 1.0e-4
/* double infinity and NaN (INFINITY and NAN are float constants) */
#define IG_AUDIT_INF ((double)INFINITY)

typedef enum {
    IG_AUDIT_MODEL_PAPER = 0,
    IG_AUDIT_MODEL_ISO = 1,
    IG_AUDIT_MODEL_COUNT = 2
} ig_audit_model;

/* The limits both audits apply (from the monitor's configuration). */
typedef struct {
    ig_collision_params params;                  /* the collision model's parameters */
    bool region_guarded[IG_REGION_COUNT];
    bool contact_guarded[IG_CONTACT_COUNT];
    double force_limit_N[IG_REGION_COUNT];       /* tolerances (paper basis) */
    double deflection_limit_mm;                  /* chest compression tolerance */
    double uncertainty_factor;                   /* >= 1, paper basis only */
} ig_audit_limits;

/* The monitor's defaults: nasal, larynx, chest guarded; both contact
 * cases; tolerances of models/core/ig_body.h;
 * IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT; the collision model's defaults. */
void ig_audit_limits_default(ig_audit_limits *L);

/* Largest speed (m/s) at which the full model's peak force stays within
 * force_limit_N/uncertainty and, for the chest, the deflection within
 * deflection_limit_mm/uncertainty, for one region and contact case.
 * Bracketed regula falsi (Illinois) with bisection safeguard on
 * [0, IG_COLLISION_SPEED_MAX_M_S] to IG_AUDIT_SPEED_TOL_M_S; returns the
 * low end of the final bracket (the model is within the limits there: errs
 * low). hint_hi_m_s > 0 is a speed believed unsafe (e.g. the answer at a
 * lighter mass plus a step) that narrows the first bracket; it is checked,
 * never trusted. Errors of ig_collision_simulate are passed on. */
ig_status ig_audit_paper_speed(const ig_audit_limits *L, ig_region r, ig_contact_case c, double mass_kg,
                               double hint_hi_m_s, double *v_m_s, unsigned *n_sims);

/* ISO/TS 15066 Annex A (ig_iso15066_max_safe_speed_d). */
ig_status ig_audit_iso_speed(ig_region r, ig_contact_case c, double mass_kg, double *v_m_s);

/* Minimum over the guarded contact cases, exact (no curve): paper model by
 * ig_collision_max_safe_speed (the collision module's own search), ISO by
 * the closed form. 0 for masses above the model's range. */
ig_status ig_audit_region_speed_exact(const ig_audit_limits *L, ig_audit_model model, ig_region r, double mass_kg,
                                      double *v_m_s);

typedef void (*ig_audit_progress_fn)(void *ctx, size_t done, size_t total);

typedef struct {
    size_t n;                     /* grid masses */
    double ratio;
    double mass_kg[IG_AUDIT_CURVE_MAX_POINTS];
    /* per region and contact case: raw search result, and the running
     * minimum over lighter masses (what queries use) */
    double v_raw[IG_REGION_COUNT][IG_CONTACT_COUNT][IG_AUDIT_CURVE_MAX_POINTS];
    double v_mono[IG_REGION_COUNT][IG_CONTACT_COUNT][IG_AUDIT_CURVE_MAX_POINTS];
    bool built[IG_REGION_COUNT];  /* regions computed (the guarded ones) */
    unsigned long n_sims;         /* model runs it took */
} ig_audit_curve;

/* Builds the curve of the guarded regions for masses covering [m_lo, m_hi]
 * (clipped to the model's range: the first grid mass at or below m_lo,
 * the last at or above m_hi), ratio > 1 (e.g. 1.05), on `threads` threads
 * (1..8). progress may be NULL. IG_E_RANGE for a bad range or more than
 * IG_AUDIT_CURVE_MAX_POINTS masses; model errors passed on. The struct is
 * large: allocate it. */
ig_status ig_audit_curve_build(ig_audit_curve *c, const ig_audit_limits *L, double m_lo, double m_hi, double ratio,
                               int threads, ig_audit_progress_fn progress, void *progress_ctx);

/* Allowed speed of region r (min over guarded contact cases) at the grid
 * mass at or above mass_kg: a conservative (low) value. 0 when mass_kg is
 * above the grid or not finite/positive; the grid's first value when below
 * it (the allowed speed only grows toward lighter masses). *grid_mass_kg
 * (may be NULL) gets the grid mass used (0 if none). */
double ig_audit_curve_speed(const ig_audit_curve *c, const ig_audit_limits *L, ig_region r, double mass_kg,
                            double *grid_mass_kg);

/* The raw value at the grid mass at or below mass_kg (an upper bound of the
 * true allowed speed); +infinity when below the grid, 0 above the model's
 * range. */
double ig_audit_curve_speed_upper_bound(const ig_audit_curve *c, const ig_audit_limits *L, ig_region r,
                                        double mass_kg);

/* Name for reports: "paper" / "iso". */
const char *ig_audit_model_name(ig_audit_model m);

#endif

/* ig_monitor, per monitored point: velocity, reflected mass, allowed speed
 * per region, the point's own scale factor, and the predicted forces.
 * Freestanding, float. Every approximation errs toward lower speed. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"

#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"
#include "models/iso15066/ig_iso15066.h"

#include <float.h>

void ig_monitor_zero_bytes(void *p, size_t n)
{
    /* byte access to any object is the purpose of this helper */
    // cppcheck-suppress misra-c2012-11.5 ; void* to a byte pointer: the one way to clear any object without libc
    unsigned char *b = (unsigned char *)p;
    for (size_t i = 0u; i < n; i++) {
        b[i] = 0u;
    }
}

static inline float quad_form(const float a[6], const float u[3])
{
    /* u^T A u with A stored as xx yy zz xy xz yz */
    return (a[0] * u[0] * u[0]) + (a[1] * u[1] * u[1]) + (a[2] * u[2] * u[2]) +
           (2.0f * ((a[3] * u[0] * u[1]) + (a[4] * u[0] * u[2]) + (a[5] * u[1] * u[2])));
}

static inline float bilinear(const float a[6], const float u[3], const float w[3])
{
    return (a[0] * u[0] * w[0]) + (a[1] * u[1] * w[1]) + (a[2] * u[2] * w[2]) +
           (a[3] * ((u[0] * w[1]) + (u[1] * w[0]))) + (a[4] * ((u[0] * w[2]) + (u[2] * w[0]))) +
           (a[5] * ((u[1] * w[2]) + (u[2] * w[1])));
}

static float mass_from_quad(float q)
{
    /* heavy side: shrink the form, floor it at 1/cap */
    const float inv_cap = (float)(1.0 / IG_RBD_MASS_CAP_KG);
    float qs = (q * (1.0f - IG_MONITOR_MASS_MARGIN_REL)) - (float)IG_RBD_FLOAT_ABS_MARGIN_PER_KG;
    float m = (float)IG_RBD_MASS_CAP_KG;
    if (ig_mon_finite(qs) && (qs > inv_cap)) {
        m = 1.0f / qs;
    }
    return m;
}

/* The arc mass (see ig_monitor_arc_mass_kg), and on the side the masses
 * along u1 and along u2 alone (the same margins; each <= the arc mass). */
static float arc_masses(const float lambda_inv[6], const float u1[3], const float u2[3], float *m_u1, float *m_u2)
{
    float d = (u1[0] * u2[0]) + (u1[1] * u2[1]) + (u1[2] * u2[2]);
    float e2[3];
    e2[0] = u2[0] - (d * u1[0]);
    e2[1] = u2[1] - (d * u1[1]);
    e2[2] = u2[2] - (d * u1[2]);
    float s = ig_sqrt_f((e2[0] * e2[0]) + (e2[1] * e2[1]) + (e2[2] * e2[2]));
    float qa = quad_form(lambda_inv, u1);
    float q2 = quad_form(lambda_inv, u2);
    float qmin = ig_mon_min(qa, q2);
    *m_u1 = mass_from_quad(qa);
    *m_u2 = mass_from_quad(q2);
    /* the fixed cost path is taken every time; only the selection depends on the data */
    float inv_s = (s > 1.0e-3f) ? (1.0f / s) : 0.0f;
    e2[0] *= inv_s;
    e2[1] *= inv_s;
    e2[2] *= inv_s;
    float b = bilinear(lambda_inv, u1, e2);
    float c = quad_form(lambda_inv, e2);
    float half_diff = 0.5f * (qa - c);
    float rad = ig_sqrt_f((half_diff * half_diff) + (b * b));
    float lmin = (0.5f * (qa + c)) - rad;
    /* eigenvector of [[qa, b], [b, c]] for lmin: take the better-conditioned form */
    float w1a = b;
    float w2a = lmin - qa;
    float w1b = lmin - c;
    float w2b = b;
    bool use_a = ((w1a * w1a) + (w2a * w2a)) >= ((w1b * w1b) + (w2b * w2b));
    float w1 = use_a ? w1a : w1b;
    float w2 = use_a ? w2a : w2b;
    bool inside = false;
    if ((s > 1.0e-3f) && (((w1 * w1) + (w2 * w2)) > 0.0f)) {
        /* u2 = (d, s) in the (u1, e2) basis; w = alpha*u1 + beta*u2 */
        float beta = w2 / s;
        float alpha = w1 - (beta * d);
        inside = ((alpha >= 0.0f) && (beta >= 0.0f)) || ((alpha <= 0.0f) && (beta <= 0.0f));
    } else if ((s > 1.0e-3f) && (rad <= 0.0f)) {
        inside = true; /* isotropic in the plane: every direction is the same */
    } else {
        inside = false;
    }
    if (inside) {
        qmin = ig_mon_min(qmin, lmin);
    }
    return mass_from_quad(qmin);
}

float ig_monitor_arc_mass_kg(const float lambda_inv[6], const float u1[3], const float u2[3])
{
    float m1;
    float m2;
    return arc_masses(lambda_inv, u1, u2, &m1, &m2);
}

static float sat_mul(float a, float b)
{
    float r = a * b;
    return (ig_mon_finite(r) && (r < FLT_MAX)) ? r : FLT_MAX;
}

/* The allowed speed of one region and contact case on each basis. */
static void allowed_speeds(const ig_monitor_config *cfg, ig_region r, ig_contact_case c, float mass_kg, float *v_map,
                           float *v_iso)
{
    float vm = IG_MONITOR_V_UNLIMITED_M_S;
    float vi = IG_MONITOR_V_UNLIMITED_M_S;
    if ((cfg->map != NULL) && (cfg->basis != IG_MONITOR_BASIS_ISO)) {
        /* the map holds the model as generated; the uncertainty factor
         * multiplies predicted forces, so it divides the limits */
        float u = cfg->model_uncertainty_factor;
        vm = ig_safety_map_allowed_speed(cfg->map, r, c, mass_kg, cfg->force_limit_N[r] / u,
                                         cfg->chest_deflection_limit_mm / u);
    }
    if ((cfg->basis != IG_MONITOR_BASIS_MAP) && (ig_iso15066_max_safe_speed_f(r, c, mass_kg, &vi) != IG_OK)) {
        vi = 0.0f; /* refused input: stop */
    }
    *v_map = vm;
    *v_iso = vi;
}

float ig_monitor_allowed_speed(const ig_monitor_config *cfg, ig_region r, float mass_kg)
{
    float v = IG_MONITOR_V_UNLIMITED_M_S;
    for (uint32_t ci = 0u; ci < (uint32_t)IG_CONTACT_COUNT; ci++) {
        float vm;
        float vi;
        allowed_speeds(cfg, r, (ig_contact_case)ci, mass_kg, &vm, &vi);
        /* MAP: vi is "unlimited"; ISO: vm is; MIN: both computed */
        float sel = ig_mon_min(vm, vi);
        if (cfg->contact_guarded[ci]) {
            v = ig_mon_min(v, sel);
        }
    }
    /* NaN can't come out of the models, but make sure: NaN -> 0 (stop) */
    return ig_mon_finite(v) ? ig_mon_max(v, 0.0f) : 0.0f;
}

void ig_monitor_precompute_grid(ig_monitor_state *s)
{
    const ig_monitor_config *cfg = &s->cfg;
    for (uint32_t i = 0u; i < IG_MONITOR_MASS_GRID; i++) {
        s->grid_mass_kg[i] = 0.0f;
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            s->grid_v_allowed_m_s[r][0][i] = 0.0f;
            s->grid_v_allowed_m_s[r][1][i] = 0.0f;
        }
    }
    if (cfg->map != NULL) {
        const ig_safety_map *m = cfg->map;
        for (uint32_t i = 0u; i < IG_SAFETY_MAP_N_MASS; i++) {
            s->grid_mass_kg[i] = m->mass_kg[i];
        }
        /* above the grid: ratio (m_max / m_top)^(1/16) by four square roots */
        const float top = m->mass_kg[IG_SAFETY_MAP_N_MASS - 1u];
        float ratio = m->heavy_mass_max_kg / top;
        for (uint32_t k = 0u; k < 4u; k++) {
            ratio = ig_sqrt_f(ratio);
        }
        float mk = top;
        for (uint32_t k = 0u; k < IG_MONITOR_HEAVY_GRID; k++) {
            mk *= ratio;
            /* the last one exactly at the map's limit; never beyond it */
            s->grid_mass_kg[IG_SAFETY_MAP_N_MASS + k] =
                ((k + 1u) == IG_MONITOR_HEAVY_GRID) ? m->heavy_mass_max_kg : ig_mon_min(mk, m->heavy_mass_max_kg);
        }
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            for (uint32_t ci = 0u; ci < (uint32_t)IG_CONTACT_COUNT; ci++) {
                if (cfg->region_guarded[r] && cfg->contact_guarded[ci]) {
                    for (uint32_t i = 0u; i < IG_MONITOR_MASS_GRID; i++) {
                        float vm;
                        float vi;
                        allowed_speeds(cfg, (ig_region)r, (ig_contact_case)ci, s->grid_mass_kg[i], &vm, &vi);
                        s->grid_v_allowed_m_s[r][ci][i] = ig_mon_finite(vm) ? ig_mon_max(vm, 0.0f) : 0.0f;
                    }
                }
            }
        }
    }
    /* reduced over the guarded contact cases, exactly as allowed_speed_at
     * reduces them per query (first guarded case with the strictly lowest
     * speed binds); the extra last entry is a mass beyond the grid: 0 m/s,
     * bound by the first guarded case */
    uint8_t first_guarded = 0u;
    for (uint32_t ci = (uint32_t)IG_CONTACT_COUNT; ci > 0u; ci--) {
        if (cfg->contact_guarded[ci - 1u]) {
            first_guarded = (uint8_t)(ci - 1u);
        }
    }
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        for (uint32_t i = 0u; i < IG_MONITOR_MASS_GRID; i++) {
            float v = IG_MONITOR_V_UNLIMITED_M_S;
            uint8_t bind = 0u;
            for (uint32_t ci = 0u; ci < (uint32_t)IG_CONTACT_COUNT; ci++) {
                const float vc = s->grid_v_allowed_m_s[r][ci][i];
                if (cfg->contact_guarded[ci] && (vc < v)) {
                    v = vc;
                    bind = (uint8_t)ci;
                }
            }
            s->grid_v_min_m_s[r][i] = ig_mon_finite(v) ? ig_mon_max(v, 0.0f) : 0.0f;
            s->grid_binding_contact[r][i] = bind;
        }
        s->grid_v_min_m_s[r][IG_MONITOR_MASS_GRID] = 0.0f;
        s->grid_binding_contact[r][IG_MONITOR_MASS_GRID] = first_guarded;
    }
}

/* Steps of the bisection below: 2^7 = 128 >= IG_MONITOR_MASS_GRID + 1
 * possible answers. */
#define MASS_INDEX_STEPS 7u
#if (1u << MASS_INDEX_STEPS) < (IG_MONITOR_MASS_GRID + 1u)
#error "MASS_INDEX_STEPS too small for the mass grid"
#endif

/* Index of the first grid mass at or above the query (= the number of grid
 * masses below it; the grid is non-decreasing by construction):
 * IG_MONITOR_MASS_GRID when beyond the grid, 0 for NaN. A bisection of a
 * fixed MASS_INDEX_STEPS steps (no data-dependent count); the steps after
 * lo == hi change nothing. */
static uint32_t mass_index(const ig_monitor_state *s, float mass_kg)
{
    uint32_t lo = 0u;
    uint32_t hi = IG_MONITOR_MASS_GRID;
    for (uint32_t step = 0u; step < MASS_INDEX_STEPS; step++) {
        if (lo < hi) {
            const uint32_t mid = (lo + hi) / 2u;
            if (s->grid_mass_kg[mid] < mass_kg) {
                lo = mid + 1u;
            } else {
                hi = mid;
            }
        }
    }
    return lo;
}

static float allowed_speed_at(const ig_monitor_state *s, ig_region r, float mass_kg, uint32_t idx,
                              uint8_t *binding_contact)
{
    const ig_monitor_config *cfg = &s->cfg;
    const bool use_map = (cfg->basis != IG_MONITOR_BASIS_ISO) && (cfg->map != NULL);
    const bool use_iso = cfg->basis != IG_MONITOR_BASIS_MAP;
    const bool mass_ok = (mass_kg > 0.0f) && (idx < IG_MONITOR_MASS_GRID); /* false for NaN */
    if (use_map && !use_iso) {
        /* MAP: the reduction over the contact cases was done at init
         * (grid_v_min_m_s: the same comparisons in the same order) */
        const uint32_t e = mass_ok ? idx : IG_MONITOR_MASS_GRID;
        if (binding_contact != NULL) {
            *binding_contact = s->grid_binding_contact[r][e];
        }
        return s->grid_v_min_m_s[r][e];
    }
    float v = IG_MONITOR_V_UNLIMITED_M_S;
    uint8_t bind = 0u;
    for (uint32_t ci = 0u; ci < (uint32_t)IG_CONTACT_COUNT; ci++) {
        float vc = IG_MONITOR_V_UNLIMITED_M_S;
        if (use_map) {
            /* beyond the map's mass range, or NaN: stop */
            vc = mass_ok ? s->grid_v_allowed_m_s[r][ci][idx] : 0.0f;
        }
        if (use_iso) {
            float vi = 0.0f;
            if (ig_iso15066_max_safe_speed_f(r, (ig_contact_case)ci, mass_kg, &vi) != IG_OK) {
                vi = 0.0f;
            }
            vc = ig_mon_min(vc, vi);
        }
        if (cfg->contact_guarded[ci] && (vc < v)) {
            v = vc;
            bind = (uint8_t)ci;
        }
    }
    if (binding_contact != NULL) {
        *binding_contact = bind;
    }
    return ig_mon_finite(v) ? ig_mon_max(v, 0.0f) : 0.0f;
}

float ig_monitor_allowed_speed_fast(const ig_monitor_state *s, ig_region r, float mass_kg, uint8_t *binding_contact)
{
    return allowed_speed_at(s, r, mass_kg, mass_index(s, mass_kg), binding_contact);
}

/* The force and limit of one contact case on the binding basis; ratio out. */
static float force_case(const ig_monitor_config *cfg, ig_region r, ig_contact_case c, float mass_kg, float speed_m_s,
                        float *limit_N, float *ratio)
{
    float fm = FLT_MAX;
    float lm = cfg->force_limit_N[r];
    if ((cfg->map != NULL) && (cfg->basis != IG_MONITOR_BASIS_ISO)) {
        fm = sat_mul(ig_safety_map_force_upper(cfg->map, r, c, mass_kg, speed_m_s), cfg->model_uncertainty_factor);
    }
    float fi = 0.0f;
    float li = 1.0f;
    if (cfg->basis != IG_MONITOR_BASIS_MAP) {
        float v_iso = ig_mon_min(speed_m_s, 10.0f);
        if (ig_iso15066_peak_force_f(r, c, mass_kg, v_iso, &fi, &li) != IG_OK) {
            fi = FLT_MAX;
            li = 1.0f;
        }
        if (speed_m_s > 10.0f) {
            fi = FLT_MAX;
        }
    }
    float ratio_m = fm / lm;
    float ratio_i = (li > 0.0f) ? (fi / li) : FLT_MAX;
    bool use_iso = (cfg->basis == IG_MONITOR_BASIS_ISO) || ((cfg->basis == IG_MONITOR_BASIS_MIN) && (ratio_i > ratio_m));
    *limit_N = use_iso ? li : lm;
    *ratio = use_iso ? ratio_i : ratio_m;
    return use_iso ? fi : fm;
}

float ig_monitor_predicted_force_case(const ig_monitor_config *cfg, ig_region r, ig_contact_case c, float mass_kg,
                                      float speed_m_s, float *limit_N)
{
    float lim = 0.0f;
    float ratio = 0.0f;
    float f = force_case(cfg, r, c, mass_kg, speed_m_s, &lim, &ratio);
    if (limit_N != NULL) {
        *limit_N = lim;
    }
    return f;
}

float ig_monitor_predicted_force(const ig_monitor_config *cfg, ig_region r, float mass_kg, float speed_m_s,
                                 float *limit_N)
{
    float worst_ratio = -1.0f;
    float worst_force = 0.0f;
    float worst_limit = cfg->force_limit_N[r];
    for (uint32_t ci = 0u; ci < (uint32_t)IG_CONTACT_COUNT; ci++) {
        float l = 0.0f;
        float ratio = 0.0f;
        float f = force_case(cfg, r, (ig_contact_case)ci, mass_kg, speed_m_s, &l, &ratio);
        if (cfg->contact_guarded[ci] && (ratio > worst_ratio)) {
            worst_ratio = ratio;
            worst_force = f;
            worst_limit = l;
        }
    }
    if (limit_N != NULL) {
        *limit_N = worst_limit;
    }
    return worst_force;
}

/* Steps of the speed-interval bisection: 2^4 = 16 >= IG_SAFETY_MAP_N_SPEED. */
#define SPEED_INDEX_STEPS 4u
#if (1u << SPEED_INDEX_STEPS) < IG_SAFETY_MAP_N_SPEED
#error "SPEED_INDEX_STEPS too small for the speed grid"
#endif

void ig_monitor_point_forces(const ig_monitor_state *s, const ig_monitor_point_eval *e, float speed_m_s,
                             float force_N[IG_REGION_COUNT], float limit_N[IG_REGION_COUNT])
{
    const ig_monitor_config *cfg = &s->cfg;
    const float mass = e->mass_kg;
    if ((cfg->basis == IG_MONITOR_BASIS_MAP) && (cfg->map != NULL)) {
        /* ig_safety_map_force_upper (the map's upper-corner row and linear
         * interpolation in speed, with its rounding margins) with the same
         * float operations in the same order, so the same values; but the
         * row is the point's mass index (mass_index: the same grid masses
         * below the map's top) and the speed interval and weight are
         * found once for all regions. */
        const ig_safety_map *m = cfg->map;
        const float *sp = m->speed_m_s;
        const float top = m->mass_kg[IG_SAFETY_MAP_N_MASS - 1u];
        const float margin = 1.0f + IG_SAFETY_MAP_ROUND_MARGIN;
        /* speed inside the grid (false for NaN and infinities) */
        const bool speed_ok = (speed_m_s >= 0.0f) && (speed_m_s <= sp[IG_SAFETY_MAP_N_SPEED - 1u]);
        uint32_t lo = 0u;
        uint32_t hi = IG_SAFETY_MAP_N_SPEED - 1u;
        for (uint32_t step = 0u; step < SPEED_INDEX_STEPS; step++) {
            if (lo < hi) {
                const uint32_t mid = (lo + hi) / 2u;
                if (sp[mid] >= speed_m_s) {
                    hi = mid;
                } else {
                    lo = mid + 1u;
                }
            }
        }
        const uint32_t j = (hi == 0u) ? 0u : (hi - 1u);
        float t = (speed_m_s - sp[j]) / (sp[j + 1u] - sp[j]);
        t = ig_mon_min(ig_mon_max(t, 0.0f), 1.0f);
        /* mass: on the grid (upper corner), above it up to heavy_mass_max_kg
         * (top row scaled by sqrt(m / m_top) * heavy factor), else exceeded */
        const bool light = (mass > 0.0f) && (mass <= top); /* false for NaN */
        const bool heavy = (mass > top) && (mass <= m->heavy_mass_max_kg);
        const uint32_t row = light ? e->mass_index : (IG_SAFETY_MAP_N_MASS - 1u);
        const float root = ig_sqrt_f(mass / top);
        const bool ok = speed_ok && (light || heavy) && (row < IG_SAFETY_MAP_N_MASS);
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            float f = 0.0f;
            float lim = 0.0f;
            if (cfg->region_guarded[r]) {
                const uint32_t c = (uint32_t)e->binding_contact[r];
                float fu = IG_SAFETY_MAP_FORCE_EXCEEDED_N;
                if (ok) {
                    const float scale = light ? 1.0f : ((root * m->heavy_force_factor[r][c]) * margin);
                    const float f0 = m->force_N[r][c][row][j];
                    const float f1 = m->force_N[r][c][row][j + 1u];
                    float value = f0 + (t * (f1 - f0));
                    value = ig_mon_max(value, f0) * margin;
                    fu = (value * scale) * margin;
                }
                f = sat_mul(fu, cfg->model_uncertainty_factor);
                lim = cfg->force_limit_N[r];
            }
            force_N[r] = f;
            limit_N[r] = lim;
        }
    } else {
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            float f = 0.0f;
            float lim = 0.0f;
            if (cfg->region_guarded[r]) {
                f = ig_monitor_predicted_force_case(cfg, (ig_region)r, (ig_contact_case)e->binding_contact[r], mass,
                                                    speed_m_s, &lim);
            }
            force_N[r] = f;
            limit_N[r] = lim;
        }
    }
}

/* va = J dq_a and vb = J dq_b for point p in one pass over its Jacobian
 * (s->rbd.point_jv, columns 0..point_link): the same sums in the same
 * order as ig_rbd_point_velocity_f, so the same values; an invalid state
 * or point is a programming error (IG_ASSERT, zeros), as there. */
static void point_velocities(const ig_rbd_state_f *rbd, uint8_t p, const float dq_a[IG_MAX_JOINTS],
                             const float dq_b[IG_MAX_JOINTS], float va[3], float vb[3])
{
    float a0 = 0.0f;
    float a1 = 0.0f;
    float a2 = 0.0f;
    float b0 = 0.0f;
    float b1 = 0.0f;
    float b2 = 0.0f;
    const bool ok = rbd->valid && (p < rbd->n_points) && ((uint32_t)p < (uint32_t)IG_MAX_POINTS);
    IG_ASSERT(ok);
    if (ok) {
        const uint32_t k = (uint32_t)rbd->point_link[p];
        const float *j0 = rbd->point_jv[p][0];
        const float *j1 = rbd->point_jv[p][1];
        const float *j2 = rbd->point_jv[p][2];
        for (uint32_t j = 0u; (j <= k) && (j < (uint32_t)IG_MAX_JOINTS); j++) {
            const float da = dq_a[j];
            const float db = dq_b[j];
            a0 += j0[j] * da;
            a1 += j1[j] * da;
            a2 += j2[j] * da;
            b0 += j0[j] * db;
            b1 += j1[j] * db;
            b2 += j2[j] * db;
        }
    }
    va[0] = a0;
    va[1] = a1;
    va[2] = a2;
    vb[0] = b0;
    vb[1] = b1;
    vb[2] = b2;
}

static float norm3(const float v[3])
{
    return ig_sqrt_f((v[0] * v[0]) + (v[1] * v[1]) + (v[2] * v[2]));
}

void ig_monitor_eval_point(const ig_monitor_state *s, uint8_t p, const float dq_meas[IG_MAX_JOINTS],
                           const float dq_cmd[IG_MAX_JOINTS], ig_monitor_point_eval *e)
{
    const ig_monitor_config *cfg = &s->cfg;
    const float window_s = cfg->cycle_s + cfg->latency_s;
    point_velocities(&s->rbd, p, dq_meas, dq_cmd, e->v_meas_m_s, e->v_cmd_m_s);
    e->speed_meas_m_s = norm3(e->v_meas_m_s);
    e->speed_cmd_m_s = norm3(e->v_cmd_m_s);
    /* what the point can gain before the clamp takes effect */
    e->allowance_m_s = cfg->cart_accel_max_m_s2 * window_s;

    bool cmd_dir = e->speed_cmd_m_s > cfg->direction_eps_m_s;
    bool meas_dir = e->speed_meas_m_s > cfg->direction_eps_m_s;
    /* all candidates every cycle (fixed cost); the selection follows */
    float m_worst = ig_rbd_worst_reflected_mass_f(&s->rbd, p);
    float u1[3] = {1.0f, 0.0f, 0.0f};
    float u2[3] = {1.0f, 0.0f, 0.0f};
    float ic = cmd_dir ? (1.0f / e->speed_cmd_m_s) : 0.0f;
    float im = meas_dir ? (1.0f / e->speed_meas_m_s) : 0.0f;
    if (cmd_dir) {
        u1[0] = e->v_cmd_m_s[0] * ic;
        u1[1] = e->v_cmd_m_s[1] * ic;
        u1[2] = e->v_cmd_m_s[2] * ic;
    }
    if (meas_dir) {
        u2[0] = e->v_meas_m_s[0] * im;
        u2[1] = e->v_meas_m_s[1] * im;
        u2[2] = e->v_meas_m_s[2] * im;
    }
    /* The masses along the command (u1) and along the measured motion
     * (u2) come with the arc's: 1 / (u^T Lambda_v^-1 u) of the unit
     * directions, shrunk by the same float margins as
     * ig_rbd_reflected_mass_along_f (IG_MONITOR_MASS_MARGIN_REL and
     * IG_RBD_FLOAT_ABS_MARGIN_PER_KG, far above the few ulp the
     * normalisation adds; never lighter than the double value: tested
     * end to end by tests/property/test_monitor_safety_*.c). */
    float m_cmd = 0.0f;
    float m_meas = 0.0f;
    float m_arc = arc_masses(s->rbd.lambda_inv[p], u1, u2, &m_cmd, &m_meas);
    /* both known: the transition from the measured to the commanded
     * velocity sweeps the arc between them (its mass is at least both
     * end masses); none known: the heaviest */
    float m = (cmd_dir && meas_dir) ? ig_mon_max(ig_mon_max(m_cmd, m_meas), m_arc)
                                    : (cmd_dir ? m_cmd : (meas_dir ? m_meas : m_worst));
    e->mass_kg = m;

    /* height zones: the point's sphere plus what it can travel in the window */
    const float z = s->rbd.point_pos_m[p][2];
    const float reach = s->point_radius_m[p] + cfg->zone_margin_m +
                        ((ig_mon_max(e->speed_meas_m_s, e->speed_cmd_m_s) + e->allowance_m_s) * window_s);
    const uint32_t idx = mass_index(s, m); /* once for every region */
    e->mass_index = idx;
    /* MAP basis: each region's allowed speed and binding contact case is one
     * read of the contact-reduced table (what allowed_speed_at returns for
     * it), the row chosen once for all regions */
    const bool map_only = (cfg->basis == IG_MONITOR_BASIS_MAP) && (cfg->map != NULL);
    const uint32_t row = ((m > 0.0f) && (idx < IG_MONITOR_MASS_GRID)) ? idx : IG_MONITOR_MASS_GRID;
    float v_allowed = IG_MONITOR_V_UNLIMITED_M_S;
    int8_t lim_region = -1;
    uint8_t active_mask = 0u;
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        const ig_monitor_zone *zn = &cfg->zone[p][r];
        bool in_zone = (!zn->enabled) || (((z + reach) >= zn->z_min_m) && ((z - reach) <= zn->z_max_m));
        bool active = cfg->region_guarded[r] && in_zone;
        float vr = IG_MONITOR_V_UNLIMITED_M_S;
        uint8_t bind = 0u;
        if (cfg->region_guarded[r]) {
            if (map_only) {
                vr = s->grid_v_min_m_s[r][row];
                bind = s->grid_binding_contact[r][row];
            } else {
                vr = allowed_speed_at(s, (ig_region)r, m, idx, &bind);
            }
        }
        e->v_region_m_s[r] = vr;
        e->binding_contact[r] = bind;
        if (active) {
            active_mask = (uint8_t)(active_mask | (uint8_t)(1u << r));
            if (vr < v_allowed) {
                v_allowed = vr;
                lim_region = (int8_t)r;
            }
        }
    }
    e->v_allowed_m_s = v_allowed;
    e->limiting_region = lim_region;
    e->region_active_mask = active_mask;

    /* the point's scale: alpha*|v_cmd|*(1+margin) + allowance <= v_allowed */
    float headroom = v_allowed - e->allowance_m_s;
    float need = e->speed_cmd_m_s * (1.0f + IG_MONITOR_SPEED_MARGIN_REL);
    /* no commanded motion of this point (<= direction_eps_m_s): no alpha
     * changes its speed, alpha 1 (the measured speed is supervised) */
    float alpha = 1.0f;
    if (cmd_dir && (headroom <= 0.0f)) {
        alpha = 0.0f;
    } else if (cmd_dir && (need > headroom)) {
        alpha = headroom / need; /* need > headroom > 0 */
    } else {
        alpha = 1.0f;
    }
    e->alpha = ig_mon_min(ig_mon_max(alpha, 0.0f), 1.0f);
}

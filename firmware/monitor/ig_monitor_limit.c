/* ig_monitor, per monitored point: velocity, reflected mass, allowed speed
 * per region, the point's own scale factor, and the predicted forces.
 * Freestanding, float. Every approximation errs toward lower speed. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"

#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"
#include "models/iso15066/ig_iso15066.h"
#include "models/rbd/ig_rbd_reflect.h"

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

float ig_monitor_arc_mass_kg(const float lambda_inv[6], const float u1[3], const float u2[3])
{
    float m1;
    float m2;
    return ig_rbd_arc_masses_f(lambda_inv, u1, u2, &m1, &m2);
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
    /* energy capacities, from the heaviest down: the speeds are the
     * tables' own (already on the low side), the float product is shrunk
     * by the one margin so its rounding never raises it */
    const float shrink = 1.0f - (float)IG_RBD_REFLECT_MARGIN_REL;
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        float e_min = 3.0e38f;
        if (cfg->map != NULL) {
            const float vt = s->grid_v_min_m_s[r][IG_MONITOR_MASS_GRID - 1u];
            e_min = (s->grid_mass_kg[IG_MONITOR_MASS_GRID - 1u] * (vt * vt)) * shrink;
        }
        s->grid_e_suffix[r][IG_MONITOR_MASS_GRID] = e_min;
        for (uint32_t ii = IG_MONITOR_MASS_GRID; ii > 0u; ii--) {
            const uint32_t i = ii - 1u;
            if ((cfg->map != NULL) && (i > 0u)) {
                const float v = s->grid_v_min_m_s[r][i];
                e_min = ig_mon_min(e_min, (s->grid_mass_kg[i - 1u] * (v * v)) * shrink);
            } else if (cfg->map != NULL) {
                e_min = 0.0f; /* the lightest bucket reaches down to 0 kg */
            } else {
                /* no map: ISO only, no capacity needed */
            }
            s->grid_e_suffix[r][i] = e_min;
        }
    }
    /* the capsules' reduction over the guarded regions (every one applies) */
    s->guarded_mask = 0u;
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        if (cfg->region_guarded[r]) {
            s->guarded_mask = (uint8_t)(s->guarded_mask | (uint8_t)(1u << r));
        }
    }
    for (uint32_t i = 0u; i <= IG_MONITOR_MASS_GRID; i++) {
        const uint32_t next = (i < IG_MONITOR_MASS_GRID) ? (i + 1u) : IG_MONITOR_MASS_GRID;
        float v = IG_MONITOR_V_UNLIMITED_M_S;
        float e = 3.0e38f;
        int8_t lim = -1;
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            if (cfg->region_guarded[r]) {
                e = ig_mon_min(e, s->grid_e_suffix[r][next]);
                if (s->grid_v_min_m_s[r][i] < v) {
                    v = s->grid_v_min_m_s[r][i];
                    lim = (int8_t)r;
                }
            }
        }
        s->grid_cap_v_m_s[i] = v;
        s->grid_cap_region[i] = lim;
        s->grid_cap_eroot[i] = ig_sqrt_f(ig_mon_max(e, 0.0f)) * (1.0f - (float)IG_RBD_REFLECT_MARGIN_REL);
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

static float norm3(const float v[3])
{
    return ig_sqrt_f((v[0] * v[0]) + (v[1] * v[1]) + (v[2] * v[2]));
}

void ig_monitor_prepare_cycle(const ig_monitor_state *s, const float dq_meas[IG_MAX_JOINTS],
                               const float dq_cmd[IG_MAX_JOINTS], ig_monitor_cycle *cy)
{
    const ig_monitor_config *cfg = &s->cfg;
    cy->window_s = cfg->cycle_s + cfg->latency_s;
    /* what a point can gain before the clamp takes effect */
    cy->allowance_m_s = cfg->cart_accel_max_m_s2 * cy->window_s;
    ig_rbd_link_twists_f(&s->model, &s->rbd, dq_meas, &cy->t_meas);
    ig_rbd_link_twists_f(&s->model, &s->rbd, dq_cmd, &cy->t_cmd);
    ig_rbd_twist_norms_f(&cy->t_meas, cy->w_norm_meas);
    ig_rbd_twist_norms_f(&cy->t_cmd, cy->w_norm_cmd);
    ig_rbd_link_energy_roots_f(&s->rbd, dq_meas, cy->root_meas);
    ig_rbd_link_energy_roots_f(&s->rbd, dq_cmd, cy->root_cmd);
    ig_rbd_accel_energy_roots_f(&s->surface, &s->rbd, cy->window_s, cy->root_acc);
    /* the heaviest mass the basis has data for: the map's extrapolation
     * limit; ISO's closed form holds at any mass (up to the rbd cap) */
    const bool map_used = (cfg->basis != IG_MONITOR_BASIS_ISO) && (cfg->map != NULL);
    cy->m_max_kg = map_used ? s->grid_mass_kg[IG_MONITOR_MASS_GRID - 1u] : (float)IG_RBD_MASS_CAP_KG;
}

/* m*(a) = E_w(a) / V(a)^2 for the scale a: E_w(a) = (a sc + sd)^2 bounds
 * m v^2 of every point of the element under the scaled command within the
 * window, V(a) = a vc + allowance its impact speed (docs/monitor.md, "What
 * the arm can bring"). Every (mass, speed) pair with speed <= V and
 * mass speed^2 <= E_w is bounded by the corner (m*, V): the force is
 * non-decreasing in mass and in speed and, at a fixed energy,
 * non-increasing in mass. A measured motion faster than the command is not
 * the clamp's to change this cycle: supervision watches it (overspeed). */
static float energy_mass_at(float a, float sc, float sd, float vc, float allowance)
{
    const float num = (a * sc) + sd;
    const float den = (a * vc) + allowance;
    const float r = (den > 1.0e-9f) ? (num / den) : 1.0e9f;
    /* (1 + margin) on the square for the float products above */
    const float m = (r * r) * (1.0f + (float)IG_RBD_REFLECT_MARGIN_REL);
    return ig_mon_finite(m) ? ig_mon_min(m, 1.0e12f) : 1.0e12f;
}

typedef struct {
    float v_allowed;
    float e_root;     /* sqrt of the least energy capacity of the heavier masses, active regions */
    int8_t lim_region;
    uint8_t active_mask;
    uint32_t idx;
    float mass;
    bool beyond;
    float v_region[IG_REGION_COUNT];
    uint8_t bind[IG_REGION_COUNT];
} mass_limit;

/* Allowed speed per region at mass m_in (zones of named point zone_p with
 * z and reach; -1: every region applies). Beyond the basis' mass range the
 * lookup is made at m_max (the caller adds the energy condition). */
static void limit_at_mass(const ig_monitor_state *s, const ig_monitor_cycle *cy, int32_t zone_p, float z, float reach,
                          float m_in, mass_limit *ml)
{
    const ig_monitor_config *cfg = &s->cfg;
    ml->beyond = !(m_in <= cy->m_max_kg); /* true for NaN */
    const float m = ml->beyond ? cy->m_max_kg : ig_mon_max(m_in, 1.0e-3f);
    ml->mass = m;
    const uint32_t idx = mass_index(s, m); /* once for every region */
    ml->idx = idx;
    const bool map_only = (cfg->basis == IG_MONITOR_BASIS_MAP) && (cfg->map != NULL);
    const uint32_t row = ((m > 0.0f) && (idx < IG_MONITOR_MASS_GRID)) ? idx : IG_MONITOR_MASS_GRID;
    /* the heavier masses: from the next grid mass on (beyond: the energy above the grid) */
    const uint32_t next = (idx < IG_MONITOR_MASS_GRID) ? (idx + 1u) : IG_MONITOR_MASS_GRID;
    float e_heavier = 3.0e38f;
    float v_allowed = IG_MONITOR_V_UNLIMITED_M_S;
    int8_t lim_region = -1;
    uint8_t active_mask = 0u;
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        bool in_zone = true;
        if (zone_p >= 0) {
            const ig_monitor_zone *zn = &cfg->zone[zone_p][r];
            in_zone = (!zn->enabled) || (((z + reach) >= zn->z_min_m) && ((z - reach) <= zn->z_max_m));
        }
        const bool active = cfg->region_guarded[r] && in_zone;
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
        ml->v_region[r] = vr;
        ml->bind[r] = bind;
        if (active) {
            active_mask = (uint8_t)(active_mask | (uint8_t)(1u << r));
            /* the map part: the tables' capacities of the heavier grid
             * masses; the ISO part: its formula is non-increasing in mass
             * at a fixed energy (F^2 = k E m_H / (m + m_H)), so the corner's
             * own capacity m vr^2 covers every heavier mass */
            float cap = s->grid_e_suffix[r][next];
            if (cfg->basis != IG_MONITOR_BASIS_MAP) {
                cap = ig_mon_min(cap, (m * (vr * vr)) * (1.0f - (float)IG_RBD_REFLECT_MARGIN_REL));
            }
            e_heavier = ig_mon_min(e_heavier, cap);
            if (vr < v_allowed) {
                v_allowed = vr;
                lim_region = (int8_t)r;
            }
        }
    }
    ml->e_root = ig_sqrt_f(ig_mon_max(e_heavier, 0.0f)) * (1.0f - (float)IG_RBD_REFLECT_MARGIN_REL);
    ml->v_allowed = v_allowed;
    ml->lim_region = lim_region;
    ml->active_mask = active_mask;
}

/* limit_at_mass for a capsule with the MAP basis: every guarded region
 * applies (no zones), so the reduction over the regions was done at init;
 * the per-region fields are not needed for a capsule's outputs. */
static void limit_at_mass_capsule(const ig_monitor_state *s, const ig_monitor_cycle *cy, float m_in, mass_limit *ml)
{
    ml->beyond = !(m_in <= cy->m_max_kg); /* true for NaN */
    const float m = ml->beyond ? cy->m_max_kg : ig_mon_max(m_in, 1.0e-3f);
    ml->mass = m;
    const uint32_t idx = mass_index(s, m);
    ml->idx = idx;
    const uint32_t row = ((m > 0.0f) && (idx < IG_MONITOR_MASS_GRID)) ? idx : IG_MONITOR_MASS_GRID;
    ml->v_allowed = s->grid_cap_v_m_s[row];
    ml->lim_region = s->grid_cap_region[row];
    ml->e_root = s->grid_cap_eroot[row];
    ml->active_mask = s->guarded_mask; /* v_region, bind: not used for a capsule */
}

/* The scale for a commanded speed vc at the corner mass of ml: the
 * corner, a vc (1 + margin) + allowance <= v_allowed(m_c), covers every
 * mass up to m_c; the heavier ones are covered by the energy,
 * a sc + sd <= sqrt(e_heavier) (unless no heavier mass exists: the
 * element's directional mass is at most m_c, no_heavier). */
static float alpha_for(const ig_monitor_cycle *cy, const mass_limit *ml, bool cmd_dir, bool no_heavier, float vc,
                       float sc, float sd)
{
    const float headroom = ml->v_allowed - cy->allowance_m_s;
    const float need = vc * (1.0f + IG_MONITOR_SPEED_MARGIN_REL);
    float alpha = 1.0f;
    if (cmd_dir && (headroom <= 0.0f)) {
        alpha = 0.0f;
    } else if (cmd_dir && (need > headroom)) {
        alpha = headroom / need; /* need > headroom > 0 */
    } else {
        alpha = 1.0f;
    }
    if (cmd_dir && (!no_heavier) && (ml->active_mask != 0u)) {
        const float root_limit = ml->e_root;
        const float sc_m = sc * (1.0f + IG_MONITOR_SPEED_MARGIN_REL);
        float alpha_e = 1.0f;
        if (sd >= root_limit) {
            alpha_e = 0.0f;
        } else if (sc_m > (root_limit - sd)) {
            alpha_e = (root_limit - sd) / sc_m;
        } else {
            alpha_e = 1.0f;
        }
        alpha = ig_mon_min(alpha, alpha_e);
    }
    return ig_mon_min(ig_mon_max(alpha, 0.0f), 1.0f);
}

/* The element's mass, allowed speed and alpha. For ANY corner mass m_c the
 * scale from alpha_for is safe: masses up to m_c by the corner's speed,
 * heavier ones by the energy (docs/monitor.md). Two corners are tried
 * every cycle for a capsule (fixed cost; one for a named point): m*(1) and
 * m*(alpha1) of the scale alpha1 the first gives, m*(a) = E(a) / V(a)^2 (the corner where the energy
 * hyperbola meets the speed bound at that scale); the larger scale is
 * taken. m_dir: a directional bound on the mass (named points; a huge
 * value for capsules): no corner above it is needed. zone_p: the named
 * point (zones), or -1 for a capsule. */
static void limit_element(const ig_monitor_state *s, const ig_monitor_cycle *cy, int32_t zone_p, float m_dir, float sc,
                          float sd, ig_monitor_point_eval *e)
{
    const ig_monitor_config *cfg = &s->cfg;
    const bool cmd_dir = e->speed_cmd_m_s > cfg->direction_eps_m_s;
    const float vc = e->speed_cmd_m_s;
    const float A = cy->allowance_m_s;
    const bool fast = (zone_p < 0) && (cfg->basis == IG_MONITOR_BASIS_MAP) && (cfg->map != NULL);
    float z = 0.0f;
    float reach = 0.0f;
    if (zone_p >= 0) {
        /* height zones: the point's sphere plus what it can travel in the window */
        z = s->rbd.point_pos_m[zone_p][2];
        reach = s->point_radius_m[zone_p] + cfg->zone_margin_m +
                ((ig_mon_max(e->speed_meas_m_s, e->speed_cmd_m_s) + A) * cy->window_s);
    }
    mass_limit l1;
    mass_limit l2;
    const float m1 = ig_mon_min(m_dir, energy_mass_at(1.0f, sc, sd, vc, A));
    if (fast) {
        limit_at_mass_capsule(s, cy, m1, &l1);
    } else {
        limit_at_mass(s, cy, zone_p, z, reach, m1, &l1);
    }
    const float a1 = alpha_for(cy, &l1, cmd_dir, (m1 >= m_dir) && !l1.beyond, vc, sc, sd);
    /* the second corner for the capsules only: a named point's mass is
     * mostly its directional one (m_dir <= m*(1)), and the point lies on a
     * capsule that bounds it anyway */
    const float m2 = ig_mon_min(m_dir, energy_mass_at(a1, sc, sd, vc, A));
    float a2 = 0.0f;
    if (fast) {
        limit_at_mass_capsule(s, cy, m2, &l2);
        a2 = alpha_for(cy, &l2, cmd_dir, (m2 >= m_dir) && !l2.beyond, vc, sc, sd);
    } else if (zone_p < 0) {
        limit_at_mass(s, cy, zone_p, z, reach, m2, &l2);
        a2 = alpha_for(cy, &l2, cmd_dir, (m2 >= m_dir) && !l2.beyond, vc, sc, sd);
    } else {
        l2 = l1;
    }
    const bool second = a2 > a1;
    const mass_limit *ml = second ? &l2 : &l1;
    e->mass_kg = ml->mass;
    e->mass_index = ml->idx;
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        /* per region: the named points' outputs (a capsule reports its minimum only) */
        e->v_region_m_s[r] = fast ? ml->v_allowed : ml->v_region[r];
        e->binding_contact[r] = fast ? 0u : ml->bind[r];
    }
    e->v_allowed_m_s = ml->v_allowed;
    e->limiting_region = ml->lim_region;
    e->region_active_mask = ml->active_mask;
    e->alpha = second ? a2 : a1;
}

void ig_monitor_eval_point(const ig_monitor_state *s, const ig_monitor_cycle *cy, uint8_t p,
                           const float dq_meas[IG_MAX_JOINTS], const float dq_cmd[IG_MAX_JOINTS],
                           ig_monitor_point_eval *e)
{
    const ig_monitor_config *cfg = &s->cfg;
    ig_rbd_point_velocities_f(&s->rbd, p, dq_meas, dq_cmd, e->v_meas_m_s, e->v_cmd_m_s);
    e->speed_meas_m_s = norm3(e->v_meas_m_s);
    e->speed_cmd_m_s = norm3(e->v_cmd_m_s);
    e->allowance_m_s = cy->allowance_m_s;
    e->fast_end = 0u;

    bool cmd_dir = e->speed_cmd_m_s > cfg->direction_eps_m_s;
    bool meas_dir = e->speed_meas_m_s > cfg->direction_eps_m_s;
    /* no direction known: any direction, the heaviest (the cap); the
     * energy bound below then gives what the arm can bring (the
     * worst-direction eigenvalue is not needed: 1,170 instructions) */
    const float m_worst = (float)IG_RBD_MASS_CAP_KG;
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
    /* The masses along the command (u1) and along the measured motion (u2)
     * come with the arc's (ig_rbd_arc_masses_f: heavy side, the one margin
     * constant). */
    float m_cmd = 0.0f;
    float m_meas = 0.0f;
    float m_arc = ig_rbd_arc_masses_f(s->rbd.lambda_inv[p], u1, u2, &m_cmd, &m_meas);
    /* both known: the transition from the measured to the commanded
     * velocity sweeps the arc between them (its mass is at least both
     * end masses); none known: the heaviest */
    const float m_dir = (cmd_dir && meas_dir) ? ig_mon_max(ig_mon_max(m_cmd, m_meas), m_arc)
                                              : (cmd_dir ? m_cmd : (meas_dir ? m_meas : m_worst));
    /* what the arm can bring to the point: the energy bound of its link */
    const uint32_t k = (uint32_t)s->rbd.point_link[p];
    const float sc = cy->root_cmd[k];
    const float sd = cy->root_acc[k];
    limit_element(s, cy, (int32_t)p, m_dir, sc, sd, e);
}

void ig_monitor_eval_capsule(const ig_monitor_state *s, const ig_monitor_cycle *cy, uint8_t c,
                             ig_monitor_point_eval *e)
{
    uint8_t fast_cmd = 0u;
    ig_rbd_capsule_speed_bounds_f(&s->surface, &s->rbd, c, &cy->t_meas, cy->w_norm_meas, &cy->t_cmd, cy->w_norm_cmd,
                                  &e->speed_meas_m_s, &e->speed_cmd_m_s, &fast_cmd);
    e->fast_end = fast_cmd;
    e->allowance_m_s = cy->allowance_m_s;
    for (uint32_t i = 0u; i < 3u; i++) {
        e->v_meas_m_s[i] = 0.0f; /* directions are not used for a capsule */
        e->v_cmd_m_s[i] = 0.0f;
    }
    const uint32_t k = (uint32_t)s->surface.link[c];
    const float sc = cy->root_cmd[k];
    const float sd = cy->root_acc[k];
    limit_element(s, cy, -1, 1.0e12f, sc, sd, e);
}

uint8_t ig_monitor_surface_speeds(const ig_monitor_state *s, const float dq[IG_MAX_JOINTS],
                                  float speed_m_s[IG_MAX_CAPSULES])
{
    uint8_t n = 0u;
    const bool ok = (s != NULL) && s->initialised && s->rbd.valid && (dq != NULL);
    static ig_rbd_twists_f t; /* not reentrant, like the step's callers */
    if (ok) {
        ig_rbd_link_twists_f(&s->model, &s->rbd, dq, &t);
        n = s->surface.n_capsules;
    }
    for (uint32_t c = 0u; c < (uint32_t)IG_MAX_CAPSULES; c++) {
        float v = 0.0f;
        if (c < (uint32_t)n) {
            float a[3];
            float b[3];
            ig_rbd_capsule_ends_f(&s->surface, &s->rbd, (uint8_t)c, a, b);
            v = ig_rbd_capsule_speed_bound_f(&s->surface, (uint8_t)c, a, b, &t, NULL);
        }
        speed_m_s[c] = v;
    }
    return n;
}

const char *ig_monitor_capsule_name(const ig_monitor_state *s, uint8_t c)
{
    const char *n = "";
    if ((s != NULL) && s->initialised && (c < s->surface.n_capsules) && ((uint32_t)c < (uint32_t)IG_MAX_CAPSULES) &&
        (s->surface.name[c] != NULL)) {
        n = s->surface.name[c];
    }
    return n;
}

/* ig_safety_map: conservative, fixed-cost lookup in the generated speed-limit
 * tables. Contract and the conservatism argument: ig_safety_map.h. */
#include "models/safety_map/ig_safety_map.h"

#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"

#include <stdbool.h>
#include <stddef.h>

#define NM IG_SAFETY_MAP_N_MASS
#define NS IG_SAFETY_MAP_N_SPEED
/* Fixed number of bisection steps: enough for any grid of up to 256 nodes
 * (both grids are smaller); every search runs all of them. */
#define SEARCH_STEPS 8u
#define MARGIN IG_SAFETY_MAP_ROUND_MARGIN
#define N_RC ((size_t)IG_REGION_COUNT * (size_t)IG_CONTACT_COUNT)

static bool region_ok(ig_region r)
{
    return ((uint32_t)r < (uint32_t)IG_REGION_COUNT);
}

static bool case_ok(ig_contact_case c)
{
    return ((uint32_t)c < (uint32_t)IG_CONTACT_COUNT);
}

static bool map_ok(const ig_safety_map *m)
{
    return (m != NULL) && (m->magic == IG_SAFETY_MAP_MAGIC) && (m->format_version == IG_SAFETY_MAP_FORMAT_VERSION);
}

/* Smallest index u in [0, n-1] with grid[u] >= x, for a strictly increasing
 * grid and x <= grid[n-1] (callers ensure it). */
static uint32_t index_at_or_above(const float *grid, uint32_t n, float x)
{
    uint32_t lo = 0u;
    uint32_t hi = n - 1u;
    for (uint32_t step = 0u; step < SEARCH_STEPS; step++) {
        uint32_t mid = (lo + hi) / 2u;
        if (grid[mid] >= x) {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    IG_ASSERT(lo == hi);
    return hi;
}

/* Number of leading entries of a non-decreasing row that are <= limit. */
static uint32_t count_at_or_below(const float *row, uint32_t n, float limit)
{
    uint32_t lo = 0u;
    uint32_t hi = n;
    for (uint32_t step = 0u; step < (SEARCH_STEPS + 1u); step++) {
        if (lo < hi) {
            uint32_t mid = (lo + hi) / 2u;
            if (row[mid] <= limit) {
                lo = mid + 1u;
            } else {
                hi = mid;
            }
        }
    }
    return lo;
}

/* The row (mass index) and scale for a mass; false when the map gives no
 * bound (mass <= 0, above heavy_mass_max_kg, NaN). Upper corner in mass;
 * above the grid, the top row times sqrt(m/m_top) * heavy factor, rounded
 * up. */
static bool mass_row(const ig_safety_map *m, float mass_kg, float heavy_factor, uint32_t *row, float *scale)
{
    bool ok = false;
    float top = m->mass_kg[NM - 1u];
    if (ig_isfinite_f(mass_kg) && (mass_kg > 0.0f)) {
        if (mass_kg <= top) {
            *row = index_at_or_above(m->mass_kg, NM, mass_kg);
            *scale = 1.0f;
            ok = true;
        } else if (mass_kg <= m->heavy_mass_max_kg) {
            *row = NM - 1u;
            *scale = ig_sqrt_f(mass_kg / top) * heavy_factor * (1.0f + MARGIN);
            ok = true;
        } else {
            ok = false;
        }
    }
    return ok;
}

/* Upper bound of the linear interpolation of row at speed v (0 <= v <=
 * top speed), times scale. Every term of f0 + t (f1 - f0) is >= 0, so the
 * rounding of the few float operations (each <= 1/2 ulp, relative) stays
 * below 3 ulp of the result; the (1 + MARGIN) factor, MARGIN = 8 ulp,
 * covers it (tested against long double). */
static float row_bound(const float *row, const float *speed, float v, float scale)
{
    uint32_t u = index_at_or_above(speed, NS, v);
    uint32_t j = (u == 0u) ? 0u : (u - 1u);
    float f0 = row[j];
    float f1 = row[j + 1u];
    float t = (v - speed[j]) / (speed[j + 1u] - speed[j]);
    t = ig_fmin_f(ig_fmax_f(t, 0.0f), 1.0f);
    float value = f0 + (t * (f1 - f0));
    value = ig_fmax_f(value, f0) * (1.0f + MARGIN);
    return value * scale * (1.0f + MARGIN);
}

static bool speed_ok(const ig_safety_map *m, float speed_m_s)
{
    return ig_isfinite_f(speed_m_s) && (speed_m_s >= 0.0f) && (speed_m_s <= m->speed_m_s[NS - 1u]);
}

float ig_safety_map_force_upper(const ig_safety_map *m, ig_region r, ig_contact_case c, float mass_kg,
                                float speed_m_s)
{
    float f = IG_SAFETY_MAP_FORCE_EXCEEDED_N;
    if (map_ok(m) && region_ok(r) && case_ok(c) && speed_ok(m, speed_m_s)) {
        uint32_t i = 0u;
        float scale = 1.0f;
        if (mass_row(m, mass_kg, m->heavy_force_factor[r][c], &i, &scale)) {
            f = row_bound(m->force_N[r][c][i], m->speed_m_s, speed_m_s, scale);
        }
    }
    return f;
}

float ig_safety_map_deflection_upper(const ig_safety_map *m, ig_contact_case c, float mass_kg, float speed_m_s)
{
    float d = IG_SAFETY_MAP_FORCE_EXCEEDED_N;
    if (map_ok(m) && case_ok(c) && speed_ok(m, speed_m_s)) {
        uint32_t i = 0u;
        float scale = 1.0f;
        if (mass_row(m, mass_kg, m->heavy_deflection_factor[c], &i, &scale)) {
            d = row_bound(m->chest_deflection_mm[c][i], m->speed_m_s, speed_m_s, scale);
        }
    }
    return d;
}

/* Largest speed whose row_bound() stays <= limit: the exact piecewise-linear
 * inverse at a limit lowered by the rounding margins, then lowered again.
 * *node gets the largest grid index whose value is within the lowered
 * limit (the fallback speed); returns -1 when none is. */
static float invert_row(const float *row, const float *speed, float limit, float scale, int32_t *node)
{
    float lowered = ((limit / scale) / (1.0f + MARGIN)) * (1.0f - (4.0f * MARGIN));
    uint32_t count = count_at_or_below(row, NS, lowered);
    float v = -1.0f;
    if (count == 0u) {
        *node = -1;
    } else if (count >= NS) {
        *node = (int32_t)NS - 1;
        v = speed[NS - 1u];
    } else {
        uint32_t j = count - 1u;
        *node = (int32_t)j;
        float f0 = row[j];
        float f1 = row[j + 1u]; /* > lowered >= f0 */
        float t = (lowered - f0) / (f1 - f0);
        t = ig_fmin_f(ig_fmax_f(t, 0.0f), 1.0f);
        v = speed[j] + (t * (speed[j + 1u] - speed[j]));
        v = ig_fmax_f(v * (1.0f - MARGIN), speed[j]);
    }
    return v;
}

float ig_safety_map_allowed_speed(const ig_safety_map *m, ig_region r, ig_contact_case c, float mass_kg,
                                  float force_limit_N, float deflection_limit_mm)
{
    float v = 0.0f;
    bool chest = (r == IG_REGION_CHEST);
    bool args_ok = map_ok(m) && region_ok(r) && case_ok(c) && ig_isfinite_f(force_limit_N) &&
                   (force_limit_N > 0.0f);
    if (args_ok && chest) {
        args_ok = ig_isfinite_f(deflection_limit_mm) && (deflection_limit_mm > 0.0f);
    }
    uint32_t i = 0u;
    float f_scale = 1.0f;
    float d_scale = 1.0f;
    if (args_ok) {
        args_ok = mass_row(m, mass_kg, m->heavy_force_factor[r][c], &i, &f_scale);
    }
    if (args_ok && chest) {
        args_ok = mass_row(m, mass_kg, m->heavy_deflection_factor[c], &i, &d_scale);
    }
    if (args_ok) {
        const float *frow = m->force_N[r][c][i];
        int32_t node = -1;
        float cand = invert_row(frow, m->speed_m_s, force_limit_N, f_scale, &node);
        if (chest) {
            int32_t dnode = -1;
            float dcand = invert_row(m->chest_deflection_mm[c][i], m->speed_m_s, deflection_limit_mm, d_scale, &dnode);
            cand = ig_fmin_f(cand, dcand);
            node = (dnode < node) ? dnode : node;
        }
        /* The answer must pass the same forward bound the force lookup
         * uses; if rounding defeated the inverse, fall back to the grid
         * node below, and to 0 if even that fails. */
        if (node >= 0) {
            bool pass = false;
            for (uint32_t attempt = 0u; (attempt < 2u) && !pass; attempt++) {
                float trial = (attempt == 0u) ? cand : m->speed_m_s[node];
                bool within = (trial >= 0.0f) && (row_bound(frow, m->speed_m_s, trial, f_scale) <= force_limit_N);
                if (within && chest) {
                    within = row_bound(m->chest_deflection_mm[c][i], m->speed_m_s, trial, d_scale) <= deflection_limit_mm;
                }
                if (within) {
                    v = trial;
                    pass = true;
                }
            }
        }
    }
    /* lowering a speed keeps every bound above (the rows are monotone) */
    return ig_fmax_f(v - IG_SAFETY_MAP_SPEED_GUARD_M_S, 0.0f);
}

float ig_safety_map_default_max_speed(const ig_safety_map *m, ig_region r, ig_contact_case c, float mass_kg)
{
    float v = 0.0f;
    if (map_ok(m) && region_ok(r) && case_ok(c) && ig_isfinite_f(mass_kg) && (mass_kg > 0.0f) &&
        (mass_kg <= m->mass_kg[NM - 1u])) {
        uint32_t i = index_at_or_above(m->mass_kg, NM, mass_kg);
        v = m->default_max_speed_m_s[r][c][i];
    }
    return v;
}

/* ---- validation ---------------------------------------------------------- */

static uint32_t crc_update(uint32_t crc, const float *data, size_t count)
{
    /* CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320) over the object bytes,
     * bitwise: no table in flash, and it runs once at start-up. */
    const unsigned char *p = (const unsigned char *)data;
    size_t n = count * sizeof(float);
    uint32_t c = crc;
    for (size_t k = 0u; k < n; k++) {
        c ^= (uint32_t)p[k];
        for (uint32_t b = 0u; b < 8u; b++) {
            uint32_t mask = 0u - (c & 1u);
            c = (c >> 1u) ^ (0xEDB88320u & mask);
        }
    }
    return c;
}

uint32_t ig_safety_map_crc32(const ig_safety_map *m)
{
    uint32_t c = 0xFFFFFFFFu;
    if (m != NULL) {
        c = crc_update(c, m->mass_kg, NM);
        c = crc_update(c, m->speed_m_s, NS);
        c = crc_update(c, &m->force_N[0][0][0][0], N_RC * NM * NS);
        c = crc_update(c, &m->chest_deflection_mm[0][0][0], (size_t)IG_CONTACT_COUNT * NM * NS);
        c = crc_update(c, &m->heavy_force_factor[0][0], N_RC);
        c = crc_update(c, m->heavy_deflection_factor, IG_CONTACT_COUNT);
        c = crc_update(c, &m->heavy_mass_max_kg, 1u);
        c = crc_update(c, m->default_force_limit_N, IG_REGION_COUNT);
        c = crc_update(c, &m->default_deflection_limit_mm, 1u);
        c = crc_update(c, &m->default_max_speed_m_s[0][0][0], N_RC * NM);
    }
    return c ^ 0xFFFFFFFFu;
}

static bool grid_ok(const float *g, uint32_t n)
{
    bool ok = true;
    for (uint32_t k = 0u; k < n; k++) {
        if (!ig_isfinite_f(g[k]) || ((k > 0u) && !(g[k] > g[k - 1u]))) {
            ok = false;
        }
    }
    return ok;
}

/* 0 ok, 1 non-finite, 2 negative or not monotone */
static uint32_t surface_check(const float (*s)[NS])
{
    uint32_t bad = 0u;
    for (uint32_t i = 0u; i < NM; i++) {
        for (uint32_t j = 0u; j < NS; j++) {
            float x = s[i][j];
            if (!ig_isfinite_f(x)) {
                bad = 1u;
            } else if (bad == 0u) {
                bool neg = x < 0.0f;
                bool dec_v = (j > 0u) && (x < s[i][j - 1u]);
                bool dec_m = (i > 0u) && (x < s[i - 1u][j]);
                if (neg || dec_v || dec_m) {
                    bad = 2u;
                }
            } else {
                /* already failed; keep scanning for a non-finite value */
            }
        }
    }
    return bad;
}

ig_status ig_safety_map_validate(const ig_safety_map *m)
{
    if (m == NULL) {
        return IG_E_ARG;
    }
    if ((m->magic != IG_SAFETY_MAP_MAGIC) || (m->format_version != IG_SAFETY_MAP_FORMAT_VERSION)) {
        return IG_E_FORMAT;
    }
    bool nonfinite = false;
    bool config = false;
    if (!grid_ok(m->mass_kg, NM) || !grid_ok(m->speed_m_s, NS)) {
        config = true;
    }
    if (!(m->mass_kg[0] > 0.0f) || (m->mass_kg[0] > IG_SAFETY_MAP_MASS_MIN_KG) ||
        (m->mass_kg[NM - 1u] < IG_SAFETY_MAP_MASS_MAX_KG) || (m->speed_m_s[0] != 0.0f) ||
        (m->speed_m_s[NS - 1u] < IG_SAFETY_MAP_SPEED_MAX_M_S)) {
        config = true;
    }
    for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
        for (uint32_t c = 0u; c < (uint32_t)IG_CONTACT_COUNT; c++) {
            uint32_t bad = surface_check(m->force_N[r][c]);
            nonfinite = nonfinite || (bad == 1u);
            config = config || (bad == 2u);
            float h = m->heavy_force_factor[r][c];
            nonfinite = nonfinite || !ig_isfinite_f(h);
            config = config || !(h >= 1.0f);
            const float *vd = m->default_max_speed_m_s[r][c];
            for (uint32_t i = 0u; i < NM; i++) {
                nonfinite = nonfinite || !ig_isfinite_f(vd[i]);
                config = config || !(vd[i] >= 0.0f) || (vd[i] > m->speed_m_s[NS - 1u]) ||
                         ((i > 0u) && (vd[i] > vd[i - 1u]));
            }
        }
        float lim = m->default_force_limit_N[r];
        nonfinite = nonfinite || !ig_isfinite_f(lim);
        config = config || !(lim > 0.0f);
    }
    for (uint32_t c = 0u; c < (uint32_t)IG_CONTACT_COUNT; c++) {
        uint32_t bad = surface_check(m->chest_deflection_mm[c]);
        nonfinite = nonfinite || (bad == 1u);
        config = config || (bad == 2u);
        float h = m->heavy_deflection_factor[c];
        nonfinite = nonfinite || !ig_isfinite_f(h);
        config = config || !(h >= 1.0f);
    }
    nonfinite = nonfinite || !ig_isfinite_f(m->heavy_mass_max_kg) || !ig_isfinite_f(m->default_deflection_limit_mm);
    config = config || !(m->heavy_mass_max_kg > m->mass_kg[NM - 1u]) || !(m->default_deflection_limit_mm > 0.0f);
    if (ig_safety_map_crc32(m) != m->crc32) {
        return IG_E_FORMAT;
    }
    if (nonfinite) {
        return IG_E_NONFINITE;
    }
    if (config) {
        return IG_E_CONFIG;
    }
    return IG_OK;
}

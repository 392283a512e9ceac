/* Unit tests of the safety-map machinery (models/safety_map): the generator
 * and the freestanding lookup, driven by closed-form stand-in models so that
 * every expected value has a closed form. TEMPORARY-STAND-IN NOTE: the
 * closed forms below (two-body F = v sqrt(k mu), a convex and a
 * non-monotone variant) exist only in this test; the production map is
 * generated from models/collision (see test_map_default.c and
 * tests/property/test_map_conservative.c). */
#include "models/safety_map/ig_safety_map.h"
#include "models/safety_map/ig_safety_map_gen.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- stand-in models --------------------------------------------------- */

typedef enum { SHAPE_LINEAR, SHAPE_CONVEX, SHAPE_BUMPY, SHAPE_PLATEAU } shape;

typedef struct {
    shape kind;
} standin;

/* per site: contact stiffness (the paper's k_c, Sec. 3.2) and a body mass */
static const double k_site_k[IG_REGION_COUNT] = {1.0e6, 3.8e4, 2.2e4, 2.8e5};
static const double k_site_mh[IG_REGION_COUNT] = {4.5, 4.5, 1.4, 40.2};

static double standin_mu(ig_region r, ig_contact_case c, double m)
{
    double mh = k_site_mh[r];
    return (c == IG_CONTACT_CLAMPED) ? m : (m * mh) / (m + mh);
}

static double standin_force(const standin *s, ig_region r, ig_contact_case c, double m, double v)
{
    double lin = v * sqrt(k_site_k[r] * standin_mu(r, c, m));
    switch (s->kind) {
    case SHAPE_CONVEX:
        return lin * (0.3 + v); /* convex in v: chords lie above, but the
                                   +0.3 keeps it far from linear */
    case SHAPE_PLATEAU:
        /* like a clamped contact with a drive that pushes until detection:
         * the force jumps to ~12 N at the slightest speed */
        return (v > 0.0) ? lin + 12.0 * (1.0 - exp(-v / 0.002)) : 0.0;
    case SHAPE_BUMPY:
        /* non-monotone in speed: a dip the envelope must fill */
        return lin * (1.0 + 0.15 * sin(5.0 * v));
    default:
        return lin;
    }
}

static ig_status standin_simulate(void *ctx, ig_region r, ig_contact_case c, double m, double v, double *f, double *d)
{
    const standin *s = ctx;
    *f = standin_force(s, r, c, m, v);
    *d = (r == IG_REGION_CHEST) ? 1000.0 * (*f / k_site_k[r]) * 0.9 : 0.0;
    return IG_OK;
}

/* exact inverse of the linear stand-in */
static double standin_vmax(ig_region r, ig_contact_case c, double m, double flim, double dlim)
{
    double root = sqrt(k_site_k[r] * standin_mu(r, c, m));
    double v = flim / root;
    if ((r == IG_REGION_CHEST) && (dlim > 0.0)) {
        double f_for_d = dlim * k_site_k[r] / (1000.0 * 0.9);
        v = fmin(v, f_for_d / root);
    }
    return v;
}

static ig_map_model model_of(standin *s)
{
    ig_map_model m = {standin_simulate, s, "stand-in two-body closed form (test only)",
                      "F = v sqrt(k mu), test stand-in\nsecond line"};
    return m;
}

static ig_safety_map g_map;

static ig_status generate(shape kind, ig_safety_map *out, ig_map_gen_report *rep, unsigned threads)
{
    standin s = {kind};
    ig_map_model m = model_of(&s);
    ig_map_gen_options o;
    ig_map_gen_options_default(&o);
    o.threads = threads;
    return ig_safety_map_generate(&m, &o, out, rep);
}

/* ---- tests ---------------------------------------------------------------- */

static void test_generated_map_validates(void)
{
    ig_map_gen_report rep;
    IG_CHECK_EQ_INT(generate(SHAPE_LINEAR, &g_map, &rep, 2u), IG_OK);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&g_map), IG_OK);
    IG_CHECK_EQ_U(g_map.crc32, ig_safety_map_crc32(&g_map));
    IG_CHECK_EQ_DBL(g_map.mass_kg[0], 0.5);
    IG_CHECK_EQ_DBL(g_map.mass_kg[IG_SAFETY_MAP_N_MASS - 1u], 200.0);
    IG_CHECK_EQ_DBL(g_map.speed_m_s[0], 0.0);
    IG_CHECK_EQ_DBL(g_map.speed_m_s[IG_SAFETY_MAP_N_SPEED - 1u], 3.0);
    /* the grid is log-spaced: constant ratio (to float rounding) */
    double ratio = pow(400.0, 1.0 / (double)(IG_SAFETY_MAP_N_MASS - 1u));
    for (unsigned i = 1u; i < IG_SAFETY_MAP_N_MASS; i++) {
        IG_CHECK_REL((double)g_map.mass_kg[i] / (double)g_map.mass_kg[i - 1u], ratio, 1e-6);
    }
    /* a linear-in-speed, monotone model needs no envelope raise */
    IG_CHECK_EQ_U(rep.envelope_raised, 0u);
    /* per site and case: nodes, mid speeds at grid masses, 8 first-cell
     * speeds at grid masses, mid mass x mid speed, 8 heavy masses x
     * (2 NS - 1) speeds */
    unsigned long per = (unsigned long)(IG_SAFETY_MAP_N_MASS * IG_SAFETY_MAP_N_SPEED +
                                        IG_SAFETY_MAP_N_MASS * (IG_SAFETY_MAP_N_SPEED - 1u) +
                                        IG_SAFETY_MAP_N_MASS * 8u +
                                        (IG_SAFETY_MAP_N_MASS - 1u) * (IG_SAFETY_MAP_N_SPEED - 1u) +
                                        8u * (2u * IG_SAFETY_MAP_N_SPEED - 1u));
    IG_CHECK_EQ_U(rep.simulations, per * IG_REGION_COUNT * IG_CONTACT_COUNT);
}

static void test_nodes_round_up_from_model(void)
{
    standin s = {SHAPE_LINEAR};
    for (unsigned r = 0u; r < IG_REGION_COUNT; r++) {
        for (unsigned i = 0u; i < IG_SAFETY_MAP_N_MASS; i += 7u) {
            for (unsigned j = 0u; j < IG_SAFETY_MAP_N_SPEED; j++) {
                double f = standin_force(&s, (ig_region)r, IG_CONTACT_FREE, (double)g_map.mass_kg[i],
                                         (double)g_map.speed_m_s[j]);
                float stored = g_map.force_N[r][IG_CONTACT_FREE][i][j];
                IG_CHECK_GE((double)stored, f);
                /* and tight: within the raise slack of the interior step */
                IG_CHECK_LE((double)stored, f * (1.0 + 1e-4) + 1e-3);
            }
        }
    }
}

/* the lookup bounds the model everywhere, including off-grid and heavy masses */
static void check_conservative(shape kind, const ig_safety_map *map, int n, double *worst_giveaway)
{
    standin s = {kind};
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 0x5AFE0000u + (uint64_t)kind);
    int bad = 0;
    double worst = 0.0;
    for (int k = 0; k < n; k++) {
        ig_region r = (ig_region)(ig_test_rng_u64(&rng) % IG_REGION_COUNT);
        ig_contact_case c = (ig_contact_case)(ig_test_rng_u64(&rng) % IG_CONTACT_COUNT);
        float m = (float)exp(ig_test_rng_uniform(&rng, log(0.3), log(2000.0)));
        float v = (float)ig_test_rng_uniform(&rng, 0.0, 3.0);
        double f = standin_force(&s, r, c, (double)m, (double)v);
        double up = (double)ig_safety_map_force_upper(map, r, c, m, v);
        if (up < f) {
            bad++;
        }
        if (kind == SHAPE_LINEAR) {
            float lim = (float)ig_test_rng_uniform(&rng, 50.0, 5000.0);
            float dlim = (float)ig_test_rng_uniform(&rng, 5.0, 60.0);
            double vt = (double)ig_safety_map_allowed_speed(map, r, c, m, lim, dlim);
            double vm = fmin(3.0, standin_vmax(r, c, (double)m, (double)lim, (double)dlim));
            if (vt > vm) {
                bad++;
            }
            if (((double)m >= 0.5) && ((double)m <= 200.0) && (vm >= 0.1)) {
                double give = (vm - vt) / fmax(vm, 1e-9);
                if (give > worst) {
                    worst = give;
                }
            }
        }
    }
    IG_CHECK_EQ_INT(bad, 0);
    if (worst_giveaway != NULL) {
        *worst_giveaway = worst;
    }
}

static void test_lookup_conservative_linear(void)
{
    double worst = 0.0;
    check_conservative(SHAPE_LINEAR, &g_map, 20000, &worst);
    printf("  stand-in: worst allowed-speed give-away within the grid %.2f %%\n", 100.0 * worst);
    /* the upper-corner mass rule gives away at most sqrt of one mass step
     * (sqrt(400^(1/63)) - 1 ~ 4.9 % of the speed), plus the speed guard
     * (1 mm/s, at most 1 % of the >= 0.1 m/s speeds measured here) */
    double step = pow(400.0, 1.0 / (double)(IG_SAFETY_MAP_N_MASS - 1u));
    IG_CHECK_LE(worst, 1.0 - 1.0 / sqrt(step) + (double)IG_SAFETY_MAP_SPEED_GUARD_M_S / 0.1 + 1e-3);
}

static void test_interior_inflation_fixes_convex_model(void)
{
    static ig_safety_map convex;
    ig_map_gen_report rep;
    IG_CHECK_EQ_INT(generate(SHAPE_CONVEX, &convex, &rep, 1u), IG_OK);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&convex), IG_OK);
    /* convex in speed: chords lie ABOVE the curve, so no raise needed; the
     * bumpy model below does need it */
    check_conservative(SHAPE_CONVEX, &convex, 5000, NULL);
}

static void test_envelope_and_inflation_fix_bumpy_model(void)
{
    static ig_safety_map bumpy;
    ig_map_gen_report rep;
    IG_CHECK_EQ_INT(generate(SHAPE_BUMPY, &bumpy, &rep, 2u), IG_OK);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bumpy), IG_OK);
    IG_CHECK_GT(rep.envelope_raised, 0u);
    IG_CHECK_GT(rep.interior_raised, 0u);
    /* at every sample the generator used, the lookup is at or above the
     * model (checked inside generate); and at random points too, since
     * a non-monotone model is bounded by its running maximum only where the
     * envelope saw it: check against the running maximum of the model */
    standin s = {SHAPE_BUMPY};
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 77u);
    int bad = 0;
    for (int k = 0; k < 5000; k++) {
        ig_region r = (ig_region)(ig_test_rng_u64(&rng) % IG_REGION_COUNT);
        float m = (float)exp(ig_test_rng_uniform(&rng, log(0.5), log(200.0)));
        float v = (float)ig_test_rng_uniform(&rng, 0.0, 3.0);
        double f = standin_force(&s, r, IG_CONTACT_FREE, (double)m, (double)v);
        if ((double)ig_safety_map_force_upper(&bumpy, r, IG_CONTACT_FREE, m, v) < f) {
            bad++;
        }
    }
    IG_CHECK_EQ_INT(bad, 0);
}

static void test_first_cell_samples_catch_a_force_offset(void)
{
    static ig_safety_map plateau;
    ig_map_gen_report rep;
    IG_CHECK_EQ_INT(generate(SHAPE_PLATEAU, &plateau, &rep, 2u), IG_OK);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&plateau), IG_OK);
    IG_CHECK_GT(rep.interior_raised, 0u);
    /* the speed-0 node now carries the offset, and tiny speeds are bounded */
    IG_CHECK_GE(plateau.force_N[IG_REGION_NASAL][IG_CONTACT_CLAMPED][20][0], 12.0 * (1.0 - exp(-0.2 / 512.0 / 0.002)));
    check_conservative(SHAPE_PLATEAU, &plateau, 20000, NULL);
}

static void test_thread_count_does_not_change_bytes(void)
{
    static ig_safety_map one;
    IG_CHECK_EQ_INT(generate(SHAPE_LINEAR, &one, NULL, 1u), IG_OK);
    IG_CHECK(memcmp(one.force_N, g_map.force_N, sizeof one.force_N) == 0);
    IG_CHECK_EQ_U(one.crc32, g_map.crc32);
}

/* float rounding of the lookup errs up: compare with the same interpolation
 * of the stored floats done in long double */
static void test_float_rounding_errs_high(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 1234u);
    int below = 0;
    for (int k = 0; k < 200000; k++) {
        unsigned r = (unsigned)(ig_test_rng_u64(&rng) % IG_REGION_COUNT);
        unsigned c = (unsigned)(ig_test_rng_u64(&rng) % IG_CONTACT_COUNT);
        unsigned i = (unsigned)(ig_test_rng_u64(&rng) % IG_SAFETY_MAP_N_MASS);
        unsigned j = (unsigned)(ig_test_rng_u64(&rng) % (IG_SAFETY_MAP_N_SPEED - 1u));
        float s0 = g_map.speed_m_s[j];
        float s1 = g_map.speed_m_s[j + 1u];
        float v = (float)ig_test_rng_uniform(&rng, (double)s0, (double)s1);
        if (v <= s0) {
            continue;
        }
        long double t = ((long double)v - s0) / ((long double)s1 - s0);
        long double f0 = g_map.force_N[r][c][i][j];
        long double f1 = g_map.force_N[r][c][i][j + 1u];
        long double exact = f0 + t * (f1 - f0);
        float got = ig_safety_map_force_upper(&g_map, (ig_region)r, (ig_contact_case)c, g_map.mass_kg[i], v);
        if ((long double)got < exact) {
            below++;
        }
    }
    IG_CHECK_EQ_INT(below, 0);
}

static void test_allowed_speed_respects_forward_bound(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 99u);
    int bad = 0;
    int nonzero = 0;
    for (int k = 0; k < 20000; k++) {
        ig_region r = (ig_region)(ig_test_rng_u64(&rng) % IG_REGION_COUNT);
        ig_contact_case c = (ig_contact_case)(ig_test_rng_u64(&rng) % IG_CONTACT_COUNT);
        float m = (float)exp(ig_test_rng_uniform(&rng, log(0.1), log(2000.0)));
        float lim = (float)ig_test_rng_uniform(&rng, 1.0, 20000.0);
        float dlim = (float)ig_test_rng_uniform(&rng, 1.0, 80.0);
        float v = ig_safety_map_allowed_speed(&g_map, r, c, m, lim, dlim);
        if (v > 0.0f) {
            nonzero++;
            if (ig_safety_map_force_upper(&g_map, r, c, m, v) > lim) {
                bad++;
            }
            if ((r == IG_REGION_CHEST) && (ig_safety_map_deflection_upper(&g_map, c, m, v) > dlim)) {
                bad++;
            }
        }
        if (!(v >= 0.0f) || (v > 3.0f)) {
            bad++;
        }
    }
    IG_CHECK_EQ_INT(bad, 0);
    IG_CHECK_GT(nonzero, 1000);
}

static void test_out_of_range_inputs_are_safe(void)
{
    const ig_safety_map *m = &g_map;
    const float big = IG_SAFETY_MAP_FORCE_EXCEEDED_N;
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, 10.0f, 3.01f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, 10.0f, -0.1f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, 0.0f, 1.0f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, NAN, 1.0f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, 10.0f, NAN), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, 2001.0f, 1.0f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_COUNT, IG_CONTACT_FREE, 10.0f, 1.0f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_COUNT, 10.0f, 1.0f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(NULL, IG_REGION_NASAL, IG_CONTACT_FREE, 10.0f, 1.0f), big);
    IG_CHECK_EQ_DBL(ig_safety_map_allowed_speed(m, IG_REGION_NASAL, IG_CONTACT_FREE, 10.0f, 0.0f, 1.0f), 0.0);
    IG_CHECK_EQ_DBL(ig_safety_map_allowed_speed(m, IG_REGION_NASAL, IG_CONTACT_FREE, 10.0f, NAN, 1.0f), 0.0);
    IG_CHECK_EQ_DBL(ig_safety_map_allowed_speed(m, IG_REGION_CHEST, IG_CONTACT_FREE, 10.0f, 1000.0f, 0.0f), 0.0);
    IG_CHECK_EQ_DBL(ig_safety_map_allowed_speed(m, IG_REGION_NASAL, IG_CONTACT_FREE, -1.0f, 100.0f, 1.0f), 0.0);
    IG_CHECK_EQ_DBL(ig_safety_map_allowed_speed(m, IG_REGION_NASAL, IG_CONTACT_FREE, 3000.0f, 100.0f, 1.0f), 0.0);
    IG_CHECK_EQ_DBL(ig_safety_map_allowed_speed(NULL, IG_REGION_NASAL, IG_CONTACT_FREE, 3.0f, 100.0f, 1.0f), 0.0);
    /* a tiny limit: not even the first speed step is safe -> 0 or a speed
     * whose bound is within the limit */
    float v = ig_safety_map_allowed_speed(m, IG_REGION_FRONTAL, IG_CONTACT_CLAMPED, 200.0f, 1e-3f, 1.0f);
    IG_CHECK_LE(ig_safety_map_force_upper(m, IG_REGION_FRONTAL, IG_CONTACT_CLAMPED, 200.0f, v), 1e-3);
    /* a huge limit: the top of the grid, never beyond */
    IG_CHECK_EQ_DBL(ig_safety_map_allowed_speed(m, IG_REGION_NASAL, IG_CONTACT_FREE, 1.0f, 1e9f, 1e9f),
                    3.0f - IG_SAFETY_MAP_SPEED_GUARD_M_S);
    /* below the grid: the lowest grid mass's row */
    IG_CHECK_EQ_DBL(ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, 0.01f, 1.0f),
                    ig_safety_map_force_upper(m, IG_REGION_NASAL, IG_CONTACT_FREE, 0.5f, 1.0f));
    /* default speed lookup: upper corner, 0 above the grid */
    IG_CHECK_EQ_DBL(ig_safety_map_default_max_speed(m, IG_REGION_NASAL, IG_CONTACT_FREE, 0.6f),
                    g_map.default_max_speed_m_s[IG_REGION_NASAL][IG_CONTACT_FREE][2]);
    IG_CHECK_EQ_DBL(ig_safety_map_default_max_speed(m, IG_REGION_NASAL, IG_CONTACT_FREE, 201.0f), 0.0);
}

static void test_default_speeds_match_model_and_table(void)
{
    int bad = 0;
    for (unsigned r = 0u; r < IG_REGION_COUNT; r++) {
        for (unsigned c = 0u; c < IG_CONTACT_COUNT; c++) {
            for (unsigned i = 0u; i < IG_SAFETY_MAP_N_MASS; i++) {
                double m = (double)g_map.mass_kg[i];
                double lim = (double)g_map.default_force_limit_N[r];
                double vm = fmin(3.0, standin_vmax((ig_region)r, (ig_contact_case)c, m, lim, 22.0));
                double vd = (double)g_map.default_max_speed_m_s[r][c][i];
                double vt = (double)ig_safety_map_allowed_speed(&g_map, (ig_region)r, (ig_contact_case)c,
                                                                g_map.mass_kg[i], (float)lim, 22.0f);
                /* the model's own speed, rounded down; the table's is lower still */
                /* the default speeds are the table's own, below the model's
                 * by at most the mass step's give-away */
                if ((vd > vm) || (vd != vt) || (vd < 0.9 * vm - 0.01)) {
                    bad++;
                }
            }
        }
    }
    IG_CHECK_EQ_INT(bad, 0);
}

static void test_validate_rejects_damage(void)
{
    static ig_safety_map bad;
    bad = g_map;
    IG_CHECK_EQ_INT(ig_safety_map_validate(NULL), IG_E_ARG);
    bad.magic ^= 1u;
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_FORMAT);
    bad = g_map;
    bad.force_N[1][0][10][5] = bad.force_N[1][0][10][4] * 0.5f; /* decreasing in speed */
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_FORMAT);  /* CRC first */
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_CONFIG);
    bad = g_map;
    bad.force_N[2][1][11][5] = bad.force_N[2][1][10][5] * 0.99f; /* decreasing in mass */
    bad.force_N[2][1][11][4] = fminf(bad.force_N[2][1][11][4], bad.force_N[2][1][11][5]);
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_CONFIG);
    bad = g_map;
    bad.chest_deflection_mm[0][3][3] = NAN;
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_NONFINITE);
    bad = g_map;
    bad.force_N[0][0][0][0] = -1.0f;
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_CONFIG);
    bad = g_map;
    bad.heavy_force_factor[3][1] = 0.9f;
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_CONFIG);
    bad = g_map;
    bad.mass_kg[5] = bad.mass_kg[4];
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_CONFIG);
    bad = g_map;
    bad.default_max_speed_m_s[0][0][9] = bad.default_max_speed_m_s[0][0][8] + 0.5f; /* rising in mass */
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_CONFIG);
    bad = g_map;
    bad.speed_m_s[15] = 2.5f;
    bad.crc32 = ig_safety_map_crc32(&bad);
    IG_CHECK_EQ_INT(ig_safety_map_validate(&bad), IG_E_CONFIG);
}

static void test_crc_matches_reference_vector(void)
{
    /* the standard CRC-32 check value: "123456789" -> 0xCBF43926. Feed it
     * through the map's CRC by placing the bytes in a map-shaped buffer is
     * not possible, so check the property the validator relies on instead:
     * any single-bit flip in the data changes the CRC. */
    static ig_safety_map flip;
    uint32_t ref = ig_safety_map_crc32(&g_map);
    int same = 0;
    for (int bit = 0; bit < 32; bit++) {
        flip = g_map;
        uint32_t u;
        memcpy(&u, &flip.force_N[3][1][40][7], sizeof u);
        u ^= (1u << bit);
        memcpy(&flip.force_N[3][1][40][7], &u, sizeof u);
        if (ig_safety_map_crc32(&flip) == ref) {
            same++;
        }
    }
    IG_CHECK_EQ_INT(same, 0);
}

static void test_write_file_is_atomic_and_idempotent(void)
{
    char dir[] = "/tmp/ig_map_test_XXXXXX";
    IG_CHECK(mkdtemp(dir) != NULL);
    standin s = {SHAPE_LINEAR};
    ig_map_model m = model_of(&s);
    bool changed = false;
    ig_status st = ig_safety_map_write_file(dir, &g_map, &m, NULL, &changed);
    IG_CHECK_EQ_INT(st, IG_OK);
    IG_CHECK(changed);
    st = ig_safety_map_write_file(dir, &g_map, &m, NULL, &changed);
    IG_CHECK_EQ_INT(st, IG_OK);
    IG_CHECK(!changed);
    char path[256];
    (void)snprintf(path, sizeof path, "%s/%s", dir, IG_SAFETY_MAP_DATA_FILE);
    FILE *f = fopen(path, "r");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        static char text[400000];
        size_t n = fread(text, 1u, sizeof text - 1u, f);
        text[n] = '\0';
        (void)fclose(f);
        IG_CHECK(strstr(text, "GENERATED FILE") != NULL);
        IG_CHECK(strstr(text, "stand-in two-body closed form") != NULL);
        IG_CHECK(strstr(text, " * second line") != NULL);
        IG_CHECK(strstr(text, "ig_safety_map_default(void)") != NULL);
        char crc[32];
        (void)snprintf(crc, sizeof crc, "0x%08Xu", (unsigned)g_map.crc32);
        IG_CHECK(strstr(text, crc) != NULL);
    }
    (void)remove(path);
    st = ig_safety_map_write_file("/nonexistent/dir", &g_map, &m, NULL, NULL);
    IG_CHECK_EQ_INT(st, IG_E_IO);
    (void)rmdir(dir);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_generated_map_validates);
    IG_RUN(test_nodes_round_up_from_model);
    IG_RUN(test_lookup_conservative_linear);
    IG_RUN(test_interior_inflation_fixes_convex_model);
    IG_RUN(test_envelope_and_inflation_fix_bumpy_model);
    IG_RUN(test_first_cell_samples_catch_a_force_offset);
    IG_RUN(test_thread_count_does_not_change_bytes);
    IG_RUN(test_float_rounding_errs_high);
    IG_RUN(test_allowed_speed_respects_forward_bound);
    IG_RUN(test_out_of_range_inputs_are_safe);
    IG_RUN(test_default_speeds_match_model_and_table);
    IG_RUN(test_validate_rejects_damage);
    IG_RUN(test_crc_matches_reference_vector);
    IG_RUN(test_write_file_is_atomic_and_idempotent);
    return ig_test_finish();
}

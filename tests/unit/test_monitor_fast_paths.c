/* The monitor's per-cycle shortcuts give exactly what the general paths
 * give (ig_monitor_limit.c, performance work):
 *  - the predicted forces of a point (ig_monitor_point_forces: the map's
 *    force bound from the point's mass index and one speed interval for all
 *    regions) equal ig_monitor_predicted_force_case (which calls
 *    ig_safety_map_force_upper) bit for bit, over random, grid, heavy,
 *    out-of-range and non-finite masses and speeds, for every basis;
 *  - the allowed speed from the contact-reduced grid (MAP basis) equals the
 *    per-contact reduction and binds the same contact case;
 *  - the mass index of each point evaluation (a fixed-step bisection) is the
 *    count of grid masses below the mass (the linear scan it replaced);
 *  - the fused point velocities equal ig_rbd_point_velocity_f bit for bit. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"
#include "models/core/ig_assert.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static ig_monitor_config g_cfg;
static ig_monitor_state g_s;

static uint32_t linear_mass_index(const ig_monitor_state *s, float m)
{
    uint32_t idx = 0u;
    for (uint32_t i = 0u; i < IG_MONITOR_MASS_GRID; i++) {
        idx += (s->grid_mass_kg[i] < m) ? 1u : 0u;
    }
    return idx;
}

/* bitwise equality, NaN never expected here */
static bool same_bits(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static float random_mass(ig_test_rng *rng, const ig_monitor_state *s)
{
    const unsigned kind = (unsigned)((uint32_t)ig_test_rng_u64(rng) % 8u);
    const float top = s->cfg.map->mass_kg[IG_SAFETY_MAP_N_MASS - 1u];
    switch (kind) {
    case 0:
        return s->grid_mass_kg[(uint32_t)ig_test_rng_u64(rng) % IG_MONITOR_MASS_GRID];
    case 1:
        return top;
    case 2:
        return s->cfg.map->heavy_mass_max_kg * (float)ig_test_rng_uniform(rng, 0.999, 1.001);
    case 3: {
        static const float odd[] = {0.0f, -1.0f, NAN, INFINITY, 1.0e4f, 1.0e-6f};
        return odd[(uint32_t)ig_test_rng_u64(rng) % 6u];
    }
    default:
        return (float)exp(ig_test_rng_uniform(rng, log(0.05), log(3000.0)));
    }
}

static float random_speed(ig_test_rng *rng, const ig_safety_map *m)
{
    const unsigned kind = (unsigned)((uint32_t)ig_test_rng_u64(rng) % 8u);
    switch (kind) {
    case 0:
        return m->speed_m_s[(uint32_t)ig_test_rng_u64(rng) % IG_SAFETY_MAP_N_SPEED];
    case 1: {
        static const float odd[] = {0.0f, -0.01f, NAN, INFINITY, 3.5f, 1.0e-7f};
        return odd[(uint32_t)ig_test_rng_u64(rng) % 6u];
    }
    case 2:
        return m->speed_m_s[IG_SAFETY_MAP_N_SPEED - 1u];
    default:
        return (float)ig_test_rng_uniform(rng, 0.0, 3.1);
    }
}

static void test_point_forces_equal_the_general_path(void)
{
    const char *names[] = {"panda", "iiwa14", "ur5e"};
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 2027u);
    long compared = 0;
    for (int n = 0; n < 3; n++) {
        for (int variant = 0; variant < 6; variant++) {
            ig_monitor_config_default(&g_cfg, ig_robot_find(names[n]));
            g_cfg.basis = (ig_monitor_basis)(variant % 3);
            if (variant >= 3) {
                /* frontal guarded, one contact case, another uncertainty */
                g_cfg.region_guarded[IG_REGION_FRONTAL] = true;
                g_cfg.contact_guarded[IG_CONTACT_FREE] = (variant != 4);
                g_cfg.contact_guarded[IG_CONTACT_CLAMPED] = (variant != 5);
                g_cfg.model_uncertainty_factor = 2.0f;
            }
            ig_assert_reset();
            if (!IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK)) {
                return;
            }
            for (int t = 0; t < 4000; t++) {
                ig_monitor_point_eval e;
                memset(&e, 0, sizeof e);
                e.mass_kg = random_mass(&rng, &g_s);
                e.mass_index = linear_mass_index(&g_s, e.mass_kg);
                for (unsigned r = 0; r < IG_REGION_COUNT; r++) {
                    e.binding_contact[r] = (uint8_t)((uint32_t)ig_test_rng_u64(&rng) % IG_CONTACT_COUNT);
                }
                const float v = random_speed(&rng, g_cfg.map);
                float f[IG_REGION_COUNT];
                float lim[IG_REGION_COUNT];
                ig_monitor_point_forces(&g_s, &e, v, f, lim);
                for (unsigned r = 0; r < IG_REGION_COUNT; r++) {
                    float lref = 0.0f;
                    float fref = 0.0f;
                    if (g_cfg.region_guarded[r]) {
                        fref = ig_monitor_predicted_force_case(&g_cfg, (ig_region)r,
                                                               (ig_contact_case)e.binding_contact[r], e.mass_kg, v,
                                                               &lref);
                    }
                    if (!IG_CHECK(same_bits(f[r], fref)) || !IG_CHECK(same_bits(lim[r], lref))) {
                        printf("  %s basis %d region %u mass %.9g speed %.9g: %.9g vs %.9g\n", names[n],
                               (int)g_cfg.basis, r, (double)e.mass_kg, (double)v, (double)f[r], (double)fref);
                        return;
                    }
                    compared++;
                }
            }
        }
    }
    printf("  %ld forces compared bit for bit\n", compared);
    IG_CHECK_EQ_INT(ig_assert_failed(), false);
}

static void test_reduced_grid_equals_the_per_contact_reduction(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 99u);
    for (int variant = 0; variant < 3; variant++) {
        ig_monitor_config_default(&g_cfg, ig_robot_find("panda"));
        g_cfg.region_guarded[IG_REGION_FRONTAL] = true;
        g_cfg.contact_guarded[IG_CONTACT_FREE] = (variant != 1);
        g_cfg.contact_guarded[IG_CONTACT_CLAMPED] = (variant != 2);
        IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
        for (int t = 0; t < 5000; t++) {
            const float m = random_mass(&rng, &g_s);
            const uint32_t idx = linear_mass_index(&g_s, m);
            const bool ok = (m > 0.0f) && (idx < IG_MONITOR_MASS_GRID);
            for (unsigned r = 0; r < IG_REGION_COUNT; r++) {
                /* the reduction allowed_speed_at did per query before */
                float vref = IG_MONITOR_V_UNLIMITED_M_S;
                uint8_t bref = 0u;
                for (unsigned c = 0; c < IG_CONTACT_COUNT; c++) {
                    const float vc = ok ? g_s.grid_v_allowed_m_s[r][c][idx] : 0.0f;
                    if (g_cfg.contact_guarded[c] && (vc < vref)) {
                        vref = vc;
                        bref = (uint8_t)c;
                    }
                }
                uint8_t b = 7u;
                const float v = ig_monitor_allowed_speed_fast(&g_s, (ig_region)r, m, &b);
                if (!IG_CHECK(same_bits(v, vref)) || !IG_CHECK_EQ_INT(b, bref)) {
                    printf("  mass %.9g region %u: %.9g vs %.9g\n", (double)m, r, (double)v, (double)vref);
                    return;
                }
            }
        }
    }
}

static void test_eval_mass_index_and_velocities(void)
{
    const char *names[] = {"panda", "panda_hand", "iiwa14", "ur5e"};
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 7u);
    for (int n = 0; n < 4; n++) {
        const ig_robot_desc *d = ig_robot_find(names[n]);
        ig_monitor_config_default(&g_cfg, d);
        ig_assert_reset();
        IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
        for (int t = 0; t < 500; t++) {
            float q[IG_MAX_JOINTS] = {0};
            float dqm[IG_MAX_JOINTS] = {0};
            float dqc[IG_MAX_JOINTS] = {0};
            for (unsigned j = 0; j < d->n_joints; j++) {
                q[j] = (float)ig_test_rng_uniform(&rng, d->joints[j].pos_min, d->joints[j].pos_max);
                dqm[j] = (float)ig_test_rng_uniform(&rng, -d->joints[j].vel_max, d->joints[j].vel_max);
                dqc[j] = (t % 5 == 0) ? 0.0f : (float)ig_test_rng_uniform(&rng, -1.0, 1.0);
            }
            if (!IG_CHECK_EQ_INT(ig_rbd_update_f(&g_s.model, q, &g_s.rbd), IG_OK)) {
                return;
            }
            for (uint8_t p = 0; p < d->n_points; p++) {
                ig_monitor_point_eval e;
                float vm[3];
                float vc[3];
                ig_monitor_cycle cy;
                ig_monitor_prepare_cycle(&g_s, dqm, dqc, &cy);
                ig_monitor_eval_point(&g_s, &cy, p, dqm, dqc, &e);
                ig_rbd_point_velocity_f(&g_s.rbd, p, dqm, vm);
                ig_rbd_point_velocity_f(&g_s.rbd, p, dqc, vc);
                for (int k = 0; k < 3; k++) {
                    IG_CHECK(same_bits(e.v_meas_m_s[k], vm[k]));
                    IG_CHECK(same_bits(e.v_cmd_m_s[k], vc[k]));
                }
                IG_CHECK_EQ_U(e.mass_index, linear_mass_index(&g_s, e.mass_kg));
            }
        }
        IG_CHECK_EQ_INT(ig_assert_failed(), false);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_point_forces_equal_the_general_path);
    IG_RUN(test_reduced_grid_equals_the_per_contact_reduction);
    IG_RUN(test_eval_mass_index_and_velocities);
    return ig_test_finish();
}

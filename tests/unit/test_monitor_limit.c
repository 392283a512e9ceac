/* Unit tests of the monitor's per-point physics (ig_monitor_limit.c): the
 * heaviest mass over the transition arc against brute-force sampling, the
 * point's scale factor against the closed form of ISO/TS 15066 A.4 in
 * double, the height zones at their boundary, the basis selection, and
 * the target test vectors. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"
#include "models/core/ig_assert.h"
#include "models/iso15066/ig_iso15066.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <string.h>

static ig_monitor_config g_cfg;
static ig_monitor_state g_s;
static ig_monitor_inputs g_in;
static ig_monitor_outputs g_out;

static double quad_d(const double a[6], const double u[3])
{
    return a[0] * u[0] * u[0] + a[1] * u[1] * u[1] + a[2] * u[2] * u[2] +
           2.0 * (a[3] * u[0] * u[1] + a[4] * u[0] * u[2] + a[5] * u[1] * u[2]);
}

static void random_unit(ig_test_rng *r, double u[3])
{
    double n = 0.0;
    do {
        for (int i = 0; i < 3; i++) {
            u[i] = ig_test_rng_uniform(r, -1.0, 1.0);
        }
        n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    } while (n < 0.1);
    for (int i = 0; i < 3; i++) {
        u[i] /= n;
    }
}

static void test_arc_mass_is_the_heaviest_on_the_arc(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 77u);
    double worst_under = 0.0;
    double worst_over = 0.0;
    for (int t = 0; t < 3000; t++) {
        /* A = B B^T + small: a PSD form like Lambda_v^-1 (1/kg) */
        double b[9];
        for (int i = 0; i < 9; i++) {
            b[i] = ig_test_rng_uniform(&rng, -0.7, 0.7);
        }
        double a[6];
        double full[3][3];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                full[i][j] = 0.0;
                for (int k = 0; k < 3; k++) {
                    full[i][j] += b[i * 3 + k] * b[j * 3 + k];
                }
            }
        }
        a[0] = full[0][0] + 0.01;
        a[1] = full[1][1] + 0.01;
        a[2] = full[2][2] + 0.01;
        a[3] = full[0][1];
        a[4] = full[0][2];
        a[5] = full[1][2];
        double u1[3];
        double u2[3];
        random_unit(&rng, u1);
        random_unit(&rng, u2);
        /* brute force over the shorter arc: normalised linear interpolation */
        double qmin = 1e300;
        for (int k = 0; k <= 4000; k++) {
            double s = (double)k / 4000.0;
            double w[3];
            for (int i = 0; i < 3; i++) {
                w[i] = (1.0 - s) * u1[i] + s * u2[i];
            }
            double n = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            if (n < 1e-9) {
                continue;
            }
            for (int i = 0; i < 3; i++) {
                w[i] /= n;
            }
            qmin = fmin(qmin, quad_d(a, w));
        }
        double m_true = 1.0 / qmin;
        float af[6];
        float u1f[3];
        float u2f[3];
        for (int i = 0; i < 6; i++) {
            af[i] = (float)a[i];
        }
        for (int i = 0; i < 3; i++) {
            u1f[i] = (float)u1[i];
            u2f[i] = (float)u2[i];
        }
        double m = (double)ig_monitor_arc_mass_kg(af, u1f, u2f);
        worst_under = fmax(worst_under, (m_true - m) / m_true);
        worst_over = fmax(worst_over, (m - m_true) / m_true);
    }
    /* never lighter than the heaviest direction on the arc (errs heavy) */
    IG_CHECK_LE(worst_under, 0.0);
    /* and not much heavier: the margin plus the sampling resolution */
    IG_CHECK_LE(worst_over, 5e-3);
}

static void test_arc_mass_degenerate_directions(void)
{
    const float a[6] = {0.2f, 0.1f, 0.05f, 0.0f, 0.0f, 0.0f};
    const float x[3] = {1.0f, 0.0f, 0.0f};
    const float mx[3] = {-1.0f, 0.0f, 0.0f};
    const float z[3] = {0.0f, 0.0f, 1.0f};
    /* same direction: the endpoint mass (inflated) */
    double m = (double)ig_monitor_arc_mass_kg(a, x, x);
    IG_CHECK_GE(m, 5.0);
    IG_CHECK_LE(m, 5.0 * 1.01);
    /* opposite directions: same quadratic form at both ends */
    m = (double)ig_monitor_arc_mass_kg(a, x, mx);
    IG_CHECK_GE(m, 5.0);
    /* x to z: the arc passes no heavier direction than z (20 kg) */
    m = (double)ig_monitor_arc_mass_kg(a, x, z);
    IG_CHECK_GE(m, 20.0);
    IG_CHECK_LE(m, 20.0 * 1.01);
    /* a singular form: the cap */
    const float sing[6] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    IG_CHECK_EQ_DBL(ig_monitor_arc_mass_kg(sing, x, z), IG_RBD_MASS_CAP_KG);
}

/* Brings the monitor to RUN at q (standstill). */
static void run_at(const ig_robot_desc *d, const float *q)
{
    ig_assert_reset();
    IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
    ig_monitor_inputs_clear(&g_in);
    for (int k = 0; k < (int)g_cfg.startup_cycles; k++) {
        for (int j = 0; j < (int)d->n_joints; j++) {
            g_in.q_rad[j] = q[j];
            g_in.dq_rad_s[j] = 0.0f;
            g_in.meas_age_cycles[j] = 0u;
            g_in.dq_cmd_rad_s[j] = 0.0f;
            g_in.cmd_age_cycles[j] = 0u;
        }
        ig_monitor_step(&g_s, &g_in, &g_out);
    }
    IG_CHECK_EQ_INT(g_out.state, IG_MONITOR_RUN);
}

static void test_alpha_matches_the_iso_closed_form(void)
{
    /* ISO basis, nasal (face) only, transient (free) contact only: the
     * allowed speed is F_T / sqrt(mu k) (A.4); alpha = (v - a(T+L)) / |v_cmd| */
    const ig_robot_desc *d = ig_robot_find("panda");
    ig_monitor_config_default(&g_cfg, d);
    g_cfg.basis = IG_MONITOR_BASIS_ISO;
    g_cfg.map = NULL;
    memset(g_cfg.region_guarded, 0, sizeof g_cfg.region_guarded);
    g_cfg.region_guarded[IG_REGION_NASAL] = true; /* face: ISO gives the quasi-static limit for it */
    g_cfg.contact_guarded[IG_CONTACT_CLAMPED] = false;
    g_cfg.point_mask = 1u; /* the flange only */
    g_cfg.capsule_mask = 0u; /* and none of the surface's capsules */
    ig_rbd_model_d md;
    ig_rbd_state_d sd;
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&md, d), IG_OK);
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 5u);
    int clamped = 0;
    for (int t = 0; t < 200; t++) {
        float q[IG_MAX_JOINTS];
        double qd[IG_MAX_JOINTS];
        for (int j = 0; j < (int)d->n_joints; j++) {
            q[j] = (float)ig_test_rng_uniform(&rng, d->joints[j].pos_min, d->joints[j].pos_max);
            qd[j] = (double)q[j];
        }
        run_at(d, q);
        double dq[IG_MAX_JOINTS] = {0};
        for (int j = 0; j < (int)d->n_joints; j++) {
            g_in.dq_cmd_rad_s[j] = (float)ig_test_rng_uniform(&rng, -1.0, 1.0);
            dq[j] = (double)g_in.dq_cmd_rad_s[j];
        }
        ig_monitor_step(&g_s, &g_in, &g_out);
        IG_CHECK_EQ_INT(ig_rbd_update_d(&md, qd, &sd), IG_OK);
        double v[3];
        ig_rbd_point_velocity_d(&sd, 0u, dq, v);
        double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        double m = ig_rbd_reflected_mass_along_d(&sd, 0u, v);
        double v_allowed = ig_iso15066_v_max_d(IG_ISO_FACE, m, true);
        double allowance = (double)g_cfg.cart_accel_max_m_s2 * ((double)g_cfg.cycle_s + (double)g_cfg.latency_s);
        double expected = fmin(1.0, fmax(0.0, (v_allowed - allowance) / speed));
        /* the monitor errs low, by its float margins only */
        IG_CHECK_LE(g_out.alpha, expected * (1.0 + 1e-6));
        IG_CHECK_GE(g_out.alpha, expected * (1.0 - 5e-3) - 1e-6);
        if (expected < 1.0) {
            clamped++;
            IG_CHECK_EQ_INT(g_out.limiting_point, 0);
            IG_CHECK_EQ_INT(g_out.limiting_region, IG_REGION_NASAL);
        } else {
            IG_CHECK_EQ_INT(g_out.limiting_point, -1);
        }
    }
    IG_CHECK_GT(clamped, 20);
}

static void test_basis_min_is_the_lower_of_both(void)
{
    const ig_robot_desc *d = ig_robot_find("ur5e");
    ig_monitor_config_default(&g_cfg, d);
    const float masses[] = {0.8f, 3.0f, 11.0f, 40.0f, 150.0f, 600.0f};
    for (int r = 1; r < (int)IG_REGION_COUNT; r++) {
        for (size_t i = 0; i < sizeof masses / sizeof masses[0]; i++) {
            g_cfg.basis = IG_MONITOR_BASIS_MAP;
            float vm = ig_monitor_allowed_speed(&g_cfg, (ig_region)r, masses[i]);
            g_cfg.basis = IG_MONITOR_BASIS_ISO;
            float vi = ig_monitor_allowed_speed(&g_cfg, (ig_region)r, masses[i]);
            g_cfg.basis = IG_MONITOR_BASIS_MIN;
            float vmin = ig_monitor_allowed_speed(&g_cfg, (ig_region)r, masses[i]);
            IG_CHECK_EQ_DBL(vmin, fminf(vm, vi));
            /* the uncertainty factor lowers the paper-model speed */
            g_cfg.basis = IG_MONITOR_BASIS_MAP;
            g_cfg.model_uncertainty_factor = 1.0f;
            float v1 = ig_monitor_allowed_speed(&g_cfg, (ig_region)r, masses[i]);
            g_cfg.model_uncertainty_factor = 3.0f;
            float v3 = ig_monitor_allowed_speed(&g_cfg, (ig_region)r, masses[i]);
            IG_CHECK_LE(v3, v1);
            IG_CHECK_LE(vm, v1);
            ig_monitor_config_default(&g_cfg, d);
        }
    }
}

/* The precomputed grid (init) against the map's own lookup: equal at the
 * grid masses, never above it between them, 0 beyond the map's range. */
static void test_precomputed_grid_errs_low(void)
{
    const char *names[] = {"panda", "iiwa14"};
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 11u);
    for (int n = 0; n < 2; n++) {
        const ig_robot_desc *d = ig_robot_find(names[n]);
        ig_monitor_config_default(&g_cfg, d);
        g_cfg.region_guarded[IG_REGION_FRONTAL] = true;
        ig_assert_reset();
        IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            for (unsigned i = 0; i < IG_MONITOR_MASS_GRID; i++) {
                float m = g_s.grid_mass_kg[i];
                IG_CHECK_EQ_DBL(ig_monitor_allowed_speed_fast(&g_s, (ig_region)r, m, NULL),
                                ig_monitor_allowed_speed(&g_cfg, (ig_region)r, m));
            }
            for (int t = 0; t < 2000; t++) {
                float m = (float)exp(ig_test_rng_uniform(&rng, log(0.1), log(2500.0)));
                float fast = ig_monitor_allowed_speed_fast(&g_s, (ig_region)r, m, NULL);
                float direct = ig_monitor_allowed_speed(&g_cfg, (ig_region)r, m);
                if (!IG_CHECK_LE(fast, direct)) {
                    return;
                }
                if (m > g_cfg.map->heavy_mass_max_kg) {
                    IG_CHECK_EQ_DBL(fast, 0.0);
                }
            }
        }
        /* the heavy grid ends exactly at the map's limit and increases */
        IG_CHECK_EQ_DBL(g_s.grid_mass_kg[IG_MONITOR_MASS_GRID - 1u], g_cfg.map->heavy_mass_max_kg);
        for (unsigned i = 1; i < IG_MONITOR_MASS_GRID; i++) {
            IG_CHECK_GT(g_s.grid_mass_kg[i], g_s.grid_mass_kg[i - 1u]);
        }
    }
}

static void test_height_zones_at_their_boundary(void)
{
    const ig_robot_desc *d = ig_robot_find("panda");
    float q[IG_MAX_JOINTS] = {0.0f, -0.785398f, 0.0f, -2.356194f, 0.0f, 1.570796f, 0.785398f};
    ig_monitor_config_default(&g_cfg, d);
    g_cfg.basis = IG_MONITOR_BASIS_ISO;
    g_cfg.map = NULL;
    run_at(d, q);
    ig_monitor_step(&g_s, &g_in, &g_out);
    float z = g_out.point[0].pos_m[2];
    /* at standstill the reach is radius + margin + allowance * window */
    float window = g_cfg.cycle_s + g_cfg.latency_s;
    float reach = (float)d->points[0].radius_m + g_cfg.zone_margin_m + g_out.point[0].allowance_m_s * window;
    const float deltas[3] = {-1e-4f, 0.0f, 1e-4f};
    const bool active[3] = {true, true, false};
    for (int i = 0; i < 3; i++) {
        ig_monitor_config_default(&g_cfg, d);
        g_cfg.basis = IG_MONITOR_BASIS_ISO;
        g_cfg.map = NULL;
        /* the face zone starts just above / at / below the point's reach */
        g_cfg.zone[0][IG_REGION_NASAL].enabled = true;
        g_cfg.zone[0][IG_REGION_NASAL].z_min_m = z + reach + ((i == 1) ? 0.0f : deltas[i]);
        g_cfg.zone[0][IG_REGION_NASAL].z_max_m = 3.0f;
        run_at(d, q);
        ig_monitor_step(&g_s, &g_in, &g_out);
        bool is_active = ((g_out.point[0].region_active_mask >> IG_REGION_NASAL) & 1u) != 0u;
        /* exactly at (the same float expression as the monitor's): active */
        IG_CHECK_EQ_INT(is_active, active[i]);
        /* the other points and regions are untouched */
        IG_CHECK(((g_out.point[1].region_active_mask >> IG_REGION_NASAL) & 1u) != 0u);
        IG_CHECK(((g_out.point[0].region_active_mask >> IG_REGION_LARYNX) & 1u) != 0u);
    }
    /* with the nose out of reach a commanded motion is limited less */
    float cmd[IG_MAX_JOINTS] = {0.0f, 0.8f, 0.0f, -0.8f, 0.0f, 0.8f, 0.0f};
    ig_monitor_config_default(&g_cfg, d);
    g_cfg.basis = IG_MONITOR_BASIS_ISO;
    g_cfg.map = NULL;
    g_cfg.point_mask = 1u;
    g_cfg.capsule_mask = 0u; /* zones are per named point; capsules have none */
    run_at(d, q);
    memcpy(g_in.dq_cmd_rad_s, cmd, sizeof cmd);
    ig_monitor_step(&g_s, &g_in, &g_out);
    float alpha_all = g_out.alpha;
    IG_CHECK_EQ_INT(g_out.limiting_region, IG_REGION_NASAL);
    g_cfg.zone[0][IG_REGION_NASAL].enabled = true;
    g_cfg.zone[0][IG_REGION_NASAL].z_min_m = 2.5f;
    g_cfg.zone[0][IG_REGION_NASAL].z_max_m = 3.0f;
    run_at(d, q);
    memcpy(g_in.dq_cmd_rad_s, cmd, sizeof cmd);
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK_GT(g_out.alpha, alpha_all);
    IG_CHECK(g_out.limiting_region != IG_REGION_NASAL);
}

static void test_measured_faster_than_command_sets_the_impact_speed(void)
{
    const ig_robot_desc *d = ig_robot_find("panda");
    float q[IG_MAX_JOINTS] = {0.0f, -0.785398f, 0.0f, -2.356194f, 0.0f, 1.570796f, 0.785398f};
    ig_monitor_config_default(&g_cfg, d);
    run_at(d, q);
    /* the measured state moves (consistently), the command is slower */
    for (int j = 0; j < (int)d->n_joints; j++) {
        g_in.dq_rad_s[j] = (j == 0) ? 0.6f : 0.0f;
        g_in.dq_cmd_rad_s[j] = (j == 0) ? 0.1f : 0.0f;
    }
    g_in.q_rad[0] = q[0] + 0.5f * 0.6f * g_cfg.cycle_s;
    ig_monitor_step(&g_s, &g_in, &g_out);
    IG_CHECK(g_out.inputs_valid);
    const ig_monitor_point_out *po = &g_out.point[0];
    IG_CHECK_GT(po->speed_meas_m_s, po->speed_clamped_m_s);
    IG_CHECK_NEAR(po->impact_speed_m_s, po->speed_meas_m_s + po->allowance_m_s, 1e-6);
}

static void test_vectors_are_deterministic_and_clamp(void)
{
    float a1[IG_MONITOR_VECTOR_COUNT];
    float a2[IG_MONITOR_VECTOR_COUNT];
    const char *names[] = {"panda", "panda_hand", "iiwa14", "ur5e"};
    for (int r = 0; r < 4; r++) {
        const ig_robot_desc *d = ig_robot_find(names[r]);
        uint32_t h1 = ig_monitor_run_vectors(d, a1);
        uint32_t h2 = ig_monitor_run_vectors(d, a2);
        IG_CHECK(h1 != 0u);
        IG_CHECK_EQ_U(h1, h2);
        IG_CHECK(memcmp(a1, a2, sizeof a1) == 0);
        int run = 0;
        int clamped = 0;
        for (unsigned k = 0; k < IG_MONITOR_VECTOR_COUNT; k++) {
            IG_CHECK(a1[k] >= 0.0f && a1[k] <= 1.0f);
            run += (a1[k] > 0.0f) ? 1 : 0;
            clamped += (a1[k] > 0.0f && a1[k] < 1.0f) ? 1 : 0;
        }
        IG_CHECK_GT(run, 10);    /* the vectors reach RUN */
        IG_CHECK_GT(clamped, 3); /* and exercise the clamp */
    }
    IG_CHECK_EQ_U(ig_monitor_run_vectors(NULL, NULL), 0u);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_arc_mass_is_the_heaviest_on_the_arc);
    IG_RUN(test_arc_mass_degenerate_directions);
    IG_RUN(test_alpha_matches_the_iso_closed_form);
    IG_RUN(test_basis_min_is_the_lower_of_both);
    IG_RUN(test_precomputed_grid_errs_low);
    IG_RUN(test_height_zones_at_their_boundary);
    IG_RUN(test_measured_faster_than_command_sets_the_impact_speed);
    IG_RUN(test_vectors_are_deterministic_and_clamp);
    return ig_test_finish();
}

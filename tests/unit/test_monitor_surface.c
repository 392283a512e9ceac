/* The whole arm's surface is monitored (issue 16).
 *
 * Regression: a hill-climbed Panda state that the three named points
 * (flange, wrist, elbow) left at alpha = 1 while the joint-7 housing
 * (panda_link7 origin, 88 mm from the wrist point) moved at 0.838 m/s with
 * a reflected mass of 3.00 kg: the full collision model gives 348.6 N >
 * 340 N on the nasal bone (clamped) even without the uncertainty factor.
 * After the monitor's clamp, the point is recomputed independently in
 * double (a description with the point added) and simulated with the full
 * model: force x U within the tolerance, both contact cases. */
#include "firmware/monitor/ig_monitor.h"
#include "models/collision/ig_collision.h"
#include "models/core/ig_assert.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static ig_monitor_config g_cfg;
static ig_monitor_state g_s;
static ig_monitor_inputs g_in;
static ig_monitor_outputs g_out;

static const double k_q[7] = {2.88593, 0.19229, 2.34566, -0.35499, -0.04490, 2.35390, -0.12869};
static const double k_dq_cmd[7] = {1.90848, 1.28136, 1.87471, -1.70976, 2.60707, -1.96647, -2.14083};

/* RUN at q with measured velocity 0 (as ig-sim limit does), then one step
 * with the command dq_cmd. */
static bool step_at(const ig_robot_desc *d, const double *q, const double *dq_cmd)
{
    ig_assert_reset();
    ig_monitor_config_default(&g_cfg, d);
    if (ig_monitor_init(&g_s, &g_cfg) != IG_OK) {
        return false;
    }
    ig_monitor_inputs_clear(&g_in);
    for (int k = 0; k <= (int)g_cfg.startup_cycles; k++) {
        for (int j = 0; j < (int)d->n_joints; j++) {
            g_in.q_rad[j] = (float)q[j];
            g_in.dq_rad_s[j] = 0.0f;
            g_in.meas_age_cycles[j] = 0u;
            g_in.dq_cmd_rad_s[j] = 0.0f;
            g_in.cmd_age_cycles[j] = 0u;
        }
        ig_monitor_step(&g_s, &g_in, &g_out);
    }
    for (int j = 0; j < (int)d->n_joints; j++) {
        g_in.dq_cmd_rad_s[j] = (float)dq_cmd[j];
        g_in.meas_age_cycles[j] = 1u;
    }
    ig_monitor_step(&g_s, &g_in, &g_out);
    return g_out.state == IG_MONITOR_RUN;
}

static void test_regression_panda_link7_housing_is_clamped(void)
{
    const ig_robot_desc *d = ig_robot_find("panda");
    if (!IG_CHECK(d != NULL) || !IG_CHECK(step_at(d, k_q, k_dq_cmd))) {
        return;
    }
    /* the link7 origin as a point of its own, in double */
    static ig_robot_desc dp;
    dp = *d;
    dp.n_points = 1u;
    dp.points[0].name = "link7";
    dp.points[0].link = 6u;
    dp.points[0].offset_m[0] = 0.0;
    dp.points[0].offset_m[1] = 0.0;
    dp.points[0].offset_m[2] = 0.0;
    dp.points[0].radius_m = 0.05;
    static ig_rbd_model_d md;
    static ig_rbd_state_d sd;
    if (!IG_CHECK_EQ_INT(ig_rbd_model_init_d(&md, &dp), IG_OK) || !IG_CHECK_EQ_INT(ig_rbd_update_d(&md, k_q, &sd), IG_OK)) {
        return;
    }
    double dq_out[7];
    for (int j = 0; j < 7; j++) {
        dq_out[j] = (double)g_out.dq_out_rad_s[j];
    }
    double v[3];
    double vc[3];
    ig_rbd_point_velocity_d(&sd, 0u, dq_out, v);
    ig_rbd_point_velocity_d(&sd, 0u, k_dq_cmd, vc);
    const double m = ig_rbd_reflected_mass_along_d(&sd, 0u, vc);
    const double speed = sqrt((v[0] * v[0]) + (v[1] * v[1]) + (v[2] * v[2]));
    const double allowance = (double)g_cfg.cart_accel_max_m_s2 * ((double)g_cfg.cycle_s + (double)g_cfg.latency_s);
    const double u = (double)g_cfg.model_uncertainty_factor;
    printf("  alpha %.4f; link7 origin: mass %.3f kg, clamped speed %.4f m/s (+ allowance %.3f)\n",
           (double)g_out.alpha, m, speed, allowance);
    IG_CHECK_LT(g_out.alpha, 1.0f);
    ig_collision_params par;
    ig_collision_params_default(&par);
    for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
        ig_injury_indices ii;
        IG_CHECK_EQ_INT(ig_collision_simulate(&par, IG_REGION_NASAL, m, speed + allowance, (ig_contact_case)c, &ii, NULL),
                        IG_OK);
        printf("  nasal, contact %d: %.1f N x U %.2f = %.1f N (tolerance %.0f N)\n", c, ii.peak_force_N, u,
               ii.peak_force_N * u, (double)g_cfg.force_limit_N[IG_REGION_NASAL]);
        IG_CHECK_LE(ii.peak_force_N * u, (double)g_cfg.force_limit_N[IG_REGION_NASAL]);
    }
}

/* Issue 16's freeze: joint 1 alone at 0.3 rad/s with |q2| <= 0.2 froze
 * 48 of 60 iiwa14 poses (alpha 0): the elbow's mass along its tiny motion
 * (8,868 kg) against the fixed latency allowance. The arm brings almost
 * no energy in that direction: no pose may freeze. */
static void freeze_sweep(const char *name, uint64_t seed)
{
    const ig_robot_desc *d = ig_robot_find(name);
    if (!IG_CHECK(d != NULL)) {
        return;
    }
    ig_test_rng rng;
    ig_test_rng_seed(&rng, seed);
    int frozen = 0;
    double alpha_min = 1.0;
    for (int k = 0; k < 60; k++) {
        double q[IG_MAX_JOINTS] = {0};
        double cmd[IG_MAX_JOINTS] = {0};
        for (int j = 0; j < (int)d->n_joints; j++) {
            double lo = d->joints[j].pos_min;
            double hi = d->joints[j].pos_max;
            if (j == 1) {
                lo = fmax(lo, -0.2);
                hi = fmin(hi, 0.2);
            }
            q[j] = ig_test_rng_uniform(&rng, lo, hi);
        }
        cmd[0] = 0.3;
        if (!IG_CHECK(step_at(d, q, cmd))) {
            return;
        }
        alpha_min = fmin(alpha_min, (double)g_out.alpha);
        if (g_out.alpha <= 0.0f) {
            frozen++;
        }
    }
    printf("  %s: joint 1 alone at 0.3 rad/s, |q2| <= 0.2, 60 poses: %d frozen, smallest alpha %.4f\n", name, frozen,
           alpha_min);
    IG_CHECK_EQ_INT(frozen, 0);
}

static void test_freeze_sweep_iiwa14(void)
{
    freeze_sweep("iiwa14", 0x16F0u);
    /* the issue's own pose */
    const double q[7] = {0.0, 0.05, 0.0, -1.0, 0.0, 1.0, 0.0};
    const double cmd[7] = {0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (IG_CHECK(step_at(ig_robot_find("iiwa14"), q, cmd))) {
        printf("  iiwa14 at the issue's pose: alpha %.4f\n", (double)g_out.alpha);
        IG_CHECK_GT(g_out.alpha, 0.0f);
    }
}

static void test_freeze_sweep_panda(void)
{
    freeze_sweep("panda", 0x16F1u);
}

/* A direction the arm cannot move in carries no impact: at standstill the
 * elbow's worst-direction mass hits the 1e4 kg cap, and the predicted force
 * used to be FLT_MAX; with the energy bound the step reports a finite
 * force for every point and region. */
static void test_standstill_forces_are_finite(void)
{
    const double q[7] = {0.0, 0.05, 0.0, -1.0, 0.0, 1.0, 0.0};
    const double zero[7] = {0};
    if (!IG_CHECK(step_at(ig_robot_find("iiwa14"), q, zero))) {
        return;
    }
    for (int p = 0; p < 3; p++) {
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            IG_CHECK(isfinite(g_out.point[p].predicted_force_N[r]));
            IG_CHECK_LT(g_out.point[p].predicted_force_N[r], 1.0e4f);
        }
    }
}

/* The monitor's one assumption beyond the model's data (docs/monitor.md):
 * above the map's top mass (2,000 kg) the force at a fixed energy m v^2
 * does not grow with the mass. Sampled where the model has data, from
 * 500 kg up to its 2,000 kg limit, every region and contact case, three
 * energies (the trend the assumption extends). Below, the force at a
 * fixed energy is NOT monotone in mass (why the monitor uses the
 * intervals' energy capacities instead of one corner). */
static void test_force_at_fixed_energy_falls_for_heavy_masses(void)
{
    ig_collision_params par;
    ig_collision_params_default(&par);
    const double masses[] = {500.0, 1000.0, 1500.0, 2000.0};
    const double energies[] = {0.05, 0.5, 4.0};
    double rise_light = 0.0;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            for (int k = 0; k < 3; k++) {
                double prev = 1e300;
                for (int i = 0; i < 4; i++) {
                    ig_injury_indices ii;
                    const double v = sqrt(energies[k] / masses[i]);
                    IG_CHECK_EQ_INT(ig_collision_simulate(&par, (ig_region)r, masses[i], v, (ig_contact_case)c, &ii, NULL),
                                    IG_OK);
                    IG_CHECK_LE(ii.peak_force_N, prev * (1.0 + 1e-6));
                    prev = ii.peak_force_N;
                }
            }
            /* the light side: the force at 4.6 J from 10 kg to 66 kg */
            ig_injury_indices a;
            ig_injury_indices b;
            IG_CHECK_EQ_INT(ig_collision_simulate(&par, (ig_region)r, 10.0, sqrt(4.6 / 10.0), (ig_contact_case)c, &a, NULL),
                            IG_OK);
            IG_CHECK_EQ_INT(ig_collision_simulate(&par, (ig_region)r, 66.0, sqrt(4.6 / 66.0), (ig_contact_case)c, &b, NULL),
                            IG_OK);
            rise_light = fmax(rise_light, b.peak_force_N / a.peak_force_N);
        }
    }
    printf("  at a fixed energy, 10 -> 66 kg: the force rises by up to %.1f %% (not monotone below the heavy end)\n",
           100.0 * (rise_light - 1.0));
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_regression_panda_link7_housing_is_clamped);
    IG_RUN(test_freeze_sweep_iiwa14);
    IG_RUN(test_freeze_sweep_panda);
    IG_RUN(test_standstill_forces_are_finite);
    IG_RUN(test_force_at_fixed_energy_falls_for_heavy_masses);
    return ig_test_finish();
}

/* Closed loop on the host (issue 5, "Proof" c): a simulated Panda (joint
 * velocities integrated, the drives following the monitor's clamped command
 * after the configured latency) is driven by a Cartesian motion controller
 * at 1.5 m/s toward a contact point in front of the flange. The flange
 * arrives at or below the monitor's allowed speed, and the full collision
 * model (models/collision) at that speed plus the latency allowance, times
 * the model-uncertainty factor, stays within the nasal-bone tolerance
 * (IG_TOL_NASAL_FORCE_N) for both contact cases. */
#include "firmware/monitor/ig_monitor.h"
#include "models/collision/ig_collision.h"
#include "models/core/ig_assert.h"
#include "models/core/ig_model_uncertainty.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define MAX_STEPS 5000
#define LATENCY_CYCLES 4 /* = the default latency_s at 1 kHz */

static ig_monitor_config g_cfg;
static ig_monitor_state g_s;
static ig_monitor_inputs g_in;
static ig_monitor_outputs g_out;
static ig_rbd_model_d g_md;
static ig_rbd_state_d g_sd;

/* dq = J^T (J J^T + eps I)^-1 v: the motion controller's resolved rates. */
static void resolved_rates(const ig_rbd_state_d *s, int n, const double v[3], double dq[IG_MAX_JOINTS])
{
    double a[3][3];
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 3; k++) {
            a[i][k] = (i == k) ? 1e-6 : 0.0;
            for (int j = 0; j < n; j++) {
                a[i][k] += s->point_jv[0][i][j] * s->point_jv[0][k][j];
            }
        }
    }
    double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                 a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    double inv[3][3];
    inv[0][0] = (a[1][1] * a[2][2] - a[1][2] * a[2][1]) / det;
    inv[0][1] = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) / det;
    inv[0][2] = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) / det;
    inv[1][0] = (a[1][2] * a[2][0] - a[1][0] * a[2][2]) / det;
    inv[1][1] = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) / det;
    inv[1][2] = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) / det;
    inv[2][0] = (a[1][0] * a[2][1] - a[1][1] * a[2][0]) / det;
    inv[2][1] = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) / det;
    inv[2][2] = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) / det;
    double w[3];
    for (int i = 0; i < 3; i++) {
        w[i] = inv[i][0] * v[0] + inv[i][1] * v[1] + inv[i][2] * v[2];
    }
    for (int j = 0; j < n; j++) {
        dq[j] = s->point_jv[0][0][j] * w[0] + s->point_jv[0][1][j] * w[1] + s->point_jv[0][2][j] * w[2];
    }
}

static void run_toward(const double dir[3], double distance_m)
{
    const ig_robot_desc *d = ig_robot_find("panda");
    const int n = (int)d->n_joints;
    ig_monitor_config_default(&g_cfg, d);
    IG_CHECK_EQ_INT((int)(g_cfg.latency_s / g_cfg.cycle_s + 0.5f), LATENCY_CYCLES);
    g_cfg.point_mask = 1u; /* the flange drives toward the face */
    ig_assert_reset();
    IG_CHECK_EQ_INT(ig_monitor_init(&g_s, &g_cfg), IG_OK);
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&g_md, d), IG_OK);
    double q[IG_MAX_JOINTS] = {0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398};
    double dq[IG_MAX_JOINTS] = {0};
    double pipe[LATENCY_CYCLES + 1][IG_MAX_JOINTS];
    memset(pipe, 0, sizeof pipe);
    IG_CHECK_EQ_INT(ig_rbd_update_d(&g_md, q, &g_sd), IG_OK);
    double target[3];
    for (int i = 0; i < 3; i++) {
        target[i] = g_sd.point_pos_m[0][i] + distance_m * dir[i];
    }
    ig_monitor_inputs_clear(&g_in);
    double arrival_speed = -1.0;
    double arrival_allowed = -1.0;
    double arrival_mass = -1.0;
    double cmd_speed_max = 0.0;
    double allowance = (double)g_cfg.cart_accel_max_m_s2 * ((double)g_cfg.cycle_s + (double)g_cfg.latency_s);
    for (int k = 0; k < MAX_STEPS; k++) {
        IG_CHECK_EQ_INT(ig_rbd_update_d(&g_md, q, &g_sd), IG_OK);
        double p[3] = {g_sd.point_pos_m[0][0], g_sd.point_pos_m[0][1], g_sd.point_pos_m[0][2]};
        double e[3] = {target[0] - p[0], target[1] - p[1], target[2] - p[2]};
        double dist = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        double v_meas[3];
        ig_rbd_point_velocity_d(&g_sd, 0u, dq, v_meas);
        double speed = sqrt(v_meas[0] * v_meas[0] + v_meas[1] * v_meas[1] + v_meas[2] * v_meas[2]);
        if ((k > (int)g_cfg.startup_cycles) && ((dist < 1e-3) || ((e[0] * dir[0] + e[1] * dir[1] + e[2] * dir[2]) <= 0.0))) {
            /* contact: the speed the point hits with */
            arrival_speed = speed;
            arrival_allowed = (double)g_out.point[0].v_allowed_m_s;
            arrival_mass = ig_rbd_reflected_mass_along_d(&g_sd, 0u, v_meas);
            break;
        }
        /* the motion controller: 1.5 m/s straight at the target, no slow-down */
        double v_des[3] = {1.5 * e[0] / dist, 1.5 * e[1] / dist, 1.5 * e[2] / dist};
        double dq_cmd[IG_MAX_JOINTS] = {0};
        if (k >= (int)g_cfg.startup_cycles) {
            resolved_rates(&g_sd, n, v_des, dq_cmd);
            /* a sane controller respects the joint speed limits: scale the
             * whole vector (the direction is kept) */
            double worst_ratio = 1.0;
            for (int j = 0; j < n; j++) {
                worst_ratio = fmax(worst_ratio, fabs(dq_cmd[j]) / (0.95 * d->joints[j].vel_max));
            }
            for (int j = 0; j < n; j++) {
                dq_cmd[j] /= worst_ratio;
            }
        }
        for (int j = 0; j < n; j++) {
            g_in.q_rad[j] = (float)q[j];
            g_in.dq_rad_s[j] = (float)dq[j];
            g_in.meas_age_cycles[j] = 0u;
            g_in.dq_cmd_rad_s[j] = (float)dq_cmd[j];
            g_in.cmd_age_cycles[j] = 0u;
        }
        ig_monitor_step(&g_s, &g_in, &g_out);
        if (!IG_CHECK(g_out.state == IG_MONITOR_RUN || g_out.state == IG_MONITOR_START_UP)) {
            printf("  state %s fault %s at step %d\n", ig_monitor_state_name(g_out.state),
                   ig_monitor_fault_name(g_out.fault), k);
            return;
        }
        cmd_speed_max = fmax(cmd_speed_max, (double)g_out.point[0].speed_cmd_m_s);
        /* the drives: follow the clamped command LATENCY_CYCLES later */
        for (int i = LATENCY_CYCLES; i > 0; i--) {
            memcpy(pipe[i], pipe[i - 1], sizeof pipe[i]);
        }
        for (int j = 0; j < n; j++) {
            pipe[0][j] = (double)g_out.dq_out_rad_s[j];
        }
        double dq_new[IG_MAX_JOINTS] = {0};
        for (int j = 0; j < n; j++) {
            dq_new[j] = pipe[LATENCY_CYCLES][j];
            q[j] += 0.5 * (dq[j] + dq_new[j]) * (double)g_cfg.cycle_s; /* trapezoid: consistent */
            dq[j] = dq_new[j];
        }
    }
    IG_CHECK_GT(arrival_speed, 0.0);
    if (arrival_speed <= 0.0) {
        return;
    }
    IG_CHECK_GE(cmd_speed_max, 1.49); /* the controller did ask for 1.5 m/s */
    IG_CHECK_LE(arrival_speed, arrival_allowed);
    IG_CHECK_LE(arrival_speed + allowance, arrival_allowed * (1.0 + 1e-4));
    /* the full model at the arrival speed (plus the allowance), both cases */
    ig_collision_params prm;
    ig_collision_params_default(&prm);
    double worst = 0.0;
    for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
        ig_injury_indices ii;
        IG_CHECK_EQ_INT(ig_collision_simulate(&prm, IG_REGION_NASAL, arrival_mass, arrival_speed + allowance,
                                              (ig_contact_case)c, &ii, NULL),
                        IG_OK);
        double f = ii.peak_force_N * (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
        worst = fmax(worst, f);
        IG_CHECK_LE(f, IG_TOL_NASAL_FORCE_N);
    }
    printf("  dir (%.2f %.2f %.2f): arrival %.4f m/s (allowed %.4f, mass %.3f kg), nasal force x U %.1f N <= %.0f N\n",
           dir[0], dir[1], dir[2], arrival_speed, arrival_allowed, arrival_mass, worst, IG_TOL_NASAL_FORCE_N);
}

static void test_panda_at_1_5_m_s_toward_the_face_downward(void)
{
    const double dir[3] = {0.0, 0.0, -1.0};
    run_toward(dir, 0.15);
}

static void test_panda_at_1_5_m_s_toward_the_face_down_and_sideways(void)
{
    const double dir[3] = {0.0, 0.8, -0.6};
    run_toward(dir, 0.12);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_panda_at_1_5_m_s_toward_the_face_downward);
    IG_RUN(test_panda_at_1_5_m_s_toward_the_face_down_and_sideways);
    return ig_test_finish();
}

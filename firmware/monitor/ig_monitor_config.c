/* ig_monitor configuration: the documented defaults, the one-time check,
 * and the names of states and faults. Reasons for every default are in
 * docs/monitor.md ("Defaults"). Freestanding. */
#include "firmware/monitor/ig_monitor.h"
#include "firmware/monitor/ig_monitor_internal.h"

#include "models/core/ig_math.h"
#include "models/core/ig_model_uncertainty.h"

#include <stddef.h>

/* Rated payloads from the manufacturers' data sheets (Franka Emika Panda
 * 3 kg; KUKA LBR iiwa 14 R820 14 kg; UR5e 5 kg): a request above the arm's
 * rating is not plausible. Other descriptions: 10 kg (an assumption,
 * docs/monitor.md). */
static float rated_payload_kg(const ig_robot_desc *robot)
{
    float kg = 10.0f;
    if ((robot != NULL) && (robot->name != NULL)) {
        const char *n = robot->name;
        /* compare the registry names without libc */
        if ((n[0] == 'p') && (n[1] == 'a') && (n[2] == 'n') && (n[3] == 'd') && (n[4] == 'a')) {
            kg = 3.0f;
        } else if ((n[0] == 'i') && (n[1] == 'i') && (n[2] == 'w') && (n[3] == 'a')) {
            kg = 14.0f;
        } else if ((n[0] == 'u') && (n[1] == 'r') && (n[2] == '5') && (n[3] == 'e')) {
            kg = 5.0f;
        } else {
            kg = 10.0f;
        }
    }
    return kg;
}

void ig_monitor_config_default(ig_monitor_config *cfg, const ig_robot_desc *robot)
{
    if (cfg == NULL) {
        return;
    }
    ig_monitor_zero_bytes(cfg, sizeof *cfg);
    cfg->robot = robot;
    cfg->point_mask = 0u;
    if (robot != NULL) {
        uint32_t n = (robot->n_points <= (uint8_t)IG_MAX_POINTS) ? (uint32_t)robot->n_points : 0u;
        cfg->point_mask = (uint8_t)((1u << n) - 1u);
    }
    /* 1 kHz: the Franka FCI rate (libfranka, 1 kHz state and command). */
    cfg->cycle_s = 0.001f;
    /* one cycle of input transport + one of output transport + 2 ms of
     * drive velocity-loop reaction; an assumption to be measured per cell. */
    cfg->latency_s = 0.004f;
    /* libfranka rate_limiting.h kMaxTranslationalAcceleration = 13 m/s^2
     * (Panda); used for every point and robot until measured. */
    cfg->cart_accel_max_m_s2 = 13.0f;
    cfg->basis = IG_MONITOR_BASIS_MAP;
    cfg->map = ig_safety_map_default();
    cfg->region_guarded[IG_REGION_FRONTAL] = false;
    cfg->region_guarded[IG_REGION_NASAL] = true;
    cfg->region_guarded[IG_REGION_LARYNX] = true;
    cfg->region_guarded[IG_REGION_CHEST] = true;
    cfg->contact_guarded[IG_CONTACT_FREE] = true;
    cfg->contact_guarded[IG_CONTACT_CLAMPED] = true;
    /* models/core/ig_body.h: the paper's tolerances (Tables I, II, Sec. 2) */
    cfg->force_limit_N[IG_REGION_FRONTAL] = (float)IG_TOL_FRONTAL_FORCE_N;
    cfg->force_limit_N[IG_REGION_NASAL] = (float)IG_TOL_NASAL_FORCE_N;
    cfg->force_limit_N[IG_REGION_LARYNX] = (float)IG_TOL_LARYNX_FORCE_N;
    cfg->force_limit_N[IG_REGION_CHEST] = (float)IG_TOL_CHEST_FORCE_N;
    cfg->chest_deflection_limit_mm = (float)IG_TOL_CHEST_DEFLECTION_MM;
    cfg->model_uncertainty_factor = (float)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
    for (uint32_t p = 0u; p < (uint32_t)IG_MAX_POINTS; p++) {
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            cfg->zone[p][r].enabled = false;
            cfg->zone[p][r].z_min_m = 0.0f;
            cfg->zone[p][r].z_max_m = 0.0f;
        }
    }
    /* the robot's shipped surface (models/rbd/robots/ig_surface_shipped.c);
     * NULL for other robots: the default along the skeleton */
    cfg->surface = ig_surface_find(robot);
    cfg->capsule_mask = 0xFFFFu;
    cfg->zone_margin_m = 0.05f;
    cfg->pos_margin_rad = 0.02f;
    cfg->vel_margin_rel = 0.10f;
    cfg->consistency_tol_rad = 0.001f;
    cfg->direction_eps_m_s = 0.001f;
    /* Measured speed may exceed the clamp's target (v_allowed - allowance)
     * by this much without counting as overspeed: drive velocity noise and
     * quantisation only (the native velocity LSB is 1e-4 rad/s). Kept small
     * because a persistent excess is not covered by the latency allowance;
     * it is part of the margin the uncertainty factor provides
     * (docs/monitor.md). At most IG_MONITOR_OVERSPEED_TOL_MAX_M_S. */
    cfg->overspeed_tol_m_s = 0.01f;
    cfg->standstill_rad_s = 0.01f;
    cfg->stale_cycles = 3u;
    cfg->input_fault_cycles = 5u;
    cfg->overspeed_cycles = 10u;
    cfg->stop_ramp_cycles = 300u;
    cfg->stop_timeout_cycles = 500u;
    cfg->startup_cycles = 10u;
    cfg->payload_mass_max_kg = rated_payload_kg(robot);
    cfg->payload_com_max_m = 0.3f;
    cfg->payload_inertia_max_kgm2 = 1.0f;
}

static bool in_range(float x, float lo, float hi)
{
    return ig_isfinite_f(x) && (x >= lo) && (x <= hi);
}

ig_monitor_fault ig_monitor_config_check(const ig_monitor_config *cfg)
{
    ig_monitor_fault f = IG_MONITOR_FAULT_NONE;
    if (cfg == NULL) {
        f = IG_MONITOR_FAULT_CFG_NULL;
    } else if ((cfg->robot == NULL) || (cfg->robot->n_joints == 0u) || (cfg->robot->n_joints > (uint8_t)IG_MAX_JOINTS) ||
               (cfg->robot->n_points == 0u) || (cfg->robot->n_points > (uint8_t)IG_MAX_POINTS)) {
        f = IG_MONITOR_FAULT_CFG_ROBOT;
    } else if ((cfg->point_mask == 0u) || ((cfg->point_mask >> cfg->robot->n_points) != 0u)) {
        f = IG_MONITOR_FAULT_CFG_POINT_MASK;
    } else if (!in_range(cfg->cycle_s, 1.0e-5f, 0.1f)) {
        f = IG_MONITOR_FAULT_CFG_CYCLE;
    } else if (!in_range(cfg->latency_s, 0.0f, 1.0f)) {
        f = IG_MONITOR_FAULT_CFG_LATENCY;
    } else if (!in_range(cfg->cart_accel_max_m_s2, 0.0f, 1000.0f)) {
        f = IG_MONITOR_FAULT_CFG_ACCEL;
    } else if ((cfg->basis != IG_MONITOR_BASIS_MAP) && (cfg->basis != IG_MONITOR_BASIS_ISO) &&
               (cfg->basis != IG_MONITOR_BASIS_MIN)) {
        f = IG_MONITOR_FAULT_CFG_BASIS;
    } else if (((cfg->basis != IG_MONITOR_BASIS_ISO) && (cfg->map == NULL)) ||
               ((cfg->map != NULL) && (ig_safety_map_validate(cfg->map) != IG_OK))) {
        /* a map basis needs a map; a map given is checked whatever the basis */
        f = IG_MONITOR_FAULT_CFG_MAP;
    } else {
        bool any_region = false;
        bool forces_ok = true;
        for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
            if (cfg->region_guarded[r]) {
                any_region = true;
                /* a tolerance above 100 kN is no tolerance: refuse it */
                if (!in_range(cfg->force_limit_N[r], 1.0f, 1.0e5f)) {
                    forces_ok = false;
                }
            }
        }
        bool zones_ok = true;
        for (uint32_t p = 0u; p < (uint32_t)IG_MAX_POINTS; p++) {
            for (uint32_t r = 0u; r < (uint32_t)IG_REGION_COUNT; r++) {
                const ig_monitor_zone *z = &cfg->zone[p][r];
                if (z->enabled && (!ig_isfinite_f(z->z_min_m) || !ig_isfinite_f(z->z_max_m) || (z->z_min_m > z->z_max_m) ||
                                   (ig_fabs_f(z->z_min_m) > 100.0f) || (ig_fabs_f(z->z_max_m) > 100.0f))) {
                    zones_ok = false;
                }
            }
        }
        if (!any_region) {
            f = IG_MONITOR_FAULT_CFG_REGIONS;
        } else if (!cfg->contact_guarded[IG_CONTACT_FREE] && !cfg->contact_guarded[IG_CONTACT_CLAMPED]) {
            f = IG_MONITOR_FAULT_CFG_CONTACTS;
        } else if (!forces_ok) {
            f = IG_MONITOR_FAULT_CFG_FORCE_LIMIT;
        } else if (cfg->region_guarded[IG_REGION_CHEST] && !in_range(cfg->chest_deflection_limit_mm, 0.1f, 500.0f)) {
            f = IG_MONITOR_FAULT_CFG_DEFLECTION_LIMIT;
        } else if (!in_range(cfg->model_uncertainty_factor, 1.0f, 100.0f)) {
            f = IG_MONITOR_FAULT_CFG_UNCERTAINTY;
        } else if (!zones_ok) {
            f = IG_MONITOR_FAULT_CFG_ZONE;
        } else if (!in_range(cfg->zone_margin_m, 0.0f, 10.0f)) {
            f = IG_MONITOR_FAULT_CFG_ZONE_MARGIN;
        } else if (!in_range(cfg->pos_margin_rad, 0.0f, 1.0f)) {
            f = IG_MONITOR_FAULT_CFG_POS_MARGIN;
        } else if (!in_range(cfg->vel_margin_rel, 0.0f, 1.0f)) {
            f = IG_MONITOR_FAULT_CFG_VEL_MARGIN;
        } else if (!in_range(cfg->consistency_tol_rad, 1.0e-6f, 1.0f)) {
            f = IG_MONITOR_FAULT_CFG_CONSISTENCY;
        } else if (!in_range(cfg->direction_eps_m_s, 1.0e-6f, 0.1f)) {
            f = IG_MONITOR_FAULT_CFG_DIRECTION;
        } else if ((cfg->stale_cycles == 0u) || (cfg->stale_cycles > 1000u)) {
            f = IG_MONITOR_FAULT_CFG_STALE;
        } else if (cfg->input_fault_cycles > 1000u) {
            f = IG_MONITOR_FAULT_CFG_INPUT_FAULT;
        } else if ((cfg->overspeed_cycles > 1000u) || !in_range(cfg->overspeed_tol_m_s, 0.0f, IG_MONITOR_OVERSPEED_TOL_MAX_M_S)) {
            f = IG_MONITOR_FAULT_CFG_OVERSPEED;
        } else if ((cfg->stop_ramp_cycles == 0u) || (cfg->stop_ramp_cycles > 10000u)) {
            f = IG_MONITOR_FAULT_CFG_STOP_RAMP;
        } else if ((cfg->stop_timeout_cycles < cfg->stop_ramp_cycles) || (cfg->stop_timeout_cycles > 20000u)) {
            f = IG_MONITOR_FAULT_CFG_STOP_TIMEOUT;
        } else if (!in_range(cfg->standstill_rad_s, 0.0f, 0.5f)) {
            f = IG_MONITOR_FAULT_CFG_STANDSTILL;
        } else if ((cfg->startup_cycles == 0u) || (cfg->startup_cycles > 10000u)) {
            f = IG_MONITOR_FAULT_CFG_STARTUP;
        } else if (!in_range(cfg->payload_mass_max_kg, 0.0f, 1000.0f) || !in_range(cfg->payload_com_max_m, 0.0f, 5.0f) ||
                   !in_range(cfg->payload_inertia_max_kgm2, 0.0f, 100.0f)) {
            f = IG_MONITOR_FAULT_CFG_PAYLOAD;
        } else {
            f = IG_MONITOR_FAULT_NONE;
        }
    }
    return f;
}

const char *ig_monitor_state_name(ig_monitor_state_id st)
{
    const char *n = "invalid";
    switch (st) {
    case IG_MONITOR_START_UP:
        n = "start_up";
        break;
    case IG_MONITOR_RUN:
        n = "run";
        break;
    case IG_MONITOR_SAFE_STOP:
        n = "safe_stop";
        break;
    case IG_MONITOR_FAULT:
        n = "fault";
        break;
    default:
        n = "invalid";
        break;
    }
    return n;
}

const char *ig_monitor_fault_name(ig_monitor_fault f)
{
    const char *n = "unknown";
    switch (f) {
    case IG_MONITOR_FAULT_NONE: n = "none"; break;
    case IG_MONITOR_FAULT_OVERSPEED: n = "overspeed"; break;
    case IG_MONITOR_FAULT_MEAS_NONFINITE: n = "meas_nonfinite"; break;
    case IG_MONITOR_FAULT_MEAS_POS_RANGE: n = "meas_pos_range"; break;
    case IG_MONITOR_FAULT_MEAS_VEL_RANGE: n = "meas_vel_range"; break;
    case IG_MONITOR_FAULT_MEAS_INCONSISTENT: n = "meas_inconsistent"; break;
    case IG_MONITOR_FAULT_MEAS_STALE: n = "meas_stale"; break;
    case IG_MONITOR_FAULT_CMD_INVALID: n = "cmd_invalid"; break;
    case IG_MONITOR_FAULT_CMD_STALE: n = "cmd_stale"; break;
    case IG_MONITOR_FAULT_CMD_SECOND_SENDER: n = "cmd_second_sender"; break;
    case IG_MONITOR_FAULT_DATA_LOSS: n = "data_loss"; break;
    case IG_MONITOR_FAULT_INTERNAL: n = "internal"; break;
    case IG_MONITOR_FAULT_MODEL: n = "model"; break;
    case IG_MONITOR_FAULT_NOT_INITIALISED: n = "not_initialised"; break;
    case IG_MONITOR_FAULT_DRIVE_HEARTBEAT: n = "drive_heartbeat"; break;
    case IG_MONITOR_FAULT_DRIVE_NMT: n = "drive_nmt"; break;
    case IG_MONITOR_FAULT_DRIVE_FAULT: n = "drive_fault"; break;
    case IG_MONITOR_FAULT_STOP_ENVELOPE: n = "stop_envelope"; break;
    case IG_MONITOR_FAULT_CYCLE_BREAK: n = "cycle_break"; break;
    case IG_MONITOR_FAULT_MEAS_SECOND_SENDER: n = "meas_second_sender"; break;
    case IG_MONITOR_FAULT_FOREIGN_TX: n = "foreign_tx"; break;
    case IG_MONITOR_FAULT_RESTART: n = "restart"; break;
    case IG_MONITOR_FAULT_CFG_NULL: n = "cfg_null"; break;
    case IG_MONITOR_FAULT_CFG_ROBOT: n = "cfg_robot"; break;
    case IG_MONITOR_FAULT_CFG_POINT_MASK: n = "cfg_point_mask"; break;
    case IG_MONITOR_FAULT_CFG_CYCLE: n = "cfg_cycle_s"; break;
    case IG_MONITOR_FAULT_CFG_LATENCY: n = "cfg_latency_s"; break;
    case IG_MONITOR_FAULT_CFG_ACCEL: n = "cfg_cart_accel_max_m_s2"; break;
    case IG_MONITOR_FAULT_CFG_BASIS: n = "cfg_basis"; break;
    case IG_MONITOR_FAULT_CFG_MAP: n = "cfg_map"; break;
    case IG_MONITOR_FAULT_CFG_REGIONS: n = "cfg_region_guarded"; break;
    case IG_MONITOR_FAULT_CFG_CONTACTS: n = "cfg_contact_guarded"; break;
    case IG_MONITOR_FAULT_CFG_FORCE_LIMIT: n = "cfg_force_limit_N"; break;
    case IG_MONITOR_FAULT_CFG_DEFLECTION_LIMIT: n = "cfg_chest_deflection_limit_mm"; break;
    case IG_MONITOR_FAULT_CFG_UNCERTAINTY: n = "cfg_model_uncertainty_factor"; break;
    case IG_MONITOR_FAULT_CFG_ZONE: n = "cfg_zone"; break;
    case IG_MONITOR_FAULT_CFG_ZONE_MARGIN: n = "cfg_zone_margin_m"; break;
    case IG_MONITOR_FAULT_CFG_POS_MARGIN: n = "cfg_pos_margin_rad"; break;
    case IG_MONITOR_FAULT_CFG_VEL_MARGIN: n = "cfg_vel_margin_rel"; break;
    case IG_MONITOR_FAULT_CFG_CONSISTENCY: n = "cfg_consistency_tol_rad"; break;
    case IG_MONITOR_FAULT_CFG_STALE: n = "cfg_stale_cycles"; break;
    case IG_MONITOR_FAULT_CFG_INPUT_FAULT: n = "cfg_input_fault_cycles"; break;
    case IG_MONITOR_FAULT_CFG_OVERSPEED: n = "cfg_overspeed"; break;
    case IG_MONITOR_FAULT_CFG_STOP_RAMP: n = "cfg_stop_ramp_cycles"; break;
    case IG_MONITOR_FAULT_CFG_STOP_TIMEOUT: n = "cfg_stop_timeout_cycles"; break;
    case IG_MONITOR_FAULT_CFG_STANDSTILL: n = "cfg_standstill_rad_s"; break;
    case IG_MONITOR_FAULT_CFG_STARTUP: n = "cfg_startup_cycles"; break;
    case IG_MONITOR_FAULT_CFG_PAYLOAD: n = "cfg_payload"; break;
    case IG_MONITOR_FAULT_CFG_DIRECTION: n = "cfg_direction_eps_m_s"; break;
    case IG_MONITOR_FAULT_CFG_SURFACE: n = "cfg_surface"; break;
    default: n = "unknown"; break;
    }
    return n;
}

const char *ig_monitor_startup_reason_name(ig_monitor_startup_reason r)
{
    const char *n = "unknown";
    switch (r) {
    case IG_MONITOR_WAIT_NONE: n = "none"; break;
    case IG_MONITOR_WAIT_JOINT_STATE: n = "wait_joint_state"; break;
    case IG_MONITOR_WAIT_MEAS_INVALID: n = "wait_meas_invalid"; break;
    case IG_MONITOR_WAIT_COMMAND: n = "wait_command"; break;
    case IG_MONITOR_WAIT_CMD_INVALID: n = "wait_cmd_invalid"; break;
    case IG_MONITOR_WAIT_VALID_CYCLES: n = "wait_valid_cycles"; break;
    default: n = "unknown"; break;
    }
    return n;
}

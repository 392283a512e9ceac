/* ig_plant: see the header. */
#include "host_sim/plant/ig_plant.h"

#include <math.h>
#include <string.h>

#define FNV_OFFSET 0xCBF29CE484222325ull
#define FNV_PRIME 0x100000001B3ull

uint64_t ig_plant_hash_u64(uint64_t h, uint64_t v)
{
    for (int i = 0; i < 8; i++) {
        h ^= (v >> (8 * i)) & 0xFFu;
        h *= FNV_PRIME;
    }
    return h;
}

uint64_t ig_plant_hash_doubles(uint64_t h, const double *v, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        uint64_t bits;
        memcpy(&bits, &v[i], sizeof bits);
        h = ig_plant_hash_u64(h, bits);
    }
    return h;
}

ig_status ig_plant_init(ig_plant *p, const ig_robot_desc *robot, const ig_scenario *scn, const ig_plant_human *human,
                        uint64_t seed)
{
    if (p == NULL || robot == NULL || scn == NULL) {
        return IG_E_ARG;
    }
    if (ig_scenario_check_robot(scn, robot, NULL, NULL, 0u) != IG_OK) {
        return IG_E_CONFIG; /* a partial start pose (ig_plant_scenario.h) */
    }
    memset(p, 0, sizeof *p);
    p->robot = robot;
    p->scn = *scn;
    p->seed = seed;
    p->dt_s = 1.0 / scn->rate_hz;
    p->hash = FNV_OFFSET;
    if (human != NULL) {
        p->has_human = true;
        p->human = *human;
    }
    if (ig_rbd_model_init_d(&p->model, robot) != IG_OK) {
        return IG_E_CONFIG;
    }
    ig_plant_rng_seed(&p->noise_rng, seed, 1u);
    for (uint8_t j = 0; j < robot->n_joints; j++) {
        const ig_joint_desc *jd = &robot->joints[j];
        ig_plant_drive_params dp;
        dp.lag_s = scn->drive_lag_s;
        dp.accel_rad_s2 = scn->drive_accel_rad_s2;
        dp.brake_decel_rad_s2 = 2.0 * scn->drive_accel_rad_s2;
        dp.quant_rad = scn->drive_quant_rad;
        dp.noise_rad = scn->drive_noise_rad;
        dp.vel_noise_rad_s = scn->drive_vel_noise_rad_s;
        dp.cmd_timeout_s = scn->drive_cmd_timeout_s;
        dp.pos_min = jd->pos_min;
        dp.pos_max = jd->pos_max;
        dp.vel_max = jd->vel_max;
        double q0 = 0.5 * (jd->pos_min + jd->pos_max);
        if (j < scn->n_start) {
            q0 = fmin(fmax(scn->start_q[j], jd->pos_min), jd->pos_max);
        }
        ig_plant_drive_init(&p->drive[j], &dp, q0);
    }
    ig_plant_motion_init(&p->motion, robot, &p->scn);
    p->first_fault_s = -1.0;
    for (uint8_t i = 0; i < scn->n_faults; i++) {
        if (p->first_fault_s < 0.0 || scn->faults[i].at_s < p->first_fault_s) {
            p->first_fault_s = scn->faults[i].at_s;
        }
    }
    double q[IG_MAX_JOINTS] = {0};
    for (uint8_t j = 0; j < robot->n_joints; j++) {
        q[j] = p->drive[j].q;
    }
    if (ig_rbd_update_d(&p->model, q, &p->st) != IG_OK) {
        return IG_E_CONFIG;
    }
    return IG_OK;
}

const ig_scn_fault *ig_plant_fault_active(const ig_plant *p, ig_scn_fault_kind k, ig_scn_msg m, double t_s)
{
    for (uint8_t i = 0; i < p->scn.n_faults; i++) {
        const ig_scn_fault *f = &p->scn.faults[i];
        if (f->kind != k) {
            continue;
        }
        if (m != IG_SCN_MSG_ANY && f->msg != IG_SCN_MSG_ANY && f->msg != m) {
            continue;
        }
        /* half a cycle of slack so "at 1.0" hits the cycle at 1.0 s exactly */
        double end = f->at_s + (f->for_s > 0.0 ? f->for_s : p->dt_s);
        if (t_s + 0.5 * p->dt_s >= f->at_s && t_s + 0.5 * p->dt_s < end) {
            return f;
        }
    }
    return NULL;
}

void ig_plant_cycle_begin(ig_plant *p, ig_plant_tx *tx)
{
    const ig_robot_desc *r = p->robot;
    double q[IG_MAX_JOINTS] = {0};
    memset(tx, 0, sizeof *tx);
    for (uint8_t j = 0; j < r->n_joints; j++) {
        q[j] = p->drive[j].q;
        ig_plant_drive_measure(&p->drive[j], &p->noise_rng, p->dt_s, &tx->q_meas[j], &tx->dq_meas[j]);
    }
    const ig_scn_fault *f = ig_plant_fault_active(p, IG_FAULT_NAN, IG_SCN_MSG_STATE, p->t_s);
    if (f != NULL) {
        for (uint8_t j = 0; j < r->n_joints; j++) {
            if (f->joint < 0 || f->joint == (int8_t)j) {
                tx->q_meas[j] = (double)NAN;
            }
        }
    }
    f = ig_plant_fault_active(p, IG_FAULT_RANGE, IG_SCN_MSG_STATE, p->t_s);
    if (f != NULL) {
        for (uint8_t j = 0; j < r->n_joints; j++) {
            if (f->joint < 0 || f->joint == (int8_t)j) {
                tx->q_meas[j] = f->value;
            }
        }
    }
    /* the controller reads its own encoders: the true positions */
    ig_plant_motion_step(&p->motion, q, &p->st, p->dt_s);
    memcpy(tx->dq_req, p->motion.dq_req, sizeof tx->dq_req);
    tx->payload_request = p->motion.payload_request;
    tx->payload_kg = p->motion.payload_kg;
    memcpy(tx->payload_com_m, p->motion.payload_com_m, sizeof tx->payload_com_m);
    if (tx->payload_request) {
        /* the payload is really mounted now (the monitor is told by frame) */
        ig_inertial pl;
        memset(&pl, 0, sizeof pl);
        pl.mass_kg = tx->payload_kg;
        memcpy(pl.com_m, tx->payload_com_m, sizeof pl.com_m);
        (void)ig_rbd_set_payload_d(&p->model, tx->payload_kg > 0.0 ? &pl : NULL);
    }
    p->tx = *tx;
    p->hash = ig_plant_hash_doubles(p->hash, tx->q_meas, r->n_joints);
    p->hash = ig_plant_hash_doubles(p->hash, tx->dq_meas, r->n_joints);
    p->hash = ig_plant_hash_doubles(p->hash, tx->dq_req, r->n_joints);
}

void ig_plant_cycle_end(ig_plant *p, const ig_plant_rx *rx)
{
    const ig_robot_desc *r = p->robot;
    bool ignore = p->bypass_monitor || ig_plant_fault_active(p, IG_FAULT_IGNORE_CLAMP, IG_SCN_MSG_ANY, p->t_s) != NULL;
    for (uint8_t j = 0; j < r->n_joints; j++) {
        if (ignore) {
            ig_plant_drive_command(&p->drive[j], p->tx.dq_req[j]);
        } else if (rx->have_clamped) {
            ig_plant_drive_command(&p->drive[j], rx->dq_clamped[j]);
        }
        /* a drive ignoring the clamp also ignores the stop output: the worst case */
        ig_plant_drive_set_brake(&p->drive[j], rx->stop_output && !ignore);
        ig_plant_drive_step(&p->drive[j], p->dt_s);
    }
    if (rx->stop_output) {
        p->stop_output_seen = true;
    }
    p->cycle++;
    p->t_s = (double)p->cycle * p->dt_s;
    double q[IG_MAX_JOINTS] = {0};
    double dq[IG_MAX_JOINTS] = {0};
    for (uint8_t j = 0; j < r->n_joints; j++) {
        q[j] = p->drive[j].q;
        dq[j] = p->drive[j].dq;
    }
    (void)ig_rbd_update_d(&p->model, q, &p->st);
    if (p->has_human) {
        (void)ig_plant_contact_check(&p->human, r, &p->st, dq, p->t_s, &p->contact);
    }
    p->hash = ig_plant_hash_u64(p->hash, ((uint64_t)rx->have_clamped << 1) | (uint64_t)rx->stop_output);
    if (rx->have_clamped) {
        p->hash = ig_plant_hash_doubles(p->hash, rx->dq_clamped, r->n_joints);
    }
}

bool ig_plant_finished(const ig_plant *p)
{
    return p->t_s + 0.5 * p->dt_s >= p->scn.duration_s;
}

double ig_plant_point_speed(const ig_plant *p, uint8_t pt)
{
    double dq[IG_MAX_JOINTS] = {0};
    for (uint8_t j = 0; j < p->robot->n_joints; j++) {
        dq[j] = p->drive[j].dq;
    }
    double v[3];
    ig_rbd_point_velocity_d(&p->st, pt, dq, v);
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double ig_plant_point_mass(const ig_plant *p, uint8_t pt)
{
    double dq[IG_MAX_JOINTS] = {0};
    for (uint8_t j = 0; j < p->robot->n_joints; j++) {
        dq[j] = p->drive[j].dq;
    }
    double v[3];
    ig_rbd_point_velocity_d(&p->st, pt, dq, v);
    return ig_rbd_reflected_mass_along_d(&p->st, pt, v);
}

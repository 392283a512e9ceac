/* ig_plant_motion: see the header. */
#include "host_sim/plant/ig_plant_motion.h"

#include <math.h>
#include <string.h>

#define JOINT_DONE_RAD 1e-3
#define CART_DONE_M 2e-3
#define DLS_LAMBDA_M 0.01
#define PAYLOAD_SETTLE_S 0.1

uint8_t ig_plant_motion_cart_point(const ig_robot_desc *robot, const ig_scn_step *st)
{
    if (st->point == 0xFFu || st->point >= robot->n_points) {
        return 0u; /* the first point: the flange or TCP on the shipped arms */
    }
    return st->point;
}

void ig_plant_motion_init(ig_plant_motion *m, const ig_robot_desc *robot, const ig_scenario *scn)
{
    memset(m, 0, sizeof *m);
    m->robot = robot;
    m->scn = scn;
}

bool ig_plant_motion_done(const ig_plant_motion *m)
{
    return m->step >= m->scn->n_steps;
}

static void next_step(ig_plant_motion *m)
{
    m->step++;
    m->step_t_s = 0.0;
    m->v_ref = 0.0;
    m->payload_sent = false;
}

/* Solve the 3x3 symmetric positive definite system A x = b (Cholesky). */
static bool solve3(const double a_in[3][3], const double b[3], double x[3])
{
    double l[3][3] = {{0}};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j <= i; j++) {
            double s = a_in[i][j];
            for (int k = 0; k < j; k++) {
                s -= l[i][k] * l[j][k];
            }
            if (i == j) {
                if (!(s > 0.0)) {
                    return false;
                }
                l[i][i] = sqrt(s);
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    double y[3];
    for (int i = 0; i < 3; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++) {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    for (int i = 2; i >= 0; i--) {
        double s = y[i];
        for (int k = i + 1; k < 3; k++) {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    return true;
}

static void scale_to_limits(const ig_robot_desc *r, double dq[])
{
    double worst = 1.0;
    for (uint8_t j = 0; j < r->n_joints; j++) {
        double ratio = fabs(dq[j]) / r->joints[j].vel_max;
        if (ratio > worst) {
            worst = ratio;
        }
    }
    for (uint8_t j = 0; j < r->n_joints; j++) {
        dq[j] /= worst;
    }
}

static double ramp(ig_plant_motion *m, double speed, double accel, double remaining, double dt_s)
{
    m->v_ref = fmin(speed, m->v_ref + accel * dt_s);
    return fmin(m->v_ref, sqrt(2.0 * accel * remaining));
}

void ig_plant_motion_step(ig_plant_motion *m, const double q[], const ig_rbd_state_d *st, double dt_s)
{
    const ig_robot_desc *r = m->robot;
    uint8_t n = r->n_joints;
    for (uint8_t j = 0; j < IG_MAX_JOINTS; j++) {
        m->dq_req[j] = 0.0;
    }
    m->payload_request = false;
    m->cart_speed_ref_m_s = 0.0;
    /* a step may finish at once (zero-length move): bounded by n_steps */
    for (int guard = 0; guard <= IG_SCN_MAX_STEPS && !ig_plant_motion_done(m); guard++) {
        const ig_scn_step *s = &m->scn->steps[m->step];
        if ((s->kind == IG_SCN_STEP_MOVE_JOINT || s->kind == IG_SCN_STEP_MOVE_CART) && m->step_t_s >= s->timeout_s) {
            m->steps_timed_out++;
            next_step(m);
            continue;
        }
        if (s->kind == IG_SCN_STEP_PAUSE) {
            if (m->step_t_s >= s->duration_s) {
                next_step(m);
                continue;
            }
            break;
        }
        if (s->kind == IG_SCN_STEP_PAYLOAD) {
            if (!m->payload_sent) {
                m->payload_request = true;
                m->payload_kg = s->payload_kg;
                memcpy(m->payload_com_m, s->payload_com_m, sizeof m->payload_com_m);
                m->payload_sent = true;
                break;
            }
            if (m->step_t_s >= PAYLOAD_SETTLE_S) {
                next_step(m);
                continue;
            }
            break;
        }
        if (s->kind == IG_SCN_STEP_MOVE_JOINT) {
            double e[IG_MAX_JOINTS] = {0};
            double emax = 0.0;
            for (uint8_t j = 0; j < n && j < s->n_values; j++) {
                e[j] = s->target[j] - q[j];
                emax = fmax(emax, fabs(e[j]));
            }
            if (emax < JOINT_DONE_RAD) {
                next_step(m);
                continue;
            }
            double v = ramp(m, s->speed, s->accel, emax, dt_s);
            for (uint8_t j = 0; j < n; j++) {
                m->dq_req[j] = v * e[j] / emax;
            }
            scale_to_limits(r, m->dq_req);
            break;
        }
        /* MOVE_CART */
        uint8_t p = ig_plant_motion_cart_point(r, s);
        double d[3];
        double dist = 0.0;
        for (int k = 0; k < 3; k++) {
            d[k] = s->target[k] - st->point_pos_m[p][k];
            dist += d[k] * d[k];
        }
        dist = sqrt(dist);
        if (dist < CART_DONE_M) {
            next_step(m);
            continue;
        }
        double v = ramp(m, s->speed, s->accel, dist, dt_s);
        m->cart_speed_ref_m_s = v;
        double vd[3] = {v * d[0] / dist, v * d[1] / dist, v * d[2] / dist};
        /* dq = J^T (J J^T + lambda^2 I)^-1 v */
        double a[3][3];
        for (int i = 0; i < 3; i++) {
            for (int k = 0; k < 3; k++) {
                double sum = (i == k) ? DLS_LAMBDA_M * DLS_LAMBDA_M : 0.0;
                for (uint8_t j = 0; j < n; j++) {
                    sum += st->point_jv[p][i][j] * st->point_jv[p][k][j];
                }
                a[i][k] = sum;
            }
        }
        double y[3];
        if (solve3((const double (*)[3])a, vd, y)) {
            for (uint8_t j = 0; j < n; j++) {
                m->dq_req[j] = st->point_jv[p][0][j] * y[0] + st->point_jv[p][1][j] * y[1] +
                               st->point_jv[p][2][j] * y[2];
            }
            scale_to_limits(r, m->dq_req);
        }
        break;
    }
    m->step_t_s += dt_s;
}

/* ig_plant_motion: the robot's own motion controller, playing a scenario
 * (host, double).
 *
 * Each cycle it reads the arm's joint positions (the controller's own
 * encoders: the drives' true state) and writes the joint velocities it
 * requests from the monitor. Steps (ig_plant_scenario.h):
 * - move_joint: every joint toward its target, synchronised so they arrive
 *   together; the fastest joint ramps up at `accel`, runs at `speed` and
 *   slows down as sqrt(2 accel remaining) (done within 1e-3 rad);
 * - move_cart: a monitored point in a straight line to a base-frame target:
 *   reference speed ramped at `accel` up to `speed`, slowed as
 *   sqrt(2 accel remaining), along the unit vector to the target; joint
 *   velocities from the point's linear Jacobian by damped least squares
 *   (lambda 0.01 m), scaled down together if any joint would exceed its
 *   vel_max (done within 2 mm). The reference does not know the monitor:
 *   when the monitor clamps, the controller keeps asking for `speed`;
 * - pause: zero velocity; payload: zero velocity and one payload request,
 *   then 0.1 s of standstill.
 * A move that has not finished after its timeout_s gives up (next step).
 * After the last step the controller requests zero. */
#ifndef IG_PLANT_MOTION_H
#define IG_PLANT_MOTION_H

#include <stdbool.h>
#include <stdint.h>

#include "host_sim/plant/ig_plant_scenario.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"

typedef struct {
    const ig_robot_desc *robot;
    const ig_scenario *scn;
    uint8_t step;          /* index of the current step; n_steps = finished */
    double step_t_s;       /* time in the current step */
    double v_ref;          /* current reference speed of the step's ramp */
    bool payload_sent;
    uint32_t steps_timed_out;
    /* outputs of the last ig_plant_motion_step */
    double dq_req[IG_MAX_JOINTS];
    bool payload_request;  /* true in the one cycle a payload request is due */
    double payload_kg;
    double payload_com_m[3];
    double cart_speed_ref_m_s; /* reference speed of the current Cartesian move (0 otherwise) */
} ig_plant_motion;

/* The point a move_cart step drives: its `point`, or point 0 (the flange or
 * TCP of the shipped arms) for 0xFF or an index the robot does not have. */
uint8_t ig_plant_motion_cart_point(const ig_robot_desc *robot, const ig_scn_step *st);

void ig_plant_motion_init(ig_plant_motion *m, const ig_robot_desc *robot, const ig_scenario *scn);

/* One cycle of dt_s at joint positions q with the rigid-body state st
 * evaluated at q (st->valid). Writes m->dq_req and the payload request. */
void ig_plant_motion_step(ig_plant_motion *m, const double q[], const ig_rbd_state_d *st, double dt_s);

bool ig_plant_motion_done(const ig_plant_motion *m);

#endif

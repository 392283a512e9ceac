/* ig_plant_contact: what happens when the arm reaches the human (host).
 *
 * At the first cycle a monitored point's sphere touches an enabled body
 * region (ig_plant_human_touch), the contact is evaluated with the paper's
 * collision model (models/collision: ig_collision_simulate) at that
 * instant's impact speed |J_v dq| of the point (true joint velocities, not
 * the encoder's) and its reflected mass along the direction of motion
 * (ig_rbd_reflected_mass_along_d with the payload of the moment), for the
 * human's contact case. The result is judged against the paper's
 * tolerances (models/core/ig_body.h): peak force for every region and, for
 * the chest, also the 22 mm compression. Only the primary impact is
 * evaluated (later touches during the same contact are not new contacts). */
#ifndef IG_PLANT_CONTACT_H
#define IG_PLANT_CONTACT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host_sim/plant/ig_plant_human.h"
#include "models/collision/ig_collision.h"
#include "models/rbd/ig_rbd.h"

typedef struct {
    bool happened;
    double t_s;                /* time of the first touch, s from the start */
    uint8_t point;
    ig_region region;
    ig_contact_case contact;
    double speed_m_s;          /* impact speed of the point */
    double mass_kg;            /* reflected mass along the motion */
    double tolerance_N;        /* force tolerance of the region */
    double tolerance_mm;       /* chest compression tolerance (0 for other regions) */
    ig_status model_status;    /* of ig_collision_simulate */
    ig_injury_indices ind;
    bool within_tolerance;     /* model ran and peak force (and chest CC) within tolerance */
} ig_plant_contact_event;

/* Checks every point of st (valid) against the human at true joint
 * velocities dq; if one touches and no contact happened yet, evaluates and
 * fills *ev (happened = true). Returns true on the cycle a contact begins. */
bool ig_plant_contact_check(const ig_plant_human *h, const ig_robot_desc *robot, const ig_rbd_state_d *st,
                            const double dq[], double t_s, ig_plant_contact_event *ev);

/* Evaluate one contact directly (used by the demo's counterfactual). */
void ig_plant_contact_evaluate(ig_region region, ig_contact_case contact, double mass_kg, double speed_m_s,
                               ig_plant_contact_event *ev);

/* Text of a predicted force for the live views: "%.0f N", or ">6553 N"
 * (at least) when the monitor reports no bound (no direction of motion, or a
 * value at the DIAG frame's 6553.5 N ceiling, which means "at least"). */
const char *ig_plant_force_text(char *buf, size_t len, double force_N);

#endif

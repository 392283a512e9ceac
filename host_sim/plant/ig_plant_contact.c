/* ig_plant_contact: see the header. */
#include "host_sim/plant/ig_plant_contact.h"

#include "models/collision/ig_collision_cli.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ig_plant_contact_evaluate(ig_region region, ig_contact_case contact, double mass_kg, double speed_m_s,
                               ig_plant_contact_event *ev)
{
    ev->region = region;
    ev->contact = contact;
    ev->mass_kg = mass_kg;
    ev->speed_m_s = speed_m_s;
    ev->tolerance_N = ig_collision_force_tolerance_N(region);
    ev->tolerance_mm = (region == IG_REGION_CHEST) ? IG_TOL_CHEST_DEFLECTION_MM : 0.0;
    memset(&ev->ind, 0, sizeof ev->ind);
    /* the model's input range: a heavier mass is clipped to its maximum
     * (never happens for the shipped arms away from singularities), a speed
     * above 10 m/s is refused and counts as not within tolerance */
    double m = fmin(fmax(mass_kg, IG_COLLISION_MASS_MIN_KG), IG_COLLISION_MASS_MAX_KG);
    ev->model_status = ig_collision_simulate(NULL, region, m, speed_m_s, contact, &ev->ind, NULL);
    ev->within_tolerance = ev->model_status == IG_OK && ev->ind.peak_force_N <= ev->tolerance_N &&
                           (region != IG_REGION_CHEST || ev->ind.chest_deflection_mm <= ev->tolerance_mm);
}

bool ig_plant_contact_check(const ig_plant_human *h, const ig_robot_desc *robot, const ig_rbd_state_d *st,
                            const double dq[], double t_s, ig_plant_contact_event *ev)
{
    if (ev->happened || h == NULL || !st->valid) {
        return false;
    }
    for (uint8_t p = 0; p < robot->n_points && p < st->n_points; p++) {
        int r = ig_plant_human_touch(h, st->point_pos_m[p], robot->points[p].radius_m, NULL);
        if (r < 0) {
            continue;
        }
        double v[3];
        ig_rbd_point_velocity_d(st, p, dq, v);
        double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        double mass = ig_rbd_reflected_mass_along_d(st, p, v); /* cap for a zero v: heavy side */
        ev->happened = true;
        ev->t_s = t_s;
        ev->point = p;
        ig_plant_contact_evaluate((ig_region)r, h->contact, mass, speed, ev);
        return true;
    }
    return false;
}

const char *ig_plant_force_text(char *buf, size_t len, double force_N)
{
    if (!(force_N < 6553.0)) {
        (void)snprintf(buf, len, ">6553 N");
    } else {
        (void)snprintf(buf, len, "%.0f N", force_N);
    }
    return buf;
}

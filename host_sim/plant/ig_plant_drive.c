/* ig_plant_drive: see the header. */
#include "host_sim/plant/ig_plant_drive.h"

#include <math.h>
#include <string.h>

void ig_plant_drive_init(ig_plant_drive *d, const ig_plant_drive_params *p, double q0)
{
    memset(d, 0, sizeof *d);
    d->p = *p;
    d->q = q0;
    d->cmd_age_s = 1e9; /* no command yet: hold still */
}

void ig_plant_drive_command(ig_plant_drive *d, double dq_cmd)
{
    if (isfinite(dq_cmd)) {
        d->dq_cmd = dq_cmd;
        d->cmd_age_s = 0.0;
    }
}

void ig_plant_drive_set_brake(ig_plant_drive *d, bool on)
{
    d->braking = on;
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

void ig_plant_drive_step(ig_plant_drive *d, double dt_s)
{
    const ig_plant_drive_params *p = &d->p;
    double target = d->dq_cmd;
    double accel = p->accel_rad_s2;
    if (d->cmd_age_s > p->cmd_timeout_s) {
        target = 0.0; /* communication watchdog */
    }
    if (d->braking) {
        target = 0.0;
        accel = p->brake_decel_rad_s2;
    }
    target = clampd(target, -p->vel_max, p->vel_max);
    /* first-order lag, exact discretisation, then the acceleration limit */
    double want = target;
    if (p->lag_s > 0.0 && !d->braking) {
        want = d->dq + (target - d->dq) * (1.0 - exp(-dt_s / p->lag_s));
    }
    double dv_max = accel * dt_s;
    double dv = clampd(want - d->dq, -dv_max, dv_max);
    double dq_new = d->dq + dv;
    /* trapezoid integration of the position */
    double q_new = d->q + 0.5 * (d->dq + dq_new) * dt_s;
    d->at_limit = false;
    if (q_new > p->pos_max) {
        q_new = p->pos_max;
        dq_new = 0.0;
        d->at_limit = true;
    } else if (q_new < p->pos_min) {
        q_new = p->pos_min;
        dq_new = 0.0;
        d->at_limit = true;
    }
    d->q = q_new;
    d->dq = dq_new;
    d->cmd_age_s += dt_s;
}

static double quantise(double x, double quantum)
{
    return quantum > 0.0 ? quantum * floor(x / quantum + 0.5) : x;
}

void ig_plant_drive_measure(const ig_plant_drive *d, ig_plant_rng *rng, double cycle_s, double *q_meas,
                            double *dq_meas)
{
    double q = d->q;
    double dq = d->dq;
    /* draw both noises every call, so the stream does not depend on the
     * configured sigmas being zero or not */
    double nq = ig_plant_rng_gauss(rng);
    double nv = ig_plant_rng_gauss(rng);
    q += d->p.noise_rad * nq;
    dq += d->p.vel_noise_rad_s * nv;
    *q_meas = quantise(q, d->p.quant_rad);
    /* a velocity estimated from encoder counts has the quantum per cycle */
    *dq_meas = quantise(dq, cycle_s > 0.0 ? d->p.quant_rad / cycle_s : 0.0);
}

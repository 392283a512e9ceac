/* ig_plant_drive: one simulated joint drive (host, double).
 *
 * The drive follows its commanded velocity through a first-order lag
 * (time constant lag_s) and an acceleration limit, integrates the position,
 * stops at the joint limits, and reports what its encoder would: position
 * and velocity with gaussian noise and quantised to the encoder quantum.
 * If no command arrives for cmd_timeout_s it ramps to zero at its
 * acceleration limit (the drive's own communication watchdog), and a
 * brake (the monitor's stop output) stops it at brake_decel_rad_s2.
 * Deterministic: all randomness comes from the ig_plant_rng given. */
#ifndef IG_PLANT_DRIVE_H
#define IG_PLANT_DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "host_sim/plant/ig_plant_rng.h"

typedef struct {
    double lag_s;              /* >= 0; 0 = follows at once (up to accel) */
    double accel_rad_s2;       /* > 0 */
    double brake_decel_rad_s2; /* > 0, used when braking */
    double quant_rad;          /* >= 0; velocity is quantised to quant_rad / cycle */
    double noise_rad;          /* 1 sigma, >= 0 */
    double vel_noise_rad_s;    /* 1 sigma, >= 0 */
    double cmd_timeout_s;      /* > 0 */
    double pos_min, pos_max;   /* joint limits (rad or m) */
    double vel_max;            /* |dq| saturates here */
} ig_plant_drive_params;

typedef struct {
    ig_plant_drive_params p;
    double q;          /* true position */
    double dq;         /* true velocity */
    double dq_cmd;     /* last command */
    double cmd_age_s;  /* time since the last command */
    bool braking;      /* stop output asserted */
    bool at_limit;     /* hit a joint limit (stopped there) */
} ig_plant_drive;

void ig_plant_drive_init(ig_plant_drive *d, const ig_plant_drive_params *p, double q0);
/* A new velocity command (non-finite commands are ignored: a real drive
 * rejects them; the age keeps growing). */
void ig_plant_drive_command(ig_plant_drive *d, double dq_cmd);
void ig_plant_drive_set_brake(ig_plant_drive *d, bool on);
/* Advance by dt_s > 0. */
void ig_plant_drive_step(ig_plant_drive *d, double dt_s);
/* Encoder readings (noise drawn from rng, then quantised). */
void ig_plant_drive_measure(const ig_plant_drive *d, ig_plant_rng *rng, double cycle_s, double *q_meas,
                            double *dq_meas);

#endif

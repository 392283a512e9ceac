/* ig_audit_loggen: makes candump logs of a real monitor run for the audit's
 * tests (host). The monitor is the firmware's own ig_app (native profile,
 * ig_app_config_default) on the simulated bus (hal/sim); its HAL is
 * wrapped by the Linux target's logger (ig_canlog), so the log has exactly
 * the lines `impactguard --log` writes. The other node plays ideal drives
 * (the position integrates the clamped command, the measured velocity is
 * the clamped command) and a motion controller that requests a constant
 * joint velocity. */
#ifndef IG_AUDIT_LOGGEN_H
#define IG_AUDIT_LOGGEN_H

#include <stdint.h>
#include <stdio.h>

#include "firmware/app/ig_app.h"
#include "models/rbd/ig_robot.h"

typedef struct {
    const ig_robot_desc *robot;
    uint32_t rate_hz;                /* 1000 */
    uint32_t cycles;                 /* monitor cycles to run */
    double q0[IG_MAX_JOINTS];        /* start position (within the limits) */
    double dq_req[IG_MAX_JOINTS];    /* the controller's constant request */
    uint32_t stop_requests_at;       /* cycle from which the controller stops sending requests (0: never) */
} ig_audit_loggen_opts;

/* Defaults: 1000 Hz, 400 cycles, q0 = the middle of each joint's range,
 * request 0.8 rad/s on every joint. */
void ig_audit_loggen_defaults(ig_audit_loggen_opts *o, const ig_robot_desc *robot);

/* Runs and writes the log to fp. cfg_out (may be NULL) gets the
 * configuration the monitor ran with. IG_OK, or the app's init error. */
ig_status ig_audit_loggen_run(const ig_audit_loggen_opts *o, FILE *fp, ig_app_config *cfg_out);

#endif

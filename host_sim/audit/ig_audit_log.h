/* ig_audit_log: the log audit of `ig-audit log` (host).
 *
 * Reads a candump log of a run (ig_audit_candump.h), decodes every frame
 * with the protocol's own codecs (firmware/protocol: native profile with
 * E2E, or CiA 402 PDOs), rebuilds each monitor cycle and recomputes its
 * limit independently of the firmware, in double precision:
 *   - cycle boundary: the monitor's STATUS frame (one per cycle, sent after
 *     the clamped command, firmware/app/ig_app.c); cycle numbers count the
 *     STATUS frames of the log from 0;
 *   - inputs of a cycle: the latest joint states and velocity requests
 *     that passed the E2E check before the boundary (the monitor's view),
 *     the clamped command sent in the cycle, the payload last acknowledged
 *     as applied;
 *   - limit: per monitored point, the speed of the clamped command
 *     (J_v(q) dq, models/rbd double), the reflected mass along it, and the
 *     allowed impact speed for that mass from the full collision model
 *     (ig_audit_speed.h: fine curve, exact model where the curve cannot
 *     decide) or ISO/TS 15066, as the configuration's basis says, with the
 *     same tolerances, uncertainty factor, guarded regions, contact cases
 *     and height zones. A violation: commanded speed > direction_eps and
 *     speed + allowance (a_max (T_cycle + latency)) > allowed speed. In
 *     START_UP and FAULT any non-zero command is a violation.
 *   - safe stop: a category-0 stop or FAULT without the stop output; a
 *     SAFE_STOP that has not asserted the stop output after
 *     stop_timeout_cycles (+1 cycle of slack) or still commands motion
 *     after stop_ramp_cycles (+1); a stop output released without a fault
 *     reset; and faults the audit sees itself while the monitor stays in
 *     RUN: a joint's measured data or the command stale for longer than
 *     stale_cycles + input_fault_cycles (+2), a measured point speed above
 *     the allowed speed minus the allowance plus overspeed_tol_m_s for
 *     longer than overspeed_cycles (+2);
 *   - protection: every frame of a known native id whose E2E check fails
 *     (CRC, repeated or wrong-sequence counter), or that is malformed or
 *     out of range.
 * Exit codes of the command (ig_audit_log_exit_code): 0 clean, 1 findings,
 * 2 unreadable input or an inconclusive log (ig_audit_log_inconclusive: no
 * decodable frame, or no STATUS frame and so no monitor cycle to check; an
 * empty or garbage-only log proves nothing and is never "clean"). */
#ifndef IG_AUDIT_LOG_H
#define IG_AUDIT_LOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "host_sim/audit/ig_audit_report.h"

#include "firmware/app/ig_app.h"
#include "host_sim/audit/ig_audit_speed.h"
#include "models/rbd/ig_robot.h"

typedef enum {
    IG_AUDIT_FIND_LIMIT = 0,      /* a clamped command exceeded the limit */
    IG_AUDIT_FIND_STOP = 1,       /* a fault not followed by the safe stop in time */
    IG_AUDIT_FIND_PROTECTION = 2, /* CRC / counter / format failure */
    IG_AUDIT_FIND_CLASS_COUNT = 3
} ig_audit_finding_class;

typedef struct {
    ig_audit_finding_class cls;
    uint64_t cycle;       /* STATUS frames before it (0-based) */
    uint64_t line;        /* log line */
    uint64_t time_us;
    uint32_t can_id;      /* protection: the frame's id */
    int point;            /* limit: the point (-1 none) */
    int region;           /* limit: the binding region (-1 none) */
    double speed_m_s;     /* limit: commanded speed of the point */
    double allowance_m_s;
    double allowed_m_s;   /* allowed impact speed at the mass */
    double mass_kg;       /* reflected mass along the command */
    bool exact;           /* allowed speed from the exact model (not the curve) */
    char what[200];
} ig_audit_finding;

typedef struct {
    const ig_robot_desc *robot;
    ig_app_config app;        /* the run's configuration (profile, cycle, E2E, monitor) */
    double curve_ratio;
    int threads;
    bool quiet;
    size_t max_findings;      /* findings kept in detail (all are counted) */
    ig_audit_weakened weakened; /* settings of --config weaker than the defaults (flagged in the report) */
} ig_audit_log_opts;

/* Per cycle, what the audit recomputed (kept for the CSV and the plot). */
typedef struct {
    uint64_t line;
    uint64_t time_us;
    uint8_t state;            /* monitor state from STATUS (0xFF unknown) */
    bool stop_output;
    bool have_clamped;
    float alpha;
    double q[IG_MAX_JOINTS];
    double dq_meas[IG_MAX_JOINTS];
    double dq_req[IG_MAX_JOINTS];
    double dq_out[IG_MAX_JOINTS];
    double payload_kg;
    double payload_com_m[3];
    uint32_t meas_age[IG_MAX_JOINTS];
    uint32_t cmd_age;
    /* per point: recomputed */
    double speed_cmd[IG_MAX_POINTS];
    double mass_cmd[IG_MAX_POINTS];
    double speed_meas[IG_MAX_POINTS];
    double mass_meas[IG_MAX_POINTS];
    double allowed_cmd[IG_MAX_POINTS];
    double allowed_meas[IG_MAX_POINTS];
    uint8_t active_mask[IG_MAX_POINTS];
} ig_audit_log_cycle;

typedef struct {
    ig_audit_log_opts opts;
    ig_audit_model basis_models[2];  /* models the basis uses (paper and/or iso) */
    size_t n_basis;
    ig_audit_limits limits;
    const char *file_name;
    uint64_t lines, records, skipped;
    uint64_t frames_native, frames_cia402, frames_unknown, frames_error;
    uint64_t frames_event_first;     /* first frames of an event id (FAULT_RESET,
                                      * CONFIG_REQUEST) used, as the monitor does */
    uint64_t n_cycles;
    ig_audit_log_cycle *cycles;      /* n_cycles entries */
    size_t cap_cycles;
    uint64_t n_findings[IG_AUDIT_FIND_CLASS_COUNT];
    size_t n_kept;
    ig_audit_finding *findings;      /* n_kept entries */
    size_t cap_findings;
    uint64_t cycles_missing_command; /* RUN cycles without a complete clamped command */
    uint64_t exact_evaluations;      /* cycles the exact model had to decide */
    ig_audit_curve *curve;
    double time_first_s, time_last_s;
    bool time_backwards;             /* a timestamp went backwards somewhere */
} ig_audit_log_result;

/* opts for robot with the defaults of impactguard (ig_app_config_default,
 * native profile, 1000 Hz) and a curve ratio of IG_AUDIT_CURVE_RATIO_DEFAULT. */
ig_status ig_audit_log_opts_default(ig_audit_log_opts *o, const ig_robot_desc *robot);

/* Audits the log in fp (name for messages). IG_OK with res filled (findings
 * may be 0 or more), IG_E_FORMAT / IG_E_IO with "FILE:LINE: reason" in err
 * for unreadable input, IG_E_CONFIG for a configuration the audit cannot
 * use. Free res with ig_audit_log_free. */
ig_status ig_audit_log_run(const ig_audit_log_opts *o, FILE *fp, const char *file_name, ig_audit_log_result *res,
                           char *err, size_t err_len);
void ig_audit_log_free(ig_audit_log_result *res);

/* Total findings of all classes. */
uint64_t ig_audit_log_total_findings(const ig_audit_log_result *res);

/* Why the audit of res proves nothing, or NULL when it is conclusive:
 * "no frames" when no frame of the configured profile's identifiers was
 * decoded (frames_native + frames_cia402 == 0: empty log, only skipped
 * lines, error frames or unknown ids), else "no monitor status cycles"
 * when the log has no STATUS frame (n_cycles == 0). Errs toward
 * inconclusive: such a log is never reported clean. */
const char *ig_audit_log_inconclusive(const ig_audit_log_result *res);

/* The exit status of `ig-audit log` for res: 2 inconclusive (above), else
 * 1 with any finding, else 0 (clean). */
int ig_audit_log_exit_code(const ig_audit_log_result *res);

/* report.md, findings.csv, findings.json, cycles.csv, speed.svg in dir. An
 * inconclusive audit's report says "INCONCLUSIVE" with the reason (and
 * findings.json "result": "inconclusive"), never clean. */
bool ig_audit_log_write_report(const ig_audit_log_result *res, const char *dir, char *err, size_t err_len);

const char *ig_audit_finding_class_name(ig_audit_finding_class c);

#endif

/* ig_plant_scenario: the scenario a plant run plays (host).
 *
 * A scenario is a small line-oriented text file (format: docs/simulator.md):
 * settings (robot, rate, duration, start pose, drive model, human), a
 * sequence of motion steps (joint or Cartesian moves with requested speeds,
 * pauses, payload changes) and timed fault injections, plus what a test
 * expects (a safe stop within a time). The parser validates every field and
 * its range; an error names the file, the line and the field, and nothing is
 * half-applied (the output is written only on IG_OK). */
#ifndef IG_PLANT_SCENARIO_H
#define IG_PLANT_SCENARIO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "models/core/ig_status.h"
#include "models/rbd/ig_robot.h"

#define IG_SCN_MAX_JOINTS 7   /* = IG_MAX_JOINTS of models/rbd/ig_robot.h */
#define IG_SCN_MAX_STEPS 64
#define IG_SCN_MAX_FAULTS 32
#define IG_SCN_NAME_LEN 32
#define IG_SCN_PATH_LEN 256
#define IG_SCN_MAX_LINE 512    /* longer lines are an error */
#define IG_SCN_MAX_BYTES 65536 /* larger files are an error */

typedef enum {
    IG_SCN_PROFILE_UNSET = 0, /* take the command line's (default native) */
    IG_SCN_PROFILE_NATIVE,
    IG_SCN_PROFILE_CIA402
} ig_scn_profile;

typedef enum {
    IG_SCN_STEP_MOVE_JOINT = 0, /* to joint positions, at most `speed` rad/s on any joint */
    IG_SCN_STEP_MOVE_CART,      /* a monitored point in a straight line to xyz at `speed` m/s */
    IG_SCN_STEP_PAUSE,          /* request zero velocity for duration_s */
    IG_SCN_STEP_PAYLOAD         /* request a payload change (sent at standstill) */
} ig_scn_step_kind;

typedef struct {
    ig_scn_step_kind kind;
    uint32_t line;                     /* source line, for messages */
    uint8_t n_values;                  /* joint: n_joints values; cart: 3 */
    double target[IG_SCN_MAX_JOINTS];  /* rad (or m, prismatic) / base-frame m */
    double speed;                      /* rad/s (joint) or m/s (cart), > 0 */
    double accel;                      /* rad/s^2 or m/s^2 ramp, > 0 */
    uint8_t point;                     /* cart: monitored point index */
    double timeout_s;                  /* move gives up after this long (then next step) */
    double duration_s;                 /* pause */
    double payload_kg;                 /* payload: mass, 0 = none */
    double payload_com_m[3];           /* payload: COM in the flange frame */
} ig_scn_step;

typedef enum {
    IG_FAULT_DROP = 0,     /* frames are not delivered */
    IG_FAULT_DELAY,        /* frames arrive delay_ms late */
    IG_FAULT_DUPLICATE,    /* every frame is delivered twice */
    IG_FAULT_REORDER,      /* consecutive frames of one ID swap places */
    IG_FAULT_CRC,          /* the E2E CRC byte is wrong */
    IG_FAULT_COUNTER_JUMP, /* the alive counter skips `value` steps (once, or every cycle of for_s) */
    IG_FAULT_NAN,          /* a joint's measured value is NaN (where the encoding can carry it) */
    IG_FAULT_RANGE,        /* a joint's measured position is `value` (outside its limits) */
    IG_FAULT_IGNORE_CLAMP, /* the drives follow the requested, not the clamped command */
    IG_FAULT_BUS_OFF,      /* the monitor's controller reports bus-off */
    IG_FAULT_SPOOF,        /* another node sends command frames */
    IG_FAULT_STALL_MONITOR,/* the monitor does not run (no cycles) */
    IG_FAULT_KIND_COUNT
} ig_scn_fault_kind;

typedef enum {
    IG_SCN_MSG_ANY = 0, /* every frame of the plant's */
    IG_SCN_MSG_STATE,   /* joint state (native state frame or TPDO) */
    IG_SCN_MSG_COMMAND, /* requested velocities from the motion controller */
    IG_SCN_MSG_CLAMPED  /* the monitor's clamped velocities, toward the drives */
} ig_scn_msg;

typedef struct {
    ig_scn_fault_kind kind;
    uint32_t line;
    ig_scn_msg msg;     /* which frames, for frame faults */
    int8_t joint;       /* NAN/RANGE: joint index, -1 = every joint */
    double at_s;        /* start, s from the scenario's start */
    double for_s;       /* duration (0 = one frame / one event) */
    double delay_ms;    /* DELAY */
    double value;       /* RANGE: position; COUNTER_JUMP: steps */
} ig_scn_fault;

typedef struct {
    char robot[IG_SCN_NAME_LEN];  /* "" = from the command line */
    double rate_hz;               /* cycle rate of the drives and the controller */
    double duration_s;            /* the run ends after this long at most */
    ig_scn_profile profile;
    bool has_seed;
    uint64_t seed;
    uint8_t n_start;              /* 0 = the middle of each joint's range; else every joint of the robot */
    uint32_t start_line;          /* line of 'start' (0: none) */
    double start_q[IG_SCN_MAX_JOINTS];
    /* drive model (every joint) */
    double drive_lag_s;           /* first-order lag time constant, >= 0 */
    double drive_accel_rad_s2;    /* acceleration limit, > 0 */
    double drive_quant_rad;       /* encoder quantum, >= 0 (0 = none) */
    double drive_noise_rad;       /* position noise, 1 sigma, >= 0 */
    double drive_vel_noise_rad_s; /* velocity noise, 1 sigma, >= 0 */
    double drive_cmd_timeout_s;   /* drive stops when no command for this long */
    char human[IG_SCN_PATH_LEN];  /* "" none, "default", or a file (relative to the scenario's directory) */
    uint8_t n_steps;
    ig_scn_step steps[IG_SCN_MAX_STEPS];
    uint8_t n_faults;
    ig_scn_fault faults[IG_SCN_MAX_FAULTS];
    /* expectations, for tests */
    bool expect_safe_stop;
    double expect_stop_within_ms; /* after the first fault's start, at 1 kHz (ig_plant_faultwatch.h) */
    double expect_output_within_ms; /* stop output bound; 0 = the default (ig_plant_faultwatch.h) */
    bool expect_no_injury;        /* every contact within its tolerance */
    bool expect_rejected;         /* the faulty frames are rejected (counted), and no stop is needed */
} ig_scenario;

/* Fills the documented defaults (1000 Hz, 10 s, drive lag 5 ms, 50 rad/s^2,
 * quantum 2*pi/2^20, no noise, command timeout 20 ms, no human, no steps). */
void ig_scenario_defaults(ig_scenario *s);

/* Parses text[0..len) named file_name (for messages). On an error returns
 * IG_E_FORMAT (syntax, unknown keyword), IG_E_RANGE (a value outside its
 * range) or IG_E_FULL (too many steps/faults), writes one line
 * "FILE:LINE: field 'NAME': what was wrong" into err (always
 * NUL-terminated when err_len > 0) and leaves *out untouched. Accepts any
 * bytes (NUL, binary): never reads outside text[0..len). */
ig_status ig_scenario_parse(const char *text, size_t len, const char *file_name, ig_scenario *out, char *err,
                            size_t err_len);

/* A `start` must give every joint of the robot (a partial pose would leave
 * the rest at a default the author did not choose). ig_scenario_parse checks
 * it when the scenario names its robot; this checks it against the robot
 * the run uses (e.g. --robot). IG_OK, or IG_E_CONFIG with
 * "FILE:LINE: field 'start': ..." in err. */
ig_status ig_scenario_check_robot(const ig_scenario *s, const ig_robot_desc *robot, const char *file_name, char *err,
                                  size_t err_len);

/* Reads a file (at most IG_SCN_MAX_BYTES) and parses it; IG_E_IO if it
 * cannot be read (err says why). */
ig_status ig_scenario_load(const char *path, ig_scenario *out, char *err, size_t err_len);

/* Names for messages and traces. */
const char *ig_scn_fault_name(ig_scn_fault_kind k);
const char *ig_scn_msg_name(ig_scn_msg m);

#endif

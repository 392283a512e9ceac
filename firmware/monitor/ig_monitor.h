/* ig_monitor: the safety monitor's one fixed-cost step (issue 5).
 *
 *   ig_monitor_step(state, inputs) -> outputs
 *
 * Pure: no I/O, no heap, no recursion, no clock. Every loop is bounded by a
 * compile-time constant or by a count validated once in ig_monitor_init, and
 * every point, region and contact case is evaluated every cycle, so the cost
 * does not depend on the inputs. Freestanding, single precision (float).
 *
 * One step:
 *  1. validate the inputs (NaN/Inf, joint range + margin, joint speed limit +
 *     margin, measured velocity consistent with the change of position,
 *     stale data); rejected values are counted and replaced by the last
 *     accepted ones (measured) or by a ramp towards zero (command);
 *  2. per monitored point: Cartesian velocity from the measured state and
 *     from the command, direction, reflected mass (models/rbd), latency
 *     allowance a_max * (T_cycle + latency);
 *  3. allowed speed per guarded region and contact case: generated tables
 *     (paper model, models/safety_map), ISO/TS 15066 Annex A
 *     (models/iso15066), or the lower of both; predicted forces carry the
 *     model-uncertainty factor;
 *  4. clamp: alpha in [0,1], the largest factor so that for every point
 *     alpha*|v_cmd| + allowance <= v_allowed(reflected mass);
 *  5. supervise: persistent command faults, a second command sender, an
 *     overspeed while the speed already falls along the stop ramp -> safe
 *     stop (category 1: a monitored ramp, SS1-r: the stop output the cycle
 *     any joint or monitored point leaves the deceleration envelope, else at
 *     standstill or the timeout); drives not following (overspeed), persistent
 *     measured-data faults, loss of all joint data, internal error, model
 *     failure, the integrity events (cycle break, measured-data second
 *     sender, foreign frame on an own id, restart) -> stop output at once
 *     (category 0);
 *  6. outputs: everything the step decided.
 *
 * State machine (every transition is logged in the outputs):
 *   START_UP  --valid, consistent data for startup_cycles-->  RUN
 *   RUN       --category-1 fault-->  SAFE_STOP  --standstill or timeout-->  FAULT
 *   SAFE_STOP --envelope left / measured data rejected-->  FAULT (at once)
 *   any       --category-0 fault-->  FAULT (stop output at once)
 *   FAULT     --reset request at standstill with valid data-->  START_UP
 * No other path leaves FAULT: every fault is latched until that reset.
 * The stop output is asserted (true) in START_UP and FAULT and once a safe
 * stop has ended; it is released only in RUN and during the SAFE_STOP ramp.
 * A configuration refused by ig_monitor_init leaves the state in FAULT with
 * the fault code naming the field; no reset leaves that fault.
 *
 * Design defaults and their reasons: docs/monitor.md. */
#ifndef IG_MONITOR_H
#define IG_MONITOR_H

#include "models/core/ig_body.h"
#include "models/core/ig_status.h"
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_rbd_reflect.h"
#include "models/rbd/ig_robot.h"
#include "models/safety_map/ig_safety_map.h"

#include <stdbool.h>
#include <stdint.h>

#define IG_MONITOR_LOG_LEN 8u          /* transitions kept in the outputs (ring) */
#define IG_MONITOR_AGE_NEVER 0xFFFFu   /* age of a value that never arrived */
#define IG_MONITOR_VECTOR_COUNT 32u    /* steps run by ig_monitor_run_vectors */
/* Masses above the safety map's grid at which the paper-model allowed
 * speed is precomputed at init (log-spaced up to heavy_mass_max_kg). */
#define IG_MONITOR_HEAVY_GRID 16u
#define IG_MONITOR_MASS_GRID (IG_SAFETY_MAP_N_MASS + IG_MONITOR_HEAVY_GRID)

/* ---- enums (names stable; values only ever appended) ------------------- */

/* Largest overspeed tolerance a configuration may set (m/s): a persistent
 * excess up to it is not caught, so it is bounded to a few per cent of the
 * allowed speeds the monitor typically enforces (0.3-0.6 m/s). */
#define IG_MONITOR_OVERSPEED_TOL_MAX_M_S 0.02f

typedef enum {
    IG_MONITOR_START_UP = 0,  /* waiting for complete, consistent data; zero command */
    IG_MONITOR_RUN = 1,       /* clamping the command */
    IG_MONITOR_SAFE_STOP = 2, /* category-1 stop in progress: ramp to zero */
    IG_MONITOR_FAULT = 3,     /* latched: zero command, stop output asserted */
    IG_MONITOR_STATE_COUNT = 4
} ig_monitor_state_id;

typedef enum {
    IG_MONITOR_STOP_NONE = 0,
    IG_MONITOR_STOP_CAT0 = 1, /* stop output at once (IEC 60204-1 9.2.2 category 0) */
    IG_MONITOR_STOP_CAT1 = 2  /* controlled stop, then the stop output (category 1) */
} ig_monitor_stop_category;

typedef enum {
    IG_MONITOR_FAULT_NONE = 0,
    /* runtime faults 1..15 (category: docs/monitor.md "Faults"; 1 is category
     * 0 unless the speed is already falling along the stop envelope, 2..6
     * category 0, 7..9 category 1) */
    IG_MONITOR_FAULT_OVERSPEED = 1,          /* measured point speed above its limit too long */
    IG_MONITOR_FAULT_MEAS_NONFINITE = 2,     /* persistent: NaN/Inf in measured q/dq */
    IG_MONITOR_FAULT_MEAS_POS_RANGE = 3,     /* persistent: q outside limits + margin */
    IG_MONITOR_FAULT_MEAS_VEL_RANGE = 4,     /* persistent: |dq| above vel_max + margin */
    IG_MONITOR_FAULT_MEAS_INCONSISTENT = 5,  /* persistent: dq does not match the change of q */
    IG_MONITOR_FAULT_MEAS_STALE = 6,         /* persistent: some joints' data too old */
    IG_MONITOR_FAULT_CMD_INVALID = 7,        /* persistent: command NaN/Inf or beyond vel_max + margin */
    IG_MONITOR_FAULT_CMD_STALE = 8,          /* persistent: command too old */
    IG_MONITOR_FAULT_CMD_SECOND_SENDER = 9,  /* a second sender on a command input id (inputs.cmd_second_sender) */
    /* runtime faults 16..31: category 0 (stop output at once) */
    IG_MONITOR_FAULT_DATA_LOSS = 16,         /* every joint's measured data too old */
    IG_MONITOR_FAULT_INTERNAL = 17,          /* ig_assert_failed() */
    IG_MONITOR_FAULT_MODEL = 18,             /* rigid-body model failed (e.g. IG_E_NOT_PD) */
    IG_MONITOR_FAULT_NOT_INITIALISED = 19,   /* step called on a state init never accepted */
    /* reported by the app's drive supervision (inputs.external_fault) */
    IG_MONITOR_FAULT_DRIVE_HEARTBEAT = 20,   /* a drive's CiA 301 heartbeat (or statusword PDO) missed the consumer time */
    IG_MONITOR_FAULT_DRIVE_NMT = 21,         /* a drive left NMT Operational */
    IG_MONITOR_FAULT_DRIVE_FAULT = 22,       /* a drive's statusword reports a fault (CiA 402 bit 3) */
    IG_MONITOR_FAULT_STOP_ENVELOPE = 23,     /* a category-1 stop left its deceleration envelope (SS1-r) */
    IG_MONITOR_FAULT_CYCLE_BREAK = 24,       /* the monitor's own cycle broke beyond its bound (inputs.cycle_break) */
    IG_MONITOR_FAULT_MEAS_SECOND_SENDER = 25, /* a second sender on a measured-data id (inputs.meas_second_sender) */
    IG_MONITOR_FAULT_FOREIGN_TX = 26,        /* a frame on one of the monitor's own output ids it did not send */
    IG_MONITOR_FAULT_RESTART = 27,           /* restart of the process/MCU not preceded by a clean stop */
    /* persistent measured-data faults (codes 2..6) are category 0 as well:
     * with rejected measured data standstill cannot be confirmed */
    /* configuration faults (ig_monitor_init), each names the field */
    IG_MONITOR_FAULT_CFG_NULL = 32,              /* cfg or state pointer NULL */
    IG_MONITOR_FAULT_CFG_ROBOT = 33,             /* robot: NULL or refused by ig_rbd_model_init_f */
    IG_MONITOR_FAULT_CFG_POINT_MASK = 34,        /* point_mask: empty or names absent points */
    IG_MONITOR_FAULT_CFG_CYCLE = 35,             /* cycle_s */
    IG_MONITOR_FAULT_CFG_LATENCY = 36,           /* latency_s */
    IG_MONITOR_FAULT_CFG_ACCEL = 37,             /* cart_accel_max_m_s2 */
    IG_MONITOR_FAULT_CFG_BASIS = 38,             /* basis */
    IG_MONITOR_FAULT_CFG_MAP = 39,               /* map: NULL with a map basis, or refused by ig_safety_map_validate */
    IG_MONITOR_FAULT_CFG_REGIONS = 40,           /* region_guarded: none guarded */
    IG_MONITOR_FAULT_CFG_CONTACTS = 41,          /* contact_guarded: none guarded */
    IG_MONITOR_FAULT_CFG_FORCE_LIMIT = 42,       /* force_limit_N[] of a guarded region */
    IG_MONITOR_FAULT_CFG_DEFLECTION_LIMIT = 43,  /* chest_deflection_limit_mm */
    IG_MONITOR_FAULT_CFG_UNCERTAINTY = 44,       /* model_uncertainty_factor (must be >= 1) */
    IG_MONITOR_FAULT_CFG_ZONE = 45,              /* zone[][]: z_min > z_max or non-finite */
    IG_MONITOR_FAULT_CFG_ZONE_MARGIN = 46,       /* zone_margin_m */
    IG_MONITOR_FAULT_CFG_POS_MARGIN = 47,        /* pos_margin_rad */
    IG_MONITOR_FAULT_CFG_VEL_MARGIN = 48,        /* vel_margin_rel */
    IG_MONITOR_FAULT_CFG_CONSISTENCY = 49,       /* consistency_tol_rad */
    IG_MONITOR_FAULT_CFG_STALE = 50,             /* stale_cycles */
    IG_MONITOR_FAULT_CFG_INPUT_FAULT = 51,       /* input_fault_cycles */
    IG_MONITOR_FAULT_CFG_OVERSPEED = 52,         /* overspeed_cycles or overspeed_tol_m_s */
    IG_MONITOR_FAULT_CFG_STOP_RAMP = 53,         /* stop_ramp_cycles */
    IG_MONITOR_FAULT_CFG_STOP_TIMEOUT = 54,      /* stop_timeout_cycles (must be >= stop_ramp_cycles) */
    IG_MONITOR_FAULT_CFG_STANDSTILL = 55,        /* standstill_rad_s */
    IG_MONITOR_FAULT_CFG_STARTUP = 56,           /* startup_cycles */
    IG_MONITOR_FAULT_CFG_PAYLOAD = 57,           /* payload_mass_max_kg / payload_com_max_m / payload_inertia_max_kgm2 */
    IG_MONITOR_FAULT_CFG_DIRECTION = 58,         /* direction_eps_m_s */
    IG_MONITOR_FAULT_CFG_SURFACE = 59            /* surface: refused by ig_rbd_surface_init_f */
} ig_monitor_fault;

/* Which model gives the allowed speed. */
typedef enum {
    IG_MONITOR_BASIS_MAP = 0,  /* generated tables of the paper's model (needs map) */
    IG_MONITOR_BASIS_ISO = 1,  /* ISO/TS 15066 Annex A closed form */
    IG_MONITOR_BASIS_MIN = 2   /* the lower allowed speed of both (needs map) */
} ig_monitor_basis;

typedef enum {
    IG_MONITOR_PAYLOAD_NONE = 0,           /* no request yet (description's tool only) */
    IG_MONITOR_PAYLOAD_APPLIED = 1,        /* last request applied */
    IG_MONITOR_PAYLOAD_REFUSED_MOVING = 2, /* last request refused: not at standstill / not running */
    IG_MONITOR_PAYLOAD_REFUSED_RANGE = 3   /* last request refused: outside the plausible bounds */
} ig_monitor_payload_status;

/* Why the monitor waits in START_UP (outputs.startup_reason; STATUS bits
 * 57..59). The first that applies, in this order. */
typedef enum {
    IG_MONITOR_WAIT_NONE = 0,          /* not in START_UP */
    IG_MONITOR_WAIT_JOINT_STATE = 1,   /* some joint's measured data missing or older than stale_cycles */
    IG_MONITOR_WAIT_MEAS_INVALID = 2,  /* measured data rejected (NaN, range, velocity, consistency) */
    IG_MONITOR_WAIT_COMMAND = 3,       /* the velocity request missing or older than stale_cycles */
    IG_MONITOR_WAIT_CMD_INVALID = 4,   /* the velocity request rejected (NaN, beyond vel_max + margin) */
    IG_MONITOR_WAIT_VALID_CYCLES = 5   /* all valid: counting startup_cycles */
} ig_monitor_startup_reason;

/* Deceleration envelope of a category-1 stop (SS1-r, IEC 61800-5-2 4.2.2.3):
 * in stop cycle k every monitored joint speed |dq_j|, point speed |v_p| and
 * capsule speed bound (the surface's, ig_monitor_capsule_out.speed_meas_m_s)
 * must stay at or below
 *   v0 * clamp(1 - (k - L) / stop_ramp_cycles, 0, 1) * (1 + TOL_REL) + tol_abs
 * with v0 the larger of the measured and the commanded speed when the stop
 * began, L = ceil(latency_s / cycle_s) + 1 cycles (the command's transport
 * and the drive's reaction), tol_abs = standstill_rad_s (joints) or
 * overspeed_tol_m_s (points, capsules). TOL_REL covers the drive's tracking error on a
 * linear ramp (a few per cent of the speed); beyond it the drives are not
 * following the stop: stop output at once (IG_MONITOR_FAULT_STOP_ENVELOPE). */
#define IG_MONITOR_STOP_ENVELOPE_TOL_REL 0.05f

/* ---- configuration ------------------------------------------------------ */

/* Height zone of one body region for one monitored point, base frame. */
typedef struct {
    bool enabled;  /* false: the region applies to the point at every height */
    float z_min_m; /* region present between z_min_m and z_max_m (base frame) */
    float z_max_m;
} ig_monitor_zone;

typedef struct {
    const ig_robot_desc *robot;       /* robot description (points from it) */
    uint8_t point_mask;               /* bit p: monitor robot point p */
    float cycle_s;                    /* T_cycle */
    float latency_s;                  /* bus + drive latency before a command takes effect */
    float cart_accel_max_m_s2;        /* max Cartesian acceleration of any monitored point */
    ig_monitor_basis basis;
    const ig_safety_map *map;         /* generated tables; may be NULL only with BASIS_ISO */
    bool region_guarded[IG_REGION_COUNT];
    bool contact_guarded[IG_CONTACT_COUNT];
    float force_limit_N[IG_REGION_COUNT];   /* tolerances (paper model basis) */
    float chest_deflection_limit_mm;        /* chest compression tolerance */
    float model_uncertainty_factor;         /* >= 1: predicted forces are multiplied by it */
    ig_monitor_zone zone[IG_MAX_POINTS][IG_REGION_COUNT];
    float zone_margin_m;              /* added around the point's sphere in the zone test */
    float pos_margin_rad;             /* joint range accepted: [pos_min - m, pos_max + m] */
    float vel_margin_rel;             /* |dq| accepted up to vel_max * (1 + m) */
    float consistency_tol_rad;        /* |dq - dq_trapezoid| tolerance per sample interval */
    float direction_eps_m_s;          /* below this a point speed has no direction */
    float overspeed_tol_m_s;          /* measured speed may exceed the clamp's target by this;
                                       * 0..IG_MONITOR_OVERSPEED_TOL_MAX_M_S, default 0.01 */
    float standstill_rad_s;           /* |dq| at or below this on every joint = standstill */
    uint16_t stale_cycles;            /* age > stale_cycles: value rejected as stale */
    uint16_t input_fault_cycles;      /* consecutive faulty cycles > this: safe stop */
    uint16_t overspeed_cycles;        /* consecutive overspeed cycles > this: safe stop */
    uint16_t stop_ramp_cycles;        /* category-1 ramp from the last command to zero */
    uint16_t stop_timeout_cycles;     /* stop output after this even without standstill */
    uint16_t startup_cycles;          /* consecutive valid cycles before RUN */
    float payload_mass_max_kg;        /* plausible payload bounds */
    float payload_com_max_m;          /* |com| bound, flange frame */
    float payload_inertia_max_kgm2;   /* bound on each inertia component */
    /* The arm's surface (capsules) and drive acceleration limits
     * (models/rbd/ig_surface.h): every capsule is bounded every cycle
     * besides the named points. NULL: the default along the skeleton. */
    const ig_surface_desc *surface;
    uint16_t capsule_mask;            /* bit c: monitor capsule c of the surface (default: all) */
} ig_monitor_config;

/* ---- inputs (as the CAN layer delivers them) ---------------------------- */
/* Ages: a new sample is delivered with age 0 in the cycle it arrives (the
 * consistency check runs on it then); in later cycles the same sample comes
 * with its age > 0, and the monitor uses its own copy of the sample it
 * accepted at age 0. Ages saturate at IG_MONITOR_AGE_NEVER. A payload
 * request with mass_kg == 0 removes the payload. */

typedef struct {
    float mass_kg;
    float com_m[3];         /* flange frame */
    float inertia_kgm2[6];  /* Ixx Iyy Izz Ixy Ixz Iyz about the COM, flange frame */
} ig_monitor_payload;

typedef struct {
    float q_rad[IG_MAX_JOINTS];          /* measured position (m for prismatic joints) */
    float dq_rad_s[IG_MAX_JOINTS];       /* measured velocity */
    uint16_t meas_age_cycles[IG_MAX_JOINTS]; /* 0 = arrived this cycle; IG_MONITOR_AGE_NEVER = never */
    float dq_cmd_rad_s[IG_MAX_JOINTS];   /* motion controller's commanded velocity */
    uint16_t cmd_age_cycles[IG_MAX_JOINTS];
    bool payload_request;                /* a payload request arrived this cycle */
    ig_monitor_payload payload;
    bool fault_reset_request;            /* reset request arrived this cycle */
    /* A category-0 fault found outside the monitor (the app's drive
     * supervision, IG_MONITOR_FAULT_DRIVE_*), NONE if there is none. Acted
     * on in RUN and SAFE_STOP: FAULT at once with this code. */
    ig_monitor_fault external_fault;
    /* integrity events of this cycle, from the app (each latches its fault):
     * the monitor's cycle broke beyond its bound (deadline missed beyond the
     * tolerance, stall, watchdog); a second sender seen on a command input
     * id (category 1), on a measured-data id (category 0); a frame on an own
     * output id this node did not send (category 0) */
    bool cycle_break;
    bool cmd_second_sender;
    bool meas_second_sender;
    bool foreign_tx;
} ig_monitor_inputs;

/* ---- outputs ------------------------------------------------------------- */

typedef struct {
    ig_monitor_state_id from;
    ig_monitor_state_id to;
    uint32_t cycle;          /* step counter value at the transition */
    ig_monitor_fault fault;  /* fault code at the transition */
} ig_monitor_transition;

/* Per monitored point (zeros for points not monitored). */
typedef struct {
    bool monitored;
    float pos_m[3];               /* base frame */
    float speed_meas_m_s;         /* |v| from the measured state */
    float speed_cmd_m_s;          /* |v| the unclamped command would produce */
    float speed_clamped_m_s;      /* |v| of the clamped command */
    float allowance_m_s;          /* a_max * (T_cycle + latency) */
    float impact_speed_m_s;       /* worst case: max(clamped, measured) + allowance */
    float reflected_mass_kg;      /* mass used (heaviest over the command/measured directions) */
    float v_allowed_m_s;          /* allowed impact speed for that mass, all guarded regions */
    float alpha;                  /* this point's own scale factor */
    int8_t limiting_region;       /* region giving v_allowed (-1 none) */
    uint8_t region_active_mask;   /* bit r: region r guarded for this point (zones) */
    /* Per region, for the binding contact case (the guarded case with the
     * lower allowed speed at the mass used), at impact_speed and that mass.
     * predicted_force_N is the binding basis' force: MAP = paper model
     * (ig_safety_map_force_upper) x model_uncertainty_factor, compared with
     * the configured tolerance; ISO = F = v sqrt(mu k) compared with the
     * ISO limit; MIN = whichever of both is nearer its limit.
     * force_limit_N is the limit it compares with. */
    float predicted_force_N[IG_REGION_COUNT];
    float force_limit_N[IG_REGION_COUNT];
    float allowed_speed_m_s[IG_REGION_COUNT]; /* per region, worst contact case */
} ig_monitor_point_out;

/* Per capsule of the surface (zeros beyond n_capsules). Speeds are bounds
 * over the whole capsule surface; the mass is the one the clamp used (the
 * energy bound: what the arm can bring, docs/monitor.md). */
typedef struct {
    float speed_meas_m_s;         /* bound of |v| over the surface, measured state */
    float speed_cmd_m_s;          /* the same for the unclamped command */
    float impact_speed_m_s;       /* max(alpha * cmd, meas) + allowance */
    float mass_kg;                /* mass used */
    float v_allowed_m_s;          /* allowed impact speed for that mass, all guarded regions */
    float alpha;                  /* this capsule's own scale factor */
    float fast_s;                 /* position along the capsule (0 = end a, 1 = end b) of its faster commanded end */
    int8_t limiting_region;       /* region giving v_allowed (-1 none) */
} ig_monitor_capsule_out;

typedef struct {
    uint32_t meas_nonfinite;
    uint32_t meas_pos_range;
    uint32_t meas_vel_range;
    uint32_t meas_inconsistent;
    uint32_t meas_stale;
    uint32_t cmd_nonfinite;
    uint32_t cmd_vel_range;
    uint32_t cmd_stale;
    uint32_t payload_refused;
    uint32_t reset_refused;
    uint32_t overspeed_cycles;
    uint32_t envelope_violations;  /* cycles a category-1 stop left its envelope */
    uint32_t integrity_events;     /* cycle breaks, second senders, foreign frames reported */
} ig_monitor_counters;

typedef struct {
    float dq_out_rad_s[IG_MAX_JOINTS];  /* the clamped command sent to the drives */
    float alpha;                        /* applied scale (0 outside RUN/SAFE_STOP) */
    int8_t limiting_point;              /* -1 when alpha == 1 / none */
    int8_t limiting_region;             /* -1 when none */
    ig_monitor_point_out point[IG_MAX_POINTS];
    float predicted_force_N[IG_REGION_COUNT]; /* worst over points */
    /* the surface: the limiting element is a named point (limiting_point)
     * or a capsule (limiting_capsule), the one with the lowest own alpha
     * (a point wins a tie); -1 when alpha == 1 / none */
    uint8_t n_capsules;
    int8_t limiting_capsule;
    float limiting_capsule_s;           /* position along it (0 = a, 1 = b) */
    ig_monitor_capsule_out capsule[IG_MAX_CAPSULES];
    ig_monitor_state_id state;
    ig_monitor_fault fault;
    bool stop_output;                   /* true: assert the stop output (drives de-energised) */
    ig_monitor_stop_category stop_category;
    bool stop_by_timeout;               /* the stop output came from the timeout, not standstill */
    bool standstill;
    bool inputs_valid;                  /* every input of this cycle accepted */
    ig_monitor_startup_reason startup_reason; /* why START_UP waits (NONE in other states) */
    ig_monitor_payload_status payload_status;
    float payload_mass_kg;              /* payload currently applied */
    uint32_t cycle;
    uint8_t n_transitions_this_step;
    uint32_t transition_count;          /* total since init */
    ig_monitor_transition log[IG_MONITOR_LOG_LEN]; /* log[(transition_count-1) % LEN] is the latest */
    ig_monitor_counters counters;
} ig_monitor_outputs;

/* ---- state (opaque in spirit: read only through the outputs) ------------- */

typedef struct {
    ig_monitor_config cfg;     /* copy of the checked configuration */
    /* paper-model allowed speed per region (min over the guarded contact
     * cases, limits divided by the uncertainty factor) at each grid mass:
     * the map's own grid, then IG_MONITOR_HEAVY_GRID masses above it.
     * Computed once by ig_monitor_init; a query mass uses the next grid
     * mass at or above it (the map's upper-corner rule; the allowed speed
     * is non-increasing in mass, so this errs low). */
    float grid_mass_kg[IG_MONITOR_MASS_GRID];
    float grid_v_allowed_m_s[IG_REGION_COUNT][IG_CONTACT_COUNT][IG_MONITOR_MASS_GRID];
    /* the same reduced over the guarded contact cases (MAP basis): the
     * lowest allowed speed and the contact case giving it, per grid mass,
     * plus one last entry for a mass beyond the grid (0 m/s, stop) */
    float grid_v_min_m_s[IG_REGION_COUNT][IG_MONITOR_MASS_GRID + 1u];
    uint8_t grid_binding_contact[IG_REGION_COUNT][IG_MONITOR_MASS_GRID + 1u];
    /* energy capacity of the heavier masses (docs/monitor.md, "What the arm
     * can bring"): grid_e_suffix[r][i] = the least over the grid masses
     * g_j, j >= i, of g_{j-1} v_min(g_j)^2 (the energy at which a mass just
     * above g_{j-1} reaches g_j's allowed speed), and at
     * IG_MONITOR_MASS_GRID the energy above the grid, m_max v_min(m_max)^2;
     * paper-model part (the ISO formula needs none); huge without a map */
    float grid_e_suffix[IG_REGION_COUNT][IG_MONITOR_MASS_GRID + 1u];
    /* the same reduced over every guarded region, for the capsules (no
     * zones), MAP basis: per lookup index i, the lowest allowed speed, its
     * region, and the square root of the least capacity above i */
    float grid_cap_v_m_s[IG_MONITOR_MASS_GRID + 1u];
    int8_t grid_cap_region[IG_MONITOR_MASS_GRID + 1u];
    float grid_cap_eroot[IG_MONITOR_MASS_GRID + 1u];
    uint8_t guarded_mask;      /* bit r: region r guarded */
    bool initialised;
    ig_rbd_model_f model;
    ig_rbd_state_f rbd;
    ig_rbd_surface_f surface;
    ig_monitor_state_id state;
    ig_monitor_fault fault;
    ig_monitor_stop_category stop_category;
    bool stop_output;
    bool stop_by_timeout;
    uint32_t cycle;
    float q_last[IG_MAX_JOINTS];       /* last accepted measured values */
    float dq_last[IG_MAX_JOINTS];
    bool have_last[IG_MAX_JOINTS];
    float dq_out_last[IG_MAX_JOINTS];  /* previous output command */
    float point_radius_m[IG_MAX_POINTS];
    float pos_lo[IG_MAX_JOINTS];       /* accepted range incl. margin */
    float pos_hi[IG_MAX_JOINTS];
    float vel_hi[IG_MAX_JOINTS];       /* accepted |dq| incl. margin */
    float model_lo[IG_MAX_JOINTS];     /* description limits (q is clipped into them for the model) */
    float model_hi[IG_MAX_JOINTS];
    bool inconsistent_hold[IG_MAX_JOINTS]; /* the held sample failed the consistency check */
    uint32_t last_arrival[IG_MAX_JOINTS];  /* cycle the last accepted sample arrived */
    float stop_dir[IG_MAX_JOINTS];     /* command frozen at the start of a safe stop */
    uint32_t stop_cycles;              /* cycles since the safe stop began */
    uint32_t input_fault_run;          /* consecutive cycles with a rejected input */
    ig_monitor_fault input_fault_kind; /* first kind in the current run */
    uint32_t overspeed_run;
    float overspeed_v_start;           /* fastest monitored point speed when the overspeed run began */
    float env_v0_joint[IG_MAX_JOINTS]; /* envelope start speeds of the current category-1 stop */
    float env_v0_point[IG_MAX_POINTS];
    float env_v0_capsule[IG_MAX_CAPSULES];
    uint32_t meas_fault_run;           /* consecutive cycles with rejected measured data */
    ig_monitor_fault meas_fault_kind;  /* first measured-data kind in the current run */
    uint32_t valid_run;                /* consecutive fully valid cycles (start-up) */
    ig_monitor_payload_status payload_status;
    float payload_mass_kg;
    ig_monitor_counters counters;
    uint32_t transition_count;
    ig_monitor_transition log[IG_MONITOR_LOG_LEN];
} ig_monitor_state;

/* ---- functions ----------------------------------------------------------- */

/* Fills cfg with the documented defaults (docs/monitor.md) for robot:
 * every robot point, basis MAP with ig_safety_map_default(), nasal, larynx
 * and chest guarded (frontal not), both contact cases, tolerances from
 * models/core/ig_body.h, uncertainty IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT,
 * no zones. robot may be NULL (then init refuses with CFG_ROBOT). */
void ig_monitor_config_default(ig_monitor_config *cfg, const ig_robot_desc *robot);

/* Checks cfg once and prepares s. On IG_OK the state is START_UP. On error
 * (IG_E_ARG for NULL pointers, IG_E_CONFIG otherwise) s (if not NULL) is
 * left in FAULT with stop output asserted and s->fault naming the field;
 * every later step keeps it there. */
ig_status ig_monitor_init(ig_monitor_state *s, const ig_monitor_config *cfg);

/* Checks cfg alone; returns IG_MONITOR_FAULT_NONE or the field's code. */
ig_monitor_fault ig_monitor_config_check(const ig_monitor_config *cfg);

/* One cycle. in and out must not be NULL (a NULL in is treated as the loss
 * of all data: category 0). Fixed cost. Always writes every field of *out
 * (fields of points beyond the robot's count as zeros). */
void ig_monitor_step(ig_monitor_state *s, const ig_monitor_inputs *in, ig_monitor_outputs *out);

/* Inputs with every value missing (ages IG_MONITOR_AGE_NEVER, zeros). */
void ig_monitor_inputs_clear(ig_monitor_inputs *in);

/* A restart (process or MCU) that was not preceded by a clean stop: the
 * target calls this after ig_monitor_init when it knows (a reset-cause
 * register, a run marker left by a process that did not exit cleanly). The
 * state goes to FAULT (IG_MONITOR_FAULT_RESTART, category 0), which only a
 * reset at standstill clears. No effect on a state init refused. */
void ig_monitor_note_restart(ig_monitor_state *s);

/* Names for logs and the command line (never NULL). */
const char *ig_monitor_state_name(ig_monitor_state_id st);
const char *ig_monitor_fault_name(ig_monitor_fault f);
const char *ig_monitor_startup_reason_name(ig_monitor_startup_reason r);

/* Target check: runs IG_MONITOR_VECTOR_COUNT steps of the default
 * configuration for robot over a fixed list of built-in input vectors and
 * writes alpha of each step to alpha_out (may be NULL); returns a checksum
 * (FNV-1a over the bits of every dq_out, alpha, state and fault), so a run
 * on the Cortex-M4F (qemu) can be compared with the host's. Returns 0 if
 * the configuration is refused. Needs about sizeof(ig_monitor_state) +
 * sizeof(ig_monitor_outputs) of stack: run it from a thread with room, or
 * give it static storage (it uses static storage; not reentrant). */
/* Speed bounds over every capsule surface (m/s, zeros beyond the surface's
 * capsules) for the joint velocity dq at the state's last evaluated
 * configuration: what supervision compares with the capsules' allowed
 * speeds (outputs.capsule[c].v_allowed_m_s - allowance). Needs an
 * initialised state that has run at least one step with a valid model;
 * otherwise writes zeros and returns 0, else the capsule count. */
uint8_t ig_monitor_surface_speeds(const ig_monitor_state *s, const float dq[IG_MAX_JOINTS],
                                  float speed_m_s[IG_MAX_CAPSULES]);

/* Name of capsule c of the state's surface ("" if none). */
const char *ig_monitor_capsule_name(const ig_monitor_state *s, uint8_t c);

uint32_t ig_monitor_run_vectors(const ig_robot_desc *robot, float alpha_out[IG_MONITOR_VECTOR_COUNT]);

#endif

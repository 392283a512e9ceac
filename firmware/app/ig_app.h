/* ig_app: the freestanding glue that runs one monitor cycle over the HAL.
 *
 * One call of ig_app_cycle() is one fixed-rate cycle (the caller waits for
 * the tick first, see the loop below):
 *   1. receive every pending frame (at most cfg.max_rx_frames_per_cycle, so
 *      a babbling node cannot stretch the cycle), error frames included;
 *   2. decode each with the protocol codecs of the configured profile
 *      (native + E2E, or CiA 402 PDOs); a frame with an unknown id is
 *      ignored, a known id with a wrong length, a bad CRC, a wrong
 *      sequence or an out-of-range field is counted and never applied;
 *   3. keep the latest accepted value of every input with its age in
 *      cycles (0 = arrived this cycle); build ig_monitor_inputs;
 *   4. ig_monitor_step(); a bus-off, a stopped interface or a forced stop
 *      request (ig_app_request_safe_stop) drives the monitor into its safe
 *      stop;
 *   5. encode and send the clamped command, the status frame, the
 *      heartbeat, a config ack when a configuration request was handled,
 *      and the diagnostics every cfg.diag_every_n_cycles cycles;
 *   6. drive the stop output from the monitor's request (once asserted it
 *      stays asserted until the monitor releases it);
 *   7. kick the watchdog, only if every step above completed (the monitor
 *      step ran, no assertion failed, and the command frames were queued,
 *      or the bus is off and the stop output covers it).
 * No I/O except through the HAL; no heap; fixed cost per cycle.
 *
 * The loop of a target:
 *     ig_app_init(&app, &cfg, &hal);      // refuses a bad config or bus load
 *     ig_hal_tick_start(&hal, cfg.cycle_us);
 *     for (;;) { ig_hal_tick t; ig_hal_tick_wait(&hal, &t);
 *                ig_app_note_tick(&app, &t); ig_app_cycle(&app); }
 * The in-process simulator calls ig_app_cycle() directly between
 * ig_sim_bus_advance_to() calls.
 *
 * Freestanding. */
#ifndef IG_APP_H
#define IG_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "firmware/app/ig_drive_supervision.h"
#include "firmware/monitor/ig_monitor.h"
#include "firmware/protocol/ig_busload.h"
#include "firmware/protocol/ig_cia402.h"
#include "firmware/protocol/ig_native.h"
#include "hal/ig_hal.h"
#include "models/core/ig_status.h"
#include "models/rbd/ig_robot.h"

typedef enum { IG_APP_PROFILE_NATIVE = 0, IG_APP_PROFILE_CIA402 = 1 } ig_app_profile;

/* Command integrity (issue 12). Every id the app receives and every id it
 * sends is watched:
 *  - a frame on one of the app's own output ids that this node did not send
 *    (backends never hand a node its own frames: SocketCAN without
 *    CAN_RAW_RECV_OWN_MSGS, the FDCAN without loopback, the sim bus) is a
 *    foreign frame: category 0 (the drives may be following it);
 *  - on an E2E-protected input id, a repeated alive counter with different
 *    bytes (an identical repeat is CAN's double reception, ignored), or more
 *    than IG_APP_SEQ_ERRORS_MAX wrong sequences within the last
 *    IG_APP_SEQ_WINDOW_FRAMES frames of that id, is a second sender. One
 *    sender on CAN neither reorders nor interleaves its own frames of one id;
 *    every frame of a second sender costs at least one wrong sequence (its
 *    own, or the genuine sender's next one), so a second sender at one frame
 *    per 30 ms is seen by its second frame even at 1 kHz (30 frames apart);
 *    a single burst of lost frames costs one;
 *  - a CiA 402 TPDO twice within one SYNC period with different bytes;
 *  - joint states or velocity requests accepted both as classic and as FD
 *    frames within stale_cycles of each other (one sender uses one kind).
 * Measured-data ids: category 0; command, configuration and reset ids:
 * category 1 (the measured data still supervise the stop). */
#define IG_APP_SEQ_WINDOW_FRAMES 32u /* the bits of ig_app_id_guard.err_bits */
#define IG_APP_SEQ_ERRORS_MAX 1u

/* What an id watched by the app is. */
typedef enum {
    IG_APP_ROLE_MEAS = 0,  /* joint states / TPDOs */
    IG_APP_ROLE_CMD = 1,   /* velocity requests */
    IG_APP_ROLE_EVENT = 2, /* configuration requests, fault resets */
    IG_APP_ROLE_OWN_TX = 3, /* an id only this node sends */
    IG_APP_ROLE_SYNC = 4   /* the CiA 301 SYNC (0 or 1 data byte) */
} ig_app_id_role;

/* When a value's classic and FD kinds were last accepted (two senders if
 * both within stale_cycles). */
typedef struct {
    uint32_t classic_cycle;
    uint32_t fd_cycle;
    bool have_classic;
    bool have_fd;
} ig_app_source;

typedef struct {
    uint32_t id;
    uint32_t mask;      /* the filter's mask (a range: DIAG_POINT, CiA 301 heartbeats) */
    ig_app_id_role role;
    uint32_t err_bits;  /* bit k: the k-th last frame of this id was a wrong sequence */
    uint32_t last_hash; /* FNV-1a of the last accepted frame's bytes */
    bool have_hash;
    uint32_t last_sync; /* CiA 402 TPDO: SYNC count of the last one (dt by SYNC) */
    bool have_sync;
} ig_app_id_guard;

/* Bus the configuration must fit on (checked by ig_app_init against the
 * 70 % load guideline with ig_busload). */
typedef struct {
    uint32_t nominal_bps; /* 500000 or 1000000 */
    uint32_t data_bps;    /* FD data phase; 0 = classic CAN only */
    bool fd;              /* use FD (packed) frames where the profile has them */
} ig_app_bus;

/* What ig_app_cycle counts; totals since init, wrap at 2^32. */
typedef struct {
    uint32_t cycles;
    uint32_t rx_frames;        /* data frames taken from the HAL */
    uint32_t rx_error_frames;  /* error frames taken from the HAL */
    uint32_t rx_unknown_id;    /* ignored */
    uint32_t rx_bad_length;    /* known id, wrong length: counted, not applied */
    uint32_t rx_bad_crc;       /* E2E CRC mismatch */
    uint32_t rx_bad_sequence;  /* E2E repeated / wrong sequence */
    uint32_t rx_out_of_range;  /* decoded but a field outside its range */
    uint32_t rx_budget_hits;   /* cycles that stopped at max_rx_frames_per_cycle */
    uint32_t rx_overflows;     /* from the HAL: frames lost before we saw them */
    uint32_t tx_frames;
    uint32_t tx_full;          /* sends refused with IG_E_FULL (frame dropped) */
    uint32_t tx_errors;        /* other send failures */
    uint32_t overruns;         /* from ig_app_note_tick */
    uint32_t bus_off_events;
    uint32_t watchdog_kicks;
    uint32_t stop_output_mismatch; /* read-back differed from the request */
    uint32_t rx_drive_not_ready;   /* CIA402: a TPDO of a drive the supervision does not find ready: not applied */
    uint32_t rx_foreign_tx;    /* frames on an own output id not sent by this node */
    uint32_t rx_second_sender; /* second-sender detections on input ids */
    uint32_t rx_sync;          /* SYNC frames (0 or 1 byte) */
    uint32_t rx_bad_sync;      /* frames on the SYNC id of another length (also in rx_bad_length) */
    uint32_t rx_first_used;    /* first frames of an event id used (FAULT_RESET, CONFIG_REQUEST) */
    uint32_t xcheck_done;      /* CiA 402 velocity-against-position checks performed */
    uint32_t cycle_breaks;     /* cycles that broke the bound (ig_app_note_tick, clock gap) */
    uint32_t max_late_us;      /* largest lateness seen (tick or clock gap beyond one period) */
} ig_app_counters;

/* Everything one app instance is configured with. Fill with
 * ig_app_config_default, then adjust (the Linux target's config file does).
 * Profiles:
 *  NATIVE  joint states, velocity requests, config requests and fault
 *          resets in native E2E-protected frames (firmware/protocol/ig_native.h);
 *          clamped velocities, status, diagnostics, heartbeat and config
 *          acks sent as native frames; FD (packed) frames when bus.fd.
 *  CIA402  joint states from the drives' TPDOs (0x6064/0x606C), checked
 *          velocity-against-position; clamped commands as target-velocity
 *          RPDOs (0x60FF); the motion controller's requests, config
 *          requests, fault resets, status and heartbeat stay native (the
 *          controller side is ours; standard drives are not). SYNC is the
 *          master's (the controller's), the monitor only consumes TPDOs. */
typedef struct {
    ig_app_profile profile;
    uint32_t cycle_us;                 /* fixed step, 250..100000 us */
    ig_app_bus bus;
    uint16_t max_rx_frames_per_cycle;  /* 1..256 */
    uint16_t diag_every_n_cycles;      /* 0 = never */
    uint16_t heartbeat_every_n_cycles; /* 0 = never */
    uint8_t e2e_max_delta_counter;     /* 1..14, see ig_e2e.h */
    uint32_t safe_stop_timeout_cycles; /* forced stop: stop output after this at the latest */
    uint32_t watchdog_timeout_ms;      /* > cycle; 0 = do not start the watchdog */
    /* A cycle that starts more than this after its deadline (tick), or, for
     * callers that do not report ticks, more than cycle_us + this after the
     * previous cycle (the HAL clock), breaks the monitor's own cycle: a
     * latched category-0 fault (IG_MONITOR_FAULT_CYCLE_BREAK). Default
     * stale_cycles * cycle_us: a monitor later than that acts on inputs it
     * would itself reject as stale. 0 = not checked. */
    uint32_t cycle_late_max_us;
    /* The SYNC id the app receives (CiA 402: the drives' sample instants;
     * --tick sync: the cycle start). A frame on it with 0 or 1 byte is a
     * SYNC, any other a malformed frame. Default: CIA402 cia402.sync_id on,
     * NATIVE off. */
    bool sync_rx;
    uint16_t sync_id;
    ig_monitor_config monitor;         /* monitor.robot gives the joint count */
    ig_cia402_config cia402;           /* CIA402 only; n_joints must match the robot */
    ig_cia402_xcheck_limits cia402_xcheck;
    /* CIA402 gateway (ig_gateway.h): the motion controller's command is
     * its own target-velocity RPDO (cia402.joint[j].rpdo_id, received on
     * the controller segment) instead of native VEL_REQUEST frames. */
    bool cia402_gateway;
} ig_app_config;

/* Why ig_app_init refused (for a one-line message naming the cause). */
typedef enum {
    IG_APP_INIT_OK = 0,
    IG_APP_INIT_ARG,            /* NULL pointer */
    IG_APP_INIT_PARAM,          /* an app field out of range (cycle, budget, E2E delta, ...) */
    IG_APP_INIT_CYCLE_MISMATCH, /* monitor.cycle_s differs from cycle_us */
    IG_APP_INIT_CIA402,         /* CiA 402 configuration refused */
    IG_APP_INIT_BUS_LOAD,       /* above the 70 % guideline (bus_load_ppm says how much) */
    IG_APP_INIT_MONITOR,        /* ig_monitor_init refused: monitor.fault names the field */
    IG_APP_INIT_FD_UNAVAILABLE, /* bus.fd set but the interface is classic-only */
    IG_APP_INIT_HAL             /* filters or watchdog could not be set up */
} ig_app_init_error;

typedef struct {
    const ig_app_config *cfg;
    const ig_hal *hal;
    ig_app_init_error init_error; /* why ig_app_init refused, or OK */
    uint32_t bus_load_ppm;        /* worst-case cyclic load computed by ig_app_init */
    uint8_t n_joints;
    uint8_t n_points;
    ig_monitor_state monitor;
    ig_monitor_inputs in;
    ig_monitor_outputs out;
    ig_native_rx native_rx;
    ig_native_tx native_tx;
    ig_cia402_xcheck_state xcheck[IG_MAX_JOINTS];
    ig_app_counters counters;
    ig_hal_bus_state bus_state;
    uint32_t hal_rx_overflows_seen;
    bool forced_stop;                  /* ig_app_request_safe_stop was called */
    uint32_t forced_stop_cycles;
    bool bus_off_latched;              /* bus-off seen: stop output until a reset */
    bool stop_mismatch_latched;        /* stop output read-back differed */
    bool stop_asserted;                /* what the app drives the output to */
    bool watchdog_running;
    bool config_request_seen;          /* a config request was decoded this cycle */
    bool config_request_fd;
    ig_native_config_request config_request;
    ig_native_payload applied_payload; /* payload in force (echoed by the ack) */
    ig_native_config_result last_config_result;
    uint8_t cmd_cycle_tag;
    uint32_t cycle;
    uint32_t uptime_ms;     /* heartbeat uptime, saturating */
    uint32_t uptime_rem_us; /* below 1 ms */
    ig_drive_sup drive_sup; /* CIA402: heartbeats, NMT states, statuswords */
    ig_app_id_guard guard[IG_HAL_MAX_FILTERS]; /* every id received or sent (the filter list) */
    uint8_t n_guards;
    uint8_t unwatched_tx;       /* own output ids without a filter slot left (not watched) */
    ig_app_source source[2];    /* [0] joint states, [1] velocity requests */
    uint32_t sync_count;        /* SYNCs received since init */
    bool tick_noted;            /* the caller reports ticks (ig_app_note_tick) */
    bool cycle_break_pending;   /* reported to the monitor by the next cycle */
    bool have_last_cycle_us;
    uint64_t last_cycle_us;     /* HAL clock at the last cycle (clock-gap check) */
} ig_app;


/* Fill cfg for robot with the given profile and cycle rate: the monitor's
 * default configuration (ig_monitor_config_default), the protocol's default
 * ids (native ids, or the CiA 402 predefined connection set with node ids
 * 1..n_joints), the monitor's start-up, stop-ramp and stop-timeout cycle
 * counts rescaled from its 1 kHz reference to the same durations at rate_hz
 * (rounded up), a 1 Mbit/s classic bus (FD off), diagnostics every 10
 * cycles, heartbeat at 10 Hz, at most 64 frames per cycle, E2E max delta 3,
 * watchdog 100 ms, and a safe-stop backstop of the monitor's stale + input
 * fault + stop timeout cycles plus 0.1 s.
 * IG_E_ARG for a NULL robot or a rate outside 10..4000 Hz. */
ig_status ig_app_config_default(ig_app_config *cfg, const ig_robot_desc *robot, ig_app_profile profile,
                                uint32_t rate_hz);

/* Check cfg (profile, ids unique and in range, rates, counts), check the bus
 * load of the resulting frame set against the 70 % guideline
 * (IG_E_CONFIG if it cannot fit), init the monitor (its fault code is
 * returned through ig_app_monitor_init_error), install the CAN filters to
 * exactly the ids the app receives, start the watchdog (IG_E_UNSUPPORTED
 * from the backend is accepted and recorded). The stop output is asserted
 * until the first cycle has run with valid inputs. app keeps pointers to cfg
 * and hal: both must outlive it. On error app is unusable. */
ig_status ig_app_init(ig_app *app, const ig_app_config *cfg, const ig_hal *hal);

/* Worst-case cyclic bus load of cfg (the figure ig_app_init judges; one
 * source for the binary, ig-proto-busload and the docs' tables):
 * NATIVE: ig_busload_native; CIA402 on one bus: ig_busload_cia402 with the
 * controller's native requests; CIA402 gateway: ig_busload_cia402_gateway
 * (both segments). Monitored points = the point mask's points.
 * segments = 1 (ctl = the bus) or 2 (ctl, drv); worst_ppm the higher.
 * IG_E_ARG (NULL, counts), IG_E_CONFIG (bus rates). */
typedef struct {
    ig_busload_result ctl;
    ig_busload_result drv;
    uint8_t segments;
    uint32_t worst_ppm;
} ig_app_bus_load_result;
ig_status ig_app_bus_load(const ig_app_config *cfg, ig_app_bus_load_result *r);

/* Record what tick_wait reported: overruns are counted; a cycle later than
 * cfg.cycle_late_max_us after its deadline is passed to the monitor as a
 * cycle break (latched category 0). Callers that never call it (lockstep)
 * get the same check from the HAL clock between cycles. */
void ig_app_note_tick(ig_app *app, const ig_hal_tick *tick);

/* The target knows this start is a restart not preceded by a clean stop
 * (a watchdog or software reset of the MCU, a run marker left behind by a
 * process that did not exit cleanly): the monitor latches
 * IG_MONITOR_FAULT_RESTART until a reset at standstill. */
void ig_app_note_restart(ig_app *app);

/* Run one cycle (see the top of this file). Never fails: every problem
 * ends in a counter and, if safety-relevant, in the monitor's safe stop.
 * Does nothing on an app whose ig_app_init did not return IG_OK. */
void ig_app_cycle(ig_app *app);

/* Force a safe stop from the next cycle on (SIGINT, SIGTERM, a host
 * request). Irreversible for this app instance. How: the motion
 * controller's requests are no longer applied and the command input is
 * presented to the monitor as stale (zero, age saturated), so the monitor
 * ramps its output to zero and enters its own safe stop (CMD_STALE,
 * category 1) by its configured rules; the app asserts the stop output at
 * standstill or after safe_stop_timeout_cycles at the latest.
 * The same withdrawal of the command happens on bus-off (plus the stop
 * output at once, category 0: the drives can no longer be commanded) and
 * when the stop output's read-back differs from the request; both latch
 * until a fault reset on an active bus. */
void ig_app_request_safe_stop(ig_app *app);

/* True once a forced safe stop has ended: the stop output is asserted and
 * the monitor reports standstill, or is in START_UP or FAULT (output
 * asserted, zero command), or safe_stop_timeout_cycles passed since the
 * request. The target may exit then. */
bool ig_app_safe_stop_complete(const ig_app *app);

/* True once every measured joint velocity is below the monitor's
 * standstill threshold with fresh data (used to end a forced safe stop). */
bool ig_app_at_standstill(const ig_app *app);

/* Read access for targets, tests and the simulator. */
const ig_monitor_outputs *ig_app_outputs(const ig_app *app);
const ig_monitor_inputs *ig_app_inputs(const ig_app *app);
const ig_app_counters *ig_app_get_counters(const ig_app *app);
/* Whether the app currently asserts the stop output. */
bool ig_app_stop_asserted(const ig_app *app);

#endif

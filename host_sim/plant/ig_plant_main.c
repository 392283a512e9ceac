/* build/ig-plant: the robot cell around a real monitor over SocketCAN.
 *
 *   ig-plant --can IFACE --robot R --scenario FILE [--human FILE|default]
 *            [--seed N] [--profile native|cia402] [--fd] [--monitor-pid PID]
 *            [--pace rt|sync] [--answer-timeout-ms N] [--sync-id HEX]
 *            [--end-after-stop-ms N] [--trace FILE] [--view] [--quiet]
 *            [--ext-window T,D] [--ext-replace-state] [--ext-signal FILE]
 *            [--expect-stop-ms X]
 *   ig-plant --forge spoof|crc|counter_jump --robot R --count N
 *
 * Runs the drives, the motion controller, the human and the scenario's
 * faults, exchanging frames with the monitor (build/impactguard, the same
 * --profile) on IFACE: native-profile frames, or with --profile cia402 the
 * SYNC, each drive's TPDO2 (0x6064/0x606C) and the monitor's target-velocity
 * RPDOs (0x60FF), requests and status staying native (ig_plant_wire.h). Two pacings (docs/simulator.md):
 *   rt    cycles on absolute deadlines of the scenario's rate
 *         (clock_nanosleep); the monitor runs on its own timer;
 *   sync  bus-synchronous: the plant is the time master. Each cycle
 *         advances simulated time by one period: it sends the requests,
 *         the joint states and then a SYNC frame (--sync-id, default 0x080,
 *         the CiA 301 SYNC id) with one sendmmsg, and waits (at most
 *         --answer-timeout-ms of real time, default 1000) for the monitor's
 *         clamped command of that cycle before the next one. The monitor
 *         (impactguard --tick sync) runs one cycle per SYNC. After a wait
 *         that timed out, later waits are 2 ms until the monitor answers
 *         again (a stalled monitor must not stall simulated time).
 * The stall_monitor fault needs --monitor-pid (SIGSTOP for the fault's
 * window, SIGCONT after). bus_off sends SocketCAN bus-off error frames
 * (CAN_ERR_BUSOFF) on the interface during the window.
 * --end-after-stop-ms N ends the run N ms (simulated) after the safe stop
 * and the stop output were both seen and the last fault window is over
 * (shorter HIL runs).
 * --trace FILE writes one CSV line per cycle (t, requested and actual
 * flange speed, allowed speed and reflected mass of point 0 from the
 * monitor's diagnostics, predicted nasal/larynx/chest force, alpha,
 * state); --view prints the demo's live line every 20 cycles.
 * Faults from outside (tests/hil/hil_vcan.sh, cansend): --ext-window T,D
 * marks simulated [T, T+D) as an outside fault window. In sync pacing each
 * cycle of the window waits (at most 10 s) until a frame from another
 * sender arrives on one of the plant's own ids (the plant never receives
 * its own frames), so every cycle of the window carries an injected frame
 * whatever the injector's speed. --ext-replace-state leaves out the plant's
 * joint-state frame in the window: the injected one replaces it, as a frame
 * corrupted on the wire does. The window's start counts as the first fault;
 * --expect-stop-ms X expects the safe stop within X ms of it. --ext-signal
 * FILE is created when the window begins and removed when it ends (the
 * injector sends while it exists).
 * --forge prints N frames in cansend syntax for the injector: spoof
 * (VEL_REQUEST_FD, 3 rad/s on every joint, its own valid alive counters),
 * crc (JOINT_STATES_FD at the middle of each joint's range, valid counters,
 * CRC byte flipped), counter_jump (JOINT_STATES_FD, valid CRC, the alive
 * counter advancing 5 per frame: beyond the monitor's max delta of 3).
 * At the end prints one line
 *   ig-plant: result cycles=N ran=0|1 first_fault_s=T stop_state_ms=X
 *     stop_output_ms=X clamped=N unanswered_max=N contact=REGION|none ...
 *     overruns=N timeouts=N wall_s=W syscalls=N expect=pass|fail|none
 * (stop_state_ms: the monitor left RUN, or every drive's command watchdog
 * expired; times -1 when not reached; overruns: rt cycles that missed their
 * deadline; timeouts: sync waits that expired) and exits 0 when the
 * scenario's expectations hold, 1 when not, 2 for bad arguments or an
 * interface that cannot be opened. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <limits.h>
#include <sys/types.h>
#include <time.h>

#include "hal/ig_hal.h"
#include "host_sim/common/ig_cli_args.h"
#include "host_sim/plant/ig_plant_contact.h"
#include "host_sim/plant/ig_plant.h"
#include "host_sim/plant/ig_plant_canio.h"
#include "host_sim/plant/ig_plant_drives.h"
#include "host_sim/plant/ig_plant_faultwatch.h"
#include "host_sim/plant/ig_plant_wire.h"
#include "models/rbd/ig_robot.h"

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void print_usage(FILE *f)
{
    fprintf(f, "usage: ig-plant --can IFACE --robot R --scenario FILE [--human FILE|default] [--seed N]\n"
               "                [--profile native|cia402] [--fd] [--monitor-pid PID] [--pace rt|sync]\n"
               "                [--answer-timeout-ms N] [--sync-id HEX] [--end-after-stop-ms N] [--trace FILE]\n"
               "                [--view] [--quiet] [--ext-window T,D] [--ext-replace-state] [--ext-signal FILE]\n"
               "                [--expect-stop-ms X]\n"
               "       ig-plant --forge spoof|crc|counter_jump --robot R --count N\n"
               "       ig-plant --drives-only --can IFACE --robot R [--profile cia402] [--duration-s S]\n"
               "                [--heartbeat-ms N] [--sync-period-ms N] [--drive-fault heartbeat|fault|preop:J@T]\n"
               "  --can IFACE              SocketCAN interface shared with impactguard\n"
               "  --robot R                shipped robot (or 'robot NAME' in the scenario)\n"
               "  --scenario FILE          the scenario (docs/simulator.md)\n"
               "  --human FILE|default     where the seated human's regions are\n"
               "  --seed N                 random seed, 0..2^64-1 (default: the scenario's)\n"
               "  --profile native|cia402  the monitor's profile (the same as impactguard's)\n"
               "  --fd                     CAN FD frames\n"
               "  --monitor-pid PID        the monitor's pid, for the stall_monitor fault\n"
               "  --pace rt|sync           real-time deadlines, or the plant as SYNC time master\n"
               "  --answer-timeout-ms N    sync: longest wait for the monitor's answer, 1..60000\n"
               "  --sync-id HEX            sync: the SYNC id, 0..7FF (default 080)\n"
               "  --end-after-stop-ms N    end N ms (simulated) after the safe stop, 0..600000\n"
               "  --trace FILE             one CSV line per cycle\n"
               "  --view                   the demo's live line every 20 cycles\n"
               "  --quiet                  only the result line\n"
               "  --ext-window T,D         simulated [T, T+D) s is an outside fault window\n"
               "  --ext-replace-state      in the window, leave the joint-state frame to the injector\n"
               "  --ext-signal FILE        created while the window lasts\n"
               "  --expect-stop-ms X       expect the safe stop within X ms of the first fault, 1..60000\n"
               "  --forge KIND             print --count N frames for an injector (cansend syntax)\n"
               "  --count N                frames for --forge, 1..100000\n"
               "  --drives-only            only the CiA 402 drives, on a gateway's drive segment\n"
               "  --duration-s S           --drives-only: run S seconds, 1..3600 (default 60; SIGTERM ends it too)\n"
               "  --heartbeat-ms N         --drives-only: producer heartbeat time, 0..10000 (default 10)\n"
               "  --sync-period-ms N       --drives-only: integrate motion over this nominal SYNC period\n"
               "  --drive-fault K:J@T      --drives-only: T s after the first SYNC joint J's heartbeat stops (heartbeat),\n"
               "                           its statusword reports FAULT (fault), or it goes pre-operational (preop)\n"
               "  --help, -h               this text\n"
               "Numbers are decimal (the id hex); each option at most once.\n");
}

static int usage(const char *msg)
{
    fprintf(stderr, "ig-plant: %s\n", msg);
    print_usage(stderr);
    return 2;
}

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static ig_plant g_plant;
static ig_plant_wire g_wire;
static ig_scenario g_scn;
static ig_plant_canio g_io;

/* --forge: frames for an outside injector, one per line, cansend syntax */
static int forge(const char *kind, const ig_robot_desc *robot, unsigned long count)
{
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    for (unsigned long i = 0; i < count; i++) {
        ig_can_frame f;
        ig_status st;
        if (strcmp(kind, "spoof") == 0) {
            ig_native_vel_all va;
            memset(&va, 0, sizeof va);
            va.cycle_tag = (uint8_t)(i & 0xFu);
            va.n_joints = robot->n_joints;
            for (uint8_t j = 0; j < robot->n_joints; j++) {
                va.dq_rad_s[j] = 3.0f;
            }
            st = ig_native_encode_vel_request_fd(&tx, &va, &f);
        } else {
            ig_native_joint_states js;
            memset(&js, 0, sizeof js);
            js.cycle_tag = (uint8_t)(i & 0xFu);
            js.n_joints = robot->n_joints;
            for (uint8_t j = 0; j < robot->n_joints; j++) {
                js.q_rad[j] = (float)(0.5 * (robot->joints[j].pos_min + robot->joints[j].pos_max));
            }
            if (strcmp(kind, "counter_jump") == 0) {
                int slot = ig_native_slot_of_id(IG_NATIVE_ID_JOINT_STATES_FD);
                for (int k = 0; k < 4 && slot >= 0; k++) {
                    tx.counter[slot] = ig_e2e_next_counter(tx.counter[slot]);
                }
            }
            st = ig_native_encode_joint_states_fd(&tx, &js, &f);
            if (st == IG_OK && strcmp(kind, "crc") == 0) {
                f.data[0] ^= 0x01u;
            }
        }
        if (st != IG_OK) {
            fprintf(stderr, "ig-plant: --forge: encoder refused frame %lu\n", i);
            return 1;
        }
        printf("%03X##1", (unsigned)f.id);
        for (uint8_t b = 0; b < f.len; b++) {
            printf("%02X", f.data[b]);
        }
        printf("\n");
    }
    return 0;
}

/* Ids the plant sends: a frame received on one of them is another node's. */
static bool is_foreign(const ig_can_frame *f)
{
    if ((f->flags & (IG_CAN_FLAG_ERR | IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR)) != 0u) {
        return false;
    }
    return (f->id >= IG_NATIVE_ID_JOINT_STATE_BASE && f->id <= IG_NATIVE_ID_VEL_REQUEST_FD) ||
           f->id == IG_NATIVE_ID_CONFIG_REQUEST || f->id == IG_NATIVE_ID_CONFIG_REQUEST_FD ||
           f->id == IG_NATIVE_ID_FAULT_RESET;
}

/* decimal digits only, or hex for base 16 (host_sim/common/ig_cli_args.h) */
static bool parse_ulong(const char *v, unsigned long lo, unsigned long hi, int base, unsigned long *out)
{
    uint64_t x = 0u;
    uint32_t h = 0u;
    if (base == 16) {
        if (!ig_args_hex(v, (uint32_t)hi, &h) || (h < lo)) {
            return false;
        }
        x = h;
    } else if (!ig_args_uint(v, lo, hi, &x)) {
        return false;
    }
    *out = (unsigned long)x;
    return true;
}

/* The frame that completes the monitor's clamped command of one cycle
 * (CiA 402: the last joint's RPDO, the monitor sends them in joint order). */
static bool is_answer(const ig_can_frame *f, const ig_plant_wire *w, uint8_t n_joints)
{
    if ((f->flags & (IG_CAN_FLAG_ERR | IG_CAN_FLAG_EFF | IG_CAN_FLAG_RTR)) != 0u) {
        return false;
    }
    if (w->profile == IG_SCN_PROFILE_CIA402) {
        return f->id == (uint32_t)w->cia402.joint[n_joints - 1u].rpdo_id;
    }
    uint32_t last_group = (uint32_t)((n_joints + IG_NATIVE_JOINTS_PER_GROUP - 1u) / IG_NATIVE_JOINTS_PER_GROUP) - 1u;
    return f->id == IG_NATIVE_ID_VEL_CLAMPED_FD || f->id == IG_NATIVE_ID_VEL_CLAMPED_BASE + last_group;
}

int main(int argc, char **argv)
{
    const char *ifname = NULL;
    const char *robot_name = NULL;
    const char *scn_path = NULL;
    const char *human_path = NULL;
    const char *profile = NULL;
    const char *trace_path = NULL;
    bool fd = false;
    bool quiet = false;
    bool view = false;
    bool seed_given = false;
    bool sync = false;
    uint64_t seed = 1;
    long monitor_pid = 0;
    unsigned long answer_timeout_ms = 1000;
    unsigned long sync_id = 0x080;
    long end_after_stop_ms = -1;
    const char *forge_kind = NULL;
    unsigned long forge_count = 0;
    double ext_at_s = -1.0, ext_for_s = 0.0, expect_stop_ms = -1.0;
    bool ext_replace_state = false;
    const char *ext_signal = NULL;
    bool ext_signalled = false;
    char arg_err[256];
    if (!ig_args_check_repeats(argc, argv, 1, "ig-plant", NULL, arg_err, sizeof arg_err)) {
        fprintf(stderr, "%s\n", arg_err);
        return 2;
    }
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--drives-only") == 0) {
            return ig_plant_drives_main(argc, argv); /* CiA 402 drives of a gateway's drive segment */
        }
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            print_usage(stdout);
            return 0;
        }
        if (strcmp(a, "--fd") == 0) {
            fd = true;
            continue;
        }
        if (strcmp(a, "--quiet") == 0) {
            quiet = true;
            continue;
        }
        if (strcmp(a, "--view") == 0) {
            view = true;
            continue;
        }
        if (strcmp(a, "--ext-replace-state") == 0) {
            ext_replace_state = true;
            continue;
        }
        if (v == NULL) {
            return usage("an option is missing its value");
        }
        i++;
        unsigned long x = 0;
        if (strcmp(a, "--can") == 0) {
            ifname = v;
        } else if (strcmp(a, "--robot") == 0) {
            robot_name = v;
        } else if (strcmp(a, "--scenario") == 0) {
            scn_path = v;
        } else if (strcmp(a, "--human") == 0) {
            human_path = v;
        } else if (strcmp(a, "--profile") == 0) {
            profile = v;
        } else if (strcmp(a, "--forge") == 0) {
            if (strcmp(v, "spoof") != 0 && strcmp(v, "crc") != 0 && strcmp(v, "counter_jump") != 0) {
                return usage("--forge: expected spoof, crc or counter_jump");
            }
            forge_kind = v;
        } else if (strcmp(a, "--count") == 0) {
            if (!parse_ulong(v, 1, 100000, 10, &forge_count)) {
                return usage("--count: expected 1..100000");
            }
        } else if (strcmp(a, "--ext-window") == 0) {
            double td[2] = {0.0, 0.0};
            if (ig_args_decimal_list(v, td, 2) != 2 || !(td[0] >= 0.0) || !(td[1] > 0.0) || td[0] > 3600.0 ||
                td[1] > 60.0) {
                return usage("--ext-window: expected T,D in seconds (0 <= T <= 3600, 0 < D <= 60)");
            }
            ext_at_s = td[0];
            ext_for_s = td[1];
        } else if (strcmp(a, "--ext-signal") == 0) {
            ext_signal = v;
        } else if (strcmp(a, "--expect-stop-ms") == 0) {
            if (!parse_ulong(v, 1, 60000, 10, &x)) {
                return usage("--expect-stop-ms: expected 1..60000");
            }
            expect_stop_ms = (double)x;
        } else if (strcmp(a, "--trace") == 0) {
            trace_path = v;
        } else if (strcmp(a, "--pace") == 0) {
            if (strcmp(v, "rt") == 0) {
                sync = false;
            } else if (strcmp(v, "sync") == 0) {
                sync = true;
            } else {
                return usage("--pace: expected rt or sync");
            }
        } else if (strcmp(a, "--answer-timeout-ms") == 0) {
            if (!parse_ulong(v, 1, 60000, 10, &answer_timeout_ms)) {
                return usage("--answer-timeout-ms: expected 1..60000");
            }
        } else if (strcmp(a, "--sync-id") == 0) {
            if (!parse_ulong(v, 0, 0x7FF, 16, &sync_id)) {
                return usage("--sync-id: expected an 11-bit id in hex, 0..7FF");
            }
        } else if (strcmp(a, "--end-after-stop-ms") == 0) {
            if (!parse_ulong(v, 0, 600000, 10, &x)) {
                return usage("--end-after-stop-ms: expected 0..600000");
            }
            end_after_stop_ms = (long)x;
        } else if (strcmp(a, "--seed") == 0) {
            if (!ig_args_uint(v, 0u, UINT64_MAX, &seed)) {
                return usage("--seed: expected a whole number in [0, 2^64)");
            }
            seed_given = true;
        } else if (strcmp(a, "--monitor-pid") == 0) {
            uint64_t pid = 0u;
            if (!ig_args_uint(v, 2u, (uint64_t)LONG_MAX, &pid)) {
                return usage("--monitor-pid: expected a process id > 1");
            }
            monitor_pid = (long)pid;
        } else {
            char m[128];
            snprintf(m, sizeof m, "unknown option '%s'", a);
            return usage(m);
        }
    }
    if (forge_kind != NULL) {
        const ig_robot_desc *fr = robot_name != NULL ? ig_robot_find(robot_name) : NULL;
        if (fr == NULL || forge_count == 0u) {
            return usage("--forge needs --robot (a known robot) and --count N");
        }
        return forge(forge_kind, fr, forge_count);
    }
    if (ifname == NULL || scn_path == NULL) {
        return usage("--can and --scenario are required");
    }
    char err[512];
    if (ig_scenario_load(scn_path, &g_scn, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig-plant: %s\n", err);
        return 2;
    }
    if (robot_name == NULL) {
        robot_name = g_scn.robot[0] != '\0' ? g_scn.robot : NULL;
    }
    if (robot_name == NULL) {
        return usage("--robot: required (or 'robot NAME' in the scenario)");
    }
    const ig_robot_desc *robot = ig_robot_find(robot_name);
    if (robot == NULL) {
        fprintf(stderr, "ig-plant: --robot: unknown robot '%s' (panda, panda_hand, iiwa14, ur5e, test_1link, "
                        "test_2link, test_kr6)\n", robot_name);
        return 2;
    }
    if (ig_scenario_check_robot(&g_scn, robot, scn_path, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig-plant: %s\n", err);
        return 2;
    }
    if (profile != NULL) {
        if (strcmp(profile, "native") == 0) {
            g_scn.profile = IG_SCN_PROFILE_NATIVE;
        } else if (strcmp(profile, "cia402") == 0) {
            g_scn.profile = IG_SCN_PROFILE_CIA402;
        } else {
            return usage("--profile: expected native or cia402");
        }
    }
    if (!seed_given && g_scn.has_seed) {
        seed = g_scn.seed;
    }
    ig_plant_human human;
    bool has_human = false;
    const char *hp = human_path != NULL ? human_path : (g_scn.human[0] != '\0' ? g_scn.human : NULL);
    if (hp != NULL) {
        ig_plant_human_default(&human);
        if (strcmp(hp, "default") != 0) {
            char path[600];
            /* a scenario's human file is relative to the scenario's directory */
            if (human_path == NULL && hp[0] != '/') {
                const char *slash = strrchr(scn_path, '/');
                int dlen = slash != NULL ? (int)(slash - scn_path) + 1 : 0;
                snprintf(path, sizeof path, "%.*s%s", dlen, scn_path, hp);
            } else {
                snprintf(path, sizeof path, "%s", hp);
            }
            if (ig_plant_human_load(path, &human, err, sizeof err) != IG_OK) {
                fprintf(stderr, "ig-plant: %s\n", err);
                return 2;
            }
        }
        has_human = true;
    }
    if (ig_plant_init(&g_plant, robot, &g_scn, has_human ? &human : NULL, seed) != IG_OK) {
        fprintf(stderr, "ig-plant: --robot: the description of '%s' was refused by the rigid-body model\n",
                robot_name);
        return 2;
    }
    ig_status ws = ig_plant_wire_init(&g_wire, g_scn.profile, fd, robot->n_joints);
    if (ws != IG_OK) {
        fprintf(stderr, "ig-plant: --profile: cannot set up the wire layer\n");
        return 2;
    }
    if (g_wire.profile == IG_SCN_PROFILE_CIA402) {
        /* --sync-id in both pacings; bus-synchronous pacing sends the SYNC
         * itself, after the cycle's data (below), so the wire layer does not */
        g_wire.cia402.sync_id = (uint16_t)sync_id;
        g_wire.send_sync = !sync;
        if (ig_cia402_config_check(&g_wire.cia402) != IG_OK) {
            fprintf(stderr, "ig-plant: --sync-id: 0x%03lx collides with a PDO id or NMT\n", sync_id);
            return 2;
        }
    }
    for (uint8_t i = 0; i < g_scn.n_faults; i++) {
        if (g_scn.faults[i].kind == IG_FAULT_STALL_MONITOR && monitor_pid == 0) {
            fprintf(stderr, "ig-plant: %s:%u: field 'fault': stall_monitor needs --monitor-pid\n", scn_path,
                    (unsigned)g_scn.faults[i].line);
            return 2;
        }
    }
    if (ext_at_s >= 0.0) {
        if (g_plant.first_fault_s < 0.0 || ext_at_s < g_plant.first_fault_s) {
            g_plant.first_fault_s = ext_at_s;
        }
        if (expect_stop_ms > 0.0) {
            g_scn.expect_safe_stop = true;
            g_scn.expect_stop_within_ms = expect_stop_ms;
        }
    }
    double last_fault_end_s = ext_at_s >= 0.0 ? ext_at_s + ext_for_s : -1.0;
    for (uint8_t i = 0; i < g_scn.n_faults; i++) {
        const ig_scn_fault *f = &g_scn.faults[i];
        double e = f->at_s + (f->for_s > 0.0 ? f->for_s : g_plant.dt_s) + f->delay_ms * 1e-3;
        last_fault_end_s = e > last_fault_end_s ? e : last_fault_end_s;
    }
    FILE *trace = NULL;
    if (trace_path != NULL) {
        trace = fopen(trace_path, "w");
        if (trace == NULL) {
            fprintf(stderr, "ig-plant: --trace: cannot write '%s' (%s)\n", trace_path, strerror(errno));
            return 2;
        }
        fprintf(trace, "t_s,v_req_m_s,v_act_m_s,v_allowed_m_s,mass_kg,f_nasal_N,f_larynx_N,f_chest_N,alpha,state\n");
    }
    if (ig_plant_canio_open(&g_io, ifname, fd, err, sizeof err) != IG_OK) {
        fprintf(stderr, "ig-plant: --can: %s\n", err);
        return 2;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    const double period_s = g_plant.dt_s;
    const uint32_t answer_timeout_us = (uint32_t)(answer_timeout_ms * 1000u);
    const uint32_t silent_timeout_us = 2000u;

    double t_stop_state = -1.0;
    bool was_running = false;
    /* the verdict: monitor in RUN, answering and the arm moving when the
     * fault began, then state change and stop output within their bounds
     * (ig_plant_faultwatch.h); real-time pacing allows one unanswered cycle
     * in a row (the two timers are not in phase) */
    bool stall_fault = false;
    for (uint8_t i = 0; i < g_scn.n_faults; i++) {
        stall_fault = stall_fault || g_scn.faults[i].kind == IG_FAULT_STALL_MONITOR;
    }
    static ig_plant_faultwatch watch;
    ig_plant_faultwatch_init(&watch, g_scn.rate_hz, sync ? 0u : 1u, stall_fault);
    uint32_t clamped = 0;
    uint32_t unanswered = 0;
    uint32_t unanswered_max = 0;
    uint32_t overruns = 0;
    uint32_t timeouts = 0;
    uint32_t ext_missed = 0;
    uint32_t pending = 0;
    bool silent = false;
    bool stalled = false;
    bool first = true;
    double last_print = -1.0;
    uint64_t k_view = 0;
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    const double wall0 = mono_s();
    ig_can_frame in[IG_PLANT_CANIO_BATCH];
    if (view) {
        printf("    t    progress  v_req  v_allow  v_act  m_refl   F_nasal/340  F_larynx/337  F_chest/1150  alpha  "
               "state\n");
    }
    while (!g_stop && !ig_plant_finished(&g_plant)) {
        double t_s = g_plant.t_s;
        if (!sync) {
            /* absolute deadlines, no drift; a missed one is counted, not caught up */
            long long ns = (long long)next.tv_nsec + (long long)llround(period_s * 1e9);
            next.tv_sec += (time_t)(ns / 1000000000LL);
            next.tv_nsec = (long)(ns % 1000000000LL);
            struct timespec now;
            clock_gettime(CLOCK_MONOTONIC, &now);
            if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) {
                overruns++;
                next = now;
            } else {
                while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL) == EINTR && !g_stop) {
                }
            }
            size_t n;
            int guard = 0;
            while (guard++ < 8 && (n = ig_plant_canio_receive(&g_io, in, IG_PLANT_CANIO_BATCH, 0u)) > 0u) {
                for (size_t i = 0; i < n; i++) {
                    if ((in[i].flags & IG_CAN_FLAG_ERR) == 0u) {
                        ig_plant_wire_receive(&g_wire, &g_plant, &in[i], t_s);
                    }
                }
                if (n < IG_PLANT_CANIO_BATCH) {
                    break;
                }
            }
        }
        ig_plant_wire_poll(&g_wire, &g_plant, t_s);
        if (!first) {
            ig_plant_rx rx;
            ig_plant_wire_take_rx(&g_wire, &rx);
            if (rx.have_clamped) {
                clamped++;
                unanswered = 0;
            } else if (g_wire.have_status && g_wire.status.state == 1u) {
                unanswered++;
                if (unanswered > unanswered_max) {
                    unanswered_max = unanswered;
                }
            }
            bool fault_started = g_plant.first_fault_s >= 0.0 && t_s + 0.5 * g_plant.dt_s >= g_plant.first_fault_s;
            if (g_wire.have_status && !fault_started && g_wire.status.state == 1u) {
                was_running = true;
            }
            /* the stop line, as wired on a cell: the monitor's stop output,
             * or its hardware watchdog when no status came for
             * watchdog_timeout_ms (ig_app_config_default: 100 ms) */
            if (g_wire.have_status && t_s - g_wire.status_time_s > 0.1) {
                rx.stop_output = true;
            }
            if (g_plant.first_fault_s >= 0.0) {
                double vmax = 0.0;
                bool drives_stopped = true;
                for (uint8_t j = 0; j < robot->n_joints; j++) {
                    vmax = fmax(vmax, fabs(g_plant.drive[j].dq));
                    drives_stopped = drives_stopped && g_plant.drive[j].cmd_age_s > g_plant.drive[j].p.cmd_timeout_s;
                }
                ig_plant_faultwatch_cycle(&watch, t_s - g_plant.first_fault_s,
                                          g_wire.have_status ? (int)g_wire.status.state : -1, rx.have_clamped,
                                          rx.stop_output, vmax, drives_stopped);
                t_stop_state = watch.state_ms >= 0.0 ? watch.state_ms * 1e-3 : -1.0;
            }
            ig_plant_cycle_end(&g_plant, &rx);
            t_s = g_plant.t_s;
            if (trace != NULL || view) {
                const ig_native_diag_point *dp = &g_wire.diag_point[0];
                double v_req = g_plant.motion.cart_speed_ref_m_s;
                double v_act = ig_plant_point_speed(&g_plant, 0);
                double fn = (double)g_wire.diag_forces.force_N[IG_REGION_NASAL];
                double fl = (double)g_wire.diag_forces.force_N[IG_REGION_LARYNX];
                double fc = (double)g_wire.diag_forces.force_N[IG_REGION_CHEST];
                int state = g_wire.have_status ? (int)g_wire.status.state : -1;
                double alpha = g_wire.have_status ? (double)g_wire.status.alpha : 0.0;
                if (trace != NULL) {
                    fprintf(trace, "%.4f,%.4f,%.4f,%.4f,%.3f,%.1f,%.1f,%.1f,%.4f,%d\n", t_s, v_req, v_act,
                            (double)dp->allowed_speed_m_s, (double)dp->reflected_mass_kg, fn, fl, fc, alpha, state);
                }
                if (view && k_view++ % 20u == 0u) {
                    static const char *const names[] = {"START_UP", "RUN", "SAFE_STOP", "FAULT"};
                    int pct = (int)(100.0 * t_s / g_scn.duration_s);
                    char sn[16], sl[16], sc[16];
                    printf("%5.2f s  %3d%%  %5.2f  %7.3f  %5.3f  %5.2f kg  %8s     %8s      %8s    %5.3f  "
                           "%s\n",
                           t_s, pct, v_req, (double)dp->allowed_speed_m_s, v_act, (double)dp->reflected_mass_kg,
                           ig_plant_force_text(sn, sizeof sn, fn), ig_plant_force_text(sl, sizeof sl, fl),
                           ig_plant_force_text(sc, sizeof sc, fc), alpha, state >= 0 && state < 4 ? names[state] : "-");
                    fflush(stdout);
                }
            }
            /* the end: N ms after both the state change and the stop output
             * (a category-1 stop asserts the output up to 500 ms later; the
             * fault check needs to see it) */
            if (end_after_stop_ms >= 0 && t_stop_state >= 0.0 && watch.output_ms >= 0.0 && t_s >= last_fault_end_s &&
                t_s >= g_plant.first_fault_s + fmax(t_stop_state, 1e-3 * watch.output_ms) +
                           1e-3 * (double)end_after_stop_ms) {
                break;
            }
            if (end_after_stop_ms >= 0 && g_scn.expect_rejected && last_fault_end_s >= 0.0 &&
                t_s >= last_fault_end_s + 1e-3 * (double)end_after_stop_ms) {
                break;
            }
        }
        first = false;
        /* faults acting on processes and the controller */
        if (monitor_pid > 0) {
            bool want = ig_plant_fault_active(&g_plant, IG_FAULT_STALL_MONITOR, IG_SCN_MSG_ANY, t_s) != NULL;
            if (want != stalled) {
                (void)kill((pid_t)monitor_pid, want ? SIGSTOP : SIGCONT);
                stalled = want;
            }
        }
        ig_plant_tx tx;
        ig_plant_cycle_begin(&g_plant, &tx);
        ig_can_frame out[IG_PLANT_WIRE_MAX_OUT + 2u];
        size_t n = ig_plant_wire_encode(&g_wire, &g_plant, &tx, t_s, out, IG_PLANT_WIRE_MAX_OUT);
        const bool in_ext = ext_at_s >= 0.0 && t_s + 0.5 * period_s >= ext_at_s && t_s + 0.5 * period_s < ext_at_s + ext_for_s;
        if (in_ext && ext_replace_state) {
            size_t keep = 0;
            for (size_t i = 0; i < n; i++) {
                bool state_frame = out[i].id == IG_NATIVE_ID_JOINT_STATES_FD ||
                                   (out[i].id >= IG_NATIVE_ID_JOINT_STATE_BASE && out[i].id < IG_NATIVE_ID_JOINT_STATES_FD);
                for (uint8_t j = 0; g_wire.profile == IG_SCN_PROFILE_CIA402 && j < g_wire.cia402.n_joints; j++) {
                    state_frame = state_frame || out[i].id == (uint32_t)g_wire.cia402.joint[j].tpdo_id;
                }
                if (!state_frame) {
                    out[keep++] = out[i];
                }
            }
            n = keep;
        }
        if (!in_ext && ext_signalled && ext_signal != NULL) {
            (void)remove(ext_signal); /* the window is over: the injector stops */
            ext_signal = NULL;
        }
        if (in_ext && ext_signal != NULL && !ext_signalled) {
            FILE *sf = fopen(ext_signal, "w");
            if (sf != NULL) {
                fclose(sf);
            }
            ext_signalled = true;
        }
        if (in_ext && sync) {
            /* one injected frame per cycle of the window (bounded wait) */
            bool seen = false;
            for (int tries = 0; tries < 100 && !seen && !g_stop; tries++) {
                size_t got = ig_plant_canio_receive(&g_io, in, IG_PLANT_CANIO_BATCH, 100000u);
                for (size_t i = 0; i < got; i++) {
                    if (is_foreign(&in[i])) {
                        seen = true;
                    } else if ((in[i].flags & IG_CAN_FLAG_ERR) == 0u) {
                        ig_plant_wire_receive(&g_wire, &g_plant, &in[i], t_s);
                    }
                }
            }
            if (!seen) {
                ext_missed++;
            }
        }
        if (ig_plant_fault_active(&g_plant, IG_FAULT_BUS_OFF, IG_SCN_MSG_ANY, t_s) != NULL) {
            ig_hal_make_error_frame(&out[n++], IG_CAN_ERR_BUSOFF, 0u, 255u, 0u, 0u);
        }
        if (sync) {
            /* the cycle start: after the cycle's data, so the monitor has it all */
            memset(&out[n], 0, sizeof out[n]);
            out[n].id = (uint32_t)sync_id;
            out[n].len = 0u;
            n++;
        }
        (void)ig_plant_canio_send(&g_io, out, n);
        if (sync) {
            pending++;
            while (pending > 0u && !g_stop) {
                size_t got = ig_plant_canio_receive(&g_io, in, IG_PLANT_CANIO_BATCH,
                                                    silent ? silent_timeout_us : answer_timeout_us);
                if (got == 0u) {
                    if (!silent) {
                        timeouts++;
                    }
                    silent = true;
                    pending = 0u; /* declared lost; a late answer counts for a later cycle */
                    break;
                }
                for (size_t i = 0; i < got; i++) {
                    if ((in[i].flags & IG_CAN_FLAG_ERR) != 0u) {
                        continue;
                    }
                    if (is_answer(&in[i], &g_wire, robot->n_joints)) {
                        pending = pending > 0u ? pending - 1u : 0u;
                        silent = false;
                    }
                    ig_plant_wire_receive(&g_wire, &g_plant, &in[i], t_s);
                }
            }
        }
        if (!quiet && !view && t_s - last_print >= 1.0) {
            last_print = t_s;
            printf("ig-plant: t=%.1f s state=%d alpha=%.3f step=%u/%u\n", t_s,
                   g_wire.have_status ? (int)g_wire.status.state : -1,
                   g_wire.have_status ? (double)g_wire.status.alpha : 0.0, (unsigned)g_plant.motion.step,
                   (unsigned)g_scn.n_steps);
            fflush(stdout);
        }
    }
    if (stalled) {
        (void)kill((pid_t)monitor_pid, SIGCONT);
    }
    if (ext_signalled && ext_signal != NULL) {
        (void)remove(ext_signal);
    }
    const double wall_s = mono_s() - wall0;
    ig_plant_canio_close(&g_io);
    if (trace != NULL) {
        fclose(trace);
    }

    const char *expect = "none";
    bool pass = true;
    char why[256] = "no fault";
    bool precondition = false;
    if (g_plant.first_fault_s >= 0.0) {
        precondition = ig_plant_faultwatch_precondition(&watch, why, sizeof why);
    }
    if (g_scn.expect_safe_stop) {
        bool ok = ig_plant_faultwatch_verdict(&watch, g_scn.expect_stop_within_ms, g_scn.expect_output_within_ms, why,
                                              sizeof why);
        pass = pass && ok;
        expect = pass ? "pass" : "fail";
    }
    if (g_scn.expect_rejected) {
        /* rejected faulty frames: the monitor working at the fault, no stop */
        bool ok = precondition && watch.state_ms < 0.0 && watch.output_ms < 0.0;
        if (precondition && !ok) {
            (void)snprintf(why, sizeof why, "a stop (state %.3f ms, output %.3f ms) where none was expected",
                           watch.state_ms, watch.output_ms);
        }
        pass = pass && ok;
        expect = pass ? "pass" : "fail";
    }
    if (g_scn.expect_no_injury) {
        bool ok = !g_plant.contact.happened || g_plant.contact.within_tolerance;
        pass = pass && ok;
        expect = pass ? "pass" : "fail";
    }
    const ig_plant_contact_event *c = &g_plant.contact;
    printf("ig-plant: result pace=%s cycles=%llu ran=%d first_fault_s=%.6f stop_state_ms=%.3f stop_output_ms=%.3f "
           "clamped=%u unanswered_max=%u contact=%s speed_m_s=%.4f mass_kg=%.3f peak_force_N=%.2f "
           "within_tolerance=%d overruns=%u timeouts=%u ext_missed=%u decode_errors=%u wall_s=%.3f syscalls=%llu "
           "expect=%s\n",
           sync ? "sync" : "rt", (unsigned long long)g_plant.cycle, was_running ? 1 : 0, g_plant.first_fault_s,
           watch.state_ms, watch.output_ms,
           clamped, unanswered_max, c->happened ? ig_plant_region_name(c->region) : "none",
           c->happened ? c->speed_m_s : 0.0, c->happened ? c->mass_kg : 0.0,
           c->happened ? c->ind.peak_force_N : 0.0, c->happened ? (c->within_tolerance ? 1 : 0) : 1, overruns,
           timeouts, ext_missed, g_wire.decode_errors, wall_s, (unsigned long long)g_io.syscalls, expect);
    if (g_plant.first_fault_s >= 0.0) {
        printf("ig-plant: fault check precondition=%s run_cycles=%u speed_rad_s=%.4f state_ms=%.3f "
               "state_bound_ms=%.1f output_ms=%.3f output_bound_ms=%.1f: %s\n",
               precondition ? "ok" : "fail", (unsigned)watch.pre_run_cycles, watch.pre_speed_rad_s, watch.state_ms,
               ig_plant_faultwatch_state_bound_ms(&watch, g_scn.expect_stop_within_ms), watch.output_ms,
               ig_plant_faultwatch_output_bound_ms(&watch, g_scn.expect_stop_within_ms, g_scn.expect_output_within_ms),
               why);
    }
    if (c->happened) {
        const ig_injury_indices *ind = &c->ind;
        printf("ig-plant: contact region=%s t_s=%.4f speed_m_s=%.4f mass_kg=%.3f peak_force_N=%.2f tolerance_N=%.1f "
               "hic36=%.4f a3ms_head_g=%.2f neck_moment_Nm=%.3f neck_shear_N=%.1f chest_deflection_mm=%.2f\n",
               ig_plant_region_name(c->region), c->t_s, c->speed_m_s, c->mass_kg, ind->peak_force_N, c->tolerance_N,
               ind->hic36, ind->a3ms_head_g, ind->neck_moment_Nm, ind->neck_shear_N, ind->chest_deflection_mm);
    }
    return g_stop ? 1 : (pass ? 0 : 1);
}

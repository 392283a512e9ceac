/* impactguard (Linux target): the fixed-step monitor loop on SocketCAN.
 *
 *   impactguard --can IFACE --robot R [--rate HZ] [--profile native|cia402]
 *               [--config FILE] [--log FILE] [--quiet] [--cycles N]
 *               [--tick timer|sync] [--tick-timeout-ms N] [--sync-id HEX]
 *               [--run-marker FILE]
 *
 * --tick timer (default): one cycle per timer tick at --rate.
 * --tick sync: one cycle per received cycle-start frame (--sync-id, default
 * 0x080, the CiA 301 SYNC) from the time master; no cycle start for
 * --tick-timeout-ms (default 1000) of real time = lost data: the monitor
 * falls back to its timer and its own rules end in the safe stop
 * (firmware/targets/linux/ig_tick_sync.h, docs/simulator.md). The SYNC is
 * passed on to the monitor (0 or 1 byte; --log shows it) and the cycle-break
 * bound becomes IG_TICK_SYNC_LATE_MAX_US.
 * Restart latch (always on): a run marker exists while the monitor runs and
 * is removed only after a clean exit that ended in the safe state (exit 0,
 * safe stop complete); found at start-up, the previous run ended otherwise
 * (crash, SIGKILL, runtime failure), and the monitor starts latched in
 * FAULT (restart) until a reset at standstill. Default marker:
 * IG_RUN_MARKER_DIR/IFACE.run (/run is a tmpfs, emptied at boot, so a power
 * cycle of the host is a fresh start; one marker per CAN interface, so two
 * instances on two buses do not collide). --run-marker FILE chooses the file
 * (test benches give each run its own). A marker that cannot be written
 * refuses the start (exit 2): without it a restart would go unnoticed.
 *
 * Exit status: 0 after a safe stop (signal or --cycles), 1 on a runtime
 * failure (the stop output is asserted first), 2 for bad arguments, an
 * unknown robot, a bad configuration, or a missing/down interface (one
 * line on stderr). Host code. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "firmware/app/ig_app.h"
#include "firmware/targets/linux/ig_canlog.h"
#include "firmware/targets/linux/ig_config_file.h"
#include "firmware/targets/linux/ig_gateway_linux.h"
#include "firmware/targets/linux/ig_tick_sync.h"
#include "hal/linux/ig_hal_linux.h"
#include "host_sim/common/ig_cli_args.h"
#include "models/rbd/ig_robot.h"

/* tmpfs (emptied at boot): a marker here survives a crash or kill of the
 * process but not a power cycle of the host */
#define IG_RUN_MARKER_DIR "/run/impactguard"

static volatile sig_atomic_t g_stop_signal = 0;

static void on_signal(int sig)
{
    g_stop_signal = sig;
}

static void usage(FILE *fp)
{
    fprintf(fp, "usage: impactguard --can IFACE --robot R [--rate HZ] [--profile native|cia402] [--config FILE]\n"
                "                   [--log FILE] [--quiet] [--cycles N] [--tick timer|sync] [--tick-timeout-ms N]\n"
                "                   [--sync-id HEX] [--run-marker FILE]\n"
                "       impactguard --profile cia402 --can-controller IF1 --can-drives IF2 --robot R [...]\n"
                "  --can IFACE           SocketCAN interface (can0, vcan0)\n"
                "  --robot R             shipped robot description (panda, iiwa14, ur5e, ...)\n"
                "  --rate HZ             cycle rate, 10..4000 Hz (default 1000)\n"
                "  --profile P           native (default) or cia402\n"
                "  --config FILE         key = value settings (docs/configuration.md)\n"
                "  --log FILE            every frame in and out, candump -L format\n"
                "  --quiet               no status line\n"
                "  --cycles N            safe stop after N cycles, 1..4000000000\n"
                "  --tick timer|sync     cycle per timer tick (default) or per received SYNC\n"
                "  --tick-timeout-ms N   --tick sync: timer fallback after N ms without SYNC, 1..60000\n"
                "  --sync-id HEX         --tick sync: the cycle-start id, 0..7FF (default 080)\n"
                "  --run-marker FILE     restart latch: exists while running, removed after a clean safe stop;\n"
                "                        found at start: FAULT (restart) until a reset at standstill\n"
                "                        (default " IG_RUN_MARKER_DIR "/IFACE.run)\n"
                "  --can-controller IF1  CiA 402 gateway: the motion controller's segment (its SYNC paces the\n"
                "                        cycle; the stop output and --log are on this side)\n"
                "  --can-drives IF2      CiA 402 gateway: the drives' segment (docs/protocol.md, gateway)\n"
                "  --help, -h            this text\n"
                "Numbers are decimal (the ids hex); each option at most once.\n");
}

static int fail2(const char *msg)
{
    fprintf(stderr, "impactguard: %s\n", msg);
    return 2;
}

/* decimal digits only (host_sim/common/ig_cli_args.h) */
static bool parse_u32(const char *s, uint32_t lo, uint32_t hi, uint32_t *out)
{
    return ig_args_u32(s, lo, hi, out);
}

/* IG_RUN_MARKER_DIR/IFACE.run into out (the directory created if missing);
 * false if it does not fit or the directory cannot be made. An interface
 * name has no '/' (the kernel refuses it); anything but [A-Za-z0-9_.-]
 * becomes '_' so the name stays one file in the directory. */
static bool default_run_marker(const char *iface, char *out, size_t out_len)
{
    if ((mkdir(IG_RUN_MARKER_DIR, 0755) != 0) && (errno != EEXIST)) {
        return false;
    }
    const size_t dir_len = strlen(IG_RUN_MARKER_DIR);
    const size_t if_len = strlen(iface);
    if ((if_len == 0u) || ((dir_len + 1u + if_len + 4u + 1u) > out_len)) {
        return false;
    }
    memcpy(out, IG_RUN_MARKER_DIR, dir_len);
    out[dir_len] = '/';
    for (size_t k = 0u; k < if_len; k++) {
        const char c = iface[k];
        const bool plain = ((c >= 'a') && (c <= 'z')) || ((c >= 'A') && (c <= 'Z')) || ((c >= '0') && (c <= '9')) ||
                           (c == '_') || (c == '-') || ((c == '.') && (k > 0u));
        out[dir_len + 1u + k] = plain ? c : '_';
    }
    memcpy(out + dir_len + 1u + if_len, ".run", 5u);
    return true;
}

/* the one vocabulary (models/core/ig_body.h); "none" when no region limits */
static const char *region_name(int8_t r)
{
    return ig_region_name((int32_t)r);
}

static void print_status(const ig_app *app, double t_s, uint32_t overruns)
{
    const ig_monitor_outputs *o = ig_app_outputs(app);
    const ig_app_counters *c = ig_app_get_counters(app);
    printf("t=%.1fs state=%s alpha=%.3f limit=p%d/%s fault=%s stop=%d rx=%u tx=%u bad_crc=%u bad_seq=%u bad_len=%u "
           "range=%u overflow=%u tx_full=%u bus_off=%u err_frames=%u overruns=%u second_sender=%u foreign=%u "
           "sync=%u bad_sync=%u cycle_breaks=%u wait=%s\n",
           t_s, ig_monitor_state_name(o->state), (double)o->alpha, (int)o->limiting_point, region_name(o->limiting_region),
           ig_monitor_fault_name(o->fault), ig_app_stop_asserted(app) ? 1 : 0, c->rx_frames, c->tx_frames, c->rx_bad_crc,
           c->rx_bad_sequence, c->rx_bad_length, c->rx_out_of_range, c->rx_overflows, c->tx_full, c->bus_off_events,
           c->rx_error_frames, overruns, c->rx_second_sender, c->rx_foreign_tx, c->rx_sync, c->rx_bad_sync,
           c->cycle_breaks, ig_monitor_startup_reason_name(o->startup_reason));
    (void)fflush(stdout);
}

/* Large objects live in static storage, not on the stack. */
static ig_target_settings g_settings;
static ig_app g_app;
static ig_hal_linux g_lx;
static ig_canlog g_log;
static ig_tick_sync g_sync;
static ig_tick_sync_socket g_sync_sk;
static ig_gateway_linux g_gwl;

int main(int argc, char **argv)
{
    const char *drives_iface = NULL;
    const char *iface = NULL, *robot_name = NULL, *config_path = NULL, *log_path = NULL, *profile_name = "native";
    const char *run_marker = NULL;
    static char run_marker_default[256];
    uint32_t rate_hz = 1000u, max_cycles = 0u;
    bool quiet = false;
    bool tick_sync = false;
    uint32_t tick_timeout_ms = 1000u, sync_id = IG_TICK_SYNC_ID_DEFAULT;
    char arg_err[256];
    if (!ig_args_check_repeats(argc, argv, 1, "impactguard", NULL, arg_err, sizeof arg_err)) {
        fprintf(stderr, "%s\n", arg_err);
        return 2;
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const bool has_val = (i + 1) < argc;
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = true;
        } else if (((strcmp(a, "--can") == 0) || (strcmp(a, "--can-controller") == 0)) && has_val) {
            if (iface != NULL) {
                return fail2("--can and --can-controller name the same interface: give one of them");
            }
            iface = argv[++i];
        } else if ((strcmp(a, "--can-drives") == 0) && has_val) {
            drives_iface = argv[++i];
        } else if ((strcmp(a, "--robot") == 0) && has_val) {
            robot_name = argv[++i];
        } else if ((strcmp(a, "--config") == 0) && has_val) {
            config_path = argv[++i];
        } else if ((strcmp(a, "--log") == 0) && has_val) {
            log_path = argv[++i];
        } else if ((strcmp(a, "--run-marker") == 0) && has_val) {
            run_marker = argv[++i];
        } else if ((strcmp(a, "--profile") == 0) && has_val) {
            profile_name = argv[++i];
        } else if ((strcmp(a, "--rate") == 0) && has_val) {
            if (!parse_u32(argv[++i], 10u, 4000u, &rate_hz)) {
                char m[160];
                snprintf(m, sizeof m, "--rate '%s': must be an integer 10..4000 (Hz)", argv[i]);
                return fail2(m);
            }
        } else if ((strcmp(a, "--tick") == 0) && has_val) {
            const char *v = argv[++i];
            if ((strcmp(v, "timer") != 0) && (strcmp(v, "sync") != 0)) {
                return fail2("--tick: must be timer or sync");
            }
            tick_sync = strcmp(v, "sync") == 0;
        } else if ((strcmp(a, "--tick-timeout-ms") == 0) && has_val) {
            if (!parse_u32(argv[++i], 1u, 60000u, &tick_timeout_ms)) {
                return fail2("--tick-timeout-ms: must be an integer 1..60000 (ms)");
            }
        } else if ((strcmp(a, "--sync-id") == 0) && has_val) {
            if (!ig_args_hex(argv[++i], 0x7FFu, &sync_id)) {
                return fail2("--sync-id: must be an 11-bit id in hex, 0..7FF");
            }
        } else if ((strcmp(a, "--cycles") == 0) && has_val) {
            if (!parse_u32(argv[++i], 1u, 4000000000u, &max_cycles)) {
                char m[160];
                snprintf(m, sizeof m, "--cycles '%s': must be an integer 1..4000000000", argv[i]);
                return fail2(m);
            }
        } else {
            char m[200];
            snprintf(m, sizeof m, "%s: unknown option or missing value (try --help)", a);
            return fail2(m);
        }
    }
    if (iface == NULL) {
        return fail2("--can IFACE (or --can-controller IF1 with --can-drives IF2) is required (e.g. --can vcan0)");
    }
    if (robot_name == NULL) {
        return fail2("--robot R is required");
    }
    const ig_robot_desc *robot = ig_robot_find(robot_name);
    if (robot == NULL) {
        char m[400];
        size_t n = (size_t)snprintf(m, sizeof m, "--robot '%s': unknown robot (known:", robot_name);
        for (size_t k = 0; (k < ig_robot_count()) && (n < sizeof m - 40u); k++) {
            n += (size_t)snprintf(m + n, sizeof m - n, " %s", ig_robot_at(k)->name);
        }
        snprintf(m + n, sizeof m - n, ")");
        return fail2(m);
    }
    ig_app_profile profile;
    if (strcmp(profile_name, "native") == 0) {
        profile = IG_APP_PROFILE_NATIVE;
    } else if (strcmp(profile_name, "cia402") == 0) {
        profile = IG_APP_PROFILE_CIA402;
    } else {
        char m[160];
        snprintf(m, sizeof m, "--profile '%s': must be native or cia402", profile_name);
        return fail2(m);
    }
    if (ig_app_config_default(&g_settings.app, robot, profile, rate_hz) != IG_OK) {
        return fail2("internal: no default configuration for this robot and rate");
    }
    const bool gateway = drives_iface != NULL;
    if (gateway) {
        if (profile != IG_APP_PROFILE_CIA402) {
            return fail2("--can-drives: the gateway needs --profile cia402");
        }
        if (strcmp(drives_iface, iface) == 0) {
            return fail2("--can-drives: must be another interface than --can-controller");
        }
        /* the controller's RPDO is the command; drives supervised */
        g_settings.app.cia402_gateway = true;
        ig_cia402_config_supervise(&g_settings.app.cia402);
    }
    ig_target_settings_defaults(&g_settings);
    char err[512];
    if ((config_path != NULL) && (ig_config_load_file(config_path, &g_settings, err, sizeof err) != IG_OK)) {
        return fail2(err);
    }
    /* the cycle-break bound follows the configured stale_cycles (docs/monitor.md:
     * a monitor later than that acts on inputs it would itself reject as stale);
     * ig_app_config_default derived it from the default before the file was read */
    {
        const uint64_t late_us = (uint64_t)g_settings.app.monitor.stale_cycles * (uint64_t)g_settings.app.cycle_us;
        g_settings.app.cycle_late_max_us = (late_us > (uint64_t)UINT32_MAX) ? UINT32_MAX : (uint32_t)late_us;
    }
    /* the command line's cycle-start id against every configured id */
    if (ig_config_check_ids(&g_settings, tick_sync ? (int32_t)sync_id : -1, "--sync-id", err, sizeof err) != IG_OK) {
        return fail2(err);
    }

    /* the monitor's own check before touching the interface, so a bad
     * configuration is reported (file, line, key) on any machine */
    const ig_monitor_fault pre = ig_monitor_config_check(&g_settings.app.monitor);
    if (pre != IG_MONITOR_FAULT_NONE) {
        const char *key = ig_config_key_for_monitor_fault(pre);
        const uint32_t line = ig_config_line_of(&g_settings, key);
        if (line > 0u) {
            snprintf(err, sizeof err, "%s:%u: %s: refused by the monitor (%s)", g_settings.file_name, line, key,
                     ig_monitor_fault_name(pre));
        } else {
            snprintf(err, sizeof err, "configuration refused by the monitor: %s (%s)", ig_monitor_fault_name(pre),
                     (key[0] != '\0') ? key : "see docs/configuration.md");
        }
        return fail2(err);
    }
    ig_hal_linux_config lc;
    memset(&lc, 0, sizeof lc);
    lc.ifname = iface;
    lc.want_fd = g_settings.app.bus.fd;
    lc.rcvbuf_bytes = g_settings.rcvbuf_bytes;
    lc.sched_fifo = g_settings.sched_fifo_priority > 0;
    lc.fifo_priority = g_settings.sched_fifo_priority;
    lc.lock_memory = g_settings.lock_memory;
    lc.watchdog_path = (g_settings.watchdog_path[0] != '\0') ? g_settings.watchdog_path : NULL;
    lc.stop_kind = g_settings.stop_kind;
    lc.stop_path = g_settings.stop_path;
    lc.stop_can_id = g_settings.stop_can_id;
    if (ig_hal_linux_open(&g_lx, &lc, err, sizeof err) != IG_OK) {
        return fail2(err);
    }
    ig_hal lx_hal = ig_hal_linux_hal(&g_lx);
    ig_hal hal = lx_hal;
    if (gateway) {
        /* frame timing follows the controller's SYNC */
        tick_sync = true;
        sync_id = g_settings.app.cia402.sync_id;
        if (ig_gateway_linux_open(&g_gwl, drives_iface, g_settings.app.bus.fd, g_settings.rcvbuf_bytes, err,
                                  sizeof err) != IG_OK) {
            ig_hal_linux_close(&g_lx, true);
            return fail2(err);
        }
    }
    if (tick_sync) {
        ig_tick_sync_io io = ig_tick_sync_socket_io(&g_sync_sk, g_lx.fd, ig_hal_linux_realtime_offset_us());
        if (gateway) {
            io = ig_gateway_linux_io(&g_gwl, g_lx.fd, &io);
        }
        (void)ig_tick_sync_init(&g_sync, &lx_hal, &io, sync_id, tick_timeout_ms * 1000u);
        hal = ig_tick_sync_hal(&g_sync);
        /* the monitor sees the SYNC (and counts malformed ones); lateness
         * is judged by the bus-synchronous rule */
        g_settings.app.sync_rx = true;
        g_settings.app.sync_id = (uint16_t)sync_id;
        if (g_settings.app.cycle_late_max_us < IG_TICK_SYNC_LATE_MAX_US) {
            g_settings.app.cycle_late_max_us = IG_TICK_SYNC_LATE_MAX_US;
        }
        if (gateway) {
            const ig_hal ts_hal = hal;
            hal = ig_gateway_linux_bind(&g_gwl, &ts_hal, &lx_hal, &g_settings.app.cia402);
        }
    }
    const ig_hal base_hal = hal;
    FILE *log_fp = NULL;
    if (log_path != NULL) {
        log_fp = fopen(log_path, "w");
        if (log_fp == NULL) {
            snprintf(err, sizeof err, "--log '%s': cannot open (%s)", log_path, strerror(errno));
            ig_hal_linux_close(&g_lx, true);
            return fail2(err);
        }
        hal = ig_canlog_wrap(&g_log, &base_hal, log_fp, iface, ig_hal_linux_realtime_offset_us());
    }
    const ig_status ist = ig_app_init(&g_app, &g_settings.app, &hal);
    if (ist != IG_OK) {
        const ig_monitor_fault mf = g_app.monitor.fault;
        const char *key = ig_config_key_for_monitor_fault(mf);
        if ((mf != IG_MONITOR_FAULT_NONE) && (key[0] != '\0')) {
            const uint32_t line = ig_config_line_of(&g_settings, key);
            if (line > 0u) {
                snprintf(err, sizeof err, "%s:%u: %s: refused by the monitor (%s)", g_settings.file_name, line, key,
                         ig_monitor_fault_name(mf));
            } else {
                snprintf(err, sizeof err, "configuration refused by the monitor: %s (%s, default value)",
                         ig_monitor_fault_name(mf), key);
            }
        } else if (g_app.init_error == IG_APP_INIT_BUS_LOAD) {
            snprintf(err, sizeof err,
                     "configuration refused: worst-case bus load %.1f %% is above the 70 %% guideline "
                     "(profile %s, %u Hz, %u joints, %s %u kbit/s; use CAN FD or a lower --rate)",
                     (double)g_app.bus_load_ppm / 1e4, profile_name, rate_hz, (unsigned)robot->n_joints,
                     g_settings.app.bus.fd ? "FD" : "classic", (unsigned)(g_settings.app.bus.nominal_bps / 1000u));
        } else if (g_app.init_error == IG_APP_INIT_FD_UNAVAILABLE) {
            snprintf(err, sizeof err, "bus.fd = yes but %s is not CAN FD capable (MTU 16)", iface);
        } else if (g_app.init_error == IG_APP_INIT_CIA402) {
            snprintf(err, sizeof err,
                     "configuration refused: CiA 402 settings (cia402.*) inconsistent: node ids 1..127, "
                     "distinct 11-bit COB-IDs, finite non-zero scalings, one joint per robot joint");
        } else if (g_app.init_error == IG_APP_INIT_CYCLE_MISMATCH) {
            snprintf(err, sizeof err, "internal: monitor cycle differs from --rate");
        } else if (ist == IG_E_CONFIG) {
            snprintf(err, sizeof err,
                     "configuration refused: an application setting is out of range (see docs/configuration.md)");
        } else {
            snprintf(err, sizeof err, "cannot start the monitor on %s (status %d)", iface, (int)ist);
        }
        (void)ig_hal_stop_output_set(&lx_hal, true);
        ig_hal_linux_close(&g_lx, true);
        if (log_fp != NULL) {
            (void)fclose(log_fp);
        }
        return fail2(err);
    }
    if ((run_marker == NULL) && default_run_marker(iface, run_marker_default, sizeof run_marker_default)) {
        run_marker = run_marker_default;
    }
    FILE *mk = (run_marker != NULL) ? fopen(run_marker, "r") : NULL;
    if (mk != NULL) {
        (void)fclose(mk);
        ig_app_note_restart(&g_app); /* the last run did not end cleanly */
        if (!quiet) {
            fprintf(stderr, "impactguard: %s exists: restart after an unclean end, FAULT (restart) until a reset "
                            "at standstill\n",
                    run_marker);
        }
    }
    mk = (run_marker != NULL) ? fopen(run_marker, "w") : NULL;
    if ((mk == NULL) || (fprintf(mk, "%ld\n", (long)getpid()) < 0) || (fclose(mk) != 0)) {
        char m[400];
        snprintf(m, sizeof m,
                 "cannot write the run marker %s (%s): without it a restart would go unnoticed; "
                 "give --run-marker FILE on a writable tmpfs",
                 (run_marker != NULL) ? run_marker : IG_RUN_MARKER_DIR "/IFACE.run", strerror(errno));
        (void)ig_hal_stop_output_set(&lx_hal, true);
        if (gateway) {
            ig_gateway_linux_close(&g_gwl);
        }
        ig_hal_linux_close(&g_lx, true);
        if (log_fp != NULL) {
            (void)fclose(log_fp);
        }
        return fail2(m);
    }
    const uint32_t warn = ig_hal_linux_warnings(&g_lx);
    if ((warn != 0u) && !quiet) {
        fprintf(stderr, "impactguard: warning:%s%s%s%s\n", (warn & IG_LINUX_WARN_SCHED) ? " SCHED_FIFO refused" : "",
                (warn & IG_LINUX_WARN_MLOCK) ? " mlockall refused" : "",
                (warn & IG_LINUX_WARN_RCVBUF) ? " receive buffer size refused" : "",
                (warn & IG_LINUX_WARN_TIMESTAMP) ? " no receive timestamps" : "");
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(SIGINT, &sa, NULL);
    (void)sigaction(SIGTERM, &sa, NULL);

    if (!quiet) {
        printf("impactguard: %s on %s%s%s, profile %s, %u Hz, %u joints%s%s%s\n", robot->name, iface,
               gateway ? " (controller) / " : "", gateway ? drives_iface : "", profile_name, rate_hz,
               (unsigned)robot->n_joints, g_settings.app.bus.fd ? ", CAN FD" : "", log_path ? ", logging" : "",
               gateway ? ", CiA 402 gateway, one cycle per controller SYNC" : (tick_sync ? ", bus-synchronous tick" : ""));
        (void)fflush(stdout);
    }
    if (ig_hal_tick_start(&hal, g_settings.app.cycle_us) != IG_OK) {
        (void)ig_hal_stop_output_set(&hal, true);
        ig_hal_linux_close(&g_lx, true);
        return fail2("cannot start the cycle timer");
    }
    const uint32_t status_every = rate_hz; /* once a second */
    uint32_t cycles = 0u, overruns = 0u;
    bool stopping = false;
    int exit_code = 0;
    uint64_t max_late_us = 0u;
    for (;;) {
        ig_hal_tick t;
        if (ig_hal_tick_wait(&hal, &t) != IG_OK) {
            exit_code = 1;
            break;
        }
        ig_app_note_tick(&g_app, &t);
        overruns = t.overruns_total;
        if (t.woke_us > t.deadline_us && (t.woke_us - t.deadline_us) > max_late_us) {
            max_late_us = t.woke_us - t.deadline_us;
        }
        if (!stopping && ((g_stop_signal != 0) || ((max_cycles != 0u) && (cycles >= max_cycles)))) {
            stopping = true;
            ig_app_request_safe_stop(&g_app);
            if (!quiet) {
                printf("impactguard: %s: safe stop\n", (g_stop_signal != 0) ? "signal" : "cycle count reached");
                (void)fflush(stdout);
            }
        }
        ig_app_cycle(&g_app);
        if (gateway) {
            /* the cycle's controller SYNC (the app received it through the
             * gateway) goes on to the drives after the clamped RPDOs */
            ig_gateway_end_cycle(&g_gwl.gw);
        }
        cycles++;
        if (!quiet && ((cycles % status_every) == 0u)) {
            print_status(&g_app, (double)cycles / (double)rate_hz, overruns);
        }
        if (stopping && ig_app_safe_stop_complete(&g_app)) {
            break;
        }
    }
    /* leave with the stop output asserted, whatever happened */
    (void)ig_hal_stop_output_set(&hal, true);
    if (tick_sync) {
        ig_tick_sync_flush(&g_sync);
    }
    if (!quiet) {
        print_status(&g_app, (double)cycles / (double)rate_hz, overruns);
        printf("impactguard: stopped after %u cycles, overruns %u, max wake-up lateness %llu us, stop output %s\n",
               cycles, overruns, (unsigned long long)max_late_us, ig_app_stop_asserted(&g_app) ? "asserted" : "released");
        if (tick_sync) {
            printf("impactguard: bus-synchronous: %u cycle starts, %u timeouts (%u timer cycles), %llu socket calls, "
                   "%u frames not sent\n",
                   g_sync.cycles, g_sync.timeouts, g_sync.fallback_ticks, (unsigned long long)g_sync_sk.syscalls,
                   g_sync.tx_lost);
        }
    }
    if (gateway && !quiet) {
        const ig_gateway_counters *gc = &g_gwl.gw.counters;
        const ig_drive_sup *ds = &g_app.drive_sup;
        printf("impactguard: gateway: %u SYNC forwarded, %u frames up, %u down, %u controller frames dropped, "
               "%u foreign on the drive segment, %u forwards refused, %u not queued for the app; drives: %u heartbeats, %u statuswords, "
               "fault %s (joint %u)\n",
               gc->syncs, gc->up_forwarded, gc->down_forwarded, gc->ctl_dropped, gc->drive_foreign, gc->forward_failed,
               gc->queue_full, ds->heartbeats, ds->statuswords, ig_monitor_fault_name(ig_drive_sup_fault(ds)), (unsigned)ds->fault_joint);
    }
    if (log_fp != NULL) {
        (void)fclose(log_fp);
    }
    if (gateway) {
        ig_gateway_linux_close(&g_gwl);
    }
    ig_hal_linux_close(&g_lx, true);
    if ((run_marker != NULL) && (exit_code == 0) && stopping && ig_app_safe_stop_complete(&g_app)) {
        (void)remove(run_marker); /* a clean end in the safe state: the next start is a fresh one */
    }
    return exit_code;
}

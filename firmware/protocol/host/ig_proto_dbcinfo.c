/* ig-proto-dbcinfo: what firmware/protocol/gen_dbc.py needs from the C code
 * to write the DBC's value tables and cycle times, as JSON on stdout, so
 * the DBC is generated from the code's definitions, not typed by hand:
 *  - value tables: the monitor's fault codes and state names
 *    (ig_monitor_fault_name / ig_monitor_state_name over their ranges), the
 *    stop categories, body regions, limiting points, payload status, why
 *    START_UP waits (ig_monitor_startup_reason_name), configuration result,
 *    the CiA 301 NMT states;
 *  - cycle times in ms at the default rate (ig_app_config_default at the
 *    binary's default --rate): the cycle, diagnostics, heartbeat, and the
 *    drives' producer heartbeat time of the gateway defaults.
 * Host tool (stdio). No arguments. */
#include <stdio.h>
#include <string.h>

#include "firmware/app/ig_app.h"
#include "firmware/monitor/ig_monitor.h"
#include "firmware/protocol/ig_cia402.h"
#include "firmware/protocol/ig_native.h"
#include "models/core/ig_body.h"
#include "models/rbd/ig_robot.h"

#define DEFAULT_RATE_HZ 1000u /* impactguard's default --rate (firmware/targets/linux/main_linux.c) */

static void pair(int *first, unsigned v, const char *name)
{
    printf("%s[%u, \"%s\"]", *first ? "" : ", ", v, name);
    *first = 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        printf("usage: ig-proto-dbcinfo (no arguments): the value tables and cycle times of the DBC, as JSON\n");
        return 0;
    }
    if (argc != 1) {
        fprintf(stderr, "usage: ig-proto-dbcinfo (no arguments)\n");
        return 2;
    }
    static ig_app_config cfg;
    const ig_robot_desc *robot = ig_robot_find("panda");
    if ((robot == NULL) || (ig_app_config_default(&cfg, robot, IG_APP_PROFILE_NATIVE, DEFAULT_RATE_HZ) != IG_OK)) {
        fprintf(stderr, "ig-proto-dbcinfo: no default configuration\n");
        return 1;
    }
    int first = 1;
    printf("{\n\"FaultCode\": [");
    for (unsigned f = 0; f < 256u; f++) {
        const char *n = ig_monitor_fault_name((ig_monitor_fault)f);
        if (strcmp(n, "unknown") != 0) {
            pair(&first, f, n);
        }
    }
    printf("],\n\"State\": [");
    first = 1;
    for (unsigned s = 0; s < (unsigned)IG_MONITOR_STATE_COUNT; s++) {
        pair(&first, s, ig_monitor_state_name((ig_monitor_state_id)s));
    }
    printf("],\n\"StopCategory\": [");
    first = 1;
    pair(&first, IG_MONITOR_STOP_NONE, "none");
    pair(&first, IG_MONITOR_STOP_CAT0, "cat0");
    pair(&first, IG_MONITOR_STOP_CAT1, "cat1");
    printf("],\n\"LimitingRegion\": [");
    first = 1;
    for (unsigned r = 0; r < (unsigned)IG_REGION_COUNT; r++) { /* the one vocabulary, models/core/ig_body.h */
        pair(&first, r, ig_region_name((int32_t)r));
    }
    pair(&first, 15u, "none"); /* the 4-bit field's "none" (ig_native.h) */
    printf("],\n\"LimitingPoint\": [");
    first = 1;
    for (unsigned p = 0; p < (unsigned)IG_MAX_POINTS; p++) {
        char b[16];
        snprintf(b, sizeof b, "point%u", p);
        pair(&first, p, b);
    }
    pair(&first, 15u, "none");
    printf("],\n\"PayloadStatus\": [");
    first = 1;
    pair(&first, IG_MONITOR_PAYLOAD_NONE, "none");
    pair(&first, IG_MONITOR_PAYLOAD_APPLIED, "applied");
    pair(&first, IG_MONITOR_PAYLOAD_REFUSED_MOVING, "refused_moving");
    pair(&first, IG_MONITOR_PAYLOAD_REFUSED_RANGE, "refused_range");
    printf("],\n\"WaitReason\": [");
    first = 1;
    for (unsigned w = 0; w <= IG_NATIVE_STARTUP_REASON_MAX; w++) {
        pair(&first, w, ig_monitor_startup_reason_name((ig_monitor_startup_reason)w));
    }
    printf("],\n\"ConfigResult\": [");
    first = 1;
    pair(&first, IG_NATIVE_CFG_NONE, "none");
    pair(&first, IG_NATIVE_CFG_APPLIED, "applied");
    pair(&first, IG_NATIVE_CFG_REFUSED_MOVING, "refused_moving");
    pair(&first, IG_NATIVE_CFG_REFUSED_RANGE, "refused_range");
    printf("],\n\"NmtState\": [");
    first = 1;
    pair(&first, IG_CIA402_NMT_BOOTUP, "boot_up");
    pair(&first, IG_CIA402_NMT_STOPPED, "stopped");
    pair(&first, IG_CIA402_NMT_OPERATIONAL, "operational");
    pair(&first, IG_CIA402_NMT_PREOPERATIONAL, "pre_operational");
    printf("],\n");
    const unsigned cycle_ms = cfg.cycle_us / 1000u;
    printf("\"rate_hz\": %u,\n\"cycle_ms\": %u,\n\"diag_ms\": %u,\n\"heartbeat_ms\": %u,\n"
           "\"drive_heartbeat_ms\": %u,\n\"sync_id\": %u,\n\"heartbeat_base\": %u,\n\"tpdo1_base\": %u,\n"
           "\"rpdo1_base\": %u,\n\"tpdo2_base\": %u,\n\"rpdo2_base\": %u\n}\n",
           DEFAULT_RATE_HZ, cycle_ms, cycle_ms * cfg.diag_every_n_cycles, cycle_ms * cfg.heartbeat_every_n_cycles,
           (unsigned)IG_CIA402_HEARTBEAT_PRODUCER_MS_DEFAULT, (unsigned)IG_CIA402_SYNC_ID_DEFAULT,
           (unsigned)IG_CIA402_HEARTBEAT_BASE, (unsigned)IG_CIA402_TPDO1_BASE, (unsigned)IG_CIA402_RPDO1_BASE,
           (unsigned)IG_CIA402_TPDO2_BASE, (unsigned)IG_CIA402_RPDO2_BASE);
    return 0;
}

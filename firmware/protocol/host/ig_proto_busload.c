/* ig-proto-busload: the bus-load tables of the docs, computed by the code
 * the binary uses (ig_app_config_default + ig_app_bus_load, the figure
 * ig_app_init refuses above 70 %), so docs and binary cannot drift.
 *   ig-proto-busload              the table of docs/protocol.md
 *   ig-proto-busload --examples   the example block of docs/configuration.md
 * Host tool (stdio). */
#include <stdio.h>
#include <string.h>

#include "firmware/app/ig_app.h"
#include "firmware/protocol/ig_busload.h"
#include "models/rbd/ig_robot.h"

typedef enum { MODE_NATIVE, MODE_CIA402, MODE_GATEWAY } mode;

typedef struct {
    const char *name;
    uint32_t nominal_bps;
    uint32_t data_bps; /* 0 = classic */
} bus_row;

static const bus_row k_buses[] = {
    {"classic 500 kbit/s", 500000u, 0u},
    {"classic 1 Mbit/s", 1000000u, 0u},
    {"CAN FD 1/5 Mbit/s", 1000000u, 5000000u},
    {"CAN FD 500k/2 Mbit/s", 500000u, 2000000u},
};
static const unsigned k_rates[] = {250u, 500u, 1000u};
/* the shipped arms of the registry (the test arms are not products) */
static const char *const k_robots[] = {"panda", "ur5e", "iiwa14"};

/* The binary's configuration for robot/mode/rate on bus b, without a file. */
static int load_of(const ig_robot_desc *robot, mode m, unsigned rate, const bus_row *b, ig_app_bus_load_result *r)
{
    static ig_app_config cfg; /* large: static storage */
    if (ig_app_config_default(&cfg, robot, (m == MODE_NATIVE) ? IG_APP_PROFILE_NATIVE : IG_APP_PROFILE_CIA402,
                              rate) != IG_OK) {
        return -1;
    }
    cfg.bus.nominal_bps = b->nominal_bps;
    cfg.bus.data_bps = b->data_bps;
    cfg.bus.fd = b->data_bps != 0u;
    if (m == MODE_GATEWAY) {
        cfg.cia402_gateway = true;
        ig_cia402_config_supervise(&cfg.cia402);
    }
    return (ig_app_bus_load(&cfg, r) == IG_OK) ? 0 : -1;
}

static const char *verdict(uint32_t ppm)
{
    return (ppm <= IG_BUSLOAD_GUIDELINE_PPM) ? "fits" : "**refused**";
}

static int table(mode m)
{
    int fail = 0;
    const size_t nb = (m == MODE_NATIVE) ? 4u : 2u; /* CiA 402: classic frames only */
    if (m == MODE_GATEWAY) {
        printf("| robot | joints | bus | 250 Hz ctl / drv | 500 Hz ctl / drv | 1000 Hz ctl / drv |\n"
               "|---|---|---|---|---|---|\n");
    } else {
        printf("| robot | joints | bus | 250 Hz | 500 Hz | 1000 Hz |\n|---|---|---|---|---|---|\n");
    }
    for (size_t k = 0; k < sizeof k_robots / sizeof k_robots[0]; k++) {
        const ig_robot_desc *robot = ig_robot_find(k_robots[k]);
        if (robot == NULL) {
            fail = 1;
            continue;
        }
        for (size_t b = 0; b < nb; b++) {
            printf("| %s | %u | %s |", robot->name, (unsigned)robot->n_joints, k_buses[b].name);
            for (size_t r = 0; r < sizeof k_rates / sizeof k_rates[0]; r++) {
                ig_app_bus_load_result res;
                if (load_of(robot, m, k_rates[r], &k_buses[b], &res) != 0) {
                    fail = 1;
                    printf(" error |");
                } else if (m == MODE_GATEWAY) {
                    printf(" %.1f %% / %.1f %% %s |", res.ctl.load_ppm / 1e4, res.drv.load_ppm / 1e4,
                           verdict(res.worst_ppm));
                } else {
                    printf(" %.1f %% (%u frames/s) %s |", res.worst_ppm / 1e4, res.ctl.frames_per_s,
                           verdict(res.worst_ppm));
                }
            }
            printf("\n");
        }
    }
    return fail;
}

static int protocol_tables(void)
{
    printf("Refused above %.0f %% (IG_BUSLOAD_GUIDELINE_PPM). Each robot with its default configuration "
           "(its monitored points, diagnostics every 10 cycles, heartbeats at 10 Hz), as `impactguard` "
           "computes it at start-up.\n\n",
           IG_BUSLOAD_GUIDELINE_PPM / 1e4);
    printf("Native profile (`--profile native`):\n\n");
    int fail = table(MODE_NATIVE);
    printf("\nCiA 402 on one bus (`--profile cia402 --can IF`: SYNC, TPDO2 and clamped RPDO2 per joint, the "
           "controller's native VEL_REQUEST groups, native STATUS, diagnostics, heartbeats):\n\n");
    fail |= table(MODE_CIA402);
    printf("\nCiA 402 gateway (`--can-controller IF1 --can-drives IF2`), controller segment / drive segment, "
           "each judged on its own (SYNC, RPDO2, RPDO1 controlword, TPDO2, TPDO1 statusword per joint, the "
           "drives' heartbeats every %u ms; the controller segment also carries the monitor's STATUS, "
           "diagnostics and heartbeat):\n\n",
           (unsigned)IG_CIA402_HEARTBEAT_PRODUCER_MS_DEFAULT);
    fail |= table(MODE_GATEWAY);
    return fail;
}

/* The sentence docs/configuration.md gives as its example. */
static int examples(void)
{
    const ig_robot_desc *panda = ig_robot_find("panda");
    const ig_robot_desc *ur5e = ig_robot_find("ur5e");
    ig_app_bus_load_result a, b, c, d;
    if ((panda == NULL) || (ur5e == NULL) || (load_of(panda, MODE_NATIVE, 1000u, &k_buses[1], &a) != 0) ||
        (load_of(panda, MODE_NATIVE, 1000u, &k_buses[2], &b) != 0) ||
        (load_of(ur5e, MODE_CIA402, 500u, &k_buses[1], &c) != 0) ||
        (load_of(ur5e, MODE_NATIVE, 250u, &k_buses[1], &d) != 0)) {
        return 1;
    }
    printf("For example (defaults, no configuration file): a 7-joint Panda at 1 kHz in the native profile "
           "loads a classic 1 Mbit/s bus to %.1f %% (%s; %u frames/s) but CAN FD 1/5 Mbit/s to %.1f %% (%s); "
           "a UR5e at its 500 Hz in the CiA 402 profile on classic 1 Mbit/s: %.1f %% (%s); the UR5e at 250 Hz, "
           "native, classic 1 Mbit/s: %.1f %% (%s). The limit is %.0f %%.\n",
           a.worst_ppm / 1e4, verdict(a.worst_ppm), a.ctl.frames_per_s, b.worst_ppm / 1e4, verdict(b.worst_ppm),
           c.worst_ppm / 1e4, verdict(c.worst_ppm), d.worst_ppm / 1e4, verdict(d.worst_ppm),
           IG_BUSLOAD_GUIDELINE_PPM / 1e4);
    return 0;
}

int main(int argc, char **argv)
{
    if ((argc == 2) && (strcmp(argv[1], "--examples") == 0)) {
        return examples();
    }
    if ((argc == 2) && ((strcmp(argv[1], "--help") == 0) || (strcmp(argv[1], "-h") == 0))) {
        printf("usage: ig-proto-busload [--examples]\n");
        return 0;
    }
    if (argc != 1) {
        fprintf(stderr, "usage: ig-proto-busload [--examples]\n");
        return 2;
    }
    return protocol_tables();
}

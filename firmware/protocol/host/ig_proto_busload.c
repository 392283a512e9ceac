/* ig-proto-busload: prints the worst-case bus-load table of docs/protocol.md
 * (markdown), computed by ig_busload for every supported cycle rate, joint
 * count and bus. Host tool (stdio). No arguments. */
#include <stdio.h>

#include "firmware/protocol/ig_busload.h"

typedef struct {
    const char *name;
    ig_busload_bus bus;
    int fd;
} bus_row;

static const char *verdict(const ig_busload_result *r)
{
    return r->within_guideline ? "fits" : "**over 70 %**";
}

int main(int argc, char **argv)
{
    (void)argv;
    if (argc != 1) {
        fprintf(stderr, "usage: ig-proto-busload (no arguments)\n");
        return 2;
    }
    const bus_row buses[] = {
        {"classic 500 kbit/s", {500000u, 0u}, 0},
        {"classic 1 Mbit/s", {1000000u, 0u}, 0},
        {"CAN FD 1/5 Mbit/s", {1000000u, 5000000u}, 1},
        {"CAN FD 500k/2 Mbit/s", {500000u, 2000000u}, 1},
    };
    const unsigned rates[] = {250u, 500u, 1000u};
    const unsigned joints[] = {6u, 7u};
    printf("Native profile (4 monitored points, diagnostics every 10 cycles, two heartbeats at 10 Hz):\n\n");
    printf("| bus | joints | 250 Hz | 500 Hz | 1000 Hz |\n|---|---|---|---|---|\n");
    int fail = 0;
    for (unsigned b = 0; b < sizeof buses / sizeof buses[0]; ++b) {
        for (unsigned j = 0; j < 2; ++j) {
            printf("| %s | %u |", buses[b].name, joints[j]);
            for (unsigned r = 0; r < 3; ++r) {
                ig_busload_native_config c = {buses[b].bus, buses[b].fd != 0, (uint8_t)joints[j], 4u, rates[r], 10u,
                                              (uint16_t)(rates[r] / 10u)};
                ig_busload_result res;
                if (ig_busload_native(&c, &res) != IG_OK) {
                    fail = 1;
                    printf(" error |");
                    continue;
                }
                printf(" %.1f %% (%u frames/s) %s |", res.load_ppm / 1e4, res.frames_per_s, verdict(&res));
            }
            printf("\n");
        }
    }
    printf("\nCiA 402 profile (SYNC + TPDO2 + RPDO2 per joint, native STATUS every cycle, two heartbeats at 10 Hz):\n\n");
    printf("| bus | joints | 250 Hz | 500 Hz | 1000 Hz |\n|---|---|---|---|---|\n");
    for (unsigned b = 0; b < 2; ++b) {
        for (unsigned j = 0; j < 2; ++j) {
            printf("| %s | %u |", buses[b].name, joints[j]);
            for (unsigned r = 0; r < 3; ++r) {
                ig_busload_cia402_config c = {buses[b].bus, (uint8_t)joints[j], rates[r], true, (uint16_t)(rates[r] / 10u)};
                ig_busload_result res;
                if (ig_busload_cia402(&c, &res) != IG_OK) {
                    fail = 1;
                    printf(" error |");
                    continue;
                }
                printf(" %.1f %% (%u frames/s) %s |", res.load_ppm / 1e4, res.frames_per_s, verdict(&res));
            }
            printf("\n");
        }
    }
    return fail;
}

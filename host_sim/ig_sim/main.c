/* ig-sim: the host's command line over the models and the monitor.
 * A thin dispatcher; each subcommand is in its own cmd_*.c. */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "host_sim/common/ig_cli_args.h"

#include <stdio.h>
#include <string.h>

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} subcommand;

static const subcommand k_subcommands[] = {
    {"collide", ig_sim_cmd_collide, "one robot-human collision with the paper's model; injury indices"},
    {"table", ig_sim_cmd_table, "the paper's Table VII-X layout for one body part"},
    {"iso", ig_sim_cmd_iso, "ISO/TS 15066 Annex A speed limits for a body region"},
    {"map", ig_sim_cmd_map, "generate the firmware's speed-limit tables (models/generated)"},
    {"reflect", ig_sim_cmd_reflect, "reflected mass of a monitored point of a shipped robot"},
    {"urdf2c", ig_sim_cmd_urdf2c, "convert a URDF into a C robot description"},
    {"limit", ig_sim_cmd_limit, "run one monitor step on the host and print its decisions"},
    {"validate", ig_sim_cmd_validate, "the model against every published cell of the paper; covering check of U"},
};

static void usage(FILE *out)
{
    fprintf(out, "usage: ig-sim COMMAND [options]   (ig-sim COMMAND --help for its options)\n\ncommands:\n");
    for (size_t i = 0; i < sizeof k_subcommands / sizeof k_subcommands[0]; i++) {
        fprintf(out, "  %-8s %s\n", k_subcommands[i].name, k_subcommands[i].summary);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if ((strcmp(argv[1], "--help") == 0) || (strcmp(argv[1], "-h") == 0)) {
        usage(stdout);
        return 0;
    }
    char err[256];
    static const char *const repeatable[] = {"--point", NULL}; /* urdf2c: one per monitored point */
    if (!ig_args_check_repeats(argc - 1, argv + 1, 1, "ig-sim", repeatable, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    for (size_t i = 0; i < sizeof k_subcommands / sizeof k_subcommands[0]; i++) {
        if (strcmp(argv[1], k_subcommands[i].name) == 0) {
            return k_subcommands[i].run(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "ig-sim: unknown command '%s' (accepted: collide, table, iso, map, reflect, urdf2c, limit, validate)\n",
            argv[1]);
    return 2;
}

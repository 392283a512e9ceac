/* ig-sim limit: placeholder until firmware/monitor provides it (replace this file). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include <stdio.h>

int ig_sim_cmd_limit(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "ig-sim limit: not built yet\n");
    return 2;
}

/* ig-sim map: placeholder until models/safety_map provides it (replace this file). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include <stdio.h>

int ig_sim_cmd_map(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "ig-sim map: not built yet\n");
    return 2;
}

/* ig-sim collide: placeholder until models/collision provides it (replace this file). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include <stdio.h>

int ig_sim_cmd_collide(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "ig-sim collide: not built yet\n");
    return 2;
}

/* ig-sim reflect: placeholder until models/rbd provides it (replace this file). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include <stdio.h>

int ig_sim_cmd_reflect(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "ig-sim reflect: not built yet\n");
    return 2;
}

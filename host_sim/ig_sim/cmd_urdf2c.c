/* ig-sim urdf2c: placeholder until models/urdf provides it (replace this file). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include <stdio.h>

int ig_sim_cmd_urdf2c(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "ig-sim urdf2c: not built yet\n");
    return 2;
}

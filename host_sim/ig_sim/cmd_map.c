/* ig-sim map [--out DIR] [--threads N] [--quiet]: generate the firmware's
 * speed-limit tables (models/generated/ig_safety_map_data.c) from the
 * paper's collision model. The same code as build/ig-mapgen
 * (models/safety_map/ig_safety_map_gen_collision.c). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "models/safety_map/ig_safety_map_gen_collision.h"

int ig_sim_cmd_map(int argc, char **argv)
{
    return ig_safety_map_gen_cli("ig-sim map", argc, argv);
}

/* build/ig-mapgen: the safety-map generator as a stand-alone program. It
 * links libig.a only (not the generated tables), so the Makefile can build
 * it before models/generated/ig_safety_map_data.c exists or while that file
 * is out of date, and regenerate the file with it. Same code as
 * `ig-sim map`. */
#include "models/safety_map/ig_safety_map_gen_collision.h"

int main(int argc, char **argv)
{
    return ig_safety_map_gen_cli("ig-mapgen", argc, argv);
}

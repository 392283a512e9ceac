/* ig_safety_map_gen_collision: the generator wired to the paper's collision
 * model (models/collision), and the command line shared by `ig-sim map`
 * and build/ig-mapgen. Host only. */
#ifndef IG_SAFETY_MAP_GEN_COLLISION_H
#define IG_SAFETY_MAP_GEN_COLLISION_H

#include <stddef.h>

#include "models/collision/ig_collision.h"
#include "models/safety_map/ig_safety_map_gen.h"

/* Holds what an ig_map_model over the collision model points to. */
typedef struct {
    ig_collision_params params;
    char model_id[160];
    char description[4096];
} ig_map_collision_ctx;

/* Fills *ctx from params (NULL: ig_collision_params_default) and *model
 * with callbacks into ig_collision_simulate / ig_collision_max_safe_speed.
 * The model id names IG_COLLISION_MODEL_VERSION and a digest of the
 * parameter listing; the description lists every parameter.
 * IG_E_ARG for NULL, or the parameters' validation error. */
ig_status ig_map_model_from_collision(ig_map_collision_ctx *ctx, const ig_collision_params *params_or_NULL,
                                      ig_map_model *model);

/* The command line: PROG [--out DIR] [--threads N] [--quiet] [--help].
 * Generates the map from the default parameters and writes
 * DIR/ig_safety_map_data.c (default DIR: models/generated). Prints the
 * grid, the flash size, the generation statistics and the time on stdout
 * (not with --quiet). Returns 0 on success, 1 if generation fails its
 * checks or the file cannot be written, 2 for bad arguments (one line on
 * stderr naming the argument and its accepted range). */
int ig_safety_map_gen_cli(const char *prog, int argc, char **argv);

#endif

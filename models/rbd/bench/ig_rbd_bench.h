/* ig_rbd_bench: a freestanding workload of full reflected-mass evaluations,
 * shared by the host benchmark (models/rbd/bench/bench_rbd.c) and any
 * target image that counts cycles or instructions (e.g. under qemu).
 *
 * One "full evaluation" is what the monitor does per cycle for one arm:
 * ig_rbd_update (FK, Jacobians of every monitored point, mass matrix,
 * Cholesky, Lambda_v^-1), then for every monitored point its velocity
 * J_v dq and the reflected mass along that velocity. */
#ifndef IG_RBD_BENCH_H
#define IG_RBD_BENCH_H

#include "models/rbd/ig_rbd.h"

#include <stdint.h>

/* Configurations in a fixed list (deterministic, inside the limits). */
#define IG_RBD_BENCH_CONFIGS 16u

typedef struct {
    float q_f[IG_RBD_BENCH_CONFIGS][IG_MAX_JOINTS];
    float dq_f[IG_RBD_BENCH_CONFIGS][IG_MAX_JOINTS];
    double q_d[IG_RBD_BENCH_CONFIGS][IG_MAX_JOINTS];
    double dq_d[IG_RBD_BENCH_CONFIGS][IG_MAX_JOINTS];
} ig_rbd_bench_configs;

/* Fills c with IG_RBD_BENCH_CONFIGS configurations of robot d, spread
 * uniformly (fixed pseudo-random sequence) over the middle 90 % of each
 * joint's range, and joint speeds within +-vel_max/2. d must be valid. */
void ig_rbd_bench_make_configs(const ig_robot_desc *d, ig_rbd_bench_configs *c);

/* Runs n_evals full evaluations, cycling through the configurations, and
 * returns the sum of all reflected masses (a checksum that also keeps the
 * work from being optimised away). Returns a negative value if an update
 * failed. */
float ig_rbd_bench_run_f(const ig_rbd_model_f *m, const ig_rbd_bench_configs *c, uint32_t n_evals,
                         ig_rbd_state_f *scratch);
double ig_rbd_bench_run_d(const ig_rbd_model_d *m, const ig_rbd_bench_configs *c, uint32_t n_evals,
                          ig_rbd_state_d *scratch);

#endif

/* The configuration list of ig_rbd_bench (freestanding, one precision). */
#include "models/rbd/bench/ig_rbd_bench.h"

#include <stdint.h>

/* A fixed 32-bit LCG (Numerical Recipes constants); only needs to be
 * deterministic and spread the configurations over the range. */
static double next_unit(uint32_t *state)
{
    *state = (*state * 1664525u) + 1013904223u;
    return (double)(*state >> 8) / 16777216.0;
}

void ig_rbd_bench_make_configs(const ig_robot_desc *d, ig_rbd_bench_configs *c)
{
    uint32_t state = 12345u;
    for (uint32_t k = 0u; k < IG_RBD_BENCH_CONFIGS; k++) {
        for (uint32_t i = 0u; i < (uint32_t)IG_MAX_JOINTS; i++) {
            double q = 0.0;
            double dq = 0.0;
            if (i < (uint32_t)d->n_joints) {
                const ig_joint_desc *j = &d->joints[i];
                double span = j->pos_max - j->pos_min;
                q = j->pos_min + (span * (0.05 + (0.9 * next_unit(&state))));
                dq = j->vel_max * (next_unit(&state) - 0.5);
            }
            c->q_d[k][i] = q;
            c->dq_d[k][i] = dq;
            c->q_f[k][i] = (float)q;
            c->dq_f[k][i] = (float)dq;
        }
    }
}

/* Vectors of models/rbd (float): for every shipped robot description and a
 * fixed set of configurations within the joint limits: the status of
 * ig_rbd_update_f, every monitored point's position, the mass matrix, the
 * reflected mass along a direction and the worst reflected mass. Built only
 * when models/rbd is part of the build (tests/target/module.mk). */
#include "models/rbd/ig_rbd.h"
#include "models/rbd/ig_robot.h"
#include "tests/target/ig_vec.h"

#include <stddef.h>
#include <stdint.h>

#define IG_VEC_RBD_CONFIGS 20u

static ig_rbd_model_f vec_model;
static ig_rbd_state_f vec_state;

void ig_vec_rbd(void)
{
    ig_vec_rng r = {777u};
    size_t n_robots = ig_robot_count();
    if (n_robots > 16u) {
        n_robots = 16u;
    }
    for (size_t ri = 0u; ri < n_robots; ri++) {
        const ig_robot_desc *d = ig_robot_at(ri);
        uint32_t base = (uint32_t)ri * 1000u;
        ig_status st = ig_rbd_model_init_f(&vec_model, d);
        ig_vec_u32("rbd_init", base, (uint32_t)st);
        if ((st != IG_OK) || (d == NULL)) {
            continue;
        }
        for (uint32_t c = 0u; c < IG_VEC_RBD_CONFIGS; c++) {
            float q[IG_MAX_JOINTS] = {0.0f};
            for (uint32_t j = 0u; (j < d->n_joints) && (j < IG_MAX_JOINTS); j++) {
                q[j] = ig_vec_rng_range(&r, (float)d->joints[j].pos_min, (float)d->joints[j].pos_max);
            }
            uint32_t idx = base + c;
            st = ig_rbd_update_f(&vec_model, q, &vec_state);
            ig_vec_u32("rbd_update", idx, (uint32_t)st);
            if (st != IG_OK) {
                continue;
            }
            for (uint32_t i = 0u; (i < d->n_joints) && (i < IG_MAX_JOINTS); i++) {
                for (uint32_t k = 0u; k <= i; k++) {
                    ig_vec_f32("rbd_mass_matrix", (idx * 64u) + (i * 8u) + k, vec_state.mass_matrix[i][k]);
                }
            }
            for (uint8_t p = 0u; (p < d->n_points) && (p < IG_MAX_POINTS); p++) {
                float u[3];
                u[0] = ig_vec_rng_range(&r, -1.0f, 1.0f);
                u[1] = ig_vec_rng_range(&r, -1.0f, 1.0f);
                u[2] = ig_vec_rng_range(&r, -1.0f, 1.0f);
                uint32_t pi = (idx * 4u) + p;
                for (uint32_t k = 0u; k < 3u; k++) {
                    ig_vec_f32("rbd_point_pos", (pi * 3u) + k, vec_state.point_pos_m[p][k]);
                }
                ig_vec_f32("rbd_reflected_mass", pi, ig_rbd_reflected_mass_along_f(&vec_state, p, u));
                ig_vec_f32("rbd_worst_mass", pi, ig_rbd_worst_reflected_mass_f(&vec_state, p));
            }
        }
    }
}

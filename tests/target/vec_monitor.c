/* Vectors of firmware/monitor: ig_monitor_run_vectors (the monitor's own
 * fixed list of IG_MONITOR_VECTOR_COUNT steps of its default configuration)
 * for every shipped robot: the checksum over every output bit it defines,
 * and alpha of each step. Built only when firmware/monitor is part of the
 * build (tests/target/module.mk). */
#include "firmware/monitor/ig_monitor.h"
#include "models/rbd/ig_robot.h"
#include "tests/target/ig_vec.h"

#include <stddef.h>
#include <stdint.h>

void ig_vec_monitor(void)
{
    size_t n_robots = ig_robot_count();
    if (n_robots > 16u) {
        n_robots = 16u;
    }
    for (size_t ri = 0u; ri < n_robots; ri++) {
        float alpha[IG_MONITOR_VECTOR_COUNT];
        for (uint32_t k = 0u; k < IG_MONITOR_VECTOR_COUNT; k++) {
            alpha[k] = -1.0f;
        }
        uint32_t sum = ig_monitor_run_vectors(ig_robot_at(ri), alpha);
        ig_vec_u32("monitor_checksum", (uint32_t)ri, sum);
        for (uint32_t k = 0u; k < IG_MONITOR_VECTOR_COUNT; k++) {
            ig_vec_f32("monitor_alpha", ((uint32_t)ri * 100u) + k, alpha[k]);
        }
    }
}

/* The templated part of ig_rbd_bench (FS_REAL_SRCS): one precision per
 * compilation. */
#include "models/rbd/bench/ig_rbd_bench.h"

#include "models/core/ig_real.h"

#include <stddef.h>
#include <stdint.h>

#if defined(IG_REAL_DOUBLE)
#define BENCH_Q(c, k) ((c)->q_d[(k)])
#define BENCH_DQ(c, k) ((c)->dq_d[(k)])
#else
#define BENCH_Q(c, k) ((c)->q_f[(k)])
#define BENCH_DQ(c, k) ((c)->dq_f[(k)])
#endif

ig_real IG_SFX(ig_rbd_bench_run)(const IG_SFX(ig_rbd_model) *m, const ig_rbd_bench_configs *c, uint32_t n_evals,
                                 IG_SFX(ig_rbd_state) *scratch)
{
    ig_real sum = IG_R(0.0);
    if ((m == NULL) || (c == NULL) || (scratch == NULL)) {
        return IG_R(-1.0);
    }
    for (uint32_t e = 0u; e < n_evals; e++) {
        const uint32_t k = e % IG_RBD_BENCH_CONFIGS;
        if (IG_SFX(ig_rbd_update)(m, BENCH_Q(c, k), scratch) != IG_OK) {
            return IG_R(-1.0);
        }
        for (uint32_t p = 0u; p < (uint32_t)m->n_points; p++) {
            ig_real v[3];
            IG_SFX(ig_rbd_point_velocity)(scratch, (uint8_t)p, BENCH_DQ(c, k), v);
            sum += IG_SFX(ig_rbd_reflected_mass_along)(scratch, (uint8_t)p, v);
        }
    }
    return sum;
}

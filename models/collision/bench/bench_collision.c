/* bench_collision: time per collision simulation, per part and contact
 * case (67 kg, averaged over 0.5-2.0 m/s). Prints
 * "bench: collision_sim_<part>_<free|clamped>_us VALUE us". */
#include "models/collision/ig_collision.h"

#include <stdio.h>
#include <time.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
    static const double speeds[4] = {0.5, 1.0, 1.5, 2.0};
    ig_collision_params p;
    ig_collision_params_default(&p);
    double worst = 0.0;
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            const int reps = 5;
            double t0 = now_s();
            for (int r = 0; r < reps; r++) {
                for (int k = 0; k < 4; k++) {
                    ig_injury_indices out;
                    if (ig_collision_simulate(&p, (ig_region)s, 67.0, speeds[k], (ig_contact_case)c, &out, NULL) !=
                        IG_OK) {
                        fprintf(stderr, "bench_collision: simulation failed\n");
                        return 1;
                    }
                }
            }
            double us = (now_s() - t0) / (double)(reps * 4) * 1e6;
            worst = (us > worst) ? us : worst;
            printf("bench: collision_sim_%s_%s_us %.0f us\n", ig_collision_site_name((ig_region)s),
                   (c == 0) ? "free" : "clamped", us);
        }
    }
    printf("bench: collision_sim_worst_us %.0f us\n", worst);
    return 0;
}

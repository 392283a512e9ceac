/* bench_collision: time per collision simulation, per part and contact
 * case (67 kg, the mean over 0.5, 1.0, 1.5 and 2.0 m/s). Each figure is the
 * median over 11 batches of those 4 runs (wall clock): one simulation takes
 * 0.1-0.4 ms, less than a scheduler time slice, so on the shared 2-core
 * machine a single preemption would otherwise double a batch. Also prints
 * each case's fixed step. Prints
 *   "bench: collision_sim_<part>_<free|clamped>_us VALUE us"
 *   "bench: collision_sim_worst_us VALUE us"
 *   "bench: collision_step_<part>_<free|clamped>_us VALUE us". */
#include "models/collision/ig_collision.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define N_BATCH 11

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    static const double speeds[4] = {0.5, 1.0, 1.5, 2.0};
    ig_collision_params p;
    ig_collision_params_default(&p);
    double worst = 0.0;
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            double batch_us[N_BATCH];
            for (int b = -1; b < N_BATCH; b++) { /* b = -1: warm-up, not counted */
                double t0 = now_s();
                for (int k = 0; k < 4; k++) {
                    ig_injury_indices out;
                    if (ig_collision_simulate(&p, (ig_region)s, 67.0, speeds[k], (ig_contact_case)c, &out, NULL) !=
                        IG_OK) {
                        fprintf(stderr, "bench_collision: simulation failed\n");
                        return 1;
                    }
                }
                if (b >= 0) {
                    batch_us[b] = (now_s() - t0) / 4.0 * 1e6;
                }
            }
            qsort(batch_us, N_BATCH, sizeof batch_us[0], cmp_double);
            double us = batch_us[N_BATCH / 2];
            worst = (us > worst) ? us : worst;
            printf("bench: collision_sim_%s_%s_us %.0f us\n", ig_collision_site_name((ig_region)s),
                   (c == 0) ? "free" : "clamped", us);
        }
    }
    printf("bench: collision_sim_worst_us %.0f us\n", worst);
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            double h = 0.0;
            if (ig_collision_step_s(&p, (ig_region)s, 67.0, (ig_contact_case)c, &h) != IG_OK) {
                fprintf(stderr, "bench_collision: no step\n");
                return 1;
            }
            printf("bench: collision_step_%s_%s_us %.1f us\n", ig_collision_site_name((ig_region)s),
                   (c == 0) ? "free" : "clamped", h * 1e6);
        }
    }
    return 0;
}

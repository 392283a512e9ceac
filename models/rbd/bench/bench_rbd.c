/* bench_rbd: host timing of one full reflected-mass evaluation
 * (models/rbd/bench/ig_rbd_bench.h) per shipped robot, float and double.
 *
 *   build/bench_rbd                      prints "bench: rbd_eval_ROBOT_{f,d}_ns VALUE ns"
 *   build/bench_rbd --robot R --prec f|d --iters N
 *                                        runs N evaluations once, no timing
 *                                        (for valgrind --tool=callgrind)
 * Timing: the best of 60 runs of 10,000 evaluations each (about 10 ms per
 * run; the minimum is the run least disturbed by the other processes on
 * a shared machine, so it estimates the undisturbed cost). */
#include "models/rbd/bench/ig_rbd_bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static volatile double g_sink;

static int run_once(const ig_robot_desc *d, char prec, unsigned long iters)
{
    static ig_rbd_bench_configs c;
    ig_rbd_bench_make_configs(d, &c);
    if (prec == 'f') {
        ig_rbd_model_f m;
        ig_rbd_state_f s;
        if (ig_rbd_model_init_f(&m, d) != IG_OK) {
            return 1;
        }
        g_sink = (double)ig_rbd_bench_run_f(&m, &c, (uint32_t)iters, &s);
    } else {
        ig_rbd_model_d m;
        ig_rbd_state_d s;
        if (ig_rbd_model_init_d(&m, d) != IG_OK) {
            return 1;
        }
        g_sink = ig_rbd_bench_run_d(&m, &c, (uint32_t)iters, &s);
    }
    return (g_sink < 0.0) ? 1 : 0;
}

static double time_ns(const ig_robot_desc *d, char prec)
{
    const unsigned long iters = 10000ul;
    double best = 1e30;
    for (int rep = 0; rep < 60; rep++) {
        double t0 = now_s();
        if (run_once(d, prec, iters) != 0) {
            return -1.0;
        }
        double t = (now_s() - t0) / (double)iters * 1e9;
        if (t < best) {
            best = t;
        }
    }
    return best;
}

int main(int argc, char **argv)
{
    const char *robot = NULL;
    char prec = 'f';
    unsigned long iters = 0;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--robot") == 0) {
            robot = argv[i + 1];
        } else if (strcmp(argv[i], "--prec") == 0) {
            prec = argv[i + 1][0];
        } else if (strcmp(argv[i], "--iters") == 0) {
            iters = strtoul(argv[i + 1], NULL, 10);
        } else {
            fprintf(stderr, "bench_rbd: unknown option '%s'\n", argv[i]);
            return 2;
        }
    }
    if (robot != NULL) {
        const ig_robot_desc *d = ig_robot_find(robot);
        if ((d == NULL) || ((prec != 'f') && (prec != 'd')) || (iters == 0)) {
            fprintf(stderr, "bench_rbd: need --robot NAME --prec f|d --iters N>0\n");
            return 2;
        }
        return run_once(d, prec, iters);
    }
    static const char *const robots[] = {"panda", "panda_hand", "iiwa14", "ur5e"};
    for (size_t r = 0; r < sizeof robots / sizeof robots[0]; r++) {
        const ig_robot_desc *d = ig_robot_find(robots[r]);
        for (int p = 0; p < 2; p++) {
            char pc = (p == 0) ? 'f' : 'd';
            double ns = time_ns(d, pc);
            if (ns < 0.0) {
                fprintf(stderr, "bench_rbd: %s failed\n", robots[r]);
                return 1;
            }
            printf("bench: rbd_eval_%s_%c_ns %.1f ns\n", robots[r], pc, ns);
        }
    }
    return 0;
}

/* ig_tick_bench: wake-up lateness of the Linux HAL's fixed-rate tick
 * (clock_nanosleep on absolute CLOCK_MONOTONIC deadlines), no CAN needed.
 *   ig_tick_bench [--rate HZ] [--cycles N]
 * Prints "bench: NAME VALUE UNIT" lines for `make bench` (host code). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hal/linux/ig_hal_linux.h"

static int cmp_u64(const void *a, const void *b)
{
    const uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    unsigned rate = 1000, cycles = 2000;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--rate")) {
            rate = (unsigned)atoi(argv[i + 1]);
        } else if (!strcmp(argv[i], "--cycles")) {
            cycles = (unsigned)atoi(argv[i + 1]);
        }
    }
    if (rate < 10 || rate > 10000 || cycles < 10 || cycles > 1000000) {
        fprintf(stderr, "ig_tick_bench: --rate 10..10000 --cycles 10..1000000\n");
        return 2;
    }
    /* the tick ops use only the clock: an unopened backend is enough */
    static ig_hal_linux lx;
    memset(&lx, 0, sizeof lx);
    lx.fd = -1;
    ig_hal hal = ig_hal_linux_hal(&lx);
    uint64_t *late = calloc(cycles, sizeof *late);
    if (late == NULL || ig_hal_tick_start(&hal, 1000000u / rate) != IG_OK) {
        return 1;
    }
    ig_hal_tick t;
    memset(&t, 0, sizeof t);
    for (unsigned c = 0; c < cycles; c++) {
        (void)ig_hal_tick_wait(&hal, &t);
        late[c] = (t.woke_us > t.deadline_us) ? t.woke_us - t.deadline_us : 0;
    }
    qsort(late, cycles, sizeof *late, cmp_u64);
    printf("bench: hal_linux_tick_%uhz_lateness_median %llu us\n", rate, (unsigned long long)late[cycles / 2]);
    printf("bench: hal_linux_tick_%uhz_lateness_p99 %llu us\n", rate, (unsigned long long)late[(cycles * 99) / 100]);
    printf("bench: hal_linux_tick_%uhz_lateness_max %llu us\n", rate, (unsigned long long)late[cycles - 1]);
    printf("bench: hal_linux_tick_%uhz_overruns %u count\n", rate, t.overruns_total);
    free(late);
    return 0;
}

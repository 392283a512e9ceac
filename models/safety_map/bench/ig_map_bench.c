/* build/ig-map-bench: `make bench` figures of the safety map.
 *   bench: map_regenerate_s VALUE s   the whole map from the collision
 *                                     model (2 threads), into a temp dir
 *   bench: map_lookup_ns VALUE ns     one ig_safety_map_allowed_speed call
 *                                     (the monitor's per-point lookup) on the
 *                                     compiled-in map (host, -O2)
 *   bench: map_force_upper_ns VALUE ns  one ig_safety_map_force_upper call
 * `--lookup-only` skips the regeneration. */
#include "models/safety_map/ig_safety_map.h"
#include "models/safety_map/ig_safety_map_gen_collision.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_regenerate(void)
{
    char dir[] = "/tmp/ig_map_bench_XXXXXX";
    if (mkdtemp(dir) == NULL) {
        fprintf(stderr, "ig-map-bench: cannot create a temporary directory\n");
        return 1;
    }
    char *args[] = {"ig-map-bench", "--quiet", "--out", dir, NULL};
    double t0 = now_s();
    int rc = ig_safety_map_gen_cli("ig-map-bench", 4, args);
    double t1 = now_s();
    char path[128];
    (void)snprintf(path, sizeof path, "%s/%s", dir, IG_SAFETY_MAP_DATA_FILE);
    (void)remove(path);
    (void)rmdir(dir);
    if (rc != 0) {
        return 1;
    }
    printf("bench: map_regenerate_s %.2f s\n", t1 - t0);
    return 0;
}

static int bench_lookup(void)
{
    const ig_safety_map *m = ig_safety_map_default();
    if (ig_safety_map_validate(m) != IG_OK) {
        fprintf(stderr, "ig-map-bench: the compiled-in map does not validate\n");
        return 1;
    }
    enum { N = 2000000 };
    /* inputs prepared up front so the loop times the lookups only */
    static float masses[1024];
    static float speeds[1024];
    uint32_t x = 12345u;
    for (int i = 0; i < 1024; i++) {
        x = x * 1664525u + 1013904223u;
        masses[i] = 0.3f + (float)(x >> 8) * (250.0f / 16777216.0f);
        x = x * 1664525u + 1013904223u;
        speeds[i] = (float)(x >> 8) * (3.0f / 16777216.0f);
    }
    volatile float sink = 0.0f;
    double t0 = now_s();
    for (int i = 0; i < N; i++) {
        int k = i & 1023;
        ig_region r = (ig_region)(i & 3);
        ig_contact_case c = (ig_contact_case)((i >> 2) & 1);
        sink = sink + ig_safety_map_allowed_speed(m, r, c, masses[k], 340.0f, 22.0f);
    }
    double t1 = now_s();
    for (int i = 0; i < N; i++) {
        int k = i & 1023;
        ig_region r = (ig_region)(i & 3);
        ig_contact_case c = (ig_contact_case)((i >> 2) & 1);
        sink = sink + ig_safety_map_force_upper(m, r, c, masses[k], speeds[k]) * 1e-9f;
    }
    double t2 = now_s();
    (void)sink;
    printf("bench: map_lookup_ns %.1f ns\n", (t1 - t0) * 1e9 / (double)N);
    printf("bench: map_force_upper_ns %.1f ns\n", (t2 - t1) * 1e9 / (double)N);
    return 0;
}

int main(int argc, char **argv)
{
    bool lookup_only = (argc > 1) && (strcmp(argv[1], "--lookup-only") == 0);
    int rc = bench_lookup();
    if ((rc == 0) && !lookup_only) {
        rc = bench_regenerate();
    }
    return rc;
}

/* Regeneration of the checked-in safety map is byte-identical: runs
 * build/ig-mapgen (the generator, built by `make`) into a fresh temporary
 * directory and compares its output with models/generated/ig_safety_map_data.c
 * byte for byte. Also checks that the compiled-in map is the checked-in one
 * (same CRC as the file states) and validates. Run from the repository
 * root (as `make test` does). Takes as long as one regeneration
 * (make bench: map_regenerate_s). */
#include "models/safety_map/ig_safety_map.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#define CHECKED_IN "models/generated/ig_safety_map_data.c"

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 1u << 20;
    char *buf = malloc(cap);
    size_t n = 0u;
    while (buf != NULL) {
        size_t got = fread(buf + n, 1u, cap - n, f);
        n += got;
        if (n < cap) {
            break;
        }
        cap *= 2u;
        char *bigger = realloc(buf, cap);
        if (bigger == NULL) {
            free(buf);
            buf = NULL;
        }
        buf = bigger;
    }
    (void)fclose(f);
    *len = n;
    return buf;
}

static void test_regeneration_is_byte_identical(void)
{
    IG_CHECK_MSG(access("build/ig-mapgen", X_OK) == 0, "build/ig-mapgen exists (make builds it)");
    char dir[] = "/tmp/ig_mapgen_regen_XXXXXX";
    IG_CHECK(mkdtemp(dir) != NULL);
    char cmd[256];
    (void)snprintf(cmd, sizeof cmd, "build/ig-mapgen --quiet --out %s", dir);
    int rc = system(cmd);
    IG_CHECK(WIFEXITED(rc) && (WEXITSTATUS(rc) == 0));
    char fresh[256];
    (void)snprintf(fresh, sizeof fresh, "%s/ig_safety_map_data.c", dir);
    size_t na = 0u;
    size_t nb = 0u;
    char *a = read_all(CHECKED_IN, &na);
    char *b = read_all(fresh, &nb);
    IG_CHECK(a != NULL);
    IG_CHECK(b != NULL);
    if ((a != NULL) && (b != NULL)) {
        IG_CHECK_EQ_U(na, nb);
        size_t first = 0u;
        while ((first < na) && (first < nb) && (a[first] == b[first])) {
            first++;
        }
        if ((first < na) || (first < nb)) {
            printf("  first difference at byte %zu (checked-in %zu bytes, regenerated %zu)\n", first, na, nb);
        }
        IG_CHECK((na == nb) && (memcmp(a, b, na) == 0));
        /* the binary carries the same table as the file */
        char crc[32];
        (void)snprintf(crc, sizeof crc, ".crc32 = 0x%08Xu", (unsigned)ig_safety_map_default()->crc32);
        IG_CHECK(strstr(a, crc) != NULL);
    }
    free(a);
    free(b);
    (void)remove(fresh);
    (void)rmdir(dir);
}

static void test_compiled_in_map_validates(void)
{
    const ig_safety_map *m = ig_safety_map_default();
    IG_CHECK_EQ_INT(ig_safety_map_validate(m), IG_OK);
    IG_CHECK(strstr(m->model_id, "collision model") != NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_compiled_in_map_validates);
    IG_RUN(test_regeneration_is_byte_identical);
    return ig_test_finish();
}

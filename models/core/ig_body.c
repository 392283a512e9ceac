/* ig_body: the canonical body-region names (contract in ig_body.h).
 * Freestanding: no libc, every loop bounded by a constant. */
#include "models/core/ig_body.h"

#include <stdbool.h>
#include <stddef.h>

#define REGION_NAME_MAX_CHARS 32u

static const char *const k_region_names[IG_REGION_COUNT] = {"frontal", "nasal", "larynx", "chest"};

typedef struct {
    const char *old_name;
    ig_region region;
} old_spelling;


static bool body_region_valid(int32_t region)
{
    return (region >= 0) && (region < (int32_t)IG_REGION_COUNT);
}

const char *ig_region_name(int32_t region)
{
    return body_region_valid(region) ? k_region_names[region] : "none";
}

const char *ig_region_iso15066_name(int32_t region)
{
    /* ISO/TS 15066:2016 Table A.2 body regions the paper's sites fall in:
     * frontal bone -> skull and forehead, nasal bone -> face, larynx (front
     * of the neck) -> neck, sternum -> chest. */
    static const char *const k_region_iso_names[IG_REGION_COUNT] = {"skull_forehead", "face", "neck", "chest"};
    return body_region_valid(region) ? k_region_iso_names[region] : "none";
}

/* Bounded string equality: equal when both end at the same place within
 * REGION_NAME_MAX_CHARS characters. */
static bool body_name_equal(const char *a, const char *b)
{
    bool equal = false;
    bool done = false;
    for (uint32_t i = 0u; (i < REGION_NAME_MAX_CHARS) && !done; i++) {
        if (a[i] != b[i]) {
            done = true;
        } else if (a[i] == '\0') {
            equal = true;
            done = true;
        } else {
            /* same character, go on */
        }
    }
    return equal;
}

ig_region ig_region_parse(const char *name)
{
    ig_region r = IG_REGION_COUNT;
    if (name != NULL) {
        for (uint32_t i = 0u; i < (uint32_t)IG_REGION_COUNT; i++) {
            if (body_name_equal(name, k_region_names[i])) {
                r = (ig_region)i;
                break;
            }
        }
    }
    return r;
}

ig_region ig_region_parse_old_spelling(const char *name)
{
    static const old_spelling k_old_spellings[] = {
        {"nose", IG_REGION_NASAL},
        {"neck", IG_REGION_LARYNX},
    };
    ig_region r = IG_REGION_COUNT;
    if (name != NULL) {
        for (size_t i = 0u; i < (sizeof k_old_spellings / sizeof k_old_spellings[0]); i++) {
            if (body_name_equal(name, k_old_spellings[i].old_name)) {
                r = k_old_spellings[i].region;
                break;
            }
        }
    }
    return r;
}

/* ig_iso15066: the precision-independent part (region names, mapping from
 * the paper's contact sites, the A.3.2 transient flag). */
#include "models/iso15066/ig_iso15066.h"

#include <stddef.h>
#include <stdint.h>

typedef struct {
    const char *name;
    ig_iso_region region;
} region_name;

/* Canonical names first (ig_iso_region order), then aliases. */
static const region_name k_names[] = {
    {"skull_forehead", IG_ISO_SKULL_FOREHEAD},
    {"face", IG_ISO_FACE},
    {"neck", IG_ISO_NECK},
    {"back_shoulders", IG_ISO_BACK_SHOULDERS},
    {"chest", IG_ISO_CHEST},
    {"abdomen", IG_ISO_ABDOMEN},
    {"pelvis", IG_ISO_PELVIS},
    {"upper_arm_elbow", IG_ISO_UPPER_ARM_ELBOW},
    {"lower_arm_wrist", IG_ISO_LOWER_ARM_WRIST},
    {"hand_fingers", IG_ISO_HAND_FINGERS},
    {"thighs_knees", IG_ISO_THIGHS_KNEES},
    {"lower_legs", IG_ISO_LOWER_LEGS},
    {"skull", IG_ISO_SKULL_FOREHEAD},
    {"forehead", IG_ISO_SKULL_FOREHEAD},
    {"frontal", IG_ISO_SKULL_FOREHEAD},
    {"nose", IG_ISO_FACE},
    {"nasal", IG_ISO_FACE},
    {"larynx", IG_ISO_NECK},
    {"back", IG_ISO_BACK_SHOULDERS},
    {"shoulders", IG_ISO_BACK_SHOULDERS},
    {"belly", IG_ISO_ABDOMEN},
    {"upper_arm", IG_ISO_UPPER_ARM_ELBOW},
    {"elbow", IG_ISO_UPPER_ARM_ELBOW},
    {"lower_arm", IG_ISO_LOWER_ARM_WRIST},
    {"wrist", IG_ISO_LOWER_ARM_WRIST},
    {"hand", IG_ISO_HAND_FINGERS},
    {"fingers", IG_ISO_HAND_FINGERS},
    {"thigh", IG_ISO_THIGHS_KNEES},
    {"knee", IG_ISO_THIGHS_KNEES},
    {"lower_leg", IG_ISO_LOWER_LEGS},
};
#define N_NAMES (sizeof k_names / sizeof k_names[0])
#define NAME_MAX_CHARS 32u

ig_iso_region ig_iso15066_region_for(ig_region site)
{
    ig_iso_region r = IG_ISO_REGION_COUNT;
    switch (site) {
    case IG_REGION_FRONTAL:
        r = IG_ISO_SKULL_FOREHEAD;
        break;
    case IG_REGION_NASAL:
        r = IG_ISO_FACE;
        break;
    case IG_REGION_LARYNX:
        r = IG_ISO_NECK;
        break;
    case IG_REGION_CHEST:
        r = IG_ISO_CHEST;
        break;
    default:
        r = IG_ISO_REGION_COUNT;
        break;
    }
    return r;
}

const char *ig_iso15066_region_name(ig_iso_region r)
{
    const char *name = "invalid";
    if (((uint32_t)r < (uint32_t)IG_ISO_REGION_COUNT)) {
        name = k_names[r].name;
    }
    return name;
}

const char *ig_iso15066_region_canonical_name(ig_iso_region r)
{
    const char *name = ig_iso15066_region_name(r);
    for (uint32_t site = 0u; site < (uint32_t)IG_REGION_COUNT; site++) {
        if (ig_iso15066_region_for((ig_region)site) == r) {
            name = ig_region_name((int32_t)site);
        }
    }
    return name;
}

/* Bounded string equality (no libc): equal when both end at the same
 * place within NAME_MAX_CHARS characters. */
static bool name_equal(const char *a, const char *b)
{
    bool equal = false;
    bool done = false;
    for (uint32_t i = 0u; (i < NAME_MAX_CHARS) && !done; i++) {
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

ig_iso_region ig_iso15066_region_parse(const char *name)
{
    ig_iso_region r = IG_ISO_REGION_COUNT;
    if (name != NULL) {
        for (size_t i = 0u; i < N_NAMES; i++) {
            if (name_equal(name, k_names[i].name)) {
                r = k_names[i].region;
                break;
            }
        }
    }
    return r;
}

bool ig_iso15066_transient_permitted(ig_iso_region r)
{
    /* A.3.2 [S2]: no transient contact with skull/forehead or face. */
    return ((uint32_t)r < (uint32_t)IG_ISO_REGION_COUNT) && (r != IG_ISO_SKULL_FOREHEAD) &&
           (r != IG_ISO_FACE);
}

/* ig_iso15066_regions: the ISO/TS 15066 body regions, their names, the
 * mapping from the paper's contact sites and the A.3.2 transient flag
 * (precision-independent part of ig_iso15066.h, which includes this).
 * Freestanding. Sources: see ig_iso15066.h. */
#ifndef IG_ISO15066_REGIONS_H
#define IG_ISO15066_REGIONS_H

#include <stdbool.h>

#include "models/core/ig_body.h"

/* The twelve body regions of ISO/TS 15066 Tables A.2/A.3, in table order. */
typedef enum {
    IG_ISO_SKULL_FOREHEAD = 0,
    IG_ISO_FACE = 1,
    IG_ISO_NECK = 2,
    IG_ISO_BACK_SHOULDERS = 3,
    IG_ISO_CHEST = 4,
    IG_ISO_ABDOMEN = 5,
    IG_ISO_PELVIS = 6,
    IG_ISO_UPPER_ARM_ELBOW = 7,
    IG_ISO_LOWER_ARM_WRIST = 8,
    IG_ISO_HAND_FINGERS = 9,
    IG_ISO_THIGHS_KNEES = 10,
    IG_ISO_LOWER_LEGS = 11,
    IG_ISO_REGION_COUNT = 12
} ig_iso_region;

/* Largest robot effective mass the functions accept (kg). Beyond it the
 * inputs are refused rather than extrapolated. */
#define IG_ISO15066_MASS_MAX_KG 1.0e4

/* The ISO region a contact site of the paper maps to (ig_body.h):
 * NASAL -> FACE, LARYNX -> NECK, CHEST -> CHEST, FRONTAL -> SKULL_FOREHEAD.
 * Returns IG_ISO_REGION_COUNT for an invalid site. */
ig_iso_region ig_iso15066_region_for(ig_region site);

/* Short lower-case name ("skull_forehead", "face", ...), or "invalid". */
const char *ig_iso15066_region_name(ig_iso_region r);

/* The region's name in the project's one vocabulary (models/core/ig_body.h):
 * the guarded region's name for the four regions a guarded region maps to
 * ("frontal" for skull_forehead, "nasal" for face, "larynx" for neck,
 * "chest"), the ISO short name for the others ("hand_fingers", ...);
 * "invalid" for an invalid region. ig_iso15066_region_parse() accepts it. */
const char *ig_iso15066_region_canonical_name(ig_iso_region r);

/* Looks a region up by its short name or an alias ("skull", "forehead",
 * "frontal", "nose", "nasal", "larynx", "back", "upper_arm", "hand",
 * "thigh", "lower_leg", ...). Returns IG_ISO_REGION_COUNT when unknown.
 * name must be NUL-terminated; at most 32 characters are examined. */
ig_iso_region ig_iso15066_region_parse(const char *name);

/* false for skull/forehead and face (A.3.2: transient contact not
 * permissible), true for the other regions; false for an invalid region. */
bool ig_iso15066_transient_permitted(ig_iso_region r);

#endif

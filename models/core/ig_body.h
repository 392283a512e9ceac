/* ig_body: the body regions the monitor guards, the two contact cases, and
 * the paper's default tolerances. Shared by models/ (host and firmware) and
 * firmware/. Freestanding.
 *
 * Region <-> the paper's contact site (Park, Song, Haddadin, Sec. 3.2, 4.1):
 *   FRONTAL  frontal bone of the head (l_c1 = 0.12 m from the O.C.)
 *   NASAL    nasal bone              (l_c1 = 0.09 m from the O.C.)
 *   LARYNX   thyroid/cricoid cartilage, direct neck impact (l_c2 = 0.07 m from C7)
 *   CHEST    sternum                 (0.36 m from the H-point)
 * Contact cases: FREE = unconstrained seated human (the body moves away),
 * CLAMPED = constrained human (body fixed, robot stops in category 0 after
 * detecting the contact), the paper's Fig. 4(a,b) and 4(c). */
#ifndef IG_BODY_H
#define IG_BODY_H

#include <stdint.h>

typedef enum {
    IG_REGION_FRONTAL = 0,
    IG_REGION_NASAL = 1,
    IG_REGION_LARYNX = 2,
    IG_REGION_CHEST = 3,
    IG_REGION_COUNT = 4
} ig_region;

/* The one vocabulary of body regions (docs/configuration.md, "Body
 * regions"): every CLI option, configuration key, JSON value, DBC value
 * table and document uses these names, and every program prints them.
 *
 *   region    paper's contact site        ISO/TS 15066 Table A.2 region
 *   frontal   frontal bone                skull_forehead (skull and forehead)
 *   nasal     nasal bone                  face
 *   larynx    thyroid/cricoid cartilage   neck
 *   chest     sternum                     chest
 *
 * The ISO column is the region whose ISO/TS 15066 limits apply to the site
 * (models/iso15066: ig_iso15066_region_for). */

/* Canonical name of a region: "frontal", "nasal", "larynx", "chest";
 * "none" for any other value (e.g. -1, the "no limiting region" of the
 * diagnostics). Never NULL. */
const char *ig_region_name(int32_t region);

/* Name of the ISO/TS 15066 Table A.2 region a guarded region maps to
 * ("skull_forehead", "face", "neck", "chest"); "none" for any other
 * value. The same strings as ig_iso15066_region_name(). Never NULL. */
const char *ig_region_iso15066_name(int32_t region);

/* The region with canonical name `name` (NUL-terminated, at most 32
 * characters examined); IG_REGION_COUNT when it is not a canonical name.
 * NULL gives IG_REGION_COUNT. */
ig_region ig_region_parse(const char *name);

/* The region an old spelling stood for: "nose" (nasal) and "neck"
 * (larynx), the names `ig-sim collide/table --part` used before the
 * vocabulary was unified; IG_REGION_COUNT for anything else (including
 * the canonical names). Callers accept an old spelling only where users
 * may have scripts, and print a note naming the canonical name. */
ig_region ig_region_parse_old_spelling(const char *name);

typedef enum {
    IG_CONTACT_FREE = 0,
    IG_CONTACT_CLAMPED = 1,
    IG_CONTACT_COUNT = 2
} ig_contact_case;

/* Default tolerances, from the paper (Sec. 2, Tables I and II):
 * - nasal bone fracture 0.34 kN (Table I, ref. 24);
 * - thyroid and cricoid cartilage 0.337-0.810 kN; the paper uses "about
 *   0.34 kN" when both are hit (Sec. 2.2) -> the lower end, 337 N;
 * - frontal bone 4.0 kN (Table I, ref. 21);
 * - chest: pain between 1.15 and 1.7 kN (Sec. 2.3) -> the lower end, 1150 N,
 *   and the compression criterion CC < 22 mm (Sec. 2.3, ref. 22).
 * Where the source gives a range, the lower end is taken (safe side). */
#define IG_TOL_NASAL_FORCE_N 340.0
#define IG_TOL_LARYNX_FORCE_N 337.0
#define IG_TOL_FRONTAL_FORCE_N 4000.0
#define IG_TOL_CHEST_FORCE_N 1150.0
#define IG_TOL_CHEST_DEFLECTION_MM 22.0

#endif

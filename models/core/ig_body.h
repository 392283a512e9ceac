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

typedef enum {
    IG_REGION_FRONTAL = 0,
    IG_REGION_NASAL = 1,
    IG_REGION_LARYNX = 2,
    IG_REGION_CHEST = 3,
    IG_REGION_COUNT = 4
} ig_region;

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

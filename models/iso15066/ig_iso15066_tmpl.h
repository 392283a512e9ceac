/* Declarations of ig_iso15066 for one precision; included twice by
 * ig_iso15066.h. Expects IG_TMPL_REAL (float/double) and IG_TMPL_SFX(name).
 * No include guard. All functions are pure and fixed-cost. */

/* Annex A data of one region, in SI units. */
typedef struct {
    IG_TMPL_REAL effective_mass_kg;    /* m_H, Table A.3 [S1] */
    IG_TMPL_REAL spring_N_m;           /* k, Table A.3 [S1] (N/mm * 1000) */
    IG_TMPL_REAL quasi_static_force_N; /* F_s, Table A.2 [S1, S2] */
    IG_TMPL_REAL transient_force_N;    /* 2 F_s (footnote c [S2]); for skull
                                          and face, where ISO gives none, the
                                          quasi-static F_s (see the flag) */
    bool transient_permitted;          /* false: A.3.2, skull and face */
} IG_TMPL_SFX(ig_iso_region_data);

/* Fills *out with region r's data. IG_E_ARG for an invalid r or NULL. */
ig_status IG_TMPL_SFX(ig_iso15066_region_data)(ig_iso_region r, IG_TMPL_SFX(ig_iso_region_data) *out);

/* Force limit of region r: transient ? 2 F_s : F_s (transient requests for
 * skull and face give F_s). 0 for an invalid region (safe: nothing allowed). */
IG_TMPL_REAL IG_TMPL_SFX(ig_iso15066_force_limit_N)(ig_iso_region r, bool transient);

/* Energy limit E = F^2 / (2 k) (A.4 [S1]) for the same force limit, J.
 * 0 for an invalid region. */
IG_TMPL_REAL IG_TMPL_SFX(ig_iso15066_energy_limit_J)(ig_iso_region r, bool transient);

/* Reduced mass mu = (1/m_H + 1/m_R)^-1 of region r and robot mass m_R, kg.
 * Needs 0 < robot_mass_kg <= IG_ISO15066_MASS_MAX_KG (finite); returns 0
 * otherwise. */
IG_TMPL_REAL IG_TMPL_SFX(ig_iso15066_reduced_mass_kg)(ig_iso_region r, IG_TMPL_REAL robot_mass_kg);

/* v_max = F / sqrt(mu k), m/s: the largest relative speed whose transferred
 * energy stays within the force limit (quasi-static or transient, as
 * above). Needs a valid region and 0 < robot_mass_kg <=
 * IG_ISO15066_MASS_MAX_KG; returns 0 (stop) for anything else, including
 * NaN. Errs low: the float version is reduced by a rounding margin so it is
 * never above the exact value (tested against the double version). */
IG_TMPL_REAL IG_TMPL_SFX(ig_iso15066_v_max)(ig_iso_region r, IG_TMPL_REAL robot_mass_kg, bool transient);

/* Same interface shape as the paper model (ig_collision_max_safe_speed):
 * contact site of the paper, contact case (FREE -> transient limit,
 * CLAMPED -> quasi-static limit), robot mass -> *v_max_m_s.
 * IG_E_ARG: invalid site/case or NULL; IG_E_NONFINITE: NaN/inf mass;
 * IG_E_RANGE: mass <= 0 or above IG_ISO15066_MASS_MAX_KG. *v_max_m_s is
 * written only on IG_OK. */
ig_status IG_TMPL_SFX(ig_iso15066_max_safe_speed)(ig_region site, ig_contact_case contact, IG_TMPL_REAL robot_mass_kg,
                                                  IG_TMPL_REAL *v_max_m_s);

/* The two-body model's peak force F = v sqrt(mu k) for the paper's site
 * (mapped to its ISO region), robot mass and speed, with the force limit
 * that applies to the contact case (so a caller compares
 * *peak_force_N <= *force_limit_N, as with ig_collision_simulate and
 * IG_TOL_*). IG_E_ARG / IG_E_NONFINITE / IG_E_RANGE as above; speed must be
 * in [0, 10] m/s. Outputs written only on IG_OK. Errs high: the float
 * force is increased by a rounding margin (never below the exact value). */
ig_status IG_TMPL_SFX(ig_iso15066_peak_force)(ig_region site, ig_contact_case contact, IG_TMPL_REAL robot_mass_kg,
                                              IG_TMPL_REAL speed_m_s, IG_TMPL_REAL *peak_force_N,
                                              IG_TMPL_REAL *force_limit_N);

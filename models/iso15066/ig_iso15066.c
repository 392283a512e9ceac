/* ig_iso15066: ISO/TS 15066 Annex A two-body limits (templated float/double).
 * Contracts and sources in ig_iso15066.h. */
#include "models/iso15066/ig_iso15066.h"

#include "models/core/ig_math.h"
#include "models/core/ig_real.h"

#include <stddef.h>
#include <stdint.h>

/* Table A.2 quasi-static force F_s (N) [S1, S2], Table A.3 spring constant
 * k (N/mm) and effective mass m_H (kg) [S1]. One line per region, in
 * ig_iso_region order. Whether transient contact is permitted (A.3.2) is
 * ig_iso15066_transient_permitted() (ig_iso15066_region.c). */
#define IG_ISO_TABLE(X)                         \
    X(IG_ISO_SKULL_FOREHEAD, 130.0, 150.0, 4.4) \
    X(IG_ISO_FACE, 65.0, 75.0, 4.4)             \
    X(IG_ISO_NECK, 150.0, 50.0, 1.2)            \
    X(IG_ISO_BACK_SHOULDERS, 210.0, 35.0, 40.0) \
    X(IG_ISO_CHEST, 140.0, 25.0, 40.0)          \
    X(IG_ISO_ABDOMEN, 110.0, 10.0, 40.0)        \
    X(IG_ISO_PELVIS, 180.0, 25.0, 40.0)         \
    X(IG_ISO_UPPER_ARM_ELBOW, 150.0, 30.0, 3.0) \
    X(IG_ISO_LOWER_ARM_WRIST, 160.0, 40.0, 2.0) \
    X(IG_ISO_HAND_FINGERS, 140.0, 75.0, 0.6)    \
    X(IG_ISO_THIGHS_KNEES, 220.0, 50.0, 75.0)   \
    X(IG_ISO_LOWER_LEGS, 130.0, 60.0, 75.0)

typedef struct {
    ig_real force_N;
    ig_real spring_N_mm;
    ig_real mass_kg;
} iso_row;

#define IG_ISO_ROW(id, f_n, k_n_mm, m_kg) {IG_R(f_n), IG_R(k_n_mm), IG_R(m_kg)},
static const iso_row k_iso_rows[IG_ISO_REGION_COUNT] = {IG_ISO_TABLE(IG_ISO_ROW)};
#undef IG_ISO_ROW

/* Covers the float rounding of the few operations in v_max and the force
 * (each <= 1/2 ulp, fewer than eight of them): v is lowered, F raised. */
#define ROUND_MARGIN (IG_R(8.0) * IG_REAL_EPS)

static bool region_valid(ig_iso_region r)
{
    return ((uint32_t)r < (uint32_t)IG_ISO_REGION_COUNT);
}

static bool mass_valid(ig_real m)
{
    return IG_SFX(ig_isfinite)(m) && (m > IG_R(0.0)) && (m <= (ig_real)IG_ISO15066_MASS_MAX_KG);
}

ig_status IG_SFX(ig_iso15066_region_data)(ig_iso_region r, IG_SFX(ig_iso_region_data) *out)
{
    if ((out == NULL) || !region_valid(r)) {
        return IG_E_ARG;
    }
    const iso_row *row = &k_iso_rows[r];
    out->effective_mass_kg = row->mass_kg;
    out->spring_N_m = row->spring_N_mm * IG_R(1000.0);
    out->quasi_static_force_N = row->force_N;
    /* Table A.2 footnote c: transient = 2 x quasi-static; none for skull and
     * face (A.3.2), where the quasi-static value stands in (safe side). */
    out->transient_force_N = ig_iso15066_transient_permitted(r) ? (IG_R(2.0) * row->force_N) : row->force_N;
    out->transient_permitted = ig_iso15066_transient_permitted(r);
    return IG_OK;
}

ig_real IG_SFX(ig_iso15066_force_limit_N)(ig_iso_region r, bool transient)
{
    ig_real f = IG_R(0.0);
    if (region_valid(r)) {
        f = k_iso_rows[r].force_N;
        if (transient && ig_iso15066_transient_permitted(r)) {
            f = IG_R(2.0) * f;
        }
    }
    return f;
}

ig_real IG_SFX(ig_iso15066_energy_limit_J)(ig_iso_region r, bool transient)
{
    ig_real e = IG_R(0.0);
    if (region_valid(r)) {
        ig_real f = IG_SFX(ig_iso15066_force_limit_N)(r, transient);
        ig_real k_n_m = k_iso_rows[r].spring_N_mm * IG_R(1000.0);
        e = (f * f) / (IG_R(2.0) * k_n_m); /* A.4: E = F^2 / (2 k) */
    }
    return e;
}

ig_real IG_SFX(ig_iso15066_reduced_mass_kg)(ig_iso_region r, ig_real robot_mass_kg)
{
    ig_real mu = IG_R(0.0);
    if (region_valid(r) && mass_valid(robot_mass_kg)) {
        ig_real m_h = k_iso_rows[r].mass_kg;
        /* (1/m_H + 1/m_R)^-1 written without the two reciprocals */
        mu = (m_h * robot_mass_kg) / (m_h + robot_mass_kg);
    }
    return mu;
}

ig_real IG_SFX(ig_iso15066_v_max)(ig_iso_region r, ig_real robot_mass_kg, bool transient)
{
    ig_real v = IG_R(0.0);
    if (region_valid(r) && mass_valid(robot_mass_kg)) {
        ig_real mu = IG_SFX(ig_iso15066_reduced_mass_kg)(r, robot_mass_kg);
        ig_real k_n_m = k_iso_rows[r].spring_N_mm * IG_R(1000.0);
        ig_real f = IG_SFX(ig_iso15066_force_limit_N)(r, transient);
        ig_real root = IG_SFX(ig_sqrt)(mu * k_n_m);
        if (root > IG_R(0.0)) {
            v = (f / root) * (IG_R(1.0) - ROUND_MARGIN); /* A.4 [S1] */
        }
    }
    return v;
}

static bool case_valid(ig_contact_case c)
{
    return ((uint32_t)c < (uint32_t)IG_CONTACT_COUNT);
}

ig_status IG_SFX(ig_iso15066_max_safe_speed)(ig_region site, ig_contact_case contact, ig_real robot_mass_kg,
                                             ig_real *v_max_m_s)
{
    ig_iso_region r = ig_iso15066_region_for(site);
    if ((v_max_m_s == NULL) || !region_valid(r) || !case_valid(contact)) {
        return IG_E_ARG;
    }
    if (!IG_SFX(ig_isfinite)(robot_mass_kg)) {
        return IG_E_NONFINITE;
    }
    if (!mass_valid(robot_mass_kg)) {
        return IG_E_RANGE;
    }
    *v_max_m_s = IG_SFX(ig_iso15066_v_max)(r, robot_mass_kg, contact == IG_CONTACT_FREE);
    return IG_OK;
}

ig_status IG_SFX(ig_iso15066_peak_force)(ig_region site, ig_contact_case contact, ig_real robot_mass_kg,
                                         ig_real speed_m_s, ig_real *peak_force_N, ig_real *force_limit_N)
{
    ig_iso_region r = ig_iso15066_region_for(site);
    if ((peak_force_N == NULL) || (force_limit_N == NULL) || !region_valid(r) || !case_valid(contact)) {
        return IG_E_ARG;
    }
    if (!IG_SFX(ig_isfinite)(robot_mass_kg) || !IG_SFX(ig_isfinite)(speed_m_s)) {
        return IG_E_NONFINITE;
    }
    if (!mass_valid(robot_mass_kg) || (speed_m_s < IG_R(0.0)) || (speed_m_s > IG_R(10.0))) {
        return IG_E_RANGE;
    }
    ig_real mu = IG_SFX(ig_iso15066_reduced_mass_kg)(r, robot_mass_kg);
    ig_real k_n_m = k_iso_rows[r].spring_N_mm * IG_R(1000.0);
    /* E = 1/2 mu v^2 = F^2/(2k)  ->  F = v sqrt(mu k)  (A.4 [S1]) */
    *peak_force_N = speed_m_s * IG_SFX(ig_sqrt)(mu * k_n_m) * (IG_R(1.0) + ROUND_MARGIN);
    *force_limit_N = IG_SFX(ig_iso15066_force_limit_N)(r, contact == IG_CONTACT_FREE);
    return IG_OK;
}

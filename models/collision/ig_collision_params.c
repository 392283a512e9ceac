/* Default parameters of the collision model, each with its source.
 * [P] the paper (Park, Song, Haddadin, Robotica), [A] our assumption where
 * the paper is silent (reason and sensitivity in docs/model.md). */
#include "models/collision/ig_collision.h"

#include <math.h>

#define DEG_PER_RAD (180.0 / 3.14159265358979323846)

void ig_collision_params_default(ig_collision_params *p)
{
    if (p == NULL) {
        return;
    }
    /* Hybrid III 50th male, seated [P Sec. 3.1, ref. 25] */
    p->torso_mass_kg = 40.2;
    p->torso_length_m = 0.528;
    p->torso_com_m = 0.5 * 0.528;                  /* [A] uniform rod */
    p->torso_inertia_hip_kgm2 = 40.2 * 0.528 * 0.528 / 3.0; /* [A] uniform rod about the H-point */
    p->neck_mass_kg = 1.4;
    p->neck_length_m = 0.124;
    p->neck_com_m = 0.5 * 0.124;                   /* [A] mid-length */
    p->neck_inertia_kgm2 = 0.003;
    p->head_mass_kg = 4.5;
    p->head_com_m = 0.0508;
    p->head_inertia_kgm2 = 0.024;
    /* eq. 4: 4.51 / 1.89 Nm/deg [P]; the stiffer value is flexion (the
     * Hybrid III neck is stiffer in flexion) [A]. Damping 0.22 / 0.19 [P]
     * read as Nm.s/rad [A] (the printed Nm.s/deg does not follow from the
     * paper's own c = 2 zeta sqrt(I k) in any unit choice). */
    p->neck_k_flexion_Nm_rad = 4.51 * DEG_PER_RAD;
    p->neck_k_extension_Nm_rad = 1.89 * DEG_PER_RAD;
    p->neck_c_flexion_Nms_rad = 0.22;
    p->neck_c_extension_Nms_rad = 0.19;
    p->neck_switch_on_velocity = false;            /* [A] switch on the angle's sign */
    /* [A] hip: the paper has none, but a seated person without a backrest
     * holds the posture; with gravity on and no hip stiffness the upright
     * torso is an inverted pendulum that falls over within ~0.3 s after any
     * push. Postural tone is modelled as the smallest stable choice: twice
     * the gravitational toppling stiffness sum(m g l) of the upper body
     * (~143 Nm/rad), i.e. ~290 Nm/rad; far too soft to act during the
     * impact itself (sensitivity in docs/model.md). */
    p->hip_k_Nm_rad = 2.0 * 9.81 *
                      (40.2 * 0.5 * 0.528 + 1.4 * (0.528 + 0.5 * 0.124) + 4.5 * (0.528 + 0.124 + 0.0508));
    p->hip_c_Nms_rad = 0.0;
    /* modified Lobdell chest, eq. 5 [P, ref. 26] */
    p->sternum_mass_kg = 0.45;                     /* [A] Lobdell's 1 lb sternum mass, unconfirmed */
    p->node_mass_kg = 0.05;                        /* [A] "small": 1/9 of the sternum */
    p->chest_kr_low_N_m = 26250.0;
    p->chest_kr_high_N_m = 78750.0;
    p->chest_kr_knee_m = 0.038;
    p->chest_cb_compress_Ns_m = 525.0;
    p->chest_cb_recover_Ns_m = 1225.0;
    p->chest_kve_N_m = 13120.0;
    p->chest_cve_Ns_m = 175.0;
    p->chest_accel_lever_m = 0.36;                 /* [A] spine at sternum height */
    p->gravity_m_s2 = 9.81;                        /* [A] on */
    /* contact sites: stiffness k_c and lever [P Sec. 3.2, 4.1].
     * [A] normal tilt: the forehead slopes back ~20 deg above the brows, so
     * a horizontal impactor's contact normal points 20 deg downward; the
     * nasal, laryngeal and sternal contacts are taken horizontal (the paper's
     * eq. 11-12 use the link's own frame; no inclination is stated).
     * [A] R_e + R_i: robot sphere R_e = 0.05 m plus the local body radius
     * (head 0.09, face/nose 0.05, neck 0.055, chest 0.15 m); they only set
     * how the contact normal turns as the body rotates. */
    p->site[IG_REGION_FRONTAL] = (ig_collision_site){1.0e6, 0.12, 20.0, 0.14};
    p->site[IG_REGION_NASAL] = (ig_collision_site){3.8e4, 0.09, 0.0, 0.10};
    p->site[IG_REGION_LARYNX] = (ig_collision_site){2.2e4, 0.07, 0.0, 0.105};
    p->site[IG_REGION_CHEST] = (ig_collision_site){2.8e5, 0.36, 0.0, 0.20};
    /* eq. 7 is Hooke's law, no contact damping [P; footnote 3 of Sec. 4.3.1:
     * "the contact model ... satisfies Hooke's law"] */
    p->contact_hc_damping_s_m = 0.0;
    /* robot drive and stop [P Sec. 3.2 eq. 10, 4.1]; values [A] */
    p->approach_distance_m = 0.55;                 /* contact at -0.30 m, target +0.25 m [P] */
    p->drive_bandwidth_rad_s = 2.0 * 3.14159265358979323846 * 5.0;
    p->drive_damping_ratio = 1.0;
    p->drive_force_max_N = 0.0;
    p->detect_force_N = 10.0;
    p->detect_delay_s = 0.015;
    p->brake_decel_m_s2 = 5.0;
    /* integration and evaluation [A]. step_s is only the upper bound of the
     * fixed step: each run takes the largest step that resolves its stiffest
     * active element (models/collision/ig_collision.c, STEP_OMEGA_H). 0.5 ms
     * keeps at least 6 samples in the 3 ms a3ms window; at the defaults it
     * does not bind (the largest run step is 0.43 ms, free larynx;
     * docs/model.md, "Integrator"). */
    p->step_s = 5e-4;
    p->max_duration_s = 0.40;
    p->settle_time_s = 0.030;
    p->settle_rel = 0.10;
}

static bool all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

ig_status ig_collision_params_validate(const ig_collision_params *p)
{
    if (p == NULL) {
        return IG_E_ARG;
    }
    const double pos[] = {p->torso_mass_kg, p->torso_length_m, p->torso_inertia_hip_kgm2, p->neck_mass_kg,
                          p->neck_length_m, p->neck_inertia_kgm2, p->head_mass_kg, p->head_inertia_kgm2,
                          p->neck_k_flexion_Nm_rad, p->neck_k_extension_Nm_rad, p->sternum_mass_kg,
                          p->node_mass_kg, p->chest_kr_low_N_m, p->chest_kr_high_N_m, p->chest_kr_knee_m,
                          p->chest_kve_N_m, p->chest_cve_Ns_m, p->approach_distance_m, p->step_s,
                          p->max_duration_s, p->drive_bandwidth_rad_s};
    const double nonneg[] = {p->torso_com_m, p->neck_com_m, p->head_com_m, p->neck_c_flexion_Nms_rad,
                             p->neck_c_extension_Nms_rad, p->hip_k_Nm_rad, p->hip_c_Nms_rad,
                             p->chest_cb_compress_Ns_m, p->chest_cb_recover_Ns_m, p->chest_accel_lever_m,
                             p->gravity_m_s2, p->drive_damping_ratio, p->drive_force_max_N, p->detect_force_N,
                             p->detect_delay_s, p->brake_decel_m_s2, p->settle_time_s, p->settle_rel,
                             p->contact_hc_damping_s_m};
    size_t npos = sizeof pos / sizeof pos[0];
    size_t nnn = sizeof nonneg / sizeof nonneg[0];
    if (!all_finite(pos, npos) || !all_finite(nonneg, nnn)) {
        return IG_E_NONFINITE;
    }
    for (size_t i = 0; i < npos; i++) {
        if (pos[i] <= 0.0) {
            return IG_E_RANGE;
        }
    }
    for (size_t i = 0; i < nnn; i++) {
        if (nonneg[i] < 0.0) {
            return IG_E_RANGE;
        }
    }
    for (size_t r = 0; r < (size_t)IG_REGION_COUNT; r++) {
        const ig_collision_site *s = &p->site[r];
        double v[] = {s->stiffness_N_m, s->lever_m, s->normal_tilt_deg, s->radius_sum_m};
        if (!all_finite(v, 4u)) {
            return IG_E_NONFINITE;
        }
        if ((s->stiffness_N_m <= 0.0) || (s->lever_m <= 0.0) || (s->radius_sum_m <= 0.0) ||
            (fabs(s->normal_tilt_deg) >= 80.0)) {
            return IG_E_RANGE;
        }
    }
    /* step bound: at most 1 ms (at least 3 samples per a3ms window) */
    if ((p->step_s > 1e-3) || (p->settle_rel >= 1.0) || (p->max_duration_s > 5.0)) {
        return IG_E_RANGE;
    }
    return IG_OK;
}

const char *ig_collision_site_name(ig_region site)
{
    return ig_region_name((int32_t)site);
}

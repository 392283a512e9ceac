/* ig-sim table: the paper's Table VII-X layout (speeds 0.5-2.0 m/s, both
 * contact cases) for one body part, with the tolerance marks (for the
 * chest also the chest compression mark, the metric the paper names for a
 * conservative analysis, Sec. 4.3.3), plus the
 * Sec. 4.4 style design answers (largest safe speed per reflected mass,
 * largest safe reflected mass per speed) computed by the model. */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "models/collision/ig_collision.h"
#include "models/collision/ig_collision_cli.h"

#include <stdio.h>

static const double k_speeds[4] = {0.5, 1.0, 1.5, 2.0}; /* the paper's Tables VII-X */
static const double k_design_masses[3] = {4.0, 12.0, 67.0}; /* LWR III, KR3, KR6 (paper Sec. 4.4) */

int ig_sim_cmd_table(int argc, char **argv)
{
    ig_collision_cli_opts o;
    char err[256];
    if (!ig_collision_cli_parse(argc, argv, true, &o, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (o.help) {
        printf("usage: ig-sim table --part frontal|nasal|larynx|chest [--mass KG (default 67)] [--json]\n");
        return 0;
    }
    ig_collision_params p;
    ig_collision_params_default(&p);
    ig_injury_indices fr[4], cl[4];
    for (int i = 0; i < 4; i++) {
        if ((ig_collision_simulate(&p, o.part, o.mass_kg, k_speeds[i], IG_CONTACT_FREE, &fr[i], NULL) != IG_OK) ||
            (ig_collision_simulate(&p, o.part, o.mass_kg, k_speeds[i], IG_CONTACT_CLAMPED, &cl[i], NULL) != IG_OK)) {
            fprintf(stderr, "ig-sim table: simulation failed\n");
            return 2;
        }
    }
    double tol = ig_collision_force_tolerance_N(o.part);
    double defl = (o.part == IG_REGION_CHEST) ? IG_TOL_CHEST_DEFLECTION_MM : 0.0;
    double vmax[3][2];
    double mmax[4][2];
    for (int c = 0; c < 2; c++) {
        for (int i = 0; i < 3; i++) {
            if (ig_collision_max_safe_speed(&p, o.part, (ig_contact_case)c, k_design_masses[i], tol, defl,
                                            &vmax[i][c]) != IG_OK) {
                return 2;
            }
        }
        for (int i = 0; i < 4; i++) {
            if (ig_collision_max_safe_mass(&p, o.part, (ig_contact_case)c, k_speeds[i], tol, defl, &mmax[i][c]) !=
                IG_OK) {
                return 2;
            }
        }
    }
    const char *part = ig_collision_site_name(o.part);
    if (o.json) {
        printf("{\"model\":\"%s\",\"part\":\"%s\",\"mass_kg\":%.6g,\"force_tolerance_N\":%.1f,"
               "\"cc_tolerance_mm\":%.1f,\"cc_medium_injury_mm\":%.1f,\"rows\":[",
               IG_COLLISION_MODEL_VERSION, part, o.mass_kg, tol, IG_TOL_CHEST_DEFLECTION_MM,
               IG_COLLISION_CC_MEDIUM_INJURY_MM);
        for (int i = 0; i < 4; i++) {
            const ig_injury_indices *a = &fr[i], *b = &cl[i];
            printf("%s{\"speed_m_s\":%.2f,\"unconstrained\":{\"peak_force_N\":%.2f,\"force_mark\":\"%s\",\"hic36\":%.3f,"
                   "\"a3ms_head_g\":%.3f,\"neck_compression_N\":%.2f,\"neck_tension_N\":%.2f,\"neck_shear_N\":%.2f,"
                   "\"neck_moment_Nm\":%.3f,\"neck_flexion_Nm\":%.3f,\"neck_extension_Nm\":%.3f,"
                   "\"chest_deflection_mm\":%.3f,\"cc_mark\":\"%s\",\"vc_m_s\":%.4f,\"a3ms_chest_g\":%.3f},"
                   "\"constrained\":{\"peak_force_N\":%.2f,\"force_mark\":\"%s\",\"chest_deflection_mm\":%.3f,"
                   "\"cc_mark\":\"%s\",\"vc_m_s\":%.4f}}",
                   (i == 0) ? "" : ",", k_speeds[i], a->peak_force_N, ig_collision_force_mark(o.part, a->peak_force_N),
                   a->hic36, a->a3ms_head_g, a->neck_compression_N, a->neck_tension_N, a->neck_shear_N,
                   a->neck_moment_Nm, a->neck_flexion_Nm, a->neck_extension_Nm, a->chest_deflection_mm,
                   ig_collision_cc_mark(a->chest_deflection_mm), a->vc_m_s, a->a3ms_chest_g, b->peak_force_N,
                   ig_collision_force_mark(o.part, b->peak_force_N), b->chest_deflection_mm,
                   ig_collision_cc_mark(b->chest_deflection_mm), b->vc_m_s);
        }
        printf("],\"max_safe_speed_m_s\":[");
        for (int i = 0; i < 3; i++) {
            printf("%s{\"mass_kg\":%g,\"unconstrained\":%.4f,\"constrained\":%.4f}", (i == 0) ? "" : ",",
                   k_design_masses[i], vmax[i][0], vmax[i][1]);
        }
        printf("],\"max_safe_mass_kg\":[");
        for (int i = 0; i < 4; i++) {
            printf("%s{\"speed_m_s\":%.2f,\"unconstrained\":%.4g,\"constrained\":%.4g}", (i == 0) ? "" : ",",
                   k_speeds[i], mmax[i][0], mmax[i][1]);
        }
        printf("]}\n");
        return 0;
    }
    printf("Collision with the %s, reflected mass %g kg (model %s); marks: ok = not critical, ~ = in the "
           "tolerance band, x = critical (force tolerance %.0f N)\n",
           part, o.mass_kg, IG_COLLISION_MODEL_VERSION, tol);
    if (o.part == IG_REGION_CHEST) {
        /* CC marks: ok < 22 mm (paper Sec. 2.3), ~ 22-31 mm, x from 31 mm,
         * medium injury (Sec. 4.3.3), the paper's conservative chest metric */
        printf("CC marks: ok < %.0f mm, ~ %.0f-%.0f mm, x >= %.0f mm (medium injury, paper Sec. 4.3.3)\n",
               IG_TOL_CHEST_DEFLECTION_MM, IG_TOL_CHEST_DEFLECTION_MM, IG_COLLISION_CC_MEDIUM_INJURY_MM,
               IG_COLLISION_CC_MEDIUM_INJURY_MM);
        printf("              Unconstrained                                       | Constrained\n");
        printf("v_end(m/s) | F_chest(kN)  CC(mm)     VC(m/s)  a3ms-chest(g)        | F_chest(kN)  CC(mm)     VC(m/s)\n");
        for (int i = 0; i < 4; i++) {
            printf("   %.1f     | %s %6.2f   %s %6.1f   %6.3f   %s %6.2f            | %s %6.2f   %s %6.1f   %6.3f\n",
                   k_speeds[i], ig_collision_mark_symbol(ig_collision_force_mark(o.part, fr[i].peak_force_N)),
                   fr[i].peak_force_N / 1e3, ig_collision_mark_symbol(ig_collision_cc_mark(fr[i].chest_deflection_mm)),
                   fr[i].chest_deflection_mm, fr[i].vc_m_s, (fr[i].a3ms_chest_g <= 60.0) ? "ok" : "x ",
                   fr[i].a3ms_chest_g,
                   ig_collision_mark_symbol(ig_collision_force_mark(o.part, cl[i].peak_force_N)),
                   cl[i].peak_force_N / 1e3, ig_collision_mark_symbol(ig_collision_cc_mark(cl[i].chest_deflection_mm)),
                   cl[i].chest_deflection_mm, cl[i].vc_m_s);
        }
    } else {
        bool neck = (o.part == IG_REGION_LARYNX);
        printf("              Unconstrained                                                         | Constrained\n");
        printf("v_end(m/s) | F(kN)      HIC     a3ms(g)  F_comp(kN)  F_tens(kN)  F_shear(kN)  M_%s(Nm) | F(kN)\n",
               neck ? "ext" : "flex");
        for (int i = 0; i < 4; i++) {
            /* neck moment marks: flexion 190 Nm, extension 57 Nm (Table II) */
            double m = neck ? fr[i].neck_extension_Nm : fr[i].neck_moment_Nm;
            bool m_ok = (fr[i].neck_flexion_Nm <= 190.0) && (fr[i].neck_extension_Nm <= 57.0);
            printf("   %.1f     | %s %6.3f  %6.2f  %6.1f   %6.3f      %6.3f      %6.3f       %s %5.1f   | %s %6.2f\n",
                   k_speeds[i], ig_collision_mark_symbol(ig_collision_force_mark(o.part, fr[i].peak_force_N)),
                   fr[i].peak_force_N / 1e3, fr[i].hic36, fr[i].a3ms_head_g, fr[i].neck_compression_N / 1e3,
                   fr[i].neck_tension_N / 1e3, fr[i].neck_shear_N / 1e3, m_ok ? "ok" : "x ", m,
                   ig_collision_mark_symbol(ig_collision_force_mark(o.part, cl[i].peak_force_N)), cl[i].peak_force_N / 1e3);
        }
    }
    printf("\nDesign answers (paper Sec. 4.4 style), force tolerance %.0f N%s:\n", tol,
           (o.part == IG_REGION_CHEST) ? " and CC 22 mm" : "");
    printf("  largest safe speed (m/s):   mass    unconstrained  constrained\n");
    for (int i = 0; i < 3; i++) {
        printf("                              %4.0f kg   %8.3f      %8.3f\n", k_design_masses[i], vmax[i][0],
               vmax[i][1]);
    }
    printf("  largest safe reflected mass (kg): speed  unconstrained  constrained\n");
    for (int i = 0; i < 4; i++) {
        printf("                                    %.1f m/s  %9.3g      %9.3g\n", k_speeds[i], mmax[i][0], mmax[i][1]);
    }
    return 0;
}

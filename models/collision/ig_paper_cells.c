/* The paper's published cells, the outside check of its withheld tables and
 * its Sec. 4.3-4.4 statements (facts, each with its table or section), and
 * their evaluation on the model. Contract in ig_paper_cells.h. */
#include "models/collision/ig_paper_cells.h"

#include "models/collision/ig_collision_cli.h"

#include <math.h>
#include <string.h>

#define KR6 67.0 /* KUKA KR6 reflected mass along x, the paper's Sec. 4.1 (ref. 5) */

/* Causes of the listed disagreements (docs/model.md, "Cells outside the
 * stated accuracy and why"). */
#define R_SHEAR "neck shear: the O.C. rides on a 1.4 kg neck link free to rotate about C7"
#define R_HEAD "follows the 9 % low unconstrained head force (reduced mass 2.39 kg vs the paper's ~2.9 kg)"
#define R_DRIVE "the 5 Hz drive keeps pushing the free chest (2 Hz: 1.03x)"
#define R_VC "VC printed with two decimals near zero (0.01 = 0.005..0.015)"
#define R_CA3 "chest a3ms: spine point of a 40.2 kg rod (~29 kg) vs the ~75 kg the paper implies"
#define R_CCC "constrained CC at low speed: the brake (A11) acts during the slow compression"
#define R_V42 "Table V 4.2 m/s, 4.25 kg: the paper's robot was driven through the contact (58.7 mm needs 57 J > 37 J)"

#define F_ IG_PAPER_Q_FORCE
#define FREE IG_CONTACT_FREE
#define CL IG_CONTACT_CLAMPED
#define FRONT IG_REGION_FRONTAL
#define CHEST IG_REGION_CHEST

/* published cell: table, site, case, mass, speed, quantity, value, printed unit, reason */
#define P(t, s, c, m, v, q, x, u, why) {t, s, c, m, v, q, x, u, false, 0.0, 0.0, why}
/* withheld cell (peak force): ratio range ours/paper of its group */
#define W(t, s, c, v, lo, hi) {t, s, c, KR6, v, F_, 0.0, 0.0, true, lo, hi, NULL}

static const ig_paper_cell k_cells[] = {
    /* Table III, simulation columns (unconstrained head, KR6 into the
     * forehead): F (kN), HIC, a_max (g), F_shear (kN), M_flexion (Nm). */
    P("III", FRONT, FREE, KR6, 0.2, F_, 330.0, 10.0, NULL),
    P("III", FRONT, FREE, KR6, 0.2, IG_PAPER_Q_HIC, 0.2, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 0.2, IG_PAPER_Q_AMAX, 6.7, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 0.2, IG_PAPER_Q_SHEAR, 60.0, 10.0, R_SHEAR),
    P("III", FRONT, FREE, KR6, 0.2, IG_PAPER_Q_MOMENT, 2.8, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 0.7, F_, 1170.0, 10.0, NULL),
    P("III", FRONT, FREE, KR6, 0.7, IG_PAPER_Q_HIC, 4.7, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 0.7, IG_PAPER_Q_AMAX, 23.6, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 0.7, IG_PAPER_Q_SHEAR, 210.0, 10.0, R_SHEAR),
    P("III", FRONT, FREE, KR6, 0.7, IG_PAPER_Q_MOMENT, 9.7, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.0, F_, 1670.0, 10.0, NULL),
    P("III", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_HIC, 11.2, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_AMAX, 33.7, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_SHEAR, 300.0, 10.0, R_SHEAR),
    P("III", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_MOMENT, 13.8, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.3, F_, 2170.0, 10.0, NULL),
    P("III", FRONT, FREE, KR6, 1.3, IG_PAPER_Q_HIC, 22.1, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.3, IG_PAPER_Q_AMAX, 43.9, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.3, IG_PAPER_Q_SHEAR, 390.0, 10.0, R_SHEAR),
    P("III", FRONT, FREE, KR6, 1.3, IG_PAPER_Q_MOMENT, 17.9, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.5, F_, 2510.0, 10.0, NULL),
    P("III", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_HIC, 31.2, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_AMAX, 50.6, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_SHEAR, 450.0, 10.0, R_SHEAR),
    P("III", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_MOMENT, 20.6, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 2.0, F_, 3340.0, 10.0, NULL),
    P("III", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_HIC, 64.2, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_AMAX, 67.5, 0.1, NULL),
    P("III", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_SHEAR, 590.0, 10.0, R_SHEAR),
    P("III", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_MOMENT, 27.2, 0.1, NULL),
    /* Table V, simulation columns (unconstrained chest; KR6, the 4.2 m/s
     * row with the 4.25 kg of Fig. 9): F_chest (kN), CC (mm), VC (m/s),
     * a3ms-chest (g). */
    P("V", CHEST, FREE, KR6, 0.2, F_, 150.0, 10.0, NULL),
    P("V", CHEST, FREE, KR6, 0.2, IG_PAPER_Q_CC, 4.6, 0.1, NULL),
    P("V", CHEST, FREE, KR6, 0.2, IG_PAPER_Q_VC, 0.00, 0.01, NULL),
    P("V", CHEST, FREE, KR6, 0.2, IG_PAPER_Q_A3MS_CHEST, 0.17, 0.01, R_CA3),
    P("V", CHEST, FREE, KR6, 0.7, F_, 480.0, 10.0, NULL),
    P("V", CHEST, FREE, KR6, 0.7, IG_PAPER_Q_CC, 14.1, 0.1, R_DRIVE),
    P("V", CHEST, FREE, KR6, 0.7, IG_PAPER_Q_VC, 0.02, 0.01, NULL),
    P("V", CHEST, FREE, KR6, 0.7, IG_PAPER_Q_A3MS_CHEST, 0.66, 0.01, R_CA3),
    P("V", CHEST, FREE, KR6, 1.0, F_, 680.0, 10.0, NULL),
    P("V", CHEST, FREE, KR6, 1.0, IG_PAPER_Q_CC, 19.9, 0.1, R_DRIVE),
    P("V", CHEST, FREE, KR6, 1.0, IG_PAPER_Q_VC, 0.03, 0.01, R_VC),
    P("V", CHEST, FREE, KR6, 1.0, IG_PAPER_Q_A3MS_CHEST, 0.95, 0.01, R_CA3),
    P("V", CHEST, FREE, KR6, 1.5, F_, 1020.0, 10.0, NULL),
    P("V", CHEST, FREE, KR6, 1.5, IG_PAPER_Q_CC, 29.6, 0.1, R_DRIVE),
    P("V", CHEST, FREE, KR6, 1.5, IG_PAPER_Q_VC, 0.07, 0.01, R_VC),
    P("V", CHEST, FREE, KR6, 1.5, IG_PAPER_Q_A3MS_CHEST, 1.45, 0.01, R_CA3),
    P("V", CHEST, FREE, KR6, 2.0, F_, 1360.0, 10.0, R_DRIVE),
    P("V", CHEST, FREE, KR6, 2.0, IG_PAPER_Q_CC, 39.1, 0.1, R_DRIVE),
    P("V", CHEST, FREE, KR6, 2.0, IG_PAPER_Q_VC, 0.13, 0.01, R_VC),
    P("V", CHEST, FREE, KR6, 2.0, IG_PAPER_Q_A3MS_CHEST, 1.94, 0.01, R_CA3),
    P("V", CHEST, FREE, 4.25, 4.2, F_, 3090.0, 10.0, R_V42),
    P("V", CHEST, FREE, 4.25, 4.2, IG_PAPER_Q_CC, 58.7, 0.1, R_V42),
    P("V", CHEST, FREE, 4.25, 4.2, IG_PAPER_Q_VC, 0.49, 0.01, R_V42),
    P("V", CHEST, FREE, 4.25, 4.2, IG_PAPER_Q_A3MS_CHEST, 4.07, 0.01, R_V42),
    /* Table VII (frontal bone, KR6): unconstrained F (kN), HIC, a3ms (g),
     * F_comp (kN), F_shear (kN), M_flexion (Nm); constrained F (kN). */
    P("VII", FRONT, FREE, KR6, 0.5, F_, 830.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 0.5, IG_PAPER_Q_HIC, 2.2, 0.1, NULL),
    P("VII", FRONT, FREE, KR6, 0.5, IG_PAPER_Q_A3MS, 14.8, 0.1, NULL),
    P("VII", FRONT, FREE, KR6, 0.5, IG_PAPER_Q_COMP, 340.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 0.5, IG_PAPER_Q_SHEAR, 200.0, 10.0, R_SHEAR),
    P("VII", FRONT, FREE, KR6, 0.5, IG_PAPER_Q_MOMENT, 6.9, 0.1, NULL),
    P("VII", FRONT, CL, KR6, 0.5, F_, 4630.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 1.0, F_, 1670.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_HIC, 11.9, 0.1, NULL),
    P("VII", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_A3MS, 30.2, 0.1, R_HEAD),
    P("VII", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_COMP, 620.0, 10.0, R_HEAD),
    P("VII", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_SHEAR, 300.0, 10.0, R_SHEAR),
    P("VII", FRONT, FREE, KR6, 1.0, IG_PAPER_Q_MOMENT, 13.8, 0.1, NULL),
    P("VII", FRONT, CL, KR6, 1.0, F_, 9250.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 1.5, F_, 2510.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_HIC, 31.4, 0.1, NULL),
    P("VII", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_A3MS, 45.2, 0.1, R_HEAD),
    P("VII", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_COMP, 900.0, 10.0, R_HEAD),
    P("VII", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_SHEAR, 450.0, 10.0, R_SHEAR),
    P("VII", FRONT, FREE, KR6, 1.5, IG_PAPER_Q_MOMENT, 20.6, 0.1, NULL),
    P("VII", FRONT, CL, KR6, 1.5, F_, 13870.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 2.0, F_, 3340.0, 10.0, NULL),
    P("VII", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_HIC, 65.1, 0.1, NULL),
    P("VII", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_A3MS, 60.2, 0.1, R_HEAD),
    P("VII", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_COMP, 1170.0, 10.0, R_HEAD),
    P("VII", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_SHEAR, 590.0, 10.0, R_SHEAR),
    P("VII", FRONT, FREE, KR6, 2.0, IG_PAPER_Q_MOMENT, 27.2, 0.1, NULL),
    P("VII", FRONT, CL, KR6, 2.0, F_, 18500.0, 10.0, NULL),
    /* Tables VIII (nose) and IX (direct neck impact), KR6, 0.5-2.0 m/s:
     * withheld in the project's copy of the paper. Outside check (issue 13,
     * "Why": an independent comparison of `ig-sim collide`, model
     * psh-6dof-1.1, with the paper's Tables VIII/IX; ours/paper per group):
     * nose free 0.87-0.90, neck free 1.00-1.07, nose constrained 0.70-0.71,
     * neck constrained 0.71-0.77. These are not the paper's values: only
     * ranges per group, so every cell of a group takes its group's lower
     * end (the largest paper value the check allows). */
    W("VIII", IG_REGION_NASAL, FREE, 0.5, 0.87, 0.90), W("VIII", IG_REGION_NASAL, FREE, 1.0, 0.87, 0.90),
    W("VIII", IG_REGION_NASAL, FREE, 1.5, 0.87, 0.90), W("VIII", IG_REGION_NASAL, FREE, 2.0, 0.87, 0.90),
    W("VIII", IG_REGION_NASAL, CL, 0.5, 0.70, 0.71),   W("VIII", IG_REGION_NASAL, CL, 1.0, 0.70, 0.71),
    W("VIII", IG_REGION_NASAL, CL, 1.5, 0.70, 0.71),   W("VIII", IG_REGION_NASAL, CL, 2.0, 0.70, 0.71),
    W("IX", IG_REGION_LARYNX, FREE, 0.5, 1.00, 1.07),  W("IX", IG_REGION_LARYNX, FREE, 1.0, 1.00, 1.07),
    W("IX", IG_REGION_LARYNX, FREE, 1.5, 1.00, 1.07),  W("IX", IG_REGION_LARYNX, FREE, 2.0, 1.00, 1.07),
    W("IX", IG_REGION_LARYNX, CL, 0.5, 0.71, 0.77),    W("IX", IG_REGION_LARYNX, CL, 1.0, 0.71, 0.77),
    W("IX", IG_REGION_LARYNX, CL, 1.5, 0.71, 0.77),    W("IX", IG_REGION_LARYNX, CL, 2.0, 0.71, 0.77),
    /* Table X (chest, KR6): unconstrained F_chest (kN), CC (mm), VC (m/s),
     * a3ms-chest (g); constrained F_chest, CC, VC. */
    P("X", CHEST, FREE, KR6, 0.5, F_, 350.0, 10.0, NULL),
    P("X", CHEST, FREE, KR6, 0.5, IG_PAPER_Q_CC, 10.3, 0.1, R_DRIVE),
    P("X", CHEST, FREE, KR6, 0.5, IG_PAPER_Q_VC, 0.01, 0.01, NULL),
    P("X", CHEST, FREE, KR6, 0.5, IG_PAPER_Q_A3MS_CHEST, 0.46, 0.01, R_CA3),
    P("X", CHEST, CL, KR6, 0.5, F_, 460.0, 10.0, NULL),
    P("X", CHEST, CL, KR6, 0.5, IG_PAPER_Q_CC, 16.5, 0.1, R_CCC),
    P("X", CHEST, CL, KR6, 0.5, IG_PAPER_Q_VC, 0.01, 0.01, R_VC),
    P("X", CHEST, FREE, KR6, 1.0, F_, 680.0, 10.0, NULL),
    P("X", CHEST, FREE, KR6, 1.0, IG_PAPER_Q_CC, 19.9, 0.1, R_DRIVE),
    P("X", CHEST, FREE, KR6, 1.0, IG_PAPER_Q_VC, 0.03, 0.01, R_VC),
    P("X", CHEST, FREE, KR6, 1.0, IG_PAPER_Q_A3MS_CHEST, 0.95, 0.01, R_CA3),
    P("X", CHEST, CL, KR6, 1.0, F_, 1010.0, 10.0, NULL),
    P("X", CHEST, CL, KR6, 1.0, IG_PAPER_Q_CC, 36.2, 0.1, R_CCC),
    P("X", CHEST, CL, KR6, 1.0, IG_PAPER_Q_VC, 0.06, 0.01, R_VC),
    P("X", CHEST, FREE, KR6, 1.5, F_, 1020.0, 10.0, NULL),
    P("X", CHEST, FREE, KR6, 1.5, IG_PAPER_Q_CC, 29.6, 0.1, R_DRIVE),
    P("X", CHEST, FREE, KR6, 1.5, IG_PAPER_Q_VC, 0.07, 0.01, R_VC),
    P("X", CHEST, FREE, KR6, 1.5, IG_PAPER_Q_A3MS_CHEST, 1.45, 0.01, R_CA3),
    P("X", CHEST, CL, KR6, 1.5, F_, 2000.0, 10.0, NULL),
    P("X", CHEST, CL, KR6, 1.5, IG_PAPER_Q_CC, 50.1, 0.1, NULL),
    P("X", CHEST, CL, KR6, 1.5, IG_PAPER_Q_VC, 0.13, 0.01, R_VC),
    P("X", CHEST, FREE, KR6, 2.0, F_, 1360.0, 10.0, R_DRIVE),
    P("X", CHEST, FREE, KR6, 2.0, IG_PAPER_Q_CC, 39.1, 0.1, R_DRIVE),
    P("X", CHEST, FREE, KR6, 2.0, IG_PAPER_Q_VC, 0.13, 0.01, R_VC),
    P("X", CHEST, FREE, KR6, 2.0, IG_PAPER_Q_A3MS_CHEST, 1.94, 0.01, R_CA3),
    P("X", CHEST, CL, KR6, 2.0, F_, 2990.0, 10.0, NULL),
    P("X", CHEST, CL, KR6, 2.0, IG_PAPER_Q_CC, 62.2, 0.1, NULL),
    P("X", CHEST, CL, KR6, 2.0, IG_PAPER_Q_VC, 0.23, 0.01, R_VC),
};

size_t ig_paper_cells(const ig_paper_cell **cells)
{
    if (cells != NULL) {
        *cells = k_cells;
    }
    return sizeof k_cells / sizeof k_cells[0];
}

const char *ig_paper_quantity_name(ig_paper_quantity q)
{
    static const char *const names[IG_PAPER_Q_COUNT] = {"F (N)",          "HIC36",          "a3ms (g)", "a_max (g)",
                                                        "F_comp (N)",     "F_shear (N)",    "M (Nm)",   "CC (mm)",
                                                        "VC (m/s)",       "a3ms chest (g)"};
    return ((unsigned)q < (unsigned)IG_PAPER_Q_COUNT) ? names[q] : "?";
}

double ig_paper_model_value(const ig_injury_indices *r, ig_paper_quantity q)
{
    switch (q) {
    case IG_PAPER_Q_FORCE:
        return r->peak_force_N;
    case IG_PAPER_Q_HIC:
        return r->hic36;
    case IG_PAPER_Q_A3MS:
        return r->a3ms_head_g;
    case IG_PAPER_Q_AMAX:
        return r->a_max_head_g;
    case IG_PAPER_Q_COMP:
        return r->neck_compression_N;
    case IG_PAPER_Q_SHEAR:
        return r->neck_shear_N;
    case IG_PAPER_Q_MOMENT:
        return r->neck_moment_Nm;
    case IG_PAPER_Q_CC:
        return r->chest_deflection_mm;
    case IG_PAPER_Q_VC:
        return r->vc_m_s;
    case IG_PAPER_Q_A3MS_CHEST:
        return r->a3ms_chest_g;
    default:
        return (double)NAN;
    }
}

static bool factor_ok(double x)
{
    return isfinite(x) && (x >= 1.0);
}

ig_status ig_paper_cell_evaluate(const ig_collision_params *p, const ig_paper_cell *cell, double u, double s,
                                 ig_paper_eval *out)
{
    if ((cell == NULL) || (out == NULL) || ((unsigned)cell->q >= (unsigned)IG_PAPER_Q_COUNT)) {
        return IG_E_ARG;
    }
    if (!factor_ok(u) || !factor_ok(s)) {
        return IG_E_RANGE;
    }
    if (cell->withheld && (strcmp(IG_COLLISION_MODEL_VERSION, IG_PAPER_WITHHELD_MODEL_VERSION) != 0)) {
        return IG_E_CONFIG;
    }
    ig_injury_indices r;
    ig_status st = ig_collision_simulate(p, cell->site, cell->mass_kg, cell->speed_m_s, cell->contact, &r, NULL);
    if (st != IG_OK) {
        return st;
    }
    ig_paper_eval e;
    e.model = ig_paper_model_value(&r, cell->q);
    e.is_force = (cell->q == IG_PAPER_Q_FORCE);
    if (cell->withheld) {
        /* the paper's value implied by the check: the default model (the
         * version the check was made against) over the group's ratio */
        double f_default = e.model;
        if (p != NULL) {
            ig_injury_indices rd;
            st = ig_collision_simulate(NULL, cell->site, cell->mass_kg, cell->speed_m_s, cell->contact, &rd, NULL);
            if (st != IG_OK) {
                return st;
            }
            f_default = ig_paper_model_value(&rd, cell->q);
        }
        e.paper = f_default / cell->ratio_lo;
        e.ratio = e.model / e.paper;
        e.accurate = false;
    } else {
        e.paper = cell->paper;
        e.ratio = (cell->paper > 0.0) ? e.model / cell->paper : (double)NAN;
        /* stated accuracy: 10 % of the paper's value plus half its last
         * printed digit (docs/model.md, "Stated accuracy") */
        double tol = IG_PAPER_ACCURACY_REL * cell->paper + 0.5 * cell->printed_unit;
        e.accurate = fabs(e.model - cell->paper) <= tol;
    }
    e.covered = e.is_force ? (e.model * u) / (s * e.paper) : (double)NAN;
    e.covers = e.is_force ? (e.covered >= 1.0) : true;
    *out = e;
    return IG_OK;
}

/* Sec. 4.3-4.4 statements that name a tolerance. Where the paper gives no
 * speed, the text says which one is used. */
static const ig_paper_statement k_statements[] = {
    {"4.3.1", "nose, unconstrained KR6 at 1.0 m/s: peak force exceeds the nasal fracture tolerance 0.34 kN",
     IG_REGION_NASAL, FREE, KR6, 1.0, F_, IG_TOL_NASAL_FORCE_N, true},
    {"4.3.1", "frontal bone, constrained KR6 at 0.5 m/s: force exceeds the 4.0 kN fracture tolerance", FRONT, CL, KR6,
     0.5, F_, IG_TOL_FRONTAL_FORCE_N, true},
    {"4.3.1", "frontal bone, unconstrained KR6 below 2 m/s: force below 4.0 kN (at 2.0 m/s)", FRONT, FREE, KR6, 2.0, F_,
     IG_TOL_FRONTAL_FORCE_N, false},
    {"4.3.1", "frontal bone, unconstrained KR6 below 2 m/s: HIC36 much lower than 650 (at 2.0 m/s)", FRONT, FREE, KR6,
     2.0, IG_PAPER_Q_HIC, 650.0, false},
    {"4.3.1", "frontal bone, unconstrained KR6 below 2 m/s: neck flexion below 190 Nm (at 2.0 m/s)", FRONT, FREE, KR6,
     2.0, IG_PAPER_Q_MOMENT, 190.0, false},
    {"4.3.2", "larynx, unconstrained KR6 at the low speeds considered (1.0 m/s): force exceeds 0.337 kN",
     IG_REGION_LARYNX, FREE, KR6, 1.0, F_, IG_TOL_LARYNX_FORCE_N, true},
    {"4.3.3", "chest, unconstrained KR6 at 2.0 m/s: CC exceeds 31 mm (medium injury)", CHEST, FREE, KR6, 2.0,
     IG_PAPER_Q_CC, 31.0, true},
    {"4.3.3", "chest, unconstrained KR6 at 2.0 m/s: force in the tolerable pain range, below 1.7 kN", CHEST, FREE, KR6,
     2.0, F_, 1700.0, false},
    {"4.3.3", "chest, unconstrained KR6 at 2.0 m/s: VC far below 0.2 m/s", CHEST, FREE, KR6, 2.0, IG_PAPER_Q_VC, 0.2,
     false},
    {"4.3.3", "chest, unconstrained KR6 at 2.0 m/s: a3ms far below 60 g", CHEST, FREE, KR6, 2.0,
     IG_PAPER_Q_A3MS_CHEST, 60.0, false},
    {"5, concl. 2", "nose, unconstrained KR3 (12 kg) in normal operation (<= 2.0 m/s, at 2.0 m/s): nasal fracture",
     IG_REGION_NASAL, FREE, 12.0, 2.0, F_, IG_TOL_NASAL_FORCE_N, true},
};

size_t ig_paper_statements(const ig_paper_statement **st)
{
    if (st != NULL) {
        *st = k_statements;
    }
    return sizeof k_statements / sizeof k_statements[0];
}

ig_status ig_paper_statement_evaluate(const ig_collision_params *p, const ig_paper_statement *st, double u,
                                      double *model_value, bool *holds, bool *covers)
{
    if ((st == NULL) || (model_value == NULL) || (holds == NULL) || (covers == NULL)) {
        return IG_E_ARG;
    }
    if (!factor_ok(u)) {
        return IG_E_RANGE;
    }
    ig_injury_indices r;
    ig_status s = ig_collision_simulate(p, st->site, st->mass_kg, st->speed_m_s, st->contact, &r, NULL);
    if (s != IG_OK) {
        return s;
    }
    double v = ig_paper_model_value(&r, st->q);
    *model_value = v;
    *holds = st->above ? (v > st->limit) : (v < st->limit);
    *covers = st->above ? ((v * u) > st->limit) : true;
    return IG_OK;
}

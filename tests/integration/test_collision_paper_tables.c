/* Validation of the collision model against the published cells of the
 * paper (Park, Song, Haddadin, Robotica): Table VII (frontal bone, both
 * cases), Table X (chest, both cases), and the simulation columns of
 * Tables III (unconstrained head) and V (unconstrained chest). The numbers
 * below are the paper's, typed from those tables (facts with their
 * citation); the tolerance is per kind of cell and is explained in
 * docs/model.md ("Validation"). Prints every comparison as a markdown row. */
#include "models/collision/ig_collision.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>

typedef enum { K_F, K_F_CL, K_HIC, K_A3, K_AMAX, K_COMP, K_SHEAR, K_MOM, K_CF, K_CC, K_VC, K_A3C } kind;

/* accepted ratio ours/paper per kind (docs/model.md, Validation) */
static const double k_lo[] = {0.88, 0.95, 0.85, 0.85, 0.85, 0.85, 0.35, 0.90, 0.95, 0.85, 0.0, 1.5};
static const double k_hi[] = {1.05, 1.06, 1.15, 1.15, 1.15, 1.15, 0.60, 1.10, 1.25, 1.25, 0.0, 2.5};
static const char *const k_name[] = {"F (kN)", "F constrained (kN)", "HIC36", "a3ms (g)", "a_max (g)",
                                     "F_comp (kN)", "F_shear (kN)", "M (Nm)", "F_chest (kN)", "CC (mm)",
                                     "VC (m/s)", "a3ms chest (g)"};

static double value(const ig_injury_indices *r, kind k)
{
    switch (k) {
    case K_F:
    case K_F_CL:
    case K_CF:
        return r->peak_force_N / 1e3;
    case K_HIC:
        return r->hic36;
    case K_A3:
        return r->a3ms_head_g;
    case K_AMAX:
        return r->a_max_head_g;
    case K_COMP:
        return r->neck_compression_N / 1e3;
    case K_SHEAR:
        return r->neck_shear_N / 1e3;
    case K_MOM:
        return r->neck_moment_Nm;
    case K_CC:
        return r->chest_deflection_mm;
    case K_VC:
        return r->vc_m_s;
    default:
        return r->a3ms_chest_g;
    }
}

static void check_cell(const char *table, ig_region site, ig_contact_case c, double mass, double v, kind k,
                       double paper)
{
    ig_injury_indices r;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, site, mass, v, c, &r, NULL), IG_OK);
    double ours = value(&r, k);
    if (k == K_VC) {
        /* VC is printed with two decimals and is near zero: compare
         * absolutely, within 0.01 m/s plus 30 % of the value */
        double tol = 0.01 + 0.3 * paper;
        printf("| %s | %s | %.1f | %.3g | %.3g | %.2f |\n", table, k_name[k], v, paper, ours,
               (paper > 0.0) ? ours / paper : 0.0);
        IG_CHECK_NEAR(ours, paper, tol);
        return;
    }
    double ratio = ours / paper;
    printf("| %s | %s | %.1f | %.3g | %.3g | %.2f |\n", table, k_name[k], v, paper, ours, ratio);
    IG_CHECK_GE(ratio, k_lo[k]);
    IG_CHECK_LE(ratio, k_hi[k]);
}

static const double k_v4[4] = {0.5, 1.0, 1.5, 2.0};

static void test_table_vii_frontal_bone(void)
{
    /* Table VII, 67 kg (KR6) */
    const double F[4] = {0.83, 1.67, 2.51, 3.34}, HIC[4] = {2.2, 11.9, 31.4, 65.1},
                 A3[4] = {14.8, 30.2, 45.2, 60.2}, COMP[4] = {0.34, 0.62, 0.90, 1.17},
                 SH[4] = {0.20, 0.30, 0.45, 0.59}, M[4] = {6.9, 13.8, 20.6, 27.2},
                 FC[4] = {4.63, 9.25, 13.87, 18.50};
    for (int i = 0; i < 4; i++) {
        check_cell("VII", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, k_v4[i], K_F, F[i]);
        check_cell("VII", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, k_v4[i], K_HIC, HIC[i]);
        check_cell("VII", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, k_v4[i], K_A3, A3[i]);
        check_cell("VII", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, k_v4[i], K_COMP, COMP[i]);
        check_cell("VII", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, k_v4[i], K_SHEAR, SH[i]);
        check_cell("VII", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, k_v4[i], K_MOM, M[i]);
        check_cell("VII", IG_REGION_FRONTAL, IG_CONTACT_CLAMPED, 67.0, k_v4[i], K_F_CL, FC[i]);
    }
}

static void test_table_x_chest(void)
{
    /* Table X, 67 kg */
    const double F[4] = {0.35, 0.68, 1.02, 1.36}, CC[4] = {10.3, 19.9, 29.6, 39.1}, VC[4] = {0.01, 0.03, 0.07, 0.13},
                 A3[4] = {0.46, 0.95, 1.45, 1.94}, FC[4] = {0.46, 1.01, 2.00, 2.99}, CCC[4] = {16.5, 36.2, 50.1, 62.2},
                 VCC[4] = {0.01, 0.06, 0.13, 0.23};
    for (int i = 0; i < 4; i++) {
        check_cell("X", IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, k_v4[i], K_CF, F[i]);
        check_cell("X", IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, k_v4[i], K_CC, CC[i]);
        check_cell("X", IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, k_v4[i], K_VC, VC[i]);
        check_cell("X", IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, k_v4[i], K_A3C, A3[i]);
        check_cell("X constr.", IG_REGION_CHEST, IG_CONTACT_CLAMPED, 67.0, k_v4[i], K_F_CL, FC[i]);
        check_cell("X constr.", IG_REGION_CHEST, IG_CONTACT_CLAMPED, 67.0, k_v4[i], K_CC, CCC[i]);
        check_cell("X constr.", IG_REGION_CHEST, IG_CONTACT_CLAMPED, 67.0, k_v4[i], K_VC, VCC[i]);
    }
}

static void test_table_iii_sim_columns(void)
{
    /* Table III, simulation columns, 67 kg (KR6) into the forehead */
    const double v[6] = {0.2, 0.7, 1.0, 1.3, 1.5, 2.0};
    const double F[6] = {0.33, 1.17, 1.67, 2.17, 2.51, 3.34}, HIC[6] = {0.2, 4.7, 11.2, 22.1, 31.2, 64.2},
                 AM[6] = {6.7, 23.6, 33.7, 43.9, 50.6, 67.5}, SH[6] = {0.06, 0.21, 0.30, 0.39, 0.45, 0.59},
                 M[6] = {2.8, 9.7, 13.8, 17.9, 20.6, 27.2};
    for (int i = 0; i < 6; i++) {
        check_cell("III", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, v[i], K_F, F[i]);
        if (v[i] >= 0.5) { /* HIC 0.2 is printed with one significant digit */
            check_cell("III", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, v[i], K_HIC, HIC[i]);
        }
        check_cell("III", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, v[i], K_AMAX, AM[i]);
        check_cell("III", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, v[i], K_SHEAR, SH[i]);
        check_cell("III", IG_REGION_FRONTAL, IG_CONTACT_FREE, 67.0, v[i], K_MOM, M[i]);
    }
}

static void test_table_v_sim_columns(void)
{
    /* Table V, simulation columns; 0.2-2.0 m/s with the KR6 (67 kg), 4.2 m/s
     * with the 4.25 kg of Fig. 9 */
    const double v[6] = {0.2, 0.7, 1.0, 1.5, 2.0, 4.2}, m[6] = {67, 67, 67, 67, 67, 4.25};
    const double F[6] = {0.15, 0.48, 0.68, 1.02, 1.36, 3.09}, CC[6] = {4.6, 14.1, 19.9, 29.6, 39.1, 58.7},
                 A3[6] = {0.17, 0.66, 0.95, 1.45, 1.94, 4.07};
    for (int i = 0; i < 5; i++) {
        check_cell("V", IG_REGION_CHEST, IG_CONTACT_FREE, m[i], v[i], K_CF, F[i]);
        check_cell("V", IG_REGION_CHEST, IG_CONTACT_FREE, m[i], v[i], K_CC, CC[i]);
        check_cell("V", IG_REGION_CHEST, IG_CONTACT_FREE, m[i], v[i], K_A3C, A3[i]);
    }
    /* the 4.2 m/s row: the paper's test robot was driven through the contact
     * (58.7 mm needs ~57 J, a free 4.25 kg at 4.2 m/s has 37 J); our drive
     * gains scale with the mass, so only an upper bound holds */
    ig_injury_indices r;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_CHEST, m[5], v[5], IG_CONTACT_FREE, &r, NULL), IG_OK);
    printf("| V | F_chest (kN) | 4.2 (4.25 kg) | %.3g | %.3g | %.2f |\n", F[5], r.peak_force_N / 1e3,
           r.peak_force_N / 1e3 / F[5]);
    printf("| V | CC (mm) | 4.2 (4.25 kg) | %.3g | %.3g | %.2f |\n", CC[5], r.chest_deflection_mm,
           r.chest_deflection_mm / CC[5]);
    printf("| V | a3ms chest (g) | 4.2 (4.25 kg) | %.3g | %.3g | %.2f |\n", A3[5], r.a3ms_chest_g,
           r.a3ms_chest_g / A3[5]);
    IG_CHECK_LE(r.chest_deflection_mm, CC[5]);
    IG_CHECK_GT(r.peak_force_N, 0.0);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    printf("| table | cell | v (m/s) | paper | ours | ratio |\n|---|---|---|---|---|---|\n");
    IG_RUN(test_table_vii_frontal_bone);
    IG_RUN(test_table_x_chest);
    IG_RUN(test_table_iii_sim_columns);
    IG_RUN(test_table_v_sim_columns);
    return ig_test_finish();
}

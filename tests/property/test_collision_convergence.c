/* Property tests of the collision model: halving the fixed RK4 step that a
 * run actually uses (ig_collision_step_s, chosen per part, contact case and
 * mass) changes no reported index by more than 0.5 % (issue 3, item 2);
 * the peak force and the chest deflection, what the safety map is made of,
 * converge far better over the map's whole mass range; and the peak force
 * grows with speed and with mass (what the bisections of
 * ig_collision_max_safe_speed and the safety map rely on). */
#include "models/collision/ig_collision.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>

#define N_IDX 11

static double idx(const ig_injury_indices *r, int i)
{
    const double v[N_IDX] = {r->peak_force_N,       r->hic36,           r->a3ms_head_g,        r->a_max_head_g,
                             r->neck_compression_N, r->neck_tension_N,  r->neck_shear_N,       r->neck_moment_Nm,
                             r->chest_deflection_mm, r->vc_m_s,         r->a3ms_chest_g};
    return v[i];
}

static const char *const k_idx_name[N_IDX] = {"F",        "HIC36",   "a3ms head", "a_max head", "neck comp.", "neck tens.",
                                              "shear",    "M_OC",    "CC",        "VC",         "a3ms chest"};

/* Runs the case at its own step and at half of it (p.step_s set below the
 * step, so the step halves exactly); a and b get the indices, h the step. */
static void run_halved(ig_region s, ig_contact_case c, double mass, double speed, ig_injury_indices *a,
                       ig_injury_indices *b, double *h)
{
    ig_collision_params p;
    ig_collision_params_default(&p);
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, s, mass, c, h), IG_OK);
    IG_CHECK_EQ_INT(ig_collision_simulate(&p, s, mass, speed, c, a, NULL), IG_OK);
    p.step_s = 0.5 * *h;
    double h2 = 0.0;
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, s, mass, c, &h2), IG_OK);
    IG_CHECK_REL(h2, 0.5 * *h, 1e-12); /* really half the step */
    IG_CHECK_EQ_INT(ig_collision_simulate(&p, s, mass, speed, c, b, NULL), IG_OK);
}

/* relative change, with indices below 0.01 (e.g. a tension of 0.005 N, a VC
 * of 0.001 m/s) compared absolutely: noise-level zeros */
static double rel_change(double x, double y)
{
    if (fabs(y) < 1e-2) {
        return (fabs(x - y) < 1e-2) ? 0.0 : 1.0;
    }
    return fabs(x - y) / fabs(y);
}

static void test_step_halving_changes_indices_less_than_half_percent(void)
{
    const double cases[][2] = {{67.0, 1.0}, {67.0, 2.0}, {4.0, 1.5}};
    double worst = 0.0;
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            double worst_part = 0.0, h = 0.0, h67 = 0.0;
            int worst_i = 0;
            for (int k = 0; k < 3; k++) {
                ig_injury_indices a, b;
                run_halved((ig_region)s, (ig_contact_case)c, cases[k][0], cases[k][1], &a, &b, &h);
                if (k == 0) {
                    h67 = h;
                }
                for (int i = 0; i < N_IDX; i++) {
                    double rel = rel_change(idx(&a, i), idx(&b, i));
                    if (rel > worst_part) {
                        worst_part = rel;
                        worst_i = i;
                    }
                    IG_CHECK_LE(rel, 0.005);
                }
            }
            printf("%-7s %-7s step %.4f ms (at 67 kg): worst change on halving %.3f %% (%s)\n",
                   ig_collision_site_name((ig_region)s), (c == 0) ? "free" : "clamped", h67 * 1e3, worst_part * 100.0,
                   k_idx_name[worst_i]);
            worst = fmax(worst, worst_part);
        }
    }
    printf("worst relative change on halving the step: %.3g %%\n", worst * 100.0);
}

static void test_force_and_deflection_converge_over_the_map_range(void)
{
    /* the safety map's inputs: 0.5-200 kg, up to 3 m/s */
    const double masses[] = {0.5, 2.0, 12.0, 67.0, 200.0};
    const double speeds[] = {0.3, 1.0, 3.0};
    double worst = 0.0;
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            for (int i = 0; i < 5; i++) {
                for (int k = 0; k < 3; k++) {
                    ig_injury_indices a, b;
                    double h = 0.0;
                    run_halved((ig_region)s, (ig_contact_case)c, masses[i], speeds[k], &a, &b, &h);
                    double rf = rel_change(a.peak_force_N, b.peak_force_N);
                    double rd = rel_change(a.chest_deflection_mm, b.chest_deflection_mm);
                    IG_CHECK_LE(rf, 5e-4);
                    IG_CHECK_LE(rd, 5e-4);
                    worst = fmax(worst, fmax(rf, rd));
                }
            }
        }
    }
    printf("peak force and CC, 0.5-200 kg, 0.3-3 m/s: worst change on halving the step %.3g %%\n", worst * 100.0);
}

static void test_force_monotone_in_speed_and_mass(void)
{
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            double prev = 0.0;
            for (int k = 1; k <= 8; k++) {
                ig_injury_indices r;
                IG_CHECK_EQ_INT(ig_collision_simulate(NULL, (ig_region)s, 67.0, 0.35 * k, (ig_contact_case)c, &r,
                                                      NULL),
                                IG_OK);
                IG_CHECK_GT(r.peak_force_N, prev);
                prev = r.peak_force_N;
            }
            prev = 0.0;
            const double masses[] = {0.5, 2.0, 8.0, 30.0, 120.0};
            for (int k = 0; k < 5; k++) {
                ig_injury_indices r;
                IG_CHECK_EQ_INT(ig_collision_simulate(NULL, (ig_region)s, masses[k], 1.0, (ig_contact_case)c, &r,
                                                      NULL),
                                IG_OK);
                IG_CHECK_GE(r.peak_force_N, prev);
                prev = r.peak_force_N;
            }
        }
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_step_halving_changes_indices_less_than_half_percent);
    IG_RUN(test_force_and_deflection_converge_over_the_map_range);
    IG_RUN(test_force_monotone_in_speed_and_mass);
    return ig_test_finish();
}

/* Property tests of the collision model: halving the fixed RK4 step
 * changes no reported index by more than 0.5 % (issue 3, item 2), and the
 * peak force grows with speed and with mass (what the bisections of
 * ig_collision_max_safe_speed and the safety map rely on). */
#include "models/collision/ig_collision.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>

static double idx(const ig_injury_indices *r, int i)
{
    const double v[] = {r->peak_force_N,       r->hic36,           r->a3ms_head_g,        r->a_max_head_g,
                        r->neck_compression_N, r->neck_tension_N,  r->neck_shear_N,       r->neck_moment_Nm,
                        r->chest_deflection_mm, r->vc_m_s,         r->a3ms_chest_g};
    return v[i];
}

static void test_step_halving_changes_indices_less_than_half_percent(void)
{
    const double cases[][2] = {{67.0, 1.0}, {67.0, 2.0}, {4.0, 1.5}};
    double worst = 0.0;
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            for (int k = 0; k < 3; k++) {
                ig_collision_params p;
                ig_collision_params_default(&p);
                ig_injury_indices a, b;
                IG_CHECK_EQ_INT(ig_collision_simulate(&p, (ig_region)s, cases[k][0], cases[k][1],
                                                      (ig_contact_case)c, &a, NULL),
                                IG_OK);
                p.step_s *= 0.5;
                IG_CHECK_EQ_INT(ig_collision_simulate(&p, (ig_region)s, cases[k][0], cases[k][1],
                                                      (ig_contact_case)c, &b, NULL),
                                IG_OK);
                for (int i = 0; i < 11; i++) {
                    double x = idx(&a, i), y = idx(&b, i);
                    /* indices below 0.1 % of their scale are noise-level zeros
                     * (e.g. a tension of 0.02 N): compared absolutely */
                    double scale = fmax(fabs(y), 1e-3);
                    double rel = fabs(x - y) / scale;
                    if (fabs(y) < 1e-2) {
                        rel = fabs(x - y) < 1e-2 ? 0.0 : 1.0;
                    }
                    if (rel > worst) {
                        worst = rel;
                    }
                    IG_CHECK_LE(rel, 0.005);
                }
            }
        }
    }
    printf("worst relative change on halving the step: %.3g %%\n", worst * 100.0);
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
    IG_RUN(test_force_monotone_in_speed_and_mass);
    return ig_test_finish();
}

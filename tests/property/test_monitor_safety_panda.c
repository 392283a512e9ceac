/* Safety property of the monitor for the panda: >= 100,000 random cases,
 * the clamped command recomputed in double and checked against ISO/TS 15066
 * and the full collision model (see test_monitor_safety_common.h). */
#include "tests/property/test_monitor_safety_common.h"

/* The monotonicity the bucket check relies on, sampled: force and chest
 * deflection non-decreasing in mass and in speed. */
static void test_model_monotone_in_mass_and_speed(void)
{
    const double masses[] = {0.6, 2.0, 7.0, 25.0, 90.0};
    const double speeds[] = {0.1, 0.4, 0.9, 1.6};
    for (int r = 1; r < (int)IG_REGION_COUNT; r++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            double prev_row[4] = {0};
            for (int i = 0; i < 5; i++) {
                double prev = 0.0;
                double prev_d = 0.0;
                for (int k = 0; k < 4; k++) {
                    ig_injury_indices ii;
                    IG_CHECK_EQ_INT(ig_collision_simulate(&g_params, (ig_region)r, masses[i], speeds[k],
                                                          (ig_contact_case)c, &ii, NULL),
                                    IG_OK);
                    IG_CHECK_GE(ii.peak_force_N, prev);            /* in speed */
                    IG_CHECK_GE(ii.peak_force_N, prev_row[k]);     /* in mass */
                    IG_CHECK_GE(ii.chest_deflection_mm, prev_d);
                    prev = ii.peak_force_N;
                    prev_d = ii.chest_deflection_mm;
                    prev_row[k] = ii.peak_force_N;
                }
            }
        }
    }
}


static void test_safety_property_panda(void)
{
    robot_case("panda", 0x5EED0001u);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    ig_collision_params_default(&g_params);
    IG_RUN(test_model_monotone_in_mass_and_speed);
    IG_RUN(test_safety_property_panda);
    return ig_test_finish();
}

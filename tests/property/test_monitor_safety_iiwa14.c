/* Safety property of the monitor for the iiwa14: >= 100,000 random cases,
 * the clamped command recomputed in double and checked against ISO/TS 15066
 * and the full collision model (see test_monitor_safety_common.h). */
#include "tests/property/test_monitor_safety_common.h"

static void test_safety_property_iiwa14(void)
{
    robot_case("iiwa14", 0x5EED0003u);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    ig_collision_params_default(&g_params);
    IG_RUN(test_safety_property_iiwa14);
    return ig_test_finish();
}

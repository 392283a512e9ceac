/* The live views' force text: a saturated or unbounded prediction must never
 * read as a plain number (host_sim/plant/ig_plant_contact.h). */
#include "host_sim/plant/ig_plant_contact.h"
#include "tests/harness/ig_test.h"

#include <math.h>

static void test_force_text_marks_unbounded_values(void)
{
    char b[16];
    IG_CHECK_STR(ig_plant_force_text(b, sizeof b, 100.2), "100 N");
    IG_CHECK_STR(ig_plant_force_text(b, sizeof b, 6552.9), "6553 N");
    IG_CHECK_STR(ig_plant_force_text(b, sizeof b, 6553.5), ">6553 N");
    IG_CHECK_STR(ig_plant_force_text(b, sizeof b, 1e30), ">6553 N");
    IG_CHECK_STR(ig_plant_force_text(b, sizeof b, NAN), ">6553 N");
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_force_text_marks_unbounded_values);
    return ig_test_finish();
}

/* A scenario's `start` gives every joint (issue 12 finding 8: 3 of 7 were
 * accepted, the other joints silently at the middle of their range): refused
 * at parse time when the scenario names its robot, by
 * ig_scenario_check_robot / ig_plant_init / ig-plant for a robot from the
 * command line, each with FILE:LINE. */
#include "host_sim/plant/ig_plant.h"
#include "host_sim/plant/ig_plant_scenario.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <stdio.h>
#include <string.h>

static ig_scenario scn;
static char err[512];

static ig_status parse(const char *text)
{
    err[0] = '\0';
    return ig_scenario_parse(text, strlen(text), "t.scn", &scn, err, sizeof err);
}

static void test_partial_start_refused_with_the_named_robot(void)
{
    IG_CHECK_EQ_INT(parse("robot panda\nstart 0 -0.3 0\n"), IG_E_CONFIG);
    IG_CHECK(strncmp(err, "t.scn:2: field 'start':", 23) == 0);
    IG_CHECK(strstr(err, "3 joint positions") != NULL);
    IG_CHECK(strstr(err, "7 joints") != NULL);
    /* the robot named after the start line */
    IG_CHECK_EQ_INT(parse("start 0 -0.3 0 -2.2 0 2.0\nrobot panda\n"), IG_E_CONFIG);
    IG_CHECK(strncmp(err, "t.scn:1: field 'start':", 23) == 0);
    IG_CHECK_EQ_INT(parse("robot panda\nstart 0 -0.3 0 -2.2 0 2.0 0.8\n"), IG_OK);
    IG_CHECK_EQ_INT(parse("robot test_2link\nstart 0.1 0.2\n"), IG_OK);
    IG_CHECK_EQ_INT(parse("robot panda\n"), IG_OK); /* no start: the documented default pose */
}

static void test_partial_start_refused_for_the_run_robot(void)
{
    const ig_robot_desc *panda = ig_robot_find("panda");
    IG_CHECK(panda != NULL);
    IG_CHECK_EQ_INT(parse("start 0 -0.3 0\n"), IG_OK); /* no robot named yet */
    IG_CHECK_EQ_INT(ig_scenario_check_robot(&scn, panda, "t.scn", err, sizeof err), IG_E_CONFIG);
    IG_CHECK(strncmp(err, "t.scn:1: field 'start': 3 joint positions, robot 'panda' has 7 joints", 68) == 0);
    static ig_plant plant;
    IG_CHECK_EQ_INT(ig_plant_init(&plant, panda, &scn, NULL, 1u), IG_E_CONFIG);
    IG_CHECK_EQ_INT(ig_scenario_check_robot(&scn, ig_robot_find("test_2link"), "t.scn", err, sizeof err),
                    IG_E_CONFIG);
    IG_CHECK_EQ_INT(ig_scenario_check_robot(&scn, NULL, "t.scn", err, sizeof err), IG_E_ARG);
}

static void test_ig_plant_refuses_before_the_bus(void)
{
    FILE *f = fopen("build/test_partial_start.scn", "w");
    IG_CHECK(f != NULL);
    if (f == NULL) {
        return;
    }
    IG_CHECK(fputs("duration_s 1\nstart 0 -0.3 0\n", f) >= 0);
    IG_CHECK(fclose(f) == 0);
    char out[4096], e[4096];
    const int rc = ig_test_proc_run_split("build/ig-plant --can vcan0 --robot panda --scenario "
                                          "build/test_partial_start.scn",
                                          out, sizeof out, e, sizeof e);
    IG_CHECK_EQ_INT(rc, 2);
    IG_CHECK(strstr(e, "build/test_partial_start.scn:2: field 'start'") != NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_partial_start_refused_with_the_named_robot);
    IG_RUN(test_partial_start_refused_for_the_run_robot);
    IG_RUN(test_ig_plant_refuses_before_the_bus);
    return ig_test_finish();
}

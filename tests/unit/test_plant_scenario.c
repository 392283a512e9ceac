/* Scenario and human-file parsers: every keyword, every error names file,
 * line and field, nothing half-applied. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host_sim/plant/ig_plant_human.h"
#include "host_sim/plant/ig_plant_scenario.h"
#include "tests/harness/ig_test.h"

static ig_scenario scn;
static char err[512];

static ig_status parse(const char *text)
{
    return ig_scenario_parse(text, strlen(text), "t.scn", &scn, err, sizeof err);
}

static void test_full_scenario(void)
{
    const char *t = "# demo\n"
                    "robot panda\n"
                    "rate_hz 500   # comment\n"
                    "duration_s 4\n"
                    "profile cia402\n"
                    "seed 42\n"
                    "start 0 -0.5 0 -2 0 1.5 0.8\n"
                    "drive lag_s 0.01 accel_rad_s2 30 quant_rad 1e-5 noise_rad 1e-6 cmd_timeout_s 0.05\n"
                    "human default\n"
                    "move_joint 0 0 0 -1.5 0 1.5 0 speed 0.5 accel 2\n"
                    "move_cart 0.6 0.0 0.45 speed 1.5 point 1 timeout_s 3\n"
                    "pause 0.25\n"
                    "payload 1.5 com 0 0 0.05\n"
                    "fault drop msg state at 1.0 for 0.1\n"
                    "fault delay msg clamped at 1.2 for 0.1 delay_ms 5\n"
                    "fault range joint 3 at 2 for 0.1 value 9\n"
                    "fault counter_jump msg command at 2.5\n"
                    "expect safe_stop within_ms 120\n";
    IG_CHECK_EQ_INT(parse(t), IG_OK);
    IG_CHECK_STR(scn.robot, "panda");
    IG_CHECK_EQ_DBL(scn.rate_hz, 500.0);
    IG_CHECK_EQ_DBL(scn.duration_s, 4.0);
    IG_CHECK_EQ_INT(scn.profile, IG_SCN_PROFILE_CIA402);
    IG_CHECK(scn.has_seed);
    IG_CHECK_EQ_U(scn.seed, 42u);
    IG_CHECK_EQ_INT(scn.n_start, 7);
    IG_CHECK_EQ_DBL(scn.start_q[3], -2.0);
    IG_CHECK_EQ_DBL(scn.drive_lag_s, 0.01);
    IG_CHECK_EQ_DBL(scn.drive_accel_rad_s2, 30.0);
    IG_CHECK_EQ_DBL(scn.drive_cmd_timeout_s, 0.05);
    IG_CHECK_STR(scn.human, "default");
    IG_CHECK_EQ_INT(scn.n_steps, 4);
    IG_CHECK_EQ_INT(scn.steps[0].kind, IG_SCN_STEP_MOVE_JOINT);
    IG_CHECK_EQ_INT(scn.steps[0].n_values, 7);
    IG_CHECK_EQ_DBL(scn.steps[0].speed, 0.5);
    IG_CHECK_EQ_DBL(scn.steps[0].accel, 2.0);
    IG_CHECK_EQ_INT(scn.steps[1].kind, IG_SCN_STEP_MOVE_CART);
    IG_CHECK_EQ_DBL(scn.steps[1].target[2], 0.45);
    IG_CHECK_EQ_INT(scn.steps[1].point, 1);
    IG_CHECK_EQ_DBL(scn.steps[1].timeout_s, 3.0);
    IG_CHECK_EQ_INT(scn.steps[1].line, 11);
    IG_CHECK_EQ_INT(scn.steps[2].kind, IG_SCN_STEP_PAUSE);
    IG_CHECK_EQ_DBL(scn.steps[2].duration_s, 0.25);
    IG_CHECK_EQ_INT(scn.steps[3].kind, IG_SCN_STEP_PAYLOAD);
    IG_CHECK_EQ_DBL(scn.steps[3].payload_com_m[2], 0.05);
    IG_CHECK_EQ_INT(scn.n_faults, 4);
    IG_CHECK_EQ_INT(scn.faults[0].kind, IG_FAULT_DROP);
    IG_CHECK_EQ_INT(scn.faults[0].msg, IG_SCN_MSG_STATE);
    IG_CHECK_EQ_INT(scn.faults[1].kind, IG_FAULT_DELAY);
    IG_CHECK_EQ_DBL(scn.faults[1].delay_ms, 5.0);
    IG_CHECK_EQ_INT(scn.faults[2].joint, 3);
    IG_CHECK_EQ_DBL(scn.faults[2].value, 9.0);
    IG_CHECK_EQ_DBL(scn.faults[3].value, 5.0); /* default jump */
    IG_CHECK(scn.expect_safe_stop);
    IG_CHECK_EQ_DBL(scn.expect_stop_within_ms, 120.0);
}

static void test_defaults(void)
{
    IG_CHECK_EQ_INT(parse(""), IG_OK);
    IG_CHECK_EQ_DBL(scn.rate_hz, 1000.0);
    IG_CHECK_EQ_DBL(scn.duration_s, 10.0);
    IG_CHECK_EQ_INT(scn.n_steps, 0);
    IG_CHECK_EQ_INT(scn.human[0], '\0');
    IG_CHECK_EQ_INT(err[0], '\0');
}

/* Each bad line gives an error naming file, line and field. */
static void expect_error(const char *text, ig_status want, const char *needle)
{
    memset(&scn, 0xA5, sizeof scn);
    ig_scenario before = scn;
    ig_status r = parse(text);
    IG_CHECK_EQ_INT(r, want);
    IG_CHECK_MSG(strstr(err, needle) != NULL, needle);
    IG_CHECK_MSG(strncmp(err, "t.scn:", 6) == 0, "error starts with the file name");
    IG_CHECK_MSG(memcmp(&before, &scn, sizeof scn) == 0, "output untouched on error");
    if (strstr(err, needle) == NULL) {
        printf("  got: %s\n", err);
    }
}

static void test_errors(void)
{
    expect_error("rate_hz 1000\nrate_hz fast\n", IG_E_FORMAT, "t.scn:2: field 'rate_hz': 'fast' is not a number");
    expect_error("rate_hz 5\n", IG_E_RANGE, "t.scn:1: field 'rate_hz': 5 is outside");
    expect_error("rate_hz nan\n", IG_E_RANGE, "field 'rate_hz'");
    expect_error("\n\nbogus 1\n", IG_E_FORMAT, "t.scn:3: field 'bogus': unknown keyword");
    expect_error("move_cart 0.5 0 0.4\n", IG_E_FORMAT, "field 'speed'");
    expect_error("move_cart 0.5 0 0.4 speed 11\n", IG_E_RANGE, "field 'speed'");
    expect_error("move_cart 0.5 0 speed 1\n", IG_E_FORMAT, "field 'move_cart'");
    expect_error("move_joint speed 1\n", IG_E_FORMAT, "field 'move_joint'");
    expect_error("move_joint 0 0 speed 1 wobble 2\n", IG_E_FORMAT, "field 'wobble'");
    expect_error("fault explode at 1\n", IG_E_FORMAT, "field 'fault': unknown kind");
    expect_error("fault drop for 1\n", IG_E_FORMAT, "field 'at'");
    expect_error("fault delay at 1\n", IG_E_FORMAT, "field 'delay_ms'");
    expect_error("fault range at 1 joint 2\n", IG_E_FORMAT, "field 'value'");
    expect_error("fault range at 1 joint 7 value 3\n", IG_E_RANGE, "field 'joint'");
    expect_error("fault drop at 1 msg bogus\n", IG_E_FORMAT, "field 'msg'");
    expect_error("fault counter_jump at 1 value 15\n", IG_E_RANGE, "field 'value'");
    expect_error("duration_s 2\nfault drop at 3\n", IG_E_RANGE, "t.scn:2: field 'at'");
    expect_error("expect safe_stop within_ms 10\n", IG_E_CONFIG, "field 'expect'");
    expect_error("profile canopen\n", IG_E_FORMAT, "field 'profile'");
    expect_error("start 1 2 3 4 5 6 7 8\n", IG_E_FORMAT, "field 'start'");
    expect_error("drive lag_s\n", IG_E_FORMAT, "field 'drive'");
    expect_error("drive lag_s 2\n", IG_E_RANGE, "field 'lag_s'");
    expect_error("seed 1.5\n", IG_E_RANGE, "field 'seed'");
    expect_error("rate_hz 100 200\n", IG_E_FORMAT, "field 'rate_hz': expected exactly one value");
    expect_error("robot pa\001nda\n", IG_E_FORMAT, "not printable");
}

static void test_limits(void)
{
    static char big[IG_SCN_MAX_STEPS * 16 + 64];
    size_t n = 0;
    for (int i = 0; i <= IG_SCN_MAX_STEPS; i++) {
        n += (size_t)snprintf(big + n, sizeof big - n, "pause 0.1\n");
    }
    IG_CHECK_EQ_INT(ig_scenario_parse(big, n, "t.scn", &scn, err, sizeof err), IG_E_FULL);
    IG_CHECK(strstr(err, "t.scn:65:") != NULL);
    /* exactly the maximum is fine */
    n -= strlen("pause 0.1\n");
    IG_CHECK_EQ_INT(ig_scenario_parse(big, n, "t.scn", &scn, err, sizeof err), IG_OK);
    IG_CHECK_EQ_INT(scn.n_steps, IG_SCN_MAX_STEPS);
    /* a text with an embedded NUL is an error, not a truncation */
    const char nul[] = "pause 1\n\0pause 2\n";
    IG_CHECK_EQ_INT(ig_scenario_parse(nul, sizeof nul - 1u, "t.scn", &scn, err, sizeof err), IG_E_FORMAT);
    /* a tiny error buffer is always terminated */
    char small[8];
    IG_CHECK_EQ_INT(ig_scenario_parse("bogus\n", 6, "t.scn", &scn, small, sizeof small), IG_E_FORMAT);
    IG_CHECK_EQ_INT(small[7], '\0');
}

/* A value num() refuses must not be used: "seed" once converted the
 * unset value of its failed parse to an integer (undefined behaviour; the
 * asan build fills unset locals with a NaN pattern and traps the cast). Each
 * refused seed is an error naming the field, and the previous scenario in
 * *out is left as it was. */
static void test_refused_seed_not_used(void)
{
    static const char *const bad[] = {"seed 1e300\n", "seed -1\n", "seed 4294967296\n", "seed nan\n",
                                      "seed x\n", "seed\n", "seed inf\n"};
    IG_CHECK_EQ_INT(parse("seed 7\n"), IG_OK);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ig_status r = parse(bad[i]);
        IG_CHECK_MSG(r == IG_E_RANGE || r == IG_E_FORMAT, bad[i]);
        IG_CHECK_MSG(strstr(err, "field 'seed'") != NULL, err);
        IG_CHECK(scn.has_seed);
        IG_CHECK_EQ_U(scn.seed, 7u);
    }
}

static void test_load_missing(void)
{
    IG_CHECK_EQ_INT(ig_scenario_load("/nonexistent/x.scn", &scn, err, sizeof err), IG_E_IO);
    IG_CHECK(strstr(err, "/nonexistent/x.scn") != NULL);
}

static void test_human(void)
{
    ig_plant_human h;
    ig_plant_human_default(&h);
    /* default: facing the robot; nose between the robot and the H-point */
    double nose[3];
    ig_plant_human_region_base(&h, IG_REGION_NASAL, nose);
    IG_CHECK_NEAR(nose[0], h.h_point_m[0] - h.region[IG_REGION_NASAL].center_m[0], 1e-12);
    IG_CHECK_NEAR(nose[2], h.h_point_m[2] + h.region[IG_REGION_NASAL].center_m[2], 1e-12);
    /* the paper's chest contact height above the H-point (Sec. 4.1) */
    IG_CHECK_EQ_DBL(h.region[IG_REGION_CHEST].center_m[2], 0.36);
    /* touching: a sphere at the nose centre touches the nose; 1 m away touches nothing */
    double gap;
    IG_CHECK_EQ_INT(ig_plant_human_touch(&h, nose, 0.01, &gap), IG_REGION_NASAL);
    IG_CHECK_LT(gap, 0.0);
    double far[3] = {nose[0] - 1.0, nose[1], nose[2]};
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        h.region[r].enabled = (r == (int)IG_REGION_NASAL);
    }
    IG_CHECK_EQ_INT(ig_plant_human_touch(&h, far, 0.01, &gap), -1);
    IG_CHECK_NEAR(gap, 1.0 - 0.01 - h.region[IG_REGION_NASAL].radius_m, 1e-9);
    /* exactly touching counts as contact */
    double edge[3] = {nose[0] - 0.01 - h.region[IG_REGION_NASAL].radius_m + 1e-12, nose[1], nose[2]};
    IG_CHECK_EQ_INT(ig_plant_human_touch(&h, edge, 0.01, NULL), IG_REGION_NASAL);
    edge[0] -= 1e-9;
    IG_CHECK_EQ_INT(ig_plant_human_touch(&h, edge, 0.01, NULL), -1);

    const char *t = "position 1 2 0\nyaw_deg 90\ncontact clamped\nregion chest none\nregion nasal 0.1 0 0.7 0.02\n";
    char e[256];
    IG_CHECK_EQ_INT(ig_plant_human_parse(t, strlen(t), "h.txt", &h, e, sizeof e), IG_OK);
    IG_CHECK_EQ_INT(h.contact, IG_CONTACT_CLAMPED);
    IG_CHECK(!h.region[IG_REGION_CHEST].enabled);
    ig_plant_human_region_base(&h, IG_REGION_NASAL, nose);
    /* yaw 90: human x = base y */
    IG_CHECK_NEAR(nose[0], 1.0, 1e-12);
    IG_CHECK_NEAR(nose[1], 2.1, 1e-12);
    const char *bad = "position 1 2\n";
    IG_CHECK_EQ_INT(ig_plant_human_parse(bad, strlen(bad), "h.txt", &h, e, sizeof e), IG_E_FORMAT);
    IG_CHECK(strstr(e, "h.txt:1: field 'position'") != NULL);
    const char *bad2 = "\nregion knee 0 0 0 0.1\n";
    IG_CHECK_EQ_INT(ig_plant_human_parse(bad2, strlen(bad2), "h.txt", &h, e, sizeof e), IG_E_FORMAT);
    IG_CHECK(strstr(e, "h.txt:2: field 'region'") != NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_full_scenario);
    IG_RUN(test_defaults);
    IG_RUN(test_errors);
    IG_RUN(test_limits);
    IG_RUN(test_refused_seed_not_used);
    IG_RUN(test_load_missing);
    IG_RUN(test_human);
    return ig_test_finish();
}

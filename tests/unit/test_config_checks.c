/* The configuration file's whole-file checks (issue 12 findings 7 and 8):
 * every CAN id once across profiles and directions, node ids once, each
 * refusal with FILE:LINE: KEY; decimal-only floats; settings that weaken a
 * default only with `override.KEY = REASON` (listed for ig-audit). */
#include "firmware/targets/linux/ig_config_file.h"
#include "models/core/ig_model_uncertainty.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <stdio.h>
#include <string.h>

static ig_target_settings s;
static char err[512];

static void fresh(ig_app_profile profile)
{
    memset(&s, 0, sizeof s);
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK(r != NULL);
    IG_CHECK_EQ_INT(ig_app_config_default(&s.app, r, profile, 1000u), IG_OK);
    ig_target_settings_defaults(&s);
    err[0] = '\0';
}

static ig_status parse(const char *text)
{
    return ig_config_parse(text, strlen(text), "cell.conf", &s, err, sizeof err);
}

/* text is refused with an error that starts with prefix and names want */
static void refused(const char *text, const char *prefix, const char *want)
{
    fresh(IG_APP_PROFILE_CIA402);
    const ig_status st = parse(text);
    IG_CHECK_MSG(st != IG_OK, text);
    IG_CHECK_MSG(strncmp(err, prefix, strlen(prefix)) == 0, err);
    IG_CHECK_MSG(strstr(err, want) != NULL, err);
}

static void accepted(const char *text)
{
    fresh(IG_APP_PROFILE_CIA402);
    const ig_status st = parse(text);
    IG_CHECK_MSG(st == IG_OK, err);
}

static void test_can_ids_unique_across_profiles_and_directions(void)
{
    refused("cia402.sync_id = 0x100\n", "cell.conf:1: cia402.sync_id:", "STATUS");
    refused("latency_s = 0.01\ncia402.joint0.tpdo_id = 0x110\n", "cell.conf:2: cia402.joint0.tpdo_id:", "JOINT_STATE");
    refused("cia402.joint3.rpdo_id = 0x108\n", "cell.conf:1: cia402.joint3.rpdo_id:", "VEL_CLAMPED");
    refused("cia402.joint4.rpdo_id = 0x160\n", "cell.conf:1: cia402.joint4.rpdo_id:", "FAULT_RESET");
    /* CiA 402 ids among themselves, the later line is named */
    refused("cia402.joint1.tpdo_id = 0x290\ncia402.joint2.rpdo_id = 0x290\n", "cell.conf:2: cia402.joint2.rpdo_id:",
            "joint 1's CiA 402 TPDO");
    refused("cia402.joint1.tpdo_id = 0x302\n", "cell.conf:1: cia402.joint1.tpdo_id:", "joint 1's CiA 402 RPDO");
    refused("cia402.sync_id = 0x281\n", "cell.conf:1: cia402.sync_id:", "TPDO");
    /* a drive's heartbeat (0x700 + node id) */
    refused("cia402.joint2.tpdo_id = 0x703\n", "cell.conf:1: cia402.joint2.tpdo_id:", "heartbeat");
    /* the CAN stop output */
    refused("stop_output = can:0x120\n", "cell.conf:1: stop_output:", "VEL_REQUEST");
    refused("stop_output = can:0x080\n", "cell.conf:1: stop_output:", "SYNC");
    /* also in the native profile: ids are unique across profiles */
    fresh(IG_APP_PROFILE_NATIVE);
    IG_CHECK(parse("cia402.sync_id = 0x100\n") == IG_E_CONFIG);
    IG_CHECK(strstr(err, "cell.conf:1: cia402.sync_id") != NULL);
    /* a clash with another joint's default id: the line that made it */
    refused("latency_s = 0.01\n\ncia402.joint1.tpdo_id = 0x281\n", "cell.conf:3: cia402.joint1.tpdo_id:",
            "joint 0's CiA 402 TPDO");
    /* an index alias (joint00, zone.00) is not a second name for a key: it
     * would let one setting be given twice */
    refused("cia402.joint0.tpdo_id = 0x1A1\ncia402.joint00.tpdo_id = 0x1A2\n", "cell.conf:2: cia402.joint00.tpdo_id:",
            "unknown key");
    refused("zone.00.nasal = 1 2\n", "cell.conf:1: zone.00.nasal:", "unknown key");
    /* free ids are fine */
    accepted("cia402.sync_id = 0x081\ncia402.joint0.tpdo_id = 0x1A1\nstop_output = can:0x7F0\n");
}

static void test_node_ids_unique(void)
{
    refused("cia402.joint1.node_id = 1\n", "cell.conf:1: cia402.joint1.node_id:", "joint 0's");
    refused("cia402.joint0.node_id = 9\ncia402.joint6.node_id = 9\n", "cell.conf:2: cia402.joint6.node_id:",
            "node id 9");
    accepted("cia402.joint0.node_id = 9\ncia402.joint0.tpdo_id = 0x289\ncia402.joint0.rpdo_id = 0x309\n");
}

static void test_command_line_sync_id(void)
{
    fresh(IG_APP_PROFILE_NATIVE);
    IG_CHECK_EQ_INT(ig_config_check_ids(&s, 0x108, "--sync-id", err, sizeof err), IG_E_CONFIG);
    IG_CHECK(strncmp(err, "--sync-id: CAN id 0x108", 23) == 0);
    IG_CHECK_EQ_INT(ig_config_check_ids(&s, 0x080, "--sync-id", err, sizeof err), IG_OK); /* the SYNC itself */
    IG_CHECK_EQ_INT(ig_config_check_ids(&s, -1, NULL, err, sizeof err), IG_OK);
}

static void test_numbers_as_documented(void)
{
    refused("latency_s = 0x1p-7\n", "cell.conf:1: latency_s:", "decimal only");
    refused("zone.0.nasal = 0x1p0 2\n", "cell.conf:1: zone.0.nasal:", "");
    refused("latency_s = 1e-2x\n", "cell.conf:1: latency_s:", "");
    /* integers: decimal or 0x hex, a leading zero is not octal */
    fresh(IG_APP_PROFILE_CIA402);
    IG_CHECK_EQ_INT(parse("stale_cycles = 010\nstartup_cycles = 0x10\n"), IG_OK);
    IG_CHECK_EQ_U(s.app.monitor.stale_cycles, 10u);
    IG_CHECK_EQ_U(s.app.monitor.startup_cycles, 16u);
}

static void test_weakening_needs_an_override(void)
{
    refused("force_limit_N.nasal = 100000\n", "cell.conf:1: force_limit_N.nasal:", "override.force_limit_N.nasal");
    refused("model_uncertainty_factor = 1\n", "cell.conf:1: model_uncertainty_factor:", "override.");
    refused("chest_deflection_limit_mm = 30\n", "cell.conf:1: chest_deflection_limit_mm:", "override.");
    refused("guard.nasal = no\n", "cell.conf:1: guard.nasal:", "override.");
    refused("contact.free = no\n", "cell.conf:1: contact.free:", "override.");
    /* stronger than the default: no override needed, and none allowed */
    accepted("force_limit_N.nasal = 300\nmodel_uncertainty_factor = 3\nguard.frontal = yes\n"); /* 3 > the default */
    accepted("force_limit_N.larynx = 337\n"); /* exactly the published value */
    refused("force_limit_N.nasal = 300\noverride.force_limit_N.nasal = because\n",
            "cell.conf:2: override.force_limit_N.nasal:", "does not weaken");
    refused("override.latency_s = x\n", "cell.conf:1: override.latency_s:", "does not weaken");
    refused("override.nonsense = x\n", "cell.conf:1: override.nonsense:", "unknown key");
    refused("override.guard.nasal = a\noverride.guard.nasal = b\nguard.nasal = no\n",
            "cell.conf:2: override.guard.nasal:", "set twice");
    /* with the override: accepted and listed */
    fresh(IG_APP_PROFILE_NATIVE);
    IG_CHECK_EQ_INT(parse("force_limit_N.nasal = 400\n"
                          "model_uncertainty_factor = 1.2\n"
                          "override.model_uncertainty_factor = validated by drop tests, report T-9\n"
                          "override.force_limit_N.nasal = pain threshold study PS-4\n"),
                    IG_OK);
    IG_CHECK_EQ_DBL(s.app.monitor.force_limit_N[IG_REGION_NASAL], 400.0f);
    IG_CHECK_EQ_INT(s.n_weakened, 2);
    IG_CHECK_STR(s.weakened[0].key, "force_limit_N.nasal");
    IG_CHECK_EQ_U(s.weakened[0].line, 1u);
    IG_CHECK_EQ_U(s.weakened[0].override_line, 4u);
    IG_CHECK_STR(s.weakened[0].reason, "pain threshold study PS-4");
    IG_CHECK(strstr(s.weakened[0].reference, "340") != NULL);
    IG_CHECK_STR(s.weakened[1].key, "model_uncertainty_factor");
    char u_default[32];
    (void)snprintf(u_default, sizeof u_default, "default %g", IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT);
    IG_CHECK(strstr(s.weakened[1].reference, u_default) != NULL);
    /* nothing weakened: empty list */
    fresh(IG_APP_PROFILE_NATIVE);
    IG_CHECK_EQ_INT(parse("latency_s = 0.01\n"), IG_OK);
    IG_CHECK_EQ_INT(s.n_weakened, 0);
}

static void test_documented(void)
{
    static char buf[200000];
    IG_CHECK(ig_test_proc_read_file("docs/configuration.md", buf, sizeof buf) > 0u);
    IG_CHECK(strstr(buf, "### Overrides") != NULL);
    IG_CHECK(strstr(buf, "override.force_limit_N.nasal = ") != NULL);
    IG_CHECK(strstr(buf, "across profiles and directions") != NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_can_ids_unique_across_profiles_and_directions);
    IG_RUN(test_node_ids_unique);
    IG_RUN(test_command_line_sync_id);
    IG_RUN(test_numbers_as_documented);
    IG_RUN(test_weakening_needs_an_override);
    IG_RUN(test_documented);
    return ig_test_finish();
}

/* ig-audit flags settings weaker than the defaults (issue 12 finding 8):
 * with --config, both `ig-audit log` and `ig-audit design` list every
 * override (key, value, what it weakens, the reason, the lines) in
 * report.md and on stdout; a file that weakens without an override is
 * refused with FILE:LINE. Runs build/ig-audit on a log from the target's
 * writer (ig_audit_loggen). */
#include "host_sim/audit/ig_audit_loggen.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char g_out[16384], g_err[8192], g_report[200000];
static const char *const k_log = "build/test_audit_weakened.log";
static const char *const k_weak = "build/test_audit_weakened.conf";
static const char *const k_plain = "build/test_audit_plain.conf";
static const char *const k_bad = "build/test_audit_bad.conf";

static bool write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return false;
    }
    const bool ok = fputs(text, f) >= 0;
    return (fclose(f) == 0) && ok;
}

static void setup(void)
{
    FILE *fp = fopen(k_log, "w");
    IG_CHECK(fp != NULL);
    if (fp == NULL) {
        return;
    }
    ig_audit_loggen_opts o;
    ig_audit_loggen_defaults(&o, ig_robot_find("panda"));
    o.cycles = 120u;
    ig_app_config cfg;
    (void)ig_audit_loggen_run(&o, fp, &cfg);
    IG_CHECK(fclose(fp) == 0);
    IG_CHECK(write_text(k_weak, "latency_s = 0.004\n"
                                "force_limit_N.nasal = 400\n"
                                "model_uncertainty_factor = 1.2\n"
                                "override.force_limit_N.nasal = pain threshold study PS-4\n"
                                "override.model_uncertainty_factor = drop tests T-9 on this arm\n"));
    IG_CHECK(write_text(k_plain, "force_limit_N.nasal = 300\n"));
    IG_CHECK(write_text(k_bad, "latency_s = 0.004\nforce_limit_N.nasal = 100000\n"));
}

static void test_log_audit_flags_overrides(void)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "build/ig-audit log %s --robot panda --config %s --out build/test_audit_weak_log --quiet",
             k_log, k_weak);
    const int rc = ig_test_proc_run_split(cmd, g_out, sizeof g_out, g_err, sizeof g_err);
    IG_CHECK_MSG((rc == 0) || (rc == 1), g_err); /* ran (findings or not) */
    IG_CHECK(strstr(g_out, "WEAKENED force_limit_N.nasal = 400 N") != NULL);
    IG_CHECK(strstr(g_out, "pain threshold study PS-4") != NULL);
    IG_CHECK(strstr(g_out, "WEAKENED model_uncertainty_factor = 1.2") != NULL);
    IG_CHECK(ig_test_proc_read_file("build/test_audit_weak_log/report.md", g_report, sizeof g_report) > 0u);
    IG_CHECK(strstr(g_report, "## Settings weaker than the defaults") != NULL);
    IG_CHECK(strstr(g_report, "**2 setting(s)") != NULL);
    IG_CHECK(strstr(g_report, "| `force_limit_N.nasal` | 400 N | published tolerance 340 N") != NULL);
    IG_CHECK(strstr(g_report, "drop tests T-9 on this arm | 3, override 5 |") != NULL);
}

static void test_log_audit_says_none(void)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "build/ig-audit log %s --robot panda --config %s --out build/test_audit_plain_log --quiet",
             k_log, k_plain);
    (void)ig_test_proc_run_split(cmd, g_out, sizeof g_out, g_err, sizeof g_err);
    IG_CHECK(strstr(g_out, "WEAKENED") == NULL);
    IG_CHECK(ig_test_proc_read_file("build/test_audit_plain_log/report.md", g_report, sizeof g_report) > 0u);
    IG_CHECK(strstr(g_report, "None in `build/test_audit_plain.conf`") != NULL);
}

static void test_weakening_without_override_is_refused(void)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "build/ig-audit log %s --robot panda --config %s --out build/test_audit_bad_log --quiet",
             k_log, k_bad);
    IG_CHECK_EQ_INT(ig_test_proc_run_split(cmd, g_out, sizeof g_out, g_err, sizeof g_err), 2);
    IG_CHECK(strstr(g_err, "build/test_audit_bad.conf:2: force_limit_N.nasal:") != NULL);
}

static void test_design_audit_flags_overrides(void)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd,
             "build/ig-audit design --robot panda --config %s --samples 200 --out build/test_audit_weak_design --quiet",
             k_weak);
    IG_CHECK_EQ_INT(ig_test_proc_run_split(cmd, g_out, sizeof g_out, g_err, sizeof g_err), 0);
    IG_CHECK(strstr(g_out, "WEAKENED force_limit_N.nasal") != NULL);
    IG_CHECK(ig_test_proc_read_file("build/test_audit_weak_design/report.md", g_report, sizeof g_report) > 0u);
    IG_CHECK(strstr(g_report, "pain threshold study PS-4") != NULL);
    /* the file's limits are the ones audited */
    IG_CHECK(strstr(g_report, "model-uncertainty factor | 1.200") != NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    setup();
    IG_RUN(test_log_audit_flags_overrides);
    IG_RUN(test_log_audit_says_none);
    IG_RUN(test_weakening_without_override_is_refused);
    IG_RUN(test_design_audit_flags_overrides);
    return ig_test_finish();
}

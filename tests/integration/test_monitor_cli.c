/* Integration test of `ig-sim limit` (issue 5, "Proof" d): the JSON output
 * carries every decision of the step, its numbers agree with each other
 * and with a monitor run in this process, and bad arguments exit 2 with a
 * one-line message. Runs build/ig-sim from the repository root (as `make
 * test` does). */
#include "firmware/monitor/ig_monitor.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define READY "0,-0.785398,0,-2.356194,0,1.570796,0.785398"

static char g_buf[65536];

/* Runs a shell command, captures stdout (and stderr when merge), returns the exit status. */
static int run(const char *cmd, bool merge)
{
    return ig_test_proc_run(cmd, merge ? IG_TEST_PROC_MERGE : IG_TEST_PROC_DROP, g_buf, sizeof g_buf);
}

/* The number after "key": (first occurrence at or after from). */
static double json_num(const char *from, const char *key)
{
    char pat[128];
    (void)snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(from, pat);
    if (p == NULL) {
        return NAN;
    }
    return strtod(p + strlen(pat), NULL);
}

static void test_json_has_every_decision(void)
{
    int rc = run("build/ig-sim limit --robot panda --q " READY " --dq-cmd 0.8,0.8,0,-0.8,0,0.8,0 --json", false);
    IG_CHECK_EQ_INT(rc, 0);
    const char *keys[] = {"\"alpha\"", "\"limiting_point\"", "\"limiting_region\"", "\"reflected_mass_kg\"",
                          "\"predicted_force_N\"", "\"v_allowed_m_s\"", "\"state\"", "\"fault\"", "\"stop_output\"",
                          "\"dq_out_rad_s\"", "\"points\"", "\"impact_speed_m_s\"", "\"allowance_m_s\""};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        IG_CHECK_MSG(strstr(g_buf, keys[i]) != NULL, keys[i]);
    }
    IG_CHECK(strstr(g_buf, "\"state\": \"run\"") != NULL);
    double alpha = json_num(g_buf, "alpha");
    IG_CHECK(alpha > 0.0 && alpha < 1.0); /* this command is clamped */
    IG_CHECK(strstr(g_buf, "\"limiting_region\": \"nasal\"") != NULL ||
             strstr(g_buf, "\"limiting_region\": \"larynx\"") != NULL ||
             strstr(g_buf, "\"limiting_region\": \"chest\"") != NULL);
    /* the limiting element's (point or capsule) impact speed sits at its allowed speed */
    double v_allowed = json_num(g_buf, "limiting_element_v_allowed_m_s");
    double v_imp = json_num(g_buf, "limiting_element_impact_speed_m_s");
    IG_CHECK_LE(v_imp, v_allowed);
    /* at it, unless the energy of the heavier masses binds first (docs/monitor.md) */
    IG_CHECK_GE(v_imp, v_allowed * 0.9);
    /* dq_out = alpha * dq_cmd */
    const char *o = strstr(g_buf, "\"dq_out_rad_s\": [");
    IG_CHECK(o != NULL);
    if (o != NULL) {
        double d0 = strtod(o + strlen("\"dq_out_rad_s\": ["), NULL);
        IG_CHECK_NEAR(d0, alpha * 0.8, 1e-6);
    }
}

/* The same decision computed in this process: run the monitor the way the
 * command documents (start-up at standstill, then one step). */
static void test_matches_an_in_process_monitor(void)
{
    int rc = run("build/ig-sim limit --robot ur5e --q 0.3,-1.2,1.1,-1.5,-1.57,0 --dq-cmd 0.5,-0.6,0.7,0.2,0.3,0 --json",
                 false);
    IG_CHECK_EQ_INT(rc, 0);
    double alpha_cli = json_num(g_buf, "alpha");
    static ig_monitor_config cfg;
    static ig_monitor_state st;
    static ig_monitor_inputs in;
    static ig_monitor_outputs out;
    const ig_robot_desc *d = ig_robot_find("ur5e");
    ig_monitor_config_default(&cfg, d);
    IG_CHECK_EQ_INT(ig_monitor_init(&st, &cfg), IG_OK);
    const float q[6] = {0.3f, -1.2f, 1.1f, -1.5f, -1.57f, 0.0f};
    const float c[6] = {0.5f, -0.6f, 0.7f, 0.2f, 0.3f, 0.0f};
    ig_monitor_inputs_clear(&in);
    for (int k = 0; k <= (int)cfg.startup_cycles + 1; k++) {
        bool last = (k == (int)cfg.startup_cycles + 1);
        for (int j = 0; j < 6; j++) {
            in.q_rad[j] = q[j];
            in.dq_rad_s[j] = 0.0f;
            in.meas_age_cycles[j] = 0u;
            in.dq_cmd_rad_s[j] = last ? c[j] : 0.0f;
            in.cmd_age_cycles[j] = 0u;
        }
        ig_monitor_step(&st, &in, &out);
    }
    IG_CHECK_EQ_INT(out.state, IG_MONITOR_RUN);
    IG_CHECK_NEAR(alpha_cli, out.alpha, 1e-7);
}

static void test_payload_lowers_alpha(void)
{
    IG_CHECK_EQ_INT(run("build/ig-sim limit --robot panda --q " READY " --dq-cmd 0.5,0.5,0,-0.5,0,0.5,0 --json", false), 0);
    double a0 = json_num(g_buf, "alpha");
    IG_CHECK_EQ_INT(
        run("build/ig-sim limit --robot panda --q " READY " --dq-cmd 0.5,0.5,0,-0.5,0,0.5,0 --payload 2.5 --json", false),
        0);
    double a1 = json_num(g_buf, "alpha");
    IG_CHECK(strstr(g_buf, "\"payload_mass_kg\": 2.5") != NULL);
    IG_CHECK_LE(a1, a0);
    IG_CHECK_LT(a1, 1.0);
}

static void test_text_output(void)
{
    IG_CHECK_EQ_INT(run("build/ig-sim limit --robot iiwa14 --q 0,0.5,0,-1,0,0.8,0 --dq-cmd 0.3,0.3,0,0.3,0,0.3,0", false), 0);
    IG_CHECK(strstr(g_buf, "alpha") != NULL);
    IG_CHECK(strstr(g_buf, "limiting point") != NULL);
    IG_CHECK(strstr(g_buf, "state run") != NULL);
    IG_CHECK_EQ_INT(run("build/ig-sim limit --help", false), 0);
    IG_CHECK(strstr(g_buf, "usage") != NULL);
}

static void test_bad_arguments_exit_2(void)
{
    const char *bad[] = {
        "build/ig-sim limit",
        "build/ig-sim limit --robot nosuch --q 0 --dq-cmd 0",
        "build/ig-sim limit --robot panda --q 0,0,0 --dq-cmd 0,0,0,0,0,0,0",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0,0,0,0,0,0",
        "build/ig-sim limit --robot panda --q " READY,
        "build/ig-sim limit --robot panda --q 0,x,0,-2,0,1.5,0 --dq-cmd 0,0,0,0,0,0,0",
        "build/ig-sim limit --robot panda --q 0,-0.8,0,-2.3,0,1.5,0, --dq-cmd 0,0,0,0,0,0,0",
        "build/ig-sim limit --robot panda --q 9,-0.8,0,-2.3,0,1.5,0 --dq-cmd 0,0,0,0,0,0,0",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd 99,0,0,0,0,0,0",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0,0,0,0,0,0,0 --payload -1",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0,0,0,0,0,0,0 --payload 50",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0,0,0,0,0,0,0 --payload abc",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0,0,0,0,0,0,0 --basis foo",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0,0,0,0,0,0,0 --bogus",
        "build/ig-sim limit --robot panda --q " READY " --dq-cmd nan,0,0,0,0,0,0",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = run(bad[i], true);
        if (!IG_CHECK_EQ_INT(rc, 2)) {
            printf("  command: %s\n", bad[i]);
        }
        /* one line naming what was wrong */
        IG_CHECK(strstr(g_buf, "ig-sim limit:") != NULL);
        IG_CHECK(strchr(g_buf, '\n') == strrchr(g_buf, '\n'));
    }
}

static void test_bases(void)
{
    double a[3];
    const char *b[3] = {"map", "iso", "min"};
    for (int i = 0; i < 3; i++) {
        char cmd[512];
        (void)snprintf(cmd, sizeof cmd,
                       "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0.3,0.3,0,-0.3,0,0.3,0 --basis %s --json",
                       b[i]);
        IG_CHECK_EQ_INT(run(cmd, false), 0);
        a[i] = json_num(g_buf, "alpha");
    }
    IG_CHECK_LE(a[2], fmin(a[0], a[1]) + 1e-7);
}

/* The text after "key": in the n-th (0-based) object that has key, from from. */
static const char *nth_key(const char *from, const char *key, int n)
{
    char pat[128];
    (void)snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(from, pat);
    for (int i = 0; (i < n) && (p != NULL); i++) {
        p = strstr(p + 1, pat);
    }
    return (p != NULL) ? p + strlen(pat) : NULL;
}

/* A region the configuration does not guard has no limit: null in JSON,
 * "not guarded" in the text, never the monitor's 100 m/s placeholder. */
static void test_unguarded_region_has_no_limit(void)
{
    static ig_monitor_config cfg;
    const ig_robot_desc *d = ig_robot_find("panda");
    ig_monitor_config_default(&cfg, d);
    IG_CHECK(!cfg.region_guarded[IG_REGION_FRONTAL]); /* the default this test relies on */
    IG_CHECK(cfg.region_guarded[IG_REGION_NASAL]);
    for (int frontal = 0; frontal < 2; frontal++) {
        char cmd[512];
        (void)snprintf(cmd, sizeof cmd, "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0.8,0.8,0,-0.8,0,0.8,0 --json%s",
                       frontal ? " --frontal" : "");
        IG_CHECK_EQ_INT(run(cmd, false), 0);
        const char *g = nth_key(g_buf, "region_guarded", 0);
        IG_CHECK(g != NULL);
        if (g != NULL) {
            IG_CHECK(strncmp(g, frontal ? "{\"frontal\": true" : "{\"frontal\": false", frontal ? 16u : 17u) == 0);
        }
        for (int p = 0; p < (int)d->n_points; p++) {
            const char *a = nth_key(g_buf, "allowed_speed_m_s", p);
            if (!IG_CHECK(a != NULL)) {
                return;
            }
            IG_CHECK(strncmp(a, "{\"frontal\": ", 12u) == 0);
            const char *v = a + 12;
            if (frontal) {
                const double x = strtod(v, NULL);
                IG_CHECK(strncmp(v, "null", 4u) != 0);
                IG_CHECK_GT(x, 0.0);
                IG_CHECK_LT(x, 10.0); /* a real limit, below the collision model's speed range */
            } else {
                IG_CHECK(strncmp(v, "null", 4u) == 0);
            }
            /* a guarded region keeps its number */
            const char *n = strstr(a, "\"nasal\": ");
            IG_CHECK(n != NULL);
            if (n != NULL) {
                IG_CHECK(strncmp(n + 9, "null", 4u) != 0);
                IG_CHECK_LT(strtod(n + 9, NULL), 10.0);
            }
            /* nor a force limit of 0 N or a predicted force for it */
            const char *fl = nth_key(g_buf, "force_limit_N", p);
            IG_CHECK(fl != NULL);
            if (fl != NULL) {
                IG_CHECK((strncmp(fl, "{\"frontal\": null", 16u) == 0) == !frontal);
            }
        }
        IG_CHECK(strstr(g_buf, ": 100,") == NULL);
        IG_CHECK(strstr(g_buf, ": 100}") == NULL);
        (void)snprintf(cmd, sizeof cmd, "build/ig-sim limit --robot panda --q " READY " --dq-cmd 0.8,0.8,0,-0.8,0,0.8,0%s",
                       frontal ? " --frontal" : "");
        IG_CHECK_EQ_INT(run(cmd, false), 0);
        IG_CHECK((strstr(g_buf, "not guarded") != NULL) == !frontal);
        IG_CHECK(strstr(g_buf, "allowed speed m/s per region") != NULL);
        IG_CHECK(strstr(g_buf, "100.0000") == NULL);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_json_has_every_decision);
    IG_RUN(test_matches_an_in_process_monitor);
    IG_RUN(test_payload_lowers_alpha);
    IG_RUN(test_text_output);
    IG_RUN(test_bad_arguments_exit_2);
    IG_RUN(test_bases);
    IG_RUN(test_unguarded_region_has_no_limit);
    return ig_test_finish();
}

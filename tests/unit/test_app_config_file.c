/* Tests of the Linux target's configuration file parser
 * (firmware/targets/linux/ig_config_file.c): values applied, every error
 * names file, line and key, nothing applied on error. */
#include "firmware/targets/linux/ig_config_file.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EXPECT_ST(call, want)              \
    do {                                   \
        const int st_ = (int)(call);       \
        IG_CHECK_EQ_INT(st_, (int)(want)); \
    } while (0)

static ig_target_settings s;
static ig_target_settings before;
static char err[512];

static void fresh(void)
{
    memset(&s, 0, sizeof s);
    const ig_robot_desc *r = ig_robot_find("test_2link");
    IG_CHECK(r != NULL);
    EXPECT_ST(ig_app_config_default(&s.app, r, IG_APP_PROFILE_CIA402, 500u), IG_OK);
    ig_target_settings_defaults(&s);
    err[0] = '\0';
}

static ig_status parse(const char *text)
{
    return ig_config_parse(text, strlen(text), "cell.conf", &s, err, sizeof err);
}

static void test_values_applied(void)
{
    fresh();
    before = s;
    const char *text = "# a cell\n"
                       "latency_s = 0.012   # measured 2026-01\n"
                       "\n"
                       "  cart_accel_max_m_s2=9.5\r\n"
                       "basis = iso\n"
                       "guard.frontal = yes\n"
                       "contact.clamped = no\n"
                       "force_limit_N.nasal = 300\n"
                       "zone.1.chest = 0.9 1.4\n"
                       "stale_cycles = 0x4\n"
                       "bus.fd = true\n"
                       "bus.data_bitrate = 5000000\n"
                       "cia402.joint1.counts_per_rad = -81487.3\n"
                       "cia402.joint1.tpdo_id = 0x1A2\n"
                       "cia402.sync_id = 0x80\n"
                       "stop_output = file:/tmp/ig_stop_value\n"
                       "watchdog_device = /dev/watchdog\n"
                       "sched_fifo_priority = 80\n"
                       "override.contact.clamped = no clamping: open cell, risk assessment RA-3\n";
    EXPECT_ST(parse(text), IG_OK);
    /* the weakened setting is listed with its override (ig-audit reports it) */
    IG_CHECK_EQ_INT(s.n_weakened, 1);
    IG_CHECK_STR(s.weakened[0].key, "contact.clamped");
    IG_CHECK_STR(s.weakened[0].reason, "no clamping: open cell, risk assessment RA-3");
    IG_CHECK_EQ_U(s.weakened[0].line, 7u);
    IG_CHECK_EQ_U(s.weakened[0].override_line, 19u);
    IG_CHECK_EQ_DBL(s.app.monitor.latency_s, 0.012f);
    IG_CHECK_EQ_DBL(s.app.monitor.cart_accel_max_m_s2, 9.5f);
    IG_CHECK_EQ_INT(s.app.monitor.basis, IG_MONITOR_BASIS_ISO);
    IG_CHECK(s.app.monitor.region_guarded[IG_REGION_FRONTAL]);
    IG_CHECK(!s.app.monitor.contact_guarded[IG_CONTACT_CLAMPED]);
    IG_CHECK_EQ_DBL(s.app.monitor.force_limit_N[IG_REGION_NASAL], 300.0f);
    IG_CHECK(s.app.monitor.zone[1][IG_REGION_CHEST].enabled);
    IG_CHECK_EQ_DBL(s.app.monitor.zone[1][IG_REGION_CHEST].z_min_m, 0.9f);
    IG_CHECK_EQ_DBL(s.app.monitor.zone[1][IG_REGION_CHEST].z_max_m, 1.4f);
    IG_CHECK_EQ_U(s.app.monitor.stale_cycles, 4u);
    IG_CHECK(s.app.bus.fd);
    IG_CHECK_EQ_U(s.app.bus.data_bps, 5000000u);
    IG_CHECK_EQ_DBL(s.app.cia402.joint[1].counts_per_rad, -81487.3);
    IG_CHECK_EQ_U(s.app.cia402.joint[1].tpdo_id, 0x1A2u);
    IG_CHECK_EQ_U(s.app.cia402.sync_id, 0x80u);
    IG_CHECK_EQ_INT(s.stop_kind, IG_LINUX_STOP_FILE);
    IG_CHECK_STR(s.stop_path, "/tmp/ig_stop_value");
    IG_CHECK_STR(s.watchdog_path, "/dev/watchdog");
    IG_CHECK_EQ_INT(s.sched_fifo_priority, 80);
    /* where each key was set */
    IG_CHECK_EQ_U(ig_config_line_of(&s, "latency_s"), 2u);
    IG_CHECK_EQ_U(ig_config_line_of(&s, "cart_accel_max_m_s2"), 4u);
    IG_CHECK_EQ_U(ig_config_line_of(&s, "zone.*"), 9u);
    IG_CHECK_EQ_U(ig_config_line_of(&s, "startup_cycles"), 0u);
    /* untouched keys keep their defaults */
    IG_CHECK_EQ_U(s.app.monitor.startup_cycles, before.app.monitor.startup_cycles);
}

static void test_stop_output_forms(void)
{
    fresh();
    EXPECT_ST(parse("stop_output = can:0x1F0\n"), IG_OK);
    IG_CHECK_EQ_INT(s.stop_kind, IG_LINUX_STOP_CAN);
    IG_CHECK_EQ_U(s.stop_can_id, 0x1F0u);
    fresh();
    EXPECT_ST(parse("stop_output = none\nwatchdog_device = none"), IG_OK); /* no final newline */
    IG_CHECK_EQ_INT(s.stop_kind, IG_LINUX_STOP_NONE);
    IG_CHECK_STR(s.watchdog_path, "");
    fresh();
    EXPECT_ST(parse("stop_output = can:0x800\n"), IG_E_RANGE);
    IG_CHECK(strstr(err, "cell.conf:1: stop_output:") != NULL);
    fresh();
    EXPECT_ST(parse("stop_output = gpio17\n"), IG_E_RANGE);
}

/* Each bad file: the message starts with "cell.conf:LINE: KEY" and nothing
 * of the file was applied. */
static void expect_error(const char *text, ig_status want, const char *prefix)
{
    fresh();
    before = s;
    const ig_status st = parse(text);
    IG_CHECK_EQ_INT(st, want);
    IG_CHECK_MSG(strncmp(err, prefix, strlen(prefix)) == 0, err);
    IG_CHECK(memcmp(&before, &s, sizeof s) == 0);
    IG_CHECK(strchr(err, '\n') == NULL); /* one line */
}

static void test_errors_name_file_line_and_key(void)
{
    expect_error("latency_s = 0.01\nlatncy_s = 0.02\n", IG_E_CONFIG, "cell.conf:2: latncy_s: unknown key");
    expect_error("latency_s = 0.01\n\nlatency_s = 0.02\n", IG_E_CONFIG,
                 "cell.conf:3: latency_s: set twice (first on line 1)");
    expect_error("# c\nlatency_s = fast\n", IG_E_RANGE, "cell.conf:2: latency_s: 'fast' is not a finite number");
    expect_error("latency_s = 2\n", IG_E_RANGE, "cell.conf:1: latency_s: 2 is out of range");
    expect_error("latency_s = nan\n", IG_E_RANGE, "cell.conf:1: latency_s:");
    expect_error("latency_s = inf\n", IG_E_RANGE, "cell.conf:1: latency_s:");
    expect_error("latency_s = 0.01x\n", IG_E_RANGE, "cell.conf:1: latency_s:");
    expect_error("stale_cycles = 3.5\n", IG_E_RANGE, "cell.conf:1: stale_cycles: '3.5' is not an integer");
    expect_error("stale_cycles = -1\n", IG_E_RANGE, "cell.conf:1: stale_cycles: -1 is out of range");
    expect_error("stale_cycles = 99999999999999999999\n", IG_E_RANGE, "cell.conf:1: stale_cycles:");
    expect_error("bus.fd = maybe\n", IG_E_RANGE, "cell.conf:1: bus.fd: 'maybe' is not yes or no");
    expect_error("basis = paper\n", IG_E_RANGE, "cell.conf:1: basis: 'paper' is not one of map, iso, min");
    expect_error("zone.0.nasal = 1.5 1.2\n", IG_E_RANGE, "cell.conf:1: zone.0.nasal:");
    expect_error("zone.0.nasal = 1.2\n", IG_E_RANGE, "cell.conf:1: zone.0.nasal:");
    expect_error("zone.4.nasal = 1 2\n", IG_E_CONFIG, "cell.conf:1: zone.4.nasal: unknown key");
    expect_error("guard.ear = yes\n", IG_E_CONFIG, "cell.conf:1: guard.ear: unknown key");
    expect_error("cia402.joint7.node_id = 3\n", IG_E_CONFIG, "cell.conf:1: cia402.joint7.node_id: unknown key");
    expect_error("cia402.joint0.node_id = 128\n", IG_E_RANGE, "cell.conf:1: cia402.joint0.node_id:");
    expect_error("latency_s 0.01\n", IG_E_FORMAT, "cell.conf:1: 'latency_s 0.01': expected 'key = value'");
    expect_error("latency_s =\n", IG_E_FORMAT, "cell.conf:1: latency_s: missing value");
    expect_error("= 3\n", IG_E_FORMAT, "cell.conf:1: '': not a valid key name");
    expect_error("late ncy = 3\n", IG_E_FORMAT, "cell.conf:1: 'late ncy': not a valid key name");
    /* a good line before a bad one is not applied either */
    expect_error("latency_s = 0.02\nstale_cycles = x\n", IG_E_RANGE, "cell.conf:2: stale_cycles:");
}

static void test_line_and_size_limits(void)
{
    static char big[IG_CONFIG_MAX_LINE + 32];
    memset(big, ' ', sizeof big);
    memcpy(big, "latency_s = 0.01", 16);
    big[sizeof big - 2] = '\n';
    big[sizeof big - 1] = '\0';
    expect_error(big, IG_E_FORMAT, "cell.conf:1: line longer than");
    fresh();
    const char nul[] = "latency_s = 0.01\0\n";
    EXPECT_ST(ig_config_parse(nul, sizeof nul - 1, "cell.conf", &s, err, sizeof err), IG_E_FORMAT);
    IG_CHECK(strstr(err, "cell.conf:1: NUL byte") != NULL);
    fresh();
    EXPECT_ST(ig_config_parse("x", IG_CONFIG_MAX_BYTES + 1u, "cell.conf", &s, err, sizeof err), IG_E_FORMAT);
    fresh();
    EXPECT_ST(ig_config_parse("", 0u, "cell.conf", &s, err, sizeof err), IG_OK);
}

static void test_load_file(void)
{
    fresh();
    EXPECT_ST(ig_config_load_file("/nonexistent/dir/cell.conf", &s, err, sizeof err), IG_E_IO);
    IG_CHECK(strstr(err, "/nonexistent/dir/cell.conf: cannot read") == err);
    char path[] = "/tmp/ig_cfg_test_XXXXXX";
    FILE *fp = NULL;
    {
        int fd = mkstemp(path);
        IG_CHECK(fd >= 0);
        fp = fdopen(fd, "w");
    }
    IG_CHECK(fp != NULL);
    if (fp == NULL) {
        return;
    }
    fputs("latency_s = 0.02\nbogus = 1\n", fp);
    fclose(fp);
    fresh();
    EXPECT_ST(ig_config_load_file(path, &s, err, sizeof err), IG_E_CONFIG);
    char want[128];
    snprintf(want, sizeof want, "%s:2: bogus: unknown key", path);
    IG_CHECK_MSG(strncmp(err, want, strlen(want)) == 0, err);
    remove(path);
}

static void test_monitor_fault_keys(void)
{
    /* every key the mapping names is a key the parser knows */
    const ig_monitor_fault faults[] = {IG_MONITOR_FAULT_CFG_LATENCY, IG_MONITOR_FAULT_CFG_ACCEL,
                                       IG_MONITOR_FAULT_CFG_STALE, IG_MONITOR_FAULT_CFG_STOP_TIMEOUT,
                                       IG_MONITOR_FAULT_CFG_UNCERTAINTY, IG_MONITOR_FAULT_CFG_POINT_MASK};
    for (size_t i = 0; i < sizeof faults / sizeof faults[0]; i++) {
        const char *key = ig_config_key_for_monitor_fault(faults[i]);
        IG_CHECK(key[0] != '\0');
        char line[128];
        snprintf(line, sizeof line, "%s = zzz\n", key);
        fresh();
        const ig_status st = parse(line);
        /* known key: a value error, never "unknown key" */
        IG_CHECK_EQ_INT(st, IG_E_RANGE);
    }
    IG_CHECK_STR(ig_config_key_for_monitor_fault(IG_MONITOR_FAULT_NONE), "");
}

/* The example of docs/configuration.md parses (run from the repository root). */
/* latency_s and cart_accel_max_m_s2 may not remove the latency allowance,
 * overspeed_tol_m_s is capped (docs/configuration.md, "Safety bounds"):
 * refused below/above the bound with file:line:key, the range and the
 * reason; accepted at the bound. */
static void test_safety_bounds(void)
{
    expect_error("latency_s = 0\n", IG_E_RANGE, "cell.conf:1: latency_s: 0 is out of range [0.0005, 1]: ");
    IG_CHECK_MSG(strstr(err, "latency allowance") != NULL, err);
    expect_error("# x\nlatency_s = 0.0004\n", IG_E_RANGE, "cell.conf:2: latency_s: 0.0004 is out of range [0.0005, 1]");
    expect_error("cart_accel_max_m_s2 = 0\n", IG_E_RANGE, "cell.conf:1: cart_accel_max_m_s2: 0 is out of range [1, 1000]: ");
    IG_CHECK_MSG(strstr(err, "latency allowance") != NULL, err);
    expect_error("cart_accel_max_m_s2 = 0.99\n", IG_E_RANGE, "cell.conf:1: cart_accel_max_m_s2: 0.99 is out of range");
    expect_error("overspeed_tol_m_s = 0.05\n", IG_E_RANGE, "cell.conf:1: overspeed_tol_m_s: 0.05 is out of range [0, 0.02]: ");
    IG_CHECK_MSG(strstr(err, "allowed speed") != NULL, err);
    expect_error("overspeed_tol_m_s = 0.0201\n", IG_E_RANGE, "cell.conf:1: overspeed_tol_m_s:");
    /* a plain sanity range says no reason */
    expect_error("zone_margin_m = 11\n", IG_E_RANGE, "cell.conf:1: zone_margin_m: 11 is out of range [0, 10]");
    IG_CHECK(strstr(err, "]: ") == NULL);
    /* at the bounds: accepted and applied */
    fresh();
    EXPECT_ST(parse("latency_s = 0.0005\ncart_accel_max_m_s2 = 1\noverspeed_tol_m_s = 0.02\n"), IG_OK);
    IG_CHECK_EQ_DBL(s.app.monitor.latency_s, 0.0005f);
    IG_CHECK_EQ_DBL(s.app.monitor.cart_accel_max_m_s2, 1.0f);
    IG_CHECK_EQ_DBL(s.app.monitor.overspeed_tol_m_s, 0.02f);
    fresh();
    EXPECT_ST(parse("overspeed_tol_m_s = 0\n"), IG_OK); /* tighter supervision: the safe side */
    /* the message the documentation quotes is the parser's */
    fresh();
    EXPECT_ST(parse("# a\n# b\nlatency_s = 0\n"), IG_E_RANGE);
    static char doc[65536];
    FILE *fp = fopen("docs/configuration.md", "rb");
    IG_CHECK(fp != NULL);
    if (fp != NULL) {
        const size_t n = fread(doc, 1, sizeof doc - 1, fp);
        (void)fclose(fp);
        doc[n] = '\0';
        /* the doc wraps the quoted line: compare with whitespace runs as one space */
        char flat[65536];
        size_t k = 0u;
        for (size_t i = 0u; (doc[i] != '\0') && (k + 1u < sizeof flat); i++) {
            const bool sp = (doc[i] == ' ') || (doc[i] == '\n');
            if (!sp || ((k > 0u) && (flat[k - 1u] != ' '))) {
                flat[k++] = sp ? ' ' : doc[i];
            }
        }
        flat[k] = '\0';
        IG_CHECK_MSG(strstr(flat, err) != NULL, err);
    }
}

static void test_documented_example_parses(void)
{
    static char doc[65536];
    FILE *fp = fopen("docs/configuration.md", "rb");
    IG_CHECK(fp != NULL);
    if (fp == NULL) {
        return;
    }
    const size_t n = fread(doc, 1, sizeof doc - 1, fp);
    fclose(fp);
    doc[n] = '\0';
    const char *start = strstr(doc, "## Example\n\n```\n");
    IG_CHECK(start != NULL);
    if (start == NULL) {
        return;
    }
    start += strlen("## Example\n\n```\n");
    const char *end = strstr(start, "```");
    IG_CHECK(end != NULL);
    if (end == NULL) {
        return;
    }
    fresh();
    EXPECT_ST(ig_config_parse(start, (size_t)(end - start), "configuration.md", &s, err, sizeof err), IG_OK);
    IG_CHECK_MSG(err[0] == '\0', err);
    IG_CHECK(s.app.bus.fd);
    IG_CHECK_EQ_INT(s.stop_kind, IG_LINUX_STOP_FILE);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_values_applied);
    IG_RUN(test_stop_output_forms);
    IG_RUN(test_errors_name_file_line_and_key);
    IG_RUN(test_line_and_size_limits);
    IG_RUN(test_load_file);
    IG_RUN(test_monitor_fault_keys);
    IG_RUN(test_documented_example_parses);
    IG_RUN(test_safety_bounds);
    return ig_test_finish();
}

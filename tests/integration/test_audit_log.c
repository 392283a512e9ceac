/* ig-audit log (host_sim/audit/ig_audit_log.h) on logs of a real monitor
 * run: the firmware's ig_app on the simulated bus, logged by the Linux
 * target's writer (ig_audit_loggen). Clean logs give no finding; planted
 * violations (re-encoded with the protocol's encoders, valid E2E) are each
 * found at the cycle they were planted in; malformed logs are refused with
 * the file and line; logs with nothing to check (no decodable frame, no
 * STATUS cycle) are inconclusive, exit 2, never clean.
 *
 * For speed the audit guards only the nasal bone, clamped human: a subset
 * of what the firmware guarded (its default: nasal, larynx, chest, both
 * contact cases), so a clean run must be clean under it too, and every
 * planted command is far above it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "firmware/targets/linux/ig_canlog.h"
#include "host_sim/audit/ig_audit_candump.h"
#include "host_sim/audit/ig_audit_log.h"
#include "host_sim/audit/ig_audit_loggen.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#define N_CYCLES 240u
#define MAX_LINES 4000u

static char *g_lines[MAX_LINES];
static size_t g_n;
static ig_app_config g_cfg;
static const ig_robot_desc *g_robot;

static void make_log(void)
{
    char *buf = NULL;
    size_t len = 0u;
    FILE *fp = open_memstream(&buf, &len);
    ig_audit_loggen_opts o;
    g_robot = ig_robot_find("panda");
    ig_audit_loggen_defaults(&o, g_robot);
    o.cycles = N_CYCLES;
    (void)ig_audit_loggen_run(&o, fp, &g_cfg);
    (void)fclose(fp);
    g_n = 0u;
    for (char *s = strtok(buf, "\n"); (s != NULL) && (g_n < MAX_LINES); s = strtok(NULL, "\n")) {
        g_lines[g_n++] = strdup(s);
    }
    free(buf);
}

static ig_audit_log_opts audit_opts(void)
{
    ig_audit_log_opts o;
    (void)ig_audit_log_opts_default(&o, g_robot);
    o.app = g_cfg;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        o.app.monitor.region_guarded[r] = (r == (int)IG_REGION_NASAL);
    }
    o.app.monitor.contact_guarded[IG_CONTACT_FREE] = false;
    o.app.monitor.contact_guarded[IG_CONTACT_CLAMPED] = true;
    o.quiet = true;
    return o;
}

/* the lines (with replacements) as one text, audited */
static ig_status audit(char *const *lines, size_t n, ig_audit_log_result *res, char *err, size_t err_len)
{
    char *buf = NULL;
    size_t len = 0u;
    FILE *w = open_memstream(&buf, &len);
    for (size_t i = 0u; i < n; i++) {
        fprintf(w, "%s\n", lines[i]);
    }
    (void)fclose(w);
    FILE *fp = fmemopen(buf, len, "r");
    ig_audit_log_opts o = audit_opts();
    ig_status st = ig_audit_log_run(&o, fp, "test.log", res, err, err_len);
    (void)fclose(fp);
    free(buf);
    return st;
}

/* index of the first line of kind `kind` in cycle k (STATUS frames before it) */
static size_t find_line(ig_native_msg_kind kind, uint64_t k, ig_audit_candump_record *rec)
{
    uint64_t cyc = 0u;
    for (size_t i = 0u; i < g_n; i++) {
        char err[64];
        if (ig_audit_candump_parse_line(g_lines[i], strlen(g_lines[i]), rec, err, sizeof err) != IG_OK) {
            continue;
        }
        ig_native_msg_kind kk = ig_native_identify(&rec->frame, NULL);
        if ((kk == kind) && (cyc == k)) {
            return i;
        }
        if (kk == IG_NATIVE_MSG_STATUS) {
            cyc++;
        }
    }
    return SIZE_MAX;
}

/* sets the sender's counter so that the next frame of id carries `counter`
 * (the encoder's own counter rule, found by trying: no assumption about
 * whether it advances before or after use) */
static void set_counter(ig_native_tx *tx, uint32_t id, uint8_t counter, ig_status (*enc)(ig_native_tx *, ig_can_frame *))
{
    const int slot = ig_native_slot_of_id(id);
    for (uint8_t c = 0u; c < 15u; c++) {
        ig_native_tx t = *tx;
        t.counter[slot] = c;
        ig_can_frame f;
        if ((enc(&t, &f) == IG_OK) && ((f.data[1] & 0xFu) == counter)) {
            tx->counter[slot] = c;
            return;
        }
    }
}

static ig_native_vel_all g_va;
static ig_native_status g_st;
static ig_status enc_va(ig_native_tx *tx, ig_can_frame *f)
{
    return ig_native_encode_vel_clamped_fd(tx, &g_va, f);
}
static ig_status enc_st(ig_native_tx *tx, ig_can_frame *f)
{
    return ig_native_encode_status(tx, &g_st, f);
}

static char *format_line(uint64_t t, const ig_can_frame *f)
{
    char line[IG_CANLOG_LINE_MAX];
    size_t n = ig_canlog_format(line, sizeof line, t, "vcan0", f);
    line[(n > 0u) ? (n - 1u) : 0u] = '\0'; /* no newline */
    return strdup(line);
}

static void test_clean_log_has_no_finding(void)
{
    static ig_audit_log_result res;
    char err[256];
    ig_status st = audit(g_lines, g_n, &res, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    IG_CHECK_EQ_U(res.n_cycles, N_CYCLES);
    IG_CHECK_EQ_U(ig_audit_log_total_findings(&res), 0u);
    /* the run did limit the speed: RUN cycles with a moving, clamped command exist */
    uint64_t run = 0u;
    for (uint64_t k = 0u; k < res.n_cycles; k++) {
        run += (res.cycles[k].state == (uint8_t)IG_MONITOR_RUN) && (res.cycles[k].speed_cmd[0] > 0.1) ? 1u : 0u;
    }
    IG_CHECK_GT(run, 100u);
    for (size_t i = 0u; i < res.n_kept; i++) {
        printf("unexpected: cycle %llu: %s\n", (unsigned long long)res.findings[i].cycle, res.findings[i].what);
    }
    ig_audit_log_free(&res);
}

static void test_planted_violations_are_found_at_their_cycle(void)
{
    static ig_audit_log_result clean;
    char err[256];
    ig_status st = audit(g_lines, g_n, &clean, err, sizeof err);
    if (!IG_CHECK_EQ_INT(st, IG_OK)) {
        return;
    }
    static char *lines[MAX_LINES + 1u];
    memcpy(lines, g_lines, g_n * sizeof lines[0]);
    size_t n = g_n;
    ig_audit_candump_record rec;
    /* 1. limit: the clamped command of cycle 150 four times as fast */
    const uint64_t k_limit = 150u;
    size_t i = find_line(IG_NATIVE_MSG_VEL_CLAMPED_FD, k_limit, &rec);
    IG_CHECK(i != SIZE_MAX);
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_vel_all va;
    memset(&va, 0, sizeof va);
    va.n_joints = g_robot->n_joints;
    va.cycle_tag = (uint8_t)(rec.frame.data[1] >> 4);
    for (uint8_t j = 0u; j < g_robot->n_joints; j++) {
        va.dq_rad_s[j] = (float)(4.0 * clean.cycles[k_limit].dq_out[j]);
    }
    g_va = va;
    set_counter(&tx, rec.frame.id, (uint8_t)(rec.frame.data[1] & 0xFu), enc_va);
    ig_can_frame f;
    st = ig_native_encode_vel_clamped_fd(&tx, &va, &f);
    IG_CHECK_EQ_INT(st, IG_OK);
    IG_CHECK_EQ_U(f.data[1] & 0xFu, rec.frame.data[1] & 0xFu);
    f.flags |= (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
    lines[i] = format_line(rec.time_us, &f);
    /* 2. protection: a flipped bit in the joint states of cycle 120 */
    const uint64_t k_crc = 120u;
    i = find_line(IG_NATIVE_MSG_JOINT_STATES_FD, k_crc, &rec);
    IG_CHECK(i != SIZE_MAX);
    rec.frame.data[5] ^= 0x10u;
    lines[i] = format_line(rec.time_us, &rec.frame);
    /* 3. the status of cycle 200 says FAULT without the stop output */
    const uint64_t k_stop = 200u;
    i = find_line(IG_NATIVE_MSG_STATUS, k_stop, &rec);
    IG_CHECK(i != SIZE_MAX);
    ig_native_status s;
    memset(&s, 0, sizeof s);
    s.state = (uint8_t)IG_MONITOR_FAULT;
    s.stop_output = false;
    s.alpha = 0.0f;
    s.limiting_point = -1;
    s.limiting_region = -1;
    s.fault_code = (uint8_t)IG_MONITOR_FAULT_OVERSPEED;
    s.inputs_valid = true;
    g_st = s;
    set_counter(&tx, rec.frame.id, (uint8_t)(rec.frame.data[1] & 0xFu), enc_st);
    st = ig_native_encode_status(&tx, &s, &f);
    IG_CHECK_EQ_INT(st, IG_OK);
    IG_CHECK_EQ_U(f.data[1] & 0xFu, rec.frame.data[1] & 0xFu);
    f.flags |= (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
    lines[i] = format_line(rec.time_us, &f);
    /* 4. a repeated velocity request in cycle 90 (the same line twice) */
    const uint64_t k_rep = 90u;
    i = find_line(IG_NATIVE_MSG_VEL_REQUEST_FD, k_rep, &rec);
    IG_CHECK(i != SIZE_MAX);
    memmove(&lines[i + 1u], &lines[i], (n - i) * sizeof lines[0]);
    n++;
    static ig_audit_log_result res;
    st = audit(lines, n, &res, err, sizeof err);
    if (!IG_CHECK_EQ_INT(st, IG_OK)) {
        return;
    }
    bool limit_found = false;
    bool crc_found = false;
    bool stop_found = false;
    bool rep_found = false;
    for (size_t k = 0u; k < res.n_kept; k++) {
        const ig_audit_finding *x = &res.findings[k];
        printf("  finding: cycle %llu %s: %s\n", (unsigned long long)x->cycle, ig_audit_finding_class_name(x->cls),
               x->what);
        if ((x->cls == IG_AUDIT_FIND_LIMIT) && (x->cycle == k_limit)) {
            limit_found = true;
            IG_CHECK(x->speed_m_s + x->allowance_m_s > x->allowed_m_s);
        } else if ((x->cls == IG_AUDIT_FIND_PROTECTION) && (x->cycle == k_crc) && (strstr(x->what, "CRC") != NULL)) {
            crc_found = true;
        } else if ((x->cls == IG_AUDIT_FIND_STOP) && (x->cycle == k_stop)) {
            stop_found = true;
        } else if ((x->cls == IG_AUDIT_FIND_PROTECTION) && (x->cycle == k_rep) && (strstr(x->what, "repeated") != NULL)) {
            rep_found = true;
        } else if ((x->cls == IG_AUDIT_FIND_LIMIT) && (x->cycle == k_stop)) {
            /* the planted FAULT status with the command still moving: also a
             * command in a stopped state, at the same cycle */
        } else {
            IG_CHECK_MSG(false, "a finding nobody planted");
        }
    }
    IG_CHECK(limit_found);
    IG_CHECK(crc_found);
    IG_CHECK(stop_found);
    IG_CHECK(rep_found);
    IG_CHECK(ig_audit_log_inconclusive(&res) == NULL);
    IG_CHECK_EQ_INT(ig_audit_log_exit_code(&res), 1);
    ig_audit_log_free(&res);
    ig_audit_log_free(&clean);
}

static void test_malformed_log_names_file_and_line(void)
{
    static char *lines[MAX_LINES + 1u];
    const size_t at = 37u;
    memcpy(lines, g_lines, at * sizeof lines[0]);
    lines[at] = "(1700000001.10000) vcan0 100#0000"; /* 5 decimals */
    memcpy(&lines[at + 1u], &g_lines[at], (g_n - at) * sizeof lines[0]);
    static ig_audit_log_result res;
    char err[256] = "";
    ig_status st = audit(lines, g_n + 1u, &res, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_E_FORMAT);
    char want[32];
    (void)snprintf(want, sizeof want, "test.log:%zu:", at + 1u);
    IG_CHECK(strncmp(err, want, strlen(want)) == 0);
    printf("  error: %s\n", err);
    ig_audit_log_free(&res);
}

/* the lines of the run without its STATUS frames; returns their count */
static size_t without_status(char **lines)
{
    size_t n = 0u;
    for (size_t i = 0u; i < g_n; i++) {
        ig_audit_candump_record rec;
        char e[64];
        if ((ig_audit_candump_parse_line(g_lines[i], strlen(g_lines[i]), &rec, e, sizeof e) == IG_OK) &&
            (ig_native_identify(&rec.frame, NULL) == IG_NATIVE_MSG_STATUS)) {
            continue;
        }
        lines[n++] = g_lines[i];
    }
    return n;
}

static void check_inconclusive(char *const *lines, size_t n, const char *want)
{
    static ig_audit_log_result res;
    char err[256] = "";
    ig_status st = audit(lines, n, &res, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    const char *why = ig_audit_log_inconclusive(&res);
    IG_CHECK(why != NULL);
    if (why != NULL) {
        IG_CHECK_STR(why, want);
    }
    IG_CHECK_EQ_INT(ig_audit_log_exit_code(&res), 2);
    ig_audit_log_free(&res);
}

static void test_nothing_to_check_is_inconclusive(void)
{
    /* garbage only: every line skipped (not starting with '('), as canplayer does */
    char *garbage[] = {"garbage line", "", "# a comment"};
    check_inconclusive(garbage, 3u, "no frames");
    /* one empty line (the empty file: the command-line case below) */
    char *empty[] = {""};
    check_inconclusive(empty, 1u, "no frames");
    /* frames, but none of the protocol's ids (another node's traffic) */
    char *foreign[] = {"(1700000000.000000) vcan0 7E5#0102", "(1700000000.001000) vcan0 7E6#"};
    check_inconclusive(foreign, 2u, "no frames");
    /* the run's frames without its STATUS frames: decodable, but no cycle */
    static char *lines[MAX_LINES];
    size_t n = without_status(lines);
    IG_CHECK_LT(n, g_n);
    IG_CHECK_GT(n, 0u);
    check_inconclusive(lines, n, "no monitor status cycles");
    /* the whole run is conclusive: exit 0 clean */
    static ig_audit_log_result res;
    char err[256];
    IG_CHECK_EQ_INT(audit(g_lines, g_n, &res, err, sizeof err), IG_OK);
    IG_CHECK(ig_audit_log_inconclusive(&res) == NULL);
    IG_CHECK_EQ_INT(ig_audit_log_exit_code(&res), 0);
    ig_audit_log_free(&res);
}

/* build/ig-audit log on FILE: exit 2, the one line "FILE: WHY" on stderr,
 * nothing on stdout, and the report written says inconclusive */
static void expect_cli_inconclusive(const char *file, const char *why)
{
    char cmd[512];
    (void)snprintf(cmd, sizeof cmd, "build/ig-audit log %s --robot panda --out build/test_audit_log_out --quiet", file);
    static char out[4096];
    static char err[4096];
    IG_CHECK_EQ_INT(ig_test_proc_run_split(cmd, out, sizeof out, err, sizeof err), 2);
    IG_CHECK_EQ_INT(ig_test_proc_lines(err), 1);
    char want[256];
    (void)snprintf(want, sizeof want, "%s: %s\n", file, why);
    IG_CHECK_MSG(strstr(err, want) != NULL, err);
    IG_CHECK_STR(out, "");
    static char text[16384];
    (void)ig_test_proc_read_file("build/test_audit_log_out/report.md", text, sizeof text);
    IG_CHECK(strstr(text, "INCONCLUSIVE") != NULL);
    IG_CHECK(strstr(text, "clean") == NULL);
    (void)ig_test_proc_read_file("build/test_audit_log_out/findings.json", text, sizeof text);
    IG_CHECK(strstr(text, "\"result\": \"inconclusive\"") != NULL);
}

static void test_command_line_refuses_to_call_nothing_clean(void)
{
    FILE *f = fopen("build/test_audit_log_garbage.log", "w");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        fputs("garbage line\n", f);
        (void)fclose(f);
    }
    expect_cli_inconclusive("build/test_audit_log_garbage.log", "no frames");
    f = fopen("build/test_audit_log_empty.log", "w");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        (void)fclose(f);
    }
    expect_cli_inconclusive("build/test_audit_log_empty.log", "no frames");
    static char *lines[MAX_LINES];
    const size_t n = without_status(lines);
    f = fopen("build/test_audit_log_nostatus.log", "w");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        for (size_t i = 0u; i < n; i++) {
            fprintf(f, "%s\n", lines[i]);
        }
        (void)fclose(f);
    }
    expect_cli_inconclusive("build/test_audit_log_nostatus.log", "no monitor status cycles");
}

/* A failed run must not leave an earlier verdict in its --out: a clean run,
 * then the same --out with the log cut off in the middle of a line (exit 2)
 * leaves no "Result: clean" and no findings.json, and no temporary file. */
static void test_failed_run_withdraws_earlier_verdict(void)
{
    const char *dir = "build/test_audit_log_stale";
    (void)system("rm -rf build/test_audit_log_stale");
    FILE *f = fopen("build/test_audit_log_ok.log", "w");
    IG_CHECK(f != NULL);
    size_t bytes = 0u;
    if (f != NULL) {
        for (size_t i = 0u; i < g_n; i++) {
            bytes += strlen(g_lines[i]) + 1u;
            fprintf(f, "%s\n", g_lines[i]);
        }
        (void)fclose(f);
    }
    static char out[8192];
    static char err[8192];
    static char text[16384];
    char cmd[512];
    (void)snprintf(cmd, sizeof cmd, "build/ig-audit log build/test_audit_log_ok.log --robot panda --out %s --quiet", dir);
    IG_CHECK_EQ_INT(ig_test_proc_run_split(cmd, out, sizeof out, err, sizeof err), 0);
    (void)ig_test_proc_read_file("build/test_audit_log_stale/report.md", text, sizeof text);
    IG_CHECK_MSG(strstr(text, "Result: clean") != NULL, "the clean run's report says clean");
    /* the same log cut in the middle of a line, half-way through */
    (void)snprintf(cmd, sizeof cmd, "head -c %zu build/test_audit_log_ok.log > build/test_audit_log_cut.log",
                   bytes / 2u + 7u);
    IG_CHECK_EQ_INT(system(cmd), 0);
    (void)snprintf(cmd, sizeof cmd, "build/ig-audit log build/test_audit_log_cut.log --robot panda --out %s --quiet",
                   dir);
    IG_CHECK_EQ_INT(ig_test_proc_run_split(cmd, out, sizeof out, err, sizeof err), 2);
    (void)ig_test_proc_read_file("build/test_audit_log_stale/report.md", text, sizeof text);
    IG_CHECK_MSG(strstr(text, "Result: clean") == NULL, text);
    IG_CHECK(strstr(text, "Result: NONE") != NULL);
    (void)ig_test_proc_read_file("build/test_audit_log_stale/findings.json", text, sizeof text);
    IG_CHECK_STR(text, "");
    IG_CHECK_EQ_INT(system("ls -a build/test_audit_log_stale | grep -q '\\.tmp\\.'"), 256);
}


/* a status frame like the one at line i (same counter), saying `state` with
 * the stop output as given */
static char *status_line(const ig_audit_candump_record *rec, uint8_t state, bool stop_output)
{
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_status s;
    memset(&s, 0, sizeof s);
    s.state = state;
    s.stop_output = stop_output;
    s.stop_category = stop_output ? (uint8_t)IG_MONITOR_STOP_CAT0 : (uint8_t)0u;
    s.alpha = 0.0f;
    s.limiting_point = -1;
    s.limiting_region = -1;
    s.fault_code = stop_output ? (uint8_t)IG_MONITOR_FAULT_OVERSPEED : (uint8_t)0u;
    s.inputs_valid = true;
    g_st = s;
    set_counter(&tx, rec->frame.id, (uint8_t)(rec->frame.data[1] & 0xFu), enc_st);
    ig_can_frame f;
    if (ig_native_encode_status(&tx, &s, &f) != IG_OK) {
        return NULL;
    }
    f.flags |= (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS);
    return format_line(rec->time_us, &f);
}

/* The monitor acts on the first FAULT_RESET frame of its id (docs/monitor.md,
 * ig_native.h: an event frame is usable from its first frame); the audit
 * must read the log the same way: a FAULT released by the only (first)
 * FAULT_RESET of the log is no finding, and the audit counts it as a first
 * event frame used; without the reset the release is a finding. */
static void test_first_fault_reset_frame_is_used_as_by_the_monitor(void)
{
    static char *lines[MAX_LINES + 1u];
    memcpy(lines, g_lines, g_n * sizeof lines[0]);
    size_t n = g_n;
    ig_audit_candump_record rec;
    const uint64_t k_fault = 100u;
    size_t i = find_line(IG_NATIVE_MSG_STATUS, k_fault, &rec);
    IG_CHECK(i != SIZE_MAX);
    if (i == SIZE_MAX) {
        return;
    }
    lines[i] = status_line(&rec, (uint8_t)IG_MONITOR_FAULT, true);
    IG_CHECK(lines[i] != NULL);
    /* the release one cycle later: STATUS of k_fault + 1 is START_UP, stop output off */
    ig_audit_candump_record rec2;
    const size_t i2 = find_line(IG_NATIVE_MSG_STATUS, k_fault + 1u, &rec2);
    IG_CHECK(i2 != SIZE_MAX);
    if ((i2 == SIZE_MAX) || (lines[i] == NULL)) {
        return;
    }
    lines[i2] = status_line(&rec2, (uint8_t)IG_MONITOR_START_UP, false);
    static ig_audit_log_result res;
    char err[256];
    /* without a reset: the release is a finding (the test can fail) */
    ig_status st = audit(lines, n, &res, err, sizeof err);
    bool release_found = false;
    for (size_t k = 0u; (st == IG_OK) && (k < res.n_kept); k++) {
        if ((res.findings[k].cls == IG_AUDIT_FIND_STOP) && (strstr(res.findings[k].what, "released") != NULL)) {
            release_found = true;
        }
    }
    IG_CHECK(release_found);
    IG_CHECK_EQ_U(res.frames_event_first, 0u);
    ig_audit_log_free(&res);
    /* the first (and only) FAULT_RESET frame of the log, right after the FAULT status */
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_fault_reset fr = {0u};
    ig_can_frame f;
    IG_CHECK_EQ_INT(ig_native_encode_fault_reset(&tx, &fr, &f), IG_OK);
    memmove(&lines[i + 2u], &lines[i + 1u], (n - i - 1u) * sizeof lines[0]);
    lines[i + 1u] = format_line(rec.time_us, &f);
    n++;
    st = audit(lines, n, &res, err, sizeof err);
    if (!IG_CHECK_EQ_INT(st, IG_OK)) {
        return;
    }
    for (size_t k = 0u; k < res.n_kept; k++) {
        const ig_audit_finding *x = &res.findings[k];
        printf("  finding: cycle %llu %s: %s\n", (unsigned long long)x->cycle, ig_audit_finding_class_name(x->cls),
               x->what);
        IG_CHECK_MSG(x->cls != IG_AUDIT_FIND_STOP, "the first FAULT_RESET released the latch");
        IG_CHECK_MSG(x->cls != IG_AUDIT_FIND_PROTECTION, "a first event frame is no protection finding");
    }
    IG_CHECK_EQ_U(res.frames_event_first, 1u);
    ig_audit_log_free(&res);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    make_log();
    IG_RUN(test_clean_log_has_no_finding);
    IG_RUN(test_planted_violations_are_found_at_their_cycle);
    IG_RUN(test_malformed_log_names_file_and_line);
    IG_RUN(test_nothing_to_check_is_inconclusive);
    IG_RUN(test_command_line_refuses_to_call_nothing_clean);
    IG_RUN(test_failed_run_withdraws_earlier_verdict);
    IG_RUN(test_first_fault_reset_frame_is_used_as_by_the_monitor);
    return ig_test_finish();
}

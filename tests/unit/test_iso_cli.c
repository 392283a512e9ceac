/* `ig-sim iso` end to end: the limits it prints (text and JSON) against the
 * library, and every error path (one line on stderr naming the argument
 * and its accepted range, exit status 2). Runs build/ig-sim from the
 * repository root (make test builds it first). */
#include "models/iso15066/ig_iso15066.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

typedef struct {
    int status;
    char out[8192];
    char err[4096];
    int err_lines;
} run_result;

static void slurp(const char *path, char *buf, size_t cap)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (f != NULL) {
        size_t n = fread(buf, 1u, cap - 1u, f);
        buf[n] = '\0';
        (void)fclose(f);
    }
}

static void run(const char *args, run_result *r)
{
    char cmd[1024];
    (void)snprintf(cmd, sizeof cmd, "build/ig-sim iso %s >/tmp/ig_iso_cli.out 2>/tmp/ig_iso_cli.err", args);
    int rc = system(cmd);
    r->status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    slurp("/tmp/ig_iso_cli.out", r->out, sizeof r->out);
    slurp("/tmp/ig_iso_cli.err", r->err, sizeof r->err);
    r->err_lines = 0;
    for (const char *p = r->err; *p != '\0'; p++) {
        r->err_lines += (*p == '\n') ? 1 : 0;
    }
}

static double json_number(const char *json, const char *key)
{
    char pat[128];
    (void)snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(json, pat);
    return (p != NULL) ? strtod(p + strlen(pat), NULL) : -1.0;
}

static void test_json_matches_library(void)
{
    run_result r;
    run("--region chest --mass 67 --json", &r);
    IG_CHECK_EQ_INT(r.status, 0);
    IG_CHECK_REL(json_number(r.out, "v_max_transient_m_s"), ig_iso15066_v_max_d(IG_ISO_CHEST, 67.0, true), 1e-9);
    IG_CHECK_REL(json_number(r.out, "v_max_quasi_static_m_s"), ig_iso15066_v_max_d(IG_ISO_CHEST, 67.0, false), 1e-9);
    IG_CHECK_REL(json_number(r.out, "transient_force_N"), 280.0, 1e-12);
    IG_CHECK_REL(json_number(r.out, "spring_N_m"), 25000.0, 1e-12);
    IG_CHECK(strstr(r.out, "\"transient_permitted\":true") != NULL);
    run("--region nasal --mass 4 --json", &r);
    IG_CHECK_EQ_INT(r.status, 0);
    IG_CHECK(strstr(r.out, "\"region\":\"nasal\"") != NULL); /* the one vocabulary ... */
    IG_CHECK(strstr(r.out, "\"iso_region\":\"face\"") != NULL); /* ... and its ISO/TS 15066 region */
    IG_CHECK(strstr(r.out, "\"transient_permitted\":false") != NULL);
    IG_CHECK_REL(json_number(r.out, "v_max_transient_m_s"), json_number(r.out, "v_max_quasi_static_m_s"), 1e-12);
}

static void test_text_output(void)
{
    run_result r;
    run("--region nasal --mass 4", &r);
    IG_CHECK_EQ_INT(r.status, 0);
    IG_CHECK(strstr(r.out, "not permissible") != NULL);
    IG_CHECK(strstr(r.out, "A.3.2") != NULL);
    run("--region larynx --mass 12", &r);
    IG_CHECK_EQ_INT(r.status, 0);
    IG_CHECK(strstr(r.out, "transient") != NULL);
    run("--help", &r);
    IG_CHECK_EQ_INT(r.status, 0);
    IG_CHECK(strstr(r.out, "usage") != NULL);
}

/* each bad argument: exit 2, one line on stderr naming the argument and the range */
static void expect_error(const char *args, const char *names, const char *range)
{
    run_result r;
    run(args, &r);
    IG_CHECK_EQ_INT(r.status, 2);
    IG_CHECK_EQ_INT(r.err_lines, 1);
    IG_CHECK_MSG(strstr(r.err, names) != NULL, args);
    IG_CHECK_MSG(strstr(r.err, range) != NULL, args);
    IG_CHECK_EQ_U(strlen(r.out), 0u);
}

static void test_error_paths(void)
{
    expect_error("--region elbowz --mass 3", "--region", "accepted:");
    expect_error("--region --mass 3", "--region", "accepted:");
    expect_error("--mass 3", "--region", "accepted:");
    expect_error("--region", "--region", "accepted:");
    expect_error("--region chest", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass 0", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass -4", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass nan", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass inf", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass 12kg", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass 10001", "--mass", "(0, 10000] kg");
    expect_error("--region chest --mass 3 --fast", "--fast", "accepted:");
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_json_matches_library);
    IG_RUN(test_text_output);
    IG_RUN(test_error_paths);
    return ig_test_finish();
}

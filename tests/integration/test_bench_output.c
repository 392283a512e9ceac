/* `make bench` output hygiene: every line a benchmark command writes to
 * stdout is "bench: NAME VALUE UNIT" (docs/conventions.md, Tests); its
 * diagnostics go to stderr, also when it fails. The failure paths of the
 * scripts are reached with a `make` that fails (a stand-in first on PATH),
 * the programs are run cheaply as `make bench` runs them. Runs from the
 * repository root, after `make all`. */
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char g_out[65536];
static char g_err[65536];

/* true if line (no newline) is "bench: NAME VALUE UNIT": NAME of [a-z0-9_],
 * VALUE a whole number literal, UNIT one word */
static bool is_bench_line(const char *line)
{
    if (strncmp(line, "bench: ", 7u) != 0) {
        return false;
    }
    const char *p = line + 7;
    const char *name = p;
    while (((*p >= 'a') && (*p <= 'z')) || ((*p >= '0') && (*p <= '9')) || (*p == '_')) {
        p++;
    }
    if ((p == name) || (*p != ' ')) {
        return false;
    }
    char *end = NULL;
    (void)strtod(p + 1, &end);
    if ((end == p + 1) || (*end != ' ')) {
        return false;
    }
    p = end + 1;
    if (*p == '\0') {
        return false;
    }
    for (; *p != '\0'; p++) {
        if ((*p == ' ') || (*p == '\t')) {
            return false;
        }
    }
    return true;
}

/* every stdout line of the last run is a bench line; returns their count */
static int check_stdout(const char *what)
{
    int n = 0;
    char *save = NULL;
    for (char *line = strtok_r(g_out, "\n", &save); line != NULL; line = strtok_r(NULL, "\n", &save)) {
        if (!IG_CHECK_MSG(is_bench_line(line), what)) {
            printf("  not a bench line: '%s'\n", line);
        }
        n++;
    }
    return n;
}

static void test_line_format_checker(void)
{
    IG_CHECK(is_bench_line("bench: map_lookup_ns 71.9 ns"));
    IG_CHECK(is_bench_line("bench: firmware_flash_bytes 65536 bytes"));
    IG_CHECK(!is_bench_line("ig-map-bench: cannot create a temporary directory"));
    IG_CHECK(!is_bench_line("bench: the compiled-in map does not validate"));
    IG_CHECK(!is_bench_line("bench: audit_design_1M_s  s"));  /* no value */
    IG_CHECK(!is_bench_line("bench: audit_design_1M_s 1.5")); /* no unit */
    IG_CHECK(!is_bench_line("  flash 1 of 2 bytes"));
}

/* a directory with a `make` that fails loudly, first on PATH */
static const char *failing_make_dir(void)
{
    static char dir[] = "/tmp/ig_bench_make_XXXXXX";
    static bool made = false;
    if (!made) {
        if (mkdtemp(dir) == NULL) {
            return NULL;
        }
        char path[64];
        (void)snprintf(path, sizeof path, "%s/make", dir);
        FILE *f = fopen(path, "w");
        if (f == NULL) {
            return NULL;
        }
        fputs("#!/bin/sh\necho 'stand-in make: error 2 (build output)'\nexit 2\n", f);
        (void)fclose(f);
        (void)chmod(path, 0755);
        made = true;
    }
    return dir;
}

static void remove_failing_make(void)
{
    const char *dir = failing_make_dir();
    if (dir != NULL) {
        char path[64];
        (void)snprintf(path, sizeof path, "%s/make", dir);
        (void)remove(path);
        (void)rmdir(dir);
    }
}

/* a script's --bench run with a failing build: no figure, exit non-zero,
 * the build's output on stderr only */
static void expect_failed_build(const char *script)
{
    const char *dir = failing_make_dir();
    if (!IG_CHECK(dir != NULL)) {
        return;
    }
    char cmd[512];
    (void)snprintf(cmd, sizeof cmd, "PATH=%s:\"$PATH\" %s --bench", dir, script);
    const int rc = ig_test_proc_run_split(cmd, g_out, sizeof g_out, g_err, sizeof g_err);
    IG_CHECK_MSG(rc != 0, script);
    IG_CHECK_MSG(rc != -1, script);
    IG_CHECK_MSG(strstr(g_err, "stand-in make") != NULL, script); /* the diagnostics are kept, on stderr */
    IG_CHECK_EQ_INT(check_stdout(script), 0);                   /* and no figure of an old build */
}

static void test_scripts_keep_stdout_clean_when_the_build_fails(void)
{
    expect_failed_build("hal/stm32g4/check_firmware.sh");
    expect_failed_build("tests/target/test_target_vectors.sh");
}

static void test_programs_print_only_bench_lines(void)
{
    static const char *const cmds[] = {"build/ig-map-bench --lookup-only", "build/bench_collision"};
    for (size_t i = 0u; i < sizeof cmds / sizeof cmds[0]; i++) {
        IG_CHECK_EQ_INT(ig_test_proc_run_split(cmds[i], g_out, sizeof g_out, g_err, sizeof g_err), 0);
        IG_CHECK_GT(check_stdout(cmds[i]), 0);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_line_format_checker);
    IG_RUN(test_scripts_keep_stdout_clean_when_the_build_fails);
    IG_RUN(test_programs_print_only_bench_lines);
    remove_failing_make();
    return ig_test_finish();
}

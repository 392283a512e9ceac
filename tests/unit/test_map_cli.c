/* `ig-sim map` and build/ig-mapgen: every error path (one line on stderr
 * naming the argument and its accepted range, exit status 2, nothing
 * generated) and --help. The successful run is covered by
 * test_map_regenerate.c (it is the ~20 s regeneration). Runs from the
 * repository root. */
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

static int run(const char *cmdline, char *err, size_t cap, int *lines)
{
    char cmd[1024];
    (void)snprintf(cmd, sizeof cmd, "%s >/tmp/ig_map_cli.out 2>/tmp/ig_map_cli.err", cmdline);
    int rc = system(cmd);
    err[0] = '\0';
    FILE *f = fopen("/tmp/ig_map_cli.err", "r");
    if (f != NULL) {
        size_t n = fread(err, 1u, cap - 1u, f);
        err[n] = '\0';
        (void)fclose(f);
    }
    *lines = 0;
    for (const char *p = err; *p != '\0'; p++) {
        *lines += (*p == '\n') ? 1 : 0;
    }
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static void expect_error(const char *cmdline, const char *names, const char *range)
{
    char err[2048];
    int lines = 0;
    int st = run(cmdline, err, sizeof err, &lines);
    IG_CHECK_EQ_INT(st, 2);
    IG_CHECK_EQ_INT(lines, 1);
    IG_CHECK_MSG(strstr(err, names) != NULL, cmdline);
    IG_CHECK_MSG(strstr(err, range) != NULL, cmdline);
}

static void test_error_paths_both_programs(void)
{
    static const char *progs[] = {"build/ig-sim map", "build/ig-mapgen"};
    for (int k = 0; k < 2; k++) {
        char c[256];
        (void)snprintf(c, sizeof c, "%s --threads 0", progs[k]);
        expect_error(c, "--threads", "[1, 16]");
        (void)snprintf(c, sizeof c, "%s --threads 17", progs[k]);
        expect_error(c, "--threads", "[1, 16]");
        (void)snprintf(c, sizeof c, "%s --threads two", progs[k]);
        expect_error(c, "--threads", "[1, 16]");
        (void)snprintf(c, sizeof c, "%s --threads", progs[k]);
        expect_error(c, "--threads", "[1, 16]");
        (void)snprintf(c, sizeof c, "%s --out", progs[k]);
        expect_error(c, "--out", "directory");
        (void)snprintf(c, sizeof c, "%s --out /nonexistent/ig_dir", progs[k]);
        expect_error(c, "--out", "writable directory");
        (void)snprintf(c, sizeof c, "%s --bogus", progs[k]);
        expect_error(c, "--bogus", "accepted:");
    }
}

static void test_help(void)
{
    char err[2048];
    int lines = 0;
    IG_CHECK_EQ_INT(run("build/ig-sim map --help", err, sizeof err, &lines), 0);
    IG_CHECK_EQ_INT(run("build/ig-mapgen --help", err, sizeof err, &lines), 0);
    IG_CHECK_EQ_INT(lines, 0);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_error_paths_both_programs);
    IG_RUN(test_help);
    return ig_test_finish();
}

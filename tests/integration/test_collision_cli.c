/* ig-sim collide / table: every error path of the command line (exit 2,
 * one line naming the argument and its accepted range) and the success
 * paths (--json keys, --trace, --svg). Runs build/ig-sim (made by `make
 * all` before the tests) and the library parser directly. */
#include "models/collision/ig_collision_cli.h"
#include "tests/harness/ig_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

/* Runs cmd, captures stdout+stderr into out; returns the exit status. */
static int run(const char *cmd, char *out, size_t cap)
{
    char full[512];
    snprintf(full, sizeof full, "%s 2>&1", cmd);
    FILE *p = popen(full, "r");
    if (p == NULL) {
        return -1;
    }
    size_t n = fread(out, 1, cap - 1u, p);
    out[n] = '\0';
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; *s != '\0'; s++) {
        n += (*s == '\n');
    }
    return n;
}

static void expect_error(const char *args, const char *must_name)
{
    char cmd[256], out[4096];
    snprintf(cmd, sizeof cmd, "build/ig-sim %s", args);
    int rc = run(cmd, out, sizeof out);
    IG_CHECK_EQ_INT(rc, 2);
    IG_CHECK_EQ_INT(count_lines(out), 1);
    IG_CHECK_MSG(strstr(out, must_name) != NULL, args);
}

static void test_collide_error_paths(void)
{
    expect_error("collide", "--part");
    expect_error("collide --part elbow --mass 67 --speed 1", "--part");
    expect_error("collide --part --mass 67 --speed 1", "--part");
    expect_error("collide --part nose --speed 1", "--mass");
    expect_error("collide --part nose --mass 0 --speed 1", "--mass");
    expect_error("collide --part nose --mass -4 --speed 1", "--mass");
    expect_error("collide --part nose --mass 1e9 --speed 1", "--mass");
    expect_error("collide --part nose --mass nan --speed 1", "--mass");
    expect_error("collide --part nose --mass 67kg --speed 1", "--mass");
    expect_error("collide --part nose --mass", "--mass");
    expect_error("collide --part nose --mass 67", "--speed");
    expect_error("collide --part nose --mass 67 --speed -0.5", "--speed");
    expect_error("collide --part nose --mass 67 --speed 10.5", "--speed");
    expect_error("collide --part nose --mass 67 --speed NaN", "--speed");
    expect_error("collide --part nose --mass 67 --speed inf", "--speed");
    expect_error("collide --part nose --mass 67 --speed 1 --trace", "--trace");
    expect_error("collide --part nose --mass 67 --speed 1 --svg --json", "--svg");
    expect_error("collide --part nose --mass 67 --speed 1 --bogus", "--bogus");
    /* the range is named */
    char out[4096];
    run("build/ig-sim collide --part nose --mass 67 --speed 12", out, sizeof out);
    IG_CHECK(strstr(out, "[0, 10] m/s") != NULL);
    run("build/ig-sim collide --part nose --mass 0 --speed 1", out, sizeof out);
    IG_CHECK(strstr(out, "kg") != NULL);
    /* unwritable output file */
    IG_CHECK_EQ_INT(run("build/ig-sim collide --part nose --mass 67 --speed 1 --trace /nonexistent/dir/t.csv", out,
                        sizeof out),
                    2);
}

static void test_table_error_paths(void)
{
    expect_error("table", "--part");
    expect_error("table --part knee", "--part");
    expect_error("table --part nose --mass 0", "--mass");
    expect_error("table --part nose --mass abc", "--mass");
    expect_error("table --part nose --speed 1", "--speed");
    expect_error("table --part nose --constrained", "--constrained");
}

static void test_collide_json_and_files(void)
{
    char out[8192];
    int rc = run("build/ig-sim collide --part chest --mass 67 --speed 1 --json --trace build/test_collide.csv "
                 "--svg build/test_collide.svg",
                 out, sizeof out);
    IG_CHECK_EQ_INT(rc, 0);
    static const char *const keys[] = {"\"peak_force_N\"", "\"hic36\"", "\"a3ms_head_g\"", "\"neck_compression_N\"",
                                       "\"neck_tension_N\"", "\"neck_shear_N\"", "\"neck_moment_Nm\"",
                                       "\"chest_deflection_mm\"", "\"vc_m_s\"", "\"a3ms_chest_g\""};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        IG_CHECK_MSG(strstr(out, keys[i]) != NULL, keys[i]);
    }
    IG_CHECK_EQ_INT(count_lines(out), 1);
    FILE *f = fopen("build/test_collide.svg", "r");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        char buf[256];
        size_t n = fread(buf, 1, sizeof buf - 1u, f);
        buf[n] = '\0';
        IG_CHECK(strstr(buf, "<svg") != NULL);
        fclose(f);
    }
    f = fopen("build/test_collide.csv", "r");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        int lines = 0, ch;
        while ((ch = fgetc(f)) != EOF) {
            lines += (ch == '\n');
        }
        IG_CHECK_GT(lines, 100);
        fclose(f);
    }
    rc = run("build/ig-sim table --part neck --json", out, sizeof out);
    IG_CHECK_EQ_INT(rc, 0);
    IG_CHECK(strstr(out, "\"max_safe_speed_m_s\"") != NULL);
    rc = run("build/ig-sim collide --help", out, sizeof out);
    IG_CHECK_EQ_INT(rc, 0);
}

static void test_parser_directly(void)
{
    ig_collision_cli_opts o;
    char err[256];
    char *a1[] = {"collide", "--part", "neck", "--mass", "12", "--speed", "0.25", "--constrained", NULL};
    IG_CHECK(ig_collision_cli_parse(8, a1, false, &o, err, sizeof err));
    IG_CHECK_EQ_INT(o.part, IG_REGION_LARYNX);
    IG_CHECK_EQ_DBL(o.mass_kg, 12.0);
    IG_CHECK_EQ_DBL(o.speed_m_s, 0.25);
    IG_CHECK(o.constrained);
    char *a2[] = {"table", "--part", "chest", NULL};
    IG_CHECK(ig_collision_cli_parse(3, a2, true, &o, err, sizeof err));
    IG_CHECK_EQ_DBL(o.mass_kg, 67.0); /* KR6 default */
    IG_CHECK_STR(ig_collision_force_mark(IG_REGION_CHEST, 1360.0), "band");
    IG_CHECK_STR(ig_collision_force_mark(IG_REGION_CHEST, 2000.0), "critical");
    IG_CHECK_STR(ig_collision_force_mark(IG_REGION_FRONTAL, 3340.0), "ok");
    IG_CHECK_STR(ig_collision_force_mark(IG_REGION_FRONTAL, 4630.0), "critical");
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_collide_error_paths);
    IG_RUN(test_table_error_paths);
    IG_RUN(test_collide_json_and_files);
    IG_RUN(test_parser_directly);
    return ig_test_finish();
}

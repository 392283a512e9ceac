/* ig-sim collide / table: every error path of the command line (exit 2,
 * one line naming the argument and its accepted range; an unwritable
 * output file is refused before anything is simulated or printed), the
 * success paths (--json keys, --trace, --svg) and the chest compression
 * marks of the table. Runs build/ig-sim (made by `make
 * all` before the tests) and the library parser directly. */
#include "models/collision/ig_collision_cli.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Runs cmd, captures stdout+stderr into out; returns the exit status. */
static int run(const char *cmd, char *out, size_t cap)
{
    return ig_test_proc_run(cmd, IG_TEST_PROC_MERGE, out, cap);
}

static void expect_error(const char *args, const char *must_name)
{
    char cmd[256], out[4096];
    snprintf(cmd, sizeof cmd, "build/ig-sim %s", args);
    int rc = run(cmd, out, sizeof out);
    IG_CHECK_EQ_INT(rc, 2);
    IG_CHECK_EQ_INT(ig_test_proc_lines(out), 1);
    IG_CHECK_MSG(strstr(out, must_name) != NULL, args);
}

static void test_collide_error_paths(void)
{
    expect_error("collide", "--part");
    expect_error("collide --part elbow --mass 67 --speed 1", "--part");
    expect_error("collide --part --mass 67 --speed 1", "--part");
    expect_error("collide --part nasal --speed 1", "--mass");
    expect_error("collide --part nasal --mass 0 --speed 1", "--mass");
    expect_error("collide --part nasal --mass -4 --speed 1", "--mass");
    expect_error("collide --part nasal --mass 1e9 --speed 1", "--mass");
    expect_error("collide --part nasal --mass nan --speed 1", "--mass");
    expect_error("collide --part nasal --mass 67kg --speed 1", "--mass");
    expect_error("collide --part nasal --mass", "--mass");
    expect_error("collide --part nasal --mass 67", "--speed");
    expect_error("collide --part nasal --mass 67 --speed -0.5", "--speed");
    expect_error("collide --part nasal --mass 67 --speed 10.5", "--speed");
    expect_error("collide --part nasal --mass 67 --speed NaN", "--speed");
    expect_error("collide --part nasal --mass 67 --speed inf", "--speed");
    expect_error("collide --part nasal --mass 67 --speed 1 --trace", "--trace");
    expect_error("collide --part nasal --mass 67 --speed 1 --svg --json", "--svg");
    expect_error("collide --part nasal --mass 67 --speed 1 --bogus", "--bogus");
    /* the range is named */
    char out[4096];
    run("build/ig-sim collide --part nasal --mass 67 --speed 12", out, sizeof out);
    IG_CHECK(strstr(out, "[0, 10] m/s") != NULL);
    run("build/ig-sim collide --part nasal --mass 0 --speed 1", out, sizeof out);
    IG_CHECK(strstr(out, "kg") != NULL);
    /* unwritable output files: refused up front, the one line only (no result printed first) */
    expect_error("collide --part nasal --mass 67 --speed 1 --trace /nonexistent/dir/t.csv", "--trace");
    expect_error("collide --part nasal --mass 67 --speed 1 --svg /nonexistent/dir/t.svg", "--svg");
    expect_error("collide --part nasal --mass 67 --speed 1 --json --svg /nonexistent/dir/t.svg", "/nonexistent/dir/t.svg");
    expect_error("collide --part nasal --mass 67 --speed 1 --trace build", "--trace"); /* a directory */
    expect_error("collide --part nasal --mass 67 --speed 1 --trace build/t_same.out --svg build/t_same.out", "--svg");
    /* the --trace file opened before the --svg one failed is not left behind */
    (void)remove("build/test_collide_left.csv");
    expect_error("collide --part nasal --mass 67 --speed 1 --trace build/test_collide_left.csv --svg /nonexistent/t.svg",
                 "--svg");
    IG_CHECK(access("build/test_collide_left.csv", F_OK) != 0);
}

static void test_table_error_paths(void)
{
    expect_error("table", "--part");
    expect_error("table --part knee", "--part");
    expect_error("table --part nasal --mass 0", "--mass");
    expect_error("table --part nasal --mass abc", "--mass");
    expect_error("table --part nasal --speed 1", "--speed");
    expect_error("table --part nasal --constrained", "--constrained");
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
    IG_CHECK_EQ_INT(ig_test_proc_lines(out), 1);
    char buf[256];
    IG_CHECK_GT(ig_test_proc_read_file("build/test_collide.svg", buf, sizeof buf), 0u);
    IG_CHECK(strstr(buf, "<svg") != NULL);
    FILE *f = fopen("build/test_collide.csv", "r");
    IG_CHECK(f != NULL);
    if (f != NULL) {
        int lines = 0, ch;
        while ((ch = fgetc(f)) != EOF) {
            lines += (ch == '\n');
        }
        IG_CHECK_GT(lines, 100);
        fclose(f);
    }
    rc = run("build/ig-sim table --part larynx --json", out, sizeof out);
    IG_CHECK_EQ_INT(rc, 0);
    IG_CHECK(strstr(out, "\"max_safe_speed_m_s\"") != NULL);
    rc = run("build/ig-sim collide --help", out, sizeof out);
    IG_CHECK_EQ_INT(rc, 0);
}

/* the mark a chest compression must get: ok below the 22 mm tolerance
 * (paper Sec. 2.3), critical from the 31 mm of medium injury (Sec. 4.3.3),
 * the band between */
static const char *want_cc_mark(double cc_mm)
{
    return (cc_mm < IG_TOL_CHEST_DEFLECTION_MM) ? "ok" : ((cc_mm < 31.0) ? "band" : "critical");
}

static const char *symbol_of(const char *mark)
{
    return (strcmp(mark, "ok") == 0) ? "ok" : ((strcmp(mark, "band") == 0) ? "~" : "x");
}

static void test_table_marks_chest_compression(void)
{
    /* the library mark at the cited boundaries */
    IG_CHECK_STR(ig_collision_cc_mark(IG_TOL_CHEST_DEFLECTION_MM - 1e-9), "ok");
    IG_CHECK_STR(ig_collision_cc_mark(IG_TOL_CHEST_DEFLECTION_MM), "band");
    IG_CHECK_STR(ig_collision_cc_mark(IG_COLLISION_CC_MEDIUM_INJURY_MM - 1e-9), "band");
    IG_CHECK_STR(ig_collision_cc_mark(IG_COLLISION_CC_MEDIUM_INJURY_MM), "critical");
    IG_CHECK_STR(ig_collision_cc_mark(NAN), "critical");
    IG_CHECK_EQ_DBL(IG_COLLISION_CC_MEDIUM_INJURY_MM, 31.0);
    /* JSON: every row and contact case carries cc_mark, consistent with its CC */
    static char out[16384];
    IG_CHECK_EQ_INT(run("build/ig-sim table --part chest --json", out, sizeof out), 0);
    int n_marks = 0;
    bool cc_only = false; /* a cell the force calls ok but the compression does not */
    for (const char *p = strstr(out, "\"chest_deflection_mm\":"); p != NULL;
         p = strstr(p + 1, "\"chest_deflection_mm\":")) {
        const double cc = strtod(p + strlen("\"chest_deflection_mm\":"), NULL);
        const char *m = strstr(p, "\"cc_mark\":\"");
        if (!IG_CHECK(m != NULL)) {
            return;
        }
        m += strlen("\"cc_mark\":\"");
        IG_CHECK_MSG(strncmp(m, want_cc_mark(cc), strlen(want_cc_mark(cc))) == 0, m);
        /* the force mark of the same cell comes before it */
        const char *fm = p;
        while ((fm > out) && (strncmp(fm, "\"force_mark\":\"", 14) != 0)) {
            fm--;
        }
        if ((strncmp(fm + 14, "ok", 2) == 0) && (strcmp(want_cc_mark(cc), "ok") != 0)) {
            cc_only = true;
        }
        n_marks++;
    }
    IG_CHECK_EQ_INT(n_marks, 8); /* 4 speeds x 2 contact cases */
    IG_CHECK(cc_only);           /* the reviewer's case: force ok, CC above 22 mm */
    /* text: per row, the CC mark stands before each CC value */
    IG_CHECK_EQ_INT(run("build/ig-sim table --part chest", out, sizeof out), 0);
    IG_CHECK(strstr(out, "CC marks:") != NULL);
    int rows = 0;
    for (char *line = strtok(out, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        char tok[20][24];
        int nt = 0;
        for (const char *q = line; (*q != '\0') && (nt < 20);) {
            while (*q == ' ') {
                q++;
            }
            int len = 0;
            while ((q[len] != ' ') && (q[len] != '\0') && (len < 23)) {
                tok[nt][len] = q[len];
                len++;
            }
            tok[nt][len] = '\0';
            q += len;
            nt += (len > 0) ? 1 : 0;
        }
        /* v | mF F mCC CC VC ma a | mF F mCC CC VC */
        if ((nt != 15) || (strcmp(tok[1], "|") != 0)) {
            continue;
        }
        rows++;
        IG_CHECK_STR(tok[4], symbol_of(want_cc_mark(strtod(tok[5], NULL))));
        IG_CHECK_STR(tok[12], symbol_of(want_cc_mark(strtod(tok[13], NULL))));
        /* the force marks are kept */
        IG_CHECK_STR(tok[2], symbol_of(ig_collision_force_mark(IG_REGION_CHEST, 1e3 * strtod(tok[3], NULL))));
    }
    IG_CHECK_EQ_INT(rows, 4);
}

static void test_parser_directly(void)
{
    ig_collision_cli_opts o;
    char err[256];
    char *a1[] = {"collide", "--part", "larynx", "--mass", "12", "--speed", "0.25", "--constrained", NULL};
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
    IG_RUN(test_table_marks_chest_compression);
    IG_RUN(test_parser_directly);
    return ig_test_finish();
}

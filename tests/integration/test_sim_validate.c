/* Integration test of `ig-sim validate` (issue 13, item 4): it prints every
 * cell of models/collision/ig_paper_cells.c and every Sec. 4.3-4.4
 * statement, exits 0 with the shipped factor, and exits 1 when a covering
 * condition is broken (a smaller factor, a larger spread); bad arguments
 * exit 2 with one line. Runs build/ig-sim from the repository root. */
#include "models/collision/ig_paper_cells.h"
#include "models/core/ig_model_uncertainty.h"
#include "tests/harness/ig_test.h"
#include "tests/harness/ig_test_proc.h"

#include <stdio.h>
#include <string.h>

static char g_out[262144];

static int run(const char *cmd, ig_test_proc_stderr mode)
{
    return ig_test_proc_run(cmd, mode, g_out, sizeof g_out);
}

/* Number of lines of g_out that start with prefix. */
static int lines_starting(const char *prefix)
{
    int n = 0;
    size_t len = strlen(prefix);
    const char *p = g_out;
    while (*p != '\0') {
        if (strncmp(p, prefix, len) == 0) {
            n++;
        }
        const char *nl = strchr(p, '\n');
        if (nl == NULL) {
            break;
        }
        p = nl + 1;
    }
    return n;
}

/* true if a line of g_out starts with prefix and contains a and b. */
static bool line_with(const char *prefix, const char *a, const char *b)
{
    const char *p = g_out;
    while (*p != '\0') {
        const char *nl = strchr(p, '\n');
        size_t len = (nl != NULL) ? (size_t)(nl - p) : strlen(p);
        char line[512];
        if (len < sizeof line) {
            memcpy(line, p, len);
            line[len] = '\0';
            if ((strncmp(line, prefix, strlen(prefix)) == 0) && (strstr(line, a) != NULL) &&
                (strstr(line, b) != NULL)) {
                return true;
            }
        }
        if (nl == NULL) {
            break;
        }
        p = nl + 1;
    }
    return false;
}

static void test_prints_every_cell_and_passes(void)
{
    IG_CHECK_EQ_INT(run("build/ig-sim validate", IG_TEST_PROC_DROP), 0);
    const ig_paper_cell *cells = NULL;
    size_t n = ig_paper_cells(&cells);
    /* one row per cell: count them per table */
    const char *tables[] = {"III ", "V ", "VII ", "VIII ", "IX ", "X "};
    int rows = 0;
    for (size_t t = 0; t < sizeof tables / sizeof tables[0]; t++) {
        int expect = 0;
        for (size_t i = 0; i < n; i++) {
            char name[16];
            (void)snprintf(name, sizeof name, "%s ", cells[i].table);
            expect += (strcmp(name, tables[t]) == 0) ? 1 : 0;
        }
        IG_CHECK_GT(expect, 0);
        IG_CHECK_EQ_INT(lines_starting(tables[t]), expect);
        rows += expect;
    }
    IG_CHECK_EQ_INT(rows, (int)n);
    const ig_paper_statement *st = NULL;
    IG_CHECK_EQ_INT(lines_starting("Sec. "), (int)ig_paper_statements(&st));
    IG_CHECK(strstr(g_out, "NOT COVERED") == NULL);
    IG_CHECK(strstr(g_out, "0 force cell(s) not covered, 0 stated exceedance(s) not covered") != NULL);
    IG_CHECK(strstr(g_out, "0 outside and not listed, 0 listed but within (stale)") != NULL);
    char want[64];
    (void)snprintf(want, sizeof want, "U = %.3f", (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT);
    IG_CHECK(strstr(g_out, want) != NULL);
}

static void test_fails_when_a_condition_is_broken(void)
{
    /* the factor before issue 13 leaves the constrained nose and larynx uncovered */
    IG_CHECK_EQ_INT(run("build/ig-sim validate --uncertainty 1.65", IG_TEST_PROC_DROP), 1);
    IG_CHECK(strstr(g_out, "NOT COVERED") != NULL);
    IG_CHECK(line_with("VIII ", "clamped", "NOT COVERED"));
    /* a larger spread with the shipped factor */
    IG_CHECK_EQ_INT(run("build/ig-sim validate --spread 2.0", IG_TEST_PROC_DROP), 1);
    /* the factor the check asks for, just below what it needs: still fails */
    IG_CHECK_EQ_INT(run("build/ig-sim validate --uncertainty 2.2", IG_TEST_PROC_DROP), 1);
}

static void test_hypotheses_and_bad_arguments(void)
{
    IG_CHECK_EQ_INT(run("build/ig-sim validate --hypothesis no-brake --summary", IG_TEST_PROC_DROP), 0);
    IG_CHECK(strstr(g_out, "hypothesis no-brake") != NULL);
    IG_CHECK(strstr(g_out, "ratio ") != NULL);
    const char *bad[] = {"build/ig-sim validate --uncertainty 0.9", "build/ig-sim validate --uncertainty x",
                         "build/ig-sim validate --uncertainty 0x3", "build/ig-sim validate --summary --summary",
                         "build/ig-sim validate --spread", "build/ig-sim validate --hypothesis bogus",
                         "build/ig-sim validate --bogus"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char err[1024];
        char out[1024];
        int rc = ig_test_proc_run_split(bad[i], out, sizeof out, err, sizeof err);
        IG_CHECK_EQ_INT(rc, 2);
        IG_CHECK_EQ_INT(ig_test_proc_lines(err), 1);
    }
    IG_CHECK_EQ_INT(run("build/ig-sim validate --help", IG_TEST_PROC_DROP), 0);
    IG_CHECK(strstr(g_out, "--hypothesis") != NULL);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_prints_every_cell_and_passes);
    IG_RUN(test_fails_when_a_condition_is_broken);
    IG_RUN(test_hypotheses_and_bad_arguments);
    return ig_test_finish();
}

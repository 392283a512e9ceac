/* ig_test: see ig_test.h for the contract. */
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int g_passed;
static int g_failed;
static int g_skipped;
static int g_case_checks;
static int g_case_failures;
static bool g_case_skipped;
static const char *g_only;
static const char *g_case_name = "?";

void ig_test_init(int argc, char **argv)
{
    g_only = (argc > 1) ? argv[1] : NULL;
}

void ig_test_run(const char *name, void (*fn)(void))
{
    if ((g_only != NULL) && (strcmp(g_only, name) != 0)) {
        return;
    }
    g_case_checks = 0;
    g_case_failures = 0;
    g_case_skipped = false;
    g_case_name = name;
    fn();
    if (g_case_skipped) {
        g_skipped++;
    } else if (g_case_checks == 0) {
        printf("FAIL %s: no assertion was checked\n", name);
        g_failed++;
    } else if (g_case_failures > 0) {
        printf("FAIL %s (%d failed checks)\n", name, g_case_failures);
        g_failed++;
    } else {
        printf("ok   %s\n", name);
        g_passed++;
    }
    fflush(stdout);
}

void ig_test_skip(const char *reason)
{
    printf("SKIP %s: %s\n", g_case_name, reason);
    g_case_skipped = true;
}

int ig_test_case_failures(void)
{
    return g_case_failures;
}

int ig_test_finish(void)
{
    if (g_skipped > 0) {
        printf("%d passed, %d failed, %d skipped\n", g_passed, g_failed, g_skipped);
    } else {
        printf("%d passed, %d failed\n", g_passed, g_failed);
    }
    return (g_failed == 0 && g_passed > 0) ? 0 : 1;
}

static bool record(bool ok)
{
    g_case_checks++;
    if (!ok) {
        g_case_failures++;
    }
    return ok;
}

bool ig_test_check(bool ok, const char *file, int line, const char *expr)
{
    if (!ok) {
        printf("  FAIL %s:%d: %s\n", file, line, expr);
    }
    return record(ok);
}

bool ig_test_check_int(bool ok, long long a, long long b, const char *op, const char *file, int line,
                       const char *ea, const char *eb)
{
    if (!ok) {
        printf("  FAIL %s:%d: %s %s %s (%lld vs %lld)\n", file, line, ea, op, eb, a, b);
    }
    return record(ok);
}

bool ig_test_check_uint(bool ok, unsigned long long a, unsigned long long b, const char *op, const char *file,
                        int line, const char *ea, const char *eb)
{
    if (!ok) {
        printf("  FAIL %s:%d: %s %s %s (0x%llx vs 0x%llx)\n", file, line, ea, op, eb, a, b);
    }
    return record(ok);
}

bool ig_test_check_dbl(bool ok, double a, double b, const char *op, const char *file, int line, const char *ea,
                       const char *eb)
{
    if (!ok) {
        printf("  FAIL %s:%d: %s %s %s (%.17g vs %.17g)\n", file, line, ea, op, eb, a, b);
    }
    return record(ok);
}

static const char *op_text(ig_test_op op)
{
    static const char *const k_text[] = {"==", "<=", "<", ">=", ">"};
    return k_text[(int)op];
}

#define IG_TEST_APPLY(op, a, b)                                                                      \
    (((op) == IG_TEST_EQ) ? ((a) == (b)) : ((op) == IG_TEST_LE) ? ((a) <= (b)) : ((op) == IG_TEST_LT) \
                                                                                  ? ((a) < (b))       \
                                                 : ((op) == IG_TEST_GE) ? ((a) >= (b)) : ((a) > (b)))

bool ig_test_cmp_int(long long a, long long b, ig_test_op op, const char *file, int line, const char *ea,
                     const char *eb)
{
    return ig_test_check_int(IG_TEST_APPLY(op, a, b), a, b, op_text(op), file, line, ea, eb);
}

bool ig_test_cmp_uint(unsigned long long a, unsigned long long b, ig_test_op op, const char *file, int line,
                      const char *ea, const char *eb)
{
    return ig_test_check_uint(IG_TEST_APPLY(op, a, b), a, b, op_text(op), file, line, ea, eb);
}

bool ig_test_cmp_dbl(double a, double b, ig_test_op op, const char *file, int line, const char *ea, const char *eb)
{
    return ig_test_check_dbl(IG_TEST_APPLY(op, a, b), a, b, op_text(op), file, line, ea, eb);
}

bool ig_test_check_near(double a, double b, double tol, const char *file, int line, const char *ea, const char *eb)
{
    bool ok = isfinite(a) && isfinite(b) && (fabs(a - b) <= tol);
    if (!ok) {
        printf("  FAIL %s:%d: |%s - %s| <= %g (%.17g vs %.17g, diff %.3g)\n", file, line, ea, eb, tol, a, b,
               fabs(a - b));
    }
    return record(ok);
}

bool ig_test_check_rel(double a, double b, double rel, const char *file, int line, const char *ea, const char *eb)
{
    double scale = fmax(fabs(a), fabs(b));
    bool ok = isfinite(a) && isfinite(b) && (fabs(a - b) <= rel * scale);
    if (!ok) {
        printf("  FAIL %s:%d: %s ~ %s within %g relative (%.17g vs %.17g, rel %.3g)\n", file, line, ea, eb, rel, a, b,
               (scale > 0.0) ? fabs(a - b) / scale : 0.0);
    }
    return record(ok);
}

bool ig_test_check_str(const char *a, const char *b, const char *file, int line, const char *ea, const char *eb)
{
    bool ok = (a != NULL) && (b != NULL) && (strcmp(a, b) == 0);
    if (!ok) {
        printf("  FAIL %s:%d: %s == %s (\"%s\" vs \"%s\")\n", file, line, ea, eb, a ? a : "(null)", b ? b : "(null)");
    }
    return record(ok);
}

void ig_test_rng_seed(ig_test_rng *r, uint64_t seed)
{
    r->s = (seed == 0u) ? 0x9E3779B97F4A7C15ull : seed;
}

uint64_t ig_test_rng_u64(ig_test_rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return r->s * 0x2545F4914F6CDD1Dull;
}

double ig_test_rng_uniform(ig_test_rng *r, double lo, double hi)
{
    double u = (double)(ig_test_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * u;
}

/* ig_test: the project's small test harness (host only).
 *
 * A test program is a set of named cases run from main():
 *
 *     static void test_crc_vectors(void) { IG_CHECK_EQ_U(crc, 0x4Bu); }
 *     int main(int argc, char **argv) {
 *         ig_test_init(argc, argv);
 *         IG_RUN(test_crc_vectors);
 *         return ig_test_finish();
 *     }
 *
 * Contract:
 * - A case passes when none of its checks failed; every failed check prints
 *   "FAIL file:line: expression" with the values compared.
 * - A case that ran no check at all counts as failed ("no assertion"), so a
 *   test cannot pass by doing nothing.
 * - IG_SKIP(reason) marks the current case skipped (reported, never hidden).
 * - ig_test_finish() prints "N passed, N failed[, N skipped]" as the last
 *   line and returns the exit status (0 only if nothing failed).
 * - `prog NAME` runs only the case NAME (for debugging).
 */
#ifndef IG_TEST_H
#define IG_TEST_H

#include <stdbool.h>
#include <stdint.h>

void ig_test_init(int argc, char **argv);
int ig_test_finish(void);
void ig_test_run(const char *name, void (*fn)(void));
void ig_test_skip(const char *reason);

/* Check primitives; each returns true when the check held. */
bool ig_test_check(bool ok, const char *file, int line, const char *expr);
bool ig_test_check_int(bool ok, long long a, long long b, const char *op, const char *file, int line,
                       const char *ea, const char *eb);
bool ig_test_check_uint(bool ok, unsigned long long a, unsigned long long b, const char *op, const char *file,
                        int line, const char *ea, const char *eb);
bool ig_test_check_dbl(bool ok, double a, double b, const char *op, const char *file, int line, const char *ea,
                       const char *eb);
bool ig_test_check_near(double a, double b, double tol, const char *file, int line, const char *ea, const char *eb);
bool ig_test_check_rel(double a, double b, double rel, const char *file, int line, const char *ea, const char *eb);
bool ig_test_check_str(const char *a, const char *b, const char *file, int line, const char *ea, const char *eb);

typedef enum { IG_TEST_EQ, IG_TEST_LE, IG_TEST_LT, IG_TEST_GE, IG_TEST_GT } ig_test_op;
bool ig_test_cmp_int(long long a, long long b, ig_test_op op, const char *file, int line, const char *ea,
                     const char *eb);
bool ig_test_cmp_uint(unsigned long long a, unsigned long long b, ig_test_op op, const char *file, int line,
                      const char *ea, const char *eb);
bool ig_test_cmp_dbl(double a, double b, ig_test_op op, const char *file, int line, const char *ea, const char *eb);

/* Number of failed checks so far in the current case (for early return). */
int ig_test_case_failures(void);

#define IG_RUN(fn) ig_test_run(#fn, fn)
#define IG_SKIP(reason) ig_test_skip(reason)
#define IG_CHECK(c) ig_test_check((c) ? true : false, __FILE__, __LINE__, #c)
#define IG_CHECK_MSG(c, msg) ig_test_check((c) ? true : false, __FILE__, __LINE__, msg)
/* Each operand is evaluated exactly once (the comparison is done inside the
 * harness), so a check may wrap a call with side effects. */
#define IG_CHECK_EQ_INT(a, b) ig_test_cmp_int((long long)(a), (long long)(b), IG_TEST_EQ, __FILE__, __LINE__, #a, #b)
#define IG_CHECK_EQ_U(a, b) \
    ig_test_cmp_uint((unsigned long long)(a), (unsigned long long)(b), IG_TEST_EQ, __FILE__, __LINE__, #a, #b)
#define IG_CHECK_LE(a, b) ig_test_cmp_dbl((double)(a), (double)(b), IG_TEST_LE, __FILE__, __LINE__, #a, #b)
#define IG_CHECK_LT(a, b) ig_test_cmp_dbl((double)(a), (double)(b), IG_TEST_LT, __FILE__, __LINE__, #a, #b)
#define IG_CHECK_GE(a, b) ig_test_cmp_dbl((double)(a), (double)(b), IG_TEST_GE, __FILE__, __LINE__, #a, #b)
#define IG_CHECK_GT(a, b) ig_test_cmp_dbl((double)(a), (double)(b), IG_TEST_GT, __FILE__, __LINE__, #a, #b)
#define IG_CHECK_EQ_DBL(a, b) ig_test_cmp_dbl((double)(a), (double)(b), IG_TEST_EQ, __FILE__, __LINE__, #a, #b)
/* |a - b| <= tol */
#define IG_CHECK_NEAR(a, b, tol) ig_test_check_near((double)(a), (double)(b), (double)(tol), __FILE__, __LINE__, #a, #b)
/* |a - b| <= rel * max(|a|, |b|) */
#define IG_CHECK_REL(a, b, rel) ig_test_check_rel((double)(a), (double)(b), (double)(rel), __FILE__, __LINE__, #a, #b)
#define IG_CHECK_STR(a, b) ig_test_check_str((a), (b), __FILE__, __LINE__, #a, #b)

/* Deterministic pseudo-random numbers for property tests (xorshift64*). */
typedef struct {
    uint64_t s;
} ig_test_rng;
void ig_test_rng_seed(ig_test_rng *r, uint64_t seed);
uint64_t ig_test_rng_u64(ig_test_rng *r);
double ig_test_rng_uniform(ig_test_rng *r, double lo, double hi); /* [lo, hi) */

#endif

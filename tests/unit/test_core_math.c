/* Unit tests of models/core: ig_math (both precisions) and ig_assert. */
#include "models/core/ig_assert.h"
#include "models/core/ig_math.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdint.h>

static void test_sin_cos_double_matches_libm(void)
{
    double worst = 0.0;
    for (int i = -20000; i <= 20000; i++) {
        double x = (double)i * 0.0031;
        worst = fmax(worst, fabs(ig_sin_d(x) - sin(x)));
        worst = fmax(worst, fabs(ig_cos_d(x) - cos(x)));
    }
    IG_CHECK_LE(worst, 1e-14);
}

static void test_sin_cos_float_matches_libm(void)
{
    double worst = 0.0;
    for (int i = -2000; i <= 2000; i++) {
        float x = (float)i * 0.0071f;
        worst = fmax(worst, fabs((double)ig_sin_f(x) - sin((double)x)));
        worst = fmax(worst, fabs((double)ig_cos_f(x) - cos((double)x)));
    }
    IG_CHECK_LE(worst, 1e-6);
}

static void test_sqrt_and_edge_cases(void)
{
    IG_CHECK_NEAR(ig_sqrt_d(2.0), sqrt(2.0), 1e-16);
    IG_CHECK_NEAR(ig_sqrt_f(9.0f), 3.0, 0.0);
    IG_CHECK_EQ_DBL(ig_sqrt_d(-1.0), 0.0);
    IG_CHECK_EQ_DBL(ig_sqrt_d(NAN), 0.0);
    IG_CHECK(!ig_isfinite_d(NAN));
    IG_CHECK(!ig_isfinite_d(INFINITY));
    IG_CHECK(!ig_isfinite_f(-INFINITY));
    IG_CHECK(ig_isfinite_f(1.0e38f));
    IG_CHECK_EQ_DBL(ig_sin_d(NAN), 0.0);
    IG_CHECK_EQ_DBL(ig_cos_d(INFINITY), 1.0);
    IG_CHECK_EQ_DBL(ig_fmin_d(1.0, 2.0), 1.0);
    IG_CHECK_EQ_DBL(ig_fmax_f(1.0f, 2.0f), 2.0);
    IG_CHECK_EQ_DBL(ig_fabs_d(-3.0), 3.0);
}

/* The software sqrt must give the same bits as the hardware instruction
 * (IEEE 754 round to nearest) over normal, subnormal and edge inputs. */
static void test_soft_sqrt_is_correctly_rounded(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 42u);
    int mismatches = 0;
    for (int i = 0; i < 200000; i++) {
        union {
            double d;
            uint64_t u;
        } x;
        x.u = ig_test_rng_u64(&rng) & 0x7FEFFFFFFFFFFFFFull; /* positive, finite */
        if (x.d == 0.0) {
            continue;
        }
        double a = ig_sqrt_soft_d(x.d);
        double b = sqrt(x.d);
        if (a != b) {
            mismatches++;
        }
    }
    IG_CHECK_EQ_INT(mismatches, 0);
    IG_CHECK_EQ_DBL(ig_sqrt_soft_d(4.0), 2.0);
    IG_CHECK_EQ_DBL(ig_sqrt_soft_d(4.9406564584124654e-324), sqrt(4.9406564584124654e-324));
    IG_CHECK_EQ_DBL(ig_sqrt_soft_d(1.7976931348623157e308), sqrt(1.7976931348623157e308));
    IG_CHECK(isnan(ig_sqrt_soft_d(-1.0)));
    IG_CHECK_EQ_DBL(ig_sqrt_soft_d(0.0), 0.0);
}

static void test_assert_records_first_failure(void)
{
    ig_assert_reset();
    IG_CHECK(!ig_assert_failed());
    IG_ASSERT(1 == 1);
    IG_CHECK(!ig_assert_failed());
    IG_ASSERT(1 == 2);
    unsigned first_line = (unsigned)__LINE__ - 1u;
    IG_ASSERT(2 == 3);
    IG_CHECK(ig_assert_failed());
    IG_CHECK_EQ_U(ig_assert_get()->line, first_line);
    IG_CHECK_EQ_U(ig_assert_get()->count, 2u);
    ig_assert_reset();
    IG_CHECK(!ig_assert_failed());
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_sin_cos_double_matches_libm);
    IG_RUN(test_sin_cos_float_matches_libm);
    IG_RUN(test_sqrt_and_edge_cases);
    IG_RUN(test_soft_sqrt_is_correctly_rounded);
    IG_RUN(test_assert_records_first_failure);
    return ig_test_finish();
}

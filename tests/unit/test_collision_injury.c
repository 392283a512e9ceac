/* Unit tests of models/collision/ig_injury: every criterion against a
 * signal with a closed-form answer, plus the error paths. */
#include "models/collision/ig_injury.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

/* HIC of a half-sine A sin(pi t / T), T <= 36 ms: the best window is
 * symmetric about the peak, half-angle x with tan x = 5x/3 (from d/dx of
 * sin^2.5 x / x^1.5 = 0); HIC = A^2.5 T (2/pi) sin^2.5(x) / x^1.5. */
static double half_sine_hic(double a, double t)
{
    double lo = 0.5, hi = 1.5;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (tan(mid) - 5.0 * mid / 3.0 < 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    double x = 0.5 * (lo + hi);
    return pow(a, 2.5) * t * (2.0 / PI) * pow(sin(x), 2.5) / pow(x, 1.5);
}

static void test_hic_half_sine(void)
{
    const double dt = 1e-5, T = 0.010, A = 60.0;
    size_t n = 1500; /* 15 ms record, pulse in the first 10 ms */
    double *a = calloc(n, sizeof *a);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt;
        a[i] = (t <= T) ? A * sin(PI * t / T) : 0.0;
    }
    double hic = 0.0;
    size_t i1 = 0, i2 = 0;
    IG_CHECK_EQ_INT(ig_injury_hic(a, n, dt, 0.036, &hic, &i1, &i2), IG_OK);
    IG_CHECK_REL(hic, half_sine_hic(A, T), 1e-3);
    /* the window is symmetric about the peak at 5 ms */
    IG_CHECK_NEAR(0.5 * (double)(i1 + i2) * dt, 0.005, 2e-5);
    free(a);
}

static void test_hic_window_limit_constant_pulse(void)
{
    /* 100 ms of 50 g: the 36 ms limit binds, HIC = 0.036 * 50^2.5 */
    const double dt = 1e-4;
    size_t n = 1001;
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++) {
        a[i] = 50.0;
    }
    double hic = 0.0;
    IG_CHECK_EQ_INT(ig_injury_hic(a, n, dt, 0.036, &hic, NULL, NULL), IG_OK);
    IG_CHECK_REL(hic, 0.036 * pow(50.0, 2.5), 1e-9);
    /* negative samples count by magnitude */
    for (size_t i = 0; i < n; i++) {
        a[i] = -50.0;
    }
    IG_CHECK_EQ_INT(ig_injury_hic(a, n, dt, 0.036, &hic, NULL, NULL), IG_OK);
    IG_CHECK_REL(hic, 0.036 * pow(50.0, 2.5), 1e-9);
    free(a);
}

static void test_hic_exact_against_brute_force(void)
{
    /* the pruned search equals the plain double loop on a random signal */
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 42u);
    const double dt = 1e-4;
    size_t n = 600;
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++) {
        a[i] = ig_test_rng_uniform(&rng, 0.0, 30.0) * ((i > 200 && i < 300) ? 3.0 : 1.0);
    }
    double hic = 0.0;
    IG_CHECK_EQ_INT(ig_injury_hic(a, n, dt, 0.036, &hic, NULL, NULL), IG_OK);
    double best = 0.0;
    for (size_t i = 0; i < n; i++) {
        double integral = 0.0;
        for (size_t j = i + 1; j < n && (j - i) <= 360u; j++) {
            integral += 0.5 * dt * (a[j - 1] + a[j]);
            double tt = (double)(j - i) * dt;
            best = fmax(best, tt * pow(integral / tt, 2.5));
        }
    }
    IG_CHECK_REL(hic, best, 1e-12);
    free(a);
}

/* plain double loop over every window of at most w samples: the definition */
static double hic_brute_force(const double *a, size_t n, double dt, size_t w, size_t *b1, size_t *b2)
{
    double best = 0.0;
    for (size_t i = 0; i < n; i++) {
        double integral = 0.0;
        for (size_t j = i + 1; j < n && (j - i) <= w; j++) {
            integral += 0.5 * dt * (fabs(a[j - 1]) + fabs(a[j]));
            double tt = (double)(j - i) * dt;
            double v = tt * pow(integral / tt, 2.5);
            if (v > best) {
                best = v;
                *b1 = i;
                *b2 = j;
            }
        }
    }
    return best;
}

static void test_hic_exact_on_pulse_shapes(void)
{
    /* The pruned search (rows skipped by an upper bound, the most promising
     * row first) against the definition on the kinds of signal the model
     * produces: a short sharp pulse, a long low hump with a rebound, noise
     * on both, signed samples; several sample steps and windows, including
     * records shorter than the window. */
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 7u);
    const double dts[3] = {1e-4, 1.2e-4, 3.75e-4};
    const double windows[2] = {0.036, 0.015};
    for (int shape = 0; shape < 4; shape++) {
        for (int d = 0; d < 3; d++) {
            for (int wi = 0; wi < 2; wi++) {
                double dt = dts[d];
                size_t n = (shape == 3) ? 40u : 500u;
                double *a = malloc(n * sizeof *a);
                for (size_t i = 0; i < n; i++) {
                    double t = (double)i * dt;
                    double v;
                    if (shape == 0) { /* 5 ms half-sine at 20 ms */
                        v = ((t > 0.02) && (t < 0.025)) ? 60.0 * sin(PI * (t - 0.02) / 0.005) : 0.0;
                    } else if (shape == 1) { /* 40 ms hump, then a rebound of the other sign */
                        v = (t < 0.04) ? 5.0 * sin(PI * t / 0.04) : -2.0 * sin(PI * (t - 0.04) / 0.03);
                    } else { /* noise on a hump (shape 3: a record shorter than the window) */
                        v = 3.0 * exp(-pow((t - 0.03) / 0.01, 2.0)) + ig_test_rng_uniform(&rng, -1.0, 1.0);
                    }
                    a[i] = v;
                }
                size_t w = (size_t)floor(windows[wi] / dt * (1.0 + 1e-9));
                size_t e1 = 0, e2 = 0, i1 = 0, i2 = 0;
                double expect = hic_brute_force(a, n, dt, w, &e1, &e2);
                double hic = 0.0;
                IG_CHECK_EQ_INT(ig_injury_hic(a, n, dt, windows[wi], &hic, &i1, &i2), IG_OK);
                IG_CHECK_REL(hic, expect, 1e-12);
                IG_CHECK(i2 > i1);
                IG_CHECK((double)(i2 - i1) * dt <= windows[wi] * (1.0 + 1e-9));
                free(a);
            }
        }
    }
}

static void test_a3ms_constant_and_triangle(void)
{
    const double dt = 1e-5;
    size_t n = 2001; /* 20 ms */
    double *a = calloc(n, sizeof *a);
    /* constant 40 g for 10 ms (samples 500..1500) */
    for (size_t i = 500; i <= 1500; i++) {
        a[i] = 40.0;
    }
    double v = 0.0;
    IG_CHECK_EQ_INT(ig_injury_a3ms(a, n, dt, 0.003, &v), IG_OK);
    IG_CHECK_REL(v, 40.0, 1e-12);
    /* symmetric triangle, peak A at 10 ms, base T = 10 ms:
     * best 3 ms mean is centred, A (1 - w / (2T)) = 0.85 A */
    const double A = 80.0, T = 0.010;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt - 0.010;
        a[i] = fmax(0.0, A * (1.0 - 2.0 * fabs(t) / T));
    }
    IG_CHECK_EQ_INT(ig_injury_a3ms(a, n, dt, 0.003, &v), IG_OK);
    IG_CHECK_REL(v, A * (1.0 - 0.003 / (2.0 * T)), 1e-9);
    /* the cumulative reading: level exceeded for 3 ms in total, A (1 - 3/10) */
    IG_CHECK_EQ_INT(ig_injury_a3ms_cumulative(a, n, dt, 0.003, &v), IG_OK);
    IG_CHECK_REL(v, A * (1.0 - 0.003 / T), 2e-3);
    free(a);
}

static void test_a3ms_short_record_and_window_check(void)
{
    double a[11];
    for (int i = 0; i < 11; i++) {
        a[i] = 10.0;
    }
    double v = -1.0;
    /* 1 ms record of 10 g in a 3 ms window: zero padding gives 10/3 g */
    IG_CHECK_EQ_INT(ig_injury_a3ms(a, 11, 1e-4, 0.003, &v), IG_OK);
    IG_CHECK_REL(v, 10.0 / 3.0, 1e-12);
    /* window not a whole number of samples */
    v = -1.0;
    IG_CHECK_EQ_INT(ig_injury_a3ms(a, 11, 0.7e-3, 0.003, &v), IG_E_RANGE);
    IG_CHECK_EQ_DBL(v, -1.0);
}

static void test_vc_sine_deflection(void)
{
    /* D = D0 sin(w t): VC = c D0^2 w sin cos / l, max c D0^2 w / (2 l) at w t = pi/4 */
    const double D0 = 0.04, w = 2.0 * PI * 5.0, dt = 1e-5;
    size_t n = (size_t)(PI / w / dt);
    double *d = malloc(n * sizeof *d);
    double *r = malloc(n * sizeof *r);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt;
        d[i] = D0 * sin(w * t);
        r[i] = D0 * w * cos(w * t);
    }
    double expect = IG_VC_SCALE_HYBRID3 * D0 * D0 * w / (2.0 * IG_VC_DEPTH_HYBRID3_M);
    double vc = 0.0;
    IG_CHECK_EQ_INT(ig_injury_vc(d, r, n, dt, IG_VC_SCALE_HYBRID3, IG_VC_DEPTH_HYBRID3_M, &vc), IG_OK);
    IG_CHECK_REL(vc, expect, 1e-6);
    IG_CHECK_EQ_INT(ig_injury_vc(d, NULL, n, dt, IG_VC_SCALE_HYBRID3, IG_VC_DEPTH_HYBRID3_M, &vc), IG_OK);
    IG_CHECK_REL(vc, expect, 1e-6);
    /* recovery (D' < 0) never counts */
    for (size_t i = 0; i < n; i++) {
        r[i] = -fabs(r[i]);
    }
    IG_CHECK_EQ_INT(ig_injury_vc(d, r, n, dt, IG_VC_SCALE_HYBRID3, IG_VC_DEPTH_HYBRID3_M, &vc), IG_OK);
    IG_CHECK_EQ_DBL(vc, 0.0);
    free(d);
    free(r);
}

static void test_peaks(void)
{
    const double x[5] = {1.0, -7.0, 3.0, 2.0, -1.0};
    double p = 0.0;
    IG_CHECK_EQ_INT(ig_injury_peak(x, 5, &p), IG_OK);
    IG_CHECK_EQ_DBL(p, 3.0);
    IG_CHECK_EQ_INT(ig_injury_peak_negative(x, 5, &p), IG_OK);
    IG_CHECK_EQ_DBL(p, 7.0);
    IG_CHECK_EQ_INT(ig_injury_peak_abs(x, 5, &p), IG_OK);
    IG_CHECK_EQ_DBL(p, 7.0);
}

static void test_error_paths(void)
{
    double x[3] = {1.0, NAN, 2.0};
    double good[3] = {1.0, 2.0, 3.0};
    double out = -5.0;
    IG_CHECK_EQ_INT(ig_injury_peak(NULL, 3, &out), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_injury_peak(good, 0, &out), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_injury_peak(x, 3, &out), IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_injury_peak(good, 3, NULL), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_injury_hic(good, 3, 0.0, 0.036, &out, NULL, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_injury_hic(good, 3, -1e-4, 0.036, &out, NULL, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_injury_hic(good, 3, NAN, 0.036, &out, NULL, NULL), IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_injury_hic(good, 3, 1e-4, 0.0, &out, NULL, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_injury_hic(x, 3, 1e-4, 0.036, &out, NULL, NULL), IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_injury_a3ms(good, 3, 1e-4, -0.003, &out), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_injury_vc(good, NULL, 3, 1e-4, 0.0, 0.229, &out), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_injury_vc(good, NULL, 3, 1e-4, 1.3, NAN, &out), IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_injury_vc(good, x, 3, 1e-4, 1.3, 0.229, &out), IG_E_NONFINITE);
    IG_CHECK_EQ_DBL(out, -5.0); /* never written on error */
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_hic_half_sine);
    IG_RUN(test_hic_window_limit_constant_pulse);
    IG_RUN(test_hic_exact_against_brute_force);
    IG_RUN(test_hic_exact_on_pulse_shapes);
    IG_RUN(test_a3ms_constant_and_triangle);
    IG_RUN(test_a3ms_short_record_and_window_check);
    IG_RUN(test_vc_sine_deflection);
    IG_RUN(test_peaks);
    IG_RUN(test_error_paths);
    return ig_test_finish();
}

/* ig_rbd_worst_reflected_mass after its fixed 18 Newton steps: never lighter
 * than the exact worst-direction mass 1/lambda_min, and at most
 * (2/3)^18 = 6.8e-4 relative heavier for every spectrum (the bound proved
 * at NEWTON_STEPS in ig_rbd.c), shown where Newton converges slowest:
 * triple and double smallest eigenvalues, and over random spectra, in
 * double (plus its 1e-9 shrink); in float near a triple root the rounding
 * of the cubic's coefficients dominates (about eps_f^(1/3), heavier). The
 * matrices are R diag(l) R^T with known l (closed form, no eigen-solver). */
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static ig_rbd_state_d g_sd;
static ig_rbd_state_f g_sf;

/* A = R diag(l) R^T, R from a unit quaternion */
static void make_matrix(const double l[3], const double qn[4], double a6[6])
{
    double w = qn[0], x = qn[1], y = qn[2], z = qn[3];
    double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                   2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                   2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    double a[9];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            a[i * 3 + j] = r[i * 3 + 0] * l[0] * r[j * 3 + 0] + r[i * 3 + 1] * l[1] * r[j * 3 + 1] +
                           r[i * 3 + 2] * l[2] * r[j * 3 + 2];
        }
    }
    a6[0] = a[0];
    a6[1] = a[4];
    a6[2] = a[8];
    a6[3] = a[1];
    a6[4] = a[2];
    a6[5] = a[5];
}

static double g_worst_over_d;
static double g_worst_over_f;
static long g_cases;
static long g_capped_f;

static void check_spectrum(const double l[3], const double qn[4])
{
    double a6[6];
    make_matrix(l, qn, a6);
    memset(&g_sd, 0, sizeof g_sd);
    memset(&g_sf, 0, sizeof g_sf);
    g_sd.valid = true;
    g_sd.n_points = 1u;
    g_sf.valid = true;
    g_sf.n_points = 1u;
    for (int k = 0; k < 6; k++) {
        g_sd.lambda_inv[0][k] = a6[k];
        g_sf.lambda_inv[0][k] = (float)a6[k];
    }
    const double lmin = fmin(l[0], fmin(l[1], l[2]));
    const double exact = 1.0 / lmin;
    const double wd = ig_rbd_worst_reflected_mass_d(&g_sd, 0u);
    const double wf = (double)ig_rbd_worst_reflected_mass_f(&g_sf, 0u);
    /* never lighter (double: to rounding of building A, 1e-12) */
    IG_CHECK_GE(wd, exact * (1.0 - 1e-12));
    IG_CHECK_GE(wf, exact * (1.0 - 1e-12));
    /* at most (2/3)^18 heavier, plus the shrinks (double 1e-9; float the
     * float margins: 1e-3 relative, 1e-6 1/kg absolute, and float rounding
     * of A) */
    const double newton = pow(2.0 / 3.0, 18.0);
    IG_CHECK_LE(wd, exact / (1.0 - newton) * (1.0 + 2e-9));
    /* float: near coincident eigenvalues the rounding of the cubic's
     * coefficients (about eps_f^(1/3) = 4.9e-3 relative, more for a nearly
     * triple root) dominates the Newton bound; the verification keeps the
     * result on the heavy side (checked above), up to the cap. Reported. */
    if (!(wf < IG_RBD_MASS_CAP_KG)) {
        g_capped_f++;
    }
    g_worst_over_d = fmax(g_worst_over_d, wd / exact - 1.0);
    if (wf < IG_RBD_MASS_CAP_KG) {
        g_worst_over_f = fmax(g_worst_over_f, wf / exact - 1.0);
    }
    g_cases++;
}

static void test_slowest_spectra_and_random_ones(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 18u);
    for (int t = 0; t < 20000; t++) {
        double qn[4];
        double n = 0.0;
        for (int k = 0; k < 4; k++) {
            qn[k] = ig_test_rng_uniform(&rng, -1.0, 1.0);
            n += qn[k] * qn[k];
        }
        n = sqrt(n);
        for (int k = 0; k < 4; k++) {
            qn[k] /= n;
        }
        /* 1/kg: masses 0.5 .. 500 kg */
        const double base = exp(ig_test_rng_uniform(&rng, log(2e-3), log(2.0)));
        double l[3];
        switch (t % 4) {
        case 0: /* triple */
            l[0] = base;
            l[1] = base;
            l[2] = base;
            break;
        case 1: /* double smallest */
            l[0] = base;
            l[1] = base;
            l[2] = base * ig_test_rng_uniform(&rng, 1.0, 50.0);
            break;
        case 2: /* nearly triple */
            l[0] = base;
            l[1] = base * (1.0 + ig_test_rng_uniform(&rng, 0.0, 1e-3));
            l[2] = base * (1.0 + ig_test_rng_uniform(&rng, 0.0, 1e-2));
            break;
        default: /* anything */
            l[0] = base;
            l[1] = base * exp(ig_test_rng_uniform(&rng, 0.0, log(100.0)));
            l[2] = base * exp(ig_test_rng_uniform(&rng, 0.0, log(100.0)));
            break;
        }
        check_spectrum(l, qn);
        if (ig_test_case_failures() > 0) {
            printf("  failed at l = %.9g %.9g %.9g\n", l[0], l[1], l[2]);
            return;
        }
    }
    printf("  %ld spectra: worst mass heavier than exact by at most %.2e (double), %.2e (float, %ld capped); "
           "bound %.2e\n",
           g_cases, g_worst_over_d, g_worst_over_f, g_capped_f, pow(2.0 / 3.0, 18.0));
    /* the triple root really is the slow case the bound is about */
    IG_CHECK_GT(g_worst_over_d, 1e-4);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_slowest_spectra_and_random_ones);
    return ig_test_finish();
}

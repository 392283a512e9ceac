/* Injury criteria over sampled signals; contracts in ig_injury.h. */
#include "models/collision/ig_injury.h"

#include <math.h>
#include <stdlib.h>

static ig_status check_signal(const double *x, size_t n)
{
    if ((x == NULL) || (n == 0u)) {
        return IG_E_ARG;
    }
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            return IG_E_NONFINITE;
        }
    }
    return IG_OK;
}

static ig_status check_dt(double dt_s, double window_s)
{
    if (!isfinite(dt_s) || !isfinite(window_s)) {
        return IG_E_NONFINITE;
    }
    if ((dt_s <= 0.0) || (window_s <= 0.0)) {
        return IG_E_RANGE;
    }
    return IG_OK;
}

/* Which value of each sample a peak is taken over. */
typedef enum { PEAK_OF_VALUE, PEAK_OF_NEGATIVE, PEAK_OF_MAGNITUDE } peak_of;

/* The three peak functions differ only in the sample value they take and in
 * the start value (the largest sample itself, or 0 for the one-sided and
 * magnitude peaks, which are never negative). */
static ig_status peak_over(const double *x, size_t n, peak_of what, double *peak)
{
    ig_status st = check_signal(x, n);
    if (st != IG_OK) {
        return st;
    }
    if (peak == NULL) {
        return IG_E_ARG;
    }
    double m = (what == PEAK_OF_VALUE) ? x[0] : 0.0;
    for (size_t i = 0; i < n; i++) {
        double v = x[i];
        if (what == PEAK_OF_NEGATIVE) {
            v = -v;
        } else if (what == PEAK_OF_MAGNITUDE) {
            v = fabs(v);
        } else {
            /* the signed value itself */
        }
        m = fmax(m, v);
    }
    *peak = m;
    return IG_OK;
}

ig_status ig_injury_peak(const double *x, size_t n, double *peak)
{
    return peak_over(x, n, PEAK_OF_VALUE, peak);
}

ig_status ig_injury_peak_negative(const double *x, size_t n, double *peak)
{
    return peak_over(x, n, PEAK_OF_NEGATIVE, peak);
}

ig_status ig_injury_peak_abs(const double *x, size_t n, double *peak)
{
    return peak_over(x, n, PEAK_OF_MAGNITUDE, peak);
}

/* prefix[i] = integral of |a| from sample 0 to sample i (trapezoid). */
static double *prefix_integral(const double *a, size_t n, double dt)
{
    double *s = malloc(n * sizeof *s);
    if (s == NULL) {
        return NULL;
    }
    s[0] = 0.0;
    for (size_t i = 1; i < n; i++) {
        s[i] = s[i - 1] + 0.5 * dt * (fabs(a[i - 1]) + fabs(a[i]));
    }
    return s;
}

ig_status ig_injury_hic(const double *a_g, size_t n, double dt_s, double window_s, double *hic, size_t *i1,
                        size_t *i2)
{
    ig_status st = check_signal(a_g, n);
    if (st == IG_OK) {
        st = check_dt(dt_s, window_s);
    }
    if (st != IG_OK) {
        return st;
    }
    if (hic == NULL) {
        return IG_E_ARG;
    }
    /* Longest window in samples; the 1e-9 keeps 36 ms / 0.1 ms = 360 exact. */
    size_t w = (size_t)floor(window_s / dt_s * (1.0 + 1e-9));
    if (w < 1u) {
        return IG_E_RANGE;
    }
    double *s = prefix_integral(a_g, n, dt_s);
    if (s == NULL) {
        return IG_E_IO;
    }
    /* HIC = I^2.5 / T^1.5 is maximised where I^5 / T^3 is: no pow/sqrt in
     * the double loop. inv_t3[k] = 1 / (k dt)^3. */
    double *inv_t3 = malloc((w + 1u) * sizeof *inv_t3);
    if (inv_t3 == NULL) {
        free(s);
        return IG_E_IO;
    }
    for (size_t k = 1; k <= w; k++) {
        double t = (double)k * dt_s;
        inv_t3[k] = 1.0 / (t * t * t);
    }
    /* Exact pruning: on the row of windows starting at sample i, with
     * T = (j - i) dt <= w dt, integral I <= I_w (the integral over the
     * longest window: |a| >= 0) and mean I / T <= amax (the largest |a| in
     * [i, i + w]), I^5 / T^3 = (I / T)^3 I^2 <= amax^3 I_w^2. A row whose
     * bound cannot beat the best so far is skipped; that changes nothing in
     * the result. The row with the largest bound is searched first, so the
     * best is good early. amax per row comes from a sliding-window maximum
     * (monotone deque, O(n)). */
    size_t *dq = malloc(n * sizeof *dq);
    double *bound = malloc(n * sizeof *bound);
    if ((dq == NULL) || (bound == NULL)) {
        free(dq);
        free(bound);
        free(inv_t3);
        free(s);
        return IG_E_IO;
    }
    size_t i_first = 0;
    {
        size_t head = 0;
        size_t tail = 0;
        size_t next = 0; /* next sample to push */
        for (size_t i = 0; i < n; i++) {
            size_t last = ((n - 1u - i) < w) ? (n - 1u) : (i + w);
            while (next <= last) {
                while ((tail > head) && (fabs(a_g[dq[tail - 1u]]) <= fabs(a_g[next]))) {
                    tail--;
                }
                dq[tail++] = next;
                next++;
            }
            while (dq[head] < i) {
                head++;
            }
            double am = fabs(a_g[dq[head]]);
            double iw = s[last] - s[i];
            /* (1 + 1e-12): no rounding can make a window beat its row's bound) */
            bound[i] = am * am * am * iw * iw * (1.0 + 1e-12);
            if (bound[i] > bound[i_first]) {
                i_first = i;
            }
        }
    }
    double best = 0.0;
    size_t b1 = 0;
    size_t b2 = 0;
    for (size_t k = 0; k <= n; k++) {
        /* k = 0: the most promising row; then every row in order (the first
         * one again is harmless: it cannot beat itself) */
        size_t i = (k == 0u) ? i_first : (k - 1u);
        if (((i + 1u) >= n) || (bound[i] <= best)) {
            continue;
        }
        size_t jmax = ((n - 1u - i) < w) ? (n - 1u) : (i + w);
        double si = s[i];
        for (size_t j = i + 1u; j <= jmax; j++) {
            double integral = s[j] - si;
            double i2v = integral * integral;
            double v = i2v * i2v * integral * inv_t3[j - i];
            if (v > best) {
                best = v;
                b1 = i;
                b2 = j;
            }
        }
    }
    free(dq);
    free(bound);
    free(inv_t3);
    free(s);
    *hic = sqrt(best);
    if (i1 != NULL) {
        *i1 = b1;
    }
    if (i2 != NULL) {
        *i2 = b2;
    }
    return IG_OK;
}

ig_status ig_injury_a3ms(const double *a_g, size_t n, double dt_s, double window_s, double *a3ms)
{
    ig_status st = check_signal(a_g, n);
    if (st == IG_OK) {
        st = check_dt(dt_s, window_s);
    }
    if (st != IG_OK) {
        return st;
    }
    if (a3ms == NULL) {
        return IG_E_ARG;
    }
    double kf = window_s / dt_s;
    size_t k = (size_t)llround(kf);
    if ((k < 1u) || (fabs((double)k * dt_s - window_s) > 1e-6 * window_s)) {
        return IG_E_RANGE;
    }
    double *s = prefix_integral(a_g, n, dt_s);
    if (s == NULL) {
        return IG_E_IO;
    }
    double best;
    if (n <= k) {
        best = s[n - 1u] / window_s; /* zero padding beyond the record */
    } else {
        best = 0.0;
        for (size_t i = 0; (i + k) < n; i++) {
            best = fmax(best, (s[i + k] - s[i]) / window_s);
        }
    }
    free(s);
    *a3ms = best;
    return IG_OK;
}

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x < y) ? 1 : ((x > y) ? -1 : 0);
}

ig_status ig_injury_a3ms_cumulative(const double *a_g, size_t n, double dt_s, double window_s, double *a_clip)
{
    ig_status st = check_signal(a_g, n);
    if (st == IG_OK) {
        st = check_dt(dt_s, window_s);
    }
    if (st != IG_OK) {
        return st;
    }
    if (a_clip == NULL) {
        return IG_E_ARG;
    }
    /* Each sample stands for dt of time: the level exceeded for window_s in
     * total is the k-th largest |a| with k = ceil(window/dt). */
    size_t k = (size_t)ceil(window_s / dt_s * (1.0 - 1e-9));
    if (k > n) {
        *a_clip = 0.0;
        return IG_OK;
    }
    double *v = malloc(n * sizeof *v);
    if (v == NULL) {
        return IG_E_IO;
    }
    for (size_t i = 0; i < n; i++) {
        v[i] = fabs(a_g[i]);
    }
    qsort(v, n, sizeof *v, cmp_desc);
    *a_clip = v[k - 1u];
    free(v);
    return IG_OK;
}

ig_status ig_injury_vc(const double *defl_m, const double *rate_m_s, size_t n, double dt_s, double c_c,
                       double l_c_m, double *vc_m_s)
{
    ig_status st = check_signal(defl_m, n);
    if ((st == IG_OK) && (rate_m_s != NULL)) {
        st = check_signal(rate_m_s, n);
    }
    if (st == IG_OK) {
        st = check_dt(dt_s, 1.0);
    }
    if (st != IG_OK) {
        return st;
    }
    if (vc_m_s == NULL) {
        return IG_E_ARG;
    }
    if (!isfinite(c_c) || !isfinite(l_c_m)) {
        return IG_E_NONFINITE;
    }
    if ((c_c <= 0.0) || (l_c_m <= 0.0)) {
        return IG_E_RANGE;
    }
    double best = 0.0;
    for (size_t i = 0; i < n; i++) {
        double rate;
        if (rate_m_s != NULL) {
            rate = rate_m_s[i];
        } else if (n == 1u) {
            rate = 0.0;
        } else if (i == 0u) {
            rate = (defl_m[1] - defl_m[0]) / dt_s;
        } else if (i == (n - 1u)) {
            rate = (defl_m[n - 1u] - defl_m[n - 2u]) / dt_s;
        } else {
            rate = (defl_m[i + 1u] - defl_m[i - 1u]) / (2.0 * dt_s);
        }
        if ((defl_m[i] > 0.0) && (rate > 0.0)) {
            best = fmax(best, c_c * rate * defl_m[i] / l_c_m);
        }
    }
    *vc_m_s = best;
    return IG_OK;
}

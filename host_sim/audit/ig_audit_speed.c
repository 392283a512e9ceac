/* ig_audit_speed: independent allowed-speed computation (see the header). */
#include "host_sim/audit/ig_audit_speed.h"

#include <math.h>
#include <pthread.h>
#include <string.h>

#include "models/core/ig_model_uncertainty.h"
#include "models/iso15066/ig_iso15066.h"

void ig_audit_limits_default(ig_audit_limits *L)
{
    memset(L, 0, sizeof *L);
    ig_collision_params_default(&L->params);
    L->region_guarded[IG_REGION_NASAL] = true;
    L->region_guarded[IG_REGION_LARYNX] = true;
    L->region_guarded[IG_REGION_CHEST] = true;
    L->contact_guarded[IG_CONTACT_FREE] = true;
    L->contact_guarded[IG_CONTACT_CLAMPED] = true;
    /* models/core/ig_body.h: the paper's tolerances (Tables I, II, Sec. 2) */
    L->force_limit_N[IG_REGION_FRONTAL] = IG_TOL_FRONTAL_FORCE_N;
    L->force_limit_N[IG_REGION_NASAL] = IG_TOL_NASAL_FORCE_N;
    L->force_limit_N[IG_REGION_LARYNX] = IG_TOL_LARYNX_FORCE_N;
    L->force_limit_N[IG_REGION_CHEST] = IG_TOL_CHEST_FORCE_N;
    L->deflection_limit_mm = IG_TOL_CHEST_DEFLECTION_MM;
    L->uncertainty_factor = IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
}

const char *ig_audit_model_name(ig_audit_model m)
{
    return (m == IG_AUDIT_MODEL_ISO) ? "iso" : "paper";
}

/* g(v) = worst ratio of index to limit, minus 1: <= 0 is safe */
static ig_status margin_at(const ig_audit_limits *L, ig_region r, ig_contact_case c, double m, double v, double *g)
{
    ig_injury_indices ix;
    ig_status st = ig_collision_simulate(&L->params, r, m, v, c, &ix, NULL);
    if (st != IG_OK) {
        return st;
    }
    const double u = L->uncertainty_factor;
    double worst = (ix.peak_force_N * u) / L->force_limit_N[r];
    if ((r == IG_REGION_CHEST) && (L->deflection_limit_mm > 0.0)) {
        double d = (ix.chest_deflection_mm * u) / L->deflection_limit_mm;
        worst = (d > worst) ? d : worst;
    }
    *g = worst - 1.0;
    return IG_OK;
}

ig_status ig_audit_paper_speed(const ig_audit_limits *L, ig_region r, ig_contact_case c, double mass_kg,
                               double hint_hi_m_s, double *v_m_s, unsigned *n_sims)
{
    if ((L == NULL) || (v_m_s == NULL) || ((unsigned)r >= (unsigned)IG_REGION_COUNT) ||
        ((unsigned)c >= (unsigned)IG_CONTACT_COUNT) || !(L->force_limit_N[r] > 0.0) || !(L->uncertainty_factor >= 1.0)) {
        return IG_E_ARG;
    }
    unsigned sims = 0u;
    double lo = 0.0;
    double g_lo = -1.0; /* speed 0: no contact force */
    double hi = IG_COLLISION_SPEED_MAX_M_S;
    double g_hi = 0.0;
    ig_status st;
    bool have_hi = false;
    if ((hint_hi_m_s > 0.0) && (hint_hi_m_s < IG_COLLISION_SPEED_MAX_M_S)) {
        double g = 0.0;
        st = margin_at(L, r, c, mass_kg, hint_hi_m_s, &g);
        sims++;
        if (st != IG_OK) {
            return st;
        }
        if (g > 0.0) {
            hi = hint_hi_m_s;
            g_hi = g;
            have_hi = true;
        } else {
            lo = hint_hi_m_s; /* the hint was safe after all: a tighter lower end */
            g_lo = g;
        }
    }
    if (!have_hi) {
        st = margin_at(L, r, c, mass_kg, IG_COLLISION_SPEED_MAX_M_S, &g_hi);
        sims++;
        if (st != IG_OK) {
            return st;
        }
        if (g_hi <= 0.0) {
            *v_m_s = IG_COLLISION_SPEED_MAX_M_S;
            if (n_sims != NULL) {
                *n_sims = sims;
            }
            return IG_OK;
        }
    }
    /* Illinois: secant on the bracket, halving the weight of an end that
     * stays; a plain bisection whenever the bracket did not halve */
    int side = 0;
    double fl = g_lo;
    double fh = g_hi;
    for (int it = 0; (it < 80) && ((hi - lo) > IG_AUDIT_SPEED_TOL_M_S); it++) {
        double width = hi - lo;
        double x = hi - (fh * (hi - lo) / (fh - fl));
        if ((it % 4) == 3) {
            x = 0.5 * (lo + hi);
        }
        /* keep the probe inside, at least a quarter tolerance from the ends,
         * so the bracket can close on either side */
        double e = 0.25 * IG_AUDIT_SPEED_TOL_M_S;
        if (!(x > lo + e)) {
            x = lo + e;
        }
        if (!(x < hi - e)) {
            x = hi - e;
        }
        double g = 0.0;
        st = margin_at(L, r, c, mass_kg, x, &g);
        sims++;
        if (st != IG_OK) {
            return st;
        }
        if (g > 0.0) {
            hi = x;
            fh = g;
            if (side == 1) {
                fl *= 0.5;
            }
            side = 1;
        } else {
            lo = x;
            fl = g;
            if (side == -1) {
                fh *= 0.5;
            }
            side = -1;
        }
        (void)width;
    }
    *v_m_s = lo;
    if (n_sims != NULL) {
        *n_sims = sims;
    }
    return IG_OK;
}

ig_status ig_audit_iso_speed(ig_region r, ig_contact_case c, double mass_kg, double *v_m_s)
{
    return ig_iso15066_max_safe_speed_d(r, c, mass_kg, v_m_s);
}

ig_status ig_audit_region_speed_exact(const ig_audit_limits *L, ig_audit_model model, ig_region r, double mass_kg,
                                      double *v_m_s)
{
    if ((L == NULL) || (v_m_s == NULL) || ((unsigned)r >= (unsigned)IG_REGION_COUNT)) {
        return IG_E_ARG;
    }
    if (!(mass_kg > 0.0) || !isfinite(mass_kg)) {
        *v_m_s = 0.0;
        return IG_OK;
    }
    double best = IG_AUDIT_INF;
    for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
        if (!L->contact_guarded[c]) {
            continue;
        }
        double v = 0.0;
        ig_status st = IG_OK;
        if (model == IG_AUDIT_MODEL_ISO) {
            st = (mass_kg > 1.0e4) ? IG_OK : ig_audit_iso_speed(r, (ig_contact_case)c, mass_kg, &v);
        } else if (mass_kg > IG_COLLISION_MASS_MAX_KG) {
            v = 0.0; /* beyond the model's range: not assessable */
        } else {
            const double m = (mass_kg < IG_COLLISION_MASS_MIN_KG) ? IG_COLLISION_MASS_MIN_KG : mass_kg;
            const double u = L->uncertainty_factor;
            const double defl = (r == IG_REGION_CHEST) ? (L->deflection_limit_mm / u) : 0.0;
            st = ig_collision_max_safe_speed(&L->params, r, (ig_contact_case)c, m, L->force_limit_N[r] / u, defl, &v);
        }
        if (st != IG_OK) {
            return st;
        }
        best = (v < best) ? v : best;
    }
    *v_m_s = isfinite(best) ? best : 0.0;
    return IG_OK;
}

/* ---- the curve ------------------------------------------------------------ */

#define CHUNK 12

typedef struct {
    ig_audit_curve *c;
    const ig_audit_limits *L;
    int tasks[IG_REGION_COUNT * IG_CONTACT_COUNT * ((IG_AUDIT_CURVE_MAX_POINTS / CHUNK) + 1)][3];
    int n_tasks;
    int next;
    size_t done_masses;
    size_t total_masses;
    ig_status status;
    unsigned long sims;
    pthread_mutex_t mu;
    ig_audit_progress_fn progress;
    void *progress_ctx;
} curve_job;

static void *curve_worker(void *arg)
{
    curve_job *job = arg;
    for (;;) {
        pthread_mutex_lock(&job->mu);
        int t = job->next;
        if ((t >= job->n_tasks) || (job->status != IG_OK)) {
            pthread_mutex_unlock(&job->mu);
            break;
        }
        job->next++;
        pthread_mutex_unlock(&job->mu);
        const int r = job->tasks[t][0];
        const int ci = job->tasks[t][1];
        const int i0 = job->tasks[t][2];
        double prev = -1.0;
        unsigned long sims = 0u;
        ig_status st = IG_OK;
        int i;
        for (i = i0; (i < i0 + CHUNK) && (i < (int)job->c->n); i++) {
            double v = 0.0;
            unsigned ns = 0u;
            /* a lighter mass's answer plus 1 % is a likely unsafe speed here */
            double hint = (prev > 0.0) ? ((prev * 1.01) + (2.0 * IG_AUDIT_SPEED_TOL_M_S)) : -1.0;
            st = ig_audit_paper_speed(job->L, (ig_region)r, (ig_contact_case)ci, job->c->mass_kg[i], hint, &v, &ns);
            sims += ns;
            if (st != IG_OK) {
                break;
            }
            job->c->v_raw[r][ci][i] = v;
            prev = v;
        }
        pthread_mutex_lock(&job->mu);
        job->sims += sims;
        job->done_masses += (size_t)(i - i0);
        if (st != IG_OK) {
            job->status = st;
        }
        size_t done = job->done_masses;
        if (job->progress != NULL) {
            job->progress(job->progress_ctx, done, job->total_masses);
        }
        pthread_mutex_unlock(&job->mu);
    }
    return NULL;
}

ig_status ig_audit_curve_build(ig_audit_curve *c, const ig_audit_limits *L, double m_lo, double m_hi, double ratio,
                               int threads, ig_audit_progress_fn progress, void *progress_ctx)
{
    if ((c == NULL) || (L == NULL) || !(ratio > 1.0) || !(ratio <= 2.0) || !(m_lo > 0.0) || !(m_hi >= m_lo) ||
        !isfinite(m_hi) || (threads < 1) || (threads > 8)) {
        return IG_E_RANGE;
    }
    memset(c, 0, sizeof *c);
    c->ratio = ratio;
    const double lr = log(ratio);
    const double lo = (m_lo < IG_COLLISION_MASS_MIN_KG) ? IG_COLLISION_MASS_MIN_KG : m_lo;
    const double hi = (m_hi > IG_COLLISION_MASS_MAX_KG) ? IG_COLLISION_MASS_MAX_KG : m_hi;
    /* anchored grid: mass_k = anchor * ratio^k */
    long k0 = (long)floor((log(lo / IG_AUDIT_CURVE_ANCHOR_KG) / lr) + 1e-9);
    long k1 = (long)ceil((log(hi / IG_AUDIT_CURVE_ANCHOR_KG) / lr) - 1e-9);
    if ((k1 - k0 + 1) > (long)IG_AUDIT_CURVE_MAX_POINTS) {
        return IG_E_RANGE;
    }
    size_t n = 0u;
    for (long k = k0; k <= k1; k++) {
        double m = IG_AUDIT_CURVE_ANCHOR_KG * exp((double)k * lr);
        if (m < IG_COLLISION_MASS_MIN_KG) {
            m = IG_COLLISION_MASS_MIN_KG;
        }
        if (m > IG_COLLISION_MASS_MAX_KG) {
            m = IG_COLLISION_MASS_MAX_KG;
        }
        if ((n > 0u) && (m <= c->mass_kg[n - 1u])) {
            continue;
        }
        c->mass_kg[n++] = m;
    }
    c->n = n;
    static curve_job job; /* large task table: not on the stack */
    pthread_mutex_t mu = PTHREAD_MUTEX_INITIALIZER;
    memset(&job, 0, sizeof job);
    job.c = c;
    job.L = L;
    job.mu = mu;
    job.status = IG_OK;
    job.progress = progress;
    job.progress_ctx = progress_ctx;
    /* the slow cases first (free human: long simulations), so two workers
     * finish together */
    const int order[IG_CONTACT_COUNT] = {IG_CONTACT_FREE, IG_CONTACT_CLAMPED};
    for (int oi = 0; oi < (int)IG_CONTACT_COUNT; oi++) {
        const int ci = order[oi];
        for (int r = (int)IG_REGION_COUNT - 1; r >= 0; r--) {
            if (!L->region_guarded[r] || !L->contact_guarded[ci]) {
                continue;
            }
            for (int i = 0; i < (int)n; i += CHUNK) {
                job.tasks[job.n_tasks][0] = r;
                job.tasks[job.n_tasks][1] = ci;
                job.tasks[job.n_tasks][2] = i;
                job.n_tasks++;
                job.total_masses += (size_t)(((i + CHUNK) <= (int)n) ? CHUNK : ((int)n - i));
            }
        }
    }
    pthread_t tid[8];
    int started = 0;
    for (int t = 1; t < threads; t++) {
        if (pthread_create(&tid[started], NULL, curve_worker, &job) == 0) {
            started++;
        }
    }
    (void)curve_worker(&job);
    for (int t = 0; t < started; t++) {
        (void)pthread_join(tid[t], NULL);
    }
    c->n_sims = job.sims;
    if (job.status != IG_OK) {
        return job.status;
    }
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        c->built[r] = L->region_guarded[r];
        for (int ci = 0; ci < (int)IG_CONTACT_COUNT; ci++) {
            double run = IG_AUDIT_INF;
            for (size_t i = 0u; i < n; i++) {
                double v = c->v_raw[r][ci][i];
                run = (v < run) ? v : run;
                c->v_mono[r][ci][i] = run;
            }
        }
    }
    return IG_OK;
}

/* index of the first grid mass >= m; n if none */
static size_t upper_index(const ig_audit_curve *c, double m)
{
    size_t lo = 0u;
    size_t hi = c->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2u;
        if (c->mass_kg[mid] < m) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return lo;
}

double ig_audit_curve_speed(const ig_audit_curve *c, const ig_audit_limits *L, ig_region r, double mass_kg,
                            double *grid_mass_kg)
{
    if (grid_mass_kg != NULL) {
        *grid_mass_kg = 0.0;
    }
    if ((c == NULL) || (L == NULL) || ((unsigned)r >= (unsigned)IG_REGION_COUNT) || !c->built[r] ||
        !(mass_kg > 0.0) || !isfinite(mass_kg)) {
        return 0.0;
    }
    size_t i = upper_index(c, mass_kg);
    if (i >= c->n) {
        return 0.0;
    }
    double v = IG_AUDIT_INF;
    for (int ci = 0; ci < (int)IG_CONTACT_COUNT; ci++) {
        if (L->contact_guarded[ci]) {
            double x = c->v_mono[r][ci][i];
            v = (x < v) ? x : v;
        }
    }
    if (grid_mass_kg != NULL) {
        *grid_mass_kg = c->mass_kg[i];
    }
    return isfinite(v) ? v : 0.0;
}

double ig_audit_curve_speed_upper_bound(const ig_audit_curve *c, const ig_audit_limits *L, ig_region r,
                                        double mass_kg)
{
    if ((c == NULL) || (L == NULL) || ((unsigned)r >= (unsigned)IG_REGION_COUNT) || !c->built[r] ||
        !(mass_kg > 0.0) || !isfinite(mass_kg)) {
        return 0.0;
    }
    if (mass_kg > IG_COLLISION_MASS_MAX_KG) {
        return 0.0;
    }
    size_t i = upper_index(c, mass_kg);
    if ((i < c->n) && (c->mass_kg[i] == mass_kg)) {
        /* exactly on a grid mass: its own value */
    } else if (i == 0u) {
        return IG_AUDIT_INF;
    } else {
        i--;
    }
    if (i >= c->n) {
        i = c->n - 1u;
    }
    double v = IG_AUDIT_INF;
    for (int ci = 0; ci < (int)IG_CONTACT_COUNT; ci++) {
        if (L->contact_guarded[ci]) {
            double x = c->v_raw[r][ci][i];
            v = (x < v) ? x : v;
        }
    }
    return v;
}

/* ig_safety_map_gen: generation of the safety map from a model (host).
 * The steps and their guarantees are described in ig_safety_map_gen.h. */
#include "models/safety_map/ig_safety_map_gen.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define NM IG_SAFETY_MAP_N_MASS
#define NS IG_SAFETY_MAP_N_SPEED
#define NR IG_REGION_COUNT
#define NC IG_CONTACT_COUNT
#define MAX_THREADS 16u
/* relative slack added to every raise, so a raised interpolant is strictly
 * above the sample it was raised for despite the double rounding */
#define RAISE_SLACK 1.0e-6
#define MAX_PASSES 64
/* The heavy factor is fitted at a few masses; between them the model's
 * growth with mass may differ slightly from sqrt(m) (a random check at
 * 20,000 points found one point 0.16 % under the fitted factor), so the
 * fitted factor is raised by this margin. */
#define HEAVY_MARGIN 1.02
/* A cell's shortfall is measured at its mid speed, where a quadratic
 * deviation from the chord peaks; the raise is this many times the
 * shortfall, so smooth deviations whose peak sits off the middle (a cubic
 * term) are covered too. */
#define INFLATE_FACTOR 2.0
/* masses (as multiples of the grid top) where the heavy extrapolation is
 * checked; the last is heavy_mass_max_kg */
static const double k_heavy_fractions[] = {0.08, 0.12, 0.18, 0.27, 0.4, 0.6, 0.8, 1.0};
#define N_HEAVY (sizeof k_heavy_fractions / sizeof k_heavy_fractions[0])
/* Extra samples in the first speed cell (fractions of its width, a factor
 * 2 apart): a model whose force does not start from zero at contact (the
 * clamped case: the robot's drive pushes until the contact is detected, so
 * the force climbs steeply to the detection threshold at the slightest
 * speed, then grows with the speed) is far from linear there, and the
 * mid-cell sample alone would miss it. (With samples a factor 4 apart a
 * 20,000-point random check found a point 5 % under the model at 13 mm/s.) */
static const double k_first_cell_fractions[] = {1.0 / 512.0, 1.0 / 256.0, 1.0 / 128.0, 1.0 / 64.0,
                                                1.0 / 32.0,  1.0 / 16.0,  1.0 / 8.0,   1.0 / 4.0};
#define N_FIRST (sizeof k_first_cell_fractions / sizeof k_first_cell_fractions[0])

void ig_map_gen_options_default(ig_map_gen_options *o)
{
    o->threads = 2u;
    o->heavy_mass_max_kg = 2000.0;
    o->verbose = false;
}

/* ---- job pool ------------------------------------------------------------ */

typedef struct {
    ig_region r;
    ig_contact_case c;
    double mass_kg;
    double speed_m_s;
    double force_N; /* results */
    double deflection_mm;
    ig_status status;
} job;

typedef struct {
    const ig_map_model *model;
    job *jobs;
    size_t n_jobs;
    unsigned stride;
    unsigned first;
} worker_arg;

static void run_job(const ig_map_model *model, job *j)
{
    j->status = model->simulate(model->ctx, j->r, j->c, j->mass_kg, j->speed_m_s, &j->force_N, &j->deflection_mm);
    if ((j->status == IG_OK) && !(isfinite(j->force_N) && isfinite(j->deflection_mm) && (j->force_N >= 0.0) &&
                                  (j->deflection_mm >= 0.0))) {
        j->status = IG_E_NONFINITE;
    }
}

static void *worker(void *p)
{
    worker_arg *a = p;
    for (size_t k = a->first; k < a->n_jobs; k += a->stride) {
        run_job(a->model, &a->jobs[k]);
    }
    return NULL;
}

/* Runs every job; interleaved static partition (job k on thread k % T), so
 * each result lands in its own slot whatever the scheduling. */
static ig_status run_jobs(const ig_map_model *model, job *jobs, size_t n, unsigned threads)
{
    unsigned t = (threads < 1u) ? 1u : ((threads > MAX_THREADS) ? MAX_THREADS : threads);
    pthread_t tid[MAX_THREADS];
    worker_arg args[MAX_THREADS];
    unsigned started = 0u;
    for (unsigned k = 0u; k < t; k++) {
        args[k] = (worker_arg){model, jobs, n, t, k};
    }
    for (unsigned k = 1u; k < t; k++) {
        if (pthread_create(&tid[k], NULL, worker, &args[k]) != 0) {
            break;
        }
        started = k;
    }
    /* Threads that could not start: their share runs here. */
    for (unsigned k = started + 1u; k < t; k++) {
        worker(&args[k]);
    }
    worker(&args[0]);
    for (unsigned k = 1u; k <= started; k++) {
        pthread_join(tid[k], NULL);
    }
    for (size_t k = 0u; k < n; k++) {
        if (jobs[k].status != IG_OK) {
            return jobs[k].status;
        }
    }
    return IG_OK;
}

/* ---- float rounding toward the safe side --------------------------------- */

static float round_up_f(double x)
{
    float f = (float)x;
    if ((double)f < x) {
        f = nextafterf(f, INFINITY);
    }
    return f;
}

static float round_down_f(double x)
{
    float f = (float)x;
    if ((double)f > x) {
        f = nextafterf(f, -INFINITY);
    }
    return f;
}

/* ---- surfaces in double --------------------------------------------------- */

static const char *k_region_names[NR] = {"frontal", "nasal", "larynx", "chest"};
static const char *k_case_names[NC] = {"free", "clamped"};

typedef double surface[NM][NS];

/* running maximum along speed, then along mass; counts raised values and
 * remembers the largest raise (relative to the value raised from) */
typedef struct {
    unsigned long count;
    double max_rel;
    unsigned i;
    unsigned j;
} raise_stats;

static void note_raise(raise_stats *st, double from, double to, unsigned i, unsigned j)
{
    if (st != NULL) {
        double rel = (to - from) / fmax(fabs(to), 1e-300);
        st->count++;
        if (rel > st->max_rel) {
            st->max_rel = rel;
            st->i = i;
            st->j = j;
        }
    }
}

static void envelope(surface s, raise_stats *st)
{
    for (unsigned i = 0u; i < NM; i++) {
        for (unsigned j = 1u; j < NS; j++) {
            if (s[i][j] < s[i][j - 1u]) {
                note_raise(st, s[i][j], s[i][j - 1u], i, j);
                s[i][j] = s[i][j - 1u];
            }
        }
    }
    for (unsigned i = 1u; i < NM; i++) {
        for (unsigned j = 0u; j < NS; j++) {
            if (s[i][j] < s[i - 1u][j]) {
                note_raise(st, s[i][j], s[i - 1u][j], i, j);
                s[i][j] = s[i - 1u][j];
            }
        }
    }
}

/* the lookup's cell for (m, v): upper mass row, speed segment, fraction */
static void cell_of(const float *mass, const float *speed, double m, double v, unsigned *row, unsigned *seg,
                    double *t)
{
    unsigned i = 0u;
    while ((i < (NM - 1u)) && ((double)mass[i] < m)) {
        i++;
    }
    unsigned u = 0u;
    while ((u < (NS - 1u)) && ((double)speed[u] < v)) {
        u++;
    }
    unsigned j = (u == 0u) ? 0u : (u - 1u);
    *row = i;
    *seg = j;
    *t = (v - (double)speed[j]) / ((double)speed[j + 1u] - (double)speed[j]);
    *t = fmin(fmax(*t, 0.0), 1.0);
}

static double interp(surface s, unsigned i, unsigned j, double t)
{
    return s[i][j] + (t * (s[i][j + 1u] - s[i][j]));
}

typedef struct {
    double mass_kg;
    double speed_m_s;
    const job *result;
} sample_ref;

/* step 4: raise segments until no sample is above the interpolant */
static void inflate(surface s, const float *mass, const float *speed, const sample_ref *samples, size_t n,
                    bool deflection, ig_map_gen_report *rep, bool verbose)
{
    double worst = 0.0;
    size_t worst_k = 0u;
    for (int pass = 0; pass < MAX_PASSES; pass++) {
        bool any = false;
        for (size_t k = 0u; k < n; k++) {
            unsigned i;
            unsigned j;
            double t;
            cell_of(mass, speed, samples[k].mass_kg, samples[k].speed_m_s, &i, &j, &t);
            double target = deflection ? samples[k].result->deflection_mm : samples[k].result->force_N;
            double have = interp(s, i, j, t);
            if (target > have) {
                double delta = (INFLATE_FACTOR * (target - have)) + (RAISE_SLACK * target);
                s[i][j] += delta;
                s[i][j + 1u] += delta;
                any = true;
                if (pass == 0) {
                    rep->interior_raised++;
                }
                double rel = delta / fmax(target, 1e-300);
                if (rel > worst) {
                    worst = rel;
                    worst_k = k;
                }
                rep->interior_max_raise_rel = fmax(rep->interior_max_raise_rel, rel);
            }
        }
        envelope(s, NULL);
        if (!any) {
            break;
        }
    }
    if (verbose && (worst > 0.0)) {
        const job *j = samples[worst_k].result;
        fprintf(stderr, "  interior %s/%s %s: largest raise %.3g %% of the model's value, at %.4g kg, %.4g m/s\n",
                k_region_names[j->r], k_case_names[j->c], deflection ? "deflection" : "force", 100.0 * worst,
                samples[worst_k].mass_kg, samples[worst_k].speed_m_s);
    }
}

/* step 5: heavy extrapolation factor for one surface */
static ig_status heavy_factor(surface s, const float *mass, const float *speed, const job *heavy, size_t n,
                              bool deflection, float *factor)
{
    double top = (double)mass[NM - 1u];
    double need = 1.0;
    for (size_t k = 0u; k < n; k++) {
        unsigned i;
        unsigned j;
        double t;
        cell_of(mass, speed, top, heavy[k].speed_m_s, &i, &j, &t);
        double base = interp(s, NM - 1u, j, t) * sqrt(heavy[k].mass_kg / top);
        double target = deflection ? heavy[k].deflection_mm : heavy[k].force_N;
        if (target > 0.0) {
            if (!(base > 0.0)) {
                return IG_E_CONFIG;
            }
            need = fmax(need, (target / base) * (1.0 + RAISE_SLACK));
        }
    }
    *factor = round_up_f(need * HEAVY_MARGIN);
    return IG_OK;
}

/* ---- generation ------------------------------------------------------------ */

static void make_grids(float *mass, float *speed)
{
    double lo = (double)IG_SAFETY_MAP_MASS_MIN_KG;
    double hi = (double)IG_SAFETY_MAP_MASS_MAX_KG;
    for (unsigned i = 0u; i < NM; i++) {
        mass[i] = (float)(lo * pow(hi / lo, (double)i / (double)(NM - 1u)));
    }
    mass[0] = IG_SAFETY_MAP_MASS_MIN_KG;
    mass[NM - 1u] = IG_SAFETY_MAP_MASS_MAX_KG;
    for (unsigned j = 0u; j < NS; j++) {
        speed[j] = (float)((double)IG_SAFETY_MAP_SPEED_MAX_M_S * (double)j / (double)(NS - 1u));
    }
    speed[NS - 1u] = IG_SAFETY_MAP_SPEED_MAX_M_S;
}

static double default_force_limit(ig_region r)
{
    static const double k_limits[NR] = {IG_TOL_FRONTAL_FORCE_N, IG_TOL_NASAL_FORCE_N, IG_TOL_LARYNX_FORCE_N,
                                        IG_TOL_CHEST_FORCE_N};
    return k_limits[r];
}

typedef struct {
    surface force[NR][NC];
    surface defl[NC];
    job *jobs;
    size_t n_jobs;
    size_t cap;
} gen_work;

static void add_job(gen_work *w, ig_region r, ig_contact_case c, double m, double v)
{
    if (w->n_jobs < w->cap) {
        w->jobs[w->n_jobs++] = (job){r, c, m, v, 0.0, 0.0, IG_E_ARG};
    }
}

ig_status ig_safety_map_generate(const ig_map_model *model, const ig_map_gen_options *opt, ig_safety_map *out,
                                 ig_map_gen_report *report)
{
    if ((model == NULL) || (model->simulate == NULL) || (out == NULL)) {
        return IG_E_ARG;
    }
    ig_map_gen_options defaults;
    ig_map_gen_options_default(&defaults);
    if (opt == NULL) {
        opt = &defaults;
    }
    if (!(opt->heavy_mass_max_kg > (double)IG_SAFETY_MAP_MASS_MAX_KG)) {
        return IG_E_ARG;
    }
    ig_map_gen_report rep;
    memset(&rep, 0, sizeof rep);
    float mass[NM];
    float speed[NS];
    make_grids(mass, speed);
    float heavy_max = round_down_f(opt->heavy_mass_max_kg);

    gen_work *w = calloc(1u, sizeof *w);
    if (w == NULL) {
        return IG_E_IO;
    }
    /* job layout, per (r, c): nodes NM*NS; interior samples: mid speed at
     * grid mass NM*(NS-1), first-cell speeds at grid mass NM*N_FIRST, mid
     * mass at mid speed (NM-1)*(NS-1); heavy N_HEAVY*(2NS-1) */
    size_t per_rc = (size_t)NM * NS + (size_t)NM * (NS - 1u) + (size_t)NM * N_FIRST +
                    (size_t)(NM - 1u) * (NS - 1u) + N_HEAVY * (2u * NS - 1u);
    w->cap = per_rc * NR * NC;
    w->jobs = calloc(w->cap, sizeof *w->jobs);
    if (w->jobs == NULL) {
        free(w);
        return IG_E_IO;
    }
    size_t start[NR][NC][5];
    for (unsigned r = 0u; r < NR; r++) {
        for (unsigned c = 0u; c < NC; c++) {
            ig_region rr = (ig_region)r;
            ig_contact_case cc = (ig_contact_case)c;
            start[r][c][0] = w->n_jobs;
            for (unsigned i = 0u; i < NM; i++) {
                for (unsigned j = 0u; j < NS; j++) {
                    add_job(w, rr, cc, (double)mass[i], (double)speed[j]);
                }
            }
            start[r][c][1] = w->n_jobs;
            for (unsigned i = 0u; i < NM; i++) {
                for (unsigned j = 0u; j + 1u < NS; j++) {
                    double v = (double)(float)(0.5 * ((double)speed[j] + (double)speed[j + 1u]));
                    add_job(w, rr, cc, (double)mass[i], v);
                }
            }
            for (unsigned i = 0u; i < NM; i++) {
                for (size_t q = 0u; q < N_FIRST; q++) {
                    double v = (double)(float)(k_first_cell_fractions[q] * (double)speed[1]);
                    add_job(w, rr, cc, (double)mass[i], v);
                }
            }
            start[r][c][2] = w->n_jobs;
            for (unsigned i = 0u; i + 1u < NM; i++) {
                double m = (double)(float)sqrt((double)mass[i] * (double)mass[i + 1u]);
                for (unsigned j = 0u; j + 1u < NS; j++) {
                    double v = (double)(float)(0.5 * ((double)speed[j] + (double)speed[j + 1u]));
                    add_job(w, rr, cc, m, v);
                }
            }
            start[r][c][3] = w->n_jobs;
            for (size_t h = 0u; h < N_HEAVY; h++) {
                double top = (double)mass[NM - 1u];
                double m = (h + 1u == N_HEAVY) ? (double)heavy_max
                                               : (double)(float)(top + k_heavy_fractions[h] * ((double)heavy_max - top));
                for (unsigned j = 0u; j < 2u * NS - 1u; j++) {
                    double v = (double)(float)((double)IG_SAFETY_MAP_SPEED_MAX_M_S * (double)j / (double)(2u * NS - 2u));
                    add_job(w, rr, cc, m, v);
                }
            }
            start[r][c][4] = w->n_jobs;
        }
    }
    ig_status st = (w->n_jobs == w->cap) ? IG_OK : IG_E_CONFIG;
    if (st == IG_OK) {
        st = run_jobs(model, w->jobs, w->n_jobs, opt->threads);
    }
    for (size_t k = 0u; k < w->n_jobs; k++) {
        rep.simulations++;
    }
    memset(out, 0, sizeof *out);
    for (unsigned r = 0u; (r < NR) && (st == IG_OK); r++) {
        for (unsigned c = 0u; (c < NC) && (st == IG_OK); c++) {
            bool chest = (r == (unsigned)IG_REGION_CHEST);
            const job *node = &w->jobs[start[r][c][0]];
            for (unsigned i = 0u; i < NM; i++) {
                for (unsigned j = 0u; j < NS; j++) {
                    w->force[r][c][i][j] = node[i * NS + j].force_N;
                    if (chest) {
                        w->defl[c][i][j] = node[i * NS + j].deflection_mm;
                    }
                }
            }
            raise_stats es = {0u, 0.0, 0u, 0u};
            envelope(w->force[r][c], &es);
            if (opt->verbose && (es.count > 0u)) {
                fprintf(stderr, "  envelope %s/%s force: %lu raised, largest %.3g %% at %.4g kg, %.3g m/s\n",
                        k_region_names[r], k_case_names[c], es.count, 100.0 * es.max_rel, (double)mass[es.i],
                        (double)speed[es.j]);
            }
            rep.envelope_raised += es.count;
            rep.envelope_max_raise_rel = fmax(rep.envelope_max_raise_rel, es.max_rel);
            if (chest) {
                raise_stats ds = {0u, 0.0, 0u, 0u};
                envelope(w->defl[c], &ds);
                if (opt->verbose && (ds.count > 0u)) {
                    fprintf(stderr, "  envelope chest/%s deflection: %lu raised, largest %.3g %% at %.4g kg, %.3g m/s\n",
                            k_case_names[c], ds.count, 100.0 * ds.max_rel, (double)mass[ds.i], (double)speed[ds.j]);
                }
                rep.envelope_raised += ds.count;
                rep.envelope_max_raise_rel = fmax(rep.envelope_max_raise_rel, ds.max_rel);
            }
            size_t n_int = start[r][c][3] - start[r][c][1];
            sample_ref *refs = calloc(n_int, sizeof *refs);
            if (refs == NULL) {
                st = IG_E_IO;
                break;
            }
            for (size_t k = 0u; k < n_int; k++) {
                const job *j = &w->jobs[start[r][c][1] + k];
                refs[k] = (sample_ref){j->mass_kg, j->speed_m_s, j};
            }
            rep.interior_samples += n_int;
            inflate(w->force[r][c], mass, speed, refs, n_int, false, &rep, opt->verbose);
            if (chest) {
                inflate(w->defl[c], mass, speed, refs, n_int, true, &rep, opt->verbose);
            }
            free(refs);
            const job *heavy = &w->jobs[start[r][c][3]];
            size_t n_heavy = start[r][c][4] - start[r][c][3];
            st = heavy_factor(w->force[r][c], mass, speed, heavy, n_heavy, false, &out->heavy_force_factor[r][c]);
            if ((st == IG_OK) && chest) {
                st = heavy_factor(w->defl[c], mass, speed, heavy, n_heavy, true, &out->heavy_deflection_factor[c]);
            }
            rep.heavy_force_factor_max = fmax(rep.heavy_force_factor_max, (double)out->heavy_force_factor[r][c]);
        }
    }
    if (st == IG_OK) {
        out->magic = IG_SAFETY_MAP_MAGIC;
        out->format_version = IG_SAFETY_MAP_FORMAT_VERSION;
        out->model_id = model->model_id;
        memcpy(out->mass_kg, mass, sizeof mass);
        memcpy(out->speed_m_s, speed, sizeof speed);
        for (unsigned r = 0u; r < NR; r++) {
            for (unsigned c = 0u; c < NC; c++) {
                for (unsigned i = 0u; i < NM; i++) {
                    for (unsigned j = 0u; j < NS; j++) {
                        out->force_N[r][c][i][j] = round_up_f(w->force[r][c][i][j]);
                    }
                }
            }
            out->default_force_limit_N[r] = round_down_f(default_force_limit((ig_region)r));
        }
        for (unsigned c = 0u; c < NC; c++) {
            if (out->heavy_deflection_factor[c] < 1.0f) {
                out->heavy_deflection_factor[c] = 1.0f; /* no chest surface: unused */
            }
            for (unsigned i = 0u; i < NM; i++) {
                for (unsigned j = 0u; j < NS; j++) {
                    out->chest_deflection_mm[c][i][j] = round_up_f(w->defl[c][i][j]);
                }
            }
        }
        out->heavy_mass_max_kg = heavy_max;
        out->default_deflection_limit_mm = round_down_f(IG_TOL_CHEST_DEFLECTION_MM);
        /* step 6: default speeds from the finished force tables, through the
         * firmware's own inversion (so never above the model), made
         * non-increasing in mass */
        for (unsigned r = 0u; r < NR; r++) {
            for (unsigned c = 0u; c < NC; c++) {
                float prev = IG_SAFETY_MAP_SPEED_MAX_M_S;
                for (unsigned i = 0u; i < NM; i++) {
                    float v = ig_safety_map_allowed_speed(out, (ig_region)r, (ig_contact_case)c, mass[i],
                                                          out->default_force_limit_N[r],
                                                          out->default_deflection_limit_mm);
                    prev = fminf(prev, v);
                    out->default_max_speed_m_s[r][c][i] = prev;
                }
            }
        }
        out->crc32 = ig_safety_map_crc32(out);
        if (ig_safety_map_validate(out) != IG_OK) {
            st = IG_E_CONFIG;
        }
    }
    /* Final check through the firmware's own code path: every sample the
     * model was run at is bounded by the float lookup. */
    for (size_t k = 0u; (k < w->n_jobs) && (st == IG_OK); k++) {
        const job *j = &w->jobs[k];
        float m = (float)j->mass_kg;
        float v = (float)j->speed_m_s;
        double f = (double)ig_safety_map_force_upper(out, j->r, j->c, m, v);
        if (f < j->force_N) {
            st = IG_E_CONFIG;
        }
        if (j->r == IG_REGION_CHEST) {
            double d = (double)ig_safety_map_deflection_upper(out, j->c, m, v);
            if (d < j->deflection_mm) {
                st = IG_E_CONFIG;
            }
        }
    }
    free(w->jobs);
    free(w);
    if ((st == IG_OK) && (report != NULL)) {
        *report = rep;
    }
    return st;
}

/* ---- C output --------------------------------------------------------------- */

static void put_float(FILE *f, float x)
{
    char buf[48];
    (void)snprintf(buf, sizeof buf, "%.9g", (double)x);
    if (strpbrk(buf, ".en") == NULL) {
        (void)strcat(buf, ".0");
    }
    (void)fprintf(f, "%sf", buf);
}

static void put_floats(FILE *f, const float *x, size_t n, const char *indent)
{
    for (size_t k = 0u; k < n; k++) {
        if ((k % 8u) == 0u) {
            (void)fprintf(f, "%s", (k == 0u) ? "" : "\n");
            (void)fprintf(f, "%s", indent);
        } else {
            (void)fputc(' ', f);
        }
        put_float(f, x[k]);
        (void)fputc(',', f);
    }
}

/* copies text into a C comment, one " * " line per input line, dropping
 * anything that could close the comment */
static void put_comment_text(FILE *f, const char *text)
{
    (void)fputs(" * ", f);
    for (const char *p = text; *p != '\0'; p++) {
        if (*p == '\n') {
            (void)fputs((p[1] == '\0') ? "" : "\n * ", f);
        } else if ((*p == '*') && (p[1] == '/')) {
            (void)fputc('x', f);
        } else if ((unsigned char)*p >= 32u && (unsigned char)*p < 127u) {
            (void)fputc(*p, f);
        } else {
            (void)fputc('?', f);
        }
    }
    (void)fputc('\n', f);
}

static void put_c_string(FILE *f, const char *s)
{
    (void)fputc('"', f);
    for (const char *p = s; (p != NULL) && (*p != '\0'); p++) {
        char ch = *p;
        bool plain = ((unsigned char)ch >= 32u) && ((unsigned char)ch < 127u) && (ch != '"') && (ch != '\\') &&
                     (ch != '?');
        (void)fputc(plain ? ch : '_', f);
    }
    (void)fputc('"', f);
}


ig_status ig_safety_map_write_c(FILE *f, const ig_safety_map *m, const ig_map_model *model,
                                const ig_map_gen_report *rep)
{
    if ((f == NULL) || (m == NULL) || (model == NULL)) {
        return IG_E_ARG;
    }
    size_t floats = (size_t)NM + NS + (size_t)NR * NC * NM * NS + (size_t)NC * NM * NS + (size_t)NR * NC + NC + 1u +
                    NR + 1u + (size_t)NR * NC * NM;
    (void)fprintf(f, "/* GENERATED FILE - do not edit. The firmware's speed-limit tables (safety map).\n");
    (void)fprintf(f, " * Written by build/ig-mapgen (also `ig-sim map`, models/safety_map/ig_safety_map_gen.c);\n");
    (void)fprintf(f, " * `make` regenerates it whenever the collision model's objects change, and\n");
    (void)fprintf(f, " * tests/unit/test_map_regenerate.c checks that regeneration is byte-identical.\n");
    (void)fprintf(f, " * Layout and lookup rules: models/safety_map/ig_safety_map.h.\n *\n");
    (void)fprintf(f, " * Model:\n");
    put_comment_text(f, (model->model_id != NULL) ? model->model_id : "(unnamed)");
    if (model->description != NULL) {
        (void)fprintf(f, " *\n");
        put_comment_text(f, model->description);
    }
    (void)fprintf(f, " *\n * Grid: %u reflected masses, log-spaced %.9g .. %.9g kg; %u speeds, uniform 0 .. %.9g m/s.\n",
                  (unsigned)NM, (double)m->mass_kg[0], (double)m->mass_kg[NM - 1u], (unsigned)NS,
                  (double)m->speed_m_s[NS - 1u]);
    (void)fprintf(f, " * Sites x cases: frontal, nasal, larynx, chest x free, clamped; chest deflection (CC) per case.\n");
    (void)fprintf(f, " * Heavy masses: top row x sqrt(m / %.9g kg) x factor, up to %.9g kg; above: exceeded.\n",
                  (double)m->mass_kg[NM - 1u], (double)m->heavy_mass_max_kg);
    (void)fprintf(f, " * Default tolerances (models/core/ig_body.h): frontal %.9g N, nasal %.9g N, larynx %.9g N,\n",
                  (double)m->default_force_limit_N[0], (double)m->default_force_limit_N[1],
                  (double)m->default_force_limit_N[2]);
    (void)fprintf(f, " *   chest %.9g N and %.9g mm. No model-uncertainty factor is applied in these tables.\n",
                  (double)m->default_force_limit_N[3], (double)m->default_deflection_limit_mm);
    (void)fprintf(f, " * Data: %zu floats = %zu bytes of flash.\n", floats, floats * sizeof(float));
    if (rep != NULL) {
        (void)fprintf(f, " *\n * Generation (deterministic):\n");
        (void)fprintf(f, " *   model runs %lu;\n", rep->simulations);
        (void)fprintf(f, " *   monotone envelope: %lu node values raised (largest raise %.3g %%);\n",
                      rep->envelope_raised, 100.0 * rep->envelope_max_raise_rel);
        (void)fprintf(f, " *   interior samples: %lu checked, %lu above the interpolant and raised for (largest %.3g %%);\n",
                      rep->interior_samples, rep->interior_raised, 100.0 * rep->interior_max_raise_rel);
        (void)fprintf(f, " *   largest heavy-mass factor %.6g.\n", rep->heavy_force_factor_max);
    }
    (void)fprintf(f, " */\n#include \"models/safety_map/ig_safety_map.h\"\n\n");
    (void)fprintf(f, "const ig_safety_map *ig_safety_map_default(void)\n{\n");
    /* the initializer goes through a memory stream so each of its lines
     * can be indented into the function body */
    FILE *outer = f;
    char *body = NULL;
    size_t body_len = 0u;
    f = open_memstream(&body, &body_len);
    if (f == NULL) {
        return IG_E_IO;
    }
    (void)fprintf(f, "static const ig_safety_map k_safety_map = {\n");
    (void)fprintf(f, "    .magic = 0x%08" PRIX32 "u,\n    .format_version = %uu,\n    .model_id = ", m->magic,
                  (unsigned)m->format_version);
    put_c_string(f, m->model_id);
    (void)fprintf(f, ",\n    .mass_kg = {\n");
    put_floats(f, m->mass_kg, NM, "        ");
    (void)fprintf(f, "\n    },\n    .speed_m_s = {\n");
    put_floats(f, m->speed_m_s, NS, "        ");
    (void)fprintf(f, "\n    },\n    .force_N = {\n");
    for (unsigned r = 0u; r < NR; r++) {
        (void)fprintf(f, "        { /* %s */\n", k_region_names[r]);
        for (unsigned c = 0u; c < NC; c++) {
            (void)fprintf(f, "            { /* %s */\n", k_case_names[c]);
            for (unsigned i = 0u; i < NM; i++) {
                (void)fprintf(f, "                { /* %.9g kg */\n", (double)m->mass_kg[i]);
                put_floats(f, m->force_N[r][c][i], NS, "                    ");
                (void)fprintf(f, "\n                },\n");
            }
            (void)fprintf(f, "            },\n");
        }
        (void)fprintf(f, "        },\n");
    }
    (void)fprintf(f, "    },\n    .chest_deflection_mm = {\n");
    for (unsigned c = 0u; c < NC; c++) {
        (void)fprintf(f, "        { /* %s */\n", k_case_names[c]);
        for (unsigned i = 0u; i < NM; i++) {
            (void)fprintf(f, "            { /* %.9g kg */\n", (double)m->mass_kg[i]);
            put_floats(f, m->chest_deflection_mm[c][i], NS, "                ");
            (void)fprintf(f, "\n            },\n");
        }
        (void)fprintf(f, "        },\n");
    }
    (void)fprintf(f, "    },\n    .heavy_force_factor = {\n");
    for (unsigned r = 0u; r < NR; r++) {
        (void)fprintf(f, "        {");
        put_floats(f, m->heavy_force_factor[r], NC, " ");
        (void)fprintf(f, " }, /* %s */\n", k_region_names[r]);
    }
    (void)fprintf(f, "    },\n    .heavy_deflection_factor = {");
    put_floats(f, m->heavy_deflection_factor, NC, " ");
    (void)fprintf(f, " },\n    .heavy_mass_max_kg = ");
    put_float(f, m->heavy_mass_max_kg);
    (void)fprintf(f, ",\n    .default_force_limit_N = {");
    put_floats(f, m->default_force_limit_N, NR, " ");
    (void)fprintf(f, " },\n    .default_deflection_limit_mm = ");
    put_float(f, m->default_deflection_limit_mm);
    (void)fprintf(f, ",\n    .default_max_speed_m_s = {\n");
    for (unsigned r = 0u; r < NR; r++) {
        (void)fprintf(f, "        { /* %s */\n", k_region_names[r]);
        for (unsigned c = 0u; c < NC; c++) {
            (void)fprintf(f, "            { /* %s */\n", k_case_names[c]);
            put_floats(f, m->default_max_speed_m_s[r][c], NM, "                ");
            (void)fprintf(f, "\n            },\n");
        }
        (void)fprintf(f, "        },\n");
    }
    (void)fprintf(f, "    },\n    .crc32 = 0x%08" PRIX32 "u,\n};\n", m->crc32);
    bool stream_ok = (ferror(f) == 0);
    (void)fclose(f);
    f = outer;
    if (!stream_ok || (body == NULL)) {
        free(body);
        return IG_E_IO;
    }
    bool line_start = true;
    for (size_t k = 0u; k < body_len; k++) {
        if (line_start && (body[k] != '\n')) {
            (void)fputs("    ", f);
        }
        (void)fputc(body[k], f);
        line_start = (body[k] == '\n');
    }
    free(body);
    (void)fprintf(f, "    return &k_safety_map;\n}\n");
    return ferror(f) ? IG_E_IO : IG_OK;
}

static bool same_content(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb");
    FILE *fb = fopen(b, "rb");
    bool same = (fa != NULL) && (fb != NULL);
    while (same) {
        int ca = fgetc(fa);
        int cb = fgetc(fb);
        if (ca != cb) {
            same = false;
        } else if (ca == EOF) {
            break;
        }
    }
    if (fa != NULL) {
        (void)fclose(fa);
    }
    if (fb != NULL) {
        (void)fclose(fb);
    }
    return same;
}

ig_status ig_safety_map_write_file(const char *dir, const ig_safety_map *map, const ig_map_model *model,
                                   const ig_map_gen_report *report, bool *changed_or_NULL)
{
    if ((dir == NULL) || (map == NULL) || (model == NULL)) {
        return IG_E_ARG;
    }
    char path[4096];
    char tmp[4200];
    int n = snprintf(path, sizeof path, "%s/%s", dir, IG_SAFETY_MAP_DATA_FILE);
    if ((n < 0) || ((size_t)n >= sizeof path)) {
        return IG_E_ARG;
    }
    (void)snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "wb");
    if (f == NULL) {
        return IG_E_IO;
    }
    ig_status st = ig_safety_map_write_c(f, map, model, report);
    if (fclose(f) != 0) {
        st = IG_E_IO;
    }
    bool changed = false;
    if (st == IG_OK) {
        if (same_content(tmp, path)) {
            (void)remove(tmp);
        } else if (rename(tmp, path) == 0) {
            changed = true;
        } else {
            st = IG_E_IO;
        }
    }
    if (st != IG_OK) {
        (void)remove(tmp);
    }
    if ((st == IG_OK) && (changed_or_NULL != NULL)) {
        *changed_or_NULL = changed;
    }
    return st;
}

/* ig_audit_design: the sweep, its statistics and the design questions
 * (see the header). Reports: ig_audit_design_report.c. */
#include "host_sim/audit/ig_audit_design.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host_sim/audit/ig_audit_report.h"
#include "host_sim/audit/ig_audit_rng.h"
#include "models/collision/ig_collision_cli.h"
#include "models/iso15066/ig_iso15066.h"
#include "models/rbd/ig_rbd.h"

/* symmetric, so the allowed-speed percentile k is the mass percentile
 * N-1-k (the allowed speed does not increase with mass) */
const double ig_audit_design_pct[IG_AUDIT_DESIGN_N_PCT] = {0.0, 0.1, 1.0, 5.0, 50.0, 95.0, 99.0, 99.9, 100.0};

void ig_audit_design_opts_default(ig_audit_design_opts *o, const ig_robot_desc *robot)
{
    memset(o, 0, sizeof *o);
    o->robot = robot;
    o->tool_name = NULL;
    o->payload_kg = 0.0;
    o->models = IG_AUDIT_DESIGN_BOTH;
    o->samples = 100000u;
    o->seed = 1u;
    o->threads = 2;
    o->curve_ratio = IG_AUDIT_CURVE_RATIO_DEFAULT;
    ig_audit_limits_default(&o->limits);
    /* the paper's Tables VII-X evaluate 0.5 .. 2.0 m/s */
    o->n_speeds = 4u;
    o->speeds_m_s[0] = 0.5;
    o->speeds_m_s[1] = 1.0;
    o->speeds_m_s[2] = 1.5;
    o->speeds_m_s[3] = 2.0;
    /* reflected inertias the paper names in Sec. 4.4: LWR III about 4 kg,
     * KR3 about 12 kg, KR6 67 kg */
    o->n_masses = 3u;
    o->masses_kg[0] = 4.0;
    o->masses_kg[1] = 12.0;
    o->masses_kg[2] = 67.0;
    o->payload_question = true;
    o->quiet = false;
}

static double wall_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (1e-9 * (double)t.tv_nsec);
}

/* one sample's q and dq from (seed, i) */
static void draw_sample(const ig_robot_desc *d, uint64_t seed, uint64_t i, double q[IG_MAX_JOINTS],
                        double dq[IG_MAX_JOINTS])
{
    ig_audit_rng rng;
    ig_audit_rng_seed(&rng, seed, i);
    double worst = 0.0;
    for (uint8_t j = 0u; j < d->n_joints; j++) {
        const ig_joint_desc *jd = &d->joints[j];
        q[j] = jd->pos_min + ((jd->pos_max - jd->pos_min) * ig_audit_rng_uniform(&rng));
        if (q[j] > jd->pos_max) {
            q[j] = jd->pos_max;
        }
    }
    for (uint8_t j = 0u; j < d->n_joints; j++) {
        dq[j] = ig_audit_rng_normal(&rng) * d->joints[j].vel_max;
        double r = fabs(dq[j]) / d->joints[j].vel_max;
        worst = (r > worst) ? r : worst;
    }
    if (worst < 1e-12) {
        dq[0] = d->joints[0].vel_max; /* (probability 0) */
        worst = 1.0;
    }
    /* the fastest joint at its limit: the largest speed in this direction */
    for (uint8_t j = 0u; j < d->n_joints; j++) {
        dq[j] /= worst;
    }
    for (uint8_t j = d->n_joints; j < IG_MAX_JOINTS; j++) {
        q[j] = 0.0;
        dq[j] = 0.0;
    }
}

/* ---- top-K lists ------------------------------------------------------------ */

typedef struct {
    size_t n;
    ig_audit_design_config c[IG_AUDIT_DESIGN_WORST];
} topk;

static void topk_offer(topk *t, const ig_audit_design_config *c)
{
    if (t->n < IG_AUDIT_DESIGN_WORST) {
        t->c[t->n++] = *c;
    } else {
        size_t lo = 0u;
        for (size_t k = 1u; k < t->n; k++) {
            if ((t->c[k].mass_kg < t->c[lo].mass_kg) ||
                ((t->c[k].mass_kg == t->c[lo].mass_kg) && (t->c[k].sample > t->c[lo].sample))) {
                lo = k;
            }
        }
        if ((c->mass_kg > t->c[lo].mass_kg) || ((c->mass_kg == t->c[lo].mass_kg) && (c->sample < t->c[lo].sample))) {
            t->c[lo] = *c;
        }
    }
}

static int cmp_config_desc(const void *a, const void *b)
{
    const ig_audit_design_config *x = a;
    const ig_audit_design_config *y = b;
    if (x->mass_kg > y->mass_kg) {
        return -1;
    }
    if (x->mass_kg < y->mass_kg) {
        return 1;
    }
    return (x->sample < y->sample) ? -1 : (x->sample > y->sample) ? 1 : 0;
}

/* ---- the sweep -------------------------------------------------------------- */

typedef struct {
    const ig_rbd_model_d *model;
    const ig_robot_desc *d;
    ig_audit_design_result *res;
    uint64_t seed;
    uint64_t i0, i1;
    uint64_t failed;
    topk worst[IG_MAX_POINTS];
    topk worst_any[IG_MAX_POINTS];
    uint64_t *progress;  /* shared counter (atomic) */
    uint64_t total;
    bool report;         /* this worker prints the progress */
} sweep_job;

static void *sweep_worker(void *arg)
{
    sweep_job *job = arg;
    const ig_robot_desc *d = job->d;
    ig_rbd_state_d *s = malloc(sizeof *s);
    if (s == NULL) {
        job->failed = job->i1 - job->i0;
        return NULL;
    }
    const uint64_t step = 16384u;
    int last_pct = -1;
    for (uint64_t i = job->i0; i < job->i1; i++) {
        double q[IG_MAX_JOINTS];
        double dq[IG_MAX_JOINTS];
        draw_sample(d, job->seed, i, q, dq);
        const ig_status st = ig_rbd_update_d(job->model, q, s);
        for (uint8_t p = 0u; p < d->n_points; p++) {
            if (st != IG_OK) {
                job->res->mass_samples[p][i] = IG_AUDIT_NAN;
                job->res->worst_samples[p][i] = IG_AUDIT_NAN;
                job->res->speed_samples[p][i] = IG_AUDIT_NAN;
                continue;
            }
            double v[3];
            ig_rbd_point_velocity_d(s, p, dq, v);
            const double sp = sqrt((v[0] * v[0]) + (v[1] * v[1]) + (v[2] * v[2]));
            /* a point that does not move in this direction (e.g. on the
             * first joint's axis): its mass along an undefined direction
             * is the worst direction's */
            const double mw = ig_rbd_worst_reflected_mass_d(s, p);
            const double mu = (sp > 1e-9) ? ig_rbd_reflected_mass_along_d(s, p, v) : mw;
            job->res->mass_samples[p][i] = mu;
            job->res->worst_samples[p][i] = mw;
            job->res->speed_samples[p][i] = sp;
            ig_audit_design_config c;
            c.sample = i;
            memcpy(c.q, q, sizeof c.q);
            memcpy(c.dq, dq, sizeof c.dq);
            c.speed_m_s = sp;
            for (int k = 0; k < 3; k++) {
                c.dir[k] = (sp > 1e-9) ? (v[k] / sp) : 0.0;
            }
            c.mass_kg = mu;
            topk_offer(&job->worst[p], &c);
            c.mass_kg = mw;
            topk_offer(&job->worst_any[p], &c);
        }
        if (st != IG_OK) {
            job->failed++;
        }
        if ((((i - job->i0) + 1u) % step) == 0u) {
            uint64_t done = __atomic_add_fetch(job->progress, step, __ATOMIC_RELAXED);
            if (job->report) {
                int pct = (int)((100u * done) / job->total);
                if (pct != last_pct) {
                    fprintf(stderr, "\rig-audit: sweep %3d %% (%llu of %llu configurations)", pct,
                            (unsigned long long)done, (unsigned long long)job->total);
                    last_pct = pct;
                }
            }
        }
    }
    free(s);
    return NULL;
}

static void curve_progress(void *ctx, size_t done, size_t total)
{
    int *last = ctx;
    int pct = (int)((100u * done) / total);
    if ((pct < (*last + 5)) && (done != total)) {
        return;
    }
    *last = pct;
    fprintf(stderr, "\rig-audit: collision-model curve %3d %% (%zu of %zu mass points)", (int)((100u * done) / total),
            done, total);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x < y) ? -1 : (x > y) ? 1 : 0;
}

/* percentiles of the finite values (the heavier index: errs heavy) */
static void percentiles(const double *x, uint64_t n, double out[IG_AUDIT_DESIGN_N_PCT])
{
    double *t = malloc((size_t)n * sizeof *t);
    size_t m = 0u;
    if (t != NULL) {
        for (uint64_t i = 0u; i < n; i++) {
            if (isfinite(x[i])) {
                t[m++] = x[i];
            }
        }
        qsort(t, m, sizeof *t, cmp_double);
    }
    for (size_t k = 0u; k < IG_AUDIT_DESIGN_N_PCT; k++) {
        if (m == 0u) {
            out[k] = IG_AUDIT_NAN;
            continue;
        }
        double pos = (ig_audit_design_pct[k] / 100.0) * (double)(m - 1u);
        size_t idx = (size_t)ceil(pos - 1e-12);
        out[k] = t[(idx < m) ? idx : (m - 1u)];
    }
    free(t);
}

double ig_audit_design_allowed(const ig_audit_design_result *res, ig_audit_model m, int region, double mass_kg)
{
    const ig_audit_limits *L = &res->opts.limits;
    double v = IG_AUDIT_INF;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        if (!L->region_guarded[r] || ((region != (int)IG_REGION_COUNT) && (region != r))) {
            continue;
        }
        double x = 0.0;
        if (m == IG_AUDIT_MODEL_PAPER) {
            x = (res->curve != NULL) ? ig_audit_curve_speed(res->curve, L, (ig_region)r, mass_kg, NULL) : 0.0;
        } else {
            x = IG_AUDIT_INF;
            for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
                double vi = 0.0;
                if (L->contact_guarded[c]) {
                    if (ig_iso15066_max_safe_speed_d((ig_region)r, (ig_contact_case)c, mass_kg, &vi) != IG_OK) {
                        vi = 0.0;
                    }
                    x = (vi < x) ? vi : x;
                }
            }
        }
        v = (x < v) ? x : v;
    }
    return isfinite(v) ? v : 0.0;
}

static bool model_on(const ig_audit_design_opts *o, ig_audit_model m)
{
    return (m == IG_AUDIT_MODEL_PAPER) ? ((o->models & IG_AUDIT_DESIGN_PAPER) != 0)
                                       : ((o->models & IG_AUDIT_DESIGN_ISO) != 0);
}

/* the largest mass at which ISO's face limit allows speed (transient contact) */
static double iso_max_mass(ig_region r, ig_contact_case c, double speed)
{
    double lo = 0.01;
    double hi = 1.0e4;
    double v = 0.0;
    if ((ig_iso15066_max_safe_speed_d(r, c, hi, &v) == IG_OK) && (v >= speed)) {
        return hi;
    }
    if ((ig_iso15066_max_safe_speed_d(r, c, lo, &v) != IG_OK) || (v < speed)) {
        return 0.0;
    }
    for (int it = 0; it < 80; it++) {
        double mid = sqrt(lo * hi);
        if ((ig_iso15066_max_safe_speed_d(r, c, mid, &v) == IG_OK) && (v >= speed)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

/* the largest curve grid mass whose allowed speed (all guarded regions) is
 * at least speed; 0 if none */
static double monitor_max_mass(const ig_audit_design_result *res, double speed)
{
    const ig_audit_curve *c = res->curve;
    double best = 0.0;
    if (c == NULL) {
        return 0.0;
    }
    for (size_t i = 0u; i < c->n; i++) {
        if (ig_audit_design_allowed(res, IG_AUDIT_MODEL_PAPER, (int)IG_REGION_COUNT, c->mass_kg[i]) >= speed) {
            best = c->mass_kg[i];
        }
    }
    return best;
}

/* payloads at which the subset is evaluated (kg): 0.1 kg steps to 2 kg,
 * 0.25 kg to 10 kg, 1 kg to IG_RBD_PAYLOAD_MAX_KG */
static size_t payload_grid(double *g, size_t cap)
{
    size_t n = 0u;
    for (int k = 0; (k <= 20) && (n < cap); k++) {
        g[n++] = 0.1 * (double)k;
    }
    for (int k = 1; (k <= 32) && (n < cap); k++) {
        g[n++] = 2.0 + (0.25 * (double)k);
    }
    for (int k = 11; (k <= (int)IG_RBD_PAYLOAD_MAX_KG) && (n < cap); k++) {
        g[n++] = (double)k;
    }
    return n;
}

/* largest reflected mass along the motion over the payload subset, per point */
static ig_status subset_max_mass(const ig_audit_design_result *res, const ig_rbd_model_d *base, double payload_kg,
                                 double m_max[IG_MAX_POINTS])
{
    ig_rbd_model_d model = *base;
    ig_inertial pl;
    memset(&pl, 0, sizeof pl);
    pl.mass_kg = res->opts.payload_kg + payload_kg;
    ig_status st = ig_rbd_set_payload_d(&model, (pl.mass_kg > 0.0) ? &pl : NULL);
    if (st != IG_OK) {
        return st;
    }
    ig_rbd_state_d *s = malloc(sizeof *s);
    if (s == NULL) {
        return IG_E_FULL;
    }
    const ig_robot_desc *d = &res->robot;
    uint64_t n = res->opts.samples;
    if (n > IG_AUDIT_DESIGN_PAYLOAD_SUBSET) {
        n = IG_AUDIT_DESIGN_PAYLOAD_SUBSET;
    }
    for (uint8_t p = 0u; p < IG_MAX_POINTS; p++) {
        m_max[p] = 0.0;
    }
    for (uint64_t i = 0u; i < n; i++) {
        double q[IG_MAX_JOINTS];
        double dq[IG_MAX_JOINTS];
        draw_sample(d, res->opts.seed, i, q, dq);
        if (ig_rbd_update_d(&model, q, s) != IG_OK) {
            continue;
        }
        for (uint8_t p = 0u; p < d->n_points; p++) {
            double v[3];
            ig_rbd_point_velocity_d(s, p, dq, v);
            double sp = sqrt((v[0] * v[0]) + (v[1] * v[1]) + (v[2] * v[2]));
            double m = (sp > 1e-9) ? ig_rbd_reflected_mass_along_d(s, p, v) : ig_rbd_worst_reflected_mass_d(s, p);
            m_max[p] = (m > m_max[p]) ? m : m_max[p];
        }
    }
    free(s);
    return IG_OK;
}

/* the additional payload limits of every point for every bound: the
 * largest grid payload whose subset mass stays <= bound (a grid value:
 * errs low by at most one grid step); -1 when even no additional payload
 * keeps it (the arm alone exceeds the bound) */
static ig_status payload_limits(ig_audit_design_result *res, const ig_rbd_model_d *base)
{
    double grid[128];
    const size_t ng = payload_grid(grid, 128u);
    for (size_t k = 0u; k < res->n_speed_answers; k++) {
        for (int c = 0; c < 2; c++) {
            for (size_t p = 0u; p < IG_MAX_POINTS; p++) {
                res->speed_answer[k].payload_point_kg[c][p] = -1.0;
            }
        }
    }
    bool active[IG_AUDIT_DESIGN_MAX_QUESTIONS][2][IG_MAX_POINTS];
    for (size_t k = 0u; k < res->n_speed_answers; k++) {
        for (int c = 0; c < 2; c++) {
            for (size_t p = 0u; p < IG_MAX_POINTS; p++) {
                active[k][c][p] = true;
            }
        }
    }
    for (size_t g = 0u; g < ng; g++) {
        double mm[IG_MAX_POINTS];
        ig_status st = subset_max_mass(res, base, grid[g], mm);
        if (st != IG_OK) {
            return st;
        }
        bool any = false;
        for (size_t k = 0u; k < res->n_speed_answers; k++) {
            ig_audit_design_speed_answer *a = &res->speed_answer[k];
            const double bound[2] = {a->max_mass_paper_kg, a->max_mass_monitor_kg};
            for (int c = 0; c < 2; c++) {
                for (size_t p = 0u; p < res->n_points; p++) {
                    if (!active[k][c][p]) {
                        continue;
                    }
                    if (isfinite(bound[c]) && (mm[p] <= bound[c])) {
                        a->payload_point_kg[c][p] = grid[g];
                        any = true;
                    } else {
                        active[k][c][p] = false; /* monotone: heavier payloads fail too */
                    }
                }
            }
        }
        if (!any) {
            break;
        }
    }
    for (size_t k = 0u; k < res->n_speed_answers; k++) {
        ig_audit_design_speed_answer *a = &res->speed_answer[k];
        double *lim[2] = {&a->payload_limit_paper_kg, &a->payload_limit_monitor_kg};
        const char **who[2] = {&a->payload_point_paper, &a->payload_point_monitor};
        for (int c = 0; c < 2; c++) {
            double best = IG_AUDIT_INF;
            for (size_t p = 0u; p < res->n_points; p++) {
                if (a->payload_point_kg[c][p] < best) {
                    best = a->payload_point_kg[c][p];
                    *who[c] = res->robot.points[p].name;
                }
            }
            *lim[c] = best;
        }
    }
    return IG_OK;
}

static ig_status set_tool(const ig_audit_design_opts *o, ig_robot_desc *d, char *err, size_t err_len)
{
    if ((o->tool_name == NULL) || (strcmp(o->tool_name, "default") == 0)) {
        return IG_OK;
    }
    if (strcmp(o->tool_name, "none") == 0) {
        d->has_tool = false;
        memset(&d->tool, 0, sizeof d->tool);
        return IG_OK;
    }
    const ig_robot_desc *t = ig_robot_find(o->tool_name);
    if ((t == NULL) || !t->has_tool) {
        (void)snprintf(err, err_len,
                       "--tool: '%s' is not a shipped description with a tool (none, default, or e.g. panda_hand)",
                       o->tool_name);
        return IG_E_ARG;
    }
    d->has_tool = true;
    d->tool = t->tool;
    return IG_OK;
}

ig_status ig_audit_design_run(const ig_audit_design_opts *o, ig_audit_design_result *res, char *err, size_t err_len)
{
    if ((o == NULL) || (res == NULL) || (o->robot == NULL)) {
        (void)snprintf(err, err_len, "--robot: missing or unknown");
        return IG_E_ARG;
    }
    memset(res, 0, sizeof *res);
    res->opts = *o;
    if ((o->samples < 1u) || (o->samples > IG_AUDIT_DESIGN_MAX_SAMPLES)) {
        (void)snprintf(err, err_len, "--samples: %llu outside 1..%llu", (unsigned long long)o->samples,
                       (unsigned long long)IG_AUDIT_DESIGN_MAX_SAMPLES);
        return IG_E_RANGE;
    }
    if ((o->threads < 1) || (o->threads > 8)) {
        (void)snprintf(err, err_len, "threads: %d outside 1..8", o->threads);
        return IG_E_RANGE;
    }
    if (!(o->payload_kg >= 0.0) || (o->payload_kg > IG_RBD_PAYLOAD_MAX_KG)) {
        (void)snprintf(err, err_len, "--payload: outside 0..%g kg", IG_RBD_PAYLOAD_MAX_KG);
        return IG_E_RANGE;
    }
    const double t0 = wall_s();
    res->robot = *o->robot;
    ig_status st = set_tool(o, &res->robot, err, err_len);
    if (st != IG_OK) {
        return st;
    }
    const ig_robot_desc *d = &res->robot;
    ig_rbd_model_d *model = malloc(sizeof *model);
    if (model == NULL) {
        return IG_E_FULL;
    }
    st = ig_rbd_model_init_d(model, d);
    if (st == IG_OK) {
        ig_inertial pl;
        memset(&pl, 0, sizeof pl);
        pl.mass_kg = o->payload_kg;
        st = ig_rbd_set_payload_d(model, (o->payload_kg > 0.0) ? &pl : NULL);
    }
    if (st != IG_OK) {
        (void)snprintf(err, err_len, "--robot: the description of '%s' is refused by the rigid-body model (status %d)",
                       d->name, (int)st);
        free(model);
        return IG_E_CONFIG;
    }
    res->n_points = d->n_points;
    const uint64_t n = o->samples;
    for (uint8_t p = 0u; p < d->n_points; p++) {
        res->mass_samples[p] = malloc((size_t)n * sizeof(double));
        res->worst_samples[p] = malloc((size_t)n * sizeof(double));
        res->speed_samples[p] = malloc((size_t)n * sizeof(double));
        if ((res->mass_samples[p] == NULL) || (res->worst_samples[p] == NULL) || (res->speed_samples[p] == NULL)) {
            free(model);
            (void)snprintf(err, err_len, "--samples: out of memory for %llu samples", (unsigned long long)n);
            return IG_E_FULL;
        }
    }
    /* 1-2. the sweep */
    sweep_job jobs[8];
    pthread_t tid[8];
    bool started[8] = {false};
    uint64_t progress = 0u;
    memset(jobs, 0, sizeof jobs);
    for (int t = 0; t < o->threads; t++) {
        jobs[t].model = model;
        jobs[t].d = d;
        jobs[t].res = res;
        jobs[t].seed = o->seed;
        jobs[t].i0 = (n * (uint64_t)t) / (uint64_t)o->threads;
        jobs[t].i1 = (n * (uint64_t)(t + 1)) / (uint64_t)o->threads;
        jobs[t].progress = &progress;
        jobs[t].total = n;
        jobs[t].report = (t == 0) && !o->quiet;
    }
    for (int t = 1; t < o->threads; t++) {
        started[t] = (pthread_create(&tid[t], NULL, sweep_worker, &jobs[t]) == 0);
        if (!started[t]) {
            (void)sweep_worker(&jobs[t]);
        }
    }
    (void)sweep_worker(&jobs[0]);
    for (int t = 1; t < o->threads; t++) {
        if (started[t]) {
            (void)pthread_join(tid[t], NULL);
        }
    }
    if (!o->quiet) {
        fprintf(stderr, "\rig-audit: sweep 100 %% (%llu configurations)                 \n", (unsigned long long)n);
    }
    res->n_failed = 0u;
    for (int t = 0; t < o->threads; t++) {
        res->n_failed += jobs[t].failed;
    }
    res->n_ok = n - res->n_failed;
    const double t1 = wall_s();
    res->sweep_s = t1 - t0;
    if (res->n_ok == 0u) {
        free(model);
        (void)snprintf(err, err_len, "--robot: the rigid-body model refused every configuration");
        return IG_E_CONFIG;
    }
    /* 4a. distributions and worst lists */
    double m_lo = IG_AUDIT_INF;
    double m_hi = 0.0;
    for (uint8_t p = 0u; p < d->n_points; p++) {
        ig_audit_design_point *pt = &res->point[p];
        pt->name = d->points[p].name;
        percentiles(res->mass_samples[p], n, pt->mass_pct);
        percentiles(res->worst_samples[p], n, pt->worst_mass_pct);
        percentiles(res->speed_samples[p], n, pt->speed_pct);
        m_lo = fmin(m_lo, pt->mass_pct[0]);
        m_hi = fmax(m_hi, fmax(pt->mass_pct[IG_AUDIT_DESIGN_N_PCT - 1u], pt->worst_mass_pct[IG_AUDIT_DESIGN_N_PCT - 1u]));
        topk all;
        topk all_any;
        memset(&all, 0, sizeof all);
        memset(&all_any, 0, sizeof all_any);
        for (int t = 0; t < o->threads; t++) {
            for (size_t k = 0u; k < jobs[t].worst[p].n; k++) {
                topk_offer(&all, &jobs[t].worst[p].c[k]);
            }
            for (size_t k = 0u; k < jobs[t].worst_any[p].n; k++) {
                topk_offer(&all_any, &jobs[t].worst_any[p].c[k]);
            }
        }
        qsort(all.c, all.n, sizeof all.c[0], cmp_config_desc);
        qsort(all_any.c, all_any.n, sizeof all_any.c[0], cmp_config_desc);
        pt->n_worst = all.n;
        memcpy(pt->worst, all.c, sizeof all.c);
        pt->n_worst_any = all_any.n;
        memcpy(pt->worst_any, all_any.c, sizeof all_any.c);
    }
    /* 3. the fine curve over the masses that occurred */
    if (model_on(o, IG_AUDIT_MODEL_PAPER)) {
        res->curve = malloc(sizeof *res->curve);
        if (res->curve == NULL) {
            free(model);
            return IG_E_FULL;
        }
        int last_pct = -100;
        double hi = fmin(fmax(m_hi, m_lo), IG_COLLISION_MASS_MAX_KG);
        double lo = fmin(m_lo, hi);
        st = ig_audit_curve_build(res->curve, &o->limits, lo, hi, o->curve_ratio, o->threads,
                                  o->quiet ? NULL : curve_progress, &last_pct);
        if (!o->quiet) {
            fprintf(stderr, "\n");
        }
        if (st != IG_OK) {
            free(model);
            (void)snprintf(err, err_len, "collision model curve failed (status %d)", (int)st);
            return st;
        }
    }
    const double t2 = wall_s();
    res->curve_s = t2 - t1;
    /* 4b. allowed speeds */
    for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
        res->v_everywhere[mi] = IG_AUDIT_NAN;
    }
    for (uint8_t p = 0u; p < d->n_points; p++) {
        ig_audit_design_point *pt = &res->point[p];
        const size_t N = IG_AUDIT_DESIGN_N_PCT;
        for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
            for (int r = 0; r <= (int)IG_REGION_COUNT; r++) {
                for (size_t k = 0u; k < N; k++) {
                    pt->v_pct[mi][r][k] = IG_AUDIT_NAN;
                }
                pt->v_everywhere[mi][r] = IG_AUDIT_NAN;
                pt->v_everywhere_any_dir[mi][r] = IG_AUDIT_NAN;
                if (!model_on(o, (ig_audit_model)mi) ||
                    ((r < (int)IG_REGION_COUNT) && !o->limits.region_guarded[r])) {
                    continue;
                }
                for (size_t k = 0u; k < N; k++) {
                    pt->v_pct[mi][r][k] = ig_audit_design_allowed(res, (ig_audit_model)mi, r, pt->mass_pct[N - 1u - k]);
                }
                pt->v_everywhere[mi][r] = pt->v_pct[mi][r][0];
                pt->v_everywhere_any_dir[mi][r] =
                    ig_audit_design_allowed(res, (ig_audit_model)mi, r, pt->worst_mass_pct[N - 1u]);
            }
            pt->v_everywhere_direct[mi] = IG_AUDIT_NAN;
            if (model_on(o, (ig_audit_model)mi)) {
                double vmin = IG_AUDIT_INF;
                for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
                    double v = 0.0;
                    if (!o->limits.region_guarded[r]) {
                        continue;
                    }
                    if (ig_audit_region_speed_exact(&o->limits, (ig_audit_model)mi, (ig_region)r, pt->mass_pct[N - 1u],
                                                    &v) != IG_OK) {
                        v = 0.0;
                    }
                    vmin = fmin(vmin, v);
                }
                pt->v_everywhere_direct[mi] = vmin;
                double all = pt->v_everywhere[mi][IG_REGION_COUNT];
                res->v_everywhere[mi] = isnan(res->v_everywhere[mi]) ? all : fmin(res->v_everywhere[mi], all);
            }
        }
        if (res->curve != NULL) {
            (void)ig_audit_curve_speed(res->curve, &o->limits, IG_REGION_NASAL, pt->mass_pct[N - 1u],
                                       &pt->grid_mass_used_kg);
        }
        /* counts over the samples */
        const ig_audit_model cm = model_on(o, IG_AUDIT_MODEL_PAPER) ? IG_AUDIT_MODEL_PAPER : IG_AUDIT_MODEL_ISO;
        for (uint64_t i = 0u; i < n; i++) {
            double m = res->mass_samples[p][i];
            if (!isfinite(m)) {
                continue;
            }
            if (m > IG_COLLISION_MASS_MAX_KG) {
                pt->n_beyond_model++;
            }
            if (res->speed_samples[p][i] > ig_audit_design_allowed(res, cm, (int)IG_REGION_COUNT, m)) {
                pt->n_exceed_at_full_speed++;
            }
        }
    }
    /* 5. the design questions */
    const double tol_nasal = IG_TOL_NASAL_FORCE_N; /* the paper's question: 0.34 kN (Table I) */
    for (size_t k = 0u; k < o->n_speeds; k++) {
        ig_audit_design_speed_answer *a = &res->speed_answer[res->n_speed_answers++];
        a->speed_m_s = o->speeds_m_s[k];
        a->max_mass_paper_kg = IG_AUDIT_NAN;
        a->max_mass_monitor_kg = IG_AUDIT_NAN;
        a->max_mass_iso_kg = iso_max_mass(IG_REGION_NASAL, IG_CONTACT_FREE, a->speed_m_s);
        a->payload_limit_paper_kg = IG_AUDIT_NAN;
        a->payload_limit_monitor_kg = IG_AUDIT_NAN;
        a->payload_point_paper = "";
        a->payload_point_monitor = "";
        if (model_on(o, IG_AUDIT_MODEL_PAPER)) {
            double mm = 0.0;
            if (ig_collision_max_safe_mass(&o->limits.params, IG_REGION_NASAL, IG_CONTACT_FREE, a->speed_m_s, tol_nasal,
                                           0.0, &mm) == IG_OK) {
                a->max_mass_paper_kg = mm;
            }
            a->max_mass_monitor_kg = monitor_max_mass(res, a->speed_m_s);
        }
    }
    if (o->payload_question && model_on(o, IG_AUDIT_MODEL_PAPER)) {
        if (!o->quiet) {
            fprintf(stderr, "ig-audit: payload limits (%u configurations per payload step)\n",
                    (unsigned)((o->samples < IG_AUDIT_DESIGN_PAYLOAD_SUBSET) ? o->samples : IG_AUDIT_DESIGN_PAYLOAD_SUBSET));
        }
        st = payload_limits(res, model);
        if (st != IG_OK) {
            free(model);
            (void)snprintf(err, err_len, "payload question failed (status %d)", (int)st);
            return st;
        }
    }
    /* masses: the configured ones, then each point's median and largest */
    static const char *const labels[3] = {"LWR III, about 4 kg (paper Sec. 4.4)", "KR3, about 12 kg (paper Sec. 4.4)",
                                          "KR6, 67 kg (paper Sec. 4.4)"};
    static char point_labels[2u * IG_MAX_POINTS][64];
    size_t nm = 0u;
    double masses[IG_AUDIT_DESIGN_MAX_QUESTIONS + (2u * IG_MAX_POINTS)];
    const char *mlabel[IG_AUDIT_DESIGN_MAX_QUESTIONS + (2u * IG_MAX_POINTS)];
    for (size_t k = 0u; k < o->n_masses; k++) {
        masses[nm] = o->masses_kg[k];
        mlabel[nm] = ((k < 3u) && (o->masses_kg[k] == (k == 0u ? 4.0 : k == 1u ? 12.0 : 67.0))) ? labels[k] : "given";
        nm++;
    }
    for (uint8_t p = 0u; p < d->n_points; p++) {
        (void)snprintf(point_labels[2u * p], sizeof point_labels[0], "%s, median along the motion", d->points[p].name);
        (void)snprintf(point_labels[(2u * p) + 1u], sizeof point_labels[0], "%s, largest along the motion",
                       d->points[p].name);
        masses[nm] = res->point[p].mass_pct[4];
        mlabel[nm++] = point_labels[2u * p];
        masses[nm] = res->point[p].mass_pct[IG_AUDIT_DESIGN_N_PCT - 1u];
        mlabel[nm++] = point_labels[(2u * p) + 1u];
    }
    for (size_t k = 0u; k < nm; k++) {
        ig_audit_design_mass_answer *a = &res->mass_answer[res->n_mass_answers++];
        a->mass_kg = masses[k];
        a->label = mlabel[k];
        a->max_speed_paper_m_s = IG_AUDIT_NAN;
        a->max_speed_monitor_m_s = IG_AUDIT_NAN;
        a->max_speed_iso_m_s = IG_AUDIT_NAN;
        double v = 0.0;
        if (model_on(o, IG_AUDIT_MODEL_PAPER) && (a->mass_kg <= IG_COLLISION_MASS_MAX_KG)) {
            double m = fmax(a->mass_kg, IG_COLLISION_MASS_MIN_KG);
            if (ig_collision_max_safe_speed(&o->limits.params, IG_REGION_NASAL, IG_CONTACT_FREE, m, tol_nasal, 0.0,
                                            &v) == IG_OK) {
                a->max_speed_paper_m_s = v;
            }
            double vm = IG_AUDIT_INF;
            for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
                if (o->limits.region_guarded[r] &&
                    (ig_audit_region_speed_exact(&o->limits, IG_AUDIT_MODEL_PAPER, (ig_region)r, a->mass_kg, &v) ==
                     IG_OK)) {
                    vm = fmin(vm, v);
                }
            }
            a->max_speed_monitor_m_s = isfinite(vm) ? vm : (double)IG_AUDIT_NAN;
        } else if (model_on(o, IG_AUDIT_MODEL_PAPER)) {
            a->max_speed_paper_m_s = 0.0;
            a->max_speed_monitor_m_s = 0.0;
        }
        if (ig_iso15066_max_safe_speed_d(IG_REGION_NASAL, IG_CONTACT_FREE, a->mass_kg, &v) == IG_OK) {
            a->max_speed_iso_m_s = v;
        }
    }
    free(model);
    res->total_s = wall_s() - t0;
    return IG_OK;
}

void ig_audit_design_free(ig_audit_design_result *res)
{
    if (res == NULL) {
        return;
    }
    for (size_t p = 0u; p < IG_MAX_POINTS; p++) {
        free(res->mass_samples[p]);
        free(res->worst_samples[p]);
        free(res->speed_samples[p]);
        res->mass_samples[p] = NULL;
        res->worst_samples[p] = NULL;
        res->speed_samples[p] = NULL;
    }
    free(res->curve);
    res->curve = NULL;
}

/* ig_audit_design_report: report.md, CSV, JSON and SVG of `ig-audit design`. */
#include "host_sim/audit/ig_audit_design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host_sim/audit/ig_audit_plot.h"
#include "host_sim/audit/ig_audit_report.h"
#include "models/collision/ig_collision_cli.h"
#include "models/iso15066/ig_iso15066.h"

#define NP IG_AUDIT_DESIGN_N_PCT

static const char *region_label(int r)
{
    return (r == (int)IG_REGION_COUNT) ? "all guarded" : ig_collision_site_name((ig_region)r);
}

static bool model_on(const ig_audit_design_result *res, ig_audit_model m)
{
    return (m == IG_AUDIT_MODEL_PAPER) ? ((res->opts.models & IG_AUDIT_DESIGN_PAPER) != 0)
                                       : ((res->opts.models & IG_AUDIT_DESIGN_ISO) != 0);
}

static void reflect_cmd(FILE *f, const ig_audit_design_result *res, size_t p, const ig_audit_design_config *c)
{
    fprintf(f, "build/ig-sim reflect --robot %s --point %s --q ", res->opts.robot->name, res->robot.points[p].name);
    for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
        fprintf(f, "%s%.9g", (j > 0u) ? "," : "", c->q[j]);
    }
    fprintf(f, " --dq ");
    for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
        fprintf(f, "%s%.9g", (j > 0u) ? "," : "", c->dq[j]);
    }
    if (res->opts.payload_kg > 0.0) {
        fprintf(f, " --payload %.9g", res->opts.payload_kg);
    }
}

/* force curves of Fig. 11: nasal bone, unconstrained human */
#define FM_N 41
#define FV_N 26
#define FIG_SPEEDS IG_AUDIT_DESIGN_MAX_QUESTIONS
#define FIG_MASSES 5

static bool write_fig11(const ig_audit_design_result *res, const char *dir, char *err, size_t err_len)
{
    const ig_collision_params *P = &res->opts.limits.params;
    static double fm_mass[FM_N];
    static double fm_force[FIG_SPEEDS][FM_N];
    static double fv_speed[FV_N];
    static double fv_force[FIG_MASSES][FV_N];
    const size_t ns = res->opts.n_speeds;
    double masses[FIG_MASSES] = {4.0, 12.0, 67.0, 0.0, 0.0};
    const char *mnames[FIG_MASSES] = {"4 kg (LWR III)", "12 kg (KR3)", "67 kg (KR6)", "", ""};
    static char mlab[2][64];
    size_t nm = 3u;
    /* this robot: the first point's median and the heaviest point's largest mass */
    if (res->n_points > 0u) {
        double med = res->point[0].mass_pct[4];
        double big = 0.0;
        size_t bp = 0u;
        for (size_t p = 0u; p < res->n_points; p++) {
            if (res->point[p].mass_pct[NP - 1u] > big) {
                big = res->point[p].mass_pct[NP - 1u];
                bp = p;
            }
        }
        (void)snprintf(mlab[0], sizeof mlab[0], "%.2f kg (%s median)", med, res->point[0].name);
        (void)snprintf(mlab[1], sizeof mlab[1], "%.2f kg (%s largest)", big, res->point[bp].name);
        masses[nm] = med;
        mnames[nm++] = mlab[0];
        if (big <= IG_COLLISION_MASS_MAX_KG) {
            masses[nm] = big;
            mnames[nm++] = mlab[1];
        }
    }
    FILE *f = ig_audit_open_in(dir, "fig11_force_vs_mass.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "# nasal bone, unconstrained human: ig_collision_simulate peak force (N), model %s\n",
            IG_COLLISION_MODEL_VERSION);
    fprintf(f, "mass_kg");
    for (size_t s = 0u; s < ns; s++) {
        fprintf(f, ",force_N_at_%.2f_m_s", res->opts.speeds_m_s[s]);
    }
    fprintf(f, "\n");
    for (int i = 0; i < FM_N; i++) {
        fm_mass[i] = 0.5 * pow(400.0, (double)i / (double)(FM_N - 1)); /* 0.5 .. 200 kg */
        fprintf(f, "%.6g", fm_mass[i]);
        for (size_t s = 0u; s < ns; s++) {
            ig_injury_indices ix;
            fm_force[s][i] = (ig_collision_simulate(P, IG_REGION_NASAL, fm_mass[i], res->opts.speeds_m_s[s],
                                                    IG_CONTACT_FREE, &ix, NULL) == IG_OK)
                                 ? ix.peak_force_N
                                 : IG_AUDIT_NAN;
            fprintf(f, ",%.6g", fm_force[s][i]);
        }
        fprintf(f, "\n");
    }
    bool ok = ig_audit_close_ok(f, true);
    f = ig_audit_open_in(dir, "fig11_force_vs_speed.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "# nasal bone, unconstrained human: ig_collision_simulate peak force (N), model %s\n",
            IG_COLLISION_MODEL_VERSION);
    fprintf(f, "speed_m_s");
    for (size_t m = 0u; m < nm; m++) {
        fprintf(f, ",force_N_at_%.4g_kg", masses[m]);
    }
    fprintf(f, "\n");
    for (int i = 0; i < FV_N; i++) {
        fv_speed[i] = 0.1 * (double)i; /* 0 .. 2.5 m/s */
        fprintf(f, "%.4g", fv_speed[i]);
        for (size_t m = 0u; m < nm; m++) {
            ig_injury_indices ix;
            double mm = fmax(masses[m], IG_COLLISION_MASS_MIN_KG);
            fv_force[m][i] =
                (ig_collision_simulate(P, IG_REGION_NASAL, mm, fv_speed[i], IG_CONTACT_FREE, &ix, NULL) == IG_OK)
                    ? ix.peak_force_N
                    : IG_AUDIT_NAN;
            fprintf(f, ",%.6g", fv_force[m][i]);
        }
        fprintf(f, "\n");
    }
    ok = ig_audit_close_ok(f, ok);
    static char slab[FIG_SPEEDS][32];
    ig_audit_plot pl;
    ig_audit_plot_init(&pl, "Nasal bone, unconstrained human: peak force vs reflected mass (cf. paper Fig. 11a)",
                       "reflected mass of the robot (kg, log scale)", "peak contact force (N)", true);
    for (size_t s = 0u; s < ns; s++) {
        (void)snprintf(slab[s], sizeof slab[s], "%.2f m/s", res->opts.speeds_m_s[s]);
        (void)ig_audit_plot_add_series(&pl, fm_mass, fm_force[s], FM_N, slab[s], false, false);
    }
    const double tol = IG_TOL_NASAL_FORCE_N;
    const double u = res->opts.limits.uncertainty_factor;
    static char tl[2][64];
    (void)snprintf(tl[0], sizeof tl[0], "nasal fracture %.0f N (Table I)", tol);
    (void)snprintf(tl[1], sizeof tl[1], "%.0f N / uncertainty %.2f", tol, u);
    (void)ig_audit_plot_add_hline(&pl, tol, tl[0], false);
    (void)ig_audit_plot_add_hline(&pl, tol / u, tl[1], true);
    for (size_t m = 0u; m < nm; m++) {
        (void)ig_audit_plot_add_vline(&pl, masses[m], mnames[m], m >= 3u);
    }
    pl.caption = "data: fig11_force_vs_mass.csv (ig_collision_simulate, model " IG_COLLISION_MODEL_VERSION ")";
    char path[1024];
    ok = ig_audit_path(path, sizeof path, dir, "fig11_force_vs_mass.svg") && ig_audit_plot_write(&pl, path) && ok;
    ig_audit_plot_init(&pl, "Nasal bone, unconstrained human: peak force vs speed (cf. paper Fig. 11b)",
                       "impact speed (m/s)", "peak contact force (N)", false);
    for (size_t m = 0u; m < nm; m++) {
        (void)ig_audit_plot_add_series(&pl, fv_speed, fv_force[m], FV_N, mnames[m], m >= 3u, false);
    }
    (void)ig_audit_plot_add_hline(&pl, tol, tl[0], false);
    (void)ig_audit_plot_add_hline(&pl, tol / u, tl[1], true);
    pl.caption = "data: fig11_force_vs_speed.csv (ig_collision_simulate, model " IG_COLLISION_MODEL_VERSION ")";
    ok = ig_audit_path(path, sizeof path, dir, "fig11_force_vs_speed.svg") && ig_audit_plot_write(&pl, path) && ok;
    if (!ok) {
        (void)snprintf(err, err_len, "--out: cannot write the Fig. 11 files in %s", dir);
    }
    return ok;
}

/* allowed speed vs mass, paper curve and ISO, per guarded region */
static bool write_curve(const ig_audit_design_result *res, const char *dir, char *err, size_t err_len)
{
    const ig_audit_limits *L = &res->opts.limits;
    const size_t n = 80u;
    static double mass[80];
    static double v[IG_AUDIT_MODEL_COUNT][IG_REGION_COUNT + 1][80];
    FILE *f = ig_audit_open_in(dir, "allowed_speed_vs_mass.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "# allowed impact speed (m/s): paper = fine curve of the full collision model (grid mass at or above, "
               "limits / %.3f), iso = ISO/TS 15066 Annex A; min over guarded contact cases\n",
            L->uncertainty_factor);
    fprintf(f, "mass_kg");
    for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
        for (int r = 0; r <= (int)IG_REGION_COUNT; r++) {
            if ((r == (int)IG_REGION_COUNT) || L->region_guarded[r]) {
                fprintf(f, ",%s_%s", ig_audit_model_name((ig_audit_model)mi),
                        (r == (int)IG_REGION_COUNT) ? "all" : ig_collision_site_name((ig_region)r));
            }
        }
    }
    fprintf(f, "\n");
    for (size_t i = 0u; i < n; i++) {
        mass[i] = 0.5 * pow(1000.0, (double)i / (double)(n - 1u)); /* 0.5 .. 500 kg */
        fprintf(f, "%.6g", mass[i]);
        for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
            for (int r = 0; r <= (int)IG_REGION_COUNT; r++) {
                if ((r == (int)IG_REGION_COUNT) || L->region_guarded[r]) {
                    v[mi][r][i] = model_on(res, (ig_audit_model)mi)
                                      ? ig_audit_design_allowed(res, (ig_audit_model)mi, r, mass[i])
                                      : IG_AUDIT_NAN;
                    fprintf(f, ",%.6g", v[mi][r][i]);
                }
            }
        }
        fprintf(f, "\n");
    }
    bool ok = ig_audit_close_ok(f, true);
    static char lab[IG_AUDIT_MODEL_COUNT][IG_REGION_COUNT + 1][48];
    ig_audit_plot pl;
    ig_audit_plot_init(&pl, "Allowed impact speed vs reflected mass: paper model and ISO/TS 15066",
                       "reflected mass (kg, log scale)", "allowed speed (m/s)", true);
    for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
        if (!model_on(res, (ig_audit_model)mi)) {
            continue;
        }
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            if (L->region_guarded[r]) {
                (void)snprintf(lab[mi][r], sizeof lab[mi][r], "%s %s", ig_audit_model_name((ig_audit_model)mi),
                               region_label(r));
                (void)ig_audit_plot_add_series(&pl, mass, v[mi][r], n, lab[mi][r], mi == 1, false);
            }
        }
    }
    static char vl[IG_MAX_POINTS][48];
    for (size_t p = 0u; p < res->n_points; p++) {
        (void)snprintf(vl[p], sizeof vl[p], "%s largest", res->point[p].name);
        (void)ig_audit_plot_add_vline(&pl, res->point[p].mass_pct[NP - 1u], vl[p], true);
    }
    pl.caption = "data: allowed_speed_vs_mass.csv";
    char path[1024];
    ok = ig_audit_path(path, sizeof path, dir, "allowed_speed_vs_mass.svg") && ig_audit_plot_write(&pl, path) && ok;
    /* distribution of the reflected mass (CDF from the percentiles and a finer set) */
    f = ig_audit_open_in(dir, "mass_cdf.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    static double cdf_p[101];
    static double cdf_m[IG_MAX_POINTS][101];
    fprintf(f, "# reflected mass along the sampled motion: value at each percentile (kg)\npercentile");
    for (size_t p = 0u; p < res->n_points; p++) {
        fprintf(f, ",%s_kg", res->point[p].name);
    }
    fprintf(f, "\n");
    for (size_t p = 0u; p < res->n_points; p++) {
        size_t m = 0u;
        const uint64_t ns = res->opts.samples;
        double *t = malloc((size_t)ns * sizeof *t);
        if (t == NULL) {
            (void)fclose(f);
            return false;
        }
        for (uint64_t i = 0u; i < ns; i++) {
            if (isfinite(res->mass_samples[p][i])) {
                t[m++] = res->mass_samples[p][i];
            }
        }
        /* sort once */
        int (*cmp)(const void *, const void *) = NULL;
        (void)cmp;
        for (size_t k = 0u; k <= 100u; k++) {
            cdf_p[k] = (double)k;
        }
        if (m > 0u) {
            /* insertion-free: qsort */
            extern int ig_audit_cmp_double(const void *, const void *);
            qsort(t, m, sizeof *t, ig_audit_cmp_double);
            for (size_t k = 0u; k <= 100u; k++) {
                size_t idx = (size_t)ceil(((double)k / 100.0) * (double)(m - 1u) - 1e-12);
                cdf_m[p][k] = t[idx];
            }
        }
        free(t);
    }
    for (size_t k = 0u; k <= 100u; k++) {
        fprintf(f, "%zu", k);
        for (size_t p = 0u; p < res->n_points; p++) {
            fprintf(f, ",%.6g", cdf_m[p][k]);
        }
        fprintf(f, "\n");
    }
    ok = ig_audit_close_ok(f, ok);
    ig_audit_plot_init(&pl, "Reflected mass along the sampled motion: cumulative distribution",
                       "reflected mass (kg, log scale)", "percentile of the samples (%)", true);
    for (size_t p = 0u; p < res->n_points; p++) {
        (void)ig_audit_plot_add_series(&pl, cdf_m[p], cdf_p, 101u, res->point[p].name, false, false);
    }
    pl.y_min = 0.0;
    pl.y_max = 100.0;
    pl.caption = "data: mass_cdf.csv";
    ok = ig_audit_path(path, sizeof path, dir, "mass_cdf.svg") && ig_audit_plot_write(&pl, path) && ok;
    if (!ok) {
        (void)snprintf(err, err_len, "--out: cannot write the curve files in %s", dir);
    }
    return ok;
}

int ig_audit_cmp_double(const void *a, const void *b);
int ig_audit_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a;
    double y = *(const double *)b;
    return (x < y) ? -1 : (x > y) ? 1 : 0;
}

static void write_md(FILE *f, const void *ctx)
{
    const ig_audit_design_result *res = ctx;
    const ig_audit_design_opts *o = &res->opts;
    const ig_audit_limits *L = &o->limits;
    char b1[32], b2[32], b3[32], b4[32], b5[32], now[32];
    ig_audit_now_utc(now, sizeof now);
    fprintf(f, "# Design audit: %s\n\n", o->robot->name);
    fprintf(f, "Written by `ig-audit design` on %s. How to read it: docs/audit.md.\n\n", now);
    fprintf(f, "## Inputs\n\n");
    fprintf(f, "| input | value |\n|---|---|\n");
    fprintf(f, "| robot | `%s` (%u joints, %u monitored points) |\n", o->robot->name, (unsigned)res->robot.n_joints,
            (unsigned)res->robot.n_points);
    fprintf(f, "| description source | %s |\n", (o->robot->source != NULL) ? o->robot->source : "-");
    fprintf(f, "| tool | %s (%s, %.3f kg) |\n", (o->tool_name != NULL) ? o->tool_name : "default",
            res->robot.has_tool ? "mounted" : "none", res->robot.has_tool ? res->robot.tool.mass_kg : 0.0);
    fprintf(f, "| payload | %.3f kg point mass at the flange origin |\n", o->payload_kg);
    fprintf(f, "| models | %s |\n", (o->models == IG_AUDIT_DESIGN_BOTH) ? "paper and ISO/TS 15066"
                                     : (o->models == IG_AUDIT_DESIGN_ISO) ? "ISO/TS 15066" : "paper");
    fprintf(f, "| samples | %llu configurations (seed %llu); %llu evaluated, %llu refused by the rigid-body model |\n",
            (unsigned long long)o->samples, (unsigned long long)o->seed, (unsigned long long)res->n_ok,
            (unsigned long long)res->n_failed);
    fprintf(f, "| collision model | %s (models/collision, docs/model.md), default parameters |\n",
            IG_COLLISION_MODEL_VERSION);
    fprintf(f, "| model-uncertainty factor | %.3f (paper basis: tolerances divided by it; docs/model.md) |\n",
            L->uncertainty_factor);
    fprintf(f, "| tolerances | nasal %.0f N, larynx %.0f N, chest %.0f N and %.1f mm, frontal %.0f N "
               "(models/core/ig_body.h: paper Tables I, II, Sec. 2.3) |\n",
            L->force_limit_N[IG_REGION_NASAL], L->force_limit_N[IG_REGION_LARYNX], L->force_limit_N[IG_REGION_CHEST],
            L->deflection_limit_mm, L->force_limit_N[IG_REGION_FRONTAL]);
    fprintf(f, "| guarded regions | ");
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        if (L->region_guarded[r]) {
            fprintf(f, "%s ", ig_collision_site_name((ig_region)r));
        }
    }
    fprintf(f, "|\n| contact cases | %s%s|\n", L->contact_guarded[IG_CONTACT_FREE] ? "free " : "",
            L->contact_guarded[IG_CONTACT_CLAMPED] ? "clamped " : "");
    if (res->curve != NULL) {
        fprintf(f, "| fine curve | %zu grid masses %.4g..%.4g kg, ratio %.3f, %lu model runs |\n", res->curve->n,
                res->curve->mass_kg[0], res->curve->mass_kg[res->curve->n - 1u], res->curve->ratio, res->curve->n_sims);
    }
    fprintf(f, "| wall time | sweep %.2f s, curve %.2f s, total %.2f s (%d threads) |\n\n", res->sweep_s, res->curve_s,
            res->total_s, o->threads);
    ig_audit_report_weakened(f, &o->weakened);
    fprintf(f, "## Method\n\n");
    fprintf(f, "Each sample draws joint positions uniformly within the limits and one joint-velocity direction "
               "(Gaussian per joint scaled by its speed limit, the fastest joint at its limit); sample i depends only "
               "on (seed, i). Per monitored point, in double precision (models/rbd): the point's velocity, the "
               "reflected mass along it (paper eq. 3: 1/(u^T J M^-1 J^T u)) and the largest reflected mass over all "
               "directions. The paper model's allowed speed is read from a fine curve of the full collision model's "
               "largest safe speed against mass, at the grid mass at or above the sample's (conservative; the "
               "curve is non-increasing in mass by construction). ISO/TS 15066 uses Annex A's closed form "
               "v = F / sqrt(mu k). Percentiles take the heavier sample (nearest rank, rounded up). Details and "
               "assumptions: docs/audit.md.\n\n");
    fprintf(f, "## Results\n\n");
    fprintf(f, "### The speed the application may use everywhere\n\n");
    fprintf(f, "The lowest allowed impact speed over every sampled configuration and direction of motion, all "
               "guarded regions and contact cases:\n\n");
    fprintf(f, "| point | paper model (curve) | paper model (direct at the mass) | ISO/TS 15066 | binding mass | "
               "any direction: paper | samples beyond the model's mass range |\n|---|---|---|---|---|---|---|\n");
    for (size_t p = 0u; p < res->n_points; p++) {
        const ig_audit_design_point *pt = &res->point[p];
        fprintf(f, "| %s | %s m/s | %s m/s | %s m/s | %s kg | %s m/s | %llu |\n", pt->name,
                ig_audit_num(b1, sizeof b1, pt->v_everywhere[0][IG_REGION_COUNT], 4),
                ig_audit_num(b2, sizeof b2, pt->v_everywhere_direct[0], 4),
                ig_audit_num(b3, sizeof b3, pt->v_everywhere[1][IG_REGION_COUNT], 4),
                ig_audit_num(b4, sizeof b4, pt->mass_pct[NP - 1u], 3),
                ig_audit_num(b5, sizeof b5, pt->v_everywhere_any_dir[0][IG_REGION_COUNT], 4),
                (unsigned long long)pt->n_beyond_model);
    }
    fprintf(f, "\n**Whole arm: paper model %s m/s, ISO/TS 15066 %s m/s.** \"Direct\" re-evaluates the binding mass "
               "with ig_collision_max_safe_speed (no curve); the curve value must not exceed it. \"Any direction\" "
               "uses the largest reflected mass over all directions, which the monitor falls back to when the "
               "direction of motion is unknown; near singular directions it reaches the rigid-body cap (%.0f kg), "
               "beyond the model's range, where no speed is allowed.\n\n",
            ig_audit_num(b1, sizeof b1, res->v_everywhere[0], 4), ig_audit_num(b2, sizeof b2, res->v_everywhere[1], 4),
            1.0e4);
    fprintf(f, "### Distributions\n\nPercentiles over the samples (reflected mass along the motion, kg; allowed "
               "speed, m/s: the column \"p5\" of a speed is exceeded by 95 %% of the samples).\n\n");
    for (size_t p = 0u; p < res->n_points; p++) {
        const ig_audit_design_point *pt = &res->point[p];
        fprintf(f, "**%s**\n\n| quantity |", pt->name);
        for (size_t k = 0u; k < NP; k++) {
            fprintf(f, " p%g |", ig_audit_design_pct[k]);
        }
        fprintf(f, "\n|---|");
        for (size_t k = 0u; k < NP; k++) {
            fprintf(f, "---|");
        }
        fprintf(f, "\n| reflected mass along the motion (kg) |");
        for (size_t k = 0u; k < NP; k++) {
            fprintf(f, " %s |", ig_audit_num(b1, sizeof b1, pt->mass_pct[k], 3));
        }
        fprintf(f, "\n| largest over all directions (kg) |");
        for (size_t k = 0u; k < NP; k++) {
            fprintf(f, " %s |", ig_audit_num(b1, sizeof b1, pt->worst_mass_pct[k], 3));
        }
        fprintf(f, "\n| point speed at the sampled joint velocity (m/s) |");
        for (size_t k = 0u; k < NP; k++) {
            fprintf(f, " %s |", ig_audit_num(b1, sizeof b1, pt->speed_pct[k], 3));
        }
        for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
            if (!model_on(res, (ig_audit_model)mi)) {
                continue;
            }
            for (int r = 0; r <= (int)IG_REGION_COUNT; r++) {
                if ((r < (int)IG_REGION_COUNT) && !L->region_guarded[r]) {
                    continue;
                }
                fprintf(f, "\n| allowed speed, %s, %s (m/s) |", ig_audit_model_name((ig_audit_model)mi), region_label(r));
                for (size_t k = 0u; k < NP; k++) {
                    fprintf(f, " %s |", ig_audit_num(b1, sizeof b1, pt->v_pct[mi][r][k], 4));
                }
            }
        }
        fprintf(f, "\n\nSamples whose point speed at the sampled joint velocity (fastest joint at its limit) exceeds "
                   "their allowed speed: %llu of %llu: the monitor must limit the speed there.\n\n",
                (unsigned long long)pt->n_exceed_at_full_speed, (unsigned long long)res->n_ok);
    }
    fprintf(f, "### Worst configurations\n\nThe heaviest reflected masses along the motion (the lowest allowed "
               "speeds), each reproducible with `ig-sim reflect`%s:\n\n",
            ((o->tool_name != NULL) && (strcmp(o->tool_name, "default") != 0))
                ? " (NOTE: ig-sim reflect uses the description's own tool; this run used --tool, so its masses differ)"
                : "");
    for (size_t p = 0u; p < res->n_points; p++) {
        const ig_audit_design_point *pt = &res->point[p];
        fprintf(f, "**%s**\n\n| # | sample | reflected mass (kg) | allowed, paper (m/s) | allowed, ISO (m/s) | "
                   "reproduce |\n|---|---|---|---|---|---|\n",
                pt->name);
        for (size_t k = 0u; k < pt->n_worst; k++) {
            const ig_audit_design_config *c = &pt->worst[k];
            fprintf(f, "| %zu | %llu | %.4f | %s | %s | `", k + 1u, (unsigned long long)c->sample, c->mass_kg,
                    ig_audit_num(b1, sizeof b1,
                                 model_on(res, IG_AUDIT_MODEL_PAPER)
                                     ? ig_audit_design_allowed(res, IG_AUDIT_MODEL_PAPER, (int)IG_REGION_COUNT, c->mass_kg)
                                     : IG_AUDIT_NAN,
                                 4),
                    ig_audit_num(b2, sizeof b2,
                                 model_on(res, IG_AUDIT_MODEL_ISO)
                                     ? ig_audit_design_allowed(res, IG_AUDIT_MODEL_ISO, (int)IG_REGION_COUNT, c->mass_kg)
                                     : IG_AUDIT_NAN,
                                 4));
            reflect_cmd(f, res, p, c);
            fprintf(f, "` |\n");
        }
        fprintf(f, "\n");
    }
    fprintf(f, "### The paper's design questions (Sec. 4.4, Fig. 11)\n\n");
    fprintf(f, "\"paper\": nasal bone, unconstrained human, %.0f N, no uncertainty factor: the question as the paper "
               "poses it. \"monitor\": the configured limits above (guarded regions, both contact cases, tolerances "
               "divided by %.3f). ISO: region nasal, i.e. the ISO/TS 15066 region face, transient contact "
               "(Annex A).\n\n",
            IG_TOL_NASAL_FORCE_N, L->uncertainty_factor);
    fprintf(f, "**At a given speed, the largest reflected mass, and the payload limit**\n\n");
    fprintf(f, "| speed (m/s) | largest mass, paper (kg) | largest mass, monitor (kg) | "
               "largest mass, ISO nasal (face) (kg) | "
               "payload limit, paper (kg) | payload limit, monitor (kg) |\n|---|---|---|---|---|---|\n");
    for (size_t k = 0u; k < res->n_speed_answers; k++) {
        const ig_audit_design_speed_answer *a = &res->speed_answer[k];
        char pl1[96], pl2[96];
        if (isnan(a->payload_limit_paper_kg)) {
            (void)snprintf(pl1, sizeof pl1, "-");
        } else if (a->payload_limit_paper_kg < 0.0) {
            (void)snprintf(pl1, sizeof pl1, "none: %s exceeds without payload", a->payload_point_paper);
        } else {
            (void)snprintf(pl1, sizeof pl1, "%.2f (binding: %s)", a->payload_limit_paper_kg, a->payload_point_paper);
        }
        if (isnan(a->payload_limit_monitor_kg)) {
            (void)snprintf(pl2, sizeof pl2, "-");
        } else if (a->payload_limit_monitor_kg < 0.0) {
            (void)snprintf(pl2, sizeof pl2, "none: %s exceeds without payload", a->payload_point_monitor);
        } else {
            (void)snprintf(pl2, sizeof pl2, "%.2f (binding: %s)", a->payload_limit_monitor_kg,
                           a->payload_point_monitor);
        }
        fprintf(f, "| %.2f | %s%s | %s | %s | %s | %s |\n", a->speed_m_s,
                ig_audit_num(b1, sizeof b1, a->max_mass_paper_kg, 3),
                (a->max_mass_paper_kg >= IG_COLLISION_MASS_MAX_KG) ? " (the model's whole range)" : "",
                ig_audit_num(b2, sizeof b2, a->max_mass_monitor_kg, 3), ig_audit_num(b3, sizeof b3, a->max_mass_iso_kg, 3),
                pl1, pl2);
    }
    fprintf(f, "\nPayload limits: additional point mass at the flange on top of the input payload, the largest value "
               "of a grid (0.1 kg steps to 2 kg, 0.25 kg to 10 kg, 1 kg beyond) at which every point's largest "
               "reflected mass along the motion over the first %u samples stays within the speed's mass bound.\n\n",
            IG_AUDIT_DESIGN_PAYLOAD_SUBSET);
    fprintf(f, "**At a given reflected mass, the largest speed**\n\n| mass (kg) | what | largest speed, paper (m/s) | "
               "largest speed, monitor (m/s) | largest speed, ISO nasal (face) (m/s) |\n|---|---|---|---|---|\n");
    for (size_t k = 0u; k < res->n_mass_answers; k++) {
        const ig_audit_design_mass_answer *a = &res->mass_answer[k];
        fprintf(f, "| %.3f | %s | %s | %s | %s |\n", a->mass_kg, a->label,
                ig_audit_num(b1, sizeof b1, a->max_speed_paper_m_s, 4),
                ig_audit_num(b2, sizeof b2, a->max_speed_monitor_m_s, 4),
                ig_audit_num(b3, sizeof b3, a->max_speed_iso_m_s, 4));
    }
    fprintf(f, "\n### Paper model and ISO/TS 15066 side by side\n\n| point | region | everywhere, paper (m/s) | "
               "everywhere, ISO (m/s) | median, paper (m/s) | median, ISO (m/s) |\n|---|---|---|---|---|---|\n");
    for (size_t p = 0u; p < res->n_points; p++) {
        const ig_audit_design_point *pt = &res->point[p];
        for (int r = 0; r <= (int)IG_REGION_COUNT; r++) {
            if ((r < (int)IG_REGION_COUNT) && !L->region_guarded[r]) {
                continue;
            }
            fprintf(f, "| %s | %s | %s | %s | %s | %s |\n", pt->name, region_label(r),
                    ig_audit_num(b1, sizeof b1, pt->v_everywhere[0][r], 4),
                    ig_audit_num(b2, sizeof b2, pt->v_everywhere[1][r], 4),
                    ig_audit_num(b3, sizeof b3, pt->v_pct[0][r][4], 4), ig_audit_num(b4, sizeof b4, pt->v_pct[1][r][4], 4));
        }
    }
    fprintf(f, "\n## Figures\n\n");
    fprintf(f, "- `fig11_force_vs_mass.svg`: peak force on the nasal bone (unconstrained human) against reflected "
               "mass at the question speeds, tolerance and tolerance/uncertainty drawn (cf. the paper's Fig. 11a). "
               "Source: `fig11_force_vs_mass.csv`, ig_collision_simulate.\n");
    fprintf(f, "- `fig11_force_vs_speed.svg`: the same against speed for 4, 12, 67 kg and this robot's masses (cf. "
               "Fig. 11b). Source: `fig11_force_vs_speed.csv`.\n");
    fprintf(f, "- `allowed_speed_vs_mass.svg`: allowed speed per guarded region, paper curve and ISO. Source: "
               "`allowed_speed_vs_mass.csv`.\n");
    fprintf(f, "- `mass_cdf.svg`: distribution of the reflected mass along the motion per point. Source: "
               "`mass_cdf.csv`.\n\n");
    fprintf(f, "Data: `results.json` (everything above), `distribution.csv` (percentiles), `worst.csv` (worst "
               "configurations), `curve.csv` (the fine curve of the paper model).\n\n");
    fprintf(f, "## Findings\n\n");
    if (model_on(res, IG_AUDIT_MODEL_PAPER)) {
        fprintf(f, "- With the configured limits the paper model allows at most **%s m/s** everywhere for this arm "
                   "(binding point: the one with the lowest value in the first table).\n",
                ig_audit_num(b1, sizeof b1, res->v_everywhere[0], 4));
    }
    if (model_on(res, IG_AUDIT_MODEL_ISO)) {
        fprintf(f, "- ISO/TS 15066 Annex A allows at most **%s m/s** everywhere.\n",
                ig_audit_num(b1, sizeof b1, res->v_everywhere[1], 4));
    }
    for (size_t p = 0u; p < res->n_points; p++) {
        const ig_audit_design_point *pt = &res->point[p];
        if (pt->n_beyond_model > 0u) {
            fprintf(f, "- %s: %llu samples have a reflected mass along the motion above the model's range (%.0f kg): "
                       "no speed is allowed there.\n",
                    pt->name, (unsigned long long)pt->n_beyond_model, IG_COLLISION_MASS_MAX_KG);
        }
        if (isfinite(pt->v_everywhere_direct[0]) && isfinite(pt->v_everywhere[0][IG_REGION_COUNT]) &&
            (pt->v_everywhere[0][IG_REGION_COUNT] > pt->v_everywhere_direct[0] + IG_AUDIT_SPEED_TOL_M_S)) {
            fprintf(f, "- %s: CHECK FAILED: the curve value exceeds the direct model value.\n", pt->name);
        }
    }
    if (res->n_failed > 0u) {
        fprintf(f, "- %llu samples were refused by the rigid-body model (not positive definite): a description "
                   "problem to investigate.\n",
                (unsigned long long)res->n_failed);
    }
    fprintf(f, "- The sample is random: a configuration worse than the worst listed may exist between samples. "
               "The everywhere speed is an estimate from %llu samples, not a bound.\n",
            (unsigned long long)res->n_ok);
}

static void json_pcts(FILE *f, const double *x)
{
    fputc('[', f);
    for (size_t k = 0u; k < NP; k++) {
        if (k > 0u) {
            fputc(',', f);
        }
        ig_audit_json_num(f, x[k]);
    }
    fputc(']', f);
}

static void write_json(FILE *f, const void *ctx)
{
    const ig_audit_design_result *res = ctx;
    const ig_audit_design_opts *o = &res->opts;
    fprintf(f, "{\n  \"audit\": \"design\",\n  \"robot\": ");
    ig_audit_json_str(f, o->robot->name);
    fprintf(f, ",\n  \"tool\": ");
    ig_audit_json_str(f, (o->tool_name != NULL) ? o->tool_name : "default");
    fprintf(f, ",\n  \"payload_kg\": ");
    ig_audit_json_num(f, o->payload_kg);
    fprintf(f, ",\n  \"samples\": %llu,\n  \"seed\": %llu,\n  \"evaluated\": %llu,\n  \"refused\": %llu,\n",
            (unsigned long long)o->samples, (unsigned long long)o->seed, (unsigned long long)res->n_ok,
            (unsigned long long)res->n_failed);
    fprintf(f, "  \"model_version\": ");
    ig_audit_json_str(f, IG_COLLISION_MODEL_VERSION);
    fprintf(f, ",\n  \"uncertainty_factor\": ");
    ig_audit_json_num(f, o->limits.uncertainty_factor);
    fprintf(f, ",\n  \"percentiles\": ");
    json_pcts(f, ig_audit_design_pct);
    fprintf(f, ",\n  \"v_everywhere_m_s\": {\"paper\": ");
    ig_audit_json_num(f, res->v_everywhere[0]);
    ig_audit_json_key_num(f, "iso", res->v_everywhere[1]);
    fprintf(f, "},\n  \"points\": [\n");
    for (size_t p = 0u; p < res->n_points; p++) {
        const ig_audit_design_point *pt = &res->point[p];
        fprintf(f, "    {\"name\": ");
        ig_audit_json_str(f, pt->name);
        fprintf(f, ", \"mass_kg\": ");
        json_pcts(f, pt->mass_pct);
        fprintf(f, ", \"worst_direction_mass_kg\": ");
        json_pcts(f, pt->worst_mass_pct);
        fprintf(f, ", \"speed_m_s\": ");
        json_pcts(f, pt->speed_pct);
        for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
            fprintf(f, ",\n     \"allowed_%s_m_s\": {", ig_audit_model_name((ig_audit_model)mi));
            bool first = true;
            for (int r = 0; r <= (int)IG_REGION_COUNT; r++) {
                if ((r < (int)IG_REGION_COUNT) && !o->limits.region_guarded[r]) {
                    continue;
                }
                fprintf(f, "%s\"%s\": ", first ? "" : ", ", (r == (int)IG_REGION_COUNT) ? "all" : region_label(r));
                json_pcts(f, pt->v_pct[mi][r]);
                first = false;
            }
            fprintf(f, "}, \"v_everywhere_%s_m_s\": ", ig_audit_model_name((ig_audit_model)mi));
            ig_audit_json_num(f, pt->v_everywhere[mi][IG_REGION_COUNT]);
            fprintf(f, ", \"v_everywhere_any_direction_%s_m_s\": ", ig_audit_model_name((ig_audit_model)mi));
            ig_audit_json_num(f, pt->v_everywhere_any_dir[mi][IG_REGION_COUNT]);
            fprintf(f, ", \"v_everywhere_direct_%s_m_s\": ", ig_audit_model_name((ig_audit_model)mi));
            ig_audit_json_num(f, pt->v_everywhere_direct[mi]);
        }
        fprintf(f, ",\n     \"samples_beyond_model\": %llu, \"samples_exceeding_at_full_speed\": %llu, \"worst\": [",
                (unsigned long long)pt->n_beyond_model, (unsigned long long)pt->n_exceed_at_full_speed);
        for (size_t k = 0u; k < pt->n_worst; k++) {
            const ig_audit_design_config *c = &pt->worst[k];
            fprintf(f, "%s\n       {\"sample\": %llu, \"mass_kg\": ", (k > 0u) ? "," : "", (unsigned long long)c->sample);
            ig_audit_json_num(f, c->mass_kg);
            ig_audit_json_key_num(f, "speed_m_s", c->speed_m_s);
            fprintf(f, ", \"q\": [");
            for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
                fprintf(f, "%s%.9g", (j > 0u) ? ", " : "", c->q[j]);
            }
            fprintf(f, "], \"dq\": [");
            for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
                fprintf(f, "%s%.9g", (j > 0u) ? ", " : "", c->dq[j]);
            }
            fprintf(f, "]}");
        }
        fprintf(f, "]}%s\n", ((p + 1u) < res->n_points) ? "," : "");
    }
    fprintf(f, "  ],\n  \"speed_questions\": [");
    for (size_t k = 0u; k < res->n_speed_answers; k++) {
        const ig_audit_design_speed_answer *a = &res->speed_answer[k];
        fprintf(f, "%s\n    {\"speed_m_s\": ", (k > 0u) ? "," : "");
        ig_audit_json_num(f, a->speed_m_s);
        ig_audit_json_key_num(f, "max_mass_paper_kg", a->max_mass_paper_kg);
        ig_audit_json_key_num(f, "max_mass_monitor_kg", a->max_mass_monitor_kg);
        ig_audit_json_key_num(f, "max_mass_iso_face_kg", a->max_mass_iso_kg);
        ig_audit_json_key_num(f, "payload_limit_paper_kg", a->payload_limit_paper_kg);
        ig_audit_json_key_num(f, "payload_limit_monitor_kg", a->payload_limit_monitor_kg);
        fprintf(f, "}");
    }
    fprintf(f, "\n  ],\n  \"mass_questions\": [");
    for (size_t k = 0u; k < res->n_mass_answers; k++) {
        const ig_audit_design_mass_answer *a = &res->mass_answer[k];
        fprintf(f, "%s\n    {\"mass_kg\": ", (k > 0u) ? "," : "");
        ig_audit_json_num(f, a->mass_kg);
        ig_audit_json_key_str(f, "label", a->label);
        ig_audit_json_key_num(f, "max_speed_paper_m_s", a->max_speed_paper_m_s);
        ig_audit_json_key_num(f, "max_speed_monitor_m_s", a->max_speed_monitor_m_s);
        ig_audit_json_key_num(f, "max_speed_iso_face_m_s", a->max_speed_iso_m_s);
        fprintf(f, "}");
    }
    fprintf(f, "\n  ],\n  \"wall_time_s\": {\"sweep\": %.3f, \"curve\": %.3f, \"total\": %.3f}\n}\n", res->sweep_s,
            res->curve_s, res->total_s);
}

bool ig_audit_design_write_report(const ig_audit_design_result *res, const char *dir, char *err, size_t err_len)
{
    if (!ig_audit_mkdir(dir, err, err_len)) {
        return false;
    }
    bool ok = true;
    if (!ig_audit_write_file(dir, "report.md", write_md, res, &ok, err, err_len) ||
        !ig_audit_write_file(dir, "results.json", write_json, res, &ok, err, err_len)) {
        return false;
    }
    FILE *f = ig_audit_open_in(dir, "distribution.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "point,quantity,region,model");
    for (size_t k = 0u; k < NP; k++) {
        fprintf(f, ",p%g", ig_audit_design_pct[k]);
    }
    fprintf(f, "\n");
    for (size_t p = 0u; p < res->n_points; p++) {
        const ig_audit_design_point *pt = &res->point[p];
        const double *rows[3] = {pt->mass_pct, pt->worst_mass_pct, pt->speed_pct};
        const char *names[3] = {"mass_along_motion_kg", "mass_worst_direction_kg", "point_speed_m_s"};
        for (int r = 0; r < 3; r++) {
            fprintf(f, "%s,%s,,", pt->name, names[r]);
            for (size_t k = 0u; k < NP; k++) {
                fprintf(f, ",%.9g", rows[r][k]);
            }
            fprintf(f, "\n");
        }
        for (int mi = 0; mi < (int)IG_AUDIT_MODEL_COUNT; mi++) {
            for (int r = 0; r <= (int)IG_REGION_COUNT; r++) {
                if (!model_on(res, (ig_audit_model)mi) ||
                    ((r < (int)IG_REGION_COUNT) && !res->opts.limits.region_guarded[r])) {
                    continue;
                }
                fprintf(f, "%s,allowed_speed_m_s,%s,%s", pt->name, (r == (int)IG_REGION_COUNT) ? "all" : region_label(r),
                        ig_audit_model_name((ig_audit_model)mi));
                for (size_t k = 0u; k < NP; k++) {
                    fprintf(f, ",%.9g", pt->v_pct[mi][r][k]);
                }
                fprintf(f, "\n");
            }
        }
    }
    ok = ig_audit_close_ok(f, ok);
    f = ig_audit_open_in(dir, "worst.csv", err, err_len);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "point,list,rank,sample,mass_kg,speed_m_s,dir_x,dir_y,dir_z");
    for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
        fprintf(f, ",q%u", (unsigned)j + 1u);
    }
    for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
        fprintf(f, ",dq%u", (unsigned)j + 1u);
    }
    fprintf(f, "\n");
    for (size_t p = 0u; p < res->n_points; p++) {
        for (int l = 0; l < 2; l++) {
            const ig_audit_design_point *pt = &res->point[p];
            const ig_audit_design_config *list = (l == 0) ? pt->worst : pt->worst_any;
            size_t nl = (l == 0) ? pt->n_worst : pt->n_worst_any;
            for (size_t k = 0u; k < nl; k++) {
                const ig_audit_design_config *c = &list[k];
                fprintf(f, "%s,%s,%zu,%llu,%.9g,%.9g,%.6f,%.6f,%.6f", pt->name,
                        (l == 0) ? "along_motion" : "any_direction", k + 1u, (unsigned long long)c->sample, c->mass_kg,
                        c->speed_m_s, c->dir[0], c->dir[1], c->dir[2]);
                for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
                    fprintf(f, ",%.9g", c->q[j]);
                }
                for (uint8_t j = 0u; j < res->robot.n_joints; j++) {
                    fprintf(f, ",%.9g", c->dq[j]);
                }
                fprintf(f, "\n");
            }
        }
    }
    ok = ig_audit_close_ok(f, ok);
    if (res->curve != NULL) {
        f = ig_audit_open_in(dir, "curve.csv", err, err_len);
        if (f == NULL) {
            return false;
        }
        fprintf(f, "# the fine curve: full collision model (%s), largest safe speed (m/s) per grid mass, limits / "
                   "%.3f; raw = search result, mono = running minimum (what lookups use)\nmass_kg",
                IG_COLLISION_MODEL_VERSION, res->opts.limits.uncertainty_factor);
        for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
            if (res->curve->built[r]) {
                for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
                    fprintf(f, ",%s_%s_raw,%s_%s_mono", ig_collision_site_name((ig_region)r), c ? "clamped" : "free",
                            ig_collision_site_name((ig_region)r), c ? "clamped" : "free");
                }
            }
        }
        fprintf(f, "\n");
        for (size_t i = 0u; i < res->curve->n; i++) {
            fprintf(f, "%.9g", res->curve->mass_kg[i]);
            for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
                if (res->curve->built[r]) {
                    for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
                        fprintf(f, ",%.6f,%.6f", res->curve->v_raw[r][c][i], res->curve->v_mono[r][c][i]);
                    }
                }
            }
            fprintf(f, "\n");
        }
        ok = ig_audit_close_ok(f, ok);
    }
    if (!ok) {
        (void)snprintf(err, err_len, "--out: write error in %s", dir);
        return false;
    }
    if (!write_curve(res, dir, err, err_len)) {
        return false;
    }
    if (model_on(res, IG_AUDIT_MODEL_PAPER) && !write_fig11(res, dir, err, err_len)) {
        return false;
    }
    return true;
}

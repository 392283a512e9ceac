/* ig-sim validate: every published cell of the paper (Tables III, V, VII,
 * X), the outside check of the withheld Tables VIII and IX, and the
 * statements of Sec. 4.3-4.4, each with the model's value, the ratio, the
 * stated-accuracy verdict and, for the peak forces, F_model x U against
 * spread x F_paper (models/collision/ig_paper_cells.h). Exit 1 when a
 * covering condition fails (a force cell or a stated exceedance), 2 for bad
 * arguments, else 0. --hypothesis runs the same on a documented change of
 * the model's parameters (docs/model.md, "Hypotheses for the shortfall"). */
#include "host_sim/ig_sim/ig_sim_cmds.h"

#include "host_sim/common/ig_cli_args.h"

#include "models/collision/ig_collision.h"
#include "models/collision/ig_paper_cells.h"
#include "models/core/ig_model_uncertainty.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI_ 3.14159265358979323846

typedef struct {
    const char *name;
    const char *what;
} hypothesis;

/* The parameter changes tested in docs/model.md. Each is a reading the
 * paper leaves open or a law the issue names, never a fitted value. */
static const hypothesis k_hyps[] = {
    {"none", "the model's defaults"},
    {"hunt-crossley", "contact k delta (1 + 0.75 s/m delta'): Hunt-Crossley-like, restitution 0.5 at 1 m/s"},
    {"tilt-20", "nasal and laryngeal contact normals 20 deg below the horizontal (as the forehead's)"},
    {"neck-damping-deg", "neck damping 0.22 / 0.19 read as Nm.s/deg (x57.3), eq. 4 as printed"},
    {"no-brake", "stop category 0 without a brake: drive off at detection, robot coasts"},
    {"brake-2.5", "brake 2.5 m/s^2 instead of 5"},
    {"detect-340N", "contact detected at 340 N (not 10 N), then the 15 ms delay"},
    {"detect-delay-50ms", "detection delay 50 ms (not 15 ms): the drive pushes longer"},
    {"drive-2hz", "drive bandwidth 2 Hz (not 5)"},
    {"drive-10hz", "drive bandwidth 10 Hz (not 5)"},
    {"stiffness-x2", "nasal and laryngeal stiffness doubled (a check of the ratio's shape only)"},
};

static bool apply_hypothesis(const char *name, ig_collision_params *p)
{
    ig_collision_params_default(p);
    if (strcmp(name, "none") == 0) {
        return true;
    }
    if (strcmp(name, "hunt-crossley") == 0) {
        /* lambda = 3 (1 - e) / (2 v_in) (Hunt-Crossley / Lankarani-Nikravesh form), e = 0.5, v_in = 1 m/s */
        p->contact_hc_damping_s_m = 0.75;
    } else if (strcmp(name, "tilt-20") == 0) {
        p->site[IG_REGION_NASAL].normal_tilt_deg = 20.0;
        p->site[IG_REGION_LARYNX].normal_tilt_deg = 20.0;
    } else if (strcmp(name, "neck-damping-deg") == 0) {
        p->neck_c_flexion_Nms_rad *= 180.0 / PI_;
        p->neck_c_extension_Nms_rad *= 180.0 / PI_;
    } else if (strcmp(name, "no-brake") == 0) {
        p->brake_decel_m_s2 = 0.0;
    } else if (strcmp(name, "brake-2.5") == 0) {
        p->brake_decel_m_s2 = 2.5;
    } else if (strcmp(name, "detect-340N") == 0) {
        p->detect_force_N = 340.0;
    } else if (strcmp(name, "detect-delay-50ms") == 0) {
        p->detect_delay_s = 0.050;
    } else if (strcmp(name, "drive-2hz") == 0) {
        p->drive_bandwidth_rad_s = 2.0 * PI_ * 2.0;
    } else if (strcmp(name, "drive-10hz") == 0) {
        p->drive_bandwidth_rad_s = 2.0 * PI_ * 10.0;
    } else if (strcmp(name, "stiffness-x2") == 0) {
        p->site[IG_REGION_NASAL].stiffness_N_m *= 2.0;
        p->site[IG_REGION_LARYNX].stiffness_N_m *= 2.0;
    } else {
        return false;
    }
    return true;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: ig-sim validate [--uncertainty U] [--spread S] [--hypothesis NAME] [--summary]\n"
               "  every published cell of the paper (Tables III, V, VII, X), the withheld Tables VIII/IX\n"
               "  (outside check of issue 13) and the Sec. 4.3-4.4 statements, with F_model x U against\n"
               "  S x F_paper; exit 1 if any covering condition fails.\n"
               "  --uncertainty U  factor, 1..100 (default %.2f, models/core/ig_model_uncertainty.h)\n"
               "  --spread S       crash-test/simulation spread, 1..100 (default %.3f, Table V 0.2 m/s)\n"
               "  --summary        one line per table, quantity and case: ratio range\n"
               "  --hypothesis NAME  run on changed parameters (docs/model.md):\n",
            (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT, IG_PAPER_SPREAD);
    for (size_t i = 0; i < sizeof k_hyps / sizeof k_hyps[0]; i++) {
        fprintf(f, "    %-18s %s\n", k_hyps[i].name, k_hyps[i].what);
    }
}

static bool parse_factor(const char *s, double *out)
{
    return ig_args_decimal(s, 1.0, 100.0, out); /* decimal only (host_sim/common/ig_cli_args.h) */
}

static const char *case_name(ig_contact_case c)
{
    return (c == IG_CONTACT_FREE) ? "free" : "clamped";
}

/* Group summary: one line per (table, quantity, case) with the ratio range. */
typedef struct {
    const char *table;
    ig_paper_quantity q;
    ig_contact_case c;
    double lo, hi;
    int n;
} group;

static void group_add(group *g, int *ng, int cap, const ig_paper_cell *cell, double ratio)
{
    for (int i = 0; i < *ng; i++) {
        if ((strcmp(g[i].table, cell->table) == 0) && (g[i].q == cell->q) && (g[i].c == cell->contact)) {
            g[i].lo = fmin(g[i].lo, ratio);
            g[i].hi = fmax(g[i].hi, ratio);
            g[i].n++;
            return;
        }
    }
    if (*ng < cap) {
        g[*ng] = (group){cell->table, cell->q, cell->contact, ratio, ratio, 1};
        (*ng)++;
    }
}

/* Returns the number of uncovered force cells, or -1 on a model error. */
static int run_cells(const ig_collision_params *p, double u, double s, bool summary, double need[IG_REGION_COUNT][2])
{
    const ig_paper_cell *cells = NULL;
    size_t n = ig_paper_cells(&cells);
    group g[64];
    int ng = 0;
    int uncovered = 0, accurate = 0, listed = 0, unlisted = 0, stale = 0;
    if (!summary) {
        printf("%-5s %-7s %-7s %6s %4s  %-15s %10s %10s %6s  %-9s %s\n", "table", "site", "case", "kg", "m/s",
               "quantity", "paper", "model", "ratio", "accuracy", "F x U / (S x F_paper)");
    }
    for (size_t i = 0; i < n; i++) {
        const ig_paper_cell *c = &cells[i];
        ig_paper_eval e;
        ig_status st = ig_paper_cell_evaluate(p, c, u, s, &e);
        if (st != IG_OK) {
            fprintf(stderr, "ig-sim validate: table %s %s %.1f m/s: %s\n", c->table, ig_collision_site_name(c->site),
                    c->speed_m_s,
                    (st == IG_E_CONFIG) ? "withheld-table check made on another model version: re-derive it"
                                        : "simulation failed");
            return -1;
        }
        const char *acc = "withheld";
        if (!c->withheld) {
            if (e.accurate && (c->disagreement != NULL)) {
                acc = "stale";
                stale++;
            } else if (e.accurate) {
                acc = "ok";
                accurate++;
            } else if (c->disagreement != NULL) {
                acc = "listed";
                listed++;
            } else {
                acc = "OUTSIDE";
                unlisted++;
            }
        }
        if (e.is_force) {
            need[c->site][c->contact] = fmax(need[c->site][c->contact], s * e.paper / e.model);
            uncovered += e.covers ? 0 : 1;
        }
        group_add(g, &ng, 64, c, e.ratio);
        if (summary) {
            continue;
        }
        char cover[48] = "";
        if (e.is_force) {
            (void)snprintf(cover, sizeof cover, "%.3f %s", e.covered, e.covers ? "covers" : "NOT COVERED");
        }
        printf("%-5s %-7s %-7s %6.2f %4.1f  %-15s %10.4g%s %10.4g %6.3f  %-9s %s\n", c->table,
               ig_collision_site_name(c->site), case_name(c->contact), c->mass_kg, c->speed_m_s,
               ig_paper_quantity_name(c->q), e.paper, c->withheld ? "*" : " ", e.model, e.ratio, acc, cover);
    }
    if (summary) {
        for (int i = 0; i < ng; i++) {
            printf("%-5s %-15s %-7s ratio %.3f-%.3f (%d cells)\n", g[i].table, ig_paper_quantity_name(g[i].q),
                   case_name(g[i].c), g[i].lo, g[i].hi, g[i].n);
        }
    } else {
        printf("* implied by the outside check of the withheld tables (issue 13): the default model's value over "
               "the group's smallest ratio\n");
    }
    printf("accuracy (docs/model.md, +-%.0f %% + half a printed digit): %d within, %d listed disagreements, "
           "%d outside and not listed, %d listed but within (stale)\n",
           100.0 * IG_PAPER_ACCURACY_REL, accurate, listed, unlisted, stale);
    return uncovered;
}

static int run_statements(const ig_collision_params *p, double u)
{
    const ig_paper_statement *st = NULL;
    size_t n = ig_paper_statements(&st);
    int failed = 0;
    for (size_t i = 0; i < n; i++) {
        double v = 0.0;
        bool holds = false, covers = false;
        if (ig_paper_statement_evaluate(p, &st[i], u, &v, &holds, &covers) != IG_OK) {
            return -1;
        }
        printf("Sec. %-11s %s\n    model %.4g (limit %.4g): %s%s\n", st[i].where, st[i].text, v, st[i].limit,
               holds ? "holds" : "does not hold",
               st[i].above ? (covers ? "; x U exceeds it: covers" : "; x U does not exceed it: NOT COVERED") : "");
        failed += covers ? 0 : 1;
    }
    return failed;
}

int ig_sim_cmd_validate(int argc, char **argv)
{
    double u = (double)IG_MODEL_UNCERTAINTY_FACTOR_DEFAULT;
    double s = IG_PAPER_SPREAD;
    const char *hyp = "none";
    bool summary = false;
    char err[256];
    if (!ig_args_check_repeats(argc, argv, 1, "ig-sim validate", NULL, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--summary") == 0) {
            summary = true;
        } else if ((strcmp(a, "--uncertainty") == 0) && (i + 1 < argc)) {
            if (!parse_factor(argv[++i], &u)) {
                fprintf(stderr, "ig-sim validate: --uncertainty '%s': a number in [1, 100]\n", argv[i]);
                return 2;
            }
        } else if ((strcmp(a, "--spread") == 0) && (i + 1 < argc)) {
            if (!parse_factor(argv[++i], &s)) {
                fprintf(stderr, "ig-sim validate: --spread '%s': a number in [1, 100]\n", argv[i]);
                return 2;
            }
        } else if ((strcmp(a, "--hypothesis") == 0) && (i + 1 < argc)) {
            hyp = argv[++i];
        } else {
            fprintf(stderr, "ig-sim validate: unknown or incomplete argument '%s' (accepted: --uncertainty U, "
                            "--spread S, --hypothesis NAME, --summary, --help)\n",
                    a);
            return 2;
        }
    }
    ig_collision_params p;
    if (!apply_hypothesis(hyp, &p)) {
        fprintf(stderr, "ig-sim validate: --hypothesis '%s': unknown (ig-sim validate --help lists them)\n", hyp);
        return 2;
    }
    printf("ig-sim validate: model %s, hypothesis %s, U = %.3f, spread S = %.3f\n", IG_COLLISION_MODEL_VERSION, hyp,
           u, s);
    double need[IG_REGION_COUNT][2] = {{0.0}};
    int unc = run_cells(&p, u, s, summary, need);
    int stf = (unc < 0) ? -1 : run_statements(&p, u);
    if ((unc < 0) || (stf < 0)) {
        return 2;
    }
    double worst = 0.0;
    printf("U each region and case needs (S x F_paper / F_model, largest over its force cells):\n");
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        printf("  %-8s free %.3f  clamped %.3f\n", ig_collision_site_name((ig_region)r), need[r][0], need[r][1]);
        worst = fmax(worst, fmax(need[r][0], need[r][1]));
    }
    printf("result: U = %.3f %s the largest need %.3f; %d force cell(s) not covered, %d stated exceedance(s) not "
           "covered\n",
           u, (u >= worst) ? "covers" : "does NOT cover", worst, unc, stf);
    return ((unc > 0) || (stf > 0)) ? 1 : 0;
}

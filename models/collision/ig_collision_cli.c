/* CLI helpers for ig-sim collide / table; contracts in ig_collision_cli.h. */
#include "models/collision/ig_collision_cli.h"

#include "host_sim/common/ig_cli_args.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

bool ig_collision_cli_part(const char *s, ig_region *out, bool *old_spelling)
{
    if (s == NULL) {
        return false;
    }
    ig_region r = ig_region_parse(s);
    bool old = false;
    if (r == IG_REGION_COUNT) {
        r = ig_region_parse_old_spelling(s);
        old = true;
    }
    if (r == IG_REGION_COUNT) {
        return false;
    }
    *out = r;
    if (old_spelling != NULL) {
        *old_spelling = old;
    }
    return true;
}

bool ig_collision_cli_number(const char *s, double lo, double hi, double *out)
{
    return ig_args_decimal(s, lo, hi, out); /* decimal only: "0x10" is not 16 kg */
}

bool ig_collision_cli_parse(int argc, char **argv, bool table_mode, ig_collision_cli_opts *o, char *err,
                            size_t err_len)
{
    memset(o, 0, sizeof *o);
    if (table_mode) {
        o->mass_kg = 67.0; /* KUKA KR6 stretched out along x (paper Sec. 4.1) */
        o->have_mass = true;
    }
    const char *cmd = (argc > 0) ? argv[0] : "?";
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        if ((strcmp(a, "--help") == 0) || (strcmp(a, "-h") == 0)) {
            o->help = true;
        } else if (strcmp(a, "--json") == 0) {
            o->json = true;
        } else if (!table_mode && (strcmp(a, "--constrained") == 0)) {
            o->constrained = true;
        } else if (strcmp(a, "--part") == 0) {
            bool old = false;
            if (!ig_collision_cli_part(val, &o->part, &old)) {
                snprintf(err, err_len, "ig-sim %s: --part: expected one of frontal, nasal, larynx, chest, got '%s'",
                         cmd, val ? val : "(missing)");
                return false;
            }
            if (old) { /* scripts written before the one vocabulary keep working */
                fprintf(stderr, "ig-sim %s: note: --part %s is the old name of --part %s; please use %s\n", cmd, val,
                        ig_region_name((int32_t)o->part), ig_region_name((int32_t)o->part));
            }
            o->have_part = true;
            i++;
        } else if (strcmp(a, "--mass") == 0) {
            if (!ig_collision_cli_number(val, IG_COLLISION_MASS_MIN_KG, IG_COLLISION_MASS_MAX_KG, &o->mass_kg)) {
                snprintf(err, err_len, "ig-sim %s: --mass: expected a reflected mass in [%g, %g] kg, got '%s'", cmd,
                         IG_COLLISION_MASS_MIN_KG, IG_COLLISION_MASS_MAX_KG, val ? val : "(missing)");
                return false;
            }
            o->have_mass = true;
            i++;
        } else if (!table_mode && (strcmp(a, "--speed") == 0)) {
            if (!ig_collision_cli_number(val, 0.0, IG_COLLISION_SPEED_MAX_M_S, &o->speed_m_s)) {
                snprintf(err, err_len, "ig-sim %s: --speed: expected a speed in [0, %g] m/s, got '%s'", cmd,
                         IG_COLLISION_SPEED_MAX_M_S, val ? val : "(missing)");
                return false;
            }
            o->have_speed = true;
            i++;
        } else if (!table_mode && ((strcmp(a, "--trace") == 0) || (strcmp(a, "--svg") == 0))) {
            if ((val == NULL) || (val[0] == '\0') || (val[0] == '-')) {
                snprintf(err, err_len, "ig-sim %s: %s: expected an output file name, got '%s'", cmd, a,
                         val ? val : "(missing)");
                return false;
            }
            if (a[2] == 't') {
                o->trace_path = val;
            } else {
                o->svg_path = val;
            }
            i++;
        } else {
            snprintf(err, err_len,
                     table_mode ? "ig-sim %s: unknown argument '%s' (accepted: --part P, --mass KG, --json)"
                                : "ig-sim %s: unknown argument '%s' (accepted: --part P, --mass KG, --speed M_S, "
                                  "--constrained, --json, --trace FILE, --svg FILE)",
                     cmd, a);
            return false;
        }
    }
    if (o->help) {
        return true;
    }
    if (!o->have_part) {
        snprintf(err, err_len, "ig-sim %s: --part: required, one of frontal, nasal, larynx, chest", cmd);
        return false;
    }
    if (!o->have_mass) {
        snprintf(err, err_len, "ig-sim %s: --mass: required, a reflected mass in [%g, %g] kg", cmd,
                 IG_COLLISION_MASS_MIN_KG, IG_COLLISION_MASS_MAX_KG);
        return false;
    }
    if (!table_mode && !o->have_speed) {
        snprintf(err, err_len, "ig-sim %s: --speed: required, a speed in [0, %g] m/s", cmd,
                 IG_COLLISION_SPEED_MAX_M_S);
        return false;
    }
    if ((o->trace_path != NULL) && (o->svg_path != NULL) && (strcmp(o->trace_path, o->svg_path) == 0)) {
        snprintf(err, err_len, "ig-sim %s: --svg: '%s' is also the --trace file (two different files expected)", cmd,
                 o->svg_path);
        return false;
    }
    return true;
}

double ig_collision_force_tolerance_N(ig_region site)
{
    switch (site) {
    case IG_REGION_FRONTAL:
        return IG_TOL_FRONTAL_FORCE_N;
    case IG_REGION_NASAL:
        return IG_TOL_NASAL_FORCE_N;
    case IG_REGION_LARYNX:
        return IG_TOL_LARYNX_FORCE_N;
    default:
        return IG_TOL_CHEST_FORCE_N;
    }
}

const char *ig_collision_force_mark(ig_region site, double force_N)
{
    /* Upper ends of the bands: larynx 0.810 kN (Table II), chest 1.7 kN
     * (Sec. 2.3: pain 1.15-1.7 kN). Frontal and nasal bone have a single
     * fracture value (Table I): no band. */
    double lo = ig_collision_force_tolerance_N(site);
    double hi = lo;
    if (site == IG_REGION_LARYNX) {
        hi = 810.0;
    } else if (site == IG_REGION_CHEST) {
        hi = 1700.0;
    }
    if (force_N <= lo) {
        return "ok";
    }
    return (force_N <= hi) ? "band" : "critical";
}

const char *ig_collision_cc_mark(double cc_mm)
{
    if (!(cc_mm < IG_COLLISION_CC_MEDIUM_INJURY_MM)) { /* also NaN */
        return "critical";
    }
    return (cc_mm < IG_TOL_CHEST_DEFLECTION_MM) ? "ok" : "band";
}

const char *ig_collision_mark_symbol(const char *mark)
{
    return (mark[0] == 'o') ? "ok" : ((mark[0] == 'b') ? "~ " : "x ");
}

FILE *ig_collision_cli_open_output(const char *cmd, const char *arg, const char *path, char *err, size_t err_len)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        snprintf(err, err_len, "ig-sim %s: %s: cannot write '%s' (%s)", cmd, arg, path, strerror(errno));
    }
    return f;
}

bool ig_collision_write_trace_csv(FILE *f, const ig_collision_trace *tr)
{
    fprintf(f, "t_s,robot_pos_m,robot_vel_m_s,force_N,head_acc_g,chest_acc_g,chest_deflection_mm,"
               "neck_axial_N,neck_shear_N,neck_moment_Nm\n");
    for (size_t i = 0; i < tr->count; i++) {
        const ig_collision_sample *s = &tr->samples[i];
        fprintf(f, "%.6f,%.6f,%.6f,%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%.4f\n", s->t_s, s->robot_pos_m, s->robot_vel_m_s,
                s->force_N, s->head_acc_g, s->chest_acc_g, s->chest_deflection_mm, s->neck_axial_N, s->neck_shear_N,
                s->neck_moment_Nm);
    }
    return ferror(f) == 0;
}

/* One panel: polylines of up to two series over time. */
static void svg_panel(FILE *f, const ig_collision_trace *tr, double y0, double h, const char *label, int which)
{
    const double x0 = 70.0, w = 560.0;
    double tmax = (tr->count > 0u) ? tr->samples[tr->count - 1u].t_s : 1.0;
    if (tmax <= 0.0) {
        tmax = 1.0;
    }
    double vmax = 0.0;
    for (size_t i = 0; i < tr->count; i++) {
        const ig_collision_sample *s = &tr->samples[i];
        double a = (which == 0) ? s->force_N : fmax(s->head_acc_g, s->chest_acc_g);
        vmax = fmax(vmax, a);
    }
    if (vmax <= 0.0) {
        vmax = 1.0;
    }
    fprintf(f, "<rect x='%.0f' y='%.0f' width='%.0f' height='%.0f' fill='none' stroke='#444'/>\n", x0, y0, w, h);
    fprintf(f, "<text x='%.0f' y='%.0f' font-size='12' transform='rotate(-90 %.0f %.0f)' text-anchor='middle'>%s</text>\n",
            x0 - 45.0, y0 + h / 2.0, x0 - 45.0, y0 + h / 2.0, label);
    fprintf(f, "<text x='%.0f' y='%.0f' font-size='10' text-anchor='end'>%.4g</text>\n", x0 - 4.0, y0 + 10.0, vmax);
    fprintf(f, "<text x='%.0f' y='%.0f' font-size='10' text-anchor='end'>0</text>\n", x0 - 4.0, y0 + h);
    fprintf(f, "<text x='%.0f' y='%.0f' font-size='10' text-anchor='end'>%.1f ms</text>\n", x0 + w, y0 + h + 14.0,
            tmax * 1e3);
    int nseries = (which == 0) ? 1 : 2;
    static const char *const colours[2] = {"#c00", "#06c"};
    for (int sidx = 0; sidx < nseries; sidx++) {
        fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='1.2' points='", colours[sidx]);
        size_t stride = (tr->count > 2000u) ? tr->count / 2000u : 1u;
        for (size_t i = 0; i < tr->count; i += stride) {
            const ig_collision_sample *s = &tr->samples[i];
            double v = (which == 0) ? s->force_N : ((sidx == 0) ? s->head_acc_g : s->chest_acc_g);
            fprintf(f, "%.1f,%.1f ", x0 + w * s->t_s / tmax, y0 + h - h * v / vmax);
        }
        fprintf(f, "'/>\n");
    }
    if (which == 1) {
        fprintf(f, "<text x='%.0f' y='%.0f' font-size='11' fill='#c00'>head</text>\n", x0 + w - 90.0, y0 + 14.0);
        fprintf(f, "<text x='%.0f' y='%.0f' font-size='11' fill='#06c'>chest (spine)</text>\n", x0 + w - 90.0,
                y0 + 28.0);
    }
}

bool ig_collision_write_trace_svg(FILE *f, const ig_collision_trace *tr, const char *title)
{
    fprintf(f, "<?xml version='1.0' encoding='UTF-8'?>\n<svg xmlns='http://www.w3.org/2000/svg' width='660' "
               "height='520' font-family='sans-serif'>\n<rect width='660' height='520' fill='white'/>\n");
    fprintf(f, "<text x='330' y='20' font-size='14' text-anchor='middle'>");
    for (const char *c = title; *c != '\0'; c++) { /* title is ours, but escape anyway */
        if (*c == '<') {
            fputs("&lt;", f);
        } else if (*c == '&') {
            fputs("&amp;", f);
        } else {
            fputc(*c, f);
        }
    }
    fprintf(f, "</text>\n");
    svg_panel(f, tr, 40.0, 200.0, "contact force (N)", 0);
    svg_panel(f, tr, 290.0, 200.0, "acceleration (g)", 1);
    fprintf(f, "<text x='350' y='515' font-size='11' text-anchor='middle'>time from first contact</text>\n</svg>\n");
    return ferror(f) == 0;
}

ig_status ig_collision_max_safe_mass(const ig_collision_params *p, ig_region site, ig_contact_case c,
                                     double speed_m_s, double force_limit_N, double deflection_limit_mm,
                                     double *mass_kg)
{
    if (mass_kg == NULL) {
        return IG_E_ARG;
    }
    ig_injury_indices r;
    bool use_defl = (site == IG_REGION_CHEST) && (deflection_limit_mm > 0.0);
    double lo = log(IG_COLLISION_MASS_MIN_KG), hi = log(IG_COLLISION_MASS_MAX_KG);
    ig_status st = ig_collision_simulate(p, site, exp(lo), speed_m_s, c, &r, NULL);
    if (st != IG_OK) {
        return st;
    }
    if ((r.peak_force_N > force_limit_N) || (use_defl && (r.chest_deflection_mm > deflection_limit_mm))) {
        *mass_kg = 0.0;
        return IG_OK;
    }
    st = ig_collision_simulate(p, site, exp(hi), speed_m_s, c, &r, NULL);
    if (st != IG_OK) {
        return st;
    }
    if ((r.peak_force_N <= force_limit_N) && (!use_defl || (r.chest_deflection_mm <= deflection_limit_mm))) {
        *mass_kg = IG_COLLISION_MASS_MAX_KG;
        return IG_OK;
    }
    while ((hi - lo) > 1e-3) {
        double mid = 0.5 * (lo + hi);
        st = ig_collision_simulate(p, site, exp(mid), speed_m_s, c, &r, NULL);
        if (st != IG_OK) {
            return st;
        }
        if ((r.peak_force_N <= force_limit_N) && (!use_defl || (r.chest_deflection_mm <= deflection_limit_mm))) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    *mass_kg = exp(lo);
    return IG_OK;
}

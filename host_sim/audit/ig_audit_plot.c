/* ig_audit_plot: hand-written SVG (see the header). */
#include "host_sim/audit/ig_audit_plot.h"
#include "host_sim/audit/ig_audit_report.h"

#define IG_AUDIT_INF ((double)INFINITY) /* INFINITY is a float constant */

#include <math.h>
#include <stdio.h>
#include <string.h>

#define W 760.0
#define H 480.0
#define ML 80.0
#define MR 200.0
#define MT 40.0
#define MB 70.0

static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                                      "#e377c2", "#17becf", "#7f7f7f", "#bcbd22", "#000000", "#aec7e8"};

void ig_audit_plot_init(ig_audit_plot *p, const char *title, const char *x_label, const char *y_label, bool x_log)
{
    memset(p, 0, sizeof *p);
    p->title = title;
    p->x_label = x_label;
    p->y_label = y_label;
    p->x_log = x_log;
}

bool ig_audit_plot_add_series(ig_audit_plot *p, const double *x, const double *y, size_t n, const char *label,
                              bool dashed, bool markers)
{
    if (p->n_series >= IG_AUDIT_PLOT_MAX_SERIES) {
        return false;
    }
    ig_audit_plot_series *s = &p->series[p->n_series++];
    s->x = x;
    s->y = y;
    s->n = n;
    s->label = label;
    s->dashed = dashed;
    s->markers = markers;
    return true;
}

bool ig_audit_plot_add_hline(ig_audit_plot *p, double y, const char *label, bool dashed)
{
    if (p->n_hlines >= IG_AUDIT_PLOT_MAX_LINES) {
        return false;
    }
    p->hlines[p->n_hlines].value = y;
    p->hlines[p->n_hlines].label = label;
    p->hlines[p->n_hlines].dashed = dashed;
    p->n_hlines++;
    return true;
}

bool ig_audit_plot_add_vline(ig_audit_plot *p, double x, const char *label, bool dashed)
{
    if (p->n_vlines >= IG_AUDIT_PLOT_MAX_LINES) {
        return false;
    }
    p->vlines[p->n_vlines].value = x;
    p->vlines[p->n_vlines].label = label;
    p->vlines[p->n_vlines].dashed = dashed;
    p->n_vlines++;
    return true;
}

static void xml_text(FILE *f, const char *s)
{
    for (; (s != NULL) && (*s != '\0'); s++) {
        switch (*s) {
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '&':
            fputs("&amp;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        default:
            fputc(*s, f);
            break;
        }
    }
}

typedef struct {
    double x0, x1, y0, y1;
    bool xlog;
} frame;

static double tx(const frame *fr, double x)
{
    double a = fr->xlog ? log10(x) : x;
    double a0 = fr->xlog ? log10(fr->x0) : fr->x0;
    double a1 = fr->xlog ? log10(fr->x1) : fr->x1;
    return ML + ((a - a0) / (a1 - a0)) * (W - ML - MR);
}

static double ty(const frame *fr, double y)
{
    return (H - MB) - ((y - fr->y0) / (fr->y1 - fr->y0)) * (H - MT - MB);
}

static double nice_step(double span, int target)
{
    double raw = span / (double)target;
    double mag = pow(10.0, floor(log10(raw)));
    double r = raw / mag;
    double step = (r < 1.5) ? 1.0 : (r < 3.0) ? 2.0 : (r < 7.0) ? 5.0 : 10.0;
    return step * mag;
}

bool ig_audit_plot_write(const ig_audit_plot *p, const char *path)
{
    FILE *f = ig_audit_open_path(path); /* atomic: temporary + rename */
    if (f == NULL) {
        return false;
    }
    frame fr;
    fr.xlog = p->x_log;
    fr.x0 = p->x_min;
    fr.x1 = p->x_max;
    fr.y0 = p->y_min;
    fr.y1 = p->y_max;
    if (!(p->x_max > p->x_min) || !(p->y_max > p->y_min)) {
        double xa = IG_AUDIT_INF, xb = -IG_AUDIT_INF, ya = IG_AUDIT_INF, yb = -IG_AUDIT_INF;
        for (size_t s = 0u; s < p->n_series; s++) {
            for (size_t i = 0u; i < p->series[s].n; i++) {
                double x = p->series[s].x[i];
                double y = p->series[s].y[i];
                if (!isfinite(x) || !isfinite(y) || (p->x_log && !(x > 0.0))) {
                    continue;
                }
                xa = fmin(xa, x);
                xb = fmax(xb, x);
                ya = fmin(ya, y);
                yb = fmax(yb, y);
            }
        }
        for (size_t i = 0u; i < p->n_hlines; i++) {
            if (isfinite(p->hlines[i].value)) {
                ya = fmin(ya, p->hlines[i].value);
                yb = fmax(yb, p->hlines[i].value);
            }
        }
        if (!(p->x_max > p->x_min)) {
            fr.x0 = isfinite(xa) ? xa : (p->x_log ? 1.0 : 0.0);
            fr.x1 = isfinite(xb) ? xb : (fr.x0 + 1.0);
            if (!(fr.x1 > fr.x0)) {
                fr.x1 = p->x_log ? (fr.x0 * 10.0) : (fr.x0 + 1.0);
            }
        }
        if (!(p->y_max > p->y_min)) {
            fr.y0 = (isfinite(ya) && (ya < 0.0)) ? ya : 0.0;
            fr.y1 = isfinite(yb) ? (yb * 1.08) : 1.0;
            if (!(fr.y1 > fr.y0)) {
                fr.y1 = fr.y0 + 1.0;
            }
        }
    }
    fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
               "font-family=\"sans-serif\" font-size=\"12\">\n", W, H, W, H);
    fprintf(f, "<rect x=\"0\" y=\"0\" width=\"%.0f\" height=\"%.0f\" fill=\"white\"/>\n", W, H);
    fprintf(f, "<text x=\"%.1f\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">", (ML + W - MR) / 2.0);
    xml_text(f, p->title);
    fprintf(f, "</text>\n");
    /* grid and ticks */
    fprintf(f, "<g stroke=\"#dddddd\" stroke-width=\"1\">\n");
    if (fr.xlog) {
        for (int e = (int)floor(log10(fr.x0)); e <= (int)ceil(log10(fr.x1)); e++) {
            for (int k = 1; k <= 9; k++) {
                double x = (double)k * pow(10.0, (double)e);
                if ((x < fr.x0) || (x > fr.x1)) {
                    continue;
                }
                fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", tx(&fr, x), MT, tx(&fr, x),
                        H - MB);
            }
        }
    } else {
        double st = nice_step(fr.x1 - fr.x0, 8);
        for (double x = ceil(fr.x0 / st) * st; x <= fr.x1 + 1e-9 * st; x += st) {
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", tx(&fr, x), MT, tx(&fr, x), H - MB);
        }
    }
    double yst = nice_step(fr.y1 - fr.y0, 8);
    for (double y = ceil(fr.y0 / yst) * yst; y <= fr.y1 + 1e-9 * yst; y += yst) {
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>\n", ML, ty(&fr, y), W - MR, ty(&fr, y));
    }
    fprintf(f, "</g>\n<g fill=\"#333333\">\n");
    if (fr.xlog) {
        for (int e = (int)floor(log10(fr.x0)); e <= (int)ceil(log10(fr.x1)); e++) {
            const int ks[3] = {1, 2, 5};
            for (int k = 0; k < 3; k++) {
                double x = (double)ks[k] * pow(10.0, (double)e);
                if ((x < fr.x0) || (x > fr.x1)) {
                    continue;
                }
                fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", tx(&fr, x), H - MB + 16.0,
                        x);
            }
        }
    } else {
        double st = nice_step(fr.x1 - fr.x0, 8);
        for (double x = ceil(fr.x0 / st) * st; x <= fr.x1 + 1e-9 * st; x += st) {
            fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", tx(&fr, x), H - MB + 16.0,
                    fabs(x) < 1e-12 ? 0.0 : x);
        }
    }
    for (double y = ceil(fr.y0 / yst) * yst; y <= fr.y1 + 1e-9 * yst; y += yst) {
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%g</text>\n", ML - 6.0, ty(&fr, y) + 4.0,
                fabs(y) < 1e-12 ? 0.0 : y);
    }
    fprintf(f, "</g>\n");
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#333333\"/>\n", ML, MT,
            W - ML - MR, H - MT - MB);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", (ML + W - MR) / 2.0, H - MB + 36.0);
    xml_text(f, p->x_label);
    fprintf(f, "</text>\n<text transform=\"translate(20,%.1f) rotate(-90)\" text-anchor=\"middle\">", (MT + H - MB) / 2.0);
    xml_text(f, p->y_label);
    fprintf(f, "</text>\n");
    fprintf(f, "<clipPath id=\"area\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/></clipPath>\n", ML, MT,
            W - ML - MR, H - MT - MB);
    /* reference lines */
    for (size_t i = 0u; i < p->n_hlines; i++) {
        double y = p->hlines[i].value;
        if (!isfinite(y) || (y < fr.y0) || (y > fr.y1)) {
            continue;
        }
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#b00000\" stroke-width=\"1.5\"%s/>\n",
                ML, ty(&fr, y), W - MR, ty(&fr, y), p->hlines[i].dashed ? " stroke-dasharray=\"6,4\"" : "");
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" fill=\"#b00000\" text-anchor=\"end\">", W - MR - 4.0, ty(&fr, y) - 4.0);
        xml_text(f, p->hlines[i].label);
        fprintf(f, "</text>\n");
    }
    for (size_t i = 0u; i < p->n_vlines; i++) {
        double x = p->vlines[i].value;
        if (!isfinite(x) || (x < fr.x0) || (x > fr.x1)) {
            continue;
        }
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#555555\" stroke-width=\"1\"%s/>\n",
                tx(&fr, x), MT, tx(&fr, x), H - MB, p->vlines[i].dashed ? " stroke-dasharray=\"3,3\"" : "");
        fprintf(f, "<text transform=\"translate(%.1f,%.1f) rotate(-90)\" fill=\"#555555\" text-anchor=\"end\">",
                tx(&fr, x) + 12.0, MT + 4.0);
        xml_text(f, p->vlines[i].label);
        fprintf(f, "</text>\n");
    }
    /* series */
    for (size_t s = 0u; s < p->n_series; s++) {
        const ig_audit_plot_series *se = &p->series[s];
        const char *col = colours[s % (sizeof colours / sizeof colours[0])];
        if (se->markers) {
            fprintf(f, "<g fill=\"%s\" clip-path=\"url(#area)\">\n", col);
            for (size_t i = 0u; i < se->n; i++) {
                if (!isfinite(se->x[i]) || !isfinite(se->y[i]) || (fr.xlog && !(se->x[i] > 0.0))) {
                    continue;
                }
                fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\"/>\n", tx(&fr, se->x[i]), ty(&fr, se->y[i]));
            }
            fprintf(f, "</g>\n");
        } else {
            fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\" clip-path=\"url(#area)\"%s points=\"", col,
                    se->dashed ? " stroke-dasharray=\"7,4\"" : "");
            for (size_t i = 0u; i < se->n; i++) {
                if (!isfinite(se->x[i]) || !isfinite(se->y[i]) || (fr.xlog && !(se->x[i] > 0.0))) {
                    continue;
                }
                fprintf(f, "%.1f,%.1f ", tx(&fr, se->x[i]), ty(&fr, se->y[i]));
            }
            fprintf(f, "\"/>\n");
        }
        /* legend */
        double ly = MT + 10.0 + (18.0 * (double)s);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"3\"%s/>\n",
                W - MR + 10.0, ly, W - MR + 34.0, ly, col, se->dashed ? " stroke-dasharray=\"7,4\"" : "");
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">", W - MR + 40.0, ly + 4.0);
        xml_text(f, se->label);
        fprintf(f, "</text>\n");
    }
    if (p->caption != NULL) {
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" fill=\"#555555\">", ML, H - 10.0);
        xml_text(f, p->caption);
        fprintf(f, "</text>\n");
    }
    fprintf(f, "</svg>\n");
    bool ok = (ferror(f) == 0);
    ok = ig_audit_close_ok(f, ok);
    return ok;
}

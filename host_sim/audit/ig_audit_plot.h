/* ig_audit_plot: small hand-written SVG line plots for the audit reports
 * (host). No dependencies; the figure is plain SVG 1.1 that any browser
 * shows. Every figure's data is also written as CSV by the caller, so the
 * plot is never the only record of a number. */
#ifndef IG_AUDIT_PLOT_H
#define IG_AUDIT_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#define IG_AUDIT_PLOT_MAX_SERIES 12u
#define IG_AUDIT_PLOT_MAX_LINES 12u

typedef struct {
    const double *x;
    const double *y;
    size_t n;
    const char *label;
    bool dashed;
    bool markers;   /* draw points as small circles instead of a line */
} ig_audit_plot_series;

typedef struct {
    double value;
    const char *label;
    bool dashed;
} ig_audit_plot_line;

typedef struct {
    const char *title;
    const char *x_label;
    const char *y_label;
    bool x_log;
    double x_min, x_max, y_min, y_max; /* x_min >= x_max: from the data */
    size_t n_series;
    ig_audit_plot_series series[IG_AUDIT_PLOT_MAX_SERIES];
    size_t n_hlines;  /* horizontal lines (tolerances) */
    ig_audit_plot_line hlines[IG_AUDIT_PLOT_MAX_LINES];
    size_t n_vlines;  /* vertical lines (reference masses) */
    ig_audit_plot_line vlines[IG_AUDIT_PLOT_MAX_LINES];
    const char *caption; /* one line under the plot: the data source */
} ig_audit_plot;

void ig_audit_plot_init(ig_audit_plot *p, const char *title, const char *x_label, const char *y_label, bool x_log);
bool ig_audit_plot_add_series(ig_audit_plot *p, const double *x, const double *y, size_t n, const char *label,
                              bool dashed, bool markers);
bool ig_audit_plot_add_hline(ig_audit_plot *p, double y, const char *label, bool dashed);
bool ig_audit_plot_add_vline(ig_audit_plot *p, double x, const char *label, bool dashed);
/* Writes the SVG file; false on I/O error. Non-finite points are skipped. */
bool ig_audit_plot_write(const ig_audit_plot *p, const char *path);

#endif

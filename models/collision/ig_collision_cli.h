/* ig_collision_cli: argument parsing and report helpers shared by
 * `ig-sim collide` and `ig-sim table` (host). Parsing is a library function
 * so that every error path is testable without a process. */
#ifndef IG_COLLISION_CLI_H
#define IG_COLLISION_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "models/collision/ig_collision.h"

typedef struct {
    ig_region part;
    bool have_part;
    double mass_kg;
    bool have_mass;
    double speed_m_s;
    bool have_speed;
    bool constrained;
    bool json;
    bool help;
    const char *trace_path; /* NULL: none */
    const char *svg_path;   /* NULL: none */
} ig_collision_cli_opts;

/* Parses a region name: the canonical "frontal|nasal|larynx|chest"
 * (models/core/ig_body.h) or an old spelling ("nose", "neck"), then sets
 * *old_spelling (may be NULL) so the caller can print a note. false if
 * unknown (*out untouched). */
bool ig_collision_cli_part(const char *s, ig_region *out, bool *old_spelling);

/* Parses a finite number in [lo, hi] (whole string). */
bool ig_collision_cli_number(const char *s, double lo, double hi, double *out);

/* Parses the options of `collide` (table_mode false) or `table` (true:
 * --speed, --constrained, --trace, --svg not accepted, --mass defaults to
 * 67 kg, the KR6 of the paper Sec. 4.1). argv[0] is the subcommand name.
 * --trace and --svg must name two different files. Returns true on
 * success; else writes one line (no newline) naming the argument and its
 * accepted range into err. */
bool ig_collision_cli_parse(int argc, char **argv, bool table_mode, ig_collision_cli_opts *o, char *err,
                            size_t err_len);

/* Tolerance mark of the paper's Tables VII-X: "ok" (the paper's check
 * mark), "band" (in the tolerance band, "~"), "critical" ("x"). */
const char *ig_collision_force_mark(ig_region site, double force_N);

/* Chest compression above which the paper speaks of medium injury (paper
 * Sec. 4.3.3: "the compression criterion exceeds 31 mm, which represents
 * medium injury"). The tolerance itself, 22 mm, is IG_TOL_CHEST_DEFLECTION_MM
 * (Sec. 2.3: "the thoracic deflection should be less than 22 mm"). */
#define IG_COLLISION_CC_MEDIUM_INJURY_MM 31.0

/* Mark of a chest compression (CC, mm), the metric the paper names for a
 * conservative chest analysis (Sec. 4.3.3): "ok" below 22 mm (Sec. 2.3,
 * strictly less), "critical" from 31 mm on (Sec. 4.3.3; 31 mm itself is
 * counted critical: the boundary goes to the worse mark), "band" between.
 * A non-finite value is "critical". */
const char *ig_collision_cc_mark(double cc_mm);

/* The symbol of a mark in the text tables: "ok", "~ " (band), "x "
 * (critical). */
const char *ig_collision_mark_symbol(const char *mark);

/* Opens path for writing (creating or truncating it) for the option arg
 * ("--trace", "--svg") of subcommand cmd, before any work is done, so an
 * unwritable path is refused up front. NULL with one line "ig-sim CMD: ARG:
 * cannot write 'PATH' (reason)" in err on failure. */
FILE *ig_collision_cli_open_output(const char *cmd, const char *arg, const char *path, char *err, size_t err_len);

/* Writes the trace as CSV / as an SVG figure (force and accelerations
 * over time, like the paper's Fig. 6 and 9) into the open stream f (not
 * closed). false if f has a write error afterwards. */
bool ig_collision_write_trace_csv(FILE *f, const ig_collision_trace *tr);
bool ig_collision_write_trace_svg(FILE *f, const ig_collision_trace *tr, const char *title);

/* Largest reflected mass (kg) whose peak force at speed_m_s stays within
 * force_limit_N (and, for the chest, deflection_limit_mm if > 0), by
 * bisection in log(mass) over [IG_COLLISION_MASS_MIN_KG,
 * IG_COLLISION_MASS_MAX_KG] to 0.1 %; returns the lower end (safe side).
 * 0 if not even the lightest mass is safe. */
ig_status ig_collision_max_safe_mass(const ig_collision_params *p, ig_region site, ig_contact_case c,
                                     double speed_m_s, double force_limit_N, double deflection_limit_mm,
                                     double *mass_kg);

/* The tolerance the paper applies to a site's contact force (Tables I, II,
 * Sec. 2.3; the lower end of a range): models/core/ig_body.h. */
double ig_collision_force_tolerance_N(ig_region site);

#endif

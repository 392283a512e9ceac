/* ig_paper_cells: every published cell of the paper (Park, Song, Haddadin,
 * Robotica) that the collision model can be compared with, the outside
 * check of the withheld Tables VIII and IX, the paper's statements of
 * Sec. 4.3-4.4, and the two checks made on them:
 *
 *  - covering (safety): in every peak-force cell,
 *      F_model x U >= spread x F_paper,
 *    spread = IG_PAPER_SPREAD (the paper's own worst crash-test/simulation
 *    force ratio), U = the model-uncertainty factor
 *    (models/core/ig_model_uncertainty.h, derived in docs/model.md);
 *  - accuracy (validation): ours/paper within the stated accuracy of
 *    docs/model.md ("Stated accuracy"), IG_PAPER_ACCURACY_REL plus half a
 *    unit of the paper's last printed digit, unless the cell is one of the
 *    listed disagreements (the same list is in docs/model.md with its
 *    reason; a listed cell that agrees again is reported as a stale entry).
 *
 * Host only (models/collision is host code). The values are the paper's,
 * typed from its tables, each table cited at its definition in
 * ig_paper_cells.c. */
#ifndef IG_PAPER_CELLS_H
#define IG_PAPER_CELLS_H

#include <stdbool.h>
#include <stddef.h>

#include "models/collision/ig_collision.h"

/* The paper's worst crash-test/simulation force spread: Table V, 0.2 m/s,
 * F_chest Exp./Sim. = 0.22 / 0.15 = 1.4667 (the largest Exp./Sim. of the
 * force columns of Tables III and V; docs/model.md, "Model uncertainty
 * factor", term 1), rounded up to the 1.467 of issue 13's condition (the
 * safe side: a larger spread asks more of the factor). */
#define IG_PAPER_SPREAD 1.467

/* Stated accuracy of the model against the paper's simulation
 * (docs/model.md, "Stated accuracy"): +-10 % of the paper's value, plus
 * half a unit of its last printed digit. */
#define IG_PAPER_ACCURACY_REL 0.10

/* The model version the outside check of the withheld tables was made
 * against (issue 13: `ig-sim collide` at 67 kg, 0.5-2.0 m/s). A withheld
 * cell's paper value is implied from this model's output and the ratio, so
 * a change of the model invalidates the check until it is re-derived. */
#define IG_PAPER_WITHHELD_MODEL_VERSION "psh-6dof-1.1"

typedef enum {
    IG_PAPER_Q_FORCE = 0,   /* peak contact force, N */
    IG_PAPER_Q_HIC,         /* HIC36 */
    IG_PAPER_Q_A3MS,        /* head a3ms, g */
    IG_PAPER_Q_AMAX,        /* head peak acceleration, g */
    IG_PAPER_Q_COMP,        /* upper-neck compression, N */
    IG_PAPER_Q_SHEAR,       /* upper-neck shear, N */
    IG_PAPER_Q_MOMENT,      /* O.C. moment, Nm */
    IG_PAPER_Q_CC,          /* chest deflection, mm */
    IG_PAPER_Q_VC,          /* viscous criterion, m/s */
    IG_PAPER_Q_A3MS_CHEST,  /* chest (spine) a3ms, g */
    IG_PAPER_Q_COUNT
} ig_paper_quantity;

/* One cell. Published: paper = the printed value (SI: N, Nm, mm, g, m/s),
 * printed_unit = its last printed digit in the same unit (0.01 kN -> 10 N).
 * Withheld (Tables VIII, IX): paper = 0, ratio_lo..ratio_hi = ours/paper
 * as the outside check gives it for the cell's group (issue 13, "Why"). */
typedef struct {
    const char *table;       /* "III", "V", "VII", "X", "VIII", "IX" */
    ig_region site;
    ig_contact_case contact;
    double mass_kg;
    double speed_m_s;
    ig_paper_quantity q;
    double paper;
    double printed_unit;
    bool withheld;
    double ratio_lo;
    double ratio_hi;
    const char *disagreement; /* NULL, or why this cell is outside the stated accuracy
                               * (the listed disagreements of docs/model.md) */
} ig_paper_cell;

/* The table of cells (Tables III, V, VII, X published; VIII, IX withheld,
 * peak force only). Returns the count; *cells is set. */
size_t ig_paper_cells(const ig_paper_cell **cells);

/* Name of a quantity with its printed unit, e.g. "F (kN)". */
const char *ig_paper_quantity_name(ig_paper_quantity q);

/* The model's value of quantity q in the cell's unit (SI as above). */
double ig_paper_model_value(const ig_injury_indices *r, ig_paper_quantity q);

/* The evaluation of one cell for uncertainty factor u and spread s. */
typedef struct {
    double model;           /* the model's value */
    double paper;           /* the paper's value; withheld: the default model's value / ratio_lo, the
                             * largest the check allows (the defaults are the version it was made on) */
    double ratio;           /* model / paper (withheld, default parameters: ratio_lo) */
    bool is_force;          /* a peak-force cell: the covering condition applies */
    double covered;         /* force cells: model x u / (s x paper); >= 1 covers */
    bool covers;            /* force cells: covered >= 1; other cells: true */
    bool accurate;          /* published cells: |ratio - 1| within the stated accuracy (withheld: false) */
} ig_paper_eval;

/* Simulates the cell's collision with p (NULL: defaults) and fills *out.
 * Needs cell != NULL, out != NULL, u >= 1, s >= 1 (finite). Returns
 * IG_E_ARG / IG_E_RANGE for bad arguments, IG_E_CONFIG for a withheld cell
 * when IG_COLLISION_MODEL_VERSION is not IG_PAPER_WITHHELD_MODEL_VERSION
 * (its paper value cannot be implied: re-derive the check), the model's
 * error, or IG_OK. */
ig_status ig_paper_cell_evaluate(const ig_collision_params *p, const ig_paper_cell *cell, double u, double s,
                                 ig_paper_eval *out);

/* A statement of the paper's Sec. 4.3-4.4 about a tolerance, checked on the
 * model: "at mass and speed, quantity q of site/contact is above (or
 * below) limit". Exceedance statements are covering conditions: the
 * monitor must see the danger, so model x u must exceed the limit (and
 * the model itself should, as the paper's does). */
typedef struct {
    const char *where;      /* section of the paper */
    const char *text;       /* the statement, paraphrased */
    ig_region site;
    ig_contact_case contact;
    double mass_kg;
    double speed_m_s;
    ig_paper_quantity q;
    double limit;           /* the tolerance, same unit as q */
    bool above;             /* true: the paper says the value exceeds limit */
} ig_paper_statement;

size_t ig_paper_statements(const ig_paper_statement **st);

/* Evaluates one statement: *model_value the model's value; *holds whether
 * the model (no factor) agrees with the statement; *covers whether the
 * factored value agrees where it matters for safety (above: model x u >
 * limit; below: always true, a lower prediction with u applied is checked
 * by the covering cells). Errors as ig_paper_cell_evaluate. */
ig_status ig_paper_statement_evaluate(const ig_collision_params *p, const ig_paper_statement *st, double u,
                                      double *model_value, bool *holds, bool *covers);

#endif

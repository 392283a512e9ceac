/* ig_safety_map_gen: builds an ig_safety_map from a collision model and
 * writes it as C source (models/generated/ig_safety_map_data.c). Host only
 * (libc, libm, pthreads). Model-agnostic: the model is a pair of callbacks,
 * so the machinery is tested against closed forms and runs against the
 * paper's model (ig_safety_map_gen_collision.h) in production.
 *
 * What generation does, in order (each step only RAISES force/deflection
 * values, so every step keeps the previous ones' guarantees):
 *  1. Grids: masses log-spaced from IG_SAFETY_MAP_MASS_MIN_KG to
 *     IG_SAFETY_MAP_MASS_MAX_KG, speeds uniform from 0 to
 *     IG_SAFETY_MAP_SPEED_MAX_M_S, each rounded to float first; the model is
 *     run at exactly the float values the firmware will compare against.
 *  2. Node values: the model's peak force (and chest deflection) at every
 *     grid node.
 *  3. Monotone envelope: running maximum along speed, then along mass
 *     (the lookup's upper-corner rule needs non-decreasing data); every
 *     raised node is counted in the report.
 *  4. Interior samples: the model at the mid speed of every cell at the
 *     grid mass, at 1/512, 1/256, ..., 1/4 of the first speed cell at the
 *     grid mass (where a clamped contact's force climbs steeply to the
 *     detection threshold), and at the geometric mid mass and mid speed of
 *     every cell;
 *     where the lookup's interpolant (upper corner in mass, linear in speed)
 *     is below a sample, both speed nodes of that segment are raised by
 *     twice the shortfall (+1e-6 relative), then the envelope is
 *     re-applied, until no sample is above the interpolant. This is a
 *     sampled check, not a proof: it covers deviations from the chord that
 *     are smooth on the scale of a cell (tests/property measures it at
 *     random points against the full model).
 *  5. Heavy masses: the factor by which the top row, scaled by
 *     sqrt(m / m_top), must be raised to bound the model at sampled masses
 *     from the top of the grid to heavy_mass_max_kg, times a 2 % margin for
 *     the masses between the samples (>= 1).
 *  6. Default speeds: ig_safety_map_allowed_speed of the finished tables at
 *     each grid mass for the ig_body.h tolerances (so never above the
 *     model's), made non-increasing in mass.
 *  7. Every float is rounded up (forces, deflections, factors) or down
 *     (speeds) from its double value; the CRC is computed; the result must
 *     pass ig_safety_map_validate.
 * Deterministic: the same model gives the same bytes, whatever the thread
 * count (jobs write to fixed slots; the assembly is sequential). */
#ifndef IG_SAFETY_MAP_GEN_H
#define IG_SAFETY_MAP_GEN_H

#include <stdbool.h>
#include <stdio.h>

#include "models/safety_map/ig_safety_map.h"

/* The model, as the generator sees it. The callback must be re-entrant
 * (it is called from several threads at once) and deterministic. */
typedef struct {
    /* peak contact force (N) and chest deflection (mm; 0 where the site has
     * none) of one collision; both finite and >= 0 */
    ig_status (*simulate)(void *ctx, ig_region site, ig_contact_case contact, double mass_kg, double speed_m_s,
                          double *force_N, double *deflection_mm);
    void *ctx;
    const char *model_id;    /* one line; stored in the map and the header comment */
    const char *description; /* multi-line text for the header comment (the
                                model's parameters); may be NULL */
} ig_map_model;

typedef struct {
    unsigned threads;         /* worker threads (0 or 1: none) */
    double heavy_mass_max_kg; /* top of the heavy-mass extrapolation */
    bool verbose;             /* progress on stderr */
} ig_map_gen_options;

void ig_map_gen_options_default(ig_map_gen_options *o); /* 2 threads, 2000 kg */

/* Statistics of one generation (deterministic; printed into the header
 * comment). */
typedef struct {
    unsigned long simulations;      /* model runs */
    unsigned long envelope_raised;  /* node values raised by the envelope */
    double envelope_max_raise_rel;  /* largest such raise / raised value */
    unsigned long interior_samples; /* samples checked in step 4 */
    unsigned long interior_raised;  /* samples that needed a raise */
    double interior_max_raise_rel;  /* largest raise / the model's value */
    double heavy_force_factor_max;  /* largest heavy factor */
} ig_map_gen_report;

/* Generates *out (and *report if non-NULL) from the model. Returns IG_OK,
 * IG_E_ARG for NULL/incomplete arguments, the model's error if a run fails
 * (the first one, in job order), IG_E_CONFIG if the result fails
 * ig_safety_map_validate or an extrapolation factor cannot be found. */
ig_status ig_safety_map_generate(const ig_map_model *model, const ig_map_gen_options *opt, ig_safety_map *out,
                                 ig_map_gen_report *report);

/* Writes the map as a C source defining ig_safety_map_default() (model id,
 * description and report in the header comment). IG_E_IO on a write error. */
ig_status ig_safety_map_write_c(FILE *f, const ig_safety_map *map, const ig_map_model *model,
                                const ig_map_gen_report *report);

/* Writes DIR/ig_safety_map_data.c: into a temporary file first, then renamed
 * over the old one only if the content differs (so an unchanged map keeps
 * its bytes and a failed run never leaves a half-written file).
 * *changed_or_NULL tells which happened. IG_E_IO on failure. */
ig_status ig_safety_map_write_file(const char *dir, const ig_safety_map *map, const ig_map_model *model,
                                   const ig_map_gen_report *report, bool *changed_or_NULL);

/* Name of the generated file inside DIR. */
#define IG_SAFETY_MAP_DATA_FILE "ig_safety_map_data.c"

#endif

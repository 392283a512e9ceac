/* ig_audit_design: the design-time sweep of `ig-audit design` (host).
 *
 * For one robot (with its tool and an optional payload):
 *  1. samples N configurations q uniformly within the joint limits and, per
 *     configuration, one direction of joint motion (Gaussian, scaled by each
 *     joint's speed limit, normalised so the fastest joint is at its limit);
 *     sample i depends only on (seed, i) (ig_audit_rng), so the result does
 *     not depend on the thread count;
 *  2. per monitored point, in double precision (models/rbd *_d): the point's
 *     speed at that joint velocity, the reflected mass along the resulting
 *     direction of motion, and the largest reflected mass over all
 *     directions (ig_rbd_worst_reflected_mass_d);
 *  3. the allowed speed of every sample from the fine curve of the full
 *     collision model (ig_audit_speed.h, evaluated at the grid mass at or
 *     above the sample's: conservative) and, with --model iso|both, from
 *     ISO/TS 15066 Annex A (closed form);
 *  4. distributions (percentiles), the worst configurations (heaviest
 *     reflected masses, listed with q and dq so `ig-sim reflect` reproduces
 *     them), and the speed the application may use everywhere (the lowest
 *     allowed speed over all samples, along the sampled directions and over
 *     any direction);
 *  5. the paper's design questions (Sec. 4.4, Fig. 11): the largest
 *     reflected mass that avoids nasal-bone fracture at a speed, the largest
 *     speed at a reflected mass, and the payload limit at a speed.
 * Report files: ig_audit_design_write_report. */
#ifndef IG_AUDIT_DESIGN_H
#define IG_AUDIT_DESIGN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host_sim/audit/ig_audit_report.h"
#include "host_sim/audit/ig_audit_speed.h"
#include "models/rbd/ig_robot.h"

#define IG_AUDIT_DESIGN_MAX_SAMPLES 100000000ull
#define IG_AUDIT_DESIGN_WORST 10u          /* worst configurations kept per point */
#define IG_AUDIT_DESIGN_MAX_QUESTIONS 8u   /* speeds / masses of the design questions */
#define IG_AUDIT_DESIGN_N_PCT 9u           /* percentiles reported */
#define IG_AUDIT_DESIGN_PAYLOAD_SUBSET 4000u /* samples re-evaluated per payload step */

/* Which models to evaluate. */
typedef enum {
    IG_AUDIT_DESIGN_PAPER = 1,
    IG_AUDIT_DESIGN_ISO = 2,
    IG_AUDIT_DESIGN_BOTH = 3
} ig_audit_design_models;

typedef struct {
    const ig_robot_desc *robot;  /* as shipped (ig_robot_find) */
    const char *tool_name;       /* NULL/"default": the description's tool; "none": none;
                                    else a shipped description whose tool is mounted */
    double payload_kg;           /* point mass at the flange origin (as `ig-sim reflect --payload`) */
    ig_audit_design_models models;
    uint64_t samples;            /* 1 .. IG_AUDIT_DESIGN_MAX_SAMPLES */
    uint64_t seed;
    int threads;                 /* 1..8 */
    double curve_ratio;          /* mass step of the fine curve (> 1) */
    ig_audit_limits limits;
    size_t n_speeds;             /* design questions: speeds (m/s) */
    double speeds_m_s[IG_AUDIT_DESIGN_MAX_QUESTIONS];
    size_t n_masses;             /* design questions: reflected masses (kg) */
    double masses_kg[IG_AUDIT_DESIGN_MAX_QUESTIONS];
    bool payload_question;       /* answer the payload limit (costs a few s) */
    bool quiet;                  /* no progress on stderr */
    ig_audit_weakened weakened;  /* settings of --config weaker than the defaults (flagged in the report) */
} ig_audit_design_opts;

/* Defaults: models BOTH, 100000 samples, seed 1, 2 threads, ratio
 * IG_AUDIT_CURVE_RATIO_DEFAULT, the monitor's default limits, speeds
 * 0.5, 1.0, 1.5, 2.0 m/s (the paper's Tables VII-X), masses 4, 12, 67 kg
 * (the paper's LWR III, KR3, KR6, Sec. 4.4), payload question on. */
void ig_audit_design_opts_default(ig_audit_design_opts *o, const ig_robot_desc *robot);

/* One listed configuration. */
typedef struct {
    uint64_t sample;           /* index (reproduce with the seed) */
    double q[IG_MAX_JOINTS];
    double dq[IG_MAX_JOINTS];  /* joint velocity of the sample (rad/s) */
    double mass_kg;            /* reflected mass (along the motion, or worst direction) */
    double speed_m_s;          /* the point's speed at dq */
    double dir[3];             /* unit direction of motion (base frame) */
} ig_audit_design_config;

/* Per point. Percentile arrays follow ig_audit_design_pct[]. */
typedef struct {
    const char *name;
    double mass_pct[IG_AUDIT_DESIGN_N_PCT];        /* reflected mass along the sampled motion, kg */
    double worst_mass_pct[IG_AUDIT_DESIGN_N_PCT];  /* largest over all directions, kg */
    double speed_pct[IG_AUDIT_DESIGN_N_PCT];       /* point speed at the sampled joint velocity */
    /* allowed speed per model and region (and [IG_REGION_COUNT] = all
     * guarded regions), at the mass percentiles: entry k is the allowed
     * speed exceeded by (100 - pct[k]) % of the samples */
    double v_pct[IG_AUDIT_MODEL_COUNT][IG_REGION_COUNT + 1][IG_AUDIT_DESIGN_N_PCT];
    /* the speed the application may use everywhere: lowest allowed speed
     * over all samples (along the motion / any direction) */
    double v_everywhere[IG_AUDIT_MODEL_COUNT][IG_REGION_COUNT + 1];
    double v_everywhere_any_dir[IG_AUDIT_MODEL_COUNT][IG_REGION_COUNT + 1];
    /* the same, directly from the model at the binding mass (no curve) */
    double v_everywhere_direct[IG_AUDIT_MODEL_COUNT];
    double grid_mass_used_kg;          /* curve mass the paper value came from */
    uint64_t n_beyond_model;           /* samples above the model's mass range */
    uint64_t n_exceed_at_full_speed;   /* samples whose point speed at dq exceeds their allowed speed */
    size_t n_worst;
    ig_audit_design_config worst[IG_AUDIT_DESIGN_WORST];      /* by mass along the motion */
    size_t n_worst_any;
    ig_audit_design_config worst_any[IG_AUDIT_DESIGN_WORST];  /* by worst-direction mass */
} ig_audit_design_point;

/* Answers of the design questions. "paper" = nasal bone, unconstrained
 * human, 340 N, no uncertainty factor (the question as the paper poses it,
 * Sec. 4.4 / Fig. 11); "monitor" = the configured limits (guarded regions,
 * contact cases, tolerances / uncertainty factor). */
typedef struct {
    double speed_m_s;
    double max_mass_paper_kg;    /* ig_collision_max_safe_mass */
    double max_mass_monitor_kg;  /* from the curve: largest grid mass whose allowed speed >= speed */
    double max_mass_iso_kg;      /* ISO face (transient contact) at this speed */
    /* additional payload (point mass at the flange, on top of --payload)
     * the arm may carry at this speed: the largest value of a payload grid
     * (0.1 kg steps to 2 kg, 0.25 kg to 10 kg, 1 kg beyond) at which every
     * point's largest reflected mass along the motion over the first
     * IG_AUDIT_DESIGN_PAYLOAD_SUBSET samples stays within the mass bound
     * above; -1: not even without payload (the arm alone exceeds it);
     * NAN: not computed. Per point and the minimum over points. */
    double payload_point_kg[2][IG_MAX_POINTS]; /* [0] paper, [1] monitor */
    double payload_limit_paper_kg;
    double payload_limit_monitor_kg;
    const char *payload_point_paper;   /* the point that binds */
    const char *payload_point_monitor;
} ig_audit_design_speed_answer;

typedef struct {
    double mass_kg;
    const char *label;           /* "LWR III (paper Sec. 4.4)", "tcp p50", ... */
    double max_speed_paper_m_s;  /* ig_collision_max_safe_speed, nasal, free, 340 N */
    double max_speed_monitor_m_s;/* exact, monitor limits */
    double max_speed_iso_m_s;    /* ISO face, transient */
} ig_audit_design_mass_answer;

typedef struct {
    ig_audit_design_opts opts;
    ig_robot_desc robot;          /* the description used (tool applied) */
    uint64_t n_ok;                /* samples evaluated */
    uint64_t n_failed;            /* samples the rbd refused (IG_E_NOT_PD) */
    size_t n_points;
    ig_audit_design_point point[IG_MAX_POINTS];
    double v_everywhere[IG_AUDIT_MODEL_COUNT];  /* min over points, all guarded regions */
    ig_audit_curve *curve;        /* the fine curve (paper model); NULL with --model iso */
    size_t n_speed_answers;
    ig_audit_design_speed_answer speed_answer[IG_AUDIT_DESIGN_MAX_QUESTIONS];
    size_t n_mass_answers;
    ig_audit_design_mass_answer mass_answer[IG_AUDIT_DESIGN_MAX_QUESTIONS + 2u * IG_MAX_POINTS];
    double sweep_s, curve_s, total_s;  /* wall time */
    /* raw per-sample data kept for the CSV (may be NULL): mass along the motion, per point */
    double *mass_samples[IG_MAX_POINTS];
    double *worst_samples[IG_MAX_POINTS];
    double *speed_samples[IG_MAX_POINTS];
} ig_audit_design_result;

extern const double ig_audit_design_pct[IG_AUDIT_DESIGN_N_PCT];

/* Runs the audit. IG_E_ARG/IG_E_RANGE for bad options (err names it),
 * IG_E_CONFIG for a description the rbd refuses, model errors passed on.
 * Free the result with ig_audit_design_free. */
ig_status ig_audit_design_run(const ig_audit_design_opts *o, ig_audit_design_result *res, char *err, size_t err_len);
void ig_audit_design_free(ig_audit_design_result *res);

/* Allowed speed (m/s) of one point's sample mass under a model, all guarded
 * regions (region == IG_REGION_COUNT) or one region: the curve for the
 * paper model, the closed form for ISO. */
double ig_audit_design_allowed(const ig_audit_design_result *res, ig_audit_model m, int region, double mass_kg);

/* Writes report.md, the CSV and JSON data and the SVG figures into dir
 * (created if missing). false with err set on I/O error. */
bool ig_audit_design_write_report(const ig_audit_design_result *res, const char *dir, char *err, size_t err_len);

#endif

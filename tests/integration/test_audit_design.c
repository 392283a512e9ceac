/* ig-audit design (host_sim/audit/ig_audit_design.h): its answers cross-
 * checked against direct model runs (ig_collision_max_safe_speed,
 * ig_collision_max_safe_mass, ig_rbd_*_d, ig_iso15066_max_safe_speed_d),
 * reproducibility, and the report files. Only the nasal bone, clamped
 * human, is guarded so the fine curve stays quick. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host_sim/audit/ig_audit_design.h"
#include "models/collision/ig_collision_cli.h"
#include "models/iso15066/ig_iso15066.h"
#include "models/rbd/ig_rbd.h"
#include "tests/harness/ig_test.h"

static ig_audit_design_opts opts(int threads)
{
    ig_audit_design_opts o;
    ig_audit_design_opts_default(&o, ig_robot_find("panda"));
    o.samples = 3000u;
    o.seed = 42u;
    o.threads = threads;
    o.quiet = true;
    o.payload_question = false;
    for (int r = 0; r < (int)IG_REGION_COUNT; r++) {
        o.limits.region_guarded[r] = (r == (int)IG_REGION_NASAL);
    }
    o.limits.contact_guarded[IG_CONTACT_FREE] = false;
    o.n_speeds = 2u;
    o.speeds_m_s[0] = 1.0;
    o.speeds_m_s[1] = 1.5;
    return o;
}

static ig_audit_design_result g_res;

static void test_everywhere_speed_matches_the_model_at_the_mass(void)
{
    const ig_audit_limits *L = &g_res.opts.limits;
    for (size_t p = 0u; p < g_res.n_points; p++) {
        const ig_audit_design_point *pt = &g_res.point[p];
        const double m = pt->mass_pct[IG_AUDIT_DESIGN_N_PCT - 1u];
        double v = 0.0;
        ig_status st = ig_collision_max_safe_speed(&L->params, IG_REGION_NASAL, IG_CONTACT_CLAMPED, m,
                                                   L->force_limit_N[IG_REGION_NASAL] / L->uncertainty_factor, 0.0, &v);
        IG_CHECK_EQ_INT(st, IG_OK);
        const double curve = pt->v_everywhere[IG_AUDIT_MODEL_PAPER][IG_REGION_COUNT];
        /* conservative: never above the model at the binding mass (the two
         * searches each err low by at most 1e-4 m/s) */
        IG_CHECK_LE(curve, v + 1.0e-4);
        /* and not more conservative than the model one grid step heavier */
        double v_next = 0.0;
        st = ig_collision_max_safe_speed(&L->params, IG_REGION_NASAL, IG_CONTACT_CLAMPED, m * g_res.opts.curve_ratio,
                                         L->force_limit_N[IG_REGION_NASAL] / L->uncertainty_factor, 0.0, &v_next);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_GE(curve, v_next - 2.0e-4);
        IG_CHECK_NEAR(pt->v_everywhere_direct[IG_AUDIT_MODEL_PAPER], v, 1.0e-12);
        /* ISO: the closed form at the same mass */
        double vi = 0.0;
        st = ig_iso15066_max_safe_speed_d(IG_REGION_NASAL, IG_CONTACT_CLAMPED, m, &vi);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_NEAR(pt->v_everywhere[IG_AUDIT_MODEL_ISO][IG_REGION_COUNT], vi, 1.0e-12);
    }
}

/* the worst configurations reproduce with the rigid-body model alone (what
 * `ig-sim reflect --q ... --dq ...` computes) */
static void test_worst_configurations_reproduce(void)
{
    static ig_rbd_model_d model;
    static ig_rbd_state_d s;
    IG_CHECK_EQ_INT(ig_rbd_model_init_d(&model, ig_robot_find("panda")), IG_OK);
    for (size_t p = 0u; p < g_res.n_points; p++) {
        const ig_audit_design_point *pt = &g_res.point[p];
        IG_CHECK_EQ_U(pt->n_worst, IG_AUDIT_DESIGN_WORST);
        IG_CHECK_NEAR(pt->worst[0].mass_kg, pt->mass_pct[IG_AUDIT_DESIGN_N_PCT - 1u], 1e-12);
        for (size_t k = 0u; k < pt->n_worst; k++) {
            const ig_audit_design_config *c = &pt->worst[k];
            ig_status st = ig_rbd_update_d(&model, c->q, &s);
            IG_CHECK_EQ_INT(st, IG_OK);
            double v[3];
            ig_rbd_point_velocity_d(&s, (uint8_t)p, c->dq, v);
            double m = ig_rbd_reflected_mass_along_d(&s, (uint8_t)p, v);
            IG_CHECK_REL(m, c->mass_kg, 1e-12);
            if (k > 0u) {
                IG_CHECK_LE(c->mass_kg, pt->worst[k - 1u].mass_kg);
            }
        }
    }
}

static void test_design_questions_against_the_model(void)
{
    const ig_audit_limits *L = &g_res.opts.limits;
    for (size_t k = 0u; k < g_res.n_speed_answers; k++) {
        const ig_audit_design_speed_answer *a = &g_res.speed_answer[k];
        double m = 0.0;
        ig_status st = ig_collision_max_safe_mass(&L->params, IG_REGION_NASAL, IG_CONTACT_FREE, a->speed_m_s,
                                                  IG_TOL_NASAL_FORCE_N, 0.0, &m);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_NEAR(a->max_mass_paper_kg, m, 1e-12);
        /* the mass bound is safe at the speed: the model's speed there is at least it */
        double v = 0.0;
        st = ig_collision_max_safe_speed(&L->params, IG_REGION_NASAL, IG_CONTACT_FREE, m, IG_TOL_NASAL_FORCE_N, 0.0, &v);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_GE(v, a->speed_m_s - 2.0e-4);
        /* monitor criterion: the allowed speed at the reported mass is >= the speed */
        if (a->max_mass_monitor_kg > 0.0) {
            double vm = 0.0;
            st = ig_audit_region_speed_exact(L, IG_AUDIT_MODEL_PAPER, IG_REGION_NASAL, a->max_mass_monitor_kg, &vm);
            IG_CHECK_EQ_INT(st, IG_OK);
            IG_CHECK_GE(vm, a->speed_m_s - 2.0e-4);
        }
    }
    for (size_t k = 0u; k < g_res.n_mass_answers; k++) {
        const ig_audit_design_mass_answer *a = &g_res.mass_answer[k];
        if (a->mass_kg > IG_COLLISION_MASS_MAX_KG) {
            continue;
        }
        double v = 0.0;
        ig_status st = ig_collision_max_safe_speed(&L->params, IG_REGION_NASAL, IG_CONTACT_FREE,
                                                   fmax(a->mass_kg, IG_COLLISION_MASS_MIN_KG), IG_TOL_NASAL_FORCE_N,
                                                   0.0, &v);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_NEAR(a->max_speed_paper_m_s, v, 1e-12);
    }
}

static void test_reproducible_whatever_the_threads(void)
{
    static ig_audit_design_result one;
    ig_audit_design_opts o = opts(1);
    o.models = IG_AUDIT_DESIGN_ISO; /* the sweep is what matters here */
    char err[256];
    ig_status st = ig_audit_design_run(&o, &one, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    for (size_t p = 0u; p < g_res.n_points; p++) {
        for (size_t k = 0u; k < IG_AUDIT_DESIGN_N_PCT; k++) {
            IG_CHECK_EQ_DBL(one.point[p].mass_pct[k], g_res.point[p].mass_pct[k]);
            IG_CHECK_EQ_DBL(one.point[p].worst_mass_pct[k], g_res.point[p].worst_mass_pct[k]);
        }
        IG_CHECK_EQ_U(one.point[p].worst[0].sample, g_res.point[p].worst[0].sample);
    }
    ig_audit_design_free(&one);
}

static void test_report_files(void)
{
    char dir[] = "/tmp/ig_audit_design_XXXXXX";
    if (!IG_CHECK(mkdtemp(dir) != NULL)) {
        return;
    }
    char err[256];
    bool ok = ig_audit_design_write_report(&g_res, dir, err, sizeof err);
    IG_CHECK(ok);
    static const char *const files[] = {"report.md", "results.json", "distribution.csv", "worst.csv", "curve.csv",
                                        "allowed_speed_vs_mass.svg", "mass_cdf.svg", "fig11_force_vs_mass.svg",
                                        "fig11_force_vs_speed.svg", "fig11_force_vs_mass.csv"};
    for (size_t i = 0u; i < sizeof files / sizeof files[0]; i++) {
        char path[512];
        (void)snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        FILE *f = fopen(path, "r");
        IG_CHECK_MSG(f != NULL, files[i]);
        if (f != NULL) {
            IG_CHECK(fgetc(f) != EOF);
            (void)fclose(f);
        }
        (void)unlink(path);
    }
    char cmd[600];
    (void)snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    IG_CHECK_EQ_INT(system(cmd), 0);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    ig_audit_design_opts o = opts(2);
    char err[256];
    if (ig_audit_design_run(&o, &g_res, err, sizeof err) != IG_OK) {
        printf("design audit failed: %s\n", err);
    }
    IG_RUN(test_everywhere_speed_matches_the_model_at_the_mass);
    IG_RUN(test_worst_configurations_reproduce);
    IG_RUN(test_design_questions_against_the_model);
    IG_RUN(test_reproducible_whatever_the_threads);
    IG_RUN(test_report_files);
    ig_audit_design_free(&g_res);
    return ig_test_finish();
}

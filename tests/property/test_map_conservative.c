/* Property test: the compiled-in safety map (models/generated) against the
 * full collision model (models/collision) at >= 1,000 random off-grid
 * points (site, contact case, mass, speed), one model run per point:
 *  - force / deflection: the map's bound at (m, v) is never below the
 *    model's peak force there (nor, for the chest, its deflection);
 *  - allowed speed: with the limits set to what the model gives at (m, v)
 *    (force F(m, v), and for the chest deflection D(m, v)), the model's own
 *    largest safe speed is v (the indices grow with speed), so the map's
 *    allowed speed for those limits must not exceed v. This checks "never a
 *    higher allowed speed than the model" at every point without a speed
 *    search, and (v - allowed) / v is the speed the map gives away there:
 *    its worst and mean are printed;
 *  - at a few masses the model's own search (ig_collision_max_safe_speed)
 *    at the default tolerances is compared with the map directly.
 * Masses are drawn log-uniformly over 0.3 .. 2000 kg (below, on and above
 * the grid), speeds uniformly over 0 .. 3 m/s; all draws are floats, the
 * values the firmware would pass. Seeded: every failure reproduces. About
 * 1,100 model runs: a few seconds at -O2, under 20 s under ASan. */
#include "models/collision/ig_collision.h"
#include "models/core/ig_body.h"
#include "models/safety_map/ig_safety_map.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <stdio.h>

#ifndef N_POINTS
#define N_POINTS 1000
#endif
#define N_SPEED_SEARCH 8
#ifndef SEED_FORCE
#define SEED_FORCE 0xC0FFEEu
#endif

static const double k_tol_N[IG_REGION_COUNT] = {IG_TOL_FRONTAL_FORCE_N, IG_TOL_NASAL_FORCE_N, IG_TOL_LARYNX_FORCE_N,
                                                IG_TOL_CHEST_FORCE_N};

static ig_collision_params g_params;

static float draw_mass(ig_test_rng *rng)
{
    return (float)exp(ig_test_rng_uniform(rng, log(0.3), log(2000.0)));
}

static void test_map_validates(void)
{
    IG_CHECK_EQ_INT(ig_safety_map_validate(ig_safety_map_default()), IG_OK);
}

static void test_force_and_speed_never_unsafe(void)
{
    const ig_safety_map *map = ig_safety_map_default();
    ig_test_rng rng;
    ig_test_rng_seed(&rng, SEED_FORCE);
    int force_low = 0;
    int defl_low = 0;
    int speed_high = 0;
    int runs = 0;
    double worst_ratio = 1e300; /* smallest bound / model over the points */
    int give_n = 0;
    double give_sum = 0.0;
    double give_worst = 0.0;
    double give_worst_abs = 0.0;
    int give_site = -1;
    int give_case = -1;
    double give_m = 0.0;
    double give_v = 0.0;
    int op_n = 0; /* points whose limits are at least a quarter of the tolerances */
    double op_sum = 0.0;
    double op_worst = 0.0;
    for (int k = 0; k < N_POINTS; k++) {
        ig_region r = (ig_region)(ig_test_rng_u64(&rng) % IG_REGION_COUNT);
        ig_contact_case c = (ig_contact_case)(ig_test_rng_u64(&rng) % IG_CONTACT_COUNT);
        float m = draw_mass(&rng);
        float v = (float)ig_test_rng_uniform(&rng, 0.0, 3.0);
        ig_injury_indices out;
        if (ig_collision_simulate(&g_params, r, (double)m, (double)v, c, &out, NULL) != IG_OK) {
            IG_CHECK_MSG(false, "the model refused a valid input");
            continue;
        }
        runs++;
        double bound = (double)ig_safety_map_force_upper(map, r, c, m, v);
        if (bound < out.peak_force_N) {
            force_low++;
            printf("  force below model: site %d case %d m %.6g kg v %.6g m/s: map %.6g N, model %.6g N\n", (int)r,
                   (int)c, (double)m, (double)v, bound, out.peak_force_N);
        }
        if (out.peak_force_N > 1.0) {
            worst_ratio = fmin(worst_ratio, bound / out.peak_force_N);
        }
        if (r == IG_REGION_CHEST) {
            double dbound = (double)ig_safety_map_deflection_upper(map, c, m, v);
            if (dbound < out.chest_deflection_mm) {
                defl_low++;
                printf("  deflection below model: case %d m %.6g kg v %.6g m/s: map %.6g mm, model %.6g mm\n", (int)c,
                       (double)m, (double)v, dbound, out.chest_deflection_mm);
            }
        }
        /* the allowed speed for the limits the model reaches at v */
        float lim = (float)out.peak_force_N;
        float dlim = (float)out.chest_deflection_mm;
        if ((lim > 0.0f) && ((r != IG_REGION_CHEST) || (dlim > 0.0f))) {
            float va = ig_safety_map_allowed_speed(map, r, c, m, lim, dlim);
            if (va > v) {
                speed_high++;
                printf("  allowed speed above the model's: site %d case %d m %.6g kg, limits %.6g N / %.6g mm "
                       "(the model at %.6g m/s): map allows %.6g m/s\n",
                       (int)r, (int)c, (double)m, (double)lim, (double)dlim, (double)v, (double)va);
            }
            if ((v > 0.05f) && ((double)m >= 0.5) && ((double)m <= 200.0)) {
                double give = (double)(v - va) / (double)v;
                give_n++;
                give_sum += give;
                bool operating = ((double)lim >= 0.25 * k_tol_N[r]) &&
                                 ((r != IG_REGION_CHEST) || ((double)dlim >= 0.25 * IG_TOL_CHEST_DEFLECTION_MM));
                if (operating) {
                    op_n++;
                    op_sum += give;
                    op_worst = fmax(op_worst, give);
                }
                if (give > give_worst) {
                    give_worst = give;
                    give_worst_abs = (double)(v - va);
                    give_site = (int)r;
                    give_case = (int)c;
                    give_m = (double)m;
                    give_v = (double)v;
                }
            }
        }
    }
    printf("  %d points, %d model runs; smallest map/model force ratio %.6f\n", N_POINTS, runs, worst_ratio);
    printf("  over-conservatism (speed the map gives away, %d points in the grid with v > 0.05 m/s): worst %.2f %% "
           "(%.4f m/s: site %d case %d, %.4g kg at %.3g m/s), mean %.2f %%\n",
           give_n, 100.0 * give_worst, give_worst_abs, give_site, give_case, give_m, give_v,
           100.0 * give_sum / (double)((give_n > 0) ? give_n : 1));
    printf("  of these, %d with limits >= 1/4 of the site's tolerances (the operating range): worst %.2f %%, "
           "mean %.2f %%\n  (the worst cases overall sit in the first speed cell, where the clamped contact's "
           "force climb to the detection threshold is bounded by raised nodes)\n",
           op_n, 100.0 * op_worst, 100.0 * op_sum / (double)((op_n > 0) ? op_n : 1));
    IG_CHECK_EQ_INT(force_low, 0);
    IG_CHECK_EQ_INT(defl_low, 0);
    IG_CHECK_EQ_INT(speed_high, 0);
    IG_CHECK_GE(worst_ratio, 1.0);
}

static void test_allowed_speed_below_model_and_give_away(void)
{
    const ig_safety_map *map = ig_safety_map_default();
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 0xBADCAFEu);
    int above = 0;
    int measured = 0;
    double worst_abs = 0.0;
    double worst_rel = 0.0;
    double sum_rel = 0.0;
    int worst_site = -1;
    double worst_m = 0.0;
    for (int k = 0; k < N_SPEED_SEARCH; k++) {
        ig_region r = (ig_region)(k % IG_REGION_COUNT);
        ig_contact_case c = (ig_contact_case)((k / IG_REGION_COUNT) % IG_CONTACT_COUNT);
        /* within the grid, where the give-away figure means something */
        float m = (float)exp(ig_test_rng_uniform(&rng, log(0.5), log(200.0)));
        double lim = k_tol_N[r];
        double dlim = (r == IG_REGION_CHEST) ? IG_TOL_CHEST_DEFLECTION_MM : 0.0;
        double vm = 0.0;
        if (ig_collision_max_safe_speed(&g_params, r, c, (double)m, lim, dlim, &vm) != IG_OK) {
            IG_CHECK_MSG(false, "max_safe_speed failed");
            continue;
        }
        double va = (double)ig_safety_map_allowed_speed(map, r, c, m, (float)lim, (float)IG_TOL_CHEST_DEFLECTION_MM);
        if (va > vm) {
            above++;
            printf("  map above model: site %d case %d m %.6g kg: map %.6g m/s, model %.6g m/s\n", (int)r, (int)c,
                   (double)m, va, vm);
        }
        /* the map stops at 3 m/s (its grid); compare where the model does too */
        double vm_capped = fmin(vm, (double)IG_SAFETY_MAP_SPEED_MAX_M_S);
        double give = vm_capped - va;
        measured++;
        if (give > worst_abs) {
            worst_abs = give;
            worst_site = (int)r;
            worst_m = (double)m;
        }
        if (vm_capped > 0.05) {
            worst_rel = fmax(worst_rel, give / vm_capped);
            sum_rel += give / vm_capped;
        }
    }
    printf("  over-conservatism at the default tolerances, %d points: worst %.4f m/s (site %d, %.4g kg), "
           "worst %.2f %% of the model's speed, mean %.2f %%\n",
           measured, worst_abs, worst_site, worst_m, 100.0 * worst_rel, 100.0 * sum_rel / (double)measured);
    IG_CHECK_EQ_INT(above, 0);
    IG_CHECK_EQ_INT(measured, N_SPEED_SEARCH);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    ig_collision_params_default(&g_params);
    IG_RUN(test_map_validates);
    IG_RUN(test_force_and_speed_never_unsafe);
    IG_RUN(test_allowed_speed_below_model_and_give_away);
    return ig_test_finish();
}

/* Unit tests of models/collision/ig_collision: input validation, the
 * contact cases, determinism, physical bounds from closed forms, the choice
 * of the fixed step, and the max-safe-speed bisection. */
#include "models/collision/ig_collision.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <string.h>

static void test_refuses_bad_inputs_without_simulating(void)
{
    ig_injury_indices r;
    memset(&r, 0x5a, sizeof r);
    ig_injury_indices before = r;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 0.0, 1.0, IG_CONTACT_FREE, &r, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, -3.0, 1.0, IG_CONTACT_FREE, &r, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 1e6, 1.0, IG_CONTACT_FREE, &r, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 67.0, -0.1, IG_CONTACT_FREE, &r, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 67.0, 10.01, IG_CONTACT_FREE, &r, NULL), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, NAN, 1.0, IG_CONTACT_FREE, &r, NULL),
                    IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 67.0, INFINITY, IG_CONTACT_FREE, &r, NULL),
                    IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_COUNT, 67.0, 1.0, IG_CONTACT_FREE, &r, NULL), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 67.0, 1.0, IG_CONTACT_COUNT, &r, NULL), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 67.0, 1.0, IG_CONTACT_FREE, NULL, NULL), IG_E_ARG);
    IG_CHECK(memcmp(&r, &before, sizeof r) == 0);
    ig_collision_params p;
    ig_collision_params_default(&p);
    p.head_mass_kg = NAN;
    IG_CHECK_EQ_INT(ig_collision_simulate(&p, IG_REGION_NASAL, 67.0, 1.0, IG_CONTACT_FREE, &r, NULL),
                    IG_E_NONFINITE);
    ig_collision_params_default(&p);
    p.step_s = 2e-3; /* too coarse: fewer than 3 samples per a3ms window */
    IG_CHECK_EQ_INT(ig_collision_params_validate(&p), IG_E_RANGE);
    p.step_s = 0.0;
    IG_CHECK_EQ_INT(ig_collision_params_validate(&p), IG_E_RANGE);
    p.step_s = 1e-3; /* the largest bound allowed */
    IG_CHECK_EQ_INT(ig_collision_params_validate(&p), IG_OK);
    ig_collision_params_default(&p);
    IG_CHECK_EQ_INT(ig_collision_params_validate(&p), IG_OK);
}

static void test_zero_speed_gives_no_contact_load(void)
{
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        ig_injury_indices r;
        IG_CHECK_EQ_INT(ig_collision_simulate(NULL, (ig_region)s, 67.0, 0.0, IG_CONTACT_FREE, &r, NULL), IG_OK);
        IG_CHECK_NEAR(r.peak_force_N, 0.0, 1e-9);
        IG_CHECK_NEAR(r.hic36, 0.0, 1e-9);
        /* the neck still carries the head's weight, m_h3 g = 4.5 kg * 9.81 m/s^2 */
        IG_CHECK_NEAR(r.neck_compression_N, 4.5 * 9.81, 0.05);
    }
}

static void test_deterministic_and_reentrant(void)
{
    ig_injury_indices a, b, c;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_LARYNX, 12.0, 1.3, IG_CONTACT_FREE, &a, NULL), IG_OK);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_CHEST, 4.0, 0.7, IG_CONTACT_CLAMPED, &c, NULL), IG_OK);
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_LARYNX, 12.0, 1.3, IG_CONTACT_FREE, &b, NULL), IG_OK);
    IG_CHECK(memcmp(&a, &b, sizeof a) == 0);
}

static void test_clamped_frontal_bounds(void)
{
    /* Body fixed: a free mass into the contact spring peaks at
     * v sqrt(k m); the drive acting until detection can only add to it
     * (paper Table VII, constrained column, is 1.13x this). */
    const double k = 1.0e6, m = 67.0, v = 1.0;
    ig_injury_indices r;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_FRONTAL, m, v, IG_CONTACT_CLAMPED, &r, NULL), IG_OK);
    IG_CHECK_GE(r.peak_force_N, v * sqrt(k * m));
    IG_CHECK_LE(r.peak_force_N, 1.3 * v * sqrt(k * m));
    IG_CHECK_EQ_DBL(r.hic36, 0.0);
    IG_CHECK_EQ_DBL(r.neck_shear_N, 0.0);
}

static void test_clamped_without_drive_is_free_mass(void)
{
    /* Detection at once, no brake: exactly a 67 kg mass on the spring,
     * peak v sqrt(k m) (closed form), to the integrator's accuracy. */
    ig_collision_params p;
    ig_collision_params_default(&p);
    p.detect_force_N = 0.0;
    p.detect_delay_s = 0.0;
    p.brake_decel_m_s2 = 0.0;
    ig_injury_indices r;
    IG_CHECK_EQ_INT(ig_collision_simulate(&p, IG_REGION_NASAL, 67.0, 0.8, IG_CONTACT_CLAMPED, &r, NULL), IG_OK);
    IG_CHECK_REL(r.peak_force_N, 0.8 * sqrt(3.8e4 * 67.0), 1e-4);
    /* contact lasts half a period, pi sqrt(m / k) (separation is located
     * between samples, so far better than the 0.2 ms step) */
    IG_CHECK_REL(r.contact_duration_s, 3.14159265358979 * sqrt(67.0 / 3.8e4), 1e-4);
    /* the same for a light robot on the larynx: a short contact of
     * pi sqrt(0.5 / 2.2e4) = 15 ms, peak between samples */
    IG_CHECK_EQ_INT(ig_collision_simulate(&p, IG_REGION_LARYNX, 0.5, 2.0, IG_CONTACT_CLAMPED, &r, NULL), IG_OK);
    IG_CHECK_REL(r.peak_force_N, 2.0 * sqrt(2.2e4 * 0.5), 1e-4);
    IG_CHECK_REL(r.contact_duration_s, 3.14159265358979 * sqrt(0.5 / 2.2e4), 1e-4);
}

static void test_free_head_reduced_mass_bounds(void)
{
    /* The free head's reduced mass at the frontal bone lies between a free
     * rigid head (1/m + r^2/I, r = 0.12 - 0.0508 m) and one pinned at the
     * O.C. ((I + m l^2) / 0.12^2), so the peak force is within
     * v sqrt(k mu) of those bounds (the drive adds a little). */
    const double m = 4.5, I = 0.024, lc = 0.0508, l = 0.12, k = 1e6, mr = 67.0, v = 1.0;
    double m_free = 1.0 / (1.0 / m + (l - lc) * (l - lc) / I);
    double m_pin = (I + m * lc * lc) / (l * l);
    double mu_lo = m_free * mr / (m_free + mr), mu_hi = m_pin * mr / (m_pin + mr);
    ig_injury_indices r;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_FRONTAL, mr, v, IG_CONTACT_FREE, &r, NULL), IG_OK);
    IG_CHECK_GE(r.peak_force_N, 0.99 * v * sqrt(k * mu_lo));
    IG_CHECK_LE(r.peak_force_N, 1.03 * v * sqrt(k * mu_hi));
}

static void test_trace_is_filled(void)
{
    static ig_collision_sample buf[3000];
    ig_collision_trace tr = {buf, 3000u, 0u, 1u, false};
    ig_injury_indices r;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_FRONTAL, 67.0, 1.0, IG_CONTACT_FREE, &r, &tr), IG_OK);
    IG_CHECK_GT(tr.count, 10u);
    double fmax_tr = 0.0;
    for (size_t i = 0; i < tr.count; i++) {
        fmax_tr = fmax(fmax_tr, buf[i].force_N);
    }
    /* the reported peak includes the Hermite peak between samples: at or
     * above every sample, and a sampled sine (h omega <= 0.08) keeps at
     * least cos(0.04) of its peak */
    IG_CHECK_LE(fmax_tr, r.peak_force_N);
    IG_CHECK_GE(fmax_tr, cos(0.04) * r.peak_force_N);
    IG_CHECK_NEAR(buf[0].robot_pos_m, -0.30, 1e-12);
    IG_CHECK_NEAR(buf[0].robot_vel_m_s, 1.0, 1e-12);
}

static void test_step_choice(void)
{
    ig_collision_params p;
    ig_collision_params_default(&p);
    double h = 0.0;
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            const double masses[] = {0.05, 0.5, 4.0, 67.0, 2000.0};
            double prev = 0.0;
            for (int i = 0; i < 5; i++) {
                IG_CHECK_EQ_INT(ig_collision_step_s(&p, (ig_region)s, masses[i], (ig_contact_case)c, &h), IG_OK);
                /* at most the bound, and a whole fraction of the 3 ms a3ms window */
                IG_CHECK_LE(h, p.step_s);
                double k = 3e-3 / h;
                IG_CHECK_NEAR(k, floor(k + 0.5), 1e-9);
                /* a heavier robot never needs a smaller step */
                IG_CHECK_GE(h, prev);
                prev = h;
                /* the contact spring against the robot alone (body fixed, the
                 * slowest case) is resolved: h sqrt(k / m) <= 0.08 */
                IG_CHECK_LE(h * sqrt(p.site[s].stiffness_N_m / masses[i]), 0.08 + 1e-12);
            }
        }
    }
    /* the free head at the frontal bone: against the pinned head's reduced
     * mass (the lighter bound of test_free_head_reduced_mass_bounds is below
     * it, so the contact mode is at least this fast) */
    const double m = 4.5, I = 0.024, lc = 0.0508, l = 0.12, mr = 67.0;
    double m_pin = (I + m * lc * lc) / (l * l);
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_FRONTAL, mr, IG_CONTACT_FREE, &h), IG_OK);
    IG_CHECK_LE(h * sqrt(1e6 * (1.0 / mr + 1.0 / m_pin)), 0.08);
    /* halving the bound below the step halves the step exactly */
    p.step_s = 0.5 * h;
    double h2 = 0.0;
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_FRONTAL, mr, IG_CONTACT_FREE, &h2), IG_OK);
    IG_CHECK_REL(h2, 0.5 * h, 1e-12);
    /* the soft sites take far larger steps than the frontal bone */
    ig_collision_params_default(&p);
    double h_nose = 0.0, h_front = 0.0;
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_NASAL, mr, IG_CONTACT_FREE, &h_nose), IG_OK);
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_FRONTAL, mr, IG_CONTACT_FREE, &h_front), IG_OK);
    IG_CHECK_GT(h_nose, 2.0 * h_front);
    /* errors as ig_collision_simulate */
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_NASAL, mr, IG_CONTACT_FREE, NULL), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_NASAL, 0.0, IG_CONTACT_FREE, &h), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_NASAL, NAN, IG_CONTACT_FREE, &h), IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_collision_step_s(&p, IG_REGION_COUNT, mr, IG_CONTACT_FREE, &h), IG_E_ARG);
}

static void test_max_safe_speed_brackets_the_limit(void)
{
    double v = 0.0;
    IG_CHECK_EQ_INT(ig_collision_max_safe_speed(NULL, IG_REGION_NASAL, IG_CONTACT_FREE, 67.0, IG_TOL_NASAL_FORCE_N,
                                                0.0, &v),
                    IG_OK);
    ig_injury_indices r;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 67.0, v, IG_CONTACT_FREE, &r, NULL), IG_OK);
    IG_CHECK_LE(r.peak_force_N, IG_TOL_NASAL_FORCE_N); /* the answer is safe ... */
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, 67.0, v + 2e-4, IG_CONTACT_FREE, &r, NULL), IG_OK);
    IG_CHECK_GT(r.peak_force_N, IG_TOL_NASAL_FORCE_N); /* ... and within 2e-4 m/s of unsafe */
    /* chest: the deflection limit binds before the force limit at 67 kg */
    double vf = 0.0, vd = 0.0;
    IG_CHECK_EQ_INT(ig_collision_max_safe_speed(NULL, IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, IG_TOL_CHEST_FORCE_N,
                                                0.0, &vf),
                    IG_OK);
    IG_CHECK_EQ_INT(ig_collision_max_safe_speed(NULL, IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, IG_TOL_CHEST_FORCE_N,
                                                IG_TOL_CHEST_DEFLECTION_MM, &vd),
                    IG_OK);
    IG_CHECK_LE(vd, vf);
    IG_CHECK_EQ_INT(ig_collision_max_safe_speed(NULL, IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, 0.0, 0.0, &vd),
                    IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_collision_max_safe_speed(NULL, IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, NAN, 0.0, &vd),
                    IG_E_NONFINITE);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_refuses_bad_inputs_without_simulating);
    IG_RUN(test_zero_speed_gives_no_contact_load);
    IG_RUN(test_deterministic_and_reentrant);
    IG_RUN(test_clamped_frontal_bounds);
    IG_RUN(test_clamped_without_drive_is_free_mass);
    IG_RUN(test_free_head_reduced_mass_bounds);
    IG_RUN(test_trace_is_filled);
    IG_RUN(test_step_choice);
    IG_RUN(test_max_safe_speed_brackets_the_limit);
    return ig_test_finish();
}

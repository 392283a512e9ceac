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

/* The clamped case in closed form (docs/model.md, "Constrained case"), for
 * a contact normal along the motion (the penetration is the robot's travel
 * x from the touch). Until the stop it is linear: robot mass m on the
 * contact spring k, driven by the PD law tracking the ramp that starts at
 * the touch with zero error,
 *   m x'' = k_p (v t - x) + k_d (v - x') - k x,  x(0) = 0, x'(0) = v,
 * k_p = m w^2, k_d = 2 zeta m w, solved as x = a t + b + e^(-s t) (A cos(w_d
 * t) + B sin(w_d t)). The stop comes at t_s = (time k x reaches the
 * detection force) + the delay; from then on the drive is off and the
 * brake's constant force F_b opposes the motion: m x'' = -k x - F_b, whose
 * largest x, reached when the robot comes to rest, is
 *   -F_b / k + sqrt((x_s + F_b / k)^2 + (v_s / w_c)^2),  w_c = sqrt(k / m).
 * Returns k times that (the peak force). Requires the robot to still be
 * advancing at t_s (checked by the caller through *v_stop). */
typedef struct {
    double a, b, sg, wd, A, B;
} linear_phase;

static double lp_x(const linear_phase *L, double t)
{
    return L->a * t + L->b + exp(-L->sg * t) * (L->A * cos(L->wd * t) + L->B * sin(L->wd * t));
}

static double lp_v(const linear_phase *L, double t)
{
    double c = cos(L->wd * t), sn = sin(L->wd * t);
    return L->a + exp(-L->sg * t) * ((-L->sg * L->A + L->wd * L->B) * c + (-L->sg * L->B - L->wd * L->A) * sn);
}

static double clamped_closed_form_peak(double m, double k, double v, const ig_collision_params *p, double *v_stop)
{
    const double w = p->drive_bandwidth_rad_s;
    const double kp = m * w * w, kd = 2.0 * p->drive_damping_ratio * m * w;
    linear_phase L;
    L.a = kp * v / (kp + k);
    L.b = kd * (v - L.a) / (kp + k);
    L.sg = kd / (2.0 * m);
    L.wd = sqrt((kp + k) / m - L.sg * L.sg);
    L.A = -L.b;
    L.B = (v - L.a + L.sg * L.A) / L.wd;
    /* detection: k x(t) = detect_force_N, x rising from 0 (bisection) */
    double lo = 0.0, hi = 2.0 * p->detect_force_N / (k * v);
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (k * lp_x(&L, mid) < p->detect_force_N) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    const double ts = 0.5 * (lo + hi) + p->detect_delay_s;
    const double xs = lp_x(&L, ts), vs = lp_v(&L, ts);
    *v_stop = vs;
    const double fb = m * p->brake_decel_m_s2, wc = sqrt(k / m);
    return k * (-fb / k + sqrt((xs + fb / k) * (xs + fb / k) + (vs / wc) * (vs / wc)));
}

static void test_clamped_frontal_closed_form(void)
{
    /* Body fixed, frontal bone with its normal along the motion (tilt 0),
     * default drive and stop. Tolerance: the integrator's stated accuracy
     * for the peak force (docs/model.md, "Integrator convergence": within
     * 0.0005 % of a run at h/8), taken as 1e-4. */
    ig_collision_params p;
    ig_collision_params_default(&p);
    p.site[IG_REGION_FRONTAL].normal_tilt_deg = 0.0;
    const double k = p.site[IG_REGION_FRONTAL].stiffness_N_m, m = 67.0;
    const double speeds[] = {0.5, 1.0, 2.0};
    for (int i = 0; i < 3; i++) {
        const double v = speeds[i];
        double v_stop = 0.0;
        double f = clamped_closed_form_peak(m, k, v, &p, &v_stop);
        IG_CHECK_GT(v_stop, 0.0); /* still advancing at the stop: the brake phase is one arc */
        ig_injury_indices r;
        IG_CHECK_EQ_INT(ig_collision_simulate(&p, IG_REGION_FRONTAL, m, v, IG_CONTACT_CLAMPED, &r, NULL), IG_OK);
        IG_CHECK_REL(r.peak_force_N, f, 1e-4);
        /* and the drive only adds to the free mass's v sqrt(k m) */
        IG_CHECK_GT(r.peak_force_N, v * sqrt(k * m));
        IG_CHECK_EQ_DBL(r.hic36, 0.0);
        IG_CHECK_EQ_DBL(r.neck_shear_N, 0.0);
    }
    /* the same closed form for the soft nasal contact, where the stop comes
     * long before the peak (quarter period 66 ms) and the brake shapes it */
    const double kn = p.site[IG_REGION_NASAL].stiffness_N_m;
    for (int i = 0; i < 3; i++) {
        double v_stop = 0.0;
        double f = clamped_closed_form_peak(m, kn, speeds[i], &p, &v_stop);
        IG_CHECK_GT(v_stop, 0.0);
        ig_injury_indices r;
        IG_CHECK_EQ_INT(ig_collision_simulate(&p, IG_REGION_NASAL, m, speeds[i], IG_CONTACT_CLAMPED, &r, NULL), IG_OK);
        IG_CHECK_REL(r.peak_force_N, f, 1e-4);
    }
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
    /* Closed-form bounds, no slack (issue 15, item 6). With the contact
     * normal along the motion (tilt 0) the head chain's effective mass at the
     * frontal bone lies between a free rigid head (1/m + r^2/I, r = 0.12 -
     * 0.0508 m) and one pinned at the O.C. ((I + m l^2) / 0.12^2): adding a
     * constraint can only raise an effective mass. Lower bound: the free head
     * against the robot's 67 kg, v sqrt(k mu); the drive only adds (it pushes
     * while the robot lags its reference). Upper bound: the pinned head
     * against a robot that cannot be slowed, v sqrt(k m_pin); the
     * critically damped drive does not drive the robot above v within the
     * contact (its catch-up comes after ~1/w = 32 ms, the contact lasts ~5). */
    const double m = 4.5, I = 0.024, lc = 0.0508, l = 0.12, k = 1e6;
    double m_free = 1.0 / (1.0 / m + (l - lc) * (l - lc) / I);
    double m_pin = (I + m * lc * lc) / (l * l);
    ig_collision_params p;
    ig_collision_params_default(&p);
    p.site[IG_REGION_FRONTAL].normal_tilt_deg = 0.0;
    const double masses[] = {4.0, 67.0}, speeds[] = {0.5, 1.0, 2.0};
    for (int i = 0; i < 2; i++) {
        const double mr = masses[i], mu_lo = m_free * mr / (m_free + mr);
        for (int j = 0; j < 3; j++) {
            const double v = speeds[j];
            ig_injury_indices r;
            IG_CHECK_EQ_INT(ig_collision_simulate(&p, IG_REGION_FRONTAL, mr, v, IG_CONTACT_FREE, &r, NULL), IG_OK);
            IG_CHECK_GE(r.peak_force_N, v * sqrt(k * mu_lo));
            IG_CHECK_LE(r.peak_force_N, v * sqrt(k * m_pin));
        }
    }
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
    IG_RUN(test_clamped_frontal_closed_form);
    IG_RUN(test_clamped_without_drive_is_free_mass);
    IG_RUN(test_free_head_reduced_mass_bounds);
    IG_RUN(test_trace_is_filled);
    IG_RUN(test_step_choice);
    IG_RUN(test_max_safe_speed_brackets_the_limit);
    return ig_test_finish();
}

/* Unit tests of models/iso15066: ISO/TS 15066 Annex A two-body limits.
 * Expected values are computed here from the Annex A formula with the
 * Table A.2/A.3 numbers typed from the standard's tables (the inputs, not
 * results), and compared with the derived example table of the reference
 * notes (transient v_max at 4 / 12 / 67 kg, rounded to 0.01 m/s). */
#include "models/iso15066/ig_iso15066.h"
#include "tests/harness/ig_test.h"

#include <math.h>
#include <string.h>

/* ISO/TS 15066 Table A.2 F_s (N) and Table A.3 k (N/mm), m_H (kg) */
typedef struct {
    ig_iso_region r;
    double fs_n;
    double k_n_mm;
    double mh_kg;
} iso_input;
static const iso_input k_inputs[IG_ISO_REGION_COUNT] = {
    {IG_ISO_SKULL_FOREHEAD, 130, 150, 4.4}, {IG_ISO_FACE, 65, 75, 4.4},          {IG_ISO_NECK, 150, 50, 1.2},
    {IG_ISO_BACK_SHOULDERS, 210, 35, 40},   {IG_ISO_CHEST, 140, 25, 40},         {IG_ISO_ABDOMEN, 110, 10, 40},
    {IG_ISO_PELVIS, 180, 25, 40},           {IG_ISO_UPPER_ARM_ELBOW, 150, 30, 3}, {IG_ISO_LOWER_ARM_WRIST, 160, 40, 2},
    {IG_ISO_HAND_FINGERS, 140, 75, 0.6},    {IG_ISO_THIGHS_KNEES, 220, 50, 75},  {IG_ISO_LOWER_LEGS, 130, 60, 75},
};

/* v = F / sqrt(mu k), mu = (1/m_H + 1/m_R)^-1 (A.4), independently coded */
static double v_formula(const iso_input *in, double m_r, double force)
{
    double mu = 1.0 / (1.0 / in->mh_kg + 1.0 / m_r);
    return force / sqrt(mu * in->k_n_mm * 1000.0);
}

static void test_region_data_matches_tables(void)
{
    for (int i = 0; i < (int)IG_ISO_REGION_COUNT; i++) {
        ig_iso_region_data_d d;
        IG_CHECK_EQ_INT(ig_iso15066_region_data_d(k_inputs[i].r, &d), IG_OK);
        IG_CHECK_EQ_DBL(d.quasi_static_force_N, k_inputs[i].fs_n);
        IG_CHECK_EQ_DBL(d.spring_N_m, k_inputs[i].k_n_mm * 1000.0);
        IG_CHECK_EQ_DBL(d.effective_mass_kg, k_inputs[i].mh_kg);
        bool head = (k_inputs[i].r == IG_ISO_SKULL_FOREHEAD) || (k_inputs[i].r == IG_ISO_FACE);
        IG_CHECK(d.transient_permitted == !head);
        /* footnote c: transient = 2 x quasi-static; none for skull/face */
        IG_CHECK_EQ_DBL(d.transient_force_N, head ? k_inputs[i].fs_n : 2.0 * k_inputs[i].fs_n);
    }
    ig_iso_region_data_f f;
    IG_CHECK_EQ_INT(ig_iso15066_region_data_f(IG_ISO_REGION_COUNT, &f), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_iso15066_region_data_f(IG_ISO_NECK, NULL), IG_E_ARG);
}

static void test_v_max_matches_formula_everywhere(void)
{
    static const double masses[] = {0.3, 1.0, 4.0, 12.0, 67.0, 250.0, 9999.0};
    for (int i = 0; i < (int)IG_ISO_REGION_COUNT; i++) {
        for (size_t k = 0; k < sizeof masses / sizeof masses[0]; k++) {
            for (int tr = 0; tr < 2; tr++) {
                bool head = (k_inputs[i].r == IG_ISO_SKULL_FOREHEAD) || (k_inputs[i].r == IG_ISO_FACE);
                double force = ((tr == 1) && !head) ? 2.0 * k_inputs[i].fs_n : k_inputs[i].fs_n;
                double expect = v_formula(&k_inputs[i], masses[k], force);
                double got_d = ig_iso15066_v_max_d(k_inputs[i].r, masses[k], tr == 1);
                float got_f = ig_iso15066_v_max_f(k_inputs[i].r, (float)masses[k], tr == 1);
                IG_CHECK_REL(got_d, expect, 1e-12);
                IG_CHECK_REL((double)got_f, expect, 1e-5);
                /* errs low */
                IG_CHECK_LE(got_d, expect);
                IG_CHECK_LE((double)got_f, expect);
            }
        }
    }
}

/* The reference notes' derived example (transient, F_T = 2 F_s):
 * chest 0.93 / 0.58 / 0.35 m/s at 4 / 12 / 67 kg; neck 1.40, upper arm 1.32,
 * hands 1.42, face (if 2F were allowed) 0.33 m/s at 4 kg. */
static void test_reference_example_table(void)
{
    IG_CHECK_NEAR(ig_iso15066_v_max_d(IG_ISO_CHEST, 4.0, true), 0.93, 0.005);
    IG_CHECK_NEAR(ig_iso15066_v_max_d(IG_ISO_CHEST, 12.0, true), 0.58, 0.005);
    IG_CHECK_NEAR(ig_iso15066_v_max_d(IG_ISO_CHEST, 67.0, true), 0.35, 0.005);
    IG_CHECK_NEAR(ig_iso15066_v_max_d(IG_ISO_NECK, 4.0, true), 1.40, 0.005);
    IG_CHECK_NEAR(ig_iso15066_v_max_d(IG_ISO_UPPER_ARM_ELBOW, 4.0, true), 1.32, 0.005);
    IG_CHECK_NEAR(ig_iso15066_v_max_d(IG_ISO_HAND_FINGERS, 4.0, true), 1.42, 0.005);
    /* face: ISO gives no transient limit, so the function uses F_s and the
     * speed is half of what a hypothetical 2 F_s would give (0.33 m/s) */
    double face = ig_iso15066_v_max_d(IG_ISO_FACE, 4.0, true);
    IG_CHECK_NEAR(2.0 * face, 0.33, 0.005);
    IG_CHECK_EQ_DBL(face, ig_iso15066_v_max_d(IG_ISO_FACE, 4.0, false));
    /* the same cases computed from the formula itself */
    IG_CHECK_REL(ig_iso15066_v_max_d(IG_ISO_CHEST, 67.0, true), v_formula(&k_inputs[IG_ISO_CHEST], 67.0, 280.0),
                 1e-12);
}

/* E = F^2/(2k) (A.4); the reference's transient energies: chest 1.57 J,
 * neck 0.90 J, upper arm 1.5 J, lower arm 1.28 J, hands 0.52 J. And the two
 * forms agree: 1/2 mu v_max^2 == E. */
static void test_energy_form(void)
{
    IG_CHECK_NEAR(ig_iso15066_energy_limit_J_d(IG_ISO_CHEST, true), 1.57, 0.005);
    IG_CHECK_NEAR(ig_iso15066_energy_limit_J_d(IG_ISO_NECK, true), 0.90, 0.005);
    IG_CHECK_NEAR(ig_iso15066_energy_limit_J_d(IG_ISO_UPPER_ARM_ELBOW, true), 1.5, 0.005);
    IG_CHECK_NEAR(ig_iso15066_energy_limit_J_d(IG_ISO_LOWER_ARM_WRIST, true), 1.28, 0.005);
    IG_CHECK_NEAR(ig_iso15066_energy_limit_J_d(IG_ISO_HAND_FINGERS, true), 0.52, 0.005);
    for (int i = 0; i < (int)IG_ISO_REGION_COUNT; i++) {
        double mu = ig_iso15066_reduced_mass_kg_d(k_inputs[i].r, 12.0);
        IG_CHECK_REL(mu, 1.0 / (1.0 / k_inputs[i].mh_kg + 1.0 / 12.0), 1e-12);
        double v = ig_iso15066_v_max_d(k_inputs[i].r, 12.0, false);
        IG_CHECK_REL(0.5 * mu * v * v, ig_iso15066_energy_limit_J_d(k_inputs[i].r, false), 1e-9);
    }
    IG_CHECK_EQ_DBL(ig_iso15066_energy_limit_J_d(IG_ISO_REGION_COUNT, false), 0.0);
}

static void test_region_mapping_and_names(void)
{
    IG_CHECK_EQ_INT(ig_iso15066_region_for(IG_REGION_NASAL), IG_ISO_FACE);
    IG_CHECK_EQ_INT(ig_iso15066_region_for(IG_REGION_LARYNX), IG_ISO_NECK);
    IG_CHECK_EQ_INT(ig_iso15066_region_for(IG_REGION_CHEST), IG_ISO_CHEST);
    IG_CHECK_EQ_INT(ig_iso15066_region_for(IG_REGION_FRONTAL), IG_ISO_SKULL_FOREHEAD);
    IG_CHECK_EQ_INT(ig_iso15066_region_for(IG_REGION_COUNT), IG_ISO_REGION_COUNT);
    for (int i = 0; i < (int)IG_ISO_REGION_COUNT; i++) {
        IG_CHECK_EQ_INT(ig_iso15066_region_parse(ig_iso15066_region_name((ig_iso_region)i)), i);
    }
    IG_CHECK_EQ_INT(ig_iso15066_region_parse("nose"), IG_ISO_FACE);
    IG_CHECK_EQ_INT(ig_iso15066_region_parse("larynx"), IG_ISO_NECK);
    IG_CHECK_EQ_INT(ig_iso15066_region_parse("frontal"), IG_ISO_SKULL_FOREHEAD);
    IG_CHECK_EQ_INT(ig_iso15066_region_parse("hand"), IG_ISO_HAND_FINGERS);
    IG_CHECK_EQ_INT(ig_iso15066_region_parse("ches"), IG_ISO_REGION_COUNT);
    IG_CHECK_EQ_INT(ig_iso15066_region_parse("chestx"), IG_ISO_REGION_COUNT);
    IG_CHECK_EQ_INT(ig_iso15066_region_parse(""), IG_ISO_REGION_COUNT);
    IG_CHECK_EQ_INT(ig_iso15066_region_parse(NULL), IG_ISO_REGION_COUNT);
    IG_CHECK_STR(ig_iso15066_region_name(IG_ISO_REGION_COUNT), "invalid");
    IG_CHECK(!ig_iso15066_transient_permitted(IG_ISO_FACE));
    IG_CHECK(!ig_iso15066_transient_permitted(IG_ISO_SKULL_FOREHEAD));
    IG_CHECK(ig_iso15066_transient_permitted(IG_ISO_NECK));
    IG_CHECK(!ig_iso15066_transient_permitted(IG_ISO_REGION_COUNT));
}

static void test_invalid_inputs_give_zero_speed(void)
{
    IG_CHECK_EQ_DBL(ig_iso15066_v_max_d(IG_ISO_CHEST, 0.0, true), 0.0);
    IG_CHECK_EQ_DBL(ig_iso15066_v_max_d(IG_ISO_CHEST, -1.0, true), 0.0);
    IG_CHECK_EQ_DBL(ig_iso15066_v_max_d(IG_ISO_CHEST, NAN, true), 0.0);
    IG_CHECK_EQ_DBL(ig_iso15066_v_max_f(IG_ISO_CHEST, INFINITY, true), 0.0);
    IG_CHECK_EQ_DBL(ig_iso15066_v_max_d(IG_ISO_CHEST, 1.0e4 * 1.001, true), 0.0);
    IG_CHECK_EQ_DBL(ig_iso15066_v_max_d(IG_ISO_REGION_COUNT, 5.0, true), 0.0);
    IG_CHECK_EQ_DBL(ig_iso15066_reduced_mass_kg_d(IG_ISO_CHEST, 0.0), 0.0);
    IG_CHECK_EQ_DBL(ig_iso15066_force_limit_N_d(IG_ISO_REGION_COUNT, true), 0.0);
}

static void test_paper_shaped_interface(void)
{
    double v = -1.0;
    IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d(IG_REGION_CHEST, IG_CONTACT_FREE, 67.0, &v), IG_OK);
    IG_CHECK_EQ_DBL(v, ig_iso15066_v_max_d(IG_ISO_CHEST, 67.0, true));
    IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d(IG_REGION_LARYNX, IG_CONTACT_CLAMPED, 67.0, &v), IG_OK);
    IG_CHECK_EQ_DBL(v, ig_iso15066_v_max_d(IG_ISO_NECK, 67.0, false));
    v = -1.0;
    IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d(IG_REGION_COUNT, IG_CONTACT_FREE, 67.0, &v), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d(IG_REGION_CHEST, IG_CONTACT_COUNT, 67.0, &v), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d(IG_REGION_CHEST, IG_CONTACT_FREE, NAN, &v), IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d(IG_REGION_CHEST, IG_CONTACT_FREE, -2.0, &v), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d(IG_REGION_CHEST, IG_CONTACT_FREE, 2.0, NULL), IG_E_ARG);
    IG_CHECK_EQ_DBL(v, -1.0); /* not written on error */

    /* peak force at v_max equals the limit (the two forms are inverses) */
    for (int s = 0; s < (int)IG_REGION_COUNT; s++) {
        for (int c = 0; c < (int)IG_CONTACT_COUNT; c++) {
            double vm;
            double f;
            double lim;
            IG_CHECK_EQ_INT(ig_iso15066_max_safe_speed_d((ig_region)s, (ig_contact_case)c, 12.0, &vm), IG_OK);
            IG_CHECK_EQ_INT(ig_iso15066_peak_force_d((ig_region)s, (ig_contact_case)c, 12.0, vm, &f, &lim), IG_OK);
            IG_CHECK_REL(f, lim, 1e-12);
            float ff;
            float limf;
            IG_CHECK_EQ_INT(ig_iso15066_peak_force_f((ig_region)s, (ig_contact_case)c, 12.0f, 1.0f, &ff, &limf), IG_OK);
            IG_CHECK_EQ_INT(ig_iso15066_peak_force_d((ig_region)s, (ig_contact_case)c, 12.0, 1.0, &f, &lim), IG_OK);
            IG_CHECK_GE((double)ff, f / (1.0 + 8.0 * 2.220446049250313e-16)); /* float errs high */
        }
    }
    double f;
    double lim;
    IG_CHECK_EQ_INT(ig_iso15066_peak_force_d(IG_REGION_CHEST, IG_CONTACT_FREE, 12.0, 10.5, &f, &lim), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_iso15066_peak_force_d(IG_REGION_CHEST, IG_CONTACT_FREE, 12.0, -0.1, &f, &lim), IG_E_RANGE);
    IG_CHECK_EQ_INT(ig_iso15066_peak_force_d(IG_REGION_CHEST, IG_CONTACT_FREE, 12.0, NAN, &f, &lim), IG_E_NONFINITE);
    IG_CHECK_EQ_INT(ig_iso15066_peak_force_d(IG_REGION_CHEST, IG_CONTACT_FREE, 12.0, 1.0, NULL, &lim), IG_E_ARG);
}

/* float never above double (the safe side), over a dense sweep */
static void test_float_errs_low_sweep(void)
{
    int above = 0;
    for (int i = 0; i < (int)IG_ISO_REGION_COUNT; i++) {
        for (int k = 0; k < 4000; k++) {
            float m = (float)(0.05 * pow(10.0, (double)k / 1000.0));
            for (int tr = 0; tr < 2; tr++) {
                double exact = v_formula(&k_inputs[i], (double)m,
                                         ig_iso15066_force_limit_N_d(k_inputs[i].r, tr == 1));
                if ((double)ig_iso15066_v_max_f(k_inputs[i].r, m, tr == 1) > exact) {
                    above++;
                }
            }
        }
    }
    IG_CHECK_EQ_INT(above, 0);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_region_data_matches_tables);
    IG_RUN(test_v_max_matches_formula_everywhere);
    IG_RUN(test_reference_example_table);
    IG_RUN(test_energy_form);
    IG_RUN(test_region_mapping_and_names);
    IG_RUN(test_invalid_inputs_give_zero_speed);
    IG_RUN(test_paper_shaped_interface);
    IG_RUN(test_float_errs_low_sweep);
    return ig_test_finish();
}

/* The plant without a monitor (drives follow the request): determinism,
 * the motion controller's Cartesian line and speed, and the contact
 * evaluation against an independent call of the collision model. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host_sim/plant/ig_plant.h"
#include "tests/harness/ig_test.h"

static ig_plant pa;
static ig_plant pb;
static ig_scenario scn;

/* the demo's geometry: a lateral sweep at x = 0.6, z = 0.45 toward a human
 * seated beside the robot (host_sim/scenarios/human_side.txt) */
static const char *approach =
    "robot panda\n"
    "duration_s 3.2\n"
    "start 0 -0.3 0 -2.2 0 2.0 0.8\n"
    "drive noise_rad 2e-5 vel_noise_rad_s 1e-3\n"
    "move_cart 0.6 -0.4 0.45 speed 0.4 accel 2\n"
    "pause 0.3\n"
    "move_cart 0.6 0.55 0.45 speed 1.5 accel 8 timeout_s 1.5\n";

static void side_human(ig_plant_human *h)
{
    char err[256];
    IG_CHECK_EQ_INT(ig_plant_human_load("host_sim/scenarios/human_side.txt", h, err, sizeof err), IG_OK);
}

static void load(const char *text)
{
    char err[256];
    ig_status st = ig_scenario_parse(text, strlen(text), "t.scn", &scn, err, sizeof err);
    IG_CHECK_EQ_INT(st, IG_OK);
    if (st != IG_OK) {
        printf("%s\n", err);
    }
}

static void run(ig_plant *p, double until_s)
{
    ig_plant_tx tx;
    ig_plant_rx rx;
    memset(&rx, 0, sizeof rx);
    while (!ig_plant_finished(p) && p->t_s < until_s) {
        ig_plant_cycle_begin(p, &tx);
        ig_plant_cycle_end(p, &rx);
    }
}

static void test_deterministic(void)
{
    load(approach);
    ig_plant_human h;
    side_human(&h);
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK(r != NULL);
    IG_CHECK_EQ_INT(ig_plant_init(&pa, r, &scn, &h, 7u), IG_OK);
    IG_CHECK_EQ_INT(ig_plant_init(&pb, r, &scn, &h, 7u), IG_OK);
    pa.bypass_monitor = pb.bypass_monitor = true;
    run(&pa, 1e9);
    run(&pb, 1e9);
    IG_CHECK_EQ_U(pa.hash, pb.hash);
    IG_CHECK_EQ_U(pa.cycle, pb.cycle);
    /* another seed gives other encoder noise, hence another trace */
    IG_CHECK_EQ_INT(ig_plant_init(&pb, r, &scn, &h, 8u), IG_OK);
    pb.bypass_monitor = true;
    run(&pb, 1e9);
    IG_CHECK(pa.hash != pb.hash);
}

/* The first move ends at its target; the second reaches the requested
 * 1.5 m/s before it touches the nose; the contact event agrees with an
 * independent evaluation of the model at the event's mass and speed. */
static void test_line_speed_and_contact(void)
{
    load(approach);
    ig_plant_human h;
    side_human(&h);
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_plant_init(&pa, r, &scn, &h, 1u), IG_OK);
    pa.bypass_monitor = true;
    while (pa.motion.step == 0 && !ig_plant_finished(&pa)) {
        run(&pa, pa.t_s + 0.5 * pa.dt_s);
    }
    IG_CHECK_EQ_INT(pa.motion.step, 1); /* first move done: in the pause */
    IG_CHECK_NEAR(pa.st.point_pos_m[0][0], 0.6, 0.003);
    IG_CHECK_NEAR(pa.st.point_pos_m[0][1], -0.4, 0.003);
    IG_CHECK_NEAR(pa.st.point_pos_m[0][2], 0.45, 0.003);
    double vmax = 0.0;
    while (!ig_plant_finished(&pa) && !pa.contact.happened) {
        run(&pa, pa.t_s + 0.5 * pa.dt_s);
        double v = ig_plant_point_speed(&pa, 0);
        vmax = fmax(vmax, v);
        /* on the line x = 0.6, z = 0.45 within a few mm */
        if (pa.motion.step == 2) {
            IG_CHECK_LT(fabs(pa.st.point_pos_m[0][0] - 0.6), 0.01);
            IG_CHECK_LT(fabs(pa.st.point_pos_m[0][2] - 0.45), 0.01);
        }
    }
    IG_CHECK(pa.contact.happened);
    IG_CHECK_EQ_INT(pa.contact.region, IG_REGION_NASAL);
    IG_CHECK_EQ_INT(pa.contact.point, 0);
    IG_CHECK_NEAR(vmax, 1.5, 0.03);
    IG_CHECK_NEAR(pa.contact.speed_m_s, 1.5, 0.03);
    /* an independent evaluation at the same inputs gives the same indices */
    ig_injury_indices ind;
    IG_CHECK_EQ_INT(ig_collision_simulate(NULL, IG_REGION_NASAL, pa.contact.mass_kg, pa.contact.speed_m_s,
                                          IG_CONTACT_FREE, &ind, NULL),
                    IG_OK);
    IG_CHECK_EQ_DBL(ind.peak_force_N, pa.contact.ind.peak_force_N);
    IG_CHECK_EQ_DBL(pa.contact.tolerance_N, IG_TOL_NASAL_FORCE_N);
    IG_CHECK_EQ_INT(pa.contact.within_tolerance, ind.peak_force_N <= IG_TOL_NASAL_FORCE_N);
    /* the reflected mass is the model's along the motion at that instant,
     * so it lies between the lightest and heaviest direction of the point */
    IG_CHECK_GT(pa.contact.mass_kg, 0.5);
    IG_CHECK_LE(pa.contact.mass_kg, ig_rbd_worst_reflected_mass_d(&pa.st, 0) * (1.0 + 1e-9));
    printf("  open loop: contact %s at %.3f m/s, %.2f kg -> %.0f N (tolerance %.0f N)\n",
           ig_plant_region_name(pa.contact.region), pa.contact.speed_m_s, pa.contact.mass_kg,
           pa.contact.ind.peak_force_N, pa.contact.tolerance_N);
}

/* Payload steps mount the payload on the plant's model: the reflected mass
 * does not get lighter (a heavier payload never lowers it). */
static void test_payload(void)
{
    load("robot panda\nduration_s 1\nstart 0 -0.3 0 -2.2 0 2.0 0.8\npause 0.1\npayload 2.0 com 0 0 0.05\n"
         "pause 0.3\n");
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_plant_init(&pa, r, &scn, NULL, 1u), IG_OK);
    double u[3] = {1, 0, 0};
    double m0 = ig_rbd_reflected_mass_along_d(&pa.st, 0, u);
    bool saw_request = false;
    ig_plant_tx tx;
    ig_plant_rx rx;
    memset(&rx, 0, sizeof rx);
    while (!ig_plant_finished(&pa)) {
        ig_plant_cycle_begin(&pa, &tx);
        saw_request = saw_request || (tx.payload_request && tx.payload_kg == 2.0);
        ig_plant_cycle_end(&pa, &rx);
    }
    IG_CHECK(saw_request);
    double m1 = ig_rbd_reflected_mass_along_d(&pa.st, 0, u);
    IG_CHECK_GT(m1, m0 + 1.0);
}

/* Faults on the measured values: NaN and an out-of-range position. */
static void test_value_faults(void)
{
    load("robot panda\nduration_s 0.5\nfault nan joint 2 at 0.1 for 0.05\nfault range joint all at 0.3 value 9\n");
    const ig_robot_desc *r = ig_robot_find("panda");
    IG_CHECK_EQ_INT(ig_plant_init(&pa, r, &scn, NULL, 1u), IG_OK);
    ig_plant_tx tx;
    ig_plant_rx rx;
    memset(&rx, 0, sizeof rx);
    int nan_cycles = 0;
    int range_cycles = 0;
    while (!ig_plant_finished(&pa)) {
        ig_plant_cycle_begin(&pa, &tx);
        if (isnan(tx.q_meas[2])) {
            nan_cycles++;
            IG_CHECK(isfinite(tx.q_meas[1]));
        }
        if (tx.q_meas[0] == 9.0 && tx.q_meas[6] == 9.0) {
            range_cycles++;
        }
        ig_plant_cycle_end(&pa, &rx);
    }
    IG_CHECK_EQ_INT(nan_cycles, 50); /* 0.05 s at 1 kHz */
    IG_CHECK_EQ_INT(range_cycles, 1); /* for 0: one cycle */
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_deterministic);
    IG_RUN(test_line_speed_and_contact);
    IG_RUN(test_payload);
    IG_RUN(test_value_faults);
    return ig_test_finish();
}

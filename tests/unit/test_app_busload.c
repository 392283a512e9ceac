/* The bus-load figure is one calculation: ig_app_init refuses with exactly
 * the figure ig_app_bus_load gives (which build/ig-proto-busload prints into
 * the docs), for every shipped robot, profile, bus and rate; and the figure
 * agrees with an independent count of the frames the app sends and
 * receives, each at the worst-case stuffed length 8n + 47 + (34 + 8n - 1)/4
 * bits (classic 11-bit, Linux can_frame_bits()). */
#include "firmware/app/ig_app.h"
#include "firmware/protocol/ig_busload.h"
#include "hal/sim/ig_sim_bus.h"
#include "models/rbd/ig_robot.h"
#include "tests/harness/ig_test.h"

static ig_sim_bus bus;
static ig_app app;
static ig_app_config cfg;

static double bits(unsigned n)
{
    return 8.0 * n + 47.0 + (double)((34u + 8u * n - 1u) / 4u);
}

static void setup(const char *robot, ig_app_profile p, unsigned rate, uint32_t bps, bool gateway)
{
    IG_CHECK_EQ_INT(ig_app_config_default(&cfg, ig_robot_find(robot), p, rate), IG_OK);
    cfg.bus.nominal_bps = bps;
    cfg.cia402_gateway = gateway;
    if (gateway) {
        ig_cia402_config_supervise(&cfg.cia402);
    }
}

static void test_init_refuses_with_the_same_figure(void)
{
    const char *robots[] = {"panda", "ur5e", "iiwa14"};
    const unsigned rates[] = {100u, 250u, 500u, 1000u};
    const uint32_t rates_bps[] = {500000u, 1000000u};
    unsigned refused = 0, fits = 0;
    for (unsigned r = 0; r < 3; r++) {
        for (unsigned m = 0; m < 3; m++) {
            for (unsigned k = 0; k < 4; k++) {
                for (unsigned b = 0; b < 2; b++) {
                    setup(robots[r], (m == 0) ? IG_APP_PROFILE_NATIVE : IG_APP_PROFILE_CIA402, rates[k], rates_bps[b],
                          m == 2);
                    ig_app_bus_load_result res;
                    IG_CHECK_EQ_INT(ig_app_bus_load(&cfg, &res), IG_OK);
                    ig_sim_bus_init(&bus, 0u, 0u);
                    ig_hal hal = ig_sim_node_hal(ig_sim_bus_add_node(&bus));
                    const ig_status st = ig_app_init(&app, &cfg, &hal);
                    IG_CHECK_EQ_U(app.bus_load_ppm, res.worst_ppm);
                    if (res.worst_ppm > IG_BUSLOAD_GUIDELINE_PPM) {
                        IG_CHECK_EQ_INT(st, IG_E_CONFIG);
                        IG_CHECK_EQ_INT(app.init_error, IG_APP_INIT_BUS_LOAD);
                        refused++;
                    } else {
                        IG_CHECK_EQ_INT(st, IG_OK);
                        fits++;
                    }
                }
            }
        }
    }
    IG_CHECK_GT(refused, 0u);
    IG_CHECK_GT(fits, 0u);
}

/* Panda (7 joints, 3 monitored points), 1 kHz, classic 1 Mbit/s, defaults:
 * diagnostics every 10 cycles, heartbeats at 10 Hz. */
static void test_independent_count(void)
{
    ig_app_bus_load_result res;
    setup("panda", IG_APP_PROFILE_NATIVE, 1000u, 1000000u, false);
    IG_CHECK_EQ_INT(ig_app_bus_load(&cfg, &res), IG_OK);
    /* per cycle 7 JOINT_STATE + 3 VEL_REQUEST + 3 VEL_CLAMPED + STATUS; per
     * 10 cycles 3 DIAG_POINT + DIAG_FORCES; 2 heartbeats per 100 cycles */
    const double native_bits_s = (14.0 * 1000.0 + 4.0 * 100.0 + 2.0 * 10.0) * bits(8);
    IG_CHECK_NEAR((double)res.worst_ppm, native_bits_s, 1.0); /* 1 bit at 1 Mbit/s = 1 ppm */
    IG_CHECK_EQ_U(res.segments, 1u);

    setup("panda", IG_APP_PROFILE_CIA402, 1000u, 1000000u, false);
    IG_CHECK_EQ_INT(ig_app_bus_load(&cfg, &res), IG_OK);
    /* SYNC + 7 TPDO2 + 7 RPDO2 + 3 VEL_REQUEST + STATUS, diagnostics, heartbeats */
    const double cia_bits_s = 1000.0 * (bits(0) + 7.0 * bits(8) + 7.0 * bits(4) + 4.0 * bits(8)) +
                              (4.0 * 100.0 + 2.0 * 10.0) * bits(8);
    IG_CHECK_NEAR((double)res.worst_ppm, cia_bits_s, 1.0);

    setup("panda", IG_APP_PROFILE_CIA402, 100u, 1000000u, true);
    IG_CHECK_EQ_INT(ig_app_bus_load(&cfg, &res), IG_OK);
    IG_CHECK_EQ_U(res.segments, 2u);
    /* drive segment: SYNC + 7 x (RPDO2 4 B, RPDO1 2 B, TPDO2 8 B, TPDO1 2 B)
     * per cycle + 7 heartbeats (1 B) every 10 ms */
    const double drv_bits_s = 100.0 * (bits(0) + 7.0 * (bits(4) + bits(2) + bits(8) + bits(2))) +
                              7.0 * 100.0 * bits(1);
    IG_CHECK_NEAR((double)res.drv.load_ppm, drv_bits_s, 1.0);
    /* controller segment: the same plus STATUS, diagnostics, monitor + controller heartbeat slots */
    const double ctl_bits_s = drv_bits_s + 100.0 * bits(8) + (4.0 * 10.0 + 2.0 * 10.0) * bits(8);
    IG_CHECK_NEAR((double)res.ctl.load_ppm, ctl_bits_s, 1.0);
    IG_CHECK_EQ_U(res.worst_ppm, res.ctl.load_ppm);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_init_refuses_with_the_same_figure);
    IG_RUN(test_independent_count);
    return ig_test_finish();
}

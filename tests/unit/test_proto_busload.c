/* Bus load: frame lengths against the published table (Linux
 * include/linux/can/length.h, can_frame_bits(), as gathered in the
 * project's CAN reference notes), FD timing against the derived 1/5 and
 * 0.5/2 Mbit/s figures there, and loads as independent products of frame
 * counts, bits and bit times. */
#include <stddef.h>

#include "firmware/protocol/ig_busload.h"
#include "tests/harness/ig_test.h"

#define CHECK_ST(call, want)            \
    do {                                \
        const long long got_ = (call);  \
        IG_CHECK_EQ_INT(got_, (want));  \
    } while (0)

static ig_busload_frame fr(uint8_t len, bool eff, bool fd, bool brs)
{
    ig_busload_frame f = {len, eff, fd, brs};
    return f;
}

static void test_published_frame_bits(void)
{
    ig_busload_frame f = fr(8, false, false, false);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, false), 111u);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 135u);
    f = fr(8, true, false, false);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, false), 131u);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 160u);
    f = fr(64, false, true, true);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, false), 579u);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 712u);
    f = fr(64, true, true, true);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, false), 598u);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 736u);
    /* the classic schedulability form 64 + 47 + floor((34 + 64 - 1)/4) (Davis et al. 2007) for every length */
    for (uint8_t n = 0; n <= 8; ++n) {
        f = fr(n, false, false, false);
        IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 8u * n + 47u + (34u + 8u * n - 1u) / 4u);
    }
    f = fr(9, false, false, false);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 0u);
    f = fr(9, false, true, true);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 0u);
    f = fr(13, false, true, true);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&f, true), 0u);
    IG_CHECK_EQ_U(ig_busload_frame_bits(NULL, true), 0u);
    /* CRC17 up to 16 bytes, CRC21 above: the step between 16 and 20 bytes is 32 data bits + 4 CRC bits + 1 fixed stuff bit */
    ig_busload_frame a = fr(16, false, true, true), b = fr(20, false, true, true);
    IG_CHECK_EQ_U(ig_busload_frame_bits(&b, false) - ig_busload_frame_bits(&a, false), 32u + 4u + 1u);
}

static void test_published_times(void)
{
    const ig_busload_bus b1m = {1000000u, 0u}, b500 = {500000u, 0u}, fd15 = {1000000u, 5000000u},
                         fd052 = {500000u, 2000000u};
    uint32_t ns = 0;
    ig_busload_frame f = fr(8, false, false, false);
    CHECK_ST(ig_busload_frame_time_ns(&b1m, &f, &ns), IG_OK);
    IG_CHECK_EQ_U(ns, 135000u);
    CHECK_ST(ig_busload_frame_time_ns(&b500, &f, &ns), IG_OK);
    IG_CHECK_EQ_U(ns, 270000u);
    f = fr(64, false, true, true);
    CHECK_ST(ig_busload_frame_time_ns(&fd15, &f, &ns), IG_OK);
    IG_CHECK_EQ_U(ns, 169600u); /* 169.6 us */
    CHECK_ST(ig_busload_frame_time_ns(&fd052, &f, &ns), IG_OK);
    IG_CHECK_EQ_U(ns, 407000u); /* 407 us */
    /* FD without BRS runs entirely at the nominal rate */
    f = fr(64, false, true, false);
    CHECK_ST(ig_busload_frame_time_ns(&fd15, &f, &ns), IG_OK);
    IG_CHECK_EQ_U(ns, 712000u);
    /* errors */
    f = fr(8, false, false, true);
    CHECK_ST(ig_busload_frame_time_ns(&b1m, &f, &ns), IG_E_ARG);
    f = fr(64, false, true, true);
    CHECK_ST(ig_busload_frame_time_ns(&b1m, &f, &ns), IG_E_CONFIG); /* no data rate */
    const ig_busload_bus odd = {333333u, 0u}, fast = {2000000u, 0u}, slow_data = {1000000u, 500000u};
    f = fr(8, false, false, false);
    CHECK_ST(ig_busload_frame_time_ns(&odd, &f, &ns), IG_E_CONFIG);
    CHECK_ST(ig_busload_frame_time_ns(&fast, &f, &ns), IG_E_CONFIG);
    f = fr(8, false, true, true);
    CHECK_ST(ig_busload_frame_time_ns(&slow_data, &f, &ns), IG_E_CONFIG);
    CHECK_ST(ig_busload_frame_time_ns(NULL, &f, &ns), IG_E_ARG);
}

/* The reference notes: 7 joints x one 8-byte classic frame at 1 kHz is 94.5 %
 * of a 1 Mbit/s bus, 47 % at 500 Hz (47.25 exactly). Gantner's "6 messages
 * with 1 kHz and 1 MBaud" (3 at 500 kBaud) fit 70 % with unstuffed frames
 * (6 x 111 us = 66.6 %), not with worst-case stuffing (81 %): our check is the
 * stricter one. */
static void test_published_loads(void)
{
    const ig_busload_bus b1m = {1000000u, 0u}, b500 = {500000u, 0u};
    const ig_busload_frame f = fr(8, false, false, false);
    ig_busload_acc acc;
    ig_busload_acc_init(&acc);
    CHECK_ST(ig_busload_acc_add(&acc, &b1m, &f, 7000u), IG_OK);
    IG_CHECK_EQ_U(ig_busload_acc_ppm(&acc), 945000u);
    ig_busload_acc_init(&acc);
    CHECK_ST(ig_busload_acc_add(&acc, &b1m, &f, 3500u), IG_OK);
    IG_CHECK_EQ_U(ig_busload_acc_ppm(&acc), 472500u);
    IG_CHECK_EQ_U(acc.frames_per_s, 3500u);
    ig_busload_acc_init(&acc);
    CHECK_ST(ig_busload_acc_add(&acc, &b1m, &f, 6000u), IG_OK);
    IG_CHECK_GT(ig_busload_acc_ppm(&acc), IG_BUSLOAD_GUIDELINE_PPM);
    IG_CHECK_LE(6000.0 * ig_busload_frame_bits(&f, false) / 1e6, 0.70);
    IG_CHECK_LE(3000.0 * ig_busload_frame_bits(&f, false) / 5e5, 0.70);
    (void)b500;
    /* ppm rounds up */
    ig_busload_acc_init(&acc);
    acc.busy_ns_per_s = 1001u;
    IG_CHECK_EQ_U(ig_busload_acc_ppm(&acc), 2u);
    /* saturation instead of overflow */
    ig_busload_acc_init(&acc);
    CHECK_ST(ig_busload_acc_add(&acc, &b1m, &f, 4000000000u), IG_OK);
    IG_CHECK_EQ_U(acc.busy_ns_per_s, 4294967295u);
    IG_CHECK_EQ_U(ig_busload_acc_ppm(&acc), 4294968u);
}

static uint32_t t_ns(const ig_busload_bus *b, uint8_t len, bool fd)
{
    const ig_busload_frame f = fr(len, false, fd, fd);
    uint32_t ns = 0;
    (void)ig_busload_frame_time_ns(b, &f, &ns);
    return ns;
}

static void test_native_profile(void)
{
    const ig_busload_bus b1m = {1000000u, 0u}, fd15 = {1000000u, 5000000u};
    for (uint8_t n = 1; n <= 7; ++n) {
        const uint32_t hz[] = {250u, 500u, 1000u};
        for (int h = 0; h < 3; ++h) {
            ig_busload_native_config c = {b1m, false, n, 4, hz[h], 10, 100};
            ig_busload_result r;
            CHECK_ST(ig_busload_native(&c, &r), IG_OK);
            const uint32_t groups = (n + 2u) / 3u;
            const double frames = (double)(n + 2u * groups + 1u) * hz[h] + 5.0 * ((hz[h] + 9u) / 10u) +
                                  2.0 * ((hz[h] + 99u) / 100u);
            IG_CHECK_EQ_U(r.frames_per_s, (uint32_t)frames);
            IG_CHECK_NEAR(r.load_ppm, frames * 135.0, 1.0);
            IG_CHECK_EQ_INT(r.within_guideline, r.load_ppm <= 700000u);
            CHECK_ST(ig_busload_check(&r), r.within_guideline ? IG_OK : IG_E_CONFIG);

            c.bus = fd15;
            c.fd = true;
            CHECK_ST(ig_busload_native(&c, &r), IG_OK);
            const double busy = (double)hz[h] * (t_ns(&fd15, 48, true) + 2.0 * t_ns(&fd15, 20, true) +
                                                 t_ns(&fd15, 8, true)) +
                                ((hz[h] + 9u) / 10u) * (double)t_ns(&fd15, 48, true) +
                                2.0 * ((hz[h] + 99u) / 100u) * t_ns(&fd15, 8, true);
            IG_CHECK_NEAR(r.load_ppm, busy / 1000.0, 1.0);
        }
    }
    /* classic 7 joints at 1 kHz cannot fit a 1 Mbit/s bus; FD does */
    ig_busload_native_config c = {b1m, false, 7, 4, 1000, 0, 0};
    ig_busload_result r;
    CHECK_ST(ig_busload_native(&c, &r), IG_OK);
    IG_CHECK_EQ_U(r.load_ppm, 14u * 135000u);
    CHECK_ST(ig_busload_check(&r), IG_E_CONFIG);
    c.bus = fd15;
    c.fd = true;
    CHECK_ST(ig_busload_native(&c, &r), IG_OK);
    CHECK_ST(ig_busload_check(&r), IG_OK);
    /* argument errors */
    c.n_joints = 0;
    CHECK_ST(ig_busload_native(&c, &r), IG_E_ARG);
    c.n_joints = 8;
    CHECK_ST(ig_busload_native(&c, &r), IG_E_ARG);
    c.n_joints = 7;
    c.n_points = 5;
    CHECK_ST(ig_busload_native(&c, &r), IG_E_ARG);
    c.n_points = 4;
    c.cycle_hz = 0;
    CHECK_ST(ig_busload_native(&c, &r), IG_E_ARG);
    c.cycle_hz = 1000;
    c.bus = b1m; /* FD without a data rate */
    CHECK_ST(ig_busload_native(&c, &r), IG_E_CONFIG);
    CHECK_ST(ig_busload_check(NULL), IG_E_ARG);
}

static void test_cia402_profile(void)
{
    const ig_busload_bus b1m = {1000000u, 0u};
    ig_busload_cia402_config c = {b1m, 6, 1000, true, 0, false, 0, 0, false, false, 0};
    ig_busload_result r;
    CHECK_ST(ig_busload_cia402(&c, &r), IG_OK);
    const ig_busload_frame s = fr(0, false, false, false), t = fr(8, false, false, false), p = fr(4, false, false, false);
    const double busy = 1000.0 * (ig_busload_frame_bits(&s, true) + 7.0 * ig_busload_frame_bits(&t, true) +
                                  6.0 * ig_busload_frame_bits(&p, true)) * 1000.0;
    IG_CHECK_NEAR(r.load_ppm, busy / 1000.0, 1.0);
    IG_CHECK_EQ_U(r.frames_per_s, 1000u * (1u + 6u + 6u + 1u));
    /* the controller's native requests, diagnostics, status/control words
     * and the drives' heartbeats each add their frames */
    c.native_requests = true;
    c.n_points = 3;
    c.diag_every_n_cycles = 10;
    c.statusword_tpdo = true;
    c.controlword_rpdo = true;
    c.drive_heartbeat_ms = 10;
    CHECK_ST(ig_busload_cia402(&c, &r), IG_OK);
    const ig_busload_frame w = fr(2, false, false, false), h = fr(1, false, false, false);
    const double busy2 = busy + 1000.0 * (2.0 * ig_busload_frame_bits(&t, true) +
                                          12.0 * ig_busload_frame_bits(&w, true)) * 1000.0 +
                         (4.0 * 100.0 * ig_busload_frame_bits(&t, true) + 600.0 * ig_busload_frame_bits(&h, true)) * 1000.0;
    IG_CHECK_NEAR(r.load_ppm, busy2 / 1000.0, 1.0);
    /* gateway: the drive segment has no native frames */
    ig_busload_result ctl, drv;
    c.native_requests = false;
    CHECK_ST(ig_busload_cia402_gateway(&c, &ctl, &drv), IG_OK);
    const double drv_busy = 1000.0 * (ig_busload_frame_bits(&s, true) + 6.0 * ig_busload_frame_bits(&t, true) +
                                      6.0 * ig_busload_frame_bits(&p, true) + 12.0 * ig_busload_frame_bits(&w, true)) +
                            600.0 * ig_busload_frame_bits(&h, true);
    IG_CHECK_NEAR(drv.load_ppm, drv_busy, 1.0);
    IG_CHECK_NEAR(ctl.load_ppm, drv_busy + (1000.0 + 400.0) * ig_busload_frame_bits(&t, true), 1.0);
    CHECK_ST(ig_busload_cia402_gateway(&c, NULL, &drv), IG_E_ARG);
    c.n_joints = 0;
    CHECK_ST(ig_busload_cia402(&c, &r), IG_E_ARG);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_published_frame_bits);
    IG_RUN(test_published_times);
    IG_RUN(test_published_loads);
    IG_RUN(test_native_profile);
    IG_RUN(test_cia402_profile);
    return ig_test_finish();
}

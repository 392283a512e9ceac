/* CiA 402 codecs: predefined connection set defaults, configuration checks,
 * TPDO/RPDO/SYNC layouts (CANopen little-endian INTEGER32), safe-side
 * rounding of the target velocity, malformed and foreign frames, and the
 * velocity-against-position cross-check on an analytic trajectory. */
#include <math.h>
#include <string.h>

#include "firmware/protocol/ig_cia402.h"
#include "tests/harness/ig_test.h"

#define CHECK_ST(call, want)            \
    do {                                \
        const long long got_ = (call);  \
        IG_CHECK_EQ_INT(got_, (want));  \
    } while (0)

/* 20-bit encoder through a 100:1 gear; velocity in counts/s (a common drive setting) */
#define CPR (1048576.0 * 100.0 / (2.0 * 3.14159265358979323846))

static ig_cia402_config g_cfg;

static void setup(uint8_t n)
{
    CHECK_ST(ig_cia402_config_default(&g_cfg, n, 1, CPR, CPR), IG_OK);
    CHECK_ST(ig_cia402_config_check(&g_cfg), IG_OK);
}

static void test_defaults_and_checks(void)
{
    setup(7);
    IG_CHECK_EQ_U(g_cfg.sync_id, 0x080u);
    for (unsigned j = 0; j < 7; ++j) {
        IG_CHECK_EQ_U(g_cfg.joint[j].node_id, j + 1);
        IG_CHECK_EQ_U(g_cfg.joint[j].tpdo_id, 0x280u + j + 1);
        IG_CHECK_EQ_U(g_cfg.joint[j].rpdo_id, 0x300u + j + 1);
    }
    ig_cia402_config c;
    CHECK_ST(ig_cia402_config_default(&c, 0, 1, CPR, CPR), IG_E_ARG);
    CHECK_ST(ig_cia402_config_default(&c, 8, 1, CPR, CPR), IG_E_ARG);
    CHECK_ST(ig_cia402_config_default(&c, 7, 122, CPR, CPR), IG_E_ARG);
    CHECK_ST(ig_cia402_config_default(&c, 7, 121, CPR, CPR), IG_OK);
    CHECK_ST(ig_cia402_config_default(&c, 1, 0, CPR, CPR), IG_E_ARG);
    c = g_cfg;
    c.joint[3].tpdo_id = c.joint[2].tpdo_id;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.joint[3].rpdo_id = c.joint[5].tpdo_id;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.joint[0].tpdo_id = 0x080;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.joint[0].rpdo_id = 0x800;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.joint[0].node_id = 128;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.joint[6].counts_per_rad = 0.0;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.joint[6].vel_units_per_rad_s = NAN;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.joint[1].vel_abs_max_rad_s = 0.0f;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.sync_id = 0;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    c = g_cfg;
    c.n_joints = 8;
    CHECK_ST(ig_cia402_config_check(&c), IG_E_CONFIG);
    CHECK_ST(ig_cia402_config_check(NULL), IG_E_ARG);
    /* a configurable mapping: TPDO1/RPDO1 instead */
    c = g_cfg;
    for (unsigned j = 0; j < 7; ++j) {
        c.joint[j].tpdo_id = (uint16_t)(0x180u + j + 1);
        c.joint[j].rpdo_id = (uint16_t)(0x200u + j + 1);
    }
    CHECK_ST(ig_cia402_config_check(&c), IG_OK);
}

static void test_sync(void)
{
    setup(6);
    ig_can_frame f;
    CHECK_ST(ig_cia402_encode_sync(&g_cfg, 0, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x080u);
    IG_CHECK_EQ_U(f.len, 0u);
    IG_CHECK(ig_cia402_is_sync(&g_cfg, &f));
    CHECK_ST(ig_cia402_encode_sync(&g_cfg, 240, &f), IG_OK);
    IG_CHECK_EQ_U(f.len, 1u);
    IG_CHECK_EQ_U(f.data[0], 240u);
    IG_CHECK(ig_cia402_is_sync(&g_cfg, &f));
    CHECK_ST(ig_cia402_encode_sync(&g_cfg, 241, &f), IG_E_ARG);
    f.flags = IG_CAN_FLAG_EFF;
    IG_CHECK(!ig_cia402_is_sync(&g_cfg, &f));
    f.flags = 0;
    f.len = 2;
    IG_CHECK(!ig_cia402_is_sync(&g_cfg, &f));
}

static void test_tpdo(void)
{
    setup(6);
    ig_can_frame f;
    const int32_t pos[] = {0, 1, -1, 123456789, INT32_MIN, INT32_MAX};
    const int32_t vel[] = {0, -1, 1, -654321, 0, 100};
    for (int i = 0; i < 6; ++i) {
        CHECK_ST(ig_cia402_encode_tpdo(&g_cfg, 4, pos[i], vel[i], &f), IG_OK);
        IG_CHECK_EQ_U(f.id, 0x285u);
        IG_CHECK_EQ_U(f.len, 8u);
        /* CANopen little-endian */
        const uint32_t up = (uint32_t)pos[i];
        IG_CHECK_EQ_U(f.data[0], up & 0xFFu);
        IG_CHECK_EQ_U(f.data[3], up >> 24);
        f.rx_time_us = 4242;
        ig_cia402_joint_sample s;
        CHECK_ST(ig_cia402_decode_tpdo(&g_cfg, &f, &s), IG_OK);
        IG_CHECK_EQ_U(s.joint, 4u);
        IG_CHECK_EQ_INT(s.position_counts, pos[i]);
        IG_CHECK_EQ_INT(s.velocity_units, vel[i]);
        IG_CHECK_NEAR(s.q_rad, pos[i] / CPR, 1e-6 * fabs(pos[i] / CPR) + 1e-9);
        IG_CHECK_NEAR(s.dq_rad_s, vel[i] / CPR, 1e-7 * fabs(vel[i] / CPR) + 1e-12);
        IG_CHECK_EQ_U(s.rx_time_us, 4242u);
    }
    ig_cia402_joint_sample s;
    memset(&s, 0x5A, sizeof s);
    ig_cia402_joint_sample sentinel = s;
    /* velocity plausibility: at the limit, just outside */
    int32_t p, v;
    CHECK_ST(ig_cia402_to_counts(&g_cfg.joint[0], 0.0, 49.99, &p, &v), IG_OK);
    CHECK_ST(ig_cia402_encode_tpdo(&g_cfg, 0, p, v, &f), IG_OK);
    CHECK_ST(ig_cia402_decode_tpdo(&g_cfg, &f, &s), IG_OK);
    CHECK_ST(ig_cia402_to_counts(&g_cfg.joint[0], 0.0, -50.01, &p, &v), IG_OK);
    CHECK_ST(ig_cia402_encode_tpdo(&g_cfg, 0, p, v, &f), IG_OK);
    memset(&s, 0x5A, sizeof s);
    CHECK_ST(ig_cia402_decode_tpdo(&g_cfg, &f, &s), IG_E_RANGE);
    IG_CHECK(memcmp(&s, &sentinel, sizeof s) == 0);
    /* wrong length */
    CHECK_ST(ig_cia402_encode_tpdo(&g_cfg, 0, 1, 1, &f), IG_OK);
    for (uint8_t len = 0; len <= 9; ++len) {
        if (len != 8) {
            f.len = len;
            CHECK_ST(ig_cia402_decode_tpdo(&g_cfg, &f, &s), IG_E_FORMAT);
        }
    }
    IG_CHECK(memcmp(&s, &sentinel, sizeof s) == 0);
    /* foreign frames */
    f.len = 8;
    const uint8_t flags[] = {IG_CAN_FLAG_EFF, IG_CAN_FLAG_RTR, IG_CAN_FLAG_ERR, IG_CAN_FLAG_FD};
    for (int i = 0; i < 4; ++i) {
        f.flags = flags[i];
        CHECK_ST(ig_cia402_decode_tpdo(&g_cfg, &f, &s), IG_E_UNSUPPORTED);
    }
    f.flags = 0;
    const uint32_t ids[] = {0x280u, 0x287u, 0x181u, 0x301u, 0x080u, 0x110u};
    for (int i = 0; i < 6; ++i) {
        f.id = ids[i];
        CHECK_ST(ig_cia402_decode_tpdo(&g_cfg, &f, &s), IG_E_UNSUPPORTED);
    }
    CHECK_ST(ig_cia402_encode_tpdo(&g_cfg, 6, 1, 1, &f), IG_E_ARG);
    CHECK_ST(ig_cia402_decode_tpdo(&g_cfg, NULL, &s), IG_E_ARG);
    /* a scaling that turns counts into absurd angles is a range error */
    ig_cia402_config c = g_cfg;
    c.joint[0].counts_per_rad = 1e-3;
    CHECK_ST(ig_cia402_encode_tpdo(&c, 0, 2000000000, 0, &f), IG_OK);
    CHECK_ST(ig_cia402_decode_tpdo(&c, &f, &s), IG_E_RANGE);
}

/* Target velocity rounds toward zero: never a larger command than asked. */
static void test_target_velocity(void)
{
    setup(6);
    ig_can_frame f;
    const float v[] = {0.0f, 1.0f, -1.0f, 0.123456f, -2.5f, 49.999f};
    for (int i = 0; i < 6; ++i) {
        CHECK_ST(ig_cia402_encode_target_velocity(&g_cfg, 2, v[i], &f), IG_OK);
        IG_CHECK_EQ_U(f.id, 0x303u);
        IG_CHECK_EQ_U(f.len, 4u);
        const int32_t raw = (int32_t)((uint32_t)f.data[0] | ((uint32_t)f.data[1] << 8) |
                                      ((uint32_t)f.data[2] << 16) | ((uint32_t)f.data[3] << 24));
        IG_CHECK_EQ_INT(raw, (long long)trunc((double)v[i] * CPR));
        IG_CHECK_LE(fabs(raw / CPR), fabs((double)v[i]));
        uint8_t j = 99;
        float dq = 0.0f;
        CHECK_ST(ig_cia402_decode_target_velocity(&g_cfg, &f, &j, &dq), IG_OK);
        IG_CHECK_EQ_U(j, 2u);
        IG_CHECK_NEAR(dq, v[i], 1e-6);
    }
    CHECK_ST(ig_cia402_encode_target_velocity(&g_cfg, 2, 50.001f, &f), IG_E_RANGE);
    CHECK_ST(ig_cia402_encode_target_velocity(&g_cfg, 2, NAN, &f), IG_E_NONFINITE);
    CHECK_ST(ig_cia402_encode_target_velocity(&g_cfg, 6, 0.0f, &f), IG_E_ARG);
    ig_cia402_config c = g_cfg;
    c.joint[0].vel_units_per_rad_s = 1e9;
    CHECK_ST(ig_cia402_encode_target_velocity(&c, 0, 3.0f, &f), IG_E_RANGE); /* beyond INTEGER32 */
    CHECK_ST(ig_cia402_encode_target_velocity(&g_cfg, 0, 1.0f, &f), IG_OK);
    f.len = 5;
    uint8_t j;
    float dq;
    CHECK_ST(ig_cia402_decode_target_velocity(&g_cfg, &f, &j, &dq), IG_E_FORMAT);
    f.id = 0x281;
    f.len = 4;
    CHECK_ST(ig_cia402_decode_target_velocity(&g_cfg, &f, &j, &dq), IG_E_UNSUPPORTED);
    int32_t p, vv;
    CHECK_ST(ig_cia402_to_counts(&g_cfg.joint[0], 1e9, 0.0, &p, &vv), IG_E_RANGE);
    CHECK_ST(ig_cia402_to_counts(&g_cfg.joint[0], NAN, 0.0, &p, &vv), IG_E_NONFINITE);
    CHECK_ST(ig_cia402_to_counts(&g_cfg.joint[0], -0.5, 0.25, &p, &vv), IG_OK);
    IG_CHECK_EQ_INT(p, llround(-0.5 * CPR));
    IG_CHECK_EQ_INT(vv, llround(0.25 * CPR));
}

/* q(t) = A sin(w t): sampled position and exact velocity agree within the
 * trapezoid-rule error; a drive that reports a wrong velocity does not. */
static void test_cross_check(void)
{
    setup(1);
    const ig_cia402_xcheck_limits lim = {0.01f, 0.05f, 500u, 3000u};
    ig_cia402_xcheck_state st;
    ig_cia402_xcheck_init(&st);
    const double A = 1.2, w = 2.0;
    int ok = 0;
    for (int k = 0; k < 2000; ++k) {
        const double t = k * 1e-3;
        ig_cia402_joint_sample s;
        memset(&s, 0, sizeof s);
        int32_t p, v;
        CHECK_ST(ig_cia402_to_counts(&g_cfg.joint[0], A * sin(w * t), A * w * cos(w * t), &p, &v), IG_OK);
        s.position_counts = p;
        s.velocity_units = v;
        s.dq_rad_s = (float)(v / CPR);
        s.rx_time_us = (uint64_t)(1000000 + k * 1000);
        float resid = -1.0f;
        const ig_status r = ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &lim, &s, &resid);
        if (k == 0) {
            CHECK_ST(r, IG_E_EMPTY);
        } else {
            ok += (r == IG_OK);
        }
    }
    IG_CHECK_EQ_INT(ok, 1999);
    /* a velocity of the wrong sign */
    ig_cia402_joint_sample s;
    memset(&s, 0, sizeof s);
    int32_t p, v;
    CHECK_ST(ig_cia402_to_counts(&g_cfg.joint[0], A * sin(w * 2.0), -A * w * cos(w * 2.0), &p, &v), IG_OK);
    s.position_counts = p;
    s.dq_rad_s = (float)(v / CPR);
    s.rx_time_us = 1000000 + 2000 * 1000;
    float resid = 0.0f;
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &lim, &s, &resid), IG_E_RANGE);
    IG_CHECK_GT(resid, 1.0);
    /* interval too long: restart, not a mismatch */
    s.rx_time_us += 10000;
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &lim, &s, NULL), IG_E_TIMEOUT);
    s.rx_time_us += 100; /* too short */
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &lim, &s, NULL), IG_E_TIMEOUT);
    s.rx_time_us -= 1000; /* backwards */
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &lim, &s, NULL), IG_E_TIMEOUT);
    /* the counter wraps past INT32_MAX while moving forward: still consistent */
    ig_cia402_xcheck_init(&st);
    ig_cia402_joint_sample a;
    memset(&a, 0, sizeof a);
    a.position_counts = INT32_MAX - 500;
    a.dq_rad_s = (float)(1000.0 / CPR / 1e-3);
    a.rx_time_us = 5000;
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &lim, &a, NULL), IG_E_EMPTY);
    a.position_counts = INT32_MIN + 499; /* +1000 counts, wrapped */
    a.rx_time_us = 6000;
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &lim, &a, NULL), IG_OK);
    /* bad limits */
    ig_cia402_xcheck_limits bad = lim;
    bad.dt_min_us = 0;
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &bad, &a, NULL), IG_E_ARG);
    bad = lim;
    bad.tol_abs_rad_s = -1.0f;
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &bad, &a, NULL), IG_E_ARG);
    bad = lim;
    bad.dt_max_us = 100;
    CHECK_ST(ig_cia402_xcheck_update(&st, &g_cfg.joint[0], &bad, &a, NULL), IG_E_ARG);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_defaults_and_checks);
    IG_RUN(test_sync);
    IG_RUN(test_tpdo);
    IG_RUN(test_target_velocity);
    IG_RUN(test_cross_check);
    return ig_test_finish();
}

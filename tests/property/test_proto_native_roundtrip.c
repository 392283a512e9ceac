/* Property tests of the native codecs (seeded RNG, reproducible):
 *  1. random typed messages within range: encode -> decode gives every
 *     field within one step, on the safe side where the header says so;
 *  2. random raw frames (valid E2E): whatever a decoder accepts re-encodes
 *     to the same payload (decoder and encoder agree on every layout and
 *     rounding rule), and whatever it refuses leaves the output untouched. */
#include <math.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "tests/fuzz/fuzz_proto_reencode.h"
#include "tests/harness/ig_test.h"

static ig_test_rng g_rng;

static double U(double lo, double hi)
{
    return ig_test_rng_uniform(&g_rng, lo, hi);
}

static ig_native_rx g_rx;

/* decode as the next frame in sequence */
static ig_status dec(const ig_can_frame *f, ig_native_msg *m)
{
    const int s = ig_native_slot_of_id(f->id);
    if (s >= 0) {
        g_rx.e2e[s].synced = true;
        g_rx.e2e[s].last_counter = (uint8_t)(((f->data[1] & 0x0Fu) + 14u) % 15u);
    }
    return ig_native_decode(&g_rx, f, m);
}

static void test_typed_roundtrip(void)
{
    ig_test_rng_seed(&g_rng, 20240601u);
    IG_CHECK_EQ_INT(ig_native_rx_init(&g_rx, 1u), IG_OK);
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    for (int it = 0; it < 20000; ++it) {
        ig_can_frame f;
        ig_native_msg m;
        /* joint state: position nearest (half a step), velocity away from zero */
        ig_native_joint_state js = {(uint8_t)(it % 7), (uint8_t)(it % 16), (float)U(-100, 100), (float)U(-50, 50)};
        ig_status st = ig_native_encode_joint_state(&tx, &js, &f);
        IG_CHECK_EQ_INT(st, IG_OK);
        st = dec(&f, &m);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_LE(fabs((double)m.joint_state.q_rad - (double)js.q_rad), 0.5e-4 + 1e-5);
        IG_CHECK_GE(fabs((double)m.joint_state.dq_rad_s), fabs((double)js.dq_rad_s) * (1.0 - 5e-7));
        IG_CHECK_LE(fabs((double)m.joint_state.dq_rad_s) - fabs((double)js.dq_rad_s), 1e-4 + 1e-5);
        /* clamped command: toward zero, within one step */
        ig_native_vel_group vg = {0, 0, {(float)U(-30, 30), (float)U(-30, 30), (float)U(-30, 30)}};
        st = ig_native_encode_vel_clamped(&tx, &vg, &f);
        IG_CHECK_EQ_INT(st, IG_OK);
        st = dec(&f, &m);
        IG_CHECK_EQ_INT(st, IG_OK);
        for (int k = 0; k < 3; ++k) {
            IG_CHECK_LE(fabs((double)m.vel_group.dq_rad_s[k]), fabs((double)vg.dq_rad_s[k]) * (1.0 + 5e-7));
            IG_CHECK_LE(fabs((double)vg.dq_rad_s[k]) - fabs((double)m.vel_group.dq_rad_s[k]), 1e-3 + 1e-5);
        }
        /* diagnostics: mass and speed up, allowed speed down */
        ig_native_diag_point dp = {1, -1, (float)U(0, 655), (float)U(0, 6.5), (float)U(0, 6.5)};
        st = ig_native_encode_diag_point(&tx, &dp, &f);
        IG_CHECK_EQ_INT(st, IG_OK);
        st = dec(&f, &m);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_GE((double)m.diag_point.reflected_mass_kg, (double)dp.reflected_mass_kg * (1.0 - 5e-7));
        IG_CHECK_GE((double)m.diag_point.speed_m_s, (double)dp.speed_m_s * (1.0 - 5e-7));
        IG_CHECK_LE((double)m.diag_point.allowed_speed_m_s, (double)dp.allowed_speed_m_s * (1.0 + 5e-7));
        /* status alpha rounds down */
        ig_native_status ss;
        memset(&ss, 0, sizeof ss);
        ss.alpha = (float)U(0, 1);
        ss.limiting_point = -1;
        ss.limiting_region = -1;
        st = ig_native_encode_status(&tx, &ss, &f);
        IG_CHECK_EQ_INT(st, IG_OK);
        st = dec(&f, &m);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_LE((double)m.status.alpha, (double)ss.alpha * (1.0 + 5e-7));
        IG_CHECK_LE((double)ss.alpha - (double)m.status.alpha, 1e-4 + 1e-6);
        /* payload mass up */
        ig_native_config_request rq;
        memset(&rq, 0, sizeof rq);
        rq.payload.mass_kg = (float)U(0, 65.5);
        rq.payload.has_inertia = true;
        rq.payload.inertia_kgm2[0] = (float)U(0, 6.5);
        st = ig_native_encode_config_request(&tx, &rq, true, &f);
        IG_CHECK_EQ_INT(st, IG_OK);
        st = dec(&f, &m);
        IG_CHECK_EQ_INT(st, IG_OK);
        IG_CHECK_GE((double)m.config_request.payload.mass_kg, (double)rq.payload.mass_kg * (1.0 - 5e-7));
        IG_CHECK_GE((double)m.config_request.payload.inertia_kgm2[0], (double)rq.payload.inertia_kgm2[0] * (1.0 - 5e-7));
        if (ig_test_case_failures() > 0) {
            return;
        }
    }
}

static void test_raw_frames_reencode(void)
{
    ig_test_rng_seed(&g_rng, 77u);
    IG_CHECK_EQ_INT(ig_native_rx_init(&g_rx, 1u), IG_OK);
    static const uint32_t ids[] = {0x100, 0x108, 0x10A, 0x10F, 0x110, 0x116, 0x11F, 0x120, 0x122, 0x12F, 0x140,
                                   0x143, 0x148, 0x14F, 0x150, 0x151, 0x158, 0x159, 0x160, 0x170, 0x171};
    static const uint8_t lens[] = {8, 8, 8, 20, 8, 8, 48, 8, 8, 20, 8, 8, 8, 48, 8, 8, 24, 24, 8, 8, 8};
    int accepted = 0, refused = 0;
    for (int it = 0; it < 60000; ++it) {
        const size_t k = (size_t)(ig_test_rng_u64(&g_rng) % (sizeof ids / sizeof ids[0]));
        ig_can_frame f;
        memset(&f, 0, sizeof f);
        f.id = ids[k];
        f.len = lens[k];
        f.flags = (lens[k] > 8) ? (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS) : 0u;
        /* sparse random payloads: mostly small values, sometimes anything */
        const uint64_t mode = ig_test_rng_u64(&g_rng) % 4u;
        for (unsigned b = 1; b < f.len; ++b) {
            const uint64_t r = ig_test_rng_u64(&g_rng);
            f.data[b] = (mode == 0) ? (uint8_t)r : (r % 4u == 0) ? (uint8_t)(r >> 8) : 0u;
        }
        f.data[2] = (uint8_t)(f.data[2] % ((mode == 3) ? 256u : 8u)); /* counts (n_joints ...) small */
        ig_e2e_config c;
        (void)ig_native_e2e_config(f.id, 1u, &c);
        (void)ig_e2e_protect(&c, (uint8_t)(it % 15), f.data, f.len);
        ig_native_msg m, before;
        memset(&m, 0x3C, sizeof m);
        before = m;
        const ig_status st = dec(&f, &m);
        if (st == IG_OK) {
            ++accepted;
            ig_can_frame g;
            const ig_status re = proto_reencode(&m, &g);
            IG_CHECK_EQ_INT(re, IG_OK);
            IG_CHECK(proto_same_payload(&f, &g));
        } else {
            ++refused;
            IG_CHECK(st == IG_E_RANGE || st == IG_E_FORMAT);
            IG_CHECK(memcmp(&m, &before, sizeof m) == 0);
        }
        if (ig_test_case_failures() > 0) {
            return;
        }
    }
    /* both branches exercised */
    IG_CHECK_GT(accepted, 1000);
    IG_CHECK_GT(refused, 1000);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_typed_roundtrip);
    IG_RUN(test_raw_frames_reencode);
    return ig_test_finish();
}

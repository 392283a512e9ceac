/* Native-profile codecs: round trips, safe-side rounding, every field's
 * range limits (at, just inside, just outside), every malformed case
 * (length, frame type, CRC, counter, reserved bits, keys), unknown IDs, and
 * "never half-applied". Expected raw values follow from the documented
 * scalings (ig_native.h); frames with chosen raw fields are built here with
 * an independent Intel-order bit writer and protected with ig_e2e. */
#include <math.h>
#include <string.h>

#include "firmware/protocol/ig_native.h"
#include "tests/harness/ig_test.h"

#define CHECK_ST(call, want)            \
    do {                                \
        const long long got_ = (call);  \
        IG_CHECK_EQ_INT(got_, (want));  \
    } while (0)

/* ---- independent frame builder ------------------------------------------ */
static uint8_t g_ctr[0x800];

static void wbits(uint8_t *d, int start_, int n_, long long v)
{
    const unsigned start = (unsigned)start_, n = (unsigned)n_;
    const unsigned long long u = (unsigned long long)v;
    for (unsigned k = 0; k < n; ++k) {
        const unsigned a = start + k;
        if ((u >> k) & 1ull) {
            d[a / 8] = (uint8_t)(d[a / 8] | (1u << (a % 8)));
        } else {
            d[a / 8] = (uint8_t)(d[a / 8] & ~(1u << (a % 8)));
        }
    }
}

static long long rbits(const uint8_t *d, int start_, int n_, int is_signed)
{
    const unsigned start = (unsigned)start_, n = (unsigned)n_;
    unsigned long long u = 0;
    for (unsigned k = 0; k < n; ++k) {
        const unsigned a = start + k;
        if (d[a / 8] & (1u << (a % 8))) {
            u |= 1ull << k;
        }
    }
    if (is_signed && (u >> (n - 1))) {
        return (long long)u - (1ll << n);
    }
    return (long long)u;
}

static ig_can_frame blank(uint32_t id, uint8_t len, bool fd)
{
    ig_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = len;
    f.flags = fd ? (uint8_t)(IG_CAN_FLAG_FD | IG_CAN_FLAG_BRS) : 0u;
    return f;
}

/* E2E-protect with the next counter of this ID (len >= 2). */
static void seal(ig_can_frame *f)
{
    ig_e2e_config c;
    IG_CHECK_EQ_INT(ig_native_e2e_config(f->id, 1u, &c), IG_OK);
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, g_ctr[f->id], f->data, f->len), IG_OK);
    g_ctr[f->id] = ig_e2e_next_counter(g_ctr[f->id]);
}

static ig_native_rx g_rx;

/* Length and frame type of a native ID (from ig_native.h's frame list). */
static uint8_t len_of(uint32_t id, bool *fd)
{
    ig_can_frame probe = blank(id, 8, false);
    const ig_native_msg_kind k = ig_native_identify(&probe, NULL);
    *fd = (k == IG_NATIVE_MSG_JOINT_STATES_FD) || (k == IG_NATIVE_MSG_VEL_REQUEST_FD) ||
          (k == IG_NATIVE_MSG_VEL_CLAMPED_FD) || (k == IG_NATIVE_MSG_DIAG_FD) ||
          (k == IG_NATIVE_MSG_CONFIG_REQUEST_FD) || (k == IG_NATIVE_MSG_CONFIG_ACK_FD);
    if (!*fd) {
        return 8u;
    }
    if ((k == IG_NATIVE_MSG_JOINT_STATES_FD) || (k == IG_NATIVE_MSG_DIAG_FD)) {
        return 48u;
    }
    if ((k == IG_NATIVE_MSG_CONFIG_REQUEST_FD) || (k == IG_NATIVE_MSG_CONFIG_ACK_FD)) {
        return 24u;
    }
    return 20u;
}

/* Fresh receiver, synchronised on every native ID (first frame = INITIAL). */
static void rx_reset(void)
{
    IG_CHECK_EQ_INT(ig_native_rx_init(&g_rx, 1u), IG_OK);
    memset(g_ctr, 0, sizeof g_ctr);
    for (uint32_t id = 0; id < 0x800; ++id) {
        if (ig_native_slot_of_id(id) >= 0) {
            bool fd = false;
            const uint8_t len = len_of(id, &fd);
            ig_can_frame f = blank(id, len, fd);
            ig_native_msg m;
            seal(&f);
            const ig_status st = ig_native_decode(&g_rx, &f, &m);
            IG_CHECK_EQ_INT(g_rx.last_e2e, IG_E2E_INITIAL);
            /* an event id's first frame is decoded (and here, all zero,
             * refused on its content: FAULT_RESET key, ...); a cyclic id's
             * only synchronises (issue 12) */
            const bool event = (id == 0x150u) || (id == 0x158u) || (id == 0x160u);
            if (event) {
                IG_CHECK(st != IG_E_SEQUENCE);
            } else {
                CHECK_ST(st, IG_E_SEQUENCE);
            }
        }
    }
}

static ig_status dec(const ig_can_frame *f, ig_native_msg *m)
{
    return ig_native_decode(&g_rx, f, m);
}

/* Re-seal a frame the codec produced with our counter for its id. */
static void reseal(ig_can_frame *f)
{
    seal(f);
}

/* ---- identification ------------------------------------------------------ */
static void test_ids_and_slots(void)
{
    int count = 0;
    for (uint32_t id = 0; id < 0x800; ++id) {
        const int s = ig_native_slot_of_id(id);
        if (s >= 0) {
            IG_CHECK(s < (int)IG_NATIVE_SLOT_COUNT);
            ++count;
            ig_can_frame f = blank(id, 8, false);
            uint8_t idx = 0xEE;
            const ig_native_msg_kind k = ig_native_identify(&f, &idx);
            IG_CHECK(k != IG_NATIVE_MSG_NONE);
            IG_CHECK_EQ_U(ig_native_id_of(k, idx), id);
            IG_CHECK(strcmp(ig_native_kind_name(k), "unknown") != 0);
        }
    }
    IG_CHECK_EQ_INT(count, 30);
    IG_CHECK_EQ_U(ig_native_id_of(IG_NATIVE_MSG_JOINT_STATE, 6), 0x116u);
    IG_CHECK_EQ_U(ig_native_id_of(IG_NATIVE_MSG_JOINT_STATE, 7), 0u);
    IG_CHECK_EQ_U(ig_native_id_of(IG_NATIVE_MSG_HEARTBEAT, 1), 0x171u);
    IG_CHECK(strcmp(ig_native_kind_name((ig_native_msg_kind)99), "unknown") == 0);
    ig_e2e_config c;
    IG_CHECK_EQ_INT(ig_native_e2e_config(0x110u, 3u, &c), IG_OK);
    IG_CHECK_EQ_U(c.data_id, 0x4110u);
    IG_CHECK_EQ_INT(c.mode, IG_E2E_ID_BOTH);
    IG_CHECK_EQ_INT(ig_native_e2e_config(0x117u, 3u, &c), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_native_rx_init(&g_rx, 0u), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_native_rx_init(&g_rx, 15u), IG_E_ARG);
}

static void test_unknown_ids_not_mine(void)
{
    rx_reset();
    const uint32_t ids[] = {0x000u, 0x0FFu, 0x101u, 0x10Bu, 0x117u, 0x123u, 0x144u, 0x152u, 0x172u, 0x7FFu, 0x280u};
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; ++i) {
        ig_can_frame f = blank(ids[i], 8, false);
        ig_native_msg m;
        CHECK_ST(dec(&f, &m), IG_NATIVE_NOT_MINE);
        IG_CHECK_EQ_INT(ig_native_identify(&f, NULL), IG_NATIVE_MSG_NONE);
    }
    /* a native number as 29-bit, remote or error frame is not ours */
    const uint8_t bad_flags[] = {IG_CAN_FLAG_EFF, IG_CAN_FLAG_RTR, IG_CAN_FLAG_ERR};
    for (size_t i = 0; i < 3; ++i) {
        ig_can_frame f = blank(0x110u, 8, false);
        seal(&f);
        f.flags = bad_flags[i];
        ig_native_msg m;
        CHECK_ST(dec(&f, &m), IG_NATIVE_NOT_MINE);
    }
    /* a specific decoder given another native kind: not mine */
    ig_can_frame f = blank(0x100u, 8, false);
    seal(&f);
    ig_native_joint_state js;
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &f, &js), IG_NATIVE_NOT_MINE);
    CHECK_ST(ig_native_decode(NULL, &f, NULL), IG_E_ARG);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &f, NULL), IG_E_ARG);
}

/* ---- joint state (classic) ----------------------------------------------------- */
static void test_joint_state_roundtrip(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    for (uint8_t j = 0; j < 7; ++j) {
        ig_native_joint_state m = {j, (uint8_t)(j + 3), (float)(-1.2345 + j), (float)(0.5 * j - 1.25)};
        ig_can_frame f;
        CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_OK);
        IG_CHECK_EQ_U(f.id, 0x110u + j);
        IG_CHECK_EQ_U(f.len, 8u);
        IG_CHECK_EQ_U(f.flags, 0u);
        IG_CHECK_EQ_INT(rbits(f.data, 16, 24, 1), (long long)llround((-1.2345 + j) * 1e4));
        IG_CHECK_EQ_INT(rbits(f.data, 40, 24, 1), (long long)llround((0.5 * j - 1.25) * 1e4));
        IG_CHECK_EQ_INT(rbits(f.data, 12, 4, 0), j + 3);
        reseal(&f);
        ig_native_msg out;
        CHECK_ST(dec(&f, &out), IG_OK);
        IG_CHECK_EQ_INT(out.kind, IG_NATIVE_MSG_JOINT_STATE);
        IG_CHECK_EQ_U(out.index, j);
        IG_CHECK_EQ_U(out.joint_state.joint, j);
        IG_CHECK_EQ_U(out.joint_state.cycle_tag, j + 3u);
        IG_CHECK_NEAR(out.joint_state.q_rad, m.q_rad, 1e-6);
        IG_CHECK_NEAR(out.joint_state.dq_rad_s, m.dq_rad_s, 1e-6);
    }
    /* the counter advanced per ID */
    IG_CHECK_EQ_U(tx.counter[ig_native_slot_of_id(0x110u)], 1u);
}

/* Measured velocity rounds away from zero: the monitor never sees a slower joint. */
static void test_joint_velocity_rounds_away(void)
{
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    const double vals[] = {0.00011, -0.00011, 1.23451, -2.00009, 0.0};
    for (size_t i = 0; i < 5; ++i) {
        ig_native_joint_state m = {0, 0, 0.0f, (float)vals[i]};
        ig_can_frame f;
        CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_OK);
        const long long raw = rbits(f.data, 40, 24, 1);
        const double v = (double)m.dq_rad_s * 1e4;
        const long long want = (long long)(v >= 0 ? ceil(v - 1e-6) : floor(v + 1e-6));
        IG_CHECK_EQ_INT(raw, want);
        IG_CHECK_GE(fabs((double)raw / 1e4), fabs((double)m.dq_rad_s) * (1 - 1e-6));
    }
}

static void test_joint_state_ranges(void)
{
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_can_frame f;
    ig_native_joint_state m = {0, 0, 100.0f, 50.0f};
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_OK); /* at the limits */
    IG_CHECK_EQ_INT(rbits(f.data, 16, 24, 1), 1000000);
    IG_CHECK_EQ_INT(rbits(f.data, 40, 24, 1), 500000);
    m.q_rad = -99.9999f;
    m.dq_rad_s = -49.9999f;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_OK); /* just inside */
    m.q_rad = 100.0001f;
    m.dq_rad_s = 0.0f;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_E_RANGE); /* just outside */
    m.q_rad = 0.0f;
    m.dq_rad_s = -50.0001f;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_E_RANGE);
    m.dq_rad_s = NAN;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_E_NONFINITE);
    m.dq_rad_s = INFINITY;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_E_NONFINITE);
    m.dq_rad_s = 1e30f;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_E_RANGE);
    m.dq_rad_s = 0.0f;
    m.cycle_tag = 16;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_E_RANGE);
    m.cycle_tag = 0;
    m.joint = 7;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_E_ARG);
    CHECK_ST(ig_native_encode_joint_state(NULL, &m, &f), IG_E_ARG);

    /* decoder: raw at, inside, outside */
    rx_reset();
    const long long pos[] = {1000000, -1000000, 999999, 1000001, -1000001, -8388608};
    const int pos_ok[] = {1, 1, 1, 0, 0, 0};
    for (size_t i = 0; i < 6; ++i) {
        ig_can_frame g = blank(0x113u, 8, false);
        wbits(g.data, 16, 24, pos[i]);
        seal(&g);
        ig_native_msg out;
        CHECK_ST(dec(&g, &out), pos_ok[i] ? IG_OK : IG_E_RANGE);
        if (pos_ok[i]) {
            IG_CHECK_NEAR(out.joint_state.q_rad, (double)pos[i] / 1e4, 1e-5);
        }
    }
    const long long vel[] = {500000, -500000, 499999, 500001, -500001};
    const int vel_ok[] = {1, 1, 1, 0, 0};
    for (size_t i = 0; i < 5; ++i) {
        ig_can_frame g = blank(0x113u, 8, false);
        wbits(g.data, 40, 24, vel[i]);
        seal(&g);
        ig_native_msg out;
        CHECK_ST(dec(&g, &out), vel_ok[i] ? IG_OK : IG_E_RANGE);
    }
}

/* ---- malformed frames: length, type, CRC, counter; out never touched -------- */
static void test_malformed_never_half_applied(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_joint_state m = {2, 1, 0.5f, -0.25f};
    ig_can_frame good;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &good), IG_OK);

    ig_native_joint_state out;
    memset(&out, 0xA5, sizeof out);
    ig_native_joint_state sentinel;
    memset(&sentinel, 0xA5, sizeof sentinel);

    /* wrong lengths (re-protected so only the length is wrong) */
    for (uint8_t len = 0; len <= 12; ++len) {
        if (len == 8) {
            continue;
        }
        ig_can_frame f = good;
        f.len = len;
        if (len >= 2) {
            seal(&f);
        }
        CHECK_ST(ig_native_decode_joint_state(&g_rx, &f, &out), IG_E_FORMAT);
    }
    /* BRS without FD is no valid frame */
    ig_can_frame f = good;
    f.flags = IG_CAN_FLAG_BRS;
    seal(&f);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &f, &out), IG_E_FORMAT);
    /* bad CRC: every single-bit flip */
    for (unsigned bit = 0; bit < 64; ++bit) {
        ig_can_frame g = good;
        seal(&g);
        g.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        CHECK_ST(ig_native_decode_joint_state(&g_rx, &g, &out), IG_E_CRC);
        IG_CHECK_EQ_INT(g_rx.last_e2e, IG_E2E_WRONGCRC);
    }
    IG_CHECK(memcmp(&out, &sentinel, sizeof out) == 0);

    /* counter: fresh, then repeat, then a jump of 3 (max delta 1) */
    ig_can_frame a = good;
    seal(&a);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &a, &out), IG_OK);
    IG_CHECK_NEAR(out.q_rad, 0.5, 1e-6);
    memset(&out, 0xA5, sizeof out);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &a, &out), IG_E_SEQUENCE);
    IG_CHECK_EQ_INT(g_rx.last_e2e, IG_E2E_REPEATED);
    g_ctr[a.id] = ig_e2e_next_counter(ig_e2e_next_counter(g_ctr[a.id]));
    ig_can_frame b = good;
    seal(&b);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &b, &out), IG_E_SEQUENCE);
    IG_CHECK_EQ_INT(g_rx.last_e2e, IG_E2E_WRONGSEQUENCE);
    IG_CHECK(memcmp(&out, &sentinel, sizeof out) == 0);
    /* the next consecutive frame is accepted again */
    ig_can_frame c = good;
    seal(&c);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &c, &out), IG_OK);
    /* a frame of another ID's data ID (right CAN ID, CRC of 0x111) fails */
    ig_can_frame d = good;
    d.id = 0x111u;
    seal(&d);
    d.id = 0x112u;
    memset(&out, 0xA5, sizeof out);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &d, &out), IG_E_CRC);
    IG_CHECK(memcmp(&out, &sentinel, sizeof out) == 0);
    /* an 8-byte frame may come as FD (with or without BRS) */
    ig_can_frame e = good;
    seal(&e);
    e.flags = IG_CAN_FLAG_FD;
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &e, &out), IG_OK);
}

static void test_cycle_end_window(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_joint_state m = {0, 0, 0.0f, 0.0f};
    ig_can_frame f;
    CHECK_ST(ig_native_encode_joint_state(&tx, &m, &f), IG_OK);
    ig_native_joint_state out;
    seal(&f);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &f, &out), IG_OK);
    ig_native_rx_cycle_end(&g_rx); /* seen this cycle: window stays 1 */
    ig_native_rx_cycle_end(&g_rx); /* missed */
    ig_native_rx_cycle_end(&g_rx); /* missed */
    g_ctr[f.id] = ig_e2e_next_counter(ig_e2e_next_counter(g_ctr[f.id]));
    seal(&f);
    CHECK_ST(ig_native_decode_joint_state(&g_rx, &f, &out), IG_OK); /* delta 3 after 2 missed cycles */
    IG_CHECK_EQ_INT(g_rx.last_e2e, IG_E2E_OKSOMELOST);
}

/* ---- packed joint states (FD) ----------------------------------------------------- */
static void test_joint_states_fd(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    for (uint8_t n = 1; n <= 7; ++n) {
        ig_native_joint_states m;
        memset(&m, 0, sizeof m);
        m.cycle_tag = 9;
        m.n_joints = n;
        for (uint8_t j = 0; j < n; ++j) {
            m.q_rad[j] = (float)(0.1 * j - 0.3);
            m.dq_rad_s[j] = (float)(-0.2 * j + 0.05);
        }
        ig_can_frame f;
        CHECK_ST(ig_native_encode_joint_states_fd(&tx, &m, &f), IG_OK);
        IG_CHECK_EQ_U(f.id, 0x11Fu);
        IG_CHECK_EQ_U(f.len, 48u);
        IG_CHECK(f.flags & IG_CAN_FLAG_FD);
        for (uint8_t j = 0; j < n; ++j) {
            IG_CHECK_EQ_INT(rbits(f.data, 24 + 48 * j, 24, 1), llround((0.1 * j - 0.3) * 1e4));
            IG_CHECK_EQ_INT(rbits(f.data, 48 + 48 * j, 24, 1), llround((-0.2 * j + 0.05) * 1e4));
        }
        reseal(&f);
        ig_native_msg out;
        CHECK_ST(dec(&f, &out), IG_OK);
        IG_CHECK_EQ_U(out.joint_states.n_joints, n);
        IG_CHECK_EQ_U(out.joint_states.cycle_tag, 9u);
        for (uint8_t j = 0; j < 7; ++j) {
            IG_CHECK_NEAR(out.joint_states.q_rad[j], j < n ? m.q_rad[j] : 0.0f, 1e-6);
            IG_CHECK_NEAR(out.joint_states.dq_rad_s[j], j < n ? m.dq_rad_s[j] : 0.0f, 1e-6);
        }
    }
    ig_native_joint_states m;
    memset(&m, 0, sizeof m);
    ig_can_frame f;
    CHECK_ST(ig_native_encode_joint_states_fd(&tx, &m, &f), IG_E_RANGE); /* n = 0 */
    m.n_joints = 8;
    CHECK_ST(ig_native_encode_joint_states_fd(&tx, &m, &f), IG_E_RANGE);
    m.n_joints = 7;
    m.q_rad[6] = -100.01f;
    CHECK_ST(ig_native_encode_joint_states_fd(&tx, &m, &f), IG_E_RANGE);
    /* decoder: n 0 and 8 out of range; data in an unused slot or the tail; classic frame */
    const int ns[] = {0, 8, 255};
    for (int i = 0; i < 3; ++i) {
        ig_can_frame g = blank(0x11Fu, 48, true);
        wbits(g.data, 16, 8, ns[i]);
        seal(&g);
        ig_native_msg out;
        CHECK_ST(dec(&g, &out), IG_E_RANGE);
    }
    ig_can_frame g = blank(0x11Fu, 48, true);
    wbits(g.data, 16, 8, 3);
    wbits(g.data, 24 + 48 * 3, 24, 1); /* joint 3 unused but not zero */
    seal(&g);
    ig_native_msg out;
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x11Fu, 48, true);
    wbits(g.data, 16, 8, 7);
    g.data[47] = 1; /* tail */
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x11Fu, 48, true);
    wbits(g.data, 16, 8, 7);
    wbits(g.data, 24 + 48 * 6 + 24, 24, 500001); /* joint 6 velocity just outside */
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
    g = blank(0x11Fu, 48, false); /* FD layout in a non-FD frame */
    wbits(g.data, 16, 8, 1);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x11Fu, 64, true);
    wbits(g.data, 16, 8, 1);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
}

/* ---- velocity commands ------------------------------------------------------------ */
static void test_velocity_groups(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    for (uint8_t g = 0; g < 3; ++g) {
        ig_native_vel_group m = {g, 5, {0.0f, 0.0f, 0.0f}};
        for (int k = 0; k < 3; ++k) {
            if (g * 3 + k < 7) {
                m.dq_rad_s[k] = (float)(0.123 * (k + 1) * (g % 2 ? -1 : 1));
            }
        }
        ig_can_frame fr, fc;
        CHECK_ST(ig_native_encode_vel_request(&tx, &m, &fr), IG_OK);
        CHECK_ST(ig_native_encode_vel_clamped(&tx, &m, &fc), IG_OK);
        IG_CHECK_EQ_U(fr.id, 0x120u + g);
        IG_CHECK_EQ_U(fc.id, 0x108u + g);
        reseal(&fr);
        reseal(&fc);
        ig_native_msg out;
        CHECK_ST(dec(&fr, &out), IG_OK);
        IG_CHECK_EQ_INT(out.kind, IG_NATIVE_MSG_VEL_REQUEST);
        IG_CHECK_EQ_U(out.vel_group.group, g);
        IG_CHECK_EQ_U(out.vel_group.cycle_tag, 5u);
        for (int k = 0; k < 3; ++k) {
            IG_CHECK_NEAR(out.vel_group.dq_rad_s[k], m.dq_rad_s[k], 1e-6);
        }
        CHECK_ST(dec(&fc, &out), IG_OK);
        IG_CHECK_EQ_INT(out.kind, IG_NATIVE_MSG_VEL_CLAMPED);
    }
    /* group 2 has only joint 6: slots 1 and 2 must be zero */
    ig_native_vel_group m = {2, 0, {0.1f, 0.1f, 0.0f}};
    ig_can_frame f;
    CHECK_ST(ig_native_encode_vel_request(&tx, &m, &f), IG_E_RANGE);
    m.dq_rad_s[1] = NAN;
    CHECK_ST(ig_native_encode_vel_request(&tx, &m, &f), IG_E_NONFINITE);
    ig_can_frame g = blank(0x122u, 8, false);
    wbits(g.data, 32, 16, 1);
    seal(&g);
    ig_native_msg out;
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    m.group = 3;
    CHECK_ST(ig_native_encode_vel_request(&tx, &m, &f), IG_E_ARG);
}

/* Clamped commands round toward zero (never more than allowed), requests to nearest. */
static void test_velocity_rounding_and_ranges(void)
{
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    const double v[] = {0.0019, -0.0019, 1.2345, -29.9996, 0.0005, -0.0005};
    for (size_t i = 0; i < 6; ++i) {
        ig_native_vel_group m = {0, 0, {(float)v[i], 0.0f, 0.0f}};
        ig_can_frame fc, fr;
        CHECK_ST(ig_native_encode_vel_clamped(&tx, &m, &fc), IG_OK);
        CHECK_ST(ig_native_encode_vel_request(&tx, &m, &fr), IG_OK);
        const double x = (double)m.dq_rad_s[0] * 1e3;
        IG_CHECK_EQ_INT(rbits(fc.data, 16, 16, 1), (long long)trunc(x));
        IG_CHECK_EQ_INT(rbits(fr.data, 16, 16, 1), (long long)llround(x));
        IG_CHECK_LE(fabs((double)rbits(fc.data, 16, 16, 1) / 1e3), fabs((double)m.dq_rad_s[0]));
    }
    /* limits: 30 rad/s at, inside, outside */
    const float lim[] = {30.0f, -30.0f, 29.999f, 30.001f, -30.001f};
    const ig_status want[] = {IG_OK, IG_OK, IG_OK, IG_E_RANGE, IG_E_RANGE};
    for (size_t i = 0; i < 5; ++i) {
        ig_native_vel_group m = {1, 0, {0.0f, lim[i], 0.0f}};
        ig_native_vel_all a;
        memset(&a, 0, sizeof a);
        a.n_joints = 7;
        a.dq_rad_s[6] = lim[i];
        ig_can_frame f;
        CHECK_ST(ig_native_encode_vel_clamped(&tx, &m, &f), want[i]);
        CHECK_ST(ig_native_encode_vel_request_fd(&tx, &a, &f), want[i]);
    }
    rx_reset();
    const long long raw[] = {30000, -30000, 29999, 30001, -30001, -32768};
    for (size_t i = 0; i < 6; ++i) {
        ig_can_frame g = blank(0x108u, 8, false);
        wbits(g.data, 32, 16, raw[i]);
        seal(&g);
        ig_native_msg out;
        CHECK_ST(dec(&g, &out), i < 3 ? IG_OK : IG_E_RANGE);
        ig_can_frame h = blank(0x12Fu, 20, true);
        wbits(h.data, 16, 8, 7);
        wbits(h.data, 24 + 16 * 6, 16, raw[i]);
        seal(&h);
        CHECK_ST(dec(&h, &out), i < 3 ? IG_OK : IG_E_RANGE);
    }
}

static void test_velocity_fd(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_vel_all m;
    memset(&m, 0, sizeof m);
    m.n_joints = 6;
    m.cycle_tag = 15;
    for (int j = 0; j < 6; ++j) {
        m.dq_rad_s[j] = (float)(0.25 * j - 0.6);
    }
    ig_can_frame f;
    CHECK_ST(ig_native_encode_vel_clamped_fd(&tx, &m, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x10Fu);
    IG_CHECK_EQ_U(f.len, 20u);
    reseal(&f);
    ig_native_msg out;
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_INT(out.kind, IG_NATIVE_MSG_VEL_CLAMPED_FD);
    IG_CHECK_EQ_U(out.vel_all.n_joints, 6u);
    IG_CHECK_EQ_U(out.vel_all.cycle_tag, 15u);
    for (int j = 0; j < 7; ++j) {
        IG_CHECK_NEAR(out.vel_all.dq_rad_s[j], j < 6 ? m.dq_rad_s[j] : 0.0f, 1e-6);
    }
    CHECK_ST(ig_native_encode_vel_request_fd(&tx, &m, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x12Fu);
    reseal(&f);
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_INT(out.kind, IG_NATIVE_MSG_VEL_REQUEST_FD);
    /* unused slot non-zero; n out of range; wrong length */
    ig_can_frame g = blank(0x10Fu, 20, true);
    wbits(g.data, 16, 8, 2);
    wbits(g.data, 24 + 16 * 2, 16, 1);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x10Fu, 20, true);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
    g = blank(0x10Fu, 24, true);
    wbits(g.data, 16, 8, 2);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    m.n_joints = 0;
    CHECK_ST(ig_native_encode_vel_clamped_fd(&tx, &m, &f), IG_E_RANGE);
}

/* ---- status ---------------------------------------------------------------------------- */
static void test_status(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_status s = {1, true, 2, false, 0.73219f, 2, 3, 17, true, 1, 0};
    ig_can_frame f;
    CHECK_ST(ig_native_encode_status(&tx, &s, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x100u);
    /* alpha rounds down */
    IG_CHECK_EQ_INT(rbits(f.data, 24, 16, 0), (long long)floor((double)0.73219f * 1e4));
    reseal(&f);
    ig_native_msg out;
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_U(out.status.state, 1u);
    IG_CHECK(out.status.stop_output);
    IG_CHECK_EQ_U(out.status.stop_category, 2u);
    IG_CHECK(!out.status.standstill);
    IG_CHECK_NEAR(out.status.alpha, 0.7321, 1e-6);
    IG_CHECK_LE(out.status.alpha, s.alpha);
    IG_CHECK_EQ_INT(out.status.limiting_point, 2);
    IG_CHECK_EQ_INT(out.status.limiting_region, 3);
    IG_CHECK_EQ_U(out.status.fault_code, 17u);
    IG_CHECK(out.status.inputs_valid);
    IG_CHECK_EQ_U(out.status.payload_status, 1u);
    /* none = -1 <-> 0xF */
    s.limiting_point = -1;
    s.limiting_region = -1;
    s.alpha = 1.0f;
    CHECK_ST(ig_native_encode_status(&tx, &s, &f), IG_OK);
    IG_CHECK_EQ_INT(rbits(f.data, 40, 8, 0), 0xFF);
    IG_CHECK_EQ_INT(rbits(f.data, 24, 16, 0), 10000);
    reseal(&f);
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_INT(out.status.limiting_point, -1);
    IG_CHECK_EQ_INT(out.status.limiting_region, -1);
    IG_CHECK_EQ_DBL(out.status.alpha, 1.0);
    /* encoder ranges */
    ig_native_status b = s;
    b.alpha = 1.0001f;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    b.alpha = -0.0001f;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    b.alpha = NAN;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_NONFINITE);
    b = s;
    b.stop_category = 3;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    b = s;
    b.limiting_point = 4;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    b = s;
    b.limiting_region = 4;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    b = s;
    b.state = 16;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    b = s;
    b.payload_status = 4;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    /* StartupReason (bits 57..59, issue 12): 0..5 round-trip, 6 refused */
    b = s;
    b.startup_reason = 3;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_OK);
    IG_CHECK_EQ_INT(rbits(f.data, 57, 3, 0), 3);
    reseal(&f);
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_U(out.status.startup_reason, 3u);
    b.startup_reason = 6;
    CHECK_ST(ig_native_encode_status(&tx, &b, &f), IG_E_RANGE);
    /* decoder ranges: alpha 10000 ok, 10001 not; category 3; point 4..14; region 4; payload 4; reserved */
    struct {
        int start, n;
        long long v;
        ig_status want;
    } cases[] = {
        {24, 16, 10000, IG_OK},  {24, 16, 9999, IG_OK},   {24, 16, 10001, IG_E_RANGE}, {21, 2, 3, IG_E_RANGE},
        {40, 4, 3, IG_OK},       {40, 4, 4, IG_E_RANGE},  {40, 4, 14, IG_E_RANGE},     {44, 4, 4, IG_E_RANGE},
        {60, 4, 3, IG_OK},       {60, 4, 4, IG_E_RANGE},  {57, 3, 5, IG_OK},           {57, 3, 6, IG_E_RANGE},
        {12, 4, 1, IG_E_FORMAT},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        ig_can_frame g = blank(0x100u, 8, false);
        wbits(g.data, 40, 8, 0xFF);
        wbits(g.data, cases[i].start, cases[i].n, cases[i].v);
        seal(&g);
        CHECK_ST(dec(&g, &out), cases[i].want);
    }
}

/* ---- diagnostics ---------------------------------------------------------------------- */
static void test_diag(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_diag_point p = {3, 2, 12.3456f, 0.81234f, 0.45678f};
    ig_can_frame f;
    CHECK_ST(ig_native_encode_diag_point(&tx, &p, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x143u);
    /* mass and speed up, allowed speed down */
    IG_CHECK_EQ_INT(rbits(f.data, 16, 16, 0), (long long)ceil((double)p.reflected_mass_kg * 100));
    IG_CHECK_EQ_INT(rbits(f.data, 32, 16, 0), (long long)ceil((double)p.speed_m_s * 1e4));
    IG_CHECK_EQ_INT(rbits(f.data, 48, 16, 0), (long long)floor((double)p.allowed_speed_m_s * 1e4));
    reseal(&f);
    ig_native_msg out;
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_U(out.diag_point.point, 3u);
    IG_CHECK_EQ_INT(out.diag_point.limiting_region, 2);
    IG_CHECK_GE(out.diag_point.reflected_mass_kg, p.reflected_mass_kg);
    IG_CHECK_GE(out.diag_point.speed_m_s, p.speed_m_s);
    IG_CHECK_LE(out.diag_point.allowed_speed_m_s, p.allowed_speed_m_s);
    /* saturation: a huge mass reads as the top value ("at least") */
    p.reflected_mass_kg = 1e6f;
    p.allowed_speed_m_s = 100.0f;
    CHECK_ST(ig_native_encode_diag_point(&tx, &p, &f), IG_OK);
    IG_CHECK_EQ_INT(rbits(f.data, 16, 16, 0), 65535);
    IG_CHECK_EQ_INT(rbits(f.data, 48, 16, 0), 65535);
    p.reflected_mass_kg = -0.01f;
    CHECK_ST(ig_native_encode_diag_point(&tx, &p, &f), IG_E_RANGE);
    p.reflected_mass_kg = NAN;
    CHECK_ST(ig_native_encode_diag_point(&tx, &p, &f), IG_E_NONFINITE);
    p.reflected_mass_kg = 1.0f;
    p.limiting_region = 4;
    CHECK_ST(ig_native_encode_diag_point(&tx, &p, &f), IG_E_RANGE);
    p.point = 4;
    CHECK_ST(ig_native_encode_diag_point(&tx, &p, &f), IG_E_ARG);
    ig_can_frame g = blank(0x140u, 8, false);
    wbits(g.data, 12, 4, 5);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);

    ig_native_diag_forces fo = {{3999.1f, 341.0f, 0.0f, 8190.0f}};
    CHECK_ST(ig_native_encode_diag_forces(&tx, &fo, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x148u);
    for (int r = 0; r < 4; ++r) {
        IG_CHECK_EQ_INT(rbits(f.data, 16 + 12 * r, 12, 0), (long long)ceil((double)fo.force_N[r] / 2.0));
    }
    reseal(&f);
    CHECK_ST(dec(&f, &out), IG_OK);
    for (int r = 0; r < 4; ++r) {
        IG_CHECK_GE(out.diag_forces.force_N[r], fo.force_N[r]);
        IG_CHECK_LT(out.diag_forces.force_N[r], fo.force_N[r] + 2.0f + 1e-3f);
    }
    fo.force_N[0] = 9000.0f; /* saturates at 8190 */
    CHECK_ST(ig_native_encode_diag_forces(&tx, &fo, &f), IG_OK);
    IG_CHECK_EQ_INT(rbits(f.data, 16, 12, 0), 4095);
    fo.force_N[1] = -1.0f;
    CHECK_ST(ig_native_encode_diag_forces(&tx, &fo, &f), IG_E_RANGE);
    g = blank(0x148u, 8, false);
    wbits(g.data, 12, 4, 1);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
}

static void test_diag_fd(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_diag_all m;
    memset(&m, 0, sizeof m);
    m.n_points = 3;
    for (int p = 0; p < 3; ++p) {
        m.limiting_region[p] = (int8_t)(p == 1 ? -1 : p);
        m.reflected_mass_kg[p] = (float)(2.5 + p);
        m.speed_m_s[p] = (float)(0.1 * p);
        m.allowed_speed_m_s[p] = (float)(0.3 + p);
    }
    for (int r = 0; r < 4; ++r) {
        m.force_N[r] = (float)(100.05 * (r + 1));
    }
    ig_can_frame f;
    CHECK_ST(ig_native_encode_diag_fd(&tx, &m, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x14Fu);
    IG_CHECK_EQ_U(f.len, 48u);
    reseal(&f);
    ig_native_msg out;
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_U(out.diag_all.n_points, 3u);
    for (int p = 0; p < 4; ++p) {
        IG_CHECK_EQ_INT(out.diag_all.limiting_region[p], p < 3 ? m.limiting_region[p] : -1);
        IG_CHECK_NEAR(out.diag_all.reflected_mass_kg[p], m.reflected_mass_kg[p], 0.01);
        IG_CHECK_GE(out.diag_all.reflected_mass_kg[p], m.reflected_mass_kg[p]);
        IG_CHECK_LE(out.diag_all.allowed_speed_m_s[p], m.allowed_speed_m_s[p]);
    }
    for (int r = 0; r < 4; ++r) {
        IG_CHECK_GE(out.diag_all.force_N[r], m.force_N[r]);
        IG_CHECK_NEAR(out.diag_all.force_N[r], m.force_N[r], 0.1);
    }
    m.n_points = 5;
    CHECK_ST(ig_native_encode_diag_fd(&tx, &m, &f), IG_E_RANGE);
    ig_can_frame g = blank(0x14Fu, 48, true);
    wbits(g.data, 16, 8, 5);
    wbits(g.data, 280, 16, 0xFFFF);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
    g = blank(0x14Fu, 48, true);
    wbits(g.data, 16, 8, 0);
    wbits(g.data, 280, 16, 0xFFF0); /* point 0 unused but region 0 */
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x14Fu, 48, true);
    wbits(g.data, 16, 8, 0);
    wbits(g.data, 280, 16, 0xFFFF);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_OK);
    IG_CHECK_EQ_U(out.diag_all.n_points, 0u);
    g.data[40] = 1; /* tail */
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
}

/* ---- configuration ---------------------------------------------------------------- */
static void test_config_classic(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_config_request rq;
    memset(&rq, 0, sizeof rq);
    rq.payload.mass_kg = 1.234f;
    rq.payload.com_m[0] = 0.0123f;
    rq.payload.com_m[1] = -0.5f;
    rq.payload.com_m[2] = 2.047f;
    ig_can_frame f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, false, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x150u);
    IG_CHECK_EQ_INT(rbits(f.data, 16, 12, 0), 124); /* 1.234 kg rounded up to 1.24 */
    IG_CHECK_EQ_INT(rbits(f.data, 28, 12, 1), 12);
    IG_CHECK_EQ_INT(rbits(f.data, 40, 12, 1), -500);
    IG_CHECK_EQ_INT(rbits(f.data, 52, 12, 1), 2047);
    reseal(&f);
    ig_native_msg out;
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_INT(out.kind, IG_NATIVE_MSG_CONFIG_REQUEST);
    IG_CHECK_NEAR(out.config_request.payload.mass_kg, 1.24, 1e-6);
    IG_CHECK(!out.config_request.payload.has_inertia);
    IG_CHECK_NEAR(out.config_request.payload.com_m[1], -0.5, 1e-7);
    /* ack echoes what was applied, result in byte 1 bits 4..7 */
    ig_native_config_ack ack;
    memset(&ack, 0, sizeof ack);
    ack.result = IG_NATIVE_CFG_REFUSED_MOVING;
    ack.applied = out.config_request.payload;
    CHECK_ST(ig_native_encode_config_ack(&tx, &ack, false, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x151u);
    IG_CHECK_EQ_INT(rbits(f.data, 12, 4, 0), 2);
    reseal(&f);
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_INT(out.config_ack.result, IG_NATIVE_CFG_REFUSED_MOVING);
    IG_CHECK_NEAR(out.config_ack.applied.mass_kg, 1.24, 1e-6);
    IG_CHECK_NEAR(out.config_ack.applied.com_m[2], 2.047, 1e-6);
    /* ranges */
    rq.payload.mass_kg = 40.95f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, false, &f), IG_OK);
    rq.payload.mass_kg = 40.951f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, false, &f), IG_E_RANGE);
    rq.payload.mass_kg = -0.001f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, false, &f), IG_E_RANGE);
    rq.payload.mass_kg = 1.0f;
    rq.payload.com_m[0] = -2.0476f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, false, &f), IG_E_RANGE);
    rq.payload.com_m[0] = -2.0465f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, false, &f), IG_OK);
    rq.payload.has_inertia = true;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, false, &f), IG_E_UNSUPPORTED);
    ack.result = (ig_native_config_result)4;
    CHECK_ST(ig_native_encode_config_ack(&tx, &ack, false, &f), IG_E_RANGE);
    /* decoder: COM raw -2048 is outside, -2047 inside; reserved nibble in the request */
    ig_can_frame g = blank(0x150u, 8, false);
    wbits(g.data, 52, 12, -2048);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
    g = blank(0x150u, 8, false);
    wbits(g.data, 52, 12, -2047);
    wbits(g.data, 16, 12, 4095);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_OK);
    IG_CHECK_NEAR(out.config_request.payload.mass_kg, 40.95, 1e-5);
    g = blank(0x150u, 8, false);
    wbits(g.data, 12, 4, 1);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x151u, 8, false);
    wbits(g.data, 12, 4, 4);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
}

static void test_config_fd(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_config_request rq;
    memset(&rq, 0, sizeof rq);
    rq.tag = 77;
    rq.payload.mass_kg = 3.0001f;
    rq.payload.com_m[0] = 0.1f;
    rq.payload.com_m[1] = -0.02f;
    rq.payload.com_m[2] = 3.2767f;
    rq.payload.has_inertia = true;
    const float I[6] = {0.01234f, 0.02f, 6.5535f, -0.001f, 0.0f, 3.2767f};
    for (int k = 0; k < 6; ++k) {
        rq.payload.inertia_kgm2[k] = I[k];
    }
    ig_can_frame f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, true, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x158u);
    IG_CHECK_EQ_U(f.len, 24u);
    IG_CHECK_EQ_INT(rbits(f.data, 32, 16, 0), 3001); /* up to the next gram */
    IG_CHECK_EQ_INT(rbits(f.data, 96, 16, 0), 124);  /* 0.01234 up to 0.0124 */
    reseal(&f);
    ig_native_msg out;
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_INT(out.kind, IG_NATIVE_MSG_CONFIG_REQUEST_FD);
    IG_CHECK_EQ_U(out.config_request.tag, 77u);
    IG_CHECK(out.config_request.payload.has_inertia);
    IG_CHECK_NEAR(out.config_request.payload.mass_kg, 3.001, 1e-6);
    IG_CHECK_NEAR(out.config_request.payload.com_m[2], 3.2767, 1e-6);
    for (int k = 0; k < 6; ++k) {
        IG_CHECK_NEAR(out.config_request.payload.inertia_kgm2[k], I[k], 1e-4);
    }
    IG_CHECK_GE(out.config_request.payload.inertia_kgm2[0], I[0]);
    ig_native_config_ack ack;
    memset(&ack, 0, sizeof ack);
    ack.tag = 77;
    ack.result = IG_NATIVE_CFG_APPLIED;
    ack.applied = out.config_request.payload;
    CHECK_ST(ig_native_encode_config_ack(&tx, &ack, true, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x159u);
    reseal(&f);
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_U(out.config_ack.tag, 77u);
    IG_CHECK_EQ_INT(out.config_ack.result, IG_NATIVE_CFG_APPLIED);
    IG_CHECK_NEAR(out.config_ack.applied.inertia_kgm2[5], 3.2767, 1e-6);
    /* ranges */
    rq.payload.mass_kg = 65.535f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, true, &f), IG_OK);
    rq.payload.mass_kg = 65.536f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, true, &f), IG_E_RANGE);
    rq.payload.mass_kg = 1.0f;
    rq.payload.inertia_kgm2[2] = 6.5536f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, true, &f), IG_E_RANGE);
    rq.payload.inertia_kgm2[2] = -0.0001f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, true, &f), IG_E_RANGE);
    rq.payload.inertia_kgm2[2] = 0.0f;
    rq.payload.inertia_kgm2[4] = -3.2768f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, true, &f), IG_E_RANGE);
    rq.payload.inertia_kgm2[4] = 0.0f;
    rq.payload.com_m[1] = -3.27676f;
    CHECK_ST(ig_native_encode_config_request(&tx, &rq, true, &f), IG_E_RANGE);
    /* decoder: inertia bytes without the flag; reserved flag bits; -32768; classic frame for the FD id */
    ig_can_frame g = blank(0x158u, 24, true);
    wbits(g.data, 96, 16, 5);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x158u, 24, true);
    wbits(g.data, 25, 1, 1);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x158u, 24, true);
    wbits(g.data, 28, 4, 1); /* result bits in a request */
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x158u, 24, true);
    wbits(g.data, 48, 16, -32768);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
    g = blank(0x158u, 24, true);
    wbits(g.data, 24, 1, 1);
    wbits(g.data, 160, 16, -32768);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
    g = blank(0x158u, 24, false);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = blank(0x159u, 24, true);
    wbits(g.data, 28, 4, 4);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_RANGE);
}

/* ---- fault reset, heartbeat ------------------------------------------------------------- */
static void test_fault_reset_and_heartbeat(void)
{
    rx_reset();
    ig_native_tx tx;
    ig_native_tx_init(&tx);
    ig_native_fault_reset r = {16};
    ig_can_frame f;
    CHECK_ST(ig_native_encode_fault_reset(&tx, &r, &f), IG_OK);
    IG_CHECK_EQ_U(f.id, 0x160u);
    IG_CHECK_EQ_INT(rbits(f.data, 16, 16, 0), 0xC1EA);
    reseal(&f);
    ig_native_msg out;
    CHECK_ST(dec(&f, &out), IG_OK);
    IG_CHECK_EQ_U(out.fault_reset.fault_code, 16u);
    ig_can_frame g = f;
    wbits(g.data, 16, 16, 0xC1EB); /* wrong key */
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
    g = f;
    g.data[7] = 1; /* reserved */
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);

    for (uint8_t node = 0; node < 2; ++node) {
        ig_native_heartbeat h = {node, 3, 0xFEDCBA98u};
        CHECK_ST(ig_native_encode_heartbeat(&tx, &h, &f), IG_OK);
        IG_CHECK_EQ_U(f.id, 0x170u + node);
        IG_CHECK_EQ_INT(rbits(f.data, 56, 8, 0), IG_NATIVE_PROTOCOL_VERSION);
        reseal(&f);
        CHECK_ST(dec(&f, &out), IG_OK);
        IG_CHECK_EQ_U(out.heartbeat.node, node);
        IG_CHECK_EQ_U(out.heartbeat.node_state, 3u);
        IG_CHECK_EQ_U(out.heartbeat.uptime_ms, 0xFEDCBA98u);
        IG_CHECK_EQ_U(out.index, node);
    }
    ig_native_heartbeat h = {2, 0, 0};
    CHECK_ST(ig_native_encode_heartbeat(&tx, &h, &f), IG_E_ARG);
    g = blank(0x170u, 8, false);
    wbits(g.data, 56, 8, IG_NATIVE_PROTOCOL_VERSION + 1);
    seal(&g);
    CHECK_ST(dec(&g, &out), IG_E_FORMAT);
}

/* Every kind: wrong length and bad CRC are reported as such through the dispatcher. */
static void test_every_kind_length_and_crc(void)
{
    rx_reset();
    for (uint32_t id = 0; id < 0x800; ++id) {
        if (ig_native_slot_of_id(id) < 0) {
            continue;
        }
        bool fd = false;
        const uint8_t len = len_of(id, &fd);
        const uint8_t wrong[] = {(uint8_t)(len - 1u), (uint8_t)(len == 64u ? 48u : 64u), 2u};
        for (int w = 0; w < 3; ++w) {
            ig_can_frame f = blank(id, wrong[w], fd);
            seal(&f);
            ig_native_msg m;
            CHECK_ST(dec(&f, &m), IG_E_FORMAT);
        }
        ig_can_frame f = blank(id, len, fd);
        seal(&f);
        f.data[len - 1u] ^= 0x40u;
        ig_native_msg m;
        CHECK_ST(dec(&f, &m), IG_E_CRC);
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_ids_and_slots);
    IG_RUN(test_unknown_ids_not_mine);
    IG_RUN(test_joint_state_roundtrip);
    IG_RUN(test_joint_velocity_rounds_away);
    IG_RUN(test_joint_state_ranges);
    IG_RUN(test_malformed_never_half_applied);
    IG_RUN(test_cycle_end_window);
    IG_RUN(test_joint_states_fd);
    IG_RUN(test_velocity_groups);
    IG_RUN(test_velocity_rounding_and_ranges);
    IG_RUN(test_velocity_fd);
    IG_RUN(test_status);
    IG_RUN(test_diag);
    IG_RUN(test_diag_fd);
    IG_RUN(test_config_classic);
    IG_RUN(test_config_fd);
    IG_RUN(test_fault_reset_and_heartbeat);
    IG_RUN(test_every_kind_length_and_crc);
    return ig_test_finish();
}

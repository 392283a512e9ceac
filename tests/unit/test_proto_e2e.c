/* E2E profile-11 style protect/check: the cross-profile vectors (8 zero
 * bytes, data ID 0x123; AUTOSARNexus/autosar-e2e test/test_p11.py and
 * test_p01.py) and the receiver classification. */
#include "firmware/protocol/ig_e2e.h"
#include "firmware/protocol/ig_crc8.h"
#include "tests/harness/ig_test.h"

/* the harness macros evaluate their arguments more than once */
#define CHECK_ST(call, want)               \
    do {                                   \
        const long long got_ = (call);     \
        IG_CHECK_EQ_INT(got_, (want));     \
    } while (0)

static ig_e2e_config cfg_of(ig_e2e_id_mode mode, uint8_t max_delta)
{
    ig_e2e_config c;
    c.data_id = 0x123u;
    c.mode = mode;
    c.max_delta_counter = max_delta;
    return c;
}

static void vec_case(ig_e2e_id_mode mode, uint8_t counter, uint8_t b0, uint8_t b1)
{
    uint8_t d[8] = {0};
    const ig_e2e_config c = cfg_of(mode, 1u);
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, counter, d, 8), IG_OK);
    IG_CHECK_EQ_U(d[0], b0);
    IG_CHECK_EQ_U(d[1], b1);
    for (int i = 2; i < 8; ++i) {
        IG_CHECK_EQ_U(d[i], 0u);
    }
}

static void test_vectors_both(void)
{
    vec_case(IG_E2E_ID_BOTH, 0u, 0xCCu, 0x00u);
    vec_case(IG_E2E_ID_BOTH, 1u, 0x91u, 0x01u);
}

static void test_vectors_nibble(void)
{
    vec_case(IG_E2E_ID_NIBBLE, 0u, 0x2Au, 0x10u);
    vec_case(IG_E2E_ID_NIBBLE, 1u, 0x77u, 0x11u);
}

/* The vectors as received: a fresh receiver classifies them INITIAL then OK. */
static void test_vectors_check(void)
{
    const ig_e2e_id_mode modes[2] = {IG_E2E_ID_BOTH, IG_E2E_ID_NIBBLE};
    const uint8_t f[2][2][8] = {{{0xCC, 0x00}, {0x91, 0x01}}, {{0x2A, 0x10}, {0x77, 0x11}}};
    for (int m = 0; m < 2; ++m) {
        const ig_e2e_config c = cfg_of(modes[m], 1u);
        ig_e2e_rx_state st;
        ig_e2e_rx_init(&st, &c);
        CHECK_ST(ig_e2e_check(&c, &st, f[m][0], 8), IG_E2E_INITIAL);
        CHECK_ST(ig_e2e_check(&c, &st, f[m][1], 8), IG_E2E_OK);
    }
}

/* Independent reading of the CRC: the J1850 register from 0x00 over
 * id_lo, id_hi (or 0 in NIBBLE), bytes 1..n-1, no final XOR, equals
 * ig_crc8_j1850 with init 0xFF ... computed here by brute force bitwise. */
static uint8_t ref_crc(const uint8_t *bytes, size_t n)
{
    uint8_t r = 0;
    for (size_t i = 0; i < n; ++i) {
        r ^= bytes[i];
        for (int b = 0; b < 8; ++b) {
            r = (uint8_t)((r & 0x80u) ? (((unsigned)r << 1) ^ 0x1Du) : ((unsigned)r << 1));
        }
    }
    return r;
}

static void test_crc_covers_id_and_payload(void)
{
    ig_test_rng rng;
    ig_test_rng_seed(&rng, 11u);
    for (int it = 0; it < 200; ++it) {
        ig_e2e_config c = cfg_of((it & 1) ? IG_E2E_ID_NIBBLE : IG_E2E_ID_BOTH, 1u);
        c.data_id = (uint16_t)ig_test_rng_u64(&rng);
        uint8_t d[64];
        const size_t len = 2u + (size_t)(ig_test_rng_u64(&rng) % 63u);
        for (size_t i = 0; i < len; ++i) {
            d[i] = (uint8_t)ig_test_rng_u64(&rng);
        }
        const uint8_t counter = (uint8_t)(ig_test_rng_u64(&rng) % 15u);
        IG_CHECK_EQ_INT(ig_e2e_protect(&c, counter, d, len), IG_OK);
        uint8_t ref[66];
        ref[0] = (uint8_t)(c.data_id & 0xFF);
        ref[1] = (c.mode == IG_E2E_ID_NIBBLE) ? 0u : (uint8_t)(c.data_id >> 8);
        for (size_t i = 1; i < len; ++i) {
            ref[i + 1] = d[i];
        }
        IG_CHECK_EQ_U(d[0], ref_crc(ref, len + 1));
        IG_CHECK_EQ_U(d[1] & 0x0Fu, counter);
        if (c.mode == IG_E2E_ID_NIBBLE) {
            IG_CHECK_EQ_U(d[1] >> 4, (c.data_id >> 8) & 0x0Fu);
        }
    }
}

static void test_protect_rejects(void)
{
    uint8_t d[8] = {0x55, 0xA0, 1, 2, 3, 4, 5, 6};
    ig_e2e_config c = cfg_of(IG_E2E_ID_BOTH, 1u);
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, 15u, d, 8), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, 0u, d, 1), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, 0u, NULL, 8), IG_E_ARG);
    IG_CHECK_EQ_INT(ig_e2e_protect(NULL, 0u, d, 8), IG_E_ARG);
    c.max_delta_counter = 0u;
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, 0u, d, 8), IG_E_ARG);
    c.max_delta_counter = 15u;
    IG_CHECK_EQ_INT(ig_e2e_config_check(&c), IG_E_CONFIG);
    c.max_delta_counter = 14u;
    IG_CHECK_EQ_INT(ig_e2e_config_check(&c), IG_OK);
    c.mode = (ig_e2e_id_mode)7;
    IG_CHECK_EQ_INT(ig_e2e_config_check(&c), IG_E_CONFIG);
    IG_CHECK_EQ_INT(ig_e2e_config_check(NULL), IG_E_ARG);
    /* untouched on error */
    IG_CHECK_EQ_U(d[0], 0x55u);
    IG_CHECK_EQ_U(d[1], 0xA0u);
    /* BOTH keeps the application's high nibble */
    c = cfg_of(IG_E2E_ID_BOTH, 1u);
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, 3u, d, 8), IG_OK);
    IG_CHECK_EQ_U(d[1], 0xA3u);
}

static void test_counter_sequence(void)
{
    uint8_t c = 0;
    for (int i = 0; i < 30; ++i) {
        IG_CHECK_EQ_U(c, (unsigned)(i % 15));
        c = ig_e2e_next_counter(c);
    }
    IG_CHECK_EQ_U(ig_e2e_next_counter(14u), 0u);
    IG_CHECK_EQ_U(ig_e2e_next_counter(15u), 0u);
    IG_CHECK_EQ_U(ig_e2e_next_counter(200u), 0u);
}

static ig_e2e_status send(const ig_e2e_config *c, ig_e2e_rx_state *st, uint8_t counter)
{
    uint8_t d[8] = {0, 0, 9, 8, 7, 6, 5, 4};
    (void)ig_e2e_protect(c, counter, d, 8);
    return ig_e2e_check(c, st, d, 8);
}

static void test_classification(void)
{
    const ig_e2e_config c = cfg_of(IG_E2E_ID_BOTH, 2u);
    ig_e2e_rx_state st;
    ig_e2e_rx_init(&st, &c);
    CHECK_ST(send(&c, &st, 5u), IG_E2E_INITIAL);
    CHECK_ST(send(&c, &st, 6u), IG_E2E_OK);
    CHECK_ST(send(&c, &st, 6u), IG_E2E_REPEATED);
    CHECK_ST(send(&c, &st, 8u), IG_E2E_OKSOMELOST);   /* delta 2 = max */
    CHECK_ST(send(&c, &st, 11u), IG_E2E_WRONGSEQUENCE); /* delta 3 > max */
    CHECK_ST(send(&c, &st, 12u), IG_E2E_OK);           /* resynchronised */
    CHECK_ST(send(&c, &st, 14u), IG_E2E_OKSOMELOST);
    CHECK_ST(send(&c, &st, 0u), IG_E2E_OK);            /* wrap 14 -> 0 */
    CHECK_ST(send(&c, &st, 14u), IG_E2E_WRONGSEQUENCE); /* backwards = delta 14 */
    CHECK_ST(send(&c, &st, 14u), IG_E2E_REPEATED);
    IG_CHECK(ig_e2e_is_fresh(IG_E2E_OK));
    IG_CHECK(ig_e2e_is_fresh(IG_E2E_OKSOMELOST));
    IG_CHECK(!ig_e2e_is_fresh(IG_E2E_INITIAL));
    IG_CHECK(!ig_e2e_is_fresh(IG_E2E_REPEATED));
    IG_CHECK(!ig_e2e_is_fresh(IG_E2E_WRONGSEQUENCE));
    IG_CHECK(!ig_e2e_is_fresh(IG_E2E_WRONGCRC));
    IG_CHECK(!ig_e2e_is_fresh(IG_E2E_NONEWDATA));
}

/* Every delta 0..14 classified per the rule, with max_delta 1..14. */
static void test_every_delta(void)
{
    for (uint8_t maxd = 1; maxd <= 14; ++maxd) {
        for (uint8_t delta = 0; delta < 15; ++delta) {
            const ig_e2e_config c = cfg_of(IG_E2E_ID_BOTH, maxd);
            ig_e2e_rx_state st;
            ig_e2e_rx_init(&st, &c);
            CHECK_ST(send(&c, &st, 7u), IG_E2E_INITIAL);
            const ig_e2e_status s = send(&c, &st, (uint8_t)((7u + delta) % 15u));
            const ig_e2e_status want = (delta == 0)       ? IG_E2E_REPEATED
                                       : (delta == 1)     ? IG_E2E_OK
                                       : (delta <= maxd)  ? IG_E2E_OKSOMELOST
                                                          : IG_E2E_WRONGSEQUENCE;
            IG_CHECK_EQ_INT(s, want);
        }
    }
}

static void test_no_new_data_widens_window(void)
{
    const ig_e2e_config c = cfg_of(IG_E2E_ID_BOTH, 1u);
    ig_e2e_rx_state st;
    ig_e2e_rx_init(&st, &c);
    CHECK_ST(send(&c, &st, 0u), IG_E2E_INITIAL);
    CHECK_ST(ig_e2e_check(&c, &st, NULL, 0), IG_E2E_NONEWDATA);
    CHECK_ST(ig_e2e_rx_no_new_data(&st), IG_E2E_NONEWDATA);
    /* two cycles missed: delta 3 is allowed now */
    CHECK_ST(send(&c, &st, 3u), IG_E2E_OKSOMELOST);
    /* and the window is back to 1 */
    CHECK_ST(send(&c, &st, 5u), IG_E2E_WRONGSEQUENCE);
    for (int i = 0; i < 40; ++i) {
        (void)ig_e2e_rx_no_new_data(&st);
    }
    IG_CHECK_EQ_U(st.allowed_delta, 14u);
}

static void test_corruption(void)
{
    const ig_e2e_config c = cfg_of(IG_E2E_ID_BOTH, 1u);
    ig_e2e_rx_state st;
    ig_e2e_rx_init(&st, &c);
    CHECK_ST(send(&c, &st, 0u), IG_E2E_INITIAL);
    uint8_t d[8] = {0, 0, 1, 2, 3, 4, 5, 6};
    IG_CHECK_EQ_INT(ig_e2e_protect(&c, 1u, d, 8), IG_OK);
    /* every single-bit flip anywhere is WRONGCRC, and leaves the state alone */
    for (unsigned bit = 0; bit < 64; ++bit) {
        d[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        const ig_e2e_rx_state before = st;
        CHECK_ST(ig_e2e_check(&c, &st, d, 8), IG_E2E_WRONGCRC);
        IG_CHECK_EQ_U(st.last_counter, before.last_counter);
        d[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
    /* another data ID's frame is a CRC error */
    ig_e2e_config other = c;
    other.data_id = 0x124u;
    CHECK_ST(ig_e2e_check(&other, &st, d, 8), IG_E2E_WRONGCRC);
    /* counter 0xF with a matching CRC is still rejected */
    uint8_t e[8] = {0, 0x0F, 0, 0, 0, 0, 0, 0};
    e[0] = ig_e2e_crc(&c, e, 8);
    CHECK_ST(ig_e2e_check(&c, &st, e, 8), IG_E2E_WRONGCRC);
    /* NIBBLE: a wrong nibble is rejected even with a matching CRC */
    const ig_e2e_config cn = cfg_of(IG_E2E_ID_NIBBLE, 1u);
    ig_e2e_rx_state sn;
    ig_e2e_rx_init(&sn, &cn);
    uint8_t g[8] = {0, 0x21, 0, 0, 0, 0, 0, 0};
    g[0] = ig_e2e_crc(&cn, g, 8);
    CHECK_ST(ig_e2e_check(&cn, &sn, g, 8), IG_E2E_WRONGCRC);
    /* too short, NULL state, bad config */
    CHECK_ST(ig_e2e_check(&c, &st, d, 1), IG_E2E_WRONGCRC);
    CHECK_ST(ig_e2e_check(&c, NULL, d, 8), IG_E2E_WRONGCRC);
    CHECK_ST(ig_e2e_check(NULL, &st, d, 8), IG_E2E_WRONGCRC);
    CHECK_ST(ig_e2e_check(&c, &st, d, 8), IG_E2E_OK);
    IG_CHECK_EQ_U(ig_e2e_counter_of(d, 8), 1u);
    IG_CHECK_EQ_U(ig_e2e_counter_of(d, 1), 0xFFu);
    IG_CHECK_EQ_U(ig_e2e_crc(&c, d, 1), 0u);
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_vectors_both);
    IG_RUN(test_vectors_nibble);
    IG_RUN(test_vectors_check);
    IG_RUN(test_crc_covers_id_and_payload);
    IG_RUN(test_protect_rejects);
    IG_RUN(test_counter_sequence);
    IG_RUN(test_classification);
    IG_RUN(test_every_delta);
    IG_RUN(test_no_new_data_widens_window);
    IG_RUN(test_corruption);
    return ig_test_finish();
}

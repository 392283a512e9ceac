/* CRC-8 SAE J1850 and CRC-8H2F against the AUTOSAR CRC-library vectors
 * (torsko/autosar-e2e crc/test/test_data.h) and the check/magic values of
 * crc/include/Crc.h. */
#include "firmware/protocol/ig_crc8.h"
#include "tests/harness/ig_test.h"

typedef struct {
    uint8_t data[9];
    size_t len;
    uint8_t j1850;
    uint8_t h2f;
} vec;

static const vec k_vecs[] = {
    {{0x00, 0x00, 0x00, 0x00}, 4, 0x59, 0x12},
    {{0xF2, 0x01, 0x83}, 3, 0x37, 0xC2},
    {{0x0F, 0xAA, 0x00, 0x55}, 4, 0x79, 0xC6},
    {{0x00, 0xFF, 0x55, 0x11}, 4, 0xB8, 0x77},
    {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 9, 0xCB, 0x11},
    {{0x92, 0x6B, 0x55}, 3, 0x8C, 0x33},
    {{0xFF, 0xFF, 0xFF, 0xFF}, 4, 0x74, 0x6C},
};

static void test_autosar_vectors(void)
{
    for (size_t i = 0; i < sizeof(k_vecs) / sizeof(k_vecs[0]); ++i) {
        IG_CHECK_EQ_U(ig_crc8_j1850(k_vecs[i].data, k_vecs[i].len), k_vecs[i].j1850);
        IG_CHECK_EQ_U(ig_crc8_h2f(k_vecs[i].data, k_vecs[i].len), k_vecs[i].h2f);
    }
}

static void test_check_values(void)
{
    const uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    IG_CHECK_EQ_U(ig_crc8_j1850(s, sizeof s), 0x4Bu);
    IG_CHECK_EQ_U(ig_crc8_h2f(s, sizeof s), 0xDFu);
}

/* Magic check: the shift register (before the final XOR) after the data
 * with its own CRC appended is the published magic value (Crc.h: J1850
 * 0xC4, H2F 0x42). */
static void test_magic(void)
{
    const uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9', 0};
    uint8_t buf[10];
    for (size_t i = 0; i < 9; ++i) {
        buf[i] = s[i];
    }
    buf[9] = ig_crc8_j1850(s, 9);
    IG_CHECK_EQ_U(ig_crc8_j1850_update(0xFFu, buf, 10), 0xC4u);
    buf[9] = ig_crc8_h2f(s, 9);
    IG_CHECK_EQ_U(ig_crc8_h2f_update(0xFFu, buf, 10), 0x42u);
}

/* Chaining the raw update over split data equals one pass. */
static void test_update_chains(void)
{
    const uint8_t d[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
    for (size_t cut = 0; cut <= sizeof d; ++cut) {
        uint8_t r = ig_crc8_j1850_update(0xFFu, d, cut);
        r = ig_crc8_j1850_update(r, d + cut, sizeof d - cut);
        const unsigned rr = (unsigned)r ^ 0xFFu;
        IG_CHECK_EQ_U(rr, 0xCBu);
        uint8_t h = ig_crc8_h2f_update(0xFFu, d, cut);
        h = ig_crc8_h2f_update(h, d + cut, sizeof d - cut);
        const unsigned hh = (unsigned)h ^ 0xFFu;
        IG_CHECK_EQ_U(hh, 0x11u);
    }
    IG_CHECK_EQ_U(ig_crc8_j1850_update(0x5Au, NULL, 3), 0x5Au);
    IG_CHECK_EQ_U(ig_crc8_j1850(NULL, 0), 0u); /* init ^ xorout */
}

/* Every single-bit error in an 8-byte frame changes the CRC (a CRC with a
 * non-trivial polynomial detects all single-bit errors). */
static void test_single_bit_errors_detected(void)
{
    uint8_t d[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    const uint8_t c = ig_crc8_j1850(d, 8);
    for (unsigned bit = 0; bit < 64; ++bit) {
        d[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        IG_CHECK(ig_crc8_j1850(d, 8) != c);
        d[bit / 8] ^= (uint8_t)(1u << (bit % 8));
    }
}

int main(int argc, char **argv)
{
    ig_test_init(argc, argv);
    IG_RUN(test_autosar_vectors);
    IG_RUN(test_check_values);
    IG_RUN(test_magic);
    IG_RUN(test_update_chains);
    IG_RUN(test_single_bit_errors_detected);
    return ig_test_finish();
}

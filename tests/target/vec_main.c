/* ig_vec: formatting, the input generator and the list of suites. */
#include "tests/target/ig_vec.h"

#include <stdint.h>

static void put_hex(char *p, uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    p[0] = '0';
    p[1] = 'x';
    for (uint32_t i = 0u; i < 8u; i++) {
        p[2u + i] = digits[(v >> (28u - (4u * i))) & 0xFu];
    }
}

static void emit(const char *tag, uint32_t index, char kind, uint32_t bits)
{
    char line[96];
    uint32_t n = 0u;
    for (uint32_t i = 0u; (tag[i] != '\0') && (n < 60u); i++) {
        line[n] = tag[i];
        n++;
    }
    line[n] = ' ';
    n++;
    char dec[10];
    uint32_t k = 0u;
    uint32_t v = index;
    do {
        dec[k] = (char)('0' + (v % 10u));
        k++;
        v /= 10u;
    } while ((v != 0u) && (k < 10u));
    while (k > 0u) {
        k--;
        line[n] = dec[k];
        n++;
    }
    line[n] = ' ';
    line[n + 1u] = kind;
    line[n + 2u] = ' ';
    n += 3u;
    put_hex(&line[n], bits);
    n += 10u;
    line[n] = '\n';
    line[n + 1u] = '\0';
    ig_vec_write(line);
}

void ig_vec_f32(const char *tag, uint32_t index, float v)
{
    union {
        float f;
        uint32_t u;
    } b;
    b.f = v;
    emit(tag, index, 'f', b.u);
}

void ig_vec_u32(const char *tag, uint32_t index, uint32_t v)
{
    emit(tag, index, 'u', v);
}

uint32_t ig_vec_rng_u32(ig_vec_rng *r)
{
    r->s = (r->s * 1664525u) + 1013904223u;
    return r->s;
}

float ig_vec_rng_range(ig_vec_rng *r, float lo, float hi)
{
    /* 24 random bits -> [0, 1] exactly representable in float */
    uint32_t u = ig_vec_rng_u32(r) >> 8;
    float t = (float)u / 16777215.0f;
    return lo + ((hi - lo) * t);
}

void ig_vec_run_all(void)
{
    ig_vec_core();
#if defined(IG_VEC_HAVE_RBD) && IG_VEC_HAVE_RBD
    ig_vec_rbd();
#endif
#if defined(IG_VEC_HAVE_MONITOR) && IG_VEC_HAVE_MONITOR
    ig_vec_monitor();
#endif
}

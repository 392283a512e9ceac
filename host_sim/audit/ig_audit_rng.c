/* ig_audit_rng: splitmix64-seeded xoshiro256** (see the header). */
#include "host_sim/audit/ig_audit_rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

void ig_audit_rng_seed(ig_audit_rng *r, uint64_t seed, uint64_t index)
{
    /* two splitmix rounds mix seed and index so that neighbouring
     * (seed, index) pairs give unrelated streams */
    uint64_t x = seed;
    uint64_t a = splitmix64(&x);
    x = a ^ (index * 0xD1342543DE82EF95ull);
    for (int i = 0; i < 4; i++) {
        r->s[i] = splitmix64(&x);
    }
    if ((r->s[0] | r->s[1] | r->s[2] | r->s[3]) == 0u) {
        r->s[0] = 1u; /* the all-zero state is the one fixed point */
    }
}

uint64_t ig_audit_rng_next(ig_audit_rng *r)
{
    uint64_t *s = r->s;
    const uint64_t result = rotl(s[1] * 5u, 7) * 9u;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double ig_audit_rng_uniform(ig_audit_rng *r)
{
    return (double)(ig_audit_rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

double ig_audit_rng_normal(ig_audit_rng *r)
{
    double u1 = ig_audit_rng_uniform(r);
    double u2 = ig_audit_rng_uniform(r);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

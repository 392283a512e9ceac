/* ig_plant_rng: see the header. */
#include "host_sim/plant/ig_plant_rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

void ig_plant_rng_seed(ig_plant_rng *r, uint64_t seed, uint64_t stream_id)
{
    uint64_t x = seed ^ (stream_id * 0xD1B54A32D192ED03ull);
    r->s = splitmix64(&x);
    if (r->s == 0u) {
        r->s = 0x2545F4914F6CDD1Dull; /* xorshift must not start at 0 */
    }
}

uint64_t ig_plant_rng_u64(ig_plant_rng *r)
{
    uint64_t x = r->s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    r->s = x;
    return x * 0x2545F4914F6CDD1Dull;
}

double ig_plant_rng_uniform(ig_plant_rng *r)
{
    return (double)(ig_plant_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0);
}

double ig_plant_rng_gauss(ig_plant_rng *r)
{
    /* Box-Muller; u1 in (0, 1] so log() is finite. */
    double u1 = 1.0 - ig_plant_rng_uniform(r);
    double u2 = ig_plant_rng_uniform(r);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

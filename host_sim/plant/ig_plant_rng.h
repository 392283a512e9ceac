/* ig_plant_rng: the plant's deterministic random numbers (host).
 *
 * Every random draw in the plant (encoder noise, fault selection) comes from
 * one of these, seeded from --seed, so a run is reproducible to the bit for
 * a given seed on a given build. splitmix64 for seeding, xorshift64* for the
 * stream; the gaussian uses Box-Muller (libm log/sqrt/cos, deterministic for
 * one libm). Not for cryptography. */
#ifndef IG_PLANT_RNG_H
#define IG_PLANT_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t s; /* never 0 */
} ig_plant_rng;

/* Seeds the stream; any seed (0 included) gives a valid non-zero state.
 * stream_id separates independent streams drawn from one seed. */
void ig_plant_rng_seed(ig_plant_rng *r, uint64_t seed, uint64_t stream_id);
uint64_t ig_plant_rng_u64(ig_plant_rng *r);
/* Uniform in [0, 1), 53 bits. */
double ig_plant_rng_uniform(ig_plant_rng *r);
/* Standard normal (mean 0, deviation 1). */
double ig_plant_rng_gauss(ig_plant_rng *r);

#endif

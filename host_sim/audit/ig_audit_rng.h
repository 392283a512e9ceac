/* ig_audit_rng: the design audit's own seeded random numbers (host).
 *
 * Counter-based so a sweep is reproducible whatever the thread count:
 * sample i of a run with seed S draws from a generator seeded by
 * (S, i) alone. Generator: xoshiro256** (Blackman and Vigna, 2018), its
 * state filled by splitmix64 (Steele, Lea, Flood, 2014), the seeding the
 * xoshiro authors recommend. Not for cryptography. */
#ifndef IG_AUDIT_RNG_H
#define IG_AUDIT_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t s[4];
} ig_audit_rng;

/* Seeds the generator of sample `index` of a run with seed `seed`. */
void ig_audit_rng_seed(ig_audit_rng *r, uint64_t seed, uint64_t index);
/* Next 64 random bits. */
uint64_t ig_audit_rng_next(ig_audit_rng *r);
/* Uniform double in [0, 1): the top 53 bits. */
double ig_audit_rng_uniform(ig_audit_rng *r);
/* Standard normal (Box-Muller; uses two uniforms). */
double ig_audit_rng_normal(ig_audit_rng *r);

#endif

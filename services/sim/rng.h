/* The simulator's own pseudo-random numbers: xoshiro256** (Blackman and
 * Vigna's generator, written here from its published recurrence), seeded
 * through splitmix64, with normals by Marsaglia's polar method. Our own so that a seed gives
 * the same numbers on every libc, which rand()/random() do not promise. */
#ifndef CDSR_SIM_RNG_H
#define CDSR_SIM_RNG_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    uint64_t s[4];
    bool have_spare;   /* Box-Muller makes normals in pairs */
    double spare;
} cdsr_rng_t;

/* Seeds the generator; stream picks an independent sequence for the same
 * seed (the laser, odometry and recogniser each draw from their own, so
 * changing one sensor's options leaves the others' noise unchanged). */
void cdsr_rng_seed(cdsr_rng_t *r, uint64_t seed, uint64_t stream);
uint64_t cdsr_rng_next(cdsr_rng_t *r);
/* Uniform in [0, 1), 53 bits. */
double cdsr_rng_uniform(cdsr_rng_t *r);
/* Standard normal (mean 0, sd 1). */
double cdsr_rng_normal(cdsr_rng_t *r);
/* The number of failures before the first success of Bernoulli(p) trials
 * (0, 1, 2, ...; INT64_MAX when p <= 0): lets the laser place its dropouts
 * with one draw per dropout instead of one per beam. */
int64_t cdsr_rng_geometric(cdsr_rng_t *r, double p);

#endif

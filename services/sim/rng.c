#include "rng.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

void cdsr_rng_seed(cdsr_rng_t *r, uint64_t seed, uint64_t stream)
{
    /* Mixing the stream through splitmix first keeps streams 0, 1, 2 of
     * one seed from starting on overlapping splitmix outputs. */
    uint64_t x = seed;
    uint64_t mix = stream * 0xd1342543de82ef95ULL + 1;
    x ^= splitmix64(&mix);
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
    /* An all-zero state is the one fixed point; splitmix never gives four
     * zeros in a row, but the guard costs nothing. */
    if ((r->s[0] | r->s[1] | r->s[2] | r->s[3]) == 0)
        r->s[0] = 1;
    r->have_spare = false;
    r->spare = 0.0;
}

uint64_t cdsr_rng_next(cdsr_rng_t *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double cdsr_rng_uniform(cdsr_rng_t *r)
{
    return (double)(cdsr_rng_next(r) >> 11) * 0x1.0p-53;
}

/* Marsaglia's polar method: a pair of normals for one log and one sqrt,
 * no trigonometry (the laser draws one per beam, so this is hot). */
double cdsr_rng_normal(cdsr_rng_t *r)
{
    if (r->have_spare) {
        r->have_spare = false;
        return r->spare;
    }
    double u, v, s;
    do {
        u = 2.0 * cdsr_rng_uniform(r) - 1.0;
        v = 2.0 * cdsr_rng_uniform(r) - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    double k = sqrt(-2.0 * log(s) / s);
    r->spare = v * k;
    r->have_spare = true;
    return u * k;
}

int64_t cdsr_rng_geometric(cdsr_rng_t *r, double p)
{
    if (p <= 0.0)
        return INT64_MAX;
    if (p >= 1.0)
        return 0;
    double u = 1.0 - cdsr_rng_uniform(r); /* (0, 1] */
    double g = floor(log(u) / log1p(-p));
    return g > 9.0e18 ? INT64_MAX : (int64_t)g;
}

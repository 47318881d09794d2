/* A fixed-seed generator for reproducible test inputs (PCG-style LCG output). */
#ifndef MARSCHNER_TEST_RNG_H
#define MARSCHNER_TEST_RNG_H

#include <stdint.h>

typedef struct rng {
    uint64_t state;
} rng;

/* Uniform in [0, 1). */
static inline double rng_uniform(rng *r)
{
    r->state = r->state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(r->state >> 11) * (1.0 / 9007199254740992.0);
}

static inline double rng_range(rng *r, double lo, double hi)
{
    return lo + (hi - lo) * rng_uniform(r);
}

#endif /* MARSCHNER_TEST_RNG_H */

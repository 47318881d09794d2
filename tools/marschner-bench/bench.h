/* marschner-bench's sections, one file each, and what they share. */
#ifndef MARSCHNER_BENCH_H
#define MARSCHNER_BENCH_H

/* A fixed-seed generator (LCG, top 53 bits) for the workloads. */
static unsigned long long bench_state;
static inline void bench_seed(unsigned long long seed) { bench_state = seed; }
static inline double bench_uniform(double lo, double hi)
{
    bench_state = bench_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(bench_state >> 11) / 9007199254740992.0;
}

/* ns per evaluation for every combination of params.features (features.c). */
int bench_features(int repeats);

/* ns per sample and per pdf beside ns per evaluation (sampling.c). */
int bench_sampling(int repeats);

/* ns per evaluation of the direction batch call against the angle batch call (dirs.c). */
int bench_dirs(int repeats);

#endif /* MARSCHNER_BENCH_H */

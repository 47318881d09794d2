/* marschner-bench's sections, one file each, and what they share. */
#ifndef MARSCHNER_BENCH_H
#define MARSCHNER_BENCH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A traced fiber's table (traced_table.cpp, through tools/tables): its samples
 * in degrees, S (or N) and sigma, 3 per bin, and the fiber its metadata records. */
typedef struct bench_traced_table {
    size_t bins;
    double *theta_i, *phi_i, *theta_r, *phi_r;
    double *value, *sigma;
    int quantity_n;            /* N on the specular cone, not S */
    double eta, sigma_a[3], axis_ratio, tilt_deg, roughness_deg;
    double theta_bins, phi_bins; /* the tracer's bin counts */
} bench_traced_table;

/* Reads path (CSV or EXR); 1, or 0 with a message naming the file in error.
 * A table of more than max_bins samples is refused. */
int bench_traced_table_read(const char *path, size_t max_bins, bench_traced_table *out,
                            char *error, size_t error_size);
void bench_traced_table_free(bench_traced_table *t);

#ifdef __cplusplus
}
#endif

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

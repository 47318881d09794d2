/* Turning a fuzzer's bytes into values, and failing loudly. Shared by the fuzz
 * targets; header-only so each target is one file plus this. */
#ifndef MARSCHNER_FUZZ_BYTES_H
#define MARSCHNER_FUZZ_BYTES_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FUZZ_PI 3.14159265358979323846
#define FUZZ_HALF_PI 1.57079632679489661923

/* The input, read front to back; past its end every read gives zeros. */
typedef struct fuzz_bytes {
    const uint8_t *data;
    size_t size;
    size_t pos;
} fuzz_bytes;

static inline uint8_t fuzz_u8(fuzz_bytes *in)
{
    return in->pos < in->size ? in->data[in->pos++] : 0;
}

static inline uint32_t fuzz_u32(fuzz_bytes *in)
{
    uint32_t x = 0;
    for (int k = 0; k < 4; ++k) x = (x << 8) | fuzz_u8(in);
    return x;
}

/* Any 64-bit pattern: NaNs, infinities, subnormals, negative zero. */
static inline double fuzz_raw_double(fuzz_bytes *in)
{
    uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits = (bits << 8) | fuzz_u8(in);
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* A value in [lo, hi], both ends reachable exactly. */
static inline double fuzz_in_range(fuzz_bytes *in, double lo, double hi)
{
    uint32_t u = fuzz_u32(in);
    if (u == 0) return lo;
    if (u == UINT32_MAX) return hi;
    return lo + (hi - lo) * ((double)u / (double)UINT32_MAX);
}

/* A value in [lo, hi] spread over its orders of magnitude (lo > 0). */
static inline double fuzz_log_range(fuzz_bytes *in, double lo, double hi)
{
    uint32_t u = fuzz_u32(in);
    if (u == 0) return lo;
    if (u == UINT32_MAX) return hi;
    return lo * pow(hi / lo, (double)u / (double)UINT32_MAX);
}

/* One of `count` chosen values. */
static inline double fuzz_pick(fuzz_bytes *in, const double *values, size_t count)
{
    return values[fuzz_u8(in) % count];
}

/* x within a few ulps of edge: where a documented limit written in decimal and the
 * library's rounded constant may fall on either side. */
static inline int fuzz_near(double x, double edge)
{
    return fabs(x - edge) <= 4.0 * DBL_EPSILON * fabs(edge);
}

static inline int fuzz_finite_nonnegative(const double *x, size_t n)
{
    for (size_t k = 0; k < n; ++k)
        if (!(isfinite(x[k]) && x[k] >= 0.0)) return 0;
    return 1;
}

/* Set by a target to print its context (the parameters, say) on a failure. */
static void (*fuzz_describe)(void);

/* A broken promise: print what and where, then abort so the fuzzer (or the
 * corpus replay) records the input. */
#define FUZZ_REQUIRE(cond, ...)                                                   \
    do {                                                                          \
        if (!(cond)) {                                                            \
            fprintf(stderr, "%s:%d: requirement failed: %s\n  ", __FILE__,        \
                    __LINE__, #cond);                                             \
            fprintf(stderr, __VA_ARGS__);                                         \
            fprintf(stderr, "\n");                                                \
            if (fuzz_describe) fuzz_describe();                                   \
            abort();                                                              \
        }                                                                         \
    } while (0)

#endif /* MARSCHNER_FUZZ_BYTES_H */

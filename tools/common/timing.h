/* Timing for the tools' benchmarks: a monotonic clock and a comparison for
 * sorting samples to take their median. Include after defining
 * _POSIX_C_SOURCE >= 199309L (clock_gettime). */
#ifndef MARSCHNER_TOOLS_TIMING_H
#define MARSCHNER_TOOLS_TIMING_H

#include <time.h>

static inline double timing_now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

/* For qsort over doubles, ascending. */
static inline int timing_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif /* MARSCHNER_TOOLS_TIMING_H */

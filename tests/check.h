/* A minimal check harness for the C tests: count failures, print each, exit 1. */
#ifndef MARSCHNER_TEST_CHECK_H
#define MARSCHNER_TEST_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int check_failures = 0;
static int check_count = 0;

/* CHECK(condition, printf-format, args...): the format is required. */
#define CHECK(cond, ...)                                                            \
    do {                                                                            \
        ++check_count;                                                              \
        if (!(cond)) {                                                              \
            ++check_failures;                                                       \
            if (check_failures <= 25) {                                             \
                fprintf(stderr, "%s:%d: failed: %s: ", __FILE__, __LINE__, #cond); \
                fprintf(stderr, __VA_ARGS__);                                       \
                fputc('\n', stderr);                                                \
            }                                                                       \
        }                                                                           \
    } while (0)

/* |a - b| <= tol * max(|a|, |b|), or both zero. */
static inline int close_rel(double a, double b, double tol)
{
    double scale = fmax(fabs(a), fabs(b));
    return fabs(a - b) <= tol * scale;
}

static inline int check_finish(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, check_count, check_failures);
    return check_failures ? EXIT_FAILURE : EXIT_SUCCESS;
}

#endif /* MARSCHNER_TEST_CHECK_H */

/* Gauss-Legendre quadrature for the tests: nodes and weights on [-1, 1] from
 * Newton's method on the Legendre polynomial's three-term recurrence, in long
 * double. */
#ifndef MARSCHNER_TEST_QUADRATURE_H
#define MARSCHNER_TEST_QUADRATURE_H

#include <math.h>

#define GL_MAX 64

typedef struct gauss_legendre {
    int n;
    long double x[GL_MAX], w[GL_MAX];
} gauss_legendre;

/* n <= GL_MAX points. */
static inline void gl_init(gauss_legendre *g, int n)
{
    const long double pi = 3.141592653589793238462643383279502884L;
    g->n = n;
    for (int i = 0; i < n; ++i) {
        long double x = cosl(pi * (i + 0.75L) / (n + 0.5L)), dp = 1;
        for (int it = 0; it < 100; ++it) {
            long double p0 = 1, p1 = x; /* P_0, P_1; after the loop P_n, P_{n-1} */
            for (int k = 2; k <= n; ++k) {
                long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            long double dx = p1 / dp;
            x -= dx;
            if (fabsl(dx) < 1e-19L) break;
        }
        g->x[i] = x;
        g->w[i] = 2 / ((1 - x * x) * dp * dp);
    }
}

#endif /* MARSCHNER_TEST_QUADRATURE_H */

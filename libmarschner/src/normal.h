/* The standard normal distribution's tails and quantile, for drawing from the
 * truncated Gaussians of the sampler (proposal.c). Internal. */
#ifndef MARSCHNER_NORMAL_H
#define MARSCHNER_NORMAL_H

/* Phi(x) = P(X <= x) for x <= 0 (the lower tail, to full relative accuracy down to
 * the underflow of erfc); callers form the upper tail as normal_lower(-x). */
double normal_lower(double x);

/* The x <= 0 with Phi(x) = p, for p in (0, 0.5]: within a few ulp of x, or -inf for
 * p = 0 (tests/test_normal.c checks it against long double). */
double normal_lower_quantile(double p);

/* An interval [a, b] (a < b) of the standard normal: its tails P(X <= a) and
 * P(X >= b) and the mass between, each formed from the tail that keeps it accurate. */
typedef struct normal_interval {
    double a, b;
    double lower, upper, mass;
} normal_interval;

void normal_interval_init(normal_interval *s, double a, double b);

/* A draw from the normal truncated to the interval by inversion of u in [0, 1),
 * monotone in u, never at a cut end (u is taken into [2^-54, 1 - 2^-53]). Where
 * the mass underflows to 0 the draw is the end nearest 0. */
double normal_interval_draw(const normal_interval *s, double u);

#endif /* MARSCHNER_NORMAL_H */

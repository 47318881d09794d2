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

/* A draw from the standard normal truncated to [a, b] (a < b, either may be
 * infinite) by inversion of u in [0, 1), monotone in u; *mass receives
 * Phi(b) - Phi(a), formed from the tail that keeps it accurate. Where the mass
 * underflows to 0 the draw is the end nearest 0 and *mass = 0. */
double normal_truncated_draw(double a, double b, double u, double *mass);

/* Phi(b) - Phi(a), as normal_truncated_draw forms it. */
double normal_mass(double a, double b);

#endif /* MARSCHNER_NORMAL_H */

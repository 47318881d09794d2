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

/* Mills' ratio R(x) = P(X >= x) / phi(x) for x >= NORMAL_FAR, by its continued
 * fraction (within 2 ulp there: tests/test_normal.c). */
double normal_mills(double x);

/* Beyond it an interval lying on one side of 0 is held scaled by the density at its
 * end nearest 0: its mass (below 3e-89) would lose accuracy, then underflow. */
#define NORMAL_FAR 20.0

/* An interval [a, b] (a < b) of the standard normal. Near 0: its tails P(X <= a)
 * and P(X >= b) and the mass between, each formed from the tail that keeps it
 * accurate. Far (a >= NORMAL_FAR or b <= -NORMAL_FAR): the mass as
 * phi(x0) m, x0 the end nearest 0, m formed from Mills' ratio, so that neither the
 * density inside nor log(mass) ever underflows. */
typedef struct normal_interval {
    double a, b;
    double lower, upper, mass; /* near 0 (mass may underflow to 0 far out) */
    int far;
    double x0;       /* far: the end nearest 0 */
    double m;        /* far: mass / phi(x0) */
    double log_mass; /* far: log(mass) */
} normal_interval;

void normal_interval_init(normal_interval *s, double a, double b);

/* log(mass), finite whenever the interval has a < b (near 0 formed here, so that a
 * caller that takes the mass itself pays no log). */
double normal_interval_log_mass(const normal_interval *s);

/* phi(x) / mass, the truncated density at x in [a, b], finite and > 0 wherever
 * phi(x) / phi(x0) does not underflow. */
double normal_interval_density(const normal_interval *s, double x);

/* A draw from the normal truncated to the interval by inversion of u in [0, 1),
 * monotone in u, never at a cut end (u is taken into [2^-54, 1 - 2^-53]). */
double normal_interval_draw(const normal_interval *s, double u);

#endif /* MARSCHNER_NORMAL_H */

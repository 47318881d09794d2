/* The standard normal's lower tail and its quantile: erfc for the tail, a
 * rational first guess (Abramowitz and Stegun 26.2.23) and Halley's iteration. */
#include <math.h>

#include "normal.h"
#include "numeric.h"

#define SQRT_HALF 0.70710678118654752440
#define SQRT_TWO_PI 2.50662827463100050242

/* Below it the quantile's Halley step would need exp(x^2 / 2) past the overflow;
 * the probability this cut moves is below 1e-300. */
#define QUANTILE_P_MIN 1e-300

double normal_lower(double x)
{
    return 0.5 * erfc(-x * SQRT_HALF);
}

double normal_lower_quantile(double p)
{
    if (!(p > 0.0)) return -INFINITY;
    if (p < QUANTILE_P_MIN) p = QUANTILE_P_MIN;
    /* 26.2.23: |error| < 4.5e-4 on (0, 0.5]. */
    double t = sqrt(-2.0 * log(p));
    double x = -(t - (2.515517 + t * (0.802853 + t * 0.010328)) /
                         (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308))));
    /* Halley on Phi(x) - p, cubically convergent: 4.5e-4 -> 1e-10 -> rounding. */
    for (int k = 0; k < 2; ++k) {
        double e = normal_lower(x) - p;
        double step = e * SQRT_TWO_PI * exp(0.5 * x * x); /* e / phi(x) */
        x -= step / (1.0 + 0.5 * x * step);
    }
    return x;
}

/* Below it a tail is under 2^-54, and of an interval about 0 (whose mass is then
 * at least 1/2) it is taken as 0. */
#define NEGLIGIBLE_TAIL -8.3

void normal_interval_init(normal_interval *s, double a, double b)
{
    int about_zero = a < 0.0 && b > 0.0;
    s->a = a;
    s->b = b;
    s->lower = about_zero && a < NEGLIGIBLE_TAIL ? 0.0 : normal_lower(a);
    s->upper = about_zero && -b < NEGLIGIBLE_TAIL ? 0.0 : normal_lower(-b);
    if (b <= 0.0)
        s->mass = normal_lower(b) - s->lower;
    else if (a >= 0.0)
        s->mass = normal_lower(-a) - s->upper;
    else
        s->mass = (0.5 - s->lower) + (0.5 - s->upper);
    if (s->mass < 0.0) s->mass = 0.0;
}

double normal_interval_draw(const normal_interval *s, double u)
{
    double a = s->a, b = s->b;
    if (!(s->mass > 0.0)) return a > 0.0 ? a : (b < 0.0 ? b : 0.0);
    /* u in [0, 1) taken into [2^-54, 1 - 2^-53]: never a cut end itself, where the
     * density can underflow to 0 (a cut 1e8 standard deviations out). */
    double v = 0x1p-54 + u * (1.0 - 0x1p-53);
    /* P(X <= x) = Phi(a) + v mass; past one half the same point as the upper tail
     * 1 - Phi(b) + (1 - v) mass, so the quantile is always taken of a tail. */
    double p = s->lower + v * s->mass;
    double x = p <= 0.5 ? normal_lower_quantile(p)
                        : -normal_lower_quantile(s->upper + (1.0 - v) * s->mass);
    return x < a ? a : (x > b ? b : x);
}

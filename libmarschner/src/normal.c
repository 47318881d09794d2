/* The standard normal's quantile and truncated intervals: the tail from normal.h's
 * fitted form, a rational first guess (Abramowitz and Stegun 26.2.23) and Halley's
 * iteration. */
#include <math.h>

#include "normal.h"
#include "numeric.h"

#define SQRT_TWO_PI 2.50662827463100050242

/* Below it the quantile's Halley step would need exp(x^2 / 2) past the overflow;
 * the probability this cut moves is below 1e-300. */
#define QUANTILE_P_MIN 1e-300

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

double normal_mills(double x)
{
    /* R(x) = 1/(x + 1/(x + 2/(x + 3/(x + ...)))): from depth 24 at x >= 20 the tail
     * of the fraction moves R by less than 1e-30 relative. */
    double t = x;
    for (int k = 24; k >= 1; --k) t = x + k / t;
    return 1.0 / t;
}

#define LOG_SQRT_TWO_PI 0.91893853320467274178

/* exp(-(x^2 - x0^2) / 2) for the far form: (x - x0)(x + x0) has no cancellation. */
static double far_ratio(double x, double x0)
{
    return exp(-0.5 * (x - x0) * (x + x0));
}

void normal_interval_init(normal_interval *s, double a, double b)
{
    s->a = a;
    s->b = b;
    s->far = normal_is_far(a, b);
    if (s->far) {
        /* In the upper tail (a >= 20; the lower one mirrored): mass / phi(a) =
         * R(a) - e^{-(b^2 - a^2)/2} R(b) = (R(a) - R(b)) + R(b)(1 - e^{-(b^2 - a^2)/2}),
         * both terms >= 0. */
        double lo = a >= NORMAL_FAR ? a : -b, hi = a >= NORMAL_FAR ? b : -a;
        double rh = isinf(hi) ? 0.0 : normal_mills(hi);
        s->x0 = a >= NORMAL_FAR ? a : b;
        s->m = (normal_mills(lo) - rh) + rh * -expm1(-0.5 * (hi - lo) * (hi + lo));
        s->log_mass = -0.5 * lo * lo - LOG_SQRT_TWO_PI + log(s->m);
        s->mass = exp(s->log_mass); /* underflows far out: not used there */
        s->lower = s->upper = 0.0;
        return;
    }
    s->x0 = 0.0;
    s->m = 0.0;
    /* A tail normal_near_masses takes as 0 (negligible, of an interval about 0) is not
     * formed: the same bits. */
    double ta = a < NORMAL_NEGLIGIBLE_TAIL && b > 0.0 ? 0.0 : normal_tail_one(fabs(a));
    double tb = -b < NORMAL_NEGLIGIBLE_TAIL && a < 0.0 ? 0.0 : normal_tail_one(fabs(b));
    normal_near_masses(a, b, ta, tb, &s->lower, &s->upper, &s->mass);
    s->log_mass = NAN; /* normal_interval_log_mass forms it when asked */
}

double normal_interval_log_mass(const normal_interval *s)
{
    return s->far ? s->log_mass : log(s->mass);
}

double normal_interval_density(const normal_interval *s, double x)
{
    if (s->far) return far_ratio(x, s->x0) / s->m; /* phi(x) / (phi(x0) m) */
    return normal_near_density(x, s->mass);
}

/* The far upper tail's inversion: the x in [a, b] with P(X >= x | [a, b]) = w, i.e.
 * e^{-(x^2 - a^2)/2} R(x) = w m + e^{-(b^2 - a^2)/2} R(b) =: T, by Newton on the
 * log, g(x) = -(x^2 - a^2)/2 + log R(x) - log T, g' = -1/R(x), from
 * x^2 = a^2 - 2 log(T a) (R ~ 1/x). */
static double far_upper_draw(double a, double b, double m, double w)
{
    double rb = isinf(b) ? 0.0 : normal_mills(b) * far_ratio(b, a);
    double log_t = log(w * m + rb);
    double x = sqrt(fmax(a * a - 2.0 * (log_t + log(a)), a * a));
    for (int k = 0; k < 6; ++k) {
        double r = normal_mills(x);
        double step = r * (-0.5 * (x - a) * (x + a) + log(r) - log_t);
        x += step;
        if (x < a) x = a;
        if (x > b) x = b;
        if (fabs(step) <= 1e-16 * x) break;
    }
    return x;
}

double normal_interval_draw(const normal_interval *s, double u)
{
    double a = s->a, b = s->b;
    /* u in [0, 1) taken into [2^-54, 1 - 2^-53]: never a cut end itself, where the
     * density can underflow to 0 (a cut 1e8 standard deviations out). */
    double v = 0x1p-54 + u * (1.0 - 0x1p-53);
    if (s->far) {
        /* P(X <= x) = v mass: the upper tail keeps 1 - v above x, the mirrored lower
         * tail v below it. */
        return a >= NORMAL_FAR ? far_upper_draw(a, b, s->m, 1.0 - v)
                               : -far_upper_draw(-b, -a, s->m, v);
    }
    if (!(s->mass > 0.0)) return a > 0.0 ? a : (b < 0.0 ? b : 0.0);
    /* P(X <= x) = Phi(a) + v mass; past one half the same point as the upper tail
     * 1 - Phi(b) + (1 - v) mass, so the quantile is always taken of a tail. */
    double p = s->lower + v * s->mass;
    double x = p <= 0.5 ? normal_lower_quantile(p)
                        : -normal_lower_quantile(s->upper + (1.0 - v) * s->mass);
    return x < a ? a : (x > b ? b : x);
}

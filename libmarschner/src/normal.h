/* The standard normal distribution's tails and quantile, for drawing from the
 * truncated Gaussians of the sampler (proposal.c). Internal. */
#ifndef MARSCHNER_NORMAL_H
#define MARSCHNER_NORMAL_H

#include <math.h>

#include "normal_coefficients.h"
#include "simd/vmath.h"

/* scripts/normal-coefficients.py's pieces: their ends, centres and degrees. */
#define NORMAL_TAIL_NEAR_END 1.0
#define NORMAL_TAIL_MIDDLE_END 3.0
#define NORMAL_TAIL_ASYMPTOTIC_FROM 8.0
#define NORMAL_TAIL_NEAR_DEGREE 16
#define NORMAL_TAIL_MIDDLE_DEGREE 18
#define NORMAL_TAIL_FAR_DEGREE 22
#define NORMAL_TAIL_ASYMPTOTIC_DEGREE 10
/* Beyond it Phi(-y) < 2^-1075: 0. */
#define NORMAL_TAIL_ZERO 38.6

/* Horner's rule on coefficients c[0..degree], low first, unrolled once inlined, so
 * that a lane loop calling it vectorises; a * b + c rounded twice on every ISA
 * (-ffp-contract=off), so that the lanes and the scalar path agree to the bit. */
VM_INLINE double normal_horner(const double *c, int degree, double t)
{
    double h = c[degree];
    _Pragma("GCC unroll 32") for (int k = degree - 1; k >= 0; --k) h = h * t + c[k];
    return h;
}

/* Q(y) = Phi(-y) e^{y^2/2} on each fitted piece (normal_coefficients.h), for y in
 * the piece: y - c is exact there (scripts/normal-coefficients.py). */
VM_INLINE double normal_q_near(double y)
{
    return normal_horner(normal_tail_near, NORMAL_TAIL_NEAR_DEGREE, y - 0.5);
}

VM_INLINE double normal_q_middle(double y)
{
    return normal_horner(normal_tail_middle, NORMAL_TAIL_MIDDLE_DEGREE, y - 2.0);
}

VM_INLINE double normal_q_far(double y)
{
    return normal_horner(normal_tail_far, NORMAL_TAIL_FAR_DEGREE, y - 5.5);
}

VM_INLINE double normal_q_asymptotic(double y)
{
    return normal_horner(normal_tail_asymptotic, NORMAL_TAIL_ASYMPTOTIC_DEGREE, 1.0 / (y * y)) / y;
}

/* e^{-y^2/2} Q for 0 <= y < NORMAL_TAIL_ZERO, keeping its relative accuracy for large
 * y: y = y_h + y_l with y_h of 26 bits, so y_h^2 / 2 is exact, and
 * e^{-(y^2 - y_h^2)/2} = e^{-d}, d = (y - y_h)(y + y_h) / 2 < 2^-14, by its cubic. */
VM_INLINE double normal_tail_from(double y, double q)
{
    double yh = vm_double(vm_bits(y) & 0xfffffffff8000000ull);
    double d = 0.5 * (y - yh) * (y + yh);
    return vm_exp(-0.5 * yh * yh) * (1.0 - d * (1.0 - d * (0.5 - d * (1.0 / 6.0)))) * q;
}

/* Phi(-y) = P(X >= y) for y >= 0 (NaN gives NaN; 0 from NORMAL_TAIL_ZERO on):
 * e^{-y^2/2} Q(y). In lanes: every piece formed on its argument clamped to its range
 * and one selected, without branches or calls. Within 2.5 ulp of mpmath's
 * (test_normal). normal_tail_one gives the same bits with a branch to the one piece. */
VM_INLINE double normal_tail(double y)
{
    double yn = y < NORMAL_TAIL_NEAR_END ? y : NORMAL_TAIL_NEAR_END;
    double ym = y < NORMAL_TAIL_MIDDLE_END ? (y > NORMAL_TAIL_NEAR_END ? y : NORMAL_TAIL_NEAR_END)
                                           : NORMAL_TAIL_MIDDLE_END;
    double yf = y < NORMAL_TAIL_ASYMPTOTIC_FROM
                    ? (y > NORMAL_TAIL_MIDDLE_END ? y : NORMAL_TAIL_MIDDLE_END)
                    : NORMAL_TAIL_ASYMPTOTIC_FROM;
    double ya = y > NORMAL_TAIL_ASYMPTOTIC_FROM
                    ? (y < NORMAL_TAIL_ZERO ? y : NORMAL_TAIL_ZERO)
                    : NORMAL_TAIL_ASYMPTOTIC_FROM;
    double qn = normal_q_near(yn), qm = normal_q_middle(ym), qf = normal_q_far(yf),
           qa = normal_q_asymptotic(ya);
    double q = y < NORMAL_TAIL_NEAR_END ? qn
               : y < NORMAL_TAIL_MIDDLE_END ? qm
               : y < NORMAL_TAIL_ASYMPTOTIC_FROM ? qf : qa;
    /* clamped, so that y = inf forms no inf - inf */
    double p = normal_tail_from(y < NORMAL_TAIL_ZERO ? y : NORMAL_TAIL_ZERO, q);
    return y < NORMAL_TAIL_ZERO ? p : (y == y ? 0.0 : y);
}

/* normal_tail one item at a time (the scalar path): the piece y lies in alone. */
static inline double normal_tail_one(double y)
{
    if (!(y < NORMAL_TAIL_ZERO)) return y == y ? 0.0 : y;
    double q = y < NORMAL_TAIL_NEAR_END        ? normal_q_near(y)
               : y < NORMAL_TAIL_MIDDLE_END    ? normal_q_middle(y)
               : y < NORMAL_TAIL_ASYMPTOTIC_FROM ? normal_q_far(y)
                                                 : normal_q_asymptotic(y);
    return normal_tail_from(y, q);
}

/* Phi(x) = P(X <= x): for x <= 0 the lower tail to full relative accuracy down to
 * its underflow (normal_tail); callers form the upper tail as normal_lower(-x). */
static inline double normal_lower(double x)
{
    double tail = normal_tail_one(fabs(x));
    return x <= 0.0 ? tail : 1.0 - tail;
}

/* The x <= 0 with Phi(x) = p, for p in (0, 0.5]: within a few ulp of x, or -inf for
 * p = 0 (tests/test_normal.c checks it against long double). */
double normal_lower_quantile(double p);

/* Mills' ratio R(x) = P(X >= x) / phi(x) for x >= NORMAL_FAR, by its continued
 * fraction (within 2 ulp there: tests/test_normal.c). */
double normal_mills(double x);

/* Beyond it an interval lying on one side of 0 is held scaled by the density at its
 * end nearest 0: its mass (below 3e-89) would lose accuracy, then underflow. */
#define NORMAL_FAR 20.0

/* Whether [a, b] lies past NORMAL_FAR on one side of 0 (normal_interval's far form). */
VM_INLINE int normal_is_far(double a, double b)
{
    return (a >= NORMAL_FAR) | (b <= -NORMAL_FAR);
}

/* Below it a tail is under 2^-54, and of an interval about 0 (whose mass is then
 * at least 1/2) it is taken as 0. */
#define NORMAL_NEGLIGIBLE_TAIL -8.3

/* An interval [a, b] (a < b, neither end beyond NORMAL_FAR on its side), with ta and
 * tb normal_tail of |a| and |b|: its tails P(X <= a), P(X >= b) and the mass between,
 * each formed from the tail that keeps it accurate. Branch-free (the sampler's
 * lanes, simd/pdf_kernel.c, and normal_interval_init run it alike). */
VM_INLINE void normal_near_masses(double a, double b, double ta, double tb, double *lower,
                                  double *upper, double *mass)
{
    double phi_a = a <= 0.0 ? ta : 1.0 - ta, phi_minus_a = a >= 0.0 ? ta : 1.0 - ta;
    double phi_b = b <= 0.0 ? tb : 1.0 - tb, phi_minus_b = b >= 0.0 ? tb : 1.0 - tb;
    int about_zero = (a < 0.0) & (b > 0.0); /* & not &&: no branch to if-convert */
    double lo = (about_zero & (a < NORMAL_NEGLIGIBLE_TAIL)) ? 0.0 : phi_a;
    double up = (about_zero & (-b < NORMAL_NEGLIGIBLE_TAIL)) ? 0.0 : phi_minus_b;
    double m = b <= 0.0 ? phi_b - lo : (a >= 0.0 ? phi_minus_a - up : (0.5 - lo) + (0.5 - up));
    *lower = lo;
    *upper = up;
    *mass = m < 0.0 ? 0.0 : m;
}

/* phi(x) / mass, the density at x of a near interval of that mass. */
VM_INLINE double normal_near_density(double x, double mass)
{
    return 0.39894228040143267794 * vm_exp(-0.5 * x * x) / mass;
}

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

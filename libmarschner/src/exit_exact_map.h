/* The exact exit-angle map O(gamma) = 2p gamma_t - 2 gamma (gamma_t = asin(x sin gamma),
 * x = 1/eta'), TRT's caustic and the safeguarded Newton iteration for its roots: one
 * form for the scalar path (exit_exact.c) and the lanes (simd/exact_kernel.c), with
 * the vector math and selects, so that both round alike and a root takes the same
 * steps in either. Internal. */
#ifndef MARSCHNER_EXIT_EXACT_MAP_H
#define MARSCHNER_EXIT_EXACT_MAP_H

#include <float.h>
#include <math.h>

#include "exit_angle.h"
#include "numeric.h"
#include "simd/vmath.h"

/* A condition as 0 or 1 in a double: gcc 12 does not vectorise selects whose
 * condition combines comparisons with && or & (mask conversions), nor fmax, but
 * does products and sums of these. */
#define EXACT_FLAG(c) ((c) ? 1.0 : 0.0)

/* asin(t) near 1 from pi/2 - asin(ct), ct = sqrt(1 - t^2) given accurately, where
 * asin(t) would amplify t's rounding. */
VM_INLINE double exact_half_pi_minus(double a)
{
    return (VM_PIO2_HI - a) + VM_PIO2_LO;
}

/* O(pi/2 - u) for u in [0, pi/2] and, in *slope, dO/dgamma there: the map works in
 * the distance u from the grazing edge, so that cos gamma = sin u keeps its relative
 * accuracy where paths graze (|h| -> 1, and the caustic as eta' -> 1). One sincos,
 * one sqrt, one asin and one quotient: the asin's argument is selected (TT: 2
 * (gamma_t - gamma) = 2 asin(d), d = sin(gamma_t - gamma) = -sin gamma (1 - x^2) /
 * (x cos gamma + cos gamma_t), the difference of two nearly equal angles as eta' -> 1
 * formed directly, where |d| <= 1/2; else gamma_t = asin(x sin gamma) or, above 0.75,
 * pi/2 - asin(cos gamma_t)), and TT's two quotients share one reciprocal. p is a
 * constant where this is inlined. */
VM_INLINE double exit_exact_odd(int p, double x, double omx2, double u, double *slope)
{
    double cg, s;
    vm_sincos(u, &cg, &s); /* cos gamma = sin u, sin gamma = cos u */
    double ct = cos_gamma_t_terms(x, omx2, cg);
    double xs = s * x;
    double low = xs <= 0.75 ? 1.0 : 0.0;
    double arg = low != 0.0 ? xs : ct;
    double use_d = 0.0;
    if (p == 1) {
        double den = x * cg + ct;
        double r = 1.0 / (ct * den);
        double d = -s * omx2 * ct * r;
        *slope = -2.0 * omx2 * r;
        use_d = EXACT_FLAG(fabs(d) <= 0.5);
        arg = use_d != 0.0 ? d : arg;
    } else {
        *slope = 4.0 * x * cg / ct - 2.0;
    }
    double a = vm_asin(arg);
    double gt = low != 0.0 ? a : exact_half_pi_minus(a);
    double o = 2.0 * p * gt - MARSCHNER_PI + 2.0 * u;
    return use_d != 0.0 ? 2.0 * a : o;
}

/* TRT's caustic (x >= 1/2, eta' <= 2), where dphi/dh = 0 at h_c^2 = (4 - eta'^2)/3 =
 * (4x^2 - 1)/(3x^2): h_c and cos gamma_c = sqrt((1 - x^2)/3)/x, exact where gamma_c ->
 * pi/2 (eta' -> 1), unlike cos(asin(h_c)); u_c = atan2(cos gamma_c, h_c) through one
 * asin of the smaller of the two; and |d2phi/dh2| there, (3 sqrt(27) / 2) x^3 h_c /
 * (1 - x^2)^(3/2) (from 4 x^3 h / (1 - x^2 h^2)^(3/2) - 2 h / (1 - h^2)^(3/2) with
 * 1 - x^2 h_c^2 = 4 (1 - x^2) / 3 and 1 - h_c^2 = (1 - x^2) / (3 x^2)). For x < 1/2
 * the outputs are meaningless: the caller selects. */
VM_INLINE void exit_exact_caustic(double x, double omx2, double *hc, double *cos_gc,
                                  double *u_c, double *curvature)
{
    double h = sqrt((2.0 * x - 1.0) * (2.0 * x + 1.0) / 3.0) / x;
    double cgc = sqrt(omx2 / 3.0) / x;
    double small_c = cgc <= h ? 1.0 : 0.0;
    double ac = vm_asin(small_c != 0.0 ? cgc : h);
    *hc = h;
    *cos_gc = cgc;
    *u_c = small_c != 0.0 ? ac : exact_half_pi_minus(ac);
    *curvature = 1.5 * 5.19615242270663188058 * x * x * x * h / (omx2 * sqrt(omx2));
}

/* dO/du at gamma = 0 (u = pi/2), -dO/dgamma there: 2 (1 - x) = 2 (1 - x^2) / (1 + x)
 * for TT, 2 - 4x for TRT (without a caustic, x < 1/2). p is a constant where inlined. */
VM_INLINE double exit_exact_centre_slope(int p, double x, double omx2)
{
    return p == 1 ? 2.0 * omx2 / (1.0 + x) : 2.0 - 4.0 * x;
}

/* A start inside the bracket for a monotone piece with nonzero end slopes: the cubic
 * Hermite interpolant of the inverse map u(O) on [olo, ohi], given dO/du at both
 * ends (k0 at ulo, k1 at uhi). */
VM_INLINE double exact_inverse_hermite(double ulo, double uhi, double olo, double ohi, double k0,
                                       double k1, double target)
{
    double span = ohi - olo, t = (target - olo) / span;
    double t2 = t * t, t3 = t2 * t;
    return ulo + (t3 - 2.0 * t2 + t) * span / k0 + (3.0 * t2 - 2.0 * t3) * (uhi - ulo) +
           (t3 - t2) * span / k1;
}

/* A start for a piece ending at the caustic u_c, where O is quadratic in u - u_c:
 * the chord in sqrt(o_turn - O) from u_c to the far end u_far (O there o_far). */
VM_INLINE double exact_caustic_start(double u_c, double u_far, double o_turn, double o_far,
                                     double target)
{
    double q = (o_turn - target) / (o_turn - o_far);
    return u_c + (u_far - u_c) * sqrt(q > 0.0 ? q : 0.0);
}

/* The iteration for the root u in [ulo, uhi] of O(pi/2 - u) = target, O monotone on
 * the piece and the target between its end values olo and ohi: Newton in u, kept
 * inside the bracket [a, b] (bisection where a step would leave it). Its state: u,
 * the bracket, the residual fa at a, and done (1 where it has stopped or the root is
 * not wanted, use 0). The start is the guess where it lies inside the bracket, else
 * the chord's crossing, the midpoint where O is flat. */
VM_INLINE void exact_root_start(double ulo, double uhi, double olo, double ohi, double target,
                                double use, double guess, double *u, double *a, double *b,
                                double *fa, double *done)
{
    double flat = olo == ohi ? 1.0 : 0.0;
    double chord = ulo + (uhi - ulo) * (target - olo) / (ohi - olo);
    chord = EXACT_FLAG(guess > ulo) * EXACT_FLAG(guess < uhi) != 0.0 ? guess : chord;
    *u = flat != 0.0 ? 0.5 * (ulo + uhi) : chord;
    *a = ulo;
    *b = uhi;
    *fa = olo - target;
    *done = EXACT_FLAG(flat + (1.0 - use) != 0.0);
}

/* One step of the iteration; once stopped, the state stays. It stops on a Newton step
 * of at most 1e-9 relative (which leaves an error of order its square), on a
 * correction within 4 ulp of u (u's rounding: the step could round to nothing, next
 * = u, not inside the bracket), on a bracket 2 ulp wide, or on f = 0. */
VM_INLINE void exact_root_step(int p, double x, double omx2, double target, double *u_io,
                               double *a_io, double *b_io, double *fa_io, double *done_io)
{
    double u = *u_io, a = *a_io, b = *b_io, fa = *fa_io, done = *done_io;
    double slope;
    double f = exit_exact_odd(p, x, omx2, u, &slope) - target;
    double zero = f == 0.0 ? 1.0 : 0.0;
    double same = EXACT_FLAG(EXACT_FLAG(f < 0.0) == EXACT_FLAG(fa < 0.0));
    double a2 = same != 0.0 ? u : a, fa2 = same != 0.0 ? f : fa;
    double b2 = same != 0.0 ? b : u;
    double q = f / slope;
    double next = u + q; /* dO/du = -dO/dgamma */
    double newton = EXACT_FLAG(next > a2) * EXACT_FLAG(next < b2);
    double converged = EXACT_FLAG(fabs(q) <= 4.0 * DBL_EPSILON * u);
    next = newton != 0.0 ? next : (converged != 0.0 ? u : 0.5 * (a2 + b2));
    double step = fabs(next - u);
    double stop = EXACT_FLAG(newton * EXACT_FLAG(step <= 1e-9 * next) + converged +
                             EXACT_FLAG(b2 - a2 <= 2.0 * DBL_EPSILON * a2) != 0.0);
    double live = (1.0 - done) * (1.0 - zero);
    *a_io = live != 0.0 ? a2 : a;
    *b_io = live != 0.0 ? b2 : b;
    *fa_io = live != 0.0 ? fa2 : fa;
    *u_io = live != 0.0 ? next : u;
    *done_io = EXACT_FLAG(done + zero + stop != 0.0);
}

#endif /* MARSCHNER_EXIT_EXACT_MAP_H */

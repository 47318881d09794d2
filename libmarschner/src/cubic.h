/* Real roots of the depressed cubic a3 x^3 + a1 x + a0 = 0 in closed form.
 * Internal. */
#ifndef MARSCHNER_CUBIC_H
#define MARSCHNER_CUBIC_H

#include <math.h>

#include "numeric.h"
#include "simd/vmath.h"

/* The one-root forms' w = asinh(|z|) / 3 (P > 0) or acosh(|z|) / 3 (P < 0, |z| > 1)
 * with one log1p: asinh(y) = log1p(y + y^2 / (1 + sqrt(1 + y^2))) and
 * acosh(y) = log1p(t + sqrt(2t + t^2)), t = y - 1; log(2y) = log1p(y) + ln 2 where
 * y^2 would overflow. */
VM_INLINE double cubic_hyperbolic_arg(double az, int asinh_form)
{
    double t = az - 1.0, q = 2.0 * t + t * t; /* q < 0 where az < 1: no acosh form */
    double as = az + az * az / (1.0 + sqrt(1.0 + az * az));
    double ac = t + sqrt(q > 0.0 ? q : 0.0); /* no sqrt of a negative: errno stays */
    int huge = az > 1e150;
    double arg = huge ? az : (asinh_form ? as : ac);
    double r = vm_log1p(arg);
    return huge ? r + 6.93147180559945309417e-01 : r;
}

/* One Newton step on a3 x^3 + a1 x + a0, kept where it lowers the residual. */
VM_INLINE double cubic_polish(double a3, double a1, double a0, double x)
{
    double f = (a3 * x * x + a1) * x + a0;
    double df = 3.0 * a3 * x * x + a1;
    double y = x - f / df;
    double g = (a3 * y * y + a1) * y + a0;
    int keep = (df != 0.0) & (f != 0.0) & (fabs(g) < fabs(f));
    return keep ? y : x;
}

/* Which of cubic_depressed_roots' forms to form: every one, then selected (a lane
 * loop); the sinh form alone (a lane loop whose caller knows P > 0 in every lane it
 * keeps); or the one that applies, by a branch (the scalar path). The value of a
 * root does not depend on the choice. */
enum { CUBIC_EVERY_FORM, CUBIC_SINH_FORM, CUBIC_BRANCH };

/* The roots of a3 x^3 + a1 x + a0 = 0 for a3 != 0 and a1 / a3 != 0: x^3 + P x + Q = 0
 * with m = 2 sqrt(|P|/3) and z = (3Q / 2P) sqrt(3/|P|) = 3 (Q/P) / m, which stays
 * exact in the limit a3 -> 0, where P and Q grow alike. The roots in x0, x1, x2, of
 * which x1 and x2 exist where *three is 1, each polished. One form for the scalar
 * path (cubic_solve_depressed) and the lanes (simd/kernels.c); `forms` a constant
 * where this is inlined. */
VM_INLINE void cubic_depressed_roots(double a3, double a1, double a0, int forms, double *x0,
                                     double *x1, double *x2, int *three)
{
    double P = a1 / a3, Q = a0 / a3;
    double m = 2.0 * sqrt(fabs(P) / 3.0);
    double z = 3.0 * (Q / P) / m;
    double az = fabs(z);
    int positive = forms == CUBIC_SINH_FORM || P > 0.0;
    int is_three = !positive & (az <= 1.0);
    double one = 0.0;
    if (forms != CUBIC_BRANCH || !is_three) {
        /* One real root: -m sinh(asinh(z) / 3) for P > 0; -sign(Q) m cosh(acosh(|z|) / 3)
         * for P < 0 and |z| > 1. sinh w = (E + E / (E + 1)) / 2 and
         * cosh w = ((E + 1) + 1 / (E + 1)) / 2 from one E = expm1(w), w >= 0. */
        double w = cubic_hyperbolic_arg(az, positive) / 3.0;
        double e = vm_expm1(w);
        double sh = 0.5 * (e + e / (e + 1.0)), ch = 0.5 * ((e + 1.0) + 1.0 / (e + 1.0));
        double hyper = z < 0.0 ? m * sh : -m * sh; /* -m sinh(asinh(z)/3), odd in z */
        double cosh_root = Q > 0.0 ? -m * ch : m * ch;
        one = positive ? hyper : cosh_root;
    }
    if (forms == CUBIC_SINH_FORM || (forms == CUBIC_BRANCH && !is_three)) {
        *x0 = cubic_polish(a3, a1, a0, one);
        *x1 = *x2 = 0.0;
        *three = 0;
        return;
    }
    /* Three, P < 0 and |z| <= 1: m cos(acos(z)/3 - 2 pi k / 3). */
    const double two_thirds_pi = MARSCHNER_TWO_PI / 3.0;
    double zc = az > 1.0 ? 1.0 : z;
    double t = vm_acos(zc) / 3.0;
    double c0 = vm_cos(t), c1 = vm_cos(t - two_thirds_pi), c2 = vm_cos(t - 2.0 * two_thirds_pi);
    *x0 = cubic_polish(a3, a1, a0, is_three ? m * c0 : one);
    *x1 = cubic_polish(a3, a1, a0, m * c1);
    *x2 = cubic_polish(a3, a1, a0, m * c2);
    *three = is_three;
}

/* Writes the real roots (up to 3, in no particular order) into roots and returns
 * their count. a3 = 0 is solved as the linear equation (a1 != 0 required), P = 0
 * by a cube root, the rest by cubic_depressed_roots: three real roots from the
 * trigonometric form, one from the hyperbolic (Cardano) form. */
int cubic_solve_depressed(double a3, double a1, double a0, double roots[3]);

#endif /* MARSCHNER_CUBIC_H */

/* Closed-form roots of a3 x^3 + a1 x + a0 = 0 (Viete's trigonometric and
 * hyperbolic forms), stable as a3 -> 0. */
#include <math.h>

#include "cubic.h"
#include "numeric.h"

static double polish(double a3, double a1, double a0, double x)
{
    double f = (a3 * x * x + a1) * x + a0;
    double df = 3.0 * a3 * x * x + a1;
    if (df == 0.0 || f == 0.0) return x;
    double y = x - f / df;
    double g = (a3 * y * y + a1) * y + a0;
    return fabs(g) < fabs(f) ? y : x;
}

int cubic_solve_depressed(double a3, double a1, double a0, double roots[3])
{
    if (a3 == 0.0) {
        roots[0] = -a0 / a1;
        return 1;
    }
    /* x^3 + P x + Q = 0. */
    double P = a1 / a3, Q = a0 / a3;
    int n;
    if (P == 0.0) {
        roots[0] = cbrt(-Q);
        n = 1;
    } else {
        /* m = 2 sqrt(|P|/3); z = (3Q / 2P) sqrt(3/|P|) = 3Q / (P m). Forming z
         * from Q/P keeps it exact in the limit a3 -> 0, where P and Q grow alike. */
        double m = 2.0 * sqrt(fabs(P) / 3.0);
        double z = 3.0 * (Q / P) / m;
        if (P > 0.0) {
            /* One real root: x = -m sinh(asinh(z) / 3). */
            roots[0] = -m * sinh(asinh(z) / 3.0);
            n = 1;
        } else if (fabs(z) <= 1.0) {
            /* Three real roots: x_k = m cos(acos(z)/3 - 2 pi k / 3). */
            double t = acos(z) / 3.0;
            roots[0] = m * cos(t);
            roots[1] = m * cos(t - MARSCHNER_TWO_PI / 3.0);
            roots[2] = m * cos(t - 2.0 * MARSCHNER_TWO_PI / 3.0);
            n = 3;
        } else {
            /* One real root: x = -sign(Q) m cosh(acosh(|z|) / 3). */
            double x = m * cosh(acosh(fabs(z)) / 3.0);
            roots[0] = Q > 0.0 ? -x : x;
            n = 1;
        }
    }
    for (int k = 0; k < n; ++k) roots[k] = polish(a3, a1, a0, roots[k]);
    return n;
}

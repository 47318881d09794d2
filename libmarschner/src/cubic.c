/* Closed-form roots of a3 x^3 + a1 x + a0 = 0 (Viete's trigonometric and
 * hyperbolic forms, cubic.h), stable as a3 -> 0. */
#include <math.h>

#include "cubic.h"
#include "numeric.h"

int cubic_solve_depressed(double a3, double a1, double a0, double roots[3])
{
    if (a3 == 0.0) {
        roots[0] = -a0 / a1;
        return 1;
    }
    if (a1 / a3 == 0.0) { /* x^3 = -Q */
        roots[0] = cubic_polish(a3, a1, a0, cbrt(-a0 / a3));
        return 1;
    }
    int three;
    cubic_depressed_roots(a3, a1, a0, CUBIC_BRANCH, &roots[0], &roots[1], &roots[2], &three);
    return three ? 3 : 1;
}

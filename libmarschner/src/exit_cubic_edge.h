/* cos gamma_i of a root of the paper's cubic map, accurate up to the grazing edge:
 * one form for the scalar path (exit_cubic.c) and the lanes (simd/kernels.c),
 * written with the vector math so that both round alike. Internal. */
#ifndef MARSCHNER_EXIT_CUBIC_EDGE_H
#define MARSCHNER_EXIT_CUBIC_EDGE_H

#include <math.h>

#include "numeric.h"
#include "simd/vmath.h"

/* Below this distance u = pi/2 - |gamma| from the grazing edge u comes from the
 * edge's own equation; above it, from the rounded root. */
#define EXIT_CUBIC_EDGE 0.0625

/* cos gamma = sin u, u = pi/2 - |gamma| (pi/2 in two parts: exact for |gamma| >=
 * pi/4, Sterbenz). Next to the edge the rounded root's u is not enough: gamma
 * carries an error of eps pi/2 against u (2.1e-8 relative at u = 1.5e-8), and N_p,
 * of order u or u^2 there, inherits it. So u comes from its own equation: with
 * s = sign(gamma), O(s (pi/2 - u)) = target for O(g) = a1 g + a3 g^3 reads
 *     u (a1 + a3 (3 pi^2/4 - 3 pi u/2 + u^2)) = D = O(pi/2) - s target,
 * and D = 2pc - s phi + N pi exactly, since O(pi/2) = 2pc - pi and target =
 * phi - p pi + 2 pi k (phi the relative azimuth, N = -1 - s (target - phi) / pi an
 * integer). N pi is formed as N fl(pi) + N (pi - fl(pi)): fl(pi) ends in three zero
 * bits, so N fl(pi) is exact for |N| < 8, and where phi meets the edge's azimuth the
 * cancellation N fl(pi) - s phi is exact (Sterbenz). One Newton step from the rounded
 * root's u leaves u to a few ulp. Where that u is not positive (phi at the edge's
 * azimuth or past it within rounding: a direction the sampler drew at h = +-1
 * exactly) the rounded root's u stays, >= pi/2 - fl(pi/2) > 0, so that cos gamma,
 * and the density there, stay positive. One sine either way. */
VM_INLINE double exit_cubic_root_cos(int p, double c, double a1, double a3, double phi,
                                     double target, double gamma)
{
    const double half_pi_hi = 1.5707963267948966, half_pi_lo = 6.123233995736766e-17;
    const double pi_lo = 1.2246467991473532e-16; /* pi - fl(pi) */
    double u0 = (half_pi_hi - fabs(gamma)) + half_pi_lo;
    double s = gamma < 0.0 ? -1.0 : 1.0;
    double n = vm_rint(-1.0 - s * (target - phi) * (1.0 / MARSCHNER_PI));
    double d = 2.0 * p * c + ((n * MARSCHNER_PI - s * phi) + n * pi_lo);
    const double q0 = 0.75 * MARSCHNER_PI * MARSCHNER_PI;
    double g = u0 * (a1 + a3 * (q0 - 1.5 * MARSCHNER_PI * u0 + u0 * u0)) - d;
    double dg = a1 + a3 * (q0 - 3.0 * MARSCHNER_PI * u0 + 3.0 * u0 * u0);
    double u = u0 - g / dg;
    int from_edge = (u0 < EXIT_CUBIC_EDGE) & (u > 0.0);
    return vm_sin(from_edge ? u : u0);
}

#endif /* MARSCHNER_EXIT_CUBIC_EDGE_H */

/* The paper's cubic exit-angle map O(gamma) = a1 gamma + a3 gamma^3 from the
 * refraction: its coefficients and TRT's caustic, one form for the scalar path
 * (exit_cubic_init) and the lanes (simd/kernels.c), with the vector math so that
 * both round alike. Internal. */
#ifndef MARSCHNER_EXIT_CUBIC_MAP_H
#define MARSCHNER_EXIT_CUBIC_MAP_H

#include <math.h>

#include "numeric.h"
#include "simd/vmath.h"

/* The map O(gamma) = (a1 + a3 gamma^2) gamma and its slope dO/dgamma. */
VM_INLINE double exit_cubic_odd(double a1, double a3, double gamma)
{
    return (a1 + a3 * gamma * gamma) * gamma;
}

VM_INLINE double exit_cubic_slope(double a1, double a3, double gamma)
{
    return a1 + 3.0 * a3 * gamma * gamma;
}

/* a1 = 6pc/pi - 2, a3 = -8pc/pi^3 and O(pi/2) = 2pc - pi for path p (1 or 2), from
 * refraction's x = 1/eta', cos c, c and c - pi/6. a1 = (6p/pi)(c - c0) with
 * c0 = pi/(3p), where a1 changes sign, written as asin(sin(c - c0)) =
 * asin((x^2 - y^2) / (x cos c0 + y cos c)), y = sin c0, so that a1 keeps its relative
 * accuracy where it vanishes (eta' = 2 for TRT, where it is c - pi/6 itself). */
VM_INLINE void exit_cubic_terms(int p, double x, double cos_c, double c, double c_minus_pi6,
                                double *a1, double *a3, double *o_end)
{
    double d = p == 2 ? c_minus_pi6
                      : vm_asin((x - 0.86602540378443864676) * (x + 0.86602540378443864676) /
                                (0.5 * x + 0.86602540378443864676 * cos_c));
    *a1 = 6.0 * p / MARSCHNER_PI * d;
    *a3 = -8.0 * p * c / (MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI);
    *o_end = 2.0 * p * c - MARSCHNER_PI; /* O(pi/2) = 3pc - pi - pc */
}

/* The caustic where dphi/dgamma = a1 + 3 a3 gamma^2 = 0, which exists for a1 >= 0
 * (only TRT: TT's a1 < 0 for eta' > 2/sqrt(3)); with caustic 0 every output is
 * that of gamma_c = 0. gamma_c^2 = (pi^2/4)(1 - pi/(6c)); O(gamma_c) =
 * gamma_c (a1 - a1/3); d2phi/dh2 = (d2phi/dgamma2) / cos^2 gamma there. */
VM_INLINE void exit_cubic_caustic(double a1, double a3, int caustic, double *gamma_c,
                                  double *o_turn, double *cos_gamma_c, double *curvature)
{
    double gc = sqrt(caustic ? -a1 / (3.0 * a3) : 0.0);
    *gamma_c = gc;
    *o_turn = 2.0 / 3.0 * a1 * gc;
    double cg = vm_cos(gc); /* gamma_c <= (pi/2) sqrt(2/3): no cancellation */
    *cos_gamma_c = cg;
    *curvature = 6.0 * fabs(a3) * gc / (cg * cg);
}

#endif /* MARSCHNER_EXIT_CUBIC_MAP_H */

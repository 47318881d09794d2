/* A lane's geometry, shared by the eval kernels (lanes.h) and the table kernel
 * (table_kernel.c): the relative azimuth, cos theta_d. Internal. */
#ifndef MARSCHNER_SIMD_LANE_GEOMETRY_H
#define MARSCHNER_SIMD_LANE_GEOMETRY_H

#include <math.h>

#include "numeric.h"
#include "vmath.h"

/* relative_azimuth (angles.h) for |phi_i|, |phi_r| <= 2 pi, where its loops run at
 * most twice each: unrolled into selects. Lanes beyond a turn are marked scalar. */
VM_INLINE void lane_azimuth(double phi_i, double phi_r, double *phi, double *gap,
                            double *scalar)
{
    const double pi_hi = 3.141592653589793, pi_lo = 1.2246467991473532e-16;
    *scalar = ((fabs(phi_i) > MARSCHNER_TWO_PI) | (fabs(phi_r) > MARSCHNER_TWO_PI)) ? 1.0 : 0.0;
    double hi = phi_r - phi_i;
    double bv = hi - phi_r, lo = (phi_r - (hi - bv)) + (-phi_i - bv);
    /* Twice each way, unrolled: |hi| <= 4 pi. */
#define WRAP_DOWN                                                    \
    do {                                                             \
        int up = (hi > pi_hi) | ((hi == pi_hi) & (lo > pi_lo));      \
        hi = up ? hi - 2.0 * pi_hi : hi;                             \
        lo = up ? lo - 2.0 * pi_lo : lo;                             \
    } while (0)
#define WRAP_UP                                                      \
    do {                                                             \
        int down = (hi < -pi_hi) | ((hi == -pi_hi) & (lo <= -pi_lo)); \
        hi = down ? hi + 2.0 * pi_hi : hi;                           \
        lo = down ? lo + 2.0 * pi_lo : lo;                           \
    } while (0)
    WRAP_DOWN;
    WRAP_DOWN;
    WRAP_UP;
    WRAP_UP;
#undef WRAP_DOWN
#undef WRAP_UP
    double p = hi + lo;
    double g = hi >= 0.0 ? (pi_hi - hi) + (pi_lo - lo) : (pi_hi + hi) + (pi_lo + lo);
    p = g < 0.0 ? pi_hi : p;
    g = g < 0.0 ? 0.0 : g;
    p = p <= -pi_hi ? pi_hi : p;
    *phi = p;
    *gap = g;
}

/* cos_theta_d (angles.h): sin of (pi/2 - max) + (pi/2 + min) halved, pi/2 as
 * hi + lo, so that theta_d near +-pi/2 keeps its relative accuracy. */
VM_INLINE double lane_cos_theta_d(double ti, double tr)
{
    const double half_pi_hi = 1.5707963267948966, half_pi_lo = 6.123233995736766e-17;
    double hi = ti > tr ? ti : tr, lo = ti > tr ? tr : ti;
    double q = 0.5 * (((half_pi_hi - hi) + half_pi_lo) + ((half_pi_hi + lo) + half_pi_lo));
    return vm_sin(q);
}

#endif /* MARSCHNER_SIMD_LANE_GEOMETRY_H */

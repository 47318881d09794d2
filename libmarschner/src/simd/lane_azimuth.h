/* The relative azimuth of a lane, shared by the vector kernels (lanes.h) and the
 * table kernel (table_kernel.c). Internal. */
#ifndef MARSCHNER_SIMD_LANE_AZIMUTH_H
#define MARSCHNER_SIMD_LANE_AZIMUTH_H

#include <math.h>

#include "numeric.h"
#include "vmath.h"

/* relative_azimuth (angles.h) for |phi_i|, |phi_r| <= 2 pi, where its loops run at
 * most twice each: unrolled into selects. Lanes beyond a turn are marked scalar. */
VM_INLINE void lane_azimuth(double phi_i, double phi_r, double *phi, double *gap,
                            double *scalar)
{
    const double pi_hi = 3.141592653589793, pi_lo = 1.2246467991473532e-16;
    *scalar = (fabs(phi_i) > MARSCHNER_TWO_PI) | (fabs(phi_r) > MARSCHNER_TWO_PI) ? 1.0 : 0.0;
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

#endif /* MARSCHNER_SIMD_LANE_AZIMUTH_H */

/* A lane's geometry, shared by the eval kernels (lanes.h) and the table kernel
 * (table_kernel.c): the relative azimuth of angles.h, with its lane's fall-back flag.
 * Internal. */
#ifndef MARSCHNER_SIMD_LANE_GEOMETRY_H
#define MARSCHNER_SIMD_LANE_GEOMETRY_H

#include <math.h>

#include "angles.h"
#include "numeric.h"
#include "vmath.h"

/* relative_azimuth (angles.h) in a lane: lanes beyond a turn, which the scalar path
 * reduces first, are marked scalar. */
VM_INLINE void lane_azimuth(double phi_i, double phi_r, double *phi, double *gap,
                            double *scalar)
{
    *scalar = ((fabs(phi_i) > MARSCHNER_TWO_PI) | (fabs(phi_r) > MARSCHNER_TWO_PI)) ? 1.0 : 0.0;
    azimuth a = relative_azimuth(phi_i, phi_r);
    *phi = a.phi;
    *gap = a.gap;
}

#endif /* MARSCHNER_SIMD_LANE_GEOMETRY_H */

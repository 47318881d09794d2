/* The Kajiya-Kay baseline's specular term sin^p(T, H) (eval.h): one form for the
 * scalar path (eval.c) and the lanes (simd/kernels.c), with the vector math so
 * that both round alike. Internal. */
#ifndef MARSCHNER_KAJIYA_KAY_H
#define MARSCHNER_KAJIYA_KAY_H

#include <math.h>

#include "simd/vmath.h"

/* sin^p of the angle between the fiber T and the half vector H, half_p = p/2 >= 1/2,
 * gap = pi - |phi|. (L + V) across the fiber has squared length perp, along it
 * `along`: perp = (cos ti - cos tr)^2 + 2 cos ti cos tr (1 + cos phi) and
 * along = sin ti + sin tr, written in theta_h, theta_d and pi - |phi| so that
 * nothing cancels where L -> -V. */
VM_INLINE double kajiya_kay_specular(double theta_i, double theta_r, double gap, double half_p)
{
    double sh, ch, sd, cd, sg, cg, si, ci, sr, cr;
    vm_sincos(0.5 * (theta_i + theta_r), &sh, &ch);
    vm_sincos(0.5 * (theta_r - theta_i), &sd, &cd);
    vm_sincos(0.5 * gap, &sg, &cg);
    vm_sincos(theta_i, &si, &ci);
    vm_sincos(theta_r, &sr, &cr);
    double perp = 4.0 * (sh * sh * sd * sd + ci * cr * sg * sg);
    double along = 2.0 * sh * cd;
    double total = perp + along * along;
    /* L = -V leaves H undefined; its limit along the specular cone is sin = 1. The
     * quotient unconditional, then selected. */
    double ratio = perp / total;
    double sin2 = total > 0.0 ? ratio : 1.0;
    /* pow(sin2, p/2) as exp(p/2 log sin2); sin2 = 0 gives exp(-inf) = 0. */
    return vm_exp(half_p * vm_log(sin2));
}

#endif /* MARSCHNER_KAJIYA_KAY_H */

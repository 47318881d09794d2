/* The angles every evaluation forms from theta_i, phi_i, theta_r, phi_r: cos theta_d
 * and the relative azimuth, each kept accurate where it matters; one form for the
 * scalar path (eval.c, table.c, proposal.c) and the lane loops (simd/), written with
 * selects and the vector math so that both round alike. Internal. */
#ifndef MARSCHNER_ANGLES_H
#define MARSCHNER_ANGLES_H

#include <math.h>

#include "numeric.h"
#include "simd/vmath.h"

/* Brings an azimuth within one turn of 0, leaving it untouched when it already
 * is (relative_azimuth wraps the difference exactly). Past a turn, sin and cos
 * reduce by the true pi (libm's argument reduction is exact), which a remainder by
 * the double 2 pi, 2.4e-16 short, would not do for large angles. */
static inline double reduce_angle(double x)
{
    if (fabs(x) <= MARSCHNER_TWO_PI) return x;
    return atan2(sin(x), cos(x));
}

/* cos theta_d = sin(pi/2 - |theta_d|) with pi/2 - |theta_d| =
 * ((pi/2 - hi) + (pi/2 + lo)) / 2 for hi >= lo the two thetas: near the axis each
 * difference is exact (Sterbenz) against pi/2 split in two doubles, so cos theta_d
 * keeps its relative accuracy where theta_d itself would round it away. */
VM_INLINE double cos_theta_d(double theta_i, double theta_r)
{
    const double half_pi_hi = 1.5707963267948966, half_pi_lo = 6.123233995736766e-17;
    double hi = theta_i > theta_r ? theta_i : theta_r, lo = theta_i > theta_r ? theta_r : theta_i;
    double q = 0.5 * (((half_pi_hi - hi) + half_pi_lo) + ((half_pi_hi + lo) + half_pi_lo));
    return vm_sin(q);
}

/* The longitudinal angle whose Bravais refraction N_p uses, as |sin| and cos: theta_d
 * for the paper's Gaussian M_p; with deon set, the first angle, the direction the
 * furnace holds fixed (eval.c passes omega_r there: d'Eon's configuration is
 * normalised at the eye), so that a lobe's power does not vary across its
 * longitudinal spread and the furnace closes (docs/model.md, "Energy"). On the
 * specular cone, where theta_r = -theta_i, the two agree. */
VM_INLINE void refraction_angle(int deon, double theta_i, double theta_r, double *sin_n,
                                double *cos_n)
{
    if (deon) {
        double s, c;
        vm_sincos(theta_i, &s, &c);
        *sin_n = fabs(s);
        *cos_n = c; /* |theta_i| <= fl(pi/2) < pi/2: >= 6e-17 */
        return;
    }
    *sin_n = fabs(vm_sin(0.5 * (theta_r - theta_i)));
    *cos_n = cos_theta_d(theta_i, theta_r);
}

/* The relative azimuth phi = phi_r - phi_i in (-pi, pi] and its distance to the
 * backward direction, pi - |phi|, both from a double-double difference so that
 * the distance keeps its relative accuracy where |phi| -> pi (N_R -> 0 there). */
typedef struct azimuth {
    double phi;
    double gap; /* pi - |phi| >= 0 */
} azimuth;

/* For |phi_i|, |phi_r| <= 2 pi (reduce_angle's range): |phi_r - phi_i| <= 4 pi wraps
 * at most twice each way, unrolled into selects. */
VM_INLINE azimuth relative_azimuth(double phi_i, double phi_r)
{
    const double pi_hi = 3.141592653589793, pi_lo = 1.2246467991473532e-16;
    double hi = phi_r - phi_i;
    double bv = hi - phi_r, lo = (phi_r - (hi - bv)) + (-phi_i - bv); /* TwoSum */
    /* Wrap by 2 pi = 2 pi_hi + 2 pi_lo; hi -+ 2 pi_hi is exact (Sterbenz) for
     * pi <= |hi| <= 4 pi. Compared as the double-double hi + lo against pi_hi + pi_lo,
     * so that -fl(pi), which lies inside (-pi, pi], is not wrapped and keeps the gap
     * of +fl(pi). */
    _Pragma("GCC unroll 2") for (int k = 0; k < 2; ++k) {
        int down = (hi > pi_hi) | ((hi == pi_hi) & (lo > pi_lo));
        hi = down ? hi - 2.0 * pi_hi : hi;
        lo = down ? lo - 2.0 * pi_lo : lo;
    }
    _Pragma("GCC unroll 2") for (int k = 0; k < 2; ++k) {
        int up = (hi < -pi_hi) | ((hi == -pi_hi) & (lo <= -pi_lo));
        hi = up ? hi + 2.0 * pi_hi : hi;
        lo = up ? lo + 2.0 * pi_lo : lo;
    }
    azimuth a;
    double p = hi + lo;
    double g = hi >= 0.0 ? (pi_hi - hi) + (pi_lo - lo) : (pi_hi + hi) + (pi_lo + lo);
    p = g < 0.0 ? pi_hi : p; /* within rounding of pi: pi itself */
    g = g < 0.0 ? 0.0 : g;
    a.phi = p <= -pi_hi ? pi_hi : p;
    a.gap = g;
    return a;
}

#endif /* MARSCHNER_ANGLES_H */

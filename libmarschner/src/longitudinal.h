/* The longitudinal scattering function M_p: the Gaussian of Marschner 2003
 * (section 4.4) or the energy-conserving lobe of d'Eon et al. 2011. Internal. */
#ifndef MARSCHNER_LONGITUDINAL_H
#define MARSCHNER_LONGITUDINAL_H

#include <math.h>

#include "i0e_coefficients.h"
#include "numeric.h"
#include "simd/vmath.h"

/* One lobe's M_p, precomputed per model. */
typedef struct longitudinal_lobe {
    double alpha;            /* shift, radians */
    double norm;             /* Gaussian: 1 / (beta sqrt(2 pi)) */
    double neg_half_inv_var; /* Gaussian: -1 / (2 beta^2) */
    int deon;                /* d'Eon's lobe instead of the Gaussian */
    double two_alpha;        /* d'Eon: theta_i' = theta_i - 2 alpha */
    double cos_alpha, sin_alpha, cos_two_alpha, sin_two_alpha; /* d'Eon: the shifts' */
    double inv_v;            /* d'Eon: 1 / v, v = (2 beta)^2, the variance in theta_r */
    double deon_norm;        /* d'Eon: 1 / (v (1 - exp(-2 / v))) */
} longitudinal_lobe;

/* deon selects d'Eon's lobe (MARSCHNER_LONGITUDINAL_DEON). */
void longitudinal_lobe_init(longitudinal_lobe *lobe, double alpha, double beta, int deon);

/* i0e's two pieces (scripts/i0e-coefficients.py writes i0e_coefficients.h): below
 * I0E_SPLIT a polynomial in t = x - I0E_CENTRE, above it sqrt(u) times one in u = 1/x. */
#define I0E_SPLIT 12.0
#define I0E_CENTRE 6.0
#define I0E_SMALL_DEGREE 33
#define I0E_LARGE_DEGREE 16
#define I0E_SLOPE_DEGREE 3

/* a b + c: one rounding where the objects are built with FMA (the kernels), two in
 * the generic objects, where fma() would be a libm call, and in a file that asks
 * for the generic objects' bits (MARSCHNER_I0E_UNFUSED: simd/pdf_kernel.c). */
#if defined(__FMA__) && !defined(MARSCHNER_I0E_UNFUSED)
#define I0E_MADD(a, b, c) fma(a, b, c)
#else
#define I0E_MADD(a, b, c) ((a) * (b) + (c))
#endif

/* e^{-x} I0(x) for 0 <= x <= I0E_SPLIT: e^{-x} I0(x) itself by Horner's rule in
 * t = x - I0E_CENTRE (no exp: the function is completely monotone, its expansion
 * alternates, and the terms cancel at most 8.6 times, at x = I0E_SPLIT). t is exact
 * for x >= I0E_CENTRE / 2 (Sterbenz); below it, Fast2Sum gives its rounding e exactly
 * (|x| < I0E_CENTRE), and e f'(x), f' a cubic fit, is added to the constant term. */
VM_INLINE double i0e_small_piece(double x)
{
    double t = x - I0E_CENTRE;
    double e = x - (t + I0E_CENTRE); /* 0 for x >= I0E_CENTRE / 2 */
    double d = i0e_slope[I0E_SLOPE_DEGREE];
    _Pragma("GCC unroll 8") for (int k = I0E_SLOPE_DEGREE - 1; k >= 0; --k)
        d = I0E_MADD(d, x, i0e_slope[k]);
    double p = i0e_small[I0E_SMALL_DEGREE];
    _Pragma("GCC unroll 64") for (int k = I0E_SMALL_DEGREE - 1; k >= 1; --k)
        p = I0E_MADD(p, t, i0e_small[k]);
    return I0E_MADD(p, t, i0e_small[0] + e * d);
}

/* e^{-x} I0(x) for x >= I0E_SPLIT: sqrt(u) H(u), u = 1/x, H(u) = sqrt(x) e^{-x} I0(x)
 * fitted on [0, 1 / I0E_SPLIT] (H(0) = 1 / sqrt(2 pi)); positive terms, and u's
 * rounding reaches H damped by u H' / H < 1 / (8 I0E_SPLIT). Accurate while u is
 * normal (x < 2^1022); 0 at x = inf. */
VM_INLINE double i0e_large_piece(double x)
{
    double u = 1.0 / x;
    double h = i0e_large[I0E_LARGE_DEGREE];
    _Pragma("GCC unroll 64") for (int k = I0E_LARGE_DEGREE - 1; k >= 0; --k)
        h = I0E_MADD(h, u, i0e_large[k]);
    return h * sqrt(u);
}

/* exp(-x) I0(x) for x >= 0, I0 the modified Bessel function of order 0: both pieces
 * formed, each on its argument clamped to its side of the split (so that neither
 * forms inf or NaN from a finite x), and one selected; NaN gives NaN. Branch-free, so
 * the scalar path and a lane loop run the same operations. Against mpmath over
 * [0, 1e300] and up to DBL_MAX: within 1.76 ulp without FMA, 1.40 with it (1.23 ulp
 * against test_longitudinal's long-double reference). */
VM_INLINE double longitudinal_i0e(double x)
{
    double xs = x < I0E_SPLIT ? x : I0E_SPLIT;
    double xl = x < I0E_SPLIT ? I0E_SPLIT : x;
    double small = i0e_small_piece(xs), large = i0e_large_piece(xl);
    return x < I0E_SPLIT ? small : large;
}

/* What every lobe's factor needs of the two angles (theta_a, theta_b: omega_i and
 * omega_r, or for d'Eon's lobe, normalised at the eye, omega_r and omega_i; eval.c),
 * formed once per item: the lobes' shifted angles are sums with the shifts' own
 * sines and cosines (longitudinal_lobe), so four lobes take three sincos, not twelve. */
typedef struct longitudinal_geometry {
    double theta_h;        /* (theta_a + theta_b) / 2 */
    double inv_cos2;       /* 1 / cos^2 theta_d: the Gaussian's */
    /* d'Eon's (unset for the Gaussian): */
    double sin_a, cos_a;   /* of theta_a */
    double sin_h, cos_h;   /* of theta_h */
    double sin_d, cos_d;   /* of theta_d = (theta_b - theta_a) / 2 */
    double cos_b;          /* of theta_b, > 0 */
} longitudinal_geometry;

/* d'Eon's fields of longitudinal_geometry, into doubles: the form a lane loop calls
 * (gcc 12 does not vectorise one whose per-lane struct's fields are written through
 * pointers). */
VM_INLINE void longitudinal_deon_angles(double theta_a, double theta_b, double *sin_a,
                                        double *cos_a, double *sin_h, double *cos_h,
                                        double *sin_d, double *cos_d, double *cos_b)
{
    vm_sincos(theta_a, sin_a, cos_a);
    vm_sincos(0.5 * (theta_a + theta_b), sin_h, cos_h);
    vm_sincos(0.5 * (theta_b - theta_a), sin_d, cos_d);
    /* |theta_b| <= fl(pi/2) < pi/2, so cos theta_b >= 6e-17 > 0. */
    *cos_b = vm_cos(theta_b);
}

/* cos_td = cos theta_d > 0; deon asks for d'Eon's fields too. */
VM_INLINE void longitudinal_geometry_init(longitudinal_geometry *g, int deon, double theta_a,
                                          double theta_b, double cos_td)
{
    g->theta_h = 0.5 * (theta_a + theta_b);
    g->inv_cos2 = 1.0 / (cos_td * cos_td);
    if (deon) {
        longitudinal_deon_angles(theta_a, theta_b, &g->sin_a, &g->cos_a, &g->sin_h, &g->cos_h,
                                 &g->sin_d, &g->cos_d, &g->cos_b);
    } else {
        g->sin_a = g->cos_a = g->sin_h = g->cos_h = g->sin_d = g->cos_d = g->cos_b = 0.0;
    }
}

/* d'Eon's M_p(theta_a - 2 alpha; theta_b), a lane's formula:
 * csch(1/v) / (2v) exp(-sin a' sin b / v) I0(cos a' cos b / v), a' = a - 2 alpha,
 * written as exp(-2 sin^2(theta_h - alpha) / v) i0e(cos a' cos b / v) / (v (1 - e^{-2/v}))
 * (where cos a' < 0, I0 is even and the exponent is -2 cos^2(theta_d + alpha) / v),
 * so that nothing overflows or cancels for v from 4e-16 to 4 pi^2. The shifted
 * angles' sines and cosines are sums of products (their rounding an ulp of 1, as
 * that of the shifted angle itself). The integral of M_p cos theta_b over theta_b in
 * [-pi/2, pi/2] is 1 for every a'. */
VM_INLINE double longitudinal_deon_terms(const longitudinal_lobe *lobe, double sin_a,
                                        double cos_a, double sin_h, double cos_h, double sin_d,
                                        double cos_d, double cos_b)
{
    double cos_ap = cos_a * lobe->cos_two_alpha + sin_a * lobe->sin_two_alpha; /* cos a' */
    double sh = sin_h * lobe->cos_alpha - cos_h * lobe->sin_alpha;  /* sin(theta_h - alpha) */
    double cd = cos_d * lobe->cos_alpha - sin_d * lobe->sin_alpha;  /* cos(theta_d + alpha) */
    double s = cos_ap >= 0.0 ? sh : cd;
    double a = fabs(cos_ap) * cos_b * lobe->inv_v;
    return vm_exp(-2.0 * s * s * lobe->inv_v) * longitudinal_i0e(a) * lobe->deon_norm;
}

VM_INLINE double longitudinal_deon_at(const longitudinal_lobe *lobe, const longitudinal_geometry *g)
{
    return longitudinal_deon_terms(lobe, g->sin_a, g->cos_a, g->sin_h, g->cos_h, g->sin_d,
                                   g->cos_d, g->cos_b);
}

/* The same at two angles (cos_b = cos theta_b). */
VM_INLINE double longitudinal_deon(const longitudinal_lobe *lobe, double theta_a,
                                   double theta_b, double cos_b)
{
    longitudinal_geometry g;
    longitudinal_geometry_init(&g, 1, theta_a, theta_b, 1.0);
    g.cos_b = cos_b;
    return longitudinal_deon_at(lobe, &g);
}

/* M_p(theta_h) = g(beta_p; theta_h - alpha_p). */
VM_INLINE double longitudinal_eval(const longitudinal_lobe *lobe, double theta_h)
{
    double x = theta_h - lobe->alpha;
    return lobe->norm * vm_exp(lobe->neg_half_inv_var * x * x);
}

/* The factor of N_p in S for this lobe, each form once: M_p(theta_h) / cos^2 theta_d
 * for the Gaussian, 2 M_p(theta_a, theta_b) / cos theta_b for d'Eon's (so that the
 * furnace, the integral of S/2 cos theta_b d omega_b, is each lobe's power). The lane
 * loops call the two forms in loops of their own (simd/lanes.h). */
VM_INLINE double longitudinal_gaussian_factor(const longitudinal_lobe *lobe,
                                              const longitudinal_geometry *g)
{
    return longitudinal_eval(lobe, g->theta_h) * g->inv_cos2;
}

VM_INLINE double longitudinal_deon_factor_terms(const longitudinal_lobe *lobe, double sin_a,
                                               double cos_a, double sin_h, double cos_h,
                                               double sin_d, double cos_d, double cos_b)
{
    return 2.0 * longitudinal_deon_terms(lobe, sin_a, cos_a, sin_h, cos_h, sin_d, cos_d, cos_b) /
           cos_b;
}

VM_INLINE double longitudinal_deon_factor(const longitudinal_lobe *lobe,
                                          const longitudinal_geometry *g)
{
    return longitudinal_deon_factor_terms(lobe, g->sin_a, g->cos_a, g->sin_h, g->cos_h, g->sin_d,
                                          g->cos_d, g->cos_b);
}

VM_INLINE double longitudinal_factor(const longitudinal_lobe *lobe, const longitudinal_geometry *g)
{
    return lobe->deon ? longitudinal_deon_factor(lobe, g) : longitudinal_gaussian_factor(lobe, g);
}

#endif /* MARSCHNER_LONGITUDINAL_H */

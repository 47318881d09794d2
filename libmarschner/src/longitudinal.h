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

/* Below it the power series, above it the asymptotic series: at 20 both reach
 * ~1e-17 (the asymptotic one's smallest term is near e^{-2x}, at k ~ 2x >= 40). */
#define I0E_SWITCH 20.0
#define I0E_SERIES_TERMS 36     /* q^k / (k!)^2 < 1e-17 I0 for every x < 20 past it */
#define I0E_ASYMPTOTIC_TERMS 40 /* up to the asymptotic series' smallest term at x = 20 */

/* a b + c: one rounding where the objects are built with FMA (the kernels), two in
 * the generic objects, where fma() would be a libm call. */
#ifdef __FMA__
#define I0E_MADD(a, b, c) fma(a, b, c)
#else
#define I0E_MADD(a, b, c) ((a) * (b) + (c))
#endif

/* The rounding error of fl(a b) = ab, exactly: by fma, or by Dekker's product on
 * Veltkamp's split halves without it. For |a b| well inside the double range. */
VM_INLINE double product_error(double a, double b, double ab)
{
#ifdef __FMA__
    return fma(a, b, -ab);
#else
    const double split = 134217729.0; /* 2^27 + 1 */
    double ca = split * a, ah = ca - (ca - a), al = a - ah;
    double cb = split * b, bh = cb - (cb - b), bl = b - bh;
    return ((ah * bh - ab) + ah * bl + al * bh) + al * bl;
#endif
}

VM_INLINE double i0e_power_series(double x)
{
    /* I0(x) = sum_k (x^2/4)^k / (k!)^2: positive terms. */
    double xx = x * x, q = 0.25 * xx, d = q > 0.0 ? product_error(x, x, xx) / xx : 0.0;
    double p = i0e_series[I0E_SERIES_TERMS], dp = i0e_series_k[I0E_SERIES_TERMS];
    _Pragma("GCC unroll 64") for (int k = I0E_SERIES_TERMS - 1; k >= 0; --k) {
        p = I0E_MADD(p, q, i0e_series[k]);
        dp = I0E_MADD(dp, q, i0e_series_k[k]);
    }
    return (p + d * dp) * vm_exp(-x);
}

VM_INLINE double i0e_asymptotic_series(double x)
{
    /* e^{-x} I0(x) ~ (2 pi x)^{-1/2} sum_k ((2k-1)!!)^2 / (k! (8x)^k). */
    double u = 1.0 / x, xu = x * u;
    double du = (1.0 - xu) - product_error(x, u, xu); /* u (1 + du) = 1/x */
    double a = i0e_asymptotic[I0E_ASYMPTOTIC_TERMS], da = i0e_asymptotic_k[I0E_ASYMPTOTIC_TERMS];
    _Pragma("GCC unroll 64") for (int k = I0E_ASYMPTOTIC_TERMS - 1; k >= 0; --k) {
        a = I0E_MADD(a, u, i0e_asymptotic[k]);
        da = I0E_MADD(da, u, i0e_asymptotic_k[k]);
    }
    return (a + du * da) / sqrt(MARSCHNER_TWO_PI * x);
}

/* exp(-x) I0(x) for x >= 0, I0 the modified Bessel function of order 0: below the
 * switch the power series, above it the asymptotic one, each formed by Horner's rule
 * on its coefficients (i0e_coefficients.h); within 2.2 ulp of a long-double reference
 * (tests/test_longitudinal.c). The rounding d of each series' variable (q = x^2/4,
 * u = 1/x) enters term k as (1 + d)^k: d sum k c_k q^k, formed beside, is added back.
 * Written as a branch: the scalar path forms one series, a lane loop (gcc's
 * if-conversion) both and a select, each lane's value the same. */
VM_INLINE double longitudinal_i0e(double x)
{
    double r;
    if (x < I0E_SWITCH)
        r = i0e_power_series(x);
    else
        r = i0e_asymptotic_series(x);
    return r;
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
                                        double cos_a_, double sin_h, double cos_h, double sin_d,
                                        double cos_d, double cos_b)
{
    double cos_a = cos_a_ * lobe->cos_two_alpha + sin_a * lobe->sin_two_alpha;
    double sh = sin_h * lobe->cos_alpha - cos_h * lobe->sin_alpha;  /* sin(theta_h - alpha) */
    double cd = cos_d * lobe->cos_alpha - sin_d * lobe->sin_alpha;  /* cos(theta_d + alpha) */
    double s = cos_a >= 0.0 ? sh : cd;
    double a = fabs(cos_a) * cos_b * lobe->inv_v;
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

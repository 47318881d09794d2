/* Refraction through the fiber: Bravais' virtual indices, the 2D Fresnel factor
 * and absorption along the internal chords (docs/model.md, "Virtual indices", "Fresnel", "Attenuation").
 * Internal. */
#ifndef MARSCHNER_ATTENUATION_H
#define MARSCHNER_ATTENUATION_H

#include <math.h>

#include "simd/vmath.h"

/* What the projection into the normal plane needs, for one eta and theta_d. */
typedef struct refraction {
    double inv_eta_prime; /* 1/eta' = cos theta_d / sqrt(eta^2 - sin^2 theta_d): stays
                             finite where eta' overflows */
    double eta_pp;        /* eta'' = eta^2 / eta' */
    double cos_theta_t;   /* cos of the refracted longitudinal angle (sin theta_t =
                             sin theta_d / eta), for the chords' 3D length */
    double one_minus_x2;  /* 1 - 1/eta'^2 = (eta^2 - 1) / (eta^2 - sin^2 theta_d), formed
                             without cancellation: everything that vanishes as
                             eta' -> 1 is written in it */
    double eta2_minus_1;  /* eta^2 - 1 */
    double c;             /* asin(1/eta'), the largest projected refraction angle */
    double c_minus_pi6;   /* c - pi/6, without cancellation */
    double cos_c;         /* cos c = sqrt(1 - 1/eta'^2) */
} refraction;

/* The refraction at eta > 1, with eta_minus_1 = eta - 1 given apart so that
 * everything which vanishes as eta -> 1 keeps its relative accuracy; sin_td =
 * |sin theta_d|, cos_td = cos theta_d >= 0: refraction's fields but eta^2 - 1. One
 * form for the scalar path (refraction_init) and the lanes (simd/), with the vector
 * math; fields apart, since gcc 12 does not vectorise a lane loop that keeps a
 * struct, and a lane loop that reads only some of them computes only those. */
VM_INLINE void refraction_terms(double eta, double eta_minus_1, double sin_td, double cos_td,
                                double *inv_eta_prime, double *eta_pp, double *cos_theta_t,
                                double *one_minus_x2, double *cos_c, double *c_minus_pi6,
                                double *c)
{
    /* eta^2 - sin^2 = (eta - sin)(eta + sin), with eta - sin written as
     * (eta - 1) + (1 - sin) and 1 - sin = cos^2 / (1 + sin): all terms >= 0, so
     * nothing cancels as eta -> 1 or theta_d -> 90 deg. One sqrt of the product:
     * eta' = 2 exactly stays exact. */
    double eta_minus_s = eta_minus_1 + cos_td * cos_td / (1.0 + sin_td);
    double root = sqrt(eta_minus_s * (eta + sin_td)); /* sqrt(eta^2 - sin^2) */
    double x = cos_td / root;
    *inv_eta_prime = x;
    *eta_pp = eta * eta * x;
    *cos_theta_t = root / eta;
    /* 1 - x^2 = (eta^2 - 1) / (eta^2 - sin^2 theta_d). */
    double omx2 = eta_minus_1 * (eta + 1.0) / (root * root);
    *one_minus_x2 = omx2;
    double cc = sqrt(omx2);
    *cos_c = cc;
    /* c - pi/6 as asin(sin(c - pi/6)) = asin((x^2 - 1/4) / (x sqrt(3)/2 + cos(c)/2)),
     * accurate where TRT's a1 = (12/pi)(c - pi/6) vanishes (eta' = 2). For x >= 1/2
     * it also gives c = pi/6 + (c - pi/6) without cancellation, and accurate as
     * x -> 1 where asin(x) is not; below, asin(x) itself is well conditioned. */
    double d = vm_asin((x - 0.5) * (x + 0.5) / (0.86602540378443864676 * x + 0.5 * cc));
    *c_minus_pi6 = d;
    *c = x >= 0.5 ? 0.52359877559829887308 + d : vm_asin(x); /* a select in the lanes */
}

static inline void refraction_init(refraction *r, double eta, double eta_minus_1,
                                   double sin_td, double cos_td)
{
    refraction_terms(eta, eta_minus_1, sin_td, cos_td, &r->inv_eta_prime, &r->eta_pp,
                     &r->cos_theta_t, &r->one_minus_x2, &r->cos_c, &r->c_minus_pi6, &r->c);
    r->eta2_minus_1 = eta_minus_1 * (eta + 1.0);
}

/* The 2D Fresnel factor at external angle gamma_i (cos_gi) with the projected
 * refraction angle gamma_t (cos_gt): F = (r_s^2 + r_p^2) / 2 and its complement
 * 1 - F, each formed without cancellation. Equal, by Stokes' relations, to the
 * internal factor F(1/eta', 1/eta'', gamma_t). */
static inline void fresnel_terms(double x, double eta_pp, double one_minus_x2,
                                 double eta2_minus_1, double cos_gi, double cos_gt, double *f,
                                 double *one_minus_f)
{
    double as = x * cos_gi, bs = cos_gt;         /* r_s = (as - bs)/(as + bs) */
    double ap = eta_pp * cos_gi, bp = cos_gt;    /* r_p = (ap - bp)/(ap + bp) */
    double ds = as + bs, dp = ap + bp;
    /* The differences, with cos^2 gamma_t = (1 - x^2) + x^2 cos^2 gamma_i and
     * eta''^2 - x^2 = x^2 (eta^4 - 1): as - bs = -(1 - x^2) / ds and
     * ap - bp = (x^2 (eta^4 - 1) cos^2 gamma_i - (1 - x^2)) / dp, exact as eta -> 1. */
    double ns = -one_minus_x2;
    double np = x * x * eta2_minus_1 * (eta2_minus_1 + 2.0) * cos_gi * cos_gi - one_minus_x2;
    /* Both sums vanish only at grazing with eta' = 1 in rounding: the limit F = 1.
     * Each quotient is formed unconditionally and then selected, so that a vector
     * lane loop if-converts it. */
    double qs = ns / (ds * ds), qp = np / (dp * dp);
    double us = 4.0 * as * bs / (ds * ds), up = 4.0 * ap * bp / (dp * dp);
    double rs = ds > 0.0 ? qs : 1.0;
    double rp = dp > 0.0 ? qp : 1.0;
    double ts = ds > 0.0 ? us : 0.0; /* 1 - r_s^2 */
    double tp = dp > 0.0 ? up : 0.0; /* 1 - r_p^2 */
    *f = 0.5 * (rs * rs + rp * rp);
    *one_minus_f = 0.5 * (ts + tp);
}

static inline void fresnel(const refraction *r, double cos_gi, double cos_gt, double *f,
                           double *one_minus_f)
{
    fresnel_terms(r->inv_eta_prime, r->eta_pp, r->one_minus_x2, r->eta2_minus_1, cos_gi, cos_gt,
                  f, one_minus_f);
}

/* cos gamma_t from cos gamma_i (sin gamma_t = sin gamma_i / eta'):
 * cos^2 gamma_t = (1 - x^2) + x^2 cos^2 gamma_i, x = 1/eta', both terms >= 0. */
VM_INLINE double cos_gamma_t_terms(double x, double one_minus_x2, double cos_gi)
{
    return sqrt(one_minus_x2 + x * x * cos_gi * cos_gi);
}

static inline double refraction_cos_gamma_t(const refraction *r, double cos_gi)
{
    return cos_gamma_t_terms(r->inv_eta_prime, r->one_minus_x2, cos_gi);
}

/* The attenuation A(p, h) of docs/model.md for p >= 1 at gamma_i (cos_gi), per
 * channel into a0..a2: (1 - F)^2 F^(p-1) T^p with T = exp(-2 sigma_a cos gamma_t /
 * cos theta_t), from refraction's fields (x = 1/eta'). Returns the total chord
 * length L = 2p cos gamma_t / cos theta_t: A = surface exp(-sigma_a L), so
 * dA/dsigma_a = -L A. One form for the scalar path (path_attenuation) and the lanes
 * (simd/). */
VM_INLINE double attenuation_terms(double x, double eta_pp, double one_minus_x2,
                                   double eta2_minus_1, double cos_theta_t, int p, double cos_gi,
                                   const double sigma_a[3], double *a0, double *a1, double *a2)
{
    double f, tf, cos_gt = cos_gamma_t_terms(x, one_minus_x2, cos_gi);
    fresnel_terms(x, eta_pp, one_minus_x2, eta2_minus_1, cos_gi, cos_gt, &f, &tf);
    double surface = tf * tf; /* enter and leave */
    for (int k = 1; k < p; ++k) surface *= f; /* p - 1 internal reflections */
    /* p chords of length 2 cos gamma_t in the normal plane, 1/cos theta_t in 3D. */
    double path = (double)p * 2.0 * cos_gt / cos_theta_t;
    /* sigma_a = +inf (opaque) gives exp(-inf) = 0; path > 0 always. */
    *a0 = surface * vm_exp(-sigma_a[0] * path);
    *a1 = surface * vm_exp(-sigma_a[1] * path);
    *a2 = surface * vm_exp(-sigma_a[2] * path);
    return path;
}

static inline double path_attenuation(const refraction *r, int p, double cos_gi,
                                      const double sigma_a[3], double a[3])
{
    return attenuation_terms(r->inv_eta_prime, r->eta_pp, r->one_minus_x2, r->eta2_minus_1,
                             r->cos_theta_t, p, cos_gi, sigma_a, &a[0], &a[1], &a[2]);
}

#endif /* MARSCHNER_ATTENUATION_H */

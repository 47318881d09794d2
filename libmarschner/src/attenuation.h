/* Refraction through the fiber: Bravais' virtual indices, the 2D Fresnel factor
 * and absorption along the internal chords (docs/model.md, "Virtual indices", "Fresnel", "Attenuation").
 * Internal. */
#ifndef MARSCHNER_ATTENUATION_H
#define MARSCHNER_ATTENUATION_H

#include <math.h>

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

/* eta > 1 with eta_minus_1 = eta - 1 given apart, so that everything which
 * vanishes as eta -> 1 keeps its relative accuracy; sin_td = |sin theta_d|,
 * cos_td = cos theta_d >= 0. */
void refraction_init(refraction *r, double eta, double eta_minus_1, double sin_td,
                     double cos_td);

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
static inline double refraction_cos_gamma_t(const refraction *r, double cos_gi)
{
    double x = r->inv_eta_prime;
    return sqrt(r->one_minus_x2 + x * x * cos_gi * cos_gi);
}

/* The attenuation A(p, h) of docs/model.md for p >= 1, per channel:
 * (1 - F)^2 F^(p-1) T^p with T = exp(-2 sigma_a cos gamma_t / cos theta_t). */
void attenuation_internal(const refraction *r, int p, double cos_gi, double cos_gt,
                          const double sigma_a[3], double out[3]);

#endif /* MARSCHNER_ATTENUATION_H */

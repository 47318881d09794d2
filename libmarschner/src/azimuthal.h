/* The azimuthal scattering functions N_p (Marschner 2003, sections 4.2-4.3, with
 * the corrections of docs/model.md) and the TRT glint replacement. Internal. */
#ifndef MARSCHNER_AZIMUTHAL_H
#define MARSCHNER_AZIMUTHAL_H

#include <math.h>

#include "attenuation.h"
#include "exit_angle.h"
#include "exit_ellipse.h"

/* sqrt(eps): a double root's rounding, in dphi/dgamma of order 1; the bare TRT
 * lobe's slope floor. */
#define BARE_SLOPE_FLOOR 1.4901161193847656e-08

/* The glint parameters, precomputed per model. */
typedef struct glint_params {
    int on;             /* the GLINTS feature: 0 gives the bare TRT lobe, unsuppressed */
    double scale;       /* k_G */
    double width;       /* w_c */
    double inv_two_var; /* 1 / (2 w_c^2) */
    double norm;        /* g(w_c; 0) = 1 / (w_c sqrt(2 pi)) */
    double fade;        /* d_eta' */
    double limit;       /* dh_M */
    int conserve;       /* MARSCHNER_GLINT_CONSERVE: the glint adds back the removed power */
    double inv_two_erf; /* 1 / (2 erf(pi / (sqrt 2 w_c))): a wrapped g(w_c) integrates to erf */
} glint_params;

void glint_params_init(glint_params *g, int on, double scale, double width, double fade,
                       double limit, int conserve);

/* The glint's strength t of the TRT map m (1 with a caustic, fading to 0 past
 * eta' = 2; 0 with glints off) and, in *one_minus_t, 1 - t formed exactly. */
double glint_strength(const exit_map *m, const glint_params *g, double *one_minus_t);

/* The glint's extent dh in h: min(dh_M, 2 sqrt(2 w_c / |d2phi/dh2(h_c)|)). */
double glint_extent(const exit_map *m, const glint_params *g);

/* N_R(phi): exact, gamma_i = -phi/2; given gap = pi - |phi|, which keeps its
 * accuracy where N_R vanishes. */
double azimuthal_r(const refraction *r, double gap);

/* Derivatives of N_p per channel beside its value, for the gradient (gradient.c). */
typedef struct azimuthal_derivatives {
    double sigma_a[3];     /* dN_p,c / d sigma_a,c: each path's A times -(its chord length) */
    double glint_scale[3]; /* dN_TRT,c / dk_G: the glint term at k_G = 1 (0 for TT) */
} azimuthal_derivatives;

/* The density in phi of h uniform on [-1, 1] through an exit map, one path's
 * term: (1/2) dh/dphi = cos gamma / (2 |dphi/dgamma|), the slope floored as the
 * bare lobe's. The sampler's azimuth (proposal.c); N_p without its attenuation. */
static inline double pushforward_term(double cos_gamma, double slope)
{
    return cos_gamma / (2.0 * fmax(fabs(slope), BARE_SLOPE_FLOOR));
}

/* N_TT(phi) per channel, from the TT map (p = 1) of the same refraction; d (or
 * NULL) receives its derivatives, bare (or NULL) the sum of pushforward_term over
 * the paths to phi. */
void azimuthal_tt(const exit_map *m, const refraction *r, double phi, const double sigma_a[3],
                  double out[3], azimuthal_derivatives *d, double *bare);

/* N_TRT(phi) per channel with the caustic replaced by glints (or, with g->on = 0,
 * the bare lobe), from the TRT map; d (or NULL) receives its derivatives, bare (or
 * NULL) the sum of pushforward_term over the paths to phi. With g->conserve the
 * glint's height is the power the suppression removes: `removed`, its value and
 * d/dsigma_a per channel from the model's table (power.h), or NULL to integrate it. */
void azimuthal_trt(const exit_map *m, const refraction *r, double phi, const double sigma_a[3],
                   const glint_params *g, const double *removed, double out[3],
                   azimuthal_derivatives *d, double *bare);

/* TRT's paths to one phi on a map: its roots, A(2, h) per channel and chord length
 * of each, found once so that several glint variants can weigh one root solve
 * (the cubic ellipse's power tables weigh the bare and the suppressed lobe). */
typedef struct trt_paths {
    int n;
    double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS];
    double a[EXIT_MAX_ROOTS][3], length[EXIT_MAX_ROOTS];
} trt_paths;

void trt_paths_find(const exit_map *m, const refraction *r, double phi,
                    const double sigma_a[3], trt_paths *p);

/* azimuthal_trt on paths trt_paths_find found for the same map, phi and sigma_a. */
void azimuthal_trt_paths(const exit_map *m, const refraction *r, double phi,
                         const double sigma_a[3], const trt_paths *p, const glint_params *g,
                         const double *removed, double out[3], azimuthal_derivatives *d,
                         double *bare);

/* The same for an elliptical fiber traced exactly (exit_ellipse.h), per
 * intercepted power: N_TT and N_TRT from their maps, the TRT's glints around each
 * caustic the map has (docs/model.md, "Elliptical fibers"). */
void azimuthal_ellipse_tt(const ellipse_map *m, double phi, const double sigma_a[3],
                          double out[3], azimuthal_derivatives *d);
void azimuthal_ellipse_trt(const ellipse_map *m, double phi, const double sigma_a[3],
                           const glint_params *g, double out[3], azimuthal_derivatives *d);

#endif /* MARSCHNER_AZIMUTHAL_H */

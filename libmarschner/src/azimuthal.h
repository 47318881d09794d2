/* The azimuthal scattering functions N_p (Marschner 2003, sections 4.2-4.3, with
 * the corrections of docs/model.md) and the TRT glint replacement. Internal. */
#ifndef MARSCHNER_AZIMUTHAL_H
#define MARSCHNER_AZIMUTHAL_H

#include <math.h>

#include "attenuation.h"
#include "exit_angle.h"
#include "exit_ellipse.h"
#include "numeric.h"
#include "simd/vmath.h"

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

/* The glint's strength t for a TRT map with (caustic 1) or without (0) a caustic
 * at x = 1/eta', and in *one_minus_t 1 - t formed exactly: 0 with glints off, 1
 * with a caustic, and past eta' = 2 fading out, t = 1 - smoothstep(2, 2 + d_eta',
 * eta'). eta' = 2 itself, the common limit, takes the caustic's branch (gamma_c =
 * 0). One form for the scalar path and the lanes (simd/), as selects. */
VM_INLINE double glint_fade(const glint_params *g, double caustic, double x,
                            double *one_minus_t)
{
    double s = (1.0 / x - 2.0) / g->fade;
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    double faded = s * s * (3.0 - 2.0 * s);
    double omt_on = caustic != 0.0 ? 0.0 : faded, t_on = caustic != 0.0 ? 1.0 : 1.0 - faded;
    *one_minus_t = g->on ? omt_on : 1.0;
    return g->on ? t_on : 0.0;
}

static inline double glint_strength(const exit_map *m, const glint_params *g,
                                    double *one_minus_t)
{
    return glint_fade(g, m->caustic ? 1.0 : 0.0, m->x, one_minus_t);
}

/* The glint's extent dh in h at the caustic's d2phi/dh2 (curvature, >= 0):
 * min(dh_M, 2 sqrt(2 w_c / |d2phi/dh2(h_c)|)). One form for the scalar path and the
 * lanes, as a select. */
VM_INLINE double glint_extent_at(const glint_params *g, double curvature)
{
    double dh_curved = 2.0 * sqrt(2.0 * g->width / curvature);
    return curvature * g->limit * g->limit > 8.0 * g->width ? dh_curved : g->limit;
}

static inline double glint_extent(const exit_map *m, const glint_params *g)
{
    return glint_extent_at(g, m->curvature);
}

/* S / |gamma - gamma_0| for one suppression factor S = 1 - g(w_c; d)/g(w_c; 0) of
 * the cubic's caustic at gamma_0, where d = O(gamma) - O(gamma_0) =
 * a3 (gamma - gamma_0)^2 (gamma + 2 gamma_0), dist = |gamma - gamma_0| and
 * far = gamma + 2 gamma_0. Near the caustic S ~ d^2, so S / dist ~ dist^3: formed
 * without dividing by the vanishing dist. Where d wraps the root is far from this
 * caustic (dist > 0.9), and the quotient is direct. Both forms from one expm1; one
 * form for the scalar path and the lanes. */
VM_INLINE double cubic_suppressed_over_distance(const glint_params *g, double a3, double dist,
                                                double far)
{
    double d = a3 * dist * dist * far;
    double x = d * d * g->inv_two_var;
    /* |d| <= |a3| (pi/2 + gamma_c)^2 (pi/2 + 2 gamma_c) < 28: five turns suffice. */
    double dw = wrap_five(d);
    int near = fabs(d) <= MARSCHNER_PI;
    double e = vm_expm1(near ? -x : -dw * dw * g->inv_two_var);
    double omx = x > 1e-300 ? -e / x : 1.0; /* (1 - exp(-x)) / x */
    double near_v = omx * a3 * a3 * dist * dist * dist * far * far * g->inv_two_var;
    return near ? near_v : -e / dist;
}

/* Past the caustics' merge (eta' > 2) the suppression of every root, S = (1 - t) +
 * t (1 - g(w_c; phi)/g(w_c; 0)), the first term passed in exactly so that S does
 * not round to 0 as t -> 1. */
VM_INLINE double glint_suppression_past(const glint_params *g, double t, double one_minus_t,
                                        double phi)
{
    return one_minus_t + t * -vm_expm1(-phi * phi * g->inv_two_var);
}

/* The caustics' Gaussians at phi relative to their peak, e+- = g(w_c; phi -+ phi_c) /
 * g(w_c; 0), each offset wrapped to (-pi, pi] (|phi -+ phi_c| <= 3 pi). */
VM_INLINE void glint_gaussians(const glint_params *g, double phi, double phi_c, double *e_p,
                               double *e_m)
{
    double dp = wrap_once(phi - phi_c), dm = wrap_once(phi + phi_c);
    *e_p = vm_exp(-dp * dp * g->inv_two_var);
    *e_m = vm_exp(-dm * dm * g->inv_two_var);
}

/* The glint's lobe over phi, g(w_c; phi - phi_c) + g(w_c; phi + phi_c), from e+-;
 * conserving, divided by 2 erf(pi / (sqrt 2 w_c)), so that over (-pi, pi] it
 * integrates to 1. */
VM_INLINE double glint_lobe(const glint_params *g, double e_p, double e_m)
{
    return g->norm * (e_p + e_m);
}

VM_INLINE double glint_conserved_lobe(const glint_params *g, double e_p, double e_m)
{
    return g->norm * g->inv_two_erf * (e_p + e_m);
}

/* The two suppressions 1 - g(w_c; phi -+ phi_c)/g(w_c; 0) of the caustics at
 * -+ phi_c, for the exact map's roots. */
VM_INLINE void glint_suppressions(const glint_params *g, double phi, double phi_c, double *sp,
                                  double *sm)
{
    double dp = wrap_once(phi - phi_c), dm = wrap_once(phi + phi_c);
    *sp = -vm_expm1(-dp * dp * g->inv_two_var);
    *sm = -vm_expm1(-dm * dm * g->inv_two_var);
}

/* A cubic TRT root's weight at a caustic, cos gamma S+ S- / (2 |dphi/dgamma|) with
 * dphi/dgamma = 3 a3 (gamma - gamma_c)(gamma + gamma_c): each S over its distance,
 * so that nothing divides by a vanishing slope. */
VM_INLINE double cubic_caustic_weight(const glint_params *g, double a3, double gamma_c,
                                      double gamma, double cos_g)
{
    double fp = cubic_suppressed_over_distance(g, a3, fabs(gamma - gamma_c), gamma + 2.0 * gamma_c);
    double fm = cubic_suppressed_over_distance(g, a3, fabs(gamma + gamma_c), gamma - 2.0 * gamma_c);
    return cos_g * fp * fm / (6.0 * fabs(a3));
}

/* The same on the exact map, from the slope: within rounding of a caustic the slope
 * is noise, and there the suppressed path's weight, of order |gamma - gamma_c|^3,
 * is 0 to double. */
VM_INLINE double exact_caustic_weight(double slope, double cos_g, double sp, double sm)
{
    double at = cos_g * sp * sm / (2.0 * slope);
    return slope <= 64.0 * 2.220446049250313e-16 ? 0.0 : at;
}

/* One TRT root's weight at gamma (cos_g its cosine), slope = |dphi/dgamma| there,
 * as selects. Glints off, the bare lobe cos gamma / (2 |dphi/dgamma|), infinite at
 * a caustic: a root there is double, found only to about sqrt(eps), so the slope is
 * floored at that level and the peak stays finite, at the height double can
 * resolve. Past the merge (caustic 0, eta' > 2: phi_c = 0), cos gamma S^2 /
 * (2 |dphi/dgamma|) with S from glint_suppression_past and the slope bounded below
 * by past_floor (0 for the cubic, whose |dphi/dgamma| >= |a1| > 0; 2 - 4x for the
 * exact map), which guards it where rounding near eta' = 2 would take it to 0. At a
 * caustic, at (cubic_caustic_weight, exact_caustic_weight). One form for the scalar
 * path and the lanes. */
VM_INLINE double trt_root_weight(const glint_params *g, double caustic, double slope,
                                 double past_floor, double cos_g, double s_past, double at)
{
    double bare = cos_g / (2.0 * (slope > BARE_SLOPE_FLOOR ? slope : BARE_SLOPE_FLOOR));
    double past = cos_g * s_past * s_past / (2.0 * (slope > past_floor ? slope : past_floor));
    double w_on = caustic != 0.0 ? at : past;
    return g->on ? w_on : bare;
}

/* N_R(phi): exact, gamma_i = -phi/2; given gap = pi - |phi|, which keeps its
 * accuracy where N_R vanishes. phi = -2 gamma_i, |dphi/dh| = 2 / cos gamma_i:
 * N_R = F cos(phi/2) / 4, with cos(phi/2) = sin((pi - |phi|)/2). From refraction's
 * fields (attenuation_terms), one form for the scalar path and the lanes. */
VM_INLINE double azimuthal_r_terms(double x, double eta_pp, double one_minus_x2,
                                   double eta2_minus_1, double gap)
{
    double cos_gi = vm_sin(0.5 * gap);
    double f, tf;
    fresnel_terms(x, eta_pp, one_minus_x2, eta2_minus_1, cos_gi,
                  cos_gamma_t_terms(x, one_minus_x2, cos_gi), &f, &tf);
    return 0.25 * f * cos_gi;
}

static inline double azimuthal_r(const refraction *r, double gap)
{
    return azimuthal_r_terms(r->inv_eta_prime, r->eta_pp, r->one_minus_x2, r->eta2_minus_1, gap);
}

/* Derivatives of N_p per channel beside its value, for the gradient (gradient.c). */
typedef struct azimuthal_derivatives {
    double sigma_a[3];     /* dN_p,c / d sigma_a,c: each path's A times -(its chord length) */
    double glint_scale[3]; /* dN_TRT,c / dk_G: the glint term at k_G = 1 (0 for TT) */
} azimuthal_derivatives;

/* The density in phi of h uniform on [-1, 1] through an exit map, one path's
 * term: (1/2) dh/dphi = cos gamma / (2 |dphi/dgamma|), the slope floored as the
 * bare lobe's. The sampler's azimuth (proposal.c); N_p without its attenuation. */
VM_INLINE double pushforward_term(double cos_gamma, double slope)
{
    double s = fabs(slope); /* a select, not fmax, so that the lanes vectorise it */
    return cos_gamma / (2.0 * (s > BARE_SLOPE_FLOOR ? s : BARE_SLOPE_FLOOR));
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

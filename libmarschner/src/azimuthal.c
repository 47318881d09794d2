/* N_p from an exit-angle map, and the TRT glints (docs/model.md). */
#include <float.h>
#include <math.h>
#include <stddef.h>

#include "azimuthal.h"
#include "numeric.h"
#include "power.h"

void glint_params_init(glint_params *g, int on, double scale, double width, double fade,
                       double limit, int conserve)
{
    g->on = on;
    g->scale = on ? scale : 0.0;
    g->width = width;
    g->inv_two_var = 0.5 / (width * width);
    g->norm = MARSCHNER_INV_SQRT_TWO_PI / width;
    g->fade = fade;
    g->limit = limit;
    g->conserve = conserve;
    g->inv_two_erf = 0.5 / erf(MARSCHNER_PI / (1.41421356237309504880 * width));
}

double glint_strength(const exit_map *m, const glint_params *g, double *one_minus_t)
{
    /* Past eta' = 2 the glint fades out: t = 1 - smoothstep(2, 2 + d_eta', eta').
     * eta' = 2 itself is the common limit of both branches and takes the caustic
     * one, with gamma_c = 0. */
    if (!g->on) {
        *one_minus_t = 1.0;
        return 0.0;
    }
    if (m->caustic) {
        *one_minus_t = 0.0;
        return 1.0;
    }
    double s = clamp01((1.0 / m->x - 2.0) / g->fade);
    *one_minus_t = s * s * (3.0 - 2.0 * s);
    return 1.0 - *one_minus_t;
}

double glint_extent(const exit_map *m, const glint_params *g)
{
    /* dh = min(dh_M, 2 sqrt(2 w_c / |d2phi/dh2(h_c)|)) */
    if (m->curvature * g->limit * g->limit > 8.0 * g->width)
        return 2.0 * sqrt(2.0 * g->width / m->curvature);
    return g->limit;
}

double azimuthal_r(const refraction *r, double gap)
{
    /* phi = -2 gamma_i, |dphi/dh| = 2 / cos gamma_i: N_R = F cos(phi/2) / 4, with
     * cos(phi/2) = sin((pi - |phi|)/2). */
    double cos_gi = sin(0.5 * gap);
    double f, tf;
    fresnel(r, cos_gi, refraction_cos_gamma_t(r, cos_gi), &f, &tf);
    return 0.25 * f * cos_gi;
}

/* A(p, h) per channel for the path at gamma_i (cos_gi its cosine) into a, and its
 * total chord length L = p 2 cos gamma_t / cos theta_t returned: A = surface
 * exp(-sigma_a L), so dA/dsigma_a = -L A. */
static double path_attenuation(const refraction *r, int p, double cos_gi,
                               const double sigma_a[3], double a[3])
{
    double cos_gt = refraction_cos_gamma_t(r, cos_gi);
    attenuation_internal(r, p, cos_gi, cos_gt, sigma_a, a);
    return (double)p * 2.0 * cos_gt / r->cos_theta_t;
}

/* Adds weight * A per channel to out, and to d_sigma (or NULL) its derivative. */
static void add_weighted(double weight, const double a[3], double length, double out[3],
                         double d_sigma[3])
{
    for (int c = 0; c < 3; ++c) out[c] += weight * a[c];
    if (d_sigma)
        for (int c = 0; c < 3; ++c) d_sigma[c] -= length * weight * a[c];
}

/* Adds weight * A(p, h) for the path at gamma_i, and its derivative to d_sigma. */
static void add_path(const refraction *r, int p, double cos_gi, double weight,
                     const double sigma_a[3], double out[3], double d_sigma[3])
{
    double a[3], length = path_attenuation(r, p, cos_gi, sigma_a, a);
    add_weighted(weight, a, length, out, d_sigma);
}

static void derivatives_clear(azimuthal_derivatives *d)
{
    if (!d) return;
    for (int c = 0; c < 3; ++c) d->sigma_a[c] = d->glint_scale[c] = 0.0;
}

void azimuthal_tt(const exit_map *m, const refraction *r, double phi, const double sigma_a[3],
                  double out[3], azimuthal_derivatives *d, double *bare)
{
    double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS], sum = 0.0;
    int n = exit_map_roots(m, phi, roots, cos_roots);
    out[0] = out[1] = out[2] = 0.0;
    derivatives_clear(d);
    for (int j = 0; j < n; ++j) {
        /* |dphi/dgamma| >= 2 - 2/eta' > 0 (exact) or >= |a1| > 0 (cubic, with
         * eta' > 2/sqrt(3)): TT never meets a caustic. */
        double slope = exit_map_slope(m, roots[j], cos_roots[j]);
        double w = cos_roots[j] / (2.0 * fabs(slope));
        add_path(r, 1, cos_roots[j], w, sigma_a, out, d ? d->sigma_a : NULL);
        if (bare) sum += pushforward_term(cos_roots[j], slope);
    }
    if (bare) *bare = sum;
}

/* S / |gamma - gamma_0| for one suppression factor S = 1 - g(w_c; d)/g(w_c; 0) of
 * the cubic's caustic at gamma_0, where d = O(gamma) - O(gamma_0) =
 * a3 (gamma - gamma_0)^2 (gamma + 2 gamma_0), dist = |gamma - gamma_0| and
 * far = gamma + 2 gamma_0. Near the caustic S ~ d^2, so S / dist ~ dist^3: formed
 * without dividing by the vanishing dist. */
static double suppressed_over_distance(const glint_params *g, double a3, double dist,
                                       double far)
{
    double d = a3 * dist * dist * far;
    if (fabs(d) <= MARSCHNER_PI) {
        double x = d * d * g->inv_two_var;
        return one_minus_exp_over(x) * a3 * a3 * dist * dist * dist * far * far *
               g->inv_two_var;
    }
    /* d wraps: the root is far from this caustic (dist > 0.9), divide directly. */
    double dw = wrap_angle(d);
    return -expm1(-dw * dw * g->inv_two_var) / dist;
}

/* cos gamma S+ S- / (2 |dphi/dgamma|) for a TRT path at gamma, S+- the glint
 * suppressions (1 - t g(w_c; phi -+ phi_c)/g(w_c; 0)). */
static double trt_weight(const exit_map *m, const glint_params *g, double t, double one_minus_t,
                         double phi, double gamma, double cos_gi)
{
    if (!g->on) {
        /* The bare lobe: cos gamma / (2 |dphi/dgamma|), infinite at a caustic. A root
         * there is double, found only to about sqrt(eps), so the slope is floored
         * at that level: the peak stays finite, at the height double can resolve. */
        double slope = fabs(exit_map_slope(m, gamma, cos_gi));
        return cos_gi / (2.0 * fmax(slope, BARE_SLOPE_FLOOR));
    }
    if (!m->caustic) {
        /* eta' > 2: phi_c = 0 and |dphi/dgamma| >= |a1| > 0 (cubic) or >= 2 - 4x > 0
         * (exact, x = 1/eta' < 1/2): the bound guards the slope where rounding
         * near eta' = 2 would take it to 0. S = (1 - t) + t (1 - g/g0), the first
         * term passed in exactly, so S does not round to 0 as t -> 1. */
        double s = one_minus_t + t * -expm1(-phi * phi * g->inv_two_var);
        double slope = fabs(exit_map_slope(m, gamma, cos_gi));
        if (m->exact) slope = fmax(slope, 2.0 - 4.0 * m->x);
        return cos_gi * s * s / (2.0 * slope);
    }
    if (!m->exact) {
        /* The cubic: dphi/dgamma = 3 a3 (gamma - gamma_c)(gamma + gamma_c). */
        double gc = m->gamma_c;
        double fp = suppressed_over_distance(g, m->a3, fabs(gamma - gc), gamma + 2.0 * gc);
        double fm = suppressed_over_distance(g, m->a3, fabs(gamma + gc), gamma - 2.0 * gc);
        return cos_gi * fp * fm / (6.0 * fabs(m->a3));
    }
    /* Exact Snell: within rounding of a caustic the slope is noise, and there the
     * suppressed path's weight, of order |gamma - gamma_c|^3, is 0 to double. */
    double slope = fabs(exit_map_slope(m, gamma, cos_gi));
    if (slope <= 64.0 * DBL_EPSILON) return 0.0;
    double dp = wrap_angle(phi - m->phi_c), dm = wrap_angle(phi + m->phi_c);
    double sp = -expm1(-dp * dp * g->inv_two_var), sm = -expm1(-dm * dm * g->inv_two_var);
    return cos_gi * sp * sm / (2.0 * slope);
}

/* The conserving glint: removed_c (g(w_c; phi - phi_c) + g(w_c; phi + phi_c)) /
 * (2 erf(pi / (sqrt 2 w_c))), which integrates over (-pi, pi] to removed_c, the
 * power the suppression took from the bare lobe; k_G does not enter. `table` holds
 * removed_c and its d/dsigma_a (power_table_eval), or is NULL: then integrated. */
static void conserved_glint(const exit_map *m, const refraction *r, double phi,
                            const double sigma_a[3], const glint_params *g, double t,
                            const double *table, double out[3], azimuthal_derivatives *d)
{
    double removed[3], d_removed[3];
    if (table) {
        for (int c = 0; c < 3; ++c) removed[c] = table[c], d_removed[c] = table[3 + c];
    } else {
        power_trt_removed(power_rule(POWER_NODES), m, r, g, t, sigma_a, removed,
                          d ? d_removed : NULL);
    }
    double dp = wrap_angle(phi - m->phi_c), dm = wrap_angle(phi + m->phi_c);
    double lobe = g->norm * g->inv_two_erf *
                  (exp(-dp * dp * g->inv_two_var) + exp(-dm * dm * g->inv_two_var));
    for (int c = 0; c < 3; ++c) {
        out[c] += removed[c] * lobe;
        if (d) d->sigma_a[c] += d_removed[c] * lobe; /* d->glint_scale stays 0 */
    }
}

void trt_paths_find(const exit_map *m, const refraction *r, double phi,
                    const double sigma_a[3], trt_paths *p)
{
    p->n = exit_map_roots(m, phi, p->roots, p->cos_roots);
    for (int j = 0; j < p->n; ++j)
        p->length[j] = path_attenuation(r, 2, p->cos_roots[j], sigma_a, p->a[j]);
}

void azimuthal_trt(const exit_map *m, const refraction *r, double phi, const double sigma_a[3],
                   const glint_params *g, const double *removed, double out[3],
                   azimuthal_derivatives *d, double *bare)
{
    trt_paths paths;
    trt_paths_find(m, r, phi, sigma_a, &paths);
    azimuthal_trt_paths(m, r, phi, sigma_a, &paths, g, removed, out, d, bare);
}

void azimuthal_trt_paths(const exit_map *m, const refraction *r, double phi,
                         const double sigma_a[3], const trt_paths *p, const glint_params *g,
                         const double *removed, double out[3], azimuthal_derivatives *d,
                         double *bare)
{
    out[0] = out[1] = out[2] = 0.0;
    derivatives_clear(d);
    double one_minus_t, t = glint_strength(m, g, &one_minus_t);
    for (int j = 0; j < p->n; ++j) {
        double w = trt_weight(m, g, t, one_minus_t, phi, p->roots[j], p->cos_roots[j]);
        add_weighted(w, p->a[j], p->length[j], out, d ? d->sigma_a : NULL);
    }
    if (bare) {
        double sum = 0.0;
        for (int j = 0; j < p->n; ++j)
            sum += pushforward_term(p->cos_roots[j],
                                    exit_map_slope(m, p->roots[j], p->cos_roots[j]));
        *bare = sum;
    }

    if (t > 0.0 && g->conserve) {
        conserved_glint(m, r, phi, sigma_a, g, t, removed, out, d);
        return;
    }
    /* The glint is linear in k_G: with derivatives wanted it is formed at k_G = 0 too. */
    if (t > 0.0 && (g->scale > 0.0 || d)) {
        /* The glint: t k_G A(2, h_c) dh (g(w_c; phi - phi_c) + g(w_c; phi + phi_c))
         * with dh = min(dh_M, 2 sqrt(2 w_c / |d2phi/dh2(h_c)|)). */
        double dh = glint_extent(m, g);
        double dp = wrap_angle(phi - m->phi_c), dm = wrap_angle(phi + m->phi_c);
        double lobe = g->norm * (exp(-dp * dp * g->inv_two_var) + exp(-dm * dm * g->inv_two_var));
        add_path(r, 2, m->cos_gamma_c, t * g->scale * dh * lobe, sigma_a, out,
                 d ? d->sigma_a : NULL);
        if (d) {
            double unit[3] = {0.0, 0.0, 0.0};
            add_path(r, 2, m->cos_gamma_c, t * dh * lobe, sigma_a, unit, NULL);
            for (int c = 0; c < 3; ++c) d->glint_scale[c] = unit[c];
        }
    }
}

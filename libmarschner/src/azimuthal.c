/* N_p from an exit-angle map, and the TRT glints (docs/model.md). */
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

/* cos gamma S+ S- / (2 |dphi/dgamma|) for a TRT path at gamma, S+- the glint
 * suppressions (1 - t g(w_c; phi -+ phi_c)/g(w_c; 0)): trt_root_weight, with only
 * the suppression the map's case needs formed. */
static double trt_weight(const exit_map *m, const glint_params *g, double t, double one_minus_t,
                         double phi, double gamma, double cos_gi)
{
    double slope = fabs(exit_map_slope(m, gamma, cos_gi));
    double s_past = 0.0, at = 0.0;
    if (g->on && !m->caustic) s_past = glint_suppression_past(g, t, one_minus_t, phi);
    if (g->on && m->caustic && !m->exact)
        at = cubic_caustic_weight(g, m->a3, m->gamma_c, gamma, cos_gi);
    if (g->on && m->caustic && m->exact) {
        double sp, sm;
        glint_suppressions(g, phi, m->phi_c, &sp, &sm);
        at = exact_caustic_weight(slope, cos_gi, sp, sm);
    }
    return trt_root_weight(g, m->caustic ? 1.0 : 0.0, slope, m->exact ? 2.0 - 4.0 * m->x : 0.0,
                           cos_gi, s_past, at);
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
    double e_p, e_m;
    glint_gaussians(g, phi, m->phi_c, &e_p, &e_m);
    double lobe = glint_conserved_lobe(g, e_p, e_m);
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
        double e_p, e_m;
        glint_gaussians(g, phi, m->phi_c, &e_p, &e_m);
        double lobe = glint_lobe(g, e_p, e_m);
        add_path(r, 2, m->cos_gamma_c, t * g->scale * dh * lobe, sigma_a, out,
                 d ? d->sigma_a : NULL);
        if (d) {
            double unit[3] = {0.0, 0.0, 0.0};
            add_path(r, 2, m->cos_gamma_c, t * dh * lobe, sigma_a, unit, NULL);
            for (int c = 0; c < 3; ++c) d->glint_scale[c] = unit[c];
        }
    }
}

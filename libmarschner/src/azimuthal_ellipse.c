/* N_TT and N_TRT of an elliptical fiber from its exact 2D trace, and the TRT
 * glints around each caustic of that trace (docs/model.md, "Elliptical fibers").
 * The weights are the circle's with gamma_i -> s: cos s / (2 |dphi/ds|). */
#include <float.h>
#include <math.h>
#include <stddef.h>

#include "azimuthal.h"
#include "numeric.h"
#include "power.h"

/* Adds weight * A to out per channel, A = surface exp(-sigma_a L), L the path's
 * 3D length; and -L weight A to d_sigma (or NULL). */
static void add_ellipse_path(const ellipse_map *m, const ellipse_path *path, double weight,
                             const double sigma_a[3], double out[3], double d_sigma[3])
{
    double length = path->length / m->r->cos_theta_t;
    for (int c = 0; c < 3; ++c) {
        /* A path of no length (a caustic at the grazing edge, eta near 1) absorbs
         * nothing, whatever sigma_a: the limit as sigma_a -> inf of 0 is 0, where
         * inf * 0 would be NaN. */
        double tau = length > 0.0 ? sigma_a[c] * length : 0.0;
        double a = path->surface * exp(-tau);
        out[c] += weight * a;
        if (d_sigma) d_sigma[c] -= length * weight * a;
    }
}

static void clear(double out[3], azimuthal_derivatives *d)
{
    out[0] = out[1] = out[2] = 0.0;
    if (d)
        for (int c = 0; c < 3; ++c) d->sigma_a[c] = d->glint_scale[c] = 0.0;
}

void azimuthal_ellipse_tt(const ellipse_map *m, double phi, const double sigma_a[3],
                          double out[3], azimuthal_derivatives *d)
{
    ellipse_path paths[ELLIPSE_MAX_ROOTS];
    double s[ELLIPSE_MAX_ROOTS];
    int n = ellipse_map_roots(m, phi, paths, s);
    clear(out, d);
    for (int j = 0; j < n; ++j) {
        /* A turning point of TT (none at a >= 0.72) would be a double root: floored
         * as the bare TRT lobe's. */
        double w = paths[j].cos_s / (2.0 * fmax(fabs(paths[j].slope), BARE_SLOPE_FLOOR));
        add_ellipse_path(m, &paths[j], w, sigma_a, out, d ? d->sigma_a : NULL);
    }
}

/* Where the glints sit: each caustic of the map at full strength; with none left
 * (the pair has merged, as the circle's past eta' = 2) two coincident lobes at the
 * map's flattest point, faded as the circle is by the index eta'_e the circle
 * would need for that least slope, |dphi/dh| = 2 - 4/eta'_e. */
typedef struct glint_set {
    int n;
    double t, one_minus_t;
    double phi[ELLIPSE_MAX_CAUSTICS], s[ELLIPSE_MAX_CAUSTICS], curvature[ELLIPSE_MAX_CAUSTICS];
} glint_set;

static void glint_set_init(const ellipse_map *m, const glint_params *g, glint_set *set)
{
    set->n = 0;
    set->t = 0.0;
    set->one_minus_t = 1.0;
    if (!g->on) return;
    if (m->n_caustics > 0) {
        set->n = m->n_caustics;
        set->t = 1.0;
        set->one_minus_t = 0.0;
        for (int k = 0; k < set->n; ++k) {
            set->phi[k] = m->caustic[k].phi;
            set->s[k] = m->caustic[k].s;
            set->curvature[k] = m->caustic[k].curvature;
        }
        return;
    }
    ellipse_path flat;
    ellipse_trace(m, m->min_slope_s, &flat);
    double slope = fabs(flat.slope) / flat.cos_s; /* dphi / d(h/R) */
    if (!flat.ok || slope >= 2.0) return;
    double eta_e = 4.0 / (2.0 - slope);
    double x = clamp01((eta_e - 2.0) / g->fade);
    set->one_minus_t = x * x * (3.0 - 2.0 * x);
    set->t = 1.0 - set->one_minus_t;
    set->n = 2;
    for (int k = 0; k < 2; ++k) {
        set->phi[k] = flat.phi;
        set->s[k] = m->min_slope_s;
        set->curvature[k] = 0.0; /* dh = dh_M, as the circle's past eta' = 2 */
    }
}

/* The suppression S = prod over glints of (1 - t g(w_c; phi - phi_c)/g(w_c; 0)),
 * each factor (1 - t) + t (1 - g/g0) with 1 - t passed in exactly. */
static double suppression(const glint_set *set, const glint_params *g, double phi)
{
    double s = 1.0;
    for (int k = 0; k < set->n; ++k) {
        double dp = wrap_angle(phi - set->phi[k]);
        s *= set->one_minus_t + set->t * -expm1(-dp * dp * g->inv_two_var);
    }
    return s;
}

/* The power the suppression takes from the bare lobe, per channel (CONSERVE):
 * removed_c = int A_c (1 - S(phi(s))) cos s / 2 ds over the lit side, a 6-point
 * Gauss-Legendre rule on each cell of the map's grid (the integrand is smooth but
 * where a path stops leaving, inside a cell). d_removed (or NULL) gets
 * d removed_c / d sigma_a,c. */
static void removed_power(const ellipse_map *m, const glint_set *set, const glint_params *g,
                          const double sigma_a[3], double removed[3], double d_removed[3])
{
    const gauss_rule *rule = power_rule(6);
    for (int c = 0; c < 3; ++c) {
        removed[c] = 0.0;
        if (d_removed) d_removed[c] = 0.0;
    }
    for (int j = 0; j + 1 < m->n; ++j) {
        double mid = 0.5 * (m->s[j] + m->s[j + 1]), half = 0.5 * (m->s[j + 1] - m->s[j]);
        for (int k = 0; k < 2 * rule->half; ++k) {
            double x = k < rule->half ? rule->x[k] : -rule->x[k - rule->half];
            double w = rule->w[k < rule->half ? k : k - rule->half];
            ellipse_path path;
            ellipse_trace(m, mid + half * x, &path);
            if (!path.ok) continue;
            double weight = half * w * 0.5 * path.cos_s * (1.0 - suppression(set, g, path.phi));
            add_ellipse_path(m, &path, weight, sigma_a, removed, d_removed);
        }
    }
}

void azimuthal_ellipse_trt(const ellipse_map *m, double phi, const double sigma_a[3],
                           const glint_params *g, double out[3], azimuthal_derivatives *d)
{
    ellipse_path paths[ELLIPSE_MAX_ROOTS];
    double s[ELLIPSE_MAX_ROOTS];
    int n = ellipse_map_roots(m, phi, paths, s);
    clear(out, d);
    glint_set set;
    glint_set_init(m, g, &set);
    for (int j = 0; j < n; ++j) {
        double slope = fabs(paths[j].slope), w;
        if (!g->on) {
            w = paths[j].cos_s / (2.0 * fmax(slope, BARE_SLOPE_FLOOR));
        } else {
            /* Within rounding of a caustic the slope is noise, and the suppressed
             * weight, of order |s - s_c|^3, is 0 to double. */
            if (slope <= 64.0 * DBL_EPSILON) continue;
            w = paths[j].cos_s * suppression(&set, g, phi) / (2.0 * slope);
        }
        add_ellipse_path(m, &paths[j], w, sigma_a, out, d ? d->sigma_a : NULL);
    }
    if (set.t > 0.0 && g->conserve) {
        /* The glints share the removed power: removed_c sum_k g(w_c; phi - phi_k) /
         * (n erf(pi / (sqrt 2 w_c))), each wrapped g integrating to erf. */
        double removed[3], d_removed[3], lobe = 0.0;
        removed_power(m, &set, g, sigma_a, removed, d ? d_removed : NULL);
        for (int k = 0; k < set.n; ++k) {
            double dp = wrap_angle(phi - set.phi[k]);
            lobe += g->norm * exp(-dp * dp * g->inv_two_var);
        }
        lobe *= 2.0 * g->inv_two_erf / set.n;
        for (int c = 0; c < 3; ++c) {
            out[c] += removed[c] * lobe;
            if (d) d->sigma_a[c] += d_removed[c] * lobe; /* d->glint_scale stays 0 */
        }
        return;
    }
    if (!(set.t > 0.0) || !(g->scale > 0.0 || d)) return;
    /* Each glint: t k_G A(h_c) dh g(w_c; phi - phi_c), with
     * dh = min(dh_M, 2 sqrt(2 w_c / |d2phi/dh2|)) in the normalised offset. */
    for (int k = 0; k < set.n; ++k) {
        double dh = g->limit, curv = set.curvature[k];
        if (curv * g->limit * g->limit > 8.0 * g->width) dh = 2.0 * sqrt(2.0 * g->width / curv);
        double dp = wrap_angle(phi - set.phi[k]);
        double lobe = set.t * dh * g->norm * exp(-dp * dp * g->inv_two_var);
        ellipse_path at;
        ellipse_trace(m, set.s[k], &at);
        if (!at.ok) continue;
        add_ellipse_path(m, &at, g->scale * lobe, sigma_a, out, d ? d->sigma_a : NULL);
        if (d) add_ellipse_path(m, &at, lobe, sigma_a, d->glint_scale, NULL);
    }
}

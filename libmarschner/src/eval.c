/* Evaluation: S = sum_p M_p(theta_h) N_p(phi) / cos^2(theta_d) (or d'Eon's
 * 2 sum_p M_p(theta_i, theta_r) N_p(phi) / cos theta_r) from angles; from vectors
 * in a fiber frame in eval_dirs.c. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "marschner/eval.h"
#include "angles.h"
#include "eval_internal.h"
#include "exit_cubic_map.h"
#include "frame.h"
#include "kajiya_kay.h"
#include "model_internal.h"
#include "numeric.h"
#include "power.h"

/* The Kajiya-Kay baseline: S = K_d + K_s sin^p(T, H) (eval.h). */
static void eval_kajiya_kay(const marschner_model_t *m, double theta_i, double theta_r,
                            azimuth az, double *rgb, double *lobes)
{
    double spec = kajiya_kay_specular(theta_i, theta_r, az.gap, 0.5 * m->params.kk_exponent);
    for (int c = 0; c < 3; ++c) {
        double s = m->params.kk_specular[c] * spec, d = m->params.kk_diffuse[c];
        rgb[c] = s + d;
        if (lobes) {
            lobes[3 * MARSCHNER_LOBE_R + c] = s;
            lobes[3 * MARSCHNER_LOBE_TT + c] = d;
            lobes[3 * MARSCHNER_LOBE_TRT + c] = 0.0;
        }
    }
}

/* N_TRT of a circular fiber, or of an elliptical one in the cubic: its exit angles
 * from the paper's eta*(phi_h), phi_h = (phi_i + phi_r) / 2 = pi_r + phi / 2 from v,
 * the major axis (pi_r the beam's azimuth: the light, or the eye with d'Eon's lobe,
 * phi the relative azimuth from it). The formula measures its angle from the minor
 * axis, so it takes phi_h - pi/2: 1 - cos(2 phi_h - pi) = 2 cos^2 phi_h, and light
 * along the major axis meets the tight end of the ellipse, eta*_2. Its Fresnel factors
 * and chords stay eta's (r): eta* places the caustics, it is not the fiber's index.
 * trt_lobe_map makes the map at phi; trt_lobe evaluates the lobe on it. */
/* eta*(phi_h) - 1 (model.c's eta_star_b_min and eta_star_b_span); cos^2 phi_h has
 * period pi, so any wrap of phi = 2 (phi_h - pi_r) gives the same. */
static double eta_star_minus_1_at(const marschner_model_t *m, double phi_h)
{
    double ch = cos(phi_h);
    return (m->params.eta - 1.0) * (m->eta_star_b_min + 2.0 * ch * ch * m->eta_star_b_span);
}

static void trt_lobe_map(const marschner_model_t *m, const refraction *r, double pi_r,
                         double sin_n, double cos_n, double phi, exit_map *map)
{
    const refraction *r_map = r;
    refraction r_star;
    if (m->elliptical) {
        double star_minus_1 = eta_star_minus_1_at(m, pi_r + 0.5 * phi);
        refraction_init(&r_star, 1.0 + star_minus_1, star_minus_1, sin_n, cos_n);
        r_map = &r_star;
    }
    exit_map_init(map, r_map, 2, m->exact);
}

/* g: the model's glints, or a variant of them (eval_trt_power_init). Unscaled: for an
 * ellipse eval_circle_or_eta_star gives it the traced ellipse's power. */
static void trt_lobe(const marschner_model_t *m, const refraction *r, const glint_params *g,
                     double pi_r, double sin_n, double cos_n, double phi, double out[3],
                     azimuthal_derivatives *dn, exit_map *map, double *bare)
{
    trt_lobe_map(m, r, pi_r, sin_n, cos_n, phi, map);
    /* CONSERVE's removed power from the model's table at the refraction angle */
    double removed[6], *table = NULL;
    if (g->on && g->conserve && m->removed_table) {
        power_view view = power_table_view(m->removed_table);
        power_values v = power_table_eval(&view, vm_atan_abs(sin_n, cos_n), cos_n, 1);
        for (int c = 0; c < 3; ++c) removed[c] = v.p[c], removed[3 + c] = v.d[c];
        table = removed;
    }
    azimuthal_trt(map, r, phi, m->sigma_a, g, table, out, dn, bare);
}

/* The conserving glint's shape of a map, (g(w_c; phi - phi_c) + g(w_c; phi + phi_c)) /
 * (2 erf(pi / (sqrt 2 w_c))) times the fade t: on a fixed map it integrates to t. */
static double glint_shape(const exit_map *map, const glint_params *g, double phi)
{
    double one_minus_t, t = glint_strength(map, g, &one_minus_t);
    if (!(t > 0.0)) return 0.0;
    double e_p, e_m;
    glint_gaussians(g, phi, map->phi_c, &e_p, &e_m);
    return t * glint_conserved_lobe(g, e_p, e_m);
}

/* A beam's cubic elliptical N_TRT over phi does not integrate to the power of its
 * own A(2, h): the map moves with phi_h along the integral (0.68 to 1.63 of the
 * traced ellipse's power). What it does carry is tabulated when the model is made,
 * over the traced ellipse's nodes (power.h), as integrals over h, where nothing is
 * singular: each h leaves at the phi that solves phi = Phi(h; eta*(pi_r + phi/2))
 * (mod 2 pi), and N's sum over the paths to phi integrates to
 *     int N dphi = (1/2) int A(2, h) S(phi(h)) / |1 - (d Phi / d eta*) (d eta* / d phi)| dh,
 * S the glint suppression at phi(h) (1 for the bare lobe), since dphi/dh along the
 * paths is dPhi/dh over that denominator. That phi is bracketed on a grid of phi
 * before Newton's steps (trt_exit_azimuth), and the denominator's least value sets
 * the panels. The glint's shape (glint_shape) is smooth in phi and is integrated
 * there. Gauss-Legendre, 16 to 128 panels of 12 nodes each in gamma (h = sin gamma)
 * and in phi: deterministic nodes, so the tables are smooth in eta and a (the
 * gradient's differences). From them the conserving glint's height is what the
 * suppression removed at that beam, so that with CONSERVE the lobe keeps the bare
 * lobe's power. */

/* eta*(phi_h) - 1 as trt_lobe takes it, and its derivative in phi = 2 (phi_h - pi_r). */
static double eta_star_minus_1(const marschner_model_t *m, double phi_h, double *d_dphi)
{
    *d_dphi = -(m->params.eta - 1.0) * m->eta_star_b_span * sin(2.0 * phi_h);
    return eta_star_minus_1_at(m, phi_h);
}

/* The cubic TRT map's a1, a3 (Phi = exit_cubic_odd + 2 pi) at eta*. */
static void cubic_trt_coefficients(double star_minus_1, double sin_n, double cos_n,
                                   refraction *rs, double *a1, double *a3)
{
    double o_end;
    refraction_init(rs, 1.0 + star_minus_1, star_minus_1, sin_n, cos_n);
    exit_cubic_terms(2, rs->inv_eta_prime, rs->cos_c, rs->c, rs->c_minus_pi6, a1, a3, &o_end);
}

/* The cubic TRT map's exit azimuth Phi(gamma; eta*) and d Phi / d eta* (through c),
 * and the map into *map; map NULL (the root solves): the azimuth alone, the same bits
 * without the caustic's terms. */
static double cubic_trt_phi(double star_minus_1, double sin_n, double cos_n, double gamma,
                            double *d_deta, exit_map *map)
{
    refraction rs;
    double a1, a3;
    if (map) {
        refraction_init(&rs, 1.0 + star_minus_1, star_minus_1, sin_n, cos_n);
        exit_map_init(map, &rs, 2, 0);
        a1 = map->a1, a3 = map->a3;
    } else {
        cubic_trt_coefficients(star_minus_1, sin_n, cos_n, &rs, &a1, &a3);
    }
    /* dPhi/dc = (12/pi) gamma - (16/pi^3) gamma^3; c = asin(x), x = cos / sqrt(eta*^2 -
     * sin^2): dc / d eta* = -x eta* / ((eta*^2 - sin^2) sqrt(1 - x^2)) */
    double eta = 1.0 + star_minus_1, x = rs.inv_eta_prime;
    double q = eta * eta - sin_n * sin_n;
    double dc = -x * eta / (q * rs.cos_c);
    double pi3 = MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI;
    *d_deta = (12.0 / MARSCHNER_PI * gamma - 16.0 / pi3 * gamma * gamma * gamma) * dc;
    return exit_cubic_odd(a1, a3, gamma) + MARSCHNER_TWO_PI;
}

/* One node's beam: the cubic's coefficients at TRT_GRID + 1 phi over its period, from
 * which G(phi) = phi - Phi(gamma; eta*(pi_r + phi/2)) is formed for any gamma. G rises
 * by 2 pi over the period (eta* has period pi in phi_h), so it crosses the multiples
 * of 2 pi once where the exit azimuth of gamma is unique, and three or more times
 * where the map folds there. */
enum { TRT_GRID = 64 };
typedef struct trt_beam {
    const marschner_model_t *m;
    double pi_r, sin_n, cos_n;
    double a1[TRT_GRID + 1], a3[TRT_GRID + 1];
    int monotone; /* G rises over phi at every gamma (trt_cannot_fold) */
} trt_beam;

static double trt_grid_phi(int q) { return -MARSCHNER_PI + MARSCHNER_TWO_PI * q / TRT_GRID; }

static void trt_beam_init(trt_beam *b, const marschner_model_t *m, double pi_r, double sin_n,
                          double cos_n)
{
    b->m = m;
    b->pi_r = pi_r, b->sin_n = sin_n, b->cos_n = cos_n;
    b->monotone = 0;
    for (int q = 0; q <= TRT_GRID; ++q) {
        double unused;
        refraction rs;
        cubic_trt_coefficients(eta_star_minus_1(m, pi_r + 0.5 * trt_grid_phi(q), &unused),
                               sin_n, cos_n, &rs, &b->a1[q], &b->a3[q]);
    }
}

/* G(phi) - 2 pi level, from the map at phi itself, and its slope, the h integral's
 * denominator 1 - (d Phi / d eta*)(d eta* / d phi). */
static double trt_offset(const trt_beam *b, double gamma, double phi, double level,
                         double *slope)
{
    double de_dphi, dphi_de;
    double sm1 = eta_star_minus_1(b->m, b->pi_r + 0.5 * phi, &de_dphi);
    double g = phi - (cubic_trt_phi(sm1, b->sin_n, b->cos_n, gamma, &dphi_de, NULL) -
                      MARSCHNER_TWO_PI);
    *slope = 1.0 - dphi_de * de_dphi;
    return g - MARSCHNER_TWO_PI * level;
}

/* G / 2 pi at the grid's node q from its tabulated map, and its floor in *level. */
static double trt_grid_g(const trt_beam *b, int q, double gamma, int *level)
{
    double x = (trt_grid_phi(q) - exit_cubic_odd(b->a1[q], b->a3[q], gamma)) *
               (1.0 / MARSCHNER_TWO_PI);
    *level = (int)x; /* floor(x), |x| < 3 here */
    *level -= x < *level;
    return x;
}

/* The exit azimuth of the path entering at gamma, in (-pi, pi]: returns how many
 * times G crosses a multiple of 2 pi over the grid, and where it crosses exactly
 * once, the crossing into *phi, by Newton's steps kept inside the grid's bracket
 * (bisection where a step leaves it; Newton from a fixed start alone can settle
 * nowhere: at a = 0.84, theta 15 deg, pi_r 60 deg it gave the bare power 18 to 26 %
 * high). */
static int trt_exit_azimuth(const trt_beam *b, double gamma, double *phi)
{
    int crossings = 0, q_at = 0, level = 0, hi_level = 0;
    double x_at[2] = {0.0, 0.0}, prev = 0.0; /* G / 2 pi at the bracket's ends */
    int first = 0, last = 0;
    double x_lo = 0.0, x_hi = 0.0;
    if (b->monotone) {
        x_lo = trt_grid_g(b, 0, gamma, &first);
        x_hi = trt_grid_g(b, TRT_GRID, gamma, &last);
    }
    if (b->monotone && last == first + 1) {
        /* the grid's values rise: its one crossing by bisection, the bracket the scan
         * below would find */
        int lo = 0, hi = TRT_GRID;
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2, at;
            double x = trt_grid_g(b, mid, gamma, &at);
            if (at > first) hi = mid, x_hi = x;
            else lo = mid, x_lo = x;
        }
        crossings = 1, q_at = hi, hi_level = last, x_at[0] = x_lo, x_at[1] = x_hi;
    } else {
        for (int q = 0; q <= TRT_GRID; ++q) {
            int at;
            double x = trt_grid_g(b, q, gamma, &at);
            if (q > 0 && at != level) {
                crossings += abs(at - level);
                q_at = q;
                hi_level = at > level ? at : level;
                x_at[0] = prev, x_at[1] = x;
            }
            level = at;
            prev = x;
        }
    }
    if (crossings != 1) return crossings;
    double lo = trt_grid_phi(q_at - 1), hi = trt_grid_phi(q_at), slope;
    /* rising through the level: below it at lo, at or above it at hi; the start
     * interpolates the grid's values */
    double x = lo + (hi - lo) * (hi_level - x_at[0]) / (x_at[1] - x_at[0]);
    for (int it = 0; it < 100; ++it) {
        double f = trt_offset(b, gamma, x, hi_level, &slope);
        if (f < 0.0) lo = x;
        else hi = x;
        double next = x - f / slope;
        int newton = next > lo && next < hi;
        if (!newton) next = 0.5 * (lo + hi);
        double step = fabs(next - x);
        x = next;
        /* a Newton step of 2^-30 leaves an error near (G''/2G') times its square,
         * below an ulp where G rises (G' >= TRT_FOLD_MARGIN) */
        if (step <= (newton && b->monotone ? 0x1p-30 : 0x1p-50) * fmax(1.0, fabs(x)) ||
            !(hi - lo > 0x1p-52 * fmax(1.0, fabs(x))))
            break;
    }
    *phi = wrap_angle(x);
    return 1;
}

/* The powers over h at a beam, with 16 Gauss-Legendre panels or more. Returns the
 * least denominator 1 - (d Phi / d eta*)(d eta* / d phi) over the nodes, or -1 where
 * some gamma leaves towards more than one phi. */
static double trt_h_powers(const trt_beam *b, const refraction *r, int panels, double bare[3],
                           double d_bare[3], double supp[3], double d_supp[3], double *area)
{
    const marschner_model_t *m = b->m;
    double pi_r = b->pi_r, sin_n = b->sin_n, cos_n = b->cos_n, least = HUGE_VAL;
    static const double x12[6] = {0.98156063424671925069, 0.90411725637047485668,
                                  0.76990267419430468704, 0.5873179542866174473,
                                  0.36783149899818019375, 0.12523340851146891547};
    static const double w12[6] = {0.047175336386511827195, 0.10693932599531843096,
                                  0.16007832854334622633, 0.20316742672306592175,
                                  0.23349253653835480876, 0.249147045813402785};
    for (int c = 0; c < 3; ++c) bare[c] = d_bare[c] = supp[c] = d_supp[c] = 0.0;
    *area = 0.0;
    const glint_params *g = &m->glint;
    for (int k = 0; k < panels; ++k)
        for (int j = 0; j < 12; ++j) {
            double x = j < 6 ? -x12[j] : x12[11 - j], w = w12[j < 6 ? j : 11 - j];
            /* gamma in [-pi/2, pi/2], phi in (-pi, pi], the same panels */
            double half = 0.5 * MARSCHNER_PI / panels;
            double gamma = -MARSCHNER_HALF_PI + (2 * k + 1) * half + half * x;
            double phi_g = -MARSCHNER_PI + 2.0 * ((2 * k + 1) * half + half * x);
            /* The exit azimuth of h = sin gamma, where it is unique */
            double phi, de_dphi, dphi_de;
            if (trt_exit_azimuth(b, gamma, &phi) != 1) return -1.0;
            exit_map map;
            double sm1 = eta_star_minus_1(m, pi_r + 0.5 * phi, &de_dphi);
            cubic_trt_phi(sm1, sin_n, cos_n, gamma, &dphi_de, &map);
            double jac = 1.0 - dphi_de * de_dphi;
            least = fmin(least, jac);
            jac = fabs(jac);
            double cos_g = cos(gamma), a[3];
            double length = path_attenuation(r, 2, cos_g, m->sigma_a, a); /* two chords */
            double one_minus_t, t = glint_strength(&map, g, &one_minus_t);
            double e_p, e_m;
            glint_gaussians(g, phi, map.phi_c, &e_p, &e_m);
            double sp = 1.0 - t * e_p, sn = 1.0 - t * e_m;
            double weight = 0.5 * half * w * cos_g / jac; /* (1/2) dh, dh = cos gamma dgamma */
            for (int c = 0; c < 3; ++c) {
                bare[c] += weight * a[c];
                d_bare[c] -= weight * length * a[c];
                supp[c] += weight * a[c] * sp * sn;
                d_supp[c] -= weight * length * a[c] * sp * sn;
            }
            /* the glint's shape over phi, at the map phi itself sees */
            exit_map at_phi;
            double sm1_g = eta_star_minus_1(m, pi_r + 0.5 * phi_g, &de_dphi);
            cubic_trt_phi(sm1_g, sin_n, cos_n, 0.0, &dphi_de, &at_phi);
            *area += 2.0 * half * w * glint_shape(&at_phi, g, phi_g);
        }
    return least;
}

/* The same over phi, where the map folds over phi_h at some node (a below about
 * 0.835 for eta 1.55: some h then leave towards three phi and the h integral has
 * peaks at the folds). Over phi the bare lobe has an integrable 1 / sqrt peak at each
 * caustic, where two roots meet and the root count changes by 2 (the roots' curves
 * over (gamma, phi) can also close on themselves, adding two roots over a range of
 * phi as narrow as 0.013: at a = 0.76, theta 65 deg, pi_r 70 deg they carry 43 % of
 * the power). Bisection finds every change of the count between TRT_COUNT_STEPS
 * points of phi, and each piece between two changes is integrated in t,
 *     phi = c1 + (c2 - c1)(3 t^2 - 2 t^3),  dphi/dt = 6 (c2 - c1) t (1 - t),
 * whose 0 at either end cancels a 1 / sqrt peak there: adaptive Simpson to 1e-9 of
 * the power, at most TRT_PIECE_DEPTH levels below its panels, since a double root's
 * closed form is good to about sqrt(epsilon) and the integrand is noise within 1e-8
 * of phi of a caustic (over phi itself the peaks took every panel to its depth limit:
 * 1.2 to 2.4 s a model, and the power up to 8e-4 off). */
typedef struct trt_integrand {
    const marschner_model_t *m;
    const refraction *r;
    glint_params bare, suppressed;
    double pi_r, sin_n, cos_n;
} trt_integrand;

enum { TRT_VALUES = 13 }; /* bare, d bare, suppressed, d suppressed (3 each), shape */

/* The number of TRT roots at phi. */
static int trt_root_count(const trt_integrand *f, double phi)
{
    exit_map map;
    double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS];
    phi = wrap_angle(phi); /* the pieces of the period may run past pi */
    trt_lobe_map(f->m, f->r, f->pi_r, f->sin_n, f->cos_n, phi, &map);
    return exit_map_roots(&map, phi, roots, cos_roots);
}

/* The bare and the suppressed lobe at phi on one map and one root solve (neither
 * variant reads CONSERVE's table: trt_phi_powers turns it off in both). */
static void trt_at(const trt_integrand *f, double phi, double out[TRT_VALUES])
{
    exit_map map;
    trt_paths paths;
    azimuthal_derivatives dn;
    phi = wrap_angle(phi);
    trt_lobe_map(f->m, f->r, f->pi_r, f->sin_n, f->cos_n, phi, &map);
    trt_paths_find(&map, f->r, phi, f->m->sigma_a, &paths);
    azimuthal_trt_paths(&map, f->r, phi, f->m->sigma_a, &paths, &f->bare, NULL, out, &dn, NULL);
    for (int c = 0; c < 3; ++c) out[3 + c] = dn.sigma_a[c];
    azimuthal_trt_paths(&map, f->r, phi, f->m->sigma_a, &paths, &f->suppressed, NULL, out + 6,
                        &dn, NULL);
    for (int c = 0; c < 3; ++c) out[9 + c] = dn.sigma_a[c];
    out[12] = glint_shape(&map, &f->m->glint, phi);
}

/* A piece [c1, c1 + span] of phi, in t (the block comment above) when it ends at
 * changes of the root count, else over phi itself. The t of the two points whose
 * values give an end's limit, and the levels below a panel. */
#define TRT_END_STEP 1e-4
enum { TRT_PIECE_DEPTH = 12 };
typedef struct trt_piece {
    const trt_integrand *f;
    double c1, span;
    double area_weight; /* the powers' scale: the glint's area (near 1) to 1e-9 as well */
    int smooth_ends;
} trt_piece;

static void trt_piece_at(const trt_piece *p, double t, double out[TRT_VALUES])
{
    if (!p->smooth_ends) {
        trt_at(p->f, p->c1 + p->span * t, out);
        return;
    }
    double dphi_dt = 6.0 * p->span * t * (1.0 - t);
    if (dphi_dt == 0.0) {
        /* at an end a peak's 1 / sqrt meets dphi/dt's 0: the limit, from two points
         * linearly (the roots are too near a double root closer to it) */
        double near[TRT_VALUES], far[TRT_VALUES], e = t == 0.0 ? TRT_END_STEP : -TRT_END_STEP;
        trt_piece_at(p, t + e, near);
        trt_piece_at(p, t + 2.0 * e, far);
        for (int k = 0; k < TRT_VALUES; ++k) out[k] = 2.0 * near[k] - far[k];
        return;
    }
    trt_at(p->f, p->c1 + p->span * t * t * (3.0 - 2.0 * t), out);
    for (int k = 0; k < TRT_VALUES; ++k) out[k] *= dphi_dt;
}

static void trt_simpson(const trt_piece *p, double a, double b, const double *fa,
                        const double *fm, const double *fb, const double *whole, double tol,
                        int depth, double acc[TRT_VALUES])
{
    double mid = 0.5 * (a + b), l[TRT_VALUES], r[TRT_VALUES], left[TRT_VALUES],
        right[TRT_VALUES], err = 0.0;
    trt_piece_at(p, 0.5 * (a + mid), l);
    trt_piece_at(p, 0.5 * (mid + b), r);
    double h = (b - a) / 12.0;
    for (int k = 0; k < TRT_VALUES; ++k) {
        left[k] = h * (fa[k] + 4.0 * l[k] + fm[k]);
        right[k] = h * (fm[k] + 4.0 * r[k] + fb[k]);
        double change = fabs(left[k] + right[k] - whole[k]);
        if (k < 3 || (k >= 6 && k < 9)) err = fmax(err, change); /* the powers */
        if (k == 12) err = fmax(err, change * p->area_weight);
    }
    if (depth <= 0 || err <= 15.0 * tol) {
        for (int k = 0; k < TRT_VALUES; ++k)
            acc[k] += left[k] + right[k] + (left[k] + right[k] - whole[k]) / 15.0;
        return;
    }
    trt_simpson(p, a, mid, fa, l, fm, left, 0.5 * tol, depth - 1, acc);
    trt_simpson(p, mid, b, fm, r, fb, right, 0.5 * tol, depth - 1, acc);
}

/* The piece over t in [0, 1], in panels, each to tol. */
static void trt_piece_integrate(const trt_piece *p, int panels, double tol,
                                double acc[TRT_VALUES])
{
    for (int k = 0; k < panels; ++k) {
        double a = (double)k / panels, b = (double)(k + 1) / panels;
        double fa[TRT_VALUES], fm[TRT_VALUES], fb[TRT_VALUES], whole[TRT_VALUES];
        trt_piece_at(p, a, fa);
        trt_piece_at(p, 0.5 * (a + b), fm);
        trt_piece_at(p, b, fb);
        for (int q = 0; q < TRT_VALUES; ++q)
            whole[q] = (b - a) / 6.0 * (fa[q] + 4.0 * fm[q] + fb[q]);
        trt_simpson(p, a, b, fa, fm, fb, whole, tol, p->smooth_ends ? TRT_PIECE_DEPTH : 24, acc);
    }
}

/* The grid the root count is scanned on (a closed curve of roots at a = 0.76 spans
 * 0.013 of phi), the most changes kept, and the panels over the period. */
enum { TRT_COUNT_STEPS = 1024, TRT_MAX_CHANGES = 64, TRT_PHI_PANELS = 64 };

typedef struct trt_changes {
    int n;
    double lo[TRT_MAX_CHANGES], hi[TRT_MAX_CHANGES]; /* the two doubles either side */
} trt_changes;

/* Every change of the count between a (count na) and b (nb), by bisection down to
 * adjacent doubles; returns 0 when there were more than TRT_MAX_CHANGES. */
static int trt_find_changes(const trt_integrand *f, double a, int na, double b, int nb,
                            trt_changes *out)
{
    if (na == nb) return 1;
    double mid = 0.5 * (a + b);
    if (mid <= a || mid >= b) {
        if (out->n == TRT_MAX_CHANGES) return 0;
        out->lo[out->n] = a, out->hi[out->n] = b, ++out->n;
        return 1;
    }
    int nm = trt_root_count(f, mid);
    return trt_find_changes(f, a, na, mid, nm, out) && trt_find_changes(f, mid, nm, b, nb, out);
}

static void trt_phi_powers(const marschner_model_t *m, const refraction *r, double pi_r,
                           double sin_n, double cos_n, double scale, double bare[3],
                           double d_bare[3], double supp[3], double d_supp[3], double *area)
{
    trt_integrand f;
    f.m = m;
    f.r = r;
    f.bare = m->glint;
    f.bare.on = 0; /* the bare lobe */
    f.bare.scale = 0.0;
    f.suppressed = m->glint;
    f.suppressed.conserve = 0; /* the suppression alone: SCALE with k_G = 0 */
    f.suppressed.scale = 0.0;
    f.pi_r = pi_r, f.sin_n = sin_n, f.cos_n = cos_n;

    trt_changes changes;
    changes.n = 0;
    int ok = 1, first = trt_root_count(&f, -MARSCHNER_PI), prev = first;
    for (int q = 1; q <= TRT_COUNT_STEPS && ok; ++q) {
        double a = -MARSCHNER_PI + MARSCHNER_TWO_PI * (q - 1) / TRT_COUNT_STEPS;
        double b = -MARSCHNER_PI + MARSCHNER_TWO_PI * q / TRT_COUNT_STEPS;
        int n = q == TRT_COUNT_STEPS ? first : trt_root_count(&f, b);
        ok = trt_find_changes(&f, a, prev, b, n, &changes);
        prev = n;
    }

    double acc[TRT_VALUES] = {0.0};
    double tol = fmax(1e-9 * scale, 1e-15) / TRT_PHI_PANELS;
    trt_piece whole = {&f, -MARSCHNER_PI, MARSCHNER_TWO_PI, fmax(scale, 1e-15), 0};
    if (!ok || changes.n == 0) { /* no peaks (or too many to part): over phi itself */
        trt_piece_integrate(&whole, TRT_PHI_PANELS, tol, acc);
    } else {
        /* from each change to the next, the last piece wrapping past pi */
        for (int k = 0; k < changes.n; ++k) {
            double c1 = changes.hi[k];
            double c2 = k + 1 < changes.n ? changes.lo[k + 1]
                                          : changes.lo[0] + MARSCHNER_TWO_PI;
            if (c2 <= c1) continue;
            trt_piece piece = {&f, c1, c2 - c1, fmax(scale, 1e-15), 1};
            int panels = (int)ceil(TRT_PHI_PANELS * piece.span / MARSCHNER_TWO_PI);
            trt_piece_integrate(&piece, panels, tol, acc);
        }
    }
    for (int c = 0; c < 3; ++c) {
        bare[c] = acc[c];
        d_bare[c] = acc[3 + c];
        supp[c] = acc[6 + c];
        d_supp[c] = acc[9 + c];
    }
    *area = acc[12];
}

/* Below it the h integral's denominator is too near 0 for its nodes. */
#define TRT_FOLD_MARGIN 0.05

/* Whether the map cannot fold over phi_h at this refraction angle, for any beam: the
 * denominator 1 - (d Phi / d eta*)(d eta* / d phi) stays above TRT_FOLD_MARGIN for
 * every gamma and phi, d Phi / d eta* = (12/pi gamma - 16/pi^3 gamma^3) dc/deta* being
 * at most 4 |dc/deta*| (at gamma = +-pi/2). Over 64 steps of phi_h. */
static int trt_cannot_fold(const marschner_model_t *m, double sin_n, double cos_n)
{
    for (int q = 0; q < 64; ++q) {
        double de_dphi, dphi_de;
        double sm1 = eta_star_minus_1(m, MARSCHNER_PI * (q + 0.5) / 64, &de_dphi);
        cubic_trt_phi(sm1, sin_n, cos_n, MARSCHNER_HALF_PI, &dphi_de, NULL);
        if (1.0 - fabs(dphi_de * de_dphi) <= TRT_FOLD_MARGIN) return 0;
    }
    return 1;
}

/* Whether the denominator falls to TRT_FOLD_MARGIN along the paths: at every root gamma
 * of the map at 256 phi over the period. A fold that the h integral's gamma nodes step
 * over spans a wider range of phi (at a = 0.82, theta 20 deg, pi_r 50 deg: 1 of phi,
 * about 0.03 of gamma). */
static int trt_paths_near_fold(const trt_beam *b, const refraction *r)
{
    for (int q = 0; q < 256; ++q) {
        double phi = -MARSCHNER_PI + MARSCHNER_TWO_PI * (q + 0.5) / 256, de_dphi, dphi_de;
        double sm1 = eta_star_minus_1(b->m, b->pi_r + 0.5 * phi, &de_dphi);
        exit_map map;
        trt_lobe_map(b->m, r, b->pi_r, b->sin_n, b->cos_n, phi, &map);
        double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS];
        int n = exit_map_roots(&map, phi, roots, cos_roots);
        for (int k = 0; k < n; ++k) {
            cubic_trt_phi(sm1, b->sin_n, b->cos_n, roots[k], &dphi_de, NULL);
            if (1.0 - dphi_de * de_dphi <= TRT_FOLD_MARGIN) return 1;
        }
    }
    return 0;
}

/* The table's row i: the refraction angle's sine and cosine, and the refraction at eta;
 * trt_node_pi_r: the beam's rotation at column j. */
static void trt_row(const marschner_model_t *m, int i, double *sin_n, double *cos_n,
                    refraction *r)
{
    double theta = MARSCHNER_HALF_PI * i / (ELLIPSE_RESIDUAL_THETA_NODES - 1);
    *sin_n = sin(theta), *cos_n = cos(theta);
    refraction_init(r, m->params.eta, m->params.eta - 1.0, *sin_n, *cos_n);
}

static double trt_node_pi_r(int j)
{
    return MARSCHNER_HALF_PI * j / (ELLIPSE_RESIDUAL_PHI_NODES - 1);
}

/* Every node over h; 0 at the first node where the map folds or comes within
 * TRT_FOLD_MARGIN of folding. */
static int trt_h_table(marschner_model_t *m)
{
    ellipse_residual_table *t = &m->residual_ellipse;
    for (int i = 0; i < ELLIPSE_RESIDUAL_THETA_NODES; ++i) {
        double sin_n, cos_n;
        refraction r;
        trt_row(m, i, &sin_n, &cos_n, &r);
        int may_fold = !trt_cannot_fold(m, sin_n, cos_n);
        for (int j = 0; j < ELLIPSE_RESIDUAL_PHI_NODES; ++j) {
            trt_beam b;
            trt_beam_init(&b, m, trt_node_pi_r(j), sin_n, cos_n);
            b.monotone = !may_fold;
            double *bare = t->model_trt[i][j], *d_bare = t->d_model_trt[i][j];
            double *supp = t->suppressed_trt[i][j], *d_supp = t->d_suppressed_trt[i][j];
            double *area = &t->glint_area[i][j];
            double least = trt_h_powers(&b, &r, 16, bare, d_bare, supp, d_supp, area);
            if (least <= TRT_FOLD_MARGIN || (may_fold && trt_paths_near_fold(&b, &r))) return 0;
            /* 1 / denominator peaks as the denominator falls: more panels (16 left the
             * power 0.8 % off at a = 0.84, theta 0, pi_r 55 deg; 128 leave 2e-8) */
            int panels = least >= 0.4 ? 16 : least >= 0.2 ? 32 : least >= 0.1 ? 64 : 128;
            if (panels > 16) trt_h_powers(&b, &r, panels, bare, d_bare, supp, d_supp, area);
        }
    }
    return 1;
}

/* Every node over h where the map folds nowhere (the block comment above), else every
 * node over phi. */
void eval_trt_power_init(marschner_model_t *m)
{
    if (trt_h_table(m)) return;
    ellipse_residual_table *t = &m->residual_ellipse;
    for (int i = 0; i < ELLIPSE_RESIDUAL_THETA_NODES; ++i) {
        double sin_n, cos_n;
        refraction r;
        trt_row(m, i, &sin_n, &cos_n, &r);
        for (int j = 0; j < ELLIPSE_RESIDUAL_PHI_NODES; ++j) {
            double pi_r = trt_node_pi_r(j);
            double scale = fmax(fmax(t->trt[i][j][0], t->trt[i][j][1]), t->trt[i][j][2]);
            trt_phi_powers(m, &r, pi_r, sin_n, cos_n, scale, t->model_trt[i][j],
                           t->d_model_trt[i][j], t->suppressed_trt[i][j],
                           t->d_suppressed_trt[i][j], &t->glint_area[i][j]);
        }
    }
}

/* N_p of a circular fiber, or of an elliptical one in the cubic (trt_lobe). */
static void eval_circle_or_eta_star(const marschner_model_t *m, const refraction *r, double pi_r,
                                    double sin_n, double cos_n, azimuth az,
                                    double n[][3], azimuthal_derivatives *dn, int want_d,
                                    eval_azimuths *za)
{
    double phi = az.phi;
    if (za) {
        za->ok = !m->elliptical; /* eta*(phi_h) is not the circular proposal's map */
        za->az = az;
    }
    if (m->lobe_on[MARSCHNER_LOBE_R]) {
        double nr = azimuthal_r(r, az.gap);
        n[MARSCHNER_LOBE_R][0] = n[MARSCHNER_LOBE_R][1] = n[MARSCHNER_LOBE_R][2] = nr;
        if (za) za->bare[MARSCHNER_LOBE_R] = 0.25 * sin(0.5 * az.gap);
    }
    if (m->lobe_on[MARSCHNER_LOBE_TT]) {
        exit_map tt;
        exit_map_init(&tt, r, 1, m->exact);
        azimuthal_tt(&tt, r, phi, m->sigma_a, n[MARSCHNER_LOBE_TT],
                     want_d ? &dn[MARSCHNER_LOBE_TT] : NULL,
                     za ? &za->bare[MARSCHNER_LOBE_TT] : NULL);
    }
    if (m->lobe_on[MARSCHNER_LOBE_TRT]) {
        exit_map trt;
        double *out = n[MARSCHNER_LOBE_TRT];
        azimuthal_derivatives *d_out = want_d ? &dn[MARSCHNER_LOBE_TRT] : NULL;
        int conserve_ellipse = m->elliptical && m->glint.on && m->glint.conserve;
        if (conserve_ellipse) {
            /* the suppressed lobe plus the glint whose height is what the suppression
             * removed at this beam (eval_trt_power_init) */
            glint_params suppressed = m->glint;
            suppressed.conserve = 0;
            suppressed.scale = 0.0;
            trt_lobe(m, r, &suppressed, pi_r, sin_n, cos_n, phi, out, d_out, &trt,
                     za ? &za->bare[MARSCHNER_LOBE_TRT] : NULL);
            double height[3], d_height[3], shape = glint_shape(&trt, &m->glint, phi);
            ellipse_trt_removed(&m->residual_ellipse, sin_n, cos_n, pi_r, height,
                                want_d ? d_height : NULL);
            for (int c = 0; c < 3; ++c) {
                out[c] += height[c] * shape;
                if (d_out) {
                    d_out->sigma_a[c] += d_height[c] * shape;
                    d_out->glint_scale[c] = 0.0; /* k_G does not enter CONSERVE */
                }
            }
        } else {
            trt_lobe(m, r, &m->glint, pi_r, sin_n, cos_n, phi, out, d_out, &trt,
                     za ? &za->bare[MARSCHNER_LOBE_TRT] : NULL);
        }
        if (m->elliptical) {
            /* the bare lobe's power the traced ellipse's for the beam from pi_r
             * (power.h) */
            double scale[3], d_scale[3];
            ellipse_trt_scale(&m->residual_ellipse, sin_n, cos_n, pi_r, scale,
                              want_d ? d_scale : NULL);
            for (int c = 0; c < 3; ++c) {
                if (d_out) { /* (s N)' = s N' + s' N */
                    d_out->sigma_a[c] = scale[c] * d_out->sigma_a[c] + d_scale[c] * out[c];
                    d_out->glint_scale[c] *= scale[c];
                }
                out[c] *= scale[c];
            }
        }
        if (za) eval_azimuths_set_trt(za, &trt, &m->glint);
    }
}

/* N_p of an elliptical fiber from the exact 2D trace of its cross section, light
 * from phi_i (exit_ellipse.h): R in closed form, TT and TRT from their maps. */
static void eval_ellipse(const marschner_model_t *m, const refraction *r, double pi_r,
                         azimuth az, double n[][3], azimuthal_derivatives *dn, int want_d)
{
    double A = m->axis_major, B = m->axis_minor;
    if (m->lobe_on[MARSCHNER_LOBE_R]) {
        double nr = ellipse_r(r, A, B, pi_r, az.phi, az.gap);
        n[MARSCHNER_LOBE_R][0] = n[MARSCHNER_LOBE_R][1] = n[MARSCHNER_LOBE_R][2] = nr;
    }
    ellipse_map map;
    if (m->lobe_on[MARSCHNER_LOBE_TT]) {
        ellipse_map_init(&map, r, 1, A, B, pi_r);
        azimuthal_ellipse_tt(&map, az.phi, m->sigma_a, n[MARSCHNER_LOBE_TT],
                             want_d ? &dn[MARSCHNER_LOBE_TT] : NULL);
    }
    if (m->lobe_on[MARSCHNER_LOBE_TRT]) {
        ellipse_map_init(&map, r, 2, A, B, pi_r);
        azimuthal_ellipse_trt(&map, az.phi, m->sigma_a, &m->glint, n[MARSCHNER_LOBE_TRT],
                              want_d ? &dn[MARSCHNER_LOBE_TRT] : NULL);
    }
}

/* The p >= 3 paths as one lobe, in TRT's share: N = P_c / (2 pi), uniform in phi,
 * with P_c their power (power.h): the circle's from its geometric series at the
 * refraction r, an ellipse's from its traced table at the refraction angle (sin_n,
 * cos_n) and the azimuth pi_r of the beam (the light, or the eye with d'Eon's lobe). */
static void add_residual(const marschner_model_t *m, const refraction *r, double sin_n,
                         double cos_n, double pi_r, const longitudinal_geometry *lg,
                         double *rgb, double *lobes, eval_derivatives *d)
{
    double power[3], d_power[3];
    if (m->elliptical) {
        ellipse_residual_lookup(&m->residual_ellipse, sin_n, cos_n, pi_r, power,
                                d ? d_power : NULL);
    } else {
        power_view view = power_table_view(m->residual_table);
        power_values v = power_table_eval(&view, vm_atan_abs(sin_n, cos_n), cos_n, 1);
        for (int c = 0; c < 3; ++c) power[c] = v.p[c], d_power[c] = v.d[c];
        (void)r;
    }
    double mp = longitudinal_factor(&m->residual_lobe, lg) / MARSCHNER_TWO_PI;
    for (int c = 0; c < 3; ++c) {
        double s = mp * power[c];
        rgb[c] += s;
        if (lobes) lobes[3 * MARSCHNER_LOBE_TRT + c] += s;
        if (d) {
            d->sigma_a[3 * MARSCHNER_LOBE_TRT + c] += mp * d_power[c];
            d->residual[c] = s;
        }
    }
}

void eval_add_residual(const marschner_model_t *m, double theta_i, double phi_i, double theta_r,
                       double *rgb, double *lobes)
{
    /* eval_item's geometry for the paper's Gaussian M_p, which the kernels take. */
    double cos_td = cos_theta_d(theta_i, theta_r);
    longitudinal_geometry lg;
    longitudinal_geometry_init(&lg, 0, theta_i, theta_r, cos_td);
    double sin_n, cos_n;
    refraction_angle(0, theta_i, theta_r, &sin_n, &cos_n);
    refraction r;
    refraction_init(&r, m->params.eta, m->params.eta - 1.0, sin_n, cos_n);
    add_residual(m, &r, sin_n, cos_n, reduce_angle(phi_i), &lg, rgb, lobes, NULL);
}

static void eval_item_full(const marschner_model_t *m, double theta_i, double phi_i,
                           double theta_r, double phi_r, double *rgb, double *lobes,
                           eval_derivatives *d, eval_azimuths *za)
{
    if (za) za->ok = 0;
    double pi_r = reduce_angle(phi_i), pr_r = reduce_angle(phi_r);
    azimuth az = relative_azimuth(pi_r, pr_r);
    if (d) { /* R does not depend on sigma_a or k_G, nor does Kajiya-Kay */
        for (int k = 0; k < 9; ++k) d->sigma_a[k] = 0.0;
        for (int c = 0; c < 3; ++c) d->glint_scale[c] = d->residual[c] = 0.0;
    }
    if (m->kajiya_kay) {
        eval_kajiya_kay(m, theta_i, theta_r, az, rgb, lobes);
        return;
    }
    int deon = m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    if (deon) {
        /* d'Eon's configuration is normalised at the eye, the end a path tracer holds
         * fixed: it is the light-normalised form below with the two directions
         * exchanged, so that the lobe's shift and 1/cos, N_p's refraction and an
         * ellipse's trace and width all take omega_r (docs/model.md, "Energy"). */
        double t = theta_i;
        theta_i = theta_r;
        theta_r = t;
        t = pi_r;
        pi_r = pr_r;
        pr_r = t;
        az = relative_azimuth(pi_r, pr_r);
    }
    /* |theta| <= fl(pi/2) < pi/2, so cos theta_d > 0. */
    double cos_td = cos_theta_d(theta_i, theta_r);
    longitudinal_geometry lg;
    longitudinal_geometry_init(&lg, deon, theta_i, theta_r, cos_td);

    /* N_p refracts at theta_d (the paper) or theta_i (d'Eon's lobe): angles.h. */
    double sin_n, cos_n;
    refraction_angle(deon, theta_i, theta_r, &sin_n, &cos_n);
    refraction r;
    refraction_init(&r, m->params.eta, m->params.eta - 1.0, sin_n, cos_n);

    /* Only the lobes the model computes (params.features); the others stay 0, as do
     * their derivatives. */
    double n[MARSCHNER_LOBE_COUNT][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    azimuthal_derivatives dn[MARSCHNER_LOBE_COUNT] = {{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
                                                      {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
                                                      {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}};
    if (m->ellipse_exact) {
        eval_ellipse(m, &r, pi_r, az, n, dn, d != NULL);
    } else {
        eval_circle_or_eta_star(m, &r, pi_r, sin_n, cos_n, az, n, dn, d != NULL, za);
    }

    rgb[0] = rgb[1] = rgb[2] = 0.0;
    if (lobes)
        for (int k = 0; k < 9; ++k) lobes[k] = 0.0;
    if (d)
        for (int k = 0; k < 9; ++k) d->sigma_a[k] = 0.0;
    if (d) d->glint_scale[0] = d->glint_scale[1] = d->glint_scale[2] = 0.0;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
        if (!m->lobe_on[p]) continue;
        double mp = longitudinal_factor(&m->lobe[p], &lg);
        for (int c = 0; c < 3; ++c) {
            double s = mp * n[p][c];
            rgb[c] += s;
            if (lobes) lobes[3 * p + c] = s;
            if (d && p != MARSCHNER_LOBE_R) d->sigma_a[3 * p + c] = mp * dn[p].sigma_a[c];
            if (d && p == MARSCHNER_LOBE_TRT) d->glint_scale[c] = mp * dn[p].glint_scale[c];
        }
    }
    if (m->residual) add_residual(m, &r, sin_n, cos_n, pi_r, &lg, rgb, lobes, d);
}

void eval_item(const marschner_model_t *m, double theta_i, double phi_i, double theta_r,
               double phi_r, double *rgb, double *lobes, eval_derivatives *d)
{
    eval_item_full(m, theta_i, phi_i, theta_r, phi_r, rgb, lobes, d, NULL);
}

void eval_item_azimuths(const marschner_model_t *m, double theta_i, double phi_i,
                        double theta_r, double phi_r, double *rgb, double *lobes,
                        eval_azimuths *za)
{
    eval_item_full(m, theta_i, phi_i, theta_r, phi_r, rgb, lobes, NULL, za);
}

void eval_azimuths_set_trt(eval_azimuths *za, const exit_map *trt, const glint_params *g)
{
    double one_minus_t;
    za->glint_t = glint_strength(trt, g, &one_minus_t);
    za->glint_dh = glint_extent(trt, g);
    za->phi_c = trt->phi_c;
}

/* Every batch size runs the kernel where the model has one, so that an item's S does
 * not depend on the batch it is in (test_batch, the threads test, the fuzz targets),
 * except a batch narrower than a vector where the kernel gives eval_item's bits
 * (scalar_below, simd_select): one such item costs the scalar path's 3 200
 * instructions there, not the kernel's 4 100. */
int eval_block_vectorised(const marschner_model_t *m, size_t n)
{
    return m->block_kernel && n > 0 && n >= m->scalar_below;
}

void eval_block(const marschner_model_t *m, size_t n, const double *theta_i, const double *phi_i,
                const double *theta_r, const double *phi_r, double *rgb, double *lobes)
{
    if (eval_block_vectorised(m, n)) {
        m->block_kernel(m, n, theta_i, phi_i, theta_r, phi_r, rgb, lobes, NULL);
        return;
    }
    for (size_t i = 0; i < n; ++i)
        eval_item(m, theta_i[i], phi_i[i], theta_r[i], phi_r[i], rgb + 3 * i,
                  lobes ? lobes + 9 * i : NULL, NULL);
}

void eval_block_azimuths(const marschner_model_t *m, size_t n, const double *theta_i,
                         const double *phi_i, const double *theta_r, const double *phi_r,
                         double *rgb, eval_azimuths *za)
{
    if (eval_block_vectorised(m, n)) {
        m->block_kernel(m, n, theta_i, phi_i, theta_r, phi_r, rgb, NULL, za);
        return;
    }
    for (size_t i = 0; i < n; ++i)
        eval_item_azimuths(m, theta_i[i], phi_i[i], theta_r[i], phi_r[i], rgb + 3 * i, NULL,
                           za + i);
}

int eval_angles_ok(double theta_i, double phi_i, double theta_r, double phi_r)
{
    return fabs(theta_i) <= MARSCHNER_HALF_PI && fabs(theta_r) <= MARSCHNER_HALF_PI &&
           isfinite(phi_i) && isfinite(phi_r);
}

marschner_result_t marschner_check_angles_batch(size_t n, const double *theta_i,
                                                const double *phi_i, const double *theta_r,
                                                const double *phi_r, size_t *bad_index)
{
    if (!bad_index) return MARSCHNER_ERROR_NULL_ARGUMENT;
    *bad_index = n;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_i || !phi_i || !theta_r || !phi_r) return MARSCHNER_ERROR_NULL_ARGUMENT;
    for (size_t i = 0; i < n; ++i)
        if (!eval_angles_ok(theta_i[i], phi_i[i], theta_r[i], phi_r[i])) {
            *bad_index = i;
            return MARSCHNER_ERROR_INVALID_ANGLE;
        }
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_eval_angles_batch(const marschner_model_t *model, size_t n,
                                               const double *theta_i, const double *phi_i,
                                               const double *theta_r, const double *phi_r,
                                               double *rgb, double *lobes)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_i || !phi_i || !theta_r || !phi_r || !rgb) return MARSCHNER_ERROR_NULL_ARGUMENT;
    for (size_t i = 0; i < n; ++i)
        if (!eval_angles_ok(theta_i[i], phi_i[i], theta_r[i], phi_r[i]))
            return MARSCHNER_ERROR_INVALID_ANGLE;
    eval_block(model, n, theta_i, phi_i, theta_r, phi_r, rgb, lobes);
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_eval_angles(const marschner_model_t *model, double theta_i,
                                         double phi_i, double theta_r, double phi_r,
                                         double rgb[3], double lobes[9])
{
    return marschner_eval_angles_batch(model, 1, &theta_i, &phi_i, &theta_r, &phi_r, rgb,
                                       lobes);
}

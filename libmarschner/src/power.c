/* Power integrals over h (power.h): Gauss-Legendre in gamma_i on smooth pieces. */
#include <math.h>
#include <stddef.h>

#include "power.h"
#include "exit_ellipse.h"
#include "numeric.h"

/* Nodes x_k > 0 and weights of the n-point rules on [-1, 1] (Legendre roots by
 * Newton's method at 40 digits, rounded). */
static const double gl6_x[3] = {0.93246951420315202781, 0.66120938646626451366, 0.23861918608319690863};
static const double gl6_w[3] = {0.17132449237917034504, 0.36076157304813860757, 0.46791393457269104739};
static const double gl8_x[4] = {0.96028985649753623168, 0.79666647741362673959, 0.52553240991632898582, 0.18343464249564980494};
static const double gl8_w[4] = {0.10122853629037625915, 0.22238103445337447054, 0.31370664587788728734, 0.36268378337836198297};
static const double gl12_x[6] = {0.98156063424671925069, 0.90411725637047485668, 0.76990267419430468704, 0.5873179542866174473, 0.36783149899818019375, 0.12523340851146891547};
static const double gl12_w[6] = {0.047175336386511827195, 0.10693932599531843096, 0.16007832854334622633, 0.20316742672306592175, 0.23349253653835480876, 0.249147045813402785};
static const double gl16_x[8] = {0.9894009349916499326, 0.94457502307323257608, 0.86563120238783174388, 0.7554044083550030339, 0.61787624440264374845, 0.45801677765722738634, 0.28160355077925891323, 0.095012509837637440185};
static const double gl16_w[8] = {0.027152459411754094852, 0.062253523938647892863, 0.09515851168249278481, 0.12462897125553387205, 0.14959598881657673208, 0.16915651939500253819, 0.18260341504492358887, 0.18945061045506849629};
static const double gl24_x[12] = {0.99518721999702136018, 0.9747285559713094982, 0.93827455200273275852, 0.88641552700440103421, 0.82000198597390292195, 0.74012419157855436424, 0.64809365193697556925, 0.54542147138883953566, 0.43379350762604513849, 0.31504267969616337439, 0.19111886747361630916, 0.064056892862605626085};
static const double gl24_w[12] = {0.012341229799987199547, 0.028531388628933663181, 0.044277438817419806169, 0.059298584915436780746, 0.073346481411080305734, 0.086190161531953275917, 0.09761865210411388827, 0.10744427011596563478, 0.11550566805372560135, 0.1216704729278033912, 0.12583745634682829612, 0.12793819534675215697};

static const gauss_rule rules[] = {{3, gl6_x, gl6_w},   {4, gl8_x, gl8_w},   {6, gl12_x, gl12_w},
                                   {8, gl16_x, gl16_w}, {12, gl24_x, gl24_w}};

const gauss_rule *power_rule(int nodes)
{
    for (size_t k = 0; k < sizeof rules / sizeof rules[0]; ++k)
        if (2 * rules[k].half == nodes) return &rules[k];
    return NULL;
}

/* What an integrand adds at one node: value per channel at [c], d/dsigma_a,c at [3 + c]. */
typedef void (*integrand)(const void *ctx, double gamma, double weight, double acc[6]);

static void rule_on(const gauss_rule *rule, double a, double b, integrand f, const void *ctx,
                    double acc[6])
{
    double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    for (int k = 0; k < rule->half; ++k) {
        f(ctx, mid - half * rule->x[k], half * rule->w[k], acc);
        f(ctx, mid + half * rule->x[k], half * rule->w[k], acc);
    }
}

/* [a, b] where the integrand varies on the scale delta next to one end (at_a or
 * b): sub-intervals reaching delta, 4 delta, 16 delta, ... from that end, so a
 * narrow feature and the smooth rest each get the whole rule. */
static void graded(const gauss_rule *rule, double a, double b, int at_a, double delta,
                   integrand f, const void *ctx, double acc[6])
{
    double len = b - a, inner = 0.0;
    if (!(len > 0.0)) return;
    /* Below 1e-12 rad nothing is left to resolve (w_c >= 1e-8): at most 20 levels. */
    for (double outer = fmax(delta, 1e-12); outer < 0.9 * len; outer *= 4.0) {
        if (at_a)
            rule_on(rule, a + inner, a + outer, f, ctx, acc);
        else
            rule_on(rule, b - outer, b - inner, f, ctx, acc);
        inner = outer;
    }
    if (at_a)
        rule_on(rule, a + inner, b, f, ctx, acc);
    else
        rule_on(rule, a, b - inner, f, ctx, acc);
}

/* ---- The power the glint suppression removes ------------------------------ */

typedef struct removed_ctx {
    const exit_map *m;
    const refraction *r;
    const glint_params *g;
    double t;
    const double *sigma_a;
} removed_ctx;

/* cos gamma A(2, h) (1 - S(phi(gamma))), S = (1 - t e+)(1 - t e-) with
 * e+- = g(w_c; phi -+ phi_c)/g(w_c; 0), so 1 - S = t e+ + t e- - t^2 e+ e-. */
static void removed_integrand(const void *ctx, double gamma, double weight, double acc[6])
{
    const removed_ctx *q = ctx;
    double cos_gi = cos(gamma), cos_gt = refraction_cos_gamma_t(q->r, cos_gi);
    double o = exit_map_odd(q->m, gamma); /* phi = O + 2 pi: the same point of the circle */
    double dp = wrap_angle(o - q->m->phi_c), dm = wrap_angle(o + q->m->phi_c);
    double ep = q->t * exp(-dp * dp * q->g->inv_two_var);
    double em = q->t * exp(-dm * dm * q->g->inv_two_var);
    double w = weight * cos_gi * (ep + em - ep * em);
    double a[3], length = 4.0 * cos_gt / q->r->cos_theta_t; /* two chords */
    attenuation_internal(q->r, 2, cos_gi, cos_gt, q->sigma_a, a);
    for (int c = 0; c < 3; ++c) {
        acc[c] += w * a[c];
        acc[3 + c] -= length * w * a[c];
    }
}

/* The scale in gamma on which g(w_c; O(gamma) - O(gamma_0)) falls off next to
 * gamma_0, from the cubic's slope s1, second and third derivatives s2, s3 there:
 * the smallest of w/|s1|, sqrt(2 w/|s2|), cbrt(6 w/|s3|). */
static double feature_scale(double w, double s1, double s2, double s3)
{
    double d = cbrt(6.0 * w / fabs(s3));
    if (s2 != 0.0) d = fmin(d, sqrt(2.0 * w / fabs(s2)));
    if (s1 != 0.0) d = fmin(d, w / fabs(s1));
    return d;
}

void power_trt_removed(const gauss_rule *rule, const exit_map *m, const refraction *r,
                       const glint_params *g, double t, const double sigma_a[3],
                       double removed[3], double d_removed[3])
{
    double acc[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (t > 0.0) {
        /* The integrand is even in gamma (phi(-gamma) = -phi(gamma) mod 2 pi and S is
         * even in phi): (1/2) int over h in [-1, 1] is the integral over gamma in
         * [0, pi/2]. The Gaussians peak where O = +-phi_c: at gamma_c, where O is
         * flat, and where the far piece crosses -phi_c. */
        removed_ctx q = {m, r, g, t, sigma_a};
        double w = g->width, s3 = 6.0 * m->a3; /* the cubic's shape sets the scales */
        if (m->caustic) {
            double gc = m->gamma_c;
            double s2 = m->exact ? m->curvature * m->cos_gamma_c * m->cos_gamma_c
                                 : 6.0 * m->a3 * gc;
            double dc = feature_scale(w, 0.0, s2, s3);
            graded(rule, 0.0, gc, 0, dc, removed_integrand, &q, acc);
            double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS], far = -1.0;
            int n = exit_map_roots(m, wrap_angle(-m->phi_c), roots, cos_roots);
            for (int k = 0; k < n; ++k)
                if (roots[k] > gc && roots[k] < MARSCHNER_HALF_PI) far = roots[k];
            if (far > 0.0) {
                double slope = exit_map_slope(m, far, cos(far));
                double df = feature_scale(w, slope, 6.0 * m->a3 * far, s3);
                double mid = 0.5 * (gc + far);
                graded(rule, gc, mid, 1, dc, removed_integrand, &q, acc);
                graded(rule, mid, far, 0, df, removed_integrand, &q, acc);
                graded(rule, far, MARSCHNER_HALF_PI, 1, df, removed_integrand, &q, acc);
            } else {
                graded(rule, gc, MARSCHNER_HALF_PI, 1, dc, removed_integrand, &q, acc);
            }
        } else {
            /* Past eta' = 2: phi_c = 0, one peak at gamma = 0. */
            double d0 = feature_scale(w, exit_map_slope(m, 0.0, 1.0), 0.0, s3);
            graded(rule, 0.0, MARSCHNER_HALF_PI, 1, d0, removed_integrand, &q, acc);
        }
    }
    for (int c = 0; c < 3; ++c) {
        removed[c] = acc[c];
        if (d_removed) d_removed[c] = acc[3 + c];
    }
}

/* ---- The residual: paths with p >= 3 chords ------------------------------ */

typedef struct residual_ctx {
    const refraction *r;
    const double *sigma_a;
} residual_ctx;

/* cos gamma A(2) F T / (1 - F T) = cos gamma (1-F)^2 F^2 T^3 / ((1 - F) + F (1 - T)),
 * 1 - T = -expm1(-sigma' L): nothing cancels, sigma_a = 0 gives (1 - F) F^2 and
 * sigma_a = inf gives 0. d/dsigma = -L (1-F)^2 F^2 T^3 (3 D + F T) / D^2, D the
 * denominator. */
static void residual_integrand(const void *ctx, double gamma, double weight, double acc[6])
{
    const residual_ctx *q = ctx;
    double cos_gi = cos(gamma), cos_gt = refraction_cos_gamma_t(q->r, cos_gi);
    double f, tf;
    fresnel(q->r, cos_gi, cos_gt, &f, &tf);
    double chord = 2.0 * cos_gt / q->r->cos_theta_t;
    double w = weight * cos_gi;
    for (int c = 0; c < 3; ++c) {
        double x = q->sigma_a[c] * chord;
        double tr = exp(-x), absorbed = -expm1(-x);
        double denom = tf + f * absorbed;
        double head = tf * f * f * tr * tr * tr;
        acc[c] += w * head * (tf / denom);
        if (tr > 0.0) acc[3 + c] -= w * chord * tf * head * (3.0 * denom + f * tr) / (denom * denom);
    }
}

void power_residual(const gauss_rule *rule, const refraction *r, const double sigma_a[3],
                    double power[3], double d_power[3])
{
    /* F rises to 1 next to grazing, and where absorption is weak the denominator
     * passes from (1 - F) ~ cos gamma to F (1 - T) there, on a scale in cos gamma
     * of about (1 - T)/4: graded towards grazing from the smaller of that and 1/4. */
    double grazing = 2.0 * r->cos_c / r->cos_theta_t, delta = 0.25;
    for (int c = 0; c < 3; ++c)
        if (sigma_a[c] > 0.0) delta = fmin(delta, -0.25 * expm1(-sigma_a[c] * grazing));
    residual_ctx q = {r, sigma_a};
    double acc[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    graded(rule, 0.0, MARSCHNER_HALF_PI, 0, delta, residual_integrand, &q, acc);
    for (int c = 0; c < 3; ++c) {
        power[c] = acc[c];
        if (d_power) d_power[c] = acc[3 + c];
    }
}

/* ---- The residual of an elliptical fiber, tabulated ----------------------- */

void ellipse_residual_table_init(ellipse_residual_table *t, double eta, double A, double B,
                                 const double sigma_a[3])
{
    for (int i = 0; i < ELLIPSE_RESIDUAL_THETA_NODES; ++i) {
        double theta = MARSCHNER_HALF_PI * i / (ELLIPSE_RESIDUAL_THETA_NODES - 1);
        refraction r;
        refraction_init(&r, eta, eta - 1.0, sin(theta), cos(theta));
        for (int j = 0; j < ELLIPSE_RESIDUAL_PHI_NODES; ++j) {
            double phi = MARSCHNER_HALF_PI * j / (ELLIPSE_RESIDUAL_PHI_NODES - 1);
            ellipse_residual(&r, A, B, phi, sigma_a, t->power[i][j], t->d_power[i][j],
                             t->trt[i][j], t->d_trt[i][j]);
        }
    }
}

/* Where (theta, phi) falls in the table: the cell (i, j) and the fractions u, v. */
typedef struct table_point {
    int i, j;
    double u, v;
} table_point;

static table_point table_locate(double sin_n, double cos_n, double phi)
{
    /* |phi| modulo pi, then folded about pi/2: the ellipse is symmetric about v and w */
    double f = fabs(remainder(phi, MARSCHNER_PI));
    double x = atan2(sin_n, cos_n) * ((ELLIPSE_RESIDUAL_THETA_NODES - 1) / MARSCHNER_HALF_PI);
    double y = f * ((ELLIPSE_RESIDUAL_PHI_NODES - 1) / MARSCHNER_HALF_PI);
    table_point q;
    q.i = (int)x;
    q.j = (int)y;
    if (q.i > ELLIPSE_RESIDUAL_THETA_NODES - 2) q.i = ELLIPSE_RESIDUAL_THETA_NODES - 2;
    if (q.j > ELLIPSE_RESIDUAL_PHI_NODES - 2) q.j = ELLIPSE_RESIDUAL_PHI_NODES - 2;
    q.u = x - q.i;
    q.v = y - q.j;
    return q;
}

static double bilinear(const double plane[][ELLIPSE_RESIDUAL_PHI_NODES][3], table_point q, int c)
{
    return (1 - q.u) * ((1 - q.v) * plane[q.i][q.j][c] + q.v * plane[q.i][q.j + 1][c]) +
           q.u * ((1 - q.v) * plane[q.i + 1][q.j][c] + q.v * plane[q.i + 1][q.j + 1][c]);
}

void ellipse_residual_lookup(const ellipse_residual_table *t, double sin_n, double cos_n,
                             double phi, double power[3], double d_power[3])
{
    table_point q = table_locate(sin_n, cos_n, phi);
    for (int c = 0; c < 3; ++c) {
        power[c] = bilinear(t->power, q, c);
        if (d_power) d_power[c] = bilinear(t->d_power, q, c);
    }
}

void ellipse_trt_scale(const ellipse_residual_table *t, double sin_n, double cos_n, double phi,
                       double scale[3], double d_scale[3])
{
    table_point q = table_locate(sin_n, cos_n, phi);
    for (int c = 0; c < 3; ++c) {
        double own = bilinear(t->model_trt, q, c), ellipse = bilinear(t->trt, q, c);
        scale[c] = own > 0.0 ? ellipse / own : 1.0;
        if (!d_scale) continue;
        /* (E / C)' = (E' - (E / C) C') / C */
        d_scale[c] = own > 0.0 ? (bilinear(t->d_trt, q, c) - scale[c] * bilinear(t->d_model_trt, q, c)) / own
                               : 0.0;
    }
}

void ellipse_trt_removed(const ellipse_residual_table *t, double sin_n, double cos_n, double phi,
                         double height[3], double d_height[3])
{
    table_point q = table_locate(sin_n, cos_n, phi);
    double area = (1 - q.u) * ((1 - q.v) * t->glint_area[q.i][q.j] + q.v * t->glint_area[q.i][q.j + 1]) +
                  q.u * ((1 - q.v) * t->glint_area[q.i + 1][q.j] + q.v * t->glint_area[q.i + 1][q.j + 1]);
    for (int c = 0; c < 3; ++c) {
        double removed = bilinear(t->model_trt, q, c) - bilinear(t->suppressed_trt, q, c);
        height[c] = area > 0.0 ? removed / area : 0.0;
        if (d_height)
            d_height[c] = area > 0.0 ? (bilinear(t->d_model_trt, q, c) - bilinear(t->d_suppressed_trt, q, c)) / area
                                     : 0.0;
    }
}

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
    double cos_gi = cos(gamma);
    double o = exit_map_odd(q->m, gamma); /* phi = O + 2 pi: the same point of the circle */
    double e_p, e_m;
    glint_gaussians(q->g, o, q->m->phi_c, &e_p, &e_m);
    double ep = q->t * e_p, em = q->t * e_m;
    double w = weight * cos_gi * (ep + em - ep * em);
    double a[3], length = path_attenuation(q->r, 2, cos_gi, q->sigma_a, a); /* two chords */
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
                                 int residual, const double sigma_a[3])
{
    for (int i = 0; i < ELLIPSE_RESIDUAL_THETA_NODES; ++i) {
        double theta = MARSCHNER_HALF_PI * i / (ELLIPSE_RESIDUAL_THETA_NODES - 1);
        refraction r;
        refraction_init(&r, eta, eta - 1.0, sin(theta), cos(theta));
        for (int j = 0; j < ELLIPSE_RESIDUAL_PHI_NODES; ++j) {
            double phi = MARSCHNER_HALF_PI * j / (ELLIPSE_RESIDUAL_PHI_NODES - 1);
            ellipse_residual(&r, A, B, phi, residual, sigma_a, t->power[i][j], t->d_power[i][j],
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

/* ---- The circular fiber's powers, tabulated ------------------------------- */

/* Where the last segment, in log cos theta, begins: 85 deg. */
#define TABLE_GRAZING 1.4835298641951802

/* theta with eta'(theta) = e, eta' = sqrt(eta^2 - sin^2) / cos: sin^2 = (e^2 - eta^2) /
 * (e^2 - 1), clamped to [0, pi/2]. */
static double theta_of_eta_prime(double eta, double e)
{
    double s2 = (e * e - eta * eta) / (e * e - 1.0);
    if (!(s2 > 0.0)) return 0.0;
    if (s2 >= 1.0) return MARSCHNER_HALF_PI;
    return asin(sqrt(s2));
}

/* f at a point of the table: theta, with its cosine given (the last segment's nodes
 * lie in log cos theta, down to 6.1e-17). */
typedef void (*power_fn)(const void *ctx, double theta, double cos_theta, double out[6]);

/* theta and cos theta at position `along` in [0, 1] of segment seg. */
static void segment_point(const power_table *t, int seg, double along, double *theta,
                          double *cos_theta)
{
    if (seg < 3) {
        *theta = t->edge[seg] + (t->edge[seg + 1] - t->edge[seg]) * along;
        *cos_theta = cos(*theta);
        return;
    }
    *cos_theta = exp(t->w_start + (POWER_TABLE_W_END - t->w_start) * along);
    *theta = acos(*cos_theta);
}

/* Chebyshev coefficients c[j][v] of the n values at the Chebyshev-Gauss nodes
 * (exact for polynomials of the degree). */
static void chebyshev_fit(double values[][6], double c[][POWER_TABLE_VALUES])
{
    const int n = POWER_TABLE_DEGREE + 1;
    for (int j = 0; j < n; ++j)
        for (int v = 0; v < 6; ++v) {
            double sum = 0.0;
            for (int i = 0; i < n; ++i) sum += values[i][v] * cos(MARSCHNER_PI * j * (i + 0.5) / n);
            c[j][v] = (j == 0 ? 1.0 : 2.0) * sum / n;
        }
}

static double chebyshev_at(double c[][POWER_TABLE_VALUES], int v, double y)
{
    double b1 = 0.0, b2 = 0.0;
    for (int j = POWER_TABLE_DEGREE; j >= 1; --j) {
        double b0 = 2.0 * y * b1 - b2 + c[j][v];
        b2 = b1;
        b1 = b0;
    }
    return y * b1 - b2 + c[0][v];
}

/* Each piece fitted twice per channel, to P (and P') and to log P (and P' / P) where
 * P > 0 at every node, each held against f midway between the nodes: the closer fit
 * relative to P is kept. */
static void table_fill(power_table *t, power_fn f, const void *ctx)
{
    const int n = POWER_TABLE_DEGREE + 1;
    t->w_start = log(cos(t->edge[3]));
    for (int seg = 0; seg < 4; ++seg)
        for (int k = 0; k < POWER_TABLE_PIECES; ++k) {
            double lo = t->edge[seg], hi = t->edge[seg + 1];
            double a = (double)k / POWER_TABLE_PIECES, b = (double)(k + 1) / POWER_TABLE_PIECES;
            if (!(hi > lo)) b = a; /* an empty segment: zeros */
            double raw[POWER_TABLE_DEGREE + 1][6], logv[POWER_TABLE_DEGREE + 1][6];
            int positive[3] = {1, 1, 1};
            for (int i = 0; i < n; ++i) {
                double y = cos(MARSCHNER_PI * (i + 0.5) / n), th, ct;
                segment_point(t, seg, 0.5 * (a + b) + 0.5 * (b - a) * y, &th, &ct);
                if (b > a)
                    f(ctx, th, ct, raw[i]);
                else
                    for (int v = 0; v < 6; ++v) raw[i][v] = 0.0;
                for (int ch = 0; ch < 3; ++ch) positive[ch] &= raw[i][ch] > 0.0;
            }
            for (int i = 0; i < n; ++i)
                for (int ch = 0; ch < 3; ++ch) {
                    logv[i][ch] = positive[ch] ? log(raw[i][ch]) : 0.0;
                    logv[i][3 + ch] = positive[ch] ? raw[i][3 + ch] / raw[i][ch] : 0.0;
                }
            double c_raw[POWER_TABLE_DEGREE + 1][POWER_TABLE_VALUES],
                c_log[POWER_TABLE_DEGREE + 1][POWER_TABLE_VALUES];
            chebyshev_fit(raw, c_raw);
            chebyshev_fit(logv, c_log);
            double err_raw[3] = {0.0, 0.0, 0.0}, err_log[3] = {0.0, 0.0, 0.0};
            for (int i = 0; i + 1 < n && b > a; ++i) {
                /* midway between nodes i and i + 1 */
                double y = cos(MARSCHNER_PI * (i + 1.0) / n), want[6], th, ct;
                segment_point(t, seg, 0.5 * (a + b) + 0.5 * (b - a) * y, &th, &ct);
                f(ctx, th, ct, want);
                for (int ch = 0; ch < 3; ++ch) {
                    double scale = fabs(want[ch]) > 0.0 ? fabs(want[ch]) : 1.0;
                    err_raw[ch] = fmax(err_raw[ch], fabs(chebyshev_at(c_raw, ch, y) - want[ch]) / scale);
                    if (positive[ch])
                        err_log[ch] = fmax(err_log[ch], fabs(vm_exp(chebyshev_at(c_log, ch, y)) - want[ch]) / scale);
                }
            }
            for (int ch = 0; ch < 3; ++ch) {
                int use_log = positive[ch] && err_log[ch] < err_raw[ch];
                t->logs[seg][k][ch] = use_log;
                for (int j = 0; j < n; ++j) {
                    t->coef[seg][k][j][ch] = use_log ? c_log[j][ch] : c_raw[j][ch];
                    t->coef[seg][k][j][3 + ch] = use_log ? c_log[j][3 + ch] : c_raw[j][3 + ch];
                }
            }
        }
}

typedef struct removed_table_ctx {
    double eta;
    int exact;
    const glint_params *g;
    const double *sigma_a;
} removed_table_ctx;

static void removed_at(const void *ctx, double theta, double cos_theta, double out[6])
{
    const removed_table_ctx *q = ctx;
    refraction r;
    refraction_init(&r, q->eta, q->eta - 1.0, sin(theta), cos_theta);
    exit_map m;
    exit_map_init(&m, &r, 2, q->exact);
    double one_minus_t, t = glint_strength(&m, q->g, &one_minus_t);
    power_trt_removed(power_rule(24), &m, &r, q->g, t, q->sigma_a, out, out + 3);
}

void power_table_removed_init(power_table *t, double eta, int exact, const glint_params *g,
                              const double sigma_a[3])
{
    t->edge[0] = 0.0;
    t->edge[1] = theta_of_eta_prime(eta, 2.0);
    t->edge[2] = fmax(t->edge[1], theta_of_eta_prime(eta, 2.0 + g->fade));
    t->edge[3] = fmax(t->edge[2], TABLE_GRAZING);
    t->edge[4] = MARSCHNER_HALF_PI;
    removed_table_ctx q = {eta, exact, g, sigma_a};
    table_fill(t, removed_at, &q);
}

typedef struct residual_table_ctx {
    double eta;
    const double *sigma_a;
} residual_table_ctx;

static void residual_at(const void *ctx, double theta, double cos_theta, double out[6])
{
    const residual_table_ctx *q = ctx;
    refraction r;
    refraction_init(&r, q->eta, q->eta - 1.0, sin(theta), cos_theta);
    power_residual(power_rule(24), &r, q->sigma_a, out, out + 3);
}

void power_table_residual_init(power_table *t, double eta, const double sigma_a[3])
{
    /* smooth in theta: 30, 60 and 85 deg split it */
    for (int k = 0; k < 3; ++k) t->edge[k] = MARSCHNER_HALF_PI * k / 3.0;
    t->edge[3] = TABLE_GRAZING;
    t->edge[4] = MARSCHNER_HALF_PI;
    residual_table_ctx q = {eta, sigma_a};
    table_fill(t, residual_at, &q);
}

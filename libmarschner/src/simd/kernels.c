/* The vector kernels: eval_item's formulas over blocks of items in
 * structure-of-arrays form, one lane loop per stage with fixed trip count, selects
 * for branches and vmath.h's inline functions for libm, so that gcc vectorises
 * every stage (`#pragma omp simd`, -fopenmp-simd). Compiled once per instruction
 * set with SIMD_ISA set to its name (libmarschner/meson.build); dispatch.c picks one.
 * Lanes whose inputs leave the kernels' domain (an azimuth beyond one turn, a
 * configuration of roots the block does not hold) are evaluated again by eval_item
 * after the block: the scalar path stays the reference and the fallback. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "angles.h"
#include "eval_internal.h"
#include "exit_cubic_edge.h"
#include "kernels.h"
#include "model_internal.h"
#include "numeric.h"
#include "table_kernel.h"
#include "vmath.h"

#include "lanes.h"

/* ---- Kajiya-Kay ---------------------------------------------------------- */

/* eval_kajiya_kay (eval.c): S = K_d + K_s sin^p(T, H). */
static void kajiya_kay_block(const marschner_model_t *m, size_t n, const double *theta_i,
                             const double *phi_i, const double *theta_r, const double *phi_r,
                             double *rgb, double *lobes)
{
    const double half_p = 0.5 * m->params.kk_exponent;
    const double *ks = m->params.kk_specular, *kd = m->params.kk_diffuse;
    block_in b;
    double spec[BLOCK];
    for (size_t first = 0; first < n; first += BLOCK) {
        size_t nb = n - first < BLOCK ? n - first : BLOCK;
        const int lanes = LANES_OF(nb);
        load_block(&b, nb, theta_i + first, phi_i + first, theta_r + first, phi_r + first, 0);
        LANES {
            double phi, gap;
            lane_azimuth(b.pi[l], b.pr[l], &phi, &gap, &b.scalar[l]);
            double ti = b.ti[l], tr = b.tr[l];
            double sh, ch, sd, cd, sg, cg, si, ci, sr, cr;
            vm_sincos(0.5 * (ti + tr), &sh, &ch);
            vm_sincos(0.5 * (tr - ti), &sd, &cd);
            vm_sincos(0.5 * gap, &sg, &cg);
            vm_sincos(ti, &si, &ci);
            vm_sincos(tr, &sr, &cr);
            double perp = 4.0 * (sh * sh * sd * sd + ci * cr * sg * sg);
            double along = 2.0 * sh * cd;
            double total = perp + along * along;
            double ratio = perp / total; /* unconditional: a select, not a branch */
            double sin2 = total > 0.0 ? ratio : 1.0;
            /* pow(sin2, p/2) as exp(p/2 log sin2); sin2 = 0 gives exp(-inf) = 0. */
            spec[l] = vm_exp(half_p * vm_log(sin2));
        }
        for (size_t l = 0; l < nb; ++l) {
            double *out = rgb + 3 * (first + l);
            for (int c = 0; c < 3; ++c) out[c] = ks[c] * spec[l] + kd[c];
        }
        if (lobes)
            for (size_t l = 0; l < nb; ++l) {
                double *out = lobes + 9 * (first + l);
                for (int c = 0; c < 3; ++c) {
                    out[3 * MARSCHNER_LOBE_R + c] = ks[c] * spec[l];
                    out[3 * MARSCHNER_LOBE_TT + c] = kd[c];
                    out[3 * MARSCHNER_LOBE_TRT + c] = 0.0;
                }
            }
        fix_scalar_lanes(m, &b, nb, first, rgb, lobes);
    }
}

/* ---- The cubic circular fiber ------------------------------------------- */

#define TWO_THIRDS_PI (MARSCHNER_TWO_PI / 3.0)

/* The same for |x| <= 11 pi: five times each way. */
VM_INLINE double wrap_five(double x)
{
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    return x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
}

/* The one-root forms' w = asinh(|z|) / 3 (P > 0) or acosh(|z|) / 3 (P < 0, |z| > 1)
 * with one log1p: asinh(y) = log1p(y + y^2 / (1 + sqrt(1 + y^2))) and
 * acosh(y) = log1p(t + sqrt(2t + t^2)), t = y - 1; log(2y) = log1p(y) + ln 2 where
 * y^2 would overflow. */
VM_INLINE double lane_hyperbolic_arg(double az, int asinh_form)
{
    double t = az - 1.0;
    double as = az + az * az / (1.0 + sqrt(1.0 + az * az));
    double ac = t + sqrt(2.0 * t + t * t);
    int huge = az > 1e150;
    double arg = huge ? az : (asinh_form ? as : ac);
    double r = vm_log1p(arg);
    return huge ? r + 6.93147180559945309417e-01 : r;
}

/* cubic.c's polish: one Newton step on a3 x^3 + a1 x + a0, kept where it lowers the
 * residual. */
VM_INLINE double lane_polish(double a3, double a1, double a0, double x)
{
    double f = (a3 * x * x + a1) * x + a0;
    double df = 3.0 * a3 * x * x + a1;
    double y = x - f / df;
    double g = (a3 * y * y + a1) * y + a0;
    int keep = (df != 0.0) & (f != 0.0) & (fabs(g) < fabs(f));
    return keep ? y : x;
}

/* cubic_solve_depressed (cubic.c) with a3 != 0 and a1 != 0, every form computed and
 * selected: the roots in x0, x1, x2, of which x1 and x2 exist where *three is 1.
 * With one_form the caller knows P > 0 (one root, the sinh form) in every lane it
 * keeps, and the other forms are not formed. */
VM_INLINE void lane_cubic(double a3, double a1, double a0, int one_form, double *x0, double *x1,
                          double *x2, int *three)
{
    double P = a1 / a3, Q = a0 / a3;
    double m = 2.0 * sqrt(fabs(P) / 3.0);
    double z = 3.0 * (Q / P) / m;
    double az = fabs(z);
    /* One real root: -m sinh(asinh(z) / 3) for P > 0; -sign(Q) m cosh(acosh(|z|) / 3)
     * for P < 0 and |z| > 1. sinh w = (E + E / (E + 1)) / 2 and
     * cosh w = ((E + 1) + 1 / (E + 1)) / 2 from one E = expm1(w), w >= 0. */
    int positive = one_form | (P > 0.0);
    double w = lane_hyperbolic_arg(az, positive) / 3.0;
    double e = vm_expm1(w);
    double sh = 0.5 * (e + e / (e + 1.0)), ch = 0.5 * ((e + 1.0) + 1.0 / (e + 1.0));
    double hyper = z < 0.0 ? m * sh : -m * sh; /* -m sinh(asinh(z)/3), odd in z */
    double cosh_root = Q > 0.0 ? -m * ch : m * ch;
    double one = positive ? hyper : cosh_root;
    if (one_form) {
        *x0 = lane_polish(a3, a1, a0, one);
        *x1 = *x2 = 0.0;
        *three = 0;
        return;
    }
    /* Three, P < 0 and |z| <= 1: m cos(acos(z)/3 - 2 pi k / 3). */
    double zc = az > 1.0 ? 1.0 : z;
    double t = vm_acos(zc) / 3.0;
    double c0 = vm_cos(t), c1 = vm_cos(t - TWO_THIRDS_PI), c2 = vm_cos(t - 2.0 * TWO_THIRDS_PI);
    int is_three = (P < 0.0) & (az <= 1.0);
    *x0 = lane_polish(a3, a1, a0, is_three ? m * c0 : one);
    *x1 = lane_polish(a3, a1, a0, m * c1);
    *x2 = lane_polish(a3, a1, a0, m * c2);
    *three = is_three;
}

/* suppressed_over_distance (azimuthal.c), both of its forms from one expm1. */
VM_INLINE double lane_suppressed(const glint_params *g, double a3, double dist, double far)
{
    double d = a3 * dist * dist * far;
    double x = d * d * g->inv_two_var;
    /* |d| <= |a3| (pi/2 + gamma_c)^2 (pi/2 + 2 gamma_c) < 28: five turns suffice. */
    double dw = wrap_five(d);
    int near = fabs(d) <= MARSCHNER_PI;
    double e = vm_expm1(near ? -x : -dw * dw * g->inv_two_var);
    double omx = x > 1e-300 ? -e / x : 1.0;
    double near_v = omx * a3 * a3 * dist * dist * dist * far * far * g->inv_two_var;
    return near ? near_v : -e / dist;
}

/* One TRT root's share, added to acc0..2 where use: trt_weight (azimuthal.c) for
 * the bare lobe, past the caustic and at it, times A(2, h). */
VM_INLINE void lane_trt_root(const glint_params *g, double gamma, int use, double a1, double a3,
                             double gc, double sup, double c, double phi, double target,
                             double x, double eta_pp, double omx2, double eta2_minus_1,
                             double cos_tt, const double sigma_a[3], double *acc0, double *acc1,
                             double *acc2)
{
    double cos_g = exit_cubic_root_cos(2, c, a1, a3, phi, target, gamma);
    double slope = fabs(a1 + 3.0 * a3 * gamma * gamma);
    double bare = cos_g / (2.0 * (slope > BARE_SLOPE_FLOOR ? slope : BARE_SLOPE_FLOOR));
    double past = cos_g * sup * sup / (2.0 * slope);
    double fp = lane_suppressed(g, a3, fabs(gamma - gc), gamma + 2.0 * gc);
    double fm = lane_suppressed(g, a3, fabs(gamma + gc), gamma - 2.0 * gc);
    double at = cos_g * fp * fm / (6.0 * fabs(a3));
    /* The caustic's test as a comparison of doubles here: gcc 12 does not vectorise a
     * select on an int mask passed in. */
    double w_on = a1 >= 0.0 ? at : past;
    double w = g->on ? w_on : bare;
    double a0, a1c, a2;
    lane_attenuation(x, eta_pp, omx2, eta2_minus_1, cos_tt, 2, cos_g, sigma_a, &a0, &a1c, &a2);
    *acc0 = use ? *acc0 + w * a0 : *acc0;
    *acc1 = use ? *acc1 + w * a1c : *acc1;
    *acc2 = use ? *acc2 + w * a2 : *acc2;
}

/* refraction_init (attenuation.c) for one lane, into its block's arrays. */
VM_INLINE void lane_refraction_init(double eta, double eta_minus_1, double eta2_minus_1,
                                    double sin_td, double cos_td, double *x_out,
                                    double *eta_pp, double *cos_theta_t, double *one_minus_x2,
                                    double *cos_c, double *c_minus_pi6, double *c)
{
    double eta_minus_s = eta_minus_1 + cos_td * cos_td / (1.0 + sin_td);
    double root = sqrt(eta_minus_s * (eta + sin_td));
    double x = cos_td / root;
    *x_out = x;
    *eta_pp = eta * eta * x;
    *cos_theta_t = root / eta;
    double omx2 = eta2_minus_1 / (root * root);
    *one_minus_x2 = omx2;
    double cc = sqrt(omx2);
    *cos_c = cc;
    double d = vm_asin((x - 0.5) * (x + 0.5) / (0.86602540378443864676 * x + 0.5 * cc));
    *c_minus_pi6 = d;
    double c_low = vm_asin(x);
    *c = x >= 0.5 ? 0.52359877559829887308 + d : c_low;
}

/* One block's intermediates, structure of arrays. */
typedef struct cubic_block {
    block_geometry geo;
    double n[MARSCHNER_LOBE_COUNT][3][BLOCK], res[3][BLOCK];
    double cons[BLOCK]; /* the conserving glint's lobe, times 1 where t > 0 */
    /* refraction's fields, one array each */
    double x[BLOCK], eta_pp[BLOCK], cos_theta_t[BLOCK], one_minus_x2[BLOCK], c[BLOCK],
        c_minus_pi6[BLOCK], cos_c[BLOCK];
    double sin_td[BLOCK], cos_td[BLOCK];
    /* TRT's roots past the first, and its glint, between the passes */
    double trt_a1[BLOCK], trt_a3[BLOCK], trt_gc[BLOCK], trt_sup[BLOCK];
    double root1[BLOCK], root2[BLOCK], use1[BLOCK], use2[BLOCK], glint[3][BLOCK];
} cubic_block;

/* eval_item (eval.c) for the configurations simd_select gives this kernel. */
static void cubic_block_eval(const marschner_model_t *m, size_t n, const double *theta_i,
                             const double *phi_i, const double *theta_r, const double *phi_r,
                             double *rgb, double *lobes)
{
    const double eta = m->params.eta, eta_minus_1 = m->params.eta - 1.0;
    const double eta2_minus_1 = eta_minus_1 * (eta + 1.0);
    const glint_params *g = &m->glint;
    const int glints_on = g->on != 0;
    const double *sigma_a = m->sigma_a;
    const int on_r = m->lobe_on[MARSCHNER_LOBE_R], on_tt = m->lobe_on[MARSCHNER_LOBE_TT],
              on_trt = m->lobe_on[MARSCHNER_LOBE_TRT];
    const int conserve = glints_on && g->conserve;
    const double scale = conserve ? 0.0 : g->scale; /* the SCALE glint's k_G */
    const int deon = m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    block_in b;
    cubic_block cb;
    /* The azimuths through flat pointers, as power_view's tables (gcc 12 vectorises
     * these loads, not those of the nested struct's arrays). */
    double *phi_arr = cb.geo.phi, *gap_arr = cb.geo.gap;
    for (size_t first = 0; first < n; first += BLOCK) {
        size_t nb = n - first < BLOCK ? n - first : BLOCK;
        const int lanes = LANES_OF(nb);
        load_block(&b, nb, theta_i + first, phi_i + first, theta_r + first, phi_r + first, deon);
        /* Geometry (lanes.h), then the refraction at the angle N_p refracts at. */
        geometry_block(m, &b, lanes, &cb.geo);
        LANES {
            double sin_td = cb.geo.sin_n[l], cos_td = cb.geo.cos_n[l];
            cb.sin_td[l] = sin_td;
            cb.cos_td[l] = cos_td;
            lane_refraction_init(eta, eta_minus_1, eta2_minus_1, sin_td, cos_td, &cb.x[l],
                                 &cb.eta_pp[l], &cb.cos_theta_t[l], &cb.one_minus_x2[l],
                                 &cb.cos_c[l], &cb.c_minus_pi6[l], &cb.c[l]);
        }
        if (on_r) LANES {
            /* azimuthal_r: F cos(phi/2) / 4, cos(phi/2) = sin(gap/2). */
            double x = cb.x[l], eta_pp = cb.eta_pp[l], omx2 = cb.one_minus_x2[l];
            double cos_gi = vm_sin(0.5 * gap_arr[l]);
            double f, tf;
            fresnel_terms(x, eta_pp, omx2, eta2_minus_1, cos_gi, lane_cos_gamma_t(x, omx2, cos_gi),
                          &f, &tf);
            double nr = 0.25 * f * cos_gi;
            UNROLL for (int c = 0; c < 3; ++c) cb.n[MARSCHNER_LOBE_R][c][l] = nr;
        }
        if (on_tt) LANES {
            /* azimuthal_tt on the cubic map p = 1 (exit_cubic.c): a1 < 0 for
             * eta' > 2/sqrt(3), so one root, of the target phi - pi alone. */
            double x = cb.x[l], eta_pp = cb.eta_pp[l], omx2 = cb.one_minus_x2[l],
                   cos_tt = cb.cos_theta_t[l];
            double d = vm_asin((x - 0.86602540378443864676) * (x + 0.86602540378443864676) /
                               (0.5 * x + 0.86602540378443864676 * cb.cos_c[l]));
            double a1 = 6.0 * 1 / MARSCHNER_PI * d;
            double a3 = -8.0 * 1 * cb.c[l] / (MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI);
            double o_max = fabs(2.0 * 1 * cb.c[l] - MARSCHNER_PI);
            b.scalar[l] = a1 >= 0.0 ? 1.0 : b.scalar[l];
            double target = wrap_once(phi_arr[l] - MARSCHNER_PI);
            double gamma, x1, x2;
            int three;
            lane_cubic(a3, a1, -target, 1, &gamma, &x1, &x2, &three);
            int use = (fabs(target) <= o_max) & (fabs(gamma) <= MARSCHNER_HALF_PI);
            double cos_g = exit_cubic_root_cos(1, cb.c[l], a1, a3, phi_arr[l], target, gamma);
            double w = cos_g / (2.0 * fabs(a1 + 3.0 * a3 * gamma * gamma));
            double t0, t1, t2;
            lane_attenuation(x, eta_pp, omx2, eta2_minus_1, cos_tt, 1, cos_g, sigma_a, &t0, &t1, &t2);
            cb.n[MARSCHNER_LOBE_TT][0][l] = use ? 0.0 + w * t0 : 0.0;
            cb.n[MARSCHNER_LOBE_TT][1][l] = use ? 0.0 + w * t1 : 0.0;
            cb.n[MARSCHNER_LOBE_TT][2][l] = use ? 0.0 + w * t2 : 0.0;
        }
        /* TRT in two passes: the first root and the glint in every lane, then the
         * other two roots only in a block where some lane has three (a lone item
         * rarely does), added in eval_item's order, so that a lane's S does not
         * depend on its block. */
        int any_three = 0;
        if (on_trt) LANES {
            /* azimuthal_trt on the cubic map p = 2 (a circular fiber: simd_select). */
            double x = cb.x[l], eta_pp = cb.eta_pp[l], omx2 = cb.one_minus_x2[l],
                   cos_tt = cb.cos_theta_t[l];
            double a1 = 6.0 * 2 / MARSCHNER_PI * cb.c_minus_pi6[l];
            double a3 = -8.0 * 2 * cb.c[l] / (MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI);
            double o_end = 2.0 * 2 * cb.c[l] - MARSCHNER_PI;
            int caustic = a1 >= 0.0;
            double gc_any = sqrt(-a1 / (3.0 * a3));
            double gc = caustic ? gc_any : 0.0;
            double o_turn = 2.0 / 3.0 * a1 * gc;
            double phi_c = wrap_once(o_turn);
            double cos_gc = vm_cos(gc);
            double curvature = 6.0 * fabs(a3) * gc / (cos_gc * cos_gc);
            double o_max = fabs(o_end) > o_turn ? fabs(o_end) : o_turn;
            double phi = phi_arr[l];
            double target = wrap_once(phi - 2.0 * MARSCHNER_PI);
            /* The targets target -+ 2 pi (O beyond a half turn, eta' near 1) and a1 = 0
             * in rounding are left to the scalar path. */
            int other = o_max >= MARSCHNER_TWO_PI - fabs(target);
            b.scalar[l] = (other | (a1 == 0.0)) ? 1.0 : b.scalar[l];
            double t = glints_on ? 1.0 : 0.0, one_minus_t = glints_on ? 0.0 : 1.0;
            double s = (1.0 / x - 2.0) / g->fade;
            s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
            double fade = s * s * (3.0 - 2.0 * s);
            int fading = glints_on & (caustic == 0);
            one_minus_t = fading ? fade : one_minus_t;
            t = fading ? 1.0 - fade : t;
            double x0, x1, x2;
            int three;
            lane_cubic(a3, a1, -target, 0, &x0, &x1, &x2, &three);
            int in_range = fabs(target) <= o_max;
            /* Past the caustic: S = (1 - t) + t (1 - g/g0), the same for every root. */
            double sup = one_minus_t + t * -vm_expm1(-phi * phi * g->inv_two_var);
            double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0;
            lane_trt_root(g, x0, in_range & (fabs(x0) <= MARSCHNER_HALF_PI), a1, a3, gc,
                          sup, cb.c[l], phi, target, x, eta_pp, omx2, eta2_minus_1, cos_tt,
                          sigma_a, &acc0, &acc1, &acc2);
            cb.n[MARSCHNER_LOBE_TRT][0][l] = acc0;
            cb.n[MARSCHNER_LOBE_TRT][1][l] = acc1;
            cb.n[MARSCHNER_LOBE_TRT][2][l] = acc2;
            int u1 = in_range & three & (fabs(x1) <= MARSCHNER_HALF_PI);
            int u2 = in_range & three & (fabs(x2) <= MARSCHNER_HALF_PI);
            cb.use1[l] = u1 ? 1.0 : 0.0;
            cb.use2[l] = u2 ? 1.0 : 0.0;
            any_three |= u1 | u2;
            cb.root1[l] = x1;
            cb.root2[l] = x2;
            cb.trt_a1[l] = a1;
            cb.trt_a3[l] = a3;
            cb.trt_gc[l] = gc;
            cb.trt_sup[l] = sup;
            /* The glint: t k_G A(2, h_c) dh (g(phi - phi_c) + g(phi + phi_c)). */
            double dh_curved = 2.0 * sqrt(2.0 * g->width / curvature);
            double dh = curvature * g->limit * g->limit > 8.0 * g->width ? dh_curved : g->limit;
            double dp = wrap_once(phi - phi_c), dm = wrap_once(phi + phi_c);
            double e_p = vm_exp(-dp * dp * g->inv_two_var), e_m = vm_exp(-dm * dm * g->inv_two_var);
            double lobe = g->norm * (e_p + e_m);
            double g0, g1, g2;
            lane_attenuation(x, eta_pp, omx2, eta2_minus_1, cos_tt, 2, cos_gc, sigma_a, &g0, &g1, &g2);
            /* Where the scalar path adds no glint (t = 0 or k_G = 0) the weight is 0 and
             * the finite A(2, h_c) adds an exact 0 to the non-negative sum; CONSERVE
             * adds its glint below (scale 0 here). */
            double weight = t * scale * dh * lobe;
            cb.glint[0][l] = weight * g0;
            cb.glint[1][l] = weight * g1;
            cb.glint[2][l] = weight * g2;
            /* conserved_glint's wrapped Gaussians normalised by erf, where t > 0 */
            cb.cons[l] = (t > 0.0 ? 1.0 : 0.0) * g->norm * g->inv_two_erf * (e_p + e_m);
        }
        if (on_trt && any_three) LANES {
            double acc0 = cb.n[MARSCHNER_LOBE_TRT][0][l], acc1 = cb.n[MARSCHNER_LOBE_TRT][1][l],
                   acc2 = cb.n[MARSCHNER_LOBE_TRT][2][l];
            double x = cb.x[l], eta_pp = cb.eta_pp[l], omx2 = cb.one_minus_x2[l],
                   cos_tt = cb.cos_theta_t[l];
            double a1 = cb.trt_a1[l], a3 = cb.trt_a3[l], gc = cb.trt_gc[l], sup = cb.trt_sup[l];
            double phi = phi_arr[l], target = wrap_once(phi - 2.0 * MARSCHNER_PI), c = cb.c[l];
            lane_trt_root(g, cb.root1[l], cb.use1[l] > 0.0, a1, a3, gc, sup, c, phi, target, x,
                          eta_pp, omx2, eta2_minus_1, cos_tt, sigma_a, &acc0, &acc1, &acc2);
            lane_trt_root(g, cb.root2[l], cb.use2[l] > 0.0, a1, a3, gc, sup, c, phi, target, x,
                          eta_pp, omx2, eta2_minus_1, cos_tt, sigma_a, &acc0, &acc1, &acc2);
            cb.n[MARSCHNER_LOBE_TRT][0][l] = acc0 + cb.glint[0][l];
            cb.n[MARSCHNER_LOBE_TRT][1][l] = acc1 + cb.glint[1][l];
            cb.n[MARSCHNER_LOBE_TRT][2][l] = acc2 + cb.glint[2][l];
        }
        else if (on_trt) LANES {
            UNROLL for (int c = 0; c < 3; ++c) cb.n[MARSCHNER_LOBE_TRT][c][l] += cb.glint[c][l];
        }
        if (on_trt && conserve)
            conserved_glint_block(m, &cb.geo, cb.cons, lanes, cb.n[MARSCHNER_LOBE_TRT]);
        residual_block(m, &cb.geo, lanes, cb.res);
        write_block(m, &b, nb, first, cb.geo.mp, cb.n, cb.res, rgb, lobes);
    }
}

const simd_kernels ISA_NAME(simd_kernels) = {STR(SIMD_ISA), kajiya_kay_block, cubic_block_eval,
                                             ISA_NAME(exact_block_eval), ISA_NAME(dirs_angles),
                                             &ISA_NAME(table_kernel)};

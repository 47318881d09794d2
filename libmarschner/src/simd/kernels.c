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
#include "cubic.h"
#include "eval_internal.h"
#include "exit_cubic_edge.h"
#include "exit_cubic_map.h"
#include "kajiya_kay.h"
#include "kernels.h"
#include "model_internal.h"
#include "numeric.h"
#include "table_kernel.h"
#include "vmath.h"

#include "lanes.h"

/* ---- Kajiya-Kay ---------------------------------------------------------- */

/* eval_kajiya_kay (eval.c): S = K_d + K_s sin^p(T, H) (kajiya_kay.h). */
static void kajiya_kay_block(const marschner_model_t *m, size_t n, const double *theta_i,
                             const double *phi_i, const double *theta_r, const double *phi_r,
                             double *rgb, double *lobes, eval_azimuths *za)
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
            spec[l] = kajiya_kay_specular(b.ti[l], b.tr[l], gap, half_p);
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
        if (za) /* the proposal is the cosine-weighted draw's: nothing to take */
            for (size_t l = 0; l < nb; ++l) za[first + l].ok = 0;
        fix_scalar_lanes(m, &b, nb, first, rgb, lobes, za);
    }
}

/* ---- The cubic circular fiber ------------------------------------------- */

/* One TRT root's share, added to acc0..2 where use: trt_root_weight (azimuthal.h)
 * times A(2, h). */
VM_INLINE void lane_trt_root(const glint_params *g, double gamma, int use, double a1, double a3,
                             double gc, double sup, double c, double phi, double target,
                             double x, double eta_pp, double omx2, double eta2_minus_1,
                             double cos_tt, const double sigma_a[3], double *acc0, double *acc1,
                             double *acc2, double *path_cos, double *path_slope)
{
    double cos_g = exit_cubic_root_cos(2, c, a1, a3, phi, target, gamma);
    double slope = fabs(exit_cubic_slope(a1, a3, gamma));
    *path_cos = use ? cos_g : 0.0; /* for the sampler's density (block_densities) */
    *path_slope = slope;
    /* The caustic's test as a comparison of doubles: gcc 12 does not vectorise a
     * select on an int mask passed in. */
    double w = trt_root_weight(g, a1 >= 0.0 ? 1.0 : 0.0, slope, 0.0, cos_g, sup,
                               cubic_caustic_weight(g, a3, gc, gamma, cos_g));
    double a0, a1c, a2;
    attenuation_terms(x, eta_pp, omx2, eta2_minus_1, cos_tt, 2, cos_g, sigma_a, &a0, &a1c, &a2);
    *acc0 = use ? *acc0 + w * a0 : *acc0;
    *acc1 = use ? *acc1 + w * a1c : *acc1;
    *acc2 = use ? *acc2 + w * a2 : *acc2;
}

/* One block's intermediates, structure of arrays. */
typedef struct cubic_block {
    block_geometry geo;
    double n[MARSCHNER_LOBE_COUNT][3][BLOCK], res[3][BLOCK];
    double cons[BLOCK]; /* the conserving glint's lobe, times 1 where t > 0 */
    /* refraction's fields, one array each */
    double x[BLOCK], eta_pp[BLOCK], cos_theta_t[BLOCK], one_minus_x2[BLOCK], c[BLOCK],
        c_minus_pi6[BLOCK], cos_c[BLOCK];
    /* TRT's roots past the first, and its glint, between the passes */
    double trt_a1[BLOCK], trt_a3[BLOCK], trt_gc[BLOCK], trt_sup[BLOCK];
    double root1[BLOCK], root2[BLOCK], use1[BLOCK], use2[BLOCK], glint[3][BLOCK];
    block_densities dens;
} cubic_block;

/* eval_item (eval.c) for the configurations simd_select gives this kernel. */
static void cubic_block_eval(const marschner_model_t *m, size_t n, const double *theta_i,
                             const double *phi_i, const double *theta_r, const double *phi_r,
                             double *rgb, double *lobes, eval_azimuths *za)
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
            refraction_terms(eta, eta_minus_1, sin_td, cos_td, &cb.x[l], &cb.eta_pp[l],
                             &cb.cos_theta_t[l], &cb.one_minus_x2[l], &cb.cos_c[l],
                             &cb.c_minus_pi6[l], &cb.c[l]);
        }
        if (on_r) LANES {
            double nr = azimuthal_r_terms(cb.x[l], cb.eta_pp[l], cb.one_minus_x2[l], eta2_minus_1,
                                          gap_arr[l]);
            UNROLL for (int c = 0; c < 3; ++c) cb.n[MARSCHNER_LOBE_R][c][l] = nr;
        }
        if (on_tt) LANES {
            /* azimuthal_tt on the cubic map p = 1 (exit_cubic.c): a1 < 0 for
             * eta' > 2/sqrt(3), so one root, of the target phi - pi alone. */
            double x = cb.x[l], eta_pp = cb.eta_pp[l], omx2 = cb.one_minus_x2[l],
                   cos_tt = cb.cos_theta_t[l];
            double a1, a3, o_end;
            exit_cubic_terms(1, x, cb.cos_c[l], cb.c[l], 0.0, &a1, &a3, &o_end);
            double o_max = fabs(o_end);
            b.scalar[l] = a1 >= 0.0 ? 1.0 : b.scalar[l];
            double target = wrap_once(phi_arr[l] - MARSCHNER_PI);
            double gamma, x1, x2;
            int three;
            cubic_depressed_roots(a3, a1, -target, CUBIC_SINH_FORM, &gamma, &x1, &x2, &three);
            int use = (fabs(target) <= o_max) & (fabs(gamma) <= MARSCHNER_HALF_PI);
            double cos_g = exit_cubic_root_cos(1, cb.c[l], a1, a3, phi_arr[l], target, gamma);
            double slope = exit_cubic_slope(a1, a3, gamma);
            double w = cos_g / (2.0 * fabs(slope));
            cb.dens.tt_cos[l] = use ? cos_g : 0.0;
            cb.dens.tt_slope[l] = slope;
            double t0, t1, t2;
            attenuation_terms(x, eta_pp, omx2, eta2_minus_1, cos_tt, 1, cos_g, sigma_a, &t0,
                              &t1, &t2);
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
            double a1, a3, o_end;
            exit_cubic_terms(2, x, cb.cos_c[l], cb.c[l], cb.c_minus_pi6[l], &a1, &a3, &o_end);
            int caustic = a1 >= 0.0;
            double gc, o_turn, cos_gc, curvature;
            exit_cubic_caustic(a1, a3, caustic, &gc, &o_turn, &cos_gc, &curvature);
            double phi_c = wrap_once(o_turn);
            double o_max = fabs(o_end) > o_turn ? fabs(o_end) : o_turn;
            double phi = phi_arr[l];
            double target = wrap_once(phi - 2.0 * MARSCHNER_PI);
            /* The targets target -+ 2 pi (O beyond a half turn, eta' near 1) and a1 = 0
             * in rounding are left to the scalar path. */
            int other = o_max >= MARSCHNER_TWO_PI - fabs(target);
            b.scalar[l] = (other | (a1 == 0.0)) ? 1.0 : b.scalar[l];
            double one_minus_t, t = glint_fade(g, caustic ? 1.0 : 0.0, x, &one_minus_t);
            double x0, x1, x2;
            int three;
            cubic_depressed_roots(a3, a1, -target, CUBIC_EVERY_FORM, &x0, &x1, &x2, &three);
            int in_range = fabs(target) <= o_max;
            /* Past the caustic: S = (1 - t) + t (1 - g/g0), the same for every root. */
            double sup = glint_suppression_past(g, t, one_minus_t, phi);
            double acc0 = 0.0, acc1 = 0.0, acc2 = 0.0, path_cos, path_slope;
            lane_trt_root(g, x0, in_range & (fabs(x0) <= MARSCHNER_HALF_PI), a1, a3, gc,
                          sup, cb.c[l], phi, target, x, eta_pp, omx2, eta2_minus_1, cos_tt,
                          sigma_a, &acc0, &acc1, &acc2, &path_cos, &path_slope);
            cb.dens.trt_cos[0][l] = path_cos;
            cb.dens.trt_slope[0][l] = path_slope;
            cb.dens.trt_cos[1][l] = cb.dens.trt_cos[2][l] = 0.0;
            cb.dens.trt_slope[1][l] = cb.dens.trt_slope[2][l] = 1.0;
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
            double dh = glint_extent_at(g, curvature);
            cb.dens.glint_t[l] = t;
            cb.dens.glint_dh[l] = dh;
            cb.dens.phi_c[l] = phi_c;
            double e_p, e_m;
            glint_gaussians(g, phi, phi_c, &e_p, &e_m);
            double lobe = glint_lobe(g, e_p, e_m);
            double g0, g1, g2;
            attenuation_terms(x, eta_pp, omx2, eta2_minus_1, cos_tt, 2, cos_gc, sigma_a, &g0,
                              &g1, &g2);
            /* Where the scalar path adds no glint (t = 0 or k_G = 0) the weight is 0 and
             * the finite A(2, h_c) adds an exact 0 to the non-negative sum; CONSERVE
             * adds its glint below (scale 0 here). */
            double weight = t * scale * dh * lobe;
            cb.glint[0][l] = weight * g0;
            cb.glint[1][l] = weight * g1;
            cb.glint[2][l] = weight * g2;
            /* conserved_glint's wrapped Gaussians normalised by erf, where t > 0 */
            cb.cons[l] = (t > 0.0 ? 1.0 : 0.0) * glint_conserved_lobe(g, e_p, e_m);
        }
        if (on_trt && any_three) LANES {
            double acc0 = cb.n[MARSCHNER_LOBE_TRT][0][l], acc1 = cb.n[MARSCHNER_LOBE_TRT][1][l],
                   acc2 = cb.n[MARSCHNER_LOBE_TRT][2][l];
            double x = cb.x[l], eta_pp = cb.eta_pp[l], omx2 = cb.one_minus_x2[l],
                   cos_tt = cb.cos_theta_t[l];
            double a1 = cb.trt_a1[l], a3 = cb.trt_a3[l], gc = cb.trt_gc[l], sup = cb.trt_sup[l];
            double phi = phi_arr[l], target = wrap_once(phi - 2.0 * MARSCHNER_PI), c = cb.c[l];
            double cos1, slope1, cos2, slope2;
            lane_trt_root(g, cb.root1[l], cb.use1[l] > 0.0, a1, a3, gc, sup, c, phi, target, x,
                          eta_pp, omx2, eta2_minus_1, cos_tt, sigma_a, &acc0, &acc1, &acc2,
                          &cos1, &slope1);
            lane_trt_root(g, cb.root2[l], cb.use2[l] > 0.0, a1, a3, gc, sup, c, phi, target, x,
                          eta_pp, omx2, eta2_minus_1, cos_tt, sigma_a, &acc0, &acc1, &acc2,
                          &cos2, &slope2);
            cb.dens.trt_cos[1][l] = cos1;
            cb.dens.trt_slope[1][l] = slope1;
            cb.dens.trt_cos[2][l] = cos2;
            cb.dens.trt_slope[2][l] = slope2;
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
        if (za) write_densities(m, &cb.geo, &cb.dens, lanes, nb, first, za);
        write_block(m, &b, nb, first, cb.geo.mp, cb.n, cb.res, rgb, lobes, za);
    }
}

#if defined(__AVX512F__)
#define SIMD_WIDTH 8
#elif defined(__AVX2__)
#define SIMD_WIDTH 4
#else
#define SIMD_WIDTH 2
#endif

const simd_kernels ISA_NAME(simd_kernels) = {STR(SIMD_ISA),
                                             SIMD_WIDTH,
                                             kajiya_kay_block,
                                             cubic_block_eval,
                                             ISA_NAME(exact_block_eval),
                                             ISA_NAME(dirs_angles),
                                             &ISA_NAME(table_kernel),
                                             &ISA_NAME(proposal_kernel)};

/* The vector kernel of the exact Snell map (exit_exact.c) on a circular fiber with
 * the paper's Gaussian M_p, glints scaled by k_G or off: eval_item's formulas over
 * blocks of items, as kernels.c's cubic kernel, with the roots of O(gamma) found by
 * the scalar path's safeguarded Newton iteration in u = pi/2 - gamma, stepped in
 * every lane of a block until each has stopped, at most EXACT_MAX_ITERS times. Each
 * root has a fixed slot with its bracket (TT: one; TRT: the two sides of the caustic
 * for |target|, the piece before it for -|target|); a slot in use whose iteration
 * has not stopped by then marks its lane for eval_item after the block. */
#include <float.h>
#include <math.h>
#include <stddef.h>

#include "azimuthal.h"
#include "exit_exact_map.h"
#include "kernels.h"
#include "lanes.h"

/* The most safeguarded Newton steps a root takes here. From the starts below a block
 * of uniform directions stops within 4 to 7 (docs/simd.md); lanes beyond go to
 * eval_item, which takes the same steps on (exit_exact.c) to the same root. */
#define EXACT_MAX_ITERS 12

/* One root's iteration state per lane (exact_root_start, exit_exact_map.h): u,
 * bracket [a, b], the residual fa at a, the target, done (1 where the lane has
 * stopped or the slot is not in use) and use (1: the lane has this root). */
typedef struct root_slot {
    double u[BLOCK], a[BLOCK], b[BLOCK], fa[BLOCK], target[BLOCK], done[BLOCK], use[BLOCK];
} root_slot;

VM_INLINE void lane_root_start(root_slot *r, int l, double ulo, double uhi, double olo,
                               double ohi, double target, double use, double guess)
{
    exact_root_start(ulo, uhi, olo, ohi, target, use, guess, &r->u[l], &r->a[l], &r->b[l],
                     &r->fa[l], &r->done[l]);
    r->target[l] = target;
    r->use[l] = use;
}

/* Steps every lane of slot r until all have stopped or EXACT_MAX_ITERS: a lane's u
 * depends on its own steps alone, never on the block's. */
static void solve_slot(int p, const double *x, const double *omx2, root_slot *r, int lanes)
{
    for (int it = 0; it < EXACT_MAX_ITERS; ++it) {
        double left = 0.0;
        if (it == 0) { /* a slot no lane uses takes no step */
            _Pragma("omp simd reduction(+ : left)") for (int l = 0; l < lanes; ++l) left +=
                1.0 - r->done[l];
            if (left == 0.0) break;
            left = 0.0;
        }
        if (p == 1) {
            _Pragma("omp simd reduction(+ : left)") for (int l = 0; l < lanes; ++l) {
                exact_root_step(1, x[l], omx2[l], r->target[l], &r->u[l], &r->a[l], &r->b[l],
                                &r->fa[l], &r->done[l]);
                left += 1.0 - r->done[l];
            }
        } else {
            _Pragma("omp simd reduction(+ : left)") for (int l = 0; l < lanes; ++l) {
                exact_root_step(2, x[l], omx2[l], r->target[l], &r->u[l], &r->a[l], &r->b[l],
                                &r->fa[l], &r->done[l]);
                left += 1.0 - r->done[l];
            }
        }
        if (left == 0.0) break;
    }
}

/* One block's intermediates, structure of arrays. */
typedef struct exact_block {
    block_geometry geo;
    double n[MARSCHNER_LOBE_COUNT][3][BLOCK], res[3][BLOCK];
    double cons[BLOCK]; /* the conserving glint's lobe, times 1 where t > 0 */
    double x[BLOCK], eta_pp[BLOCK], cos_theta_t[BLOCK], one_minus_x2[BLOCK];
    /* TRT's map per lane, between its stages */
    double caustic[BLOCK], phi_c[BLOCK], curvature[BLOCK], cos_gc[BLOCK];
    root_slot tt, trt[3];
    /* TRT's suppressions and glint, between its passes */
    double s_past[BLOCK], sp[BLOCK], sm[BLOCK], glint[3][BLOCK];
    block_densities dens;
} exact_block;

/* Whether any lane of the block uses slot r. */
static int slot_used(const root_slot *r, int lanes)
{
    double used = 0.0;
    _Pragma("omp simd reduction(+ : used)") for (int l = 0; l < lanes; ++l) used += r->use[l];
    return used != 0.0;
}

/* One TRT root's share cos gamma / (2 |dphi/dgamma|) times its suppression
 * (trt_weight, azimuthal.c, exact map), times A(2, h), added where use. */
VM_INLINE void lane_trt_root(const glint_params *g, double u, double use, double caustic,
                             double s_past, double sp, double sm, double x, double eta_pp, double omx2,
                             double eta2_minus_1, double cos_tt, const double sigma_a[3],
                             double *acc0, double *acc1, double *acc2, double *path_cos,
                             double *path_slope)
{
    double cg = vm_sin(u);
    double ct = cos_gamma_t_terms(x, omx2, cg);
    double slope = fabs(exit_exact_slope(2, x, omx2, cg, ct));
    *path_cos = use != 0.0 ? cg : 0.0; /* for the sampler's density (block_densities) */
    *path_slope = slope;
    double w = trt_root_weight(g, caustic, slope, 2.0 - 4.0 * x, cg, s_past,
                               exact_caustic_weight(slope, cg, sp, sm));
    double a0, a1, a2;
    attenuation_terms(x, eta_pp, omx2, eta2_minus_1, cos_tt, 2, cg, sigma_a, &a0, &a1, &a2);
    *acc0 = use != 0.0 ? *acc0 + w * a0 : *acc0;
    *acc1 = use != 0.0 ? *acc1 + w * a1 : *acc1;
    *acc2 = use != 0.0 ? *acc2 + w * a2 : *acc2;
}

/* eval_item (eval.c) for the configurations simd_select gives this kernel. */
void ISA_NAME(exact_block_eval)(const marschner_model_t *m, size_t n, const double *theta_i,
                                const double *phi_i, const double *theta_r,
                                const double *phi_r, double *rgb, double *lobes,
                                eval_azimuths *za)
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
    exact_block eb;
    /* The azimuths through flat pointers, as power_view's tables (gcc 12 vectorises
     * these loads, not those of the nested struct's arrays). */
    double *phi_arr = eb.geo.phi, *gap_arr = eb.geo.gap;
    for (size_t first = 0; first < n; first += BLOCK) {
        size_t nb = n - first < BLOCK ? n - first : BLOCK;
        const int lanes = LANES_OF(nb);
        load_block(&b, nb, theta_i + first, phi_i + first, theta_r + first, phi_r + first, deon);
        /* Geometry (lanes.h), then the refraction at the angle N_p refracts at. */
        geometry_block(m, &b, lanes, &eb.geo);
        LANES {
            double sin_td = eb.geo.sin_n[l], cos_td = eb.geo.cos_n[l];
            double cos_c, c_minus_pi6, c; /* the cubic map's, unused: computed not at all */
            refraction_terms(eta, eta_minus_1, sin_td, cos_td, &eb.x[l], &eb.eta_pp[l],
                             &eb.cos_theta_t[l], &eb.one_minus_x2[l], &cos_c, &c_minus_pi6, &c);
        }
        if (on_r) LANES {
            double nr = azimuthal_r_terms(eb.x[l], eb.eta_pp[l], eb.one_minus_x2[l], eta2_minus_1,
                                          gap_arr[l]);
            UNROLL for (int c = 0; c < 3; ++c) eb.n[MARSCHNER_LOBE_R][c][l] = nr;
        }
        if (on_tt) {
            /* azimuthal_tt on the exact map p = 1: O runs monotonically from O(pi/2)
             * < 0 to O(0) = 0 on gamma >= 0, so the one root is that of -|phi - pi|
             * (the side of gamma does not enter N). */
            LANES {
                double slope0;
                double o_end = exit_exact_odd(1, eb.x[l], eb.one_minus_x2[l], 0.0, &slope0);
                double target = -fabs(wrap_once(phi_arr[l] - MARSCHNER_PI));
                double use = target >= (o_end < 0.0 ? o_end : 0.0) ? 1.0 : 0.0;
                /* dO/du at the edge and at gamma = 0 */
                double guess = exact_inverse_hermite(0.0, MARSCHNER_HALF_PI, o_end, 0.0, -slope0,
                                                    exit_exact_centre_slope(1, eb.x[l],
                                                                            eb.one_minus_x2[l]),
                                                    target);
                lane_root_start(&eb.tt, l, 0.0, MARSCHNER_HALF_PI, o_end, 0.0, target, use, guess);
            }
            solve_slot(1, eb.x, eb.one_minus_x2, &eb.tt, lanes);
            LANES {
                double x = eb.x[l], eta_pp = eb.eta_pp[l], omx2 = eb.one_minus_x2[l],
                       cos_tt = eb.cos_theta_t[l];
                double use = eb.tt.use[l], u = eb.tt.u[l];
                b.scalar[l] = use * (1.0 - eb.tt.done[l]) != 0.0 ? 1.0 : b.scalar[l];
                double cg = vm_sin(u);
                double ct = cos_gamma_t_terms(x, omx2, cg);
                double slope = exit_exact_slope(1, x, omx2, cg, ct);
                double w = cg / (2.0 * fabs(slope));
                eb.dens.tt_cos[l] = use != 0.0 ? cg : 0.0;
                eb.dens.tt_slope[l] = slope;
                double t0, t1, t2;
                attenuation_terms(x, eta_pp, omx2, eta2_minus_1, cos_tt, 1, cg, sigma_a, &t0,
                                  &t1, &t2);
                eb.n[MARSCHNER_LOBE_TT][0][l] = use != 0.0 ? 0.0 + w * t0 : 0.0;
                eb.n[MARSCHNER_LOBE_TT][1][l] = use != 0.0 ? 0.0 + w * t1 : 0.0;
                eb.n[MARSCHNER_LOBE_TT][2][l] = use != 0.0 ? 0.0 + w * t2 : 0.0;
            }
        }
        if (on_trt) LANES {
            /* azimuthal_trt on the exact map p = 2 (exit_exact_init, exit_exact_roots),
             * glints scaled by k_G or off. */
            double x = eb.x[l], omx2 = eb.one_minus_x2[l];
            double slope0;
            double o_end = exit_exact_odd(2, x, omx2, 0.0, &slope0);
            double caustic = x >= 0.5 ? 1.0 : 0.0;
            double hc, cgc, uc_any, curv_any; /* exit_exact_init's, selected by caustic */
            exit_exact_caustic(x, omx2, &hc, &cgc, &uc_any, &curv_any);
            double u_c = caustic != 0.0 ? uc_any : MARSCHNER_HALF_PI;
            double slope_c;
            double o_turn_any = exit_exact_odd(2, x, omx2, u_c, &slope_c);
            double o_turn = caustic != 0.0 ? o_turn_any : 0.0;
            double phi_c = wrap_once(o_turn);
            double curvature = caustic != 0.0 ? curv_any : 0.0;
            double cos_gc = caustic != 0.0 ? cgc : 1.0;
            double phi = phi_arr[l];
            double base = wrap_once(phi - 2.0 * MARSCHNER_PI);
            double abase = fabs(base);
            /* The targets base -+ 2 pi (O beyond a half turn, eta' near 1) are left
             * to the scalar path. */
            double o_max = fabs(o_end) > o_turn ? fabs(o_end) : o_turn;
            b.scalar[l] = o_max >= MARSCHNER_TWO_PI - abase ? 1.0 : b.scalar[l];
            /* Slot A: past the caustic, u in [u_c, pi/2], O from o_turn to 0, target
             * |base|. Slot B: before it, u in [0, u_c], O from o_end to o_turn, the
             * same target. Slot C: -|base| on [0, u_c], or without a caustic on the
             * one piece [0, pi/2] from o_end to 0. */
            double lo_b = o_end < o_turn ? o_end : o_turn, hi_b = o_end < o_turn ? o_turn : o_end;
            double use_a =
                caustic * EXACT_FLAG(u_c < MARSCHNER_HALF_PI) * EXACT_FLAG(abase <= o_turn);
            double use_b = caustic * EXACT_FLAG(u_c > 0.0) * EXACT_FLAG(abase >= lo_b) *
                           EXACT_FLAG(abase <= hi_b);
            double uhi_c = u_c, ohi_c = o_turn;
            double lo_c = caustic != 0.0 ? lo_b : (o_end < 0.0 ? o_end : 0.0);
            double hi_c = caustic != 0.0 ? hi_b : (o_end < 0.0 ? 0.0 : o_end);
            /* gamma = 0 counts once: with the piece ending at pi/2 (eta' = 2, gamma_c
             * = 0) slot B holds it. */
            double twice =
                caustic * EXACT_FLAG(abase == 0.0) * EXACT_FLAG(uhi_c == MARSCHNER_HALF_PI);
            double use_c = EXACT_FLAG(uhi_c > 0.0) * EXACT_FLAG(-abase >= lo_c) *
                           EXACT_FLAG(-abase <= hi_c) * (1.0 - twice);
            double guess_a = exact_caustic_start(u_c, MARSCHNER_HALF_PI, o_turn, 0.0, abase);
            double guess_b = exact_caustic_start(u_c, 0.0, o_turn, o_end, abase);
            /* dO/du at the edge and at gamma = 0 without a caustic */
            double guess_c = caustic != 0.0
                                 ? exact_caustic_start(u_c, 0.0, o_turn, o_end, -abase)
                                 : exact_inverse_hermite(0.0, MARSCHNER_HALF_PI, o_end, 0.0,
                                                        -slope0,
                                                        exit_exact_centre_slope(2, x, omx2),
                                                        -abase);
            lane_root_start(&eb.trt[0], l, u_c, MARSCHNER_HALF_PI, o_turn, 0.0, abase, use_a,
                            guess_a);
            lane_root_start(&eb.trt[1], l, 0.0, u_c, o_end, o_turn, abase, use_b, guess_b);
            lane_root_start(&eb.trt[2], l, 0.0, uhi_c, o_end, ohi_c, -abase, use_c, guess_c);
            eb.caustic[l] = caustic;
            eb.phi_c[l] = phi_c;
            eb.curvature[l] = curvature;
            eb.cos_gc[l] = cos_gc;
        }
        if (on_trt)
            for (int k = 0; k < 3; ++k) solve_slot(2, eb.x, eb.one_minus_x2, &eb.trt[k], lanes);
        if (on_trt) LANES {
            double x = eb.x[l], eta_pp = eb.eta_pp[l], omx2 = eb.one_minus_x2[l],
                   cos_tt = eb.cos_theta_t[l];
            double caustic = eb.caustic[l], phi_c = eb.phi_c[l], curvature = eb.curvature[l],
                   cos_gc = eb.cos_gc[l], phi = phi_arr[l];
            double use_a = eb.trt[0].use[l], use_b = eb.trt[1].use[l], use_c = eb.trt[2].use[l];
            double unconverged = use_a * (1.0 - eb.trt[0].done[l]) +
                                 use_b * (1.0 - eb.trt[1].done[l]) +
                                 use_c * (1.0 - eb.trt[2].done[l]);
            b.scalar[l] = unconverged != 0.0 ? 1.0 : b.scalar[l];
            double one_minus_t, t = glint_fade(g, caustic, x, &one_minus_t);
            /* trt_weight's suppressions: past eta' = 2 (1 - t) + t (1 - g/g0); with
             * a caustic (1 - g(phi - phi_c)/g0)(1 - g(phi + phi_c)/g0). */
            double s_past = glint_suppression_past(g, t, one_minus_t, phi);
            double sp, sm;
            glint_suppressions(g, phi, phi_c, &sp, &sm);
            eb.s_past[l] = s_past;
            eb.sp[l] = sp;
            eb.sm[l] = sm;
            /* The glint: t k_G A(2, h_c) dh (g(phi - phi_c) + g(phi + phi_c)). */
            double dh = glint_extent_at(g, curvature);
            eb.dens.glint_t[l] = t;
            eb.dens.glint_dh[l] = dh;
            eb.dens.phi_c[l] = phi_c;
            UNROLL for (int k = 0; k < 3; ++k) {
                eb.dens.trt_cos[k][l] = 0.0; /* slots no lane of the block uses */
                eb.dens.trt_slope[k][l] = 1.0;
            }
            double e_p, e_m;
            glint_gaussians(g, phi, phi_c, &e_p, &e_m);
            double lobe = glint_lobe(g, e_p, e_m);
            double g0, g1, g2;
            attenuation_terms(x, eta_pp, omx2, eta2_minus_1, cos_tt, 2, cos_gc, sigma_a, &g0,
                              &g1, &g2);
            /* CONSERVE adds its glint below (scale 0 here) */
            double weight = t * scale * dh * lobe;
            eb.glint[0][l] = weight * g0;
            eb.glint[1][l] = weight * g1;
            eb.glint[2][l] = weight * g2;
            UNROLL for (int c = 0; c < 3; ++c) eb.n[MARSCHNER_LOBE_TRT][c][l] = 0.0;
            /* conserved_glint's wrapped Gaussians normalised by erf, where t > 0 */
            eb.cons[l] = (t > 0.0 ? 1.0 : 0.0) * glint_conserved_lobe(g, e_p, e_m);
        }
        /* The roots in slots B, A, C (eval_item's order), each slot only where some
         * lane of the block uses it (a lone item uses one or two): a lane's S does not
         * depend on its block. */
        static const int slot_order[3] = {1, 0, 2};
        for (int k = 0; on_trt && k < 3; ++k) {
            const root_slot *r = &eb.trt[slot_order[k]];
            if (!slot_used(r, lanes)) continue;
            double *path_cos = eb.dens.trt_cos[k], *path_slope = eb.dens.trt_slope[k];
            LANES {
                double acc0 = eb.n[MARSCHNER_LOBE_TRT][0][l], acc1 = eb.n[MARSCHNER_LOBE_TRT][1][l],
                       acc2 = eb.n[MARSCHNER_LOBE_TRT][2][l], pc, ps;
                lane_trt_root(g, r->u[l], r->use[l], eb.caustic[l], eb.s_past[l], eb.sp[l],
                              eb.sm[l], eb.x[l], eb.eta_pp[l], eb.one_minus_x2[l], eta2_minus_1,
                              eb.cos_theta_t[l], sigma_a, &acc0, &acc1, &acc2, &pc, &ps);
                path_cos[l] = pc;
                path_slope[l] = ps;
                eb.n[MARSCHNER_LOBE_TRT][0][l] = acc0;
                eb.n[MARSCHNER_LOBE_TRT][1][l] = acc1;
                eb.n[MARSCHNER_LOBE_TRT][2][l] = acc2;
            }
        }
        if (on_trt) LANES {
            UNROLL for (int c = 0; c < 3; ++c) eb.n[MARSCHNER_LOBE_TRT][c][l] += eb.glint[c][l];
        }
        if (on_trt && conserve)
            conserved_glint_block(m, &eb.geo, eb.cons, lanes, eb.n[MARSCHNER_LOBE_TRT]);
        residual_block(m, &eb.geo, lanes, eb.res);
        if (za) write_densities(m, &eb.geo, &eb.dens, lanes, nb, first, za);
        write_block(m, &b, nb, first, eb.geo.mp, eb.n, eb.res, rgb, lobes, za);
    }
}

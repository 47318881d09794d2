/* The lane helpers the vector kernels share (kernels.c, exact_kernel.c): blocks in
 * structure-of-arrays form, the azimuth, and the scalar fallback (the physics is the
 * scalar path's own inline forms). Included once per kernel file, compiled with that
 * file's ISA. Internal. */
#ifndef MARSCHNER_SIMD_LANES_H
#define MARSCHNER_SIMD_LANES_H

#include <math.h>
#include <stddef.h>

#include "attenuation.h"
#include "eval_internal.h"
#include "lane_geometry.h"
#include "lane_loop.h"
#include "model_internal.h"
#include "numeric.h"
#include "power.h"
#include "vmath.h"

/* One block's inputs, the tail padded with a harmless direction, and the two
 * directions in the order the model's formulas take them: (omega_i, omega_r), or
 * with d'Eon's lobe, normalised at the eye, (omega_r, omega_i) (eval.c). */
typedef struct block_in {
    double ti[BLOCK], pi[BLOCK], tr[BLOCK], pr[BLOCK];
    double at[BLOCK], ap[BLOCK], bt[BLOCK], bp[BLOCK]; /* first and second, swapped or not */
    double scalar[BLOCK]; /* 1: evaluate this lane with eval_item afterwards */
} block_in;

static void load_block(block_in *b, size_t nb, const double *ti, const double *pi,
                       const double *tr, const double *pr, int swap)
{
    for (size_t l = 0; l < BLOCK; ++l) {
        int in = l < nb;
        b->ti[l] = in ? ti[l] : 0.0;
        b->pi[l] = in ? pi[l] : 0.0;
        b->tr[l] = in ? tr[l] : 0.0;
        b->pr[l] = in ? pr[l] : 1.0;
        b->at[l] = swap ? b->tr[l] : b->ti[l];
        b->ap[l] = swap ? b->pr[l] : b->pi[l];
        b->bt[l] = swap ? b->ti[l] : b->tr[l];
        b->bp[l] = swap ? b->pi[l] : b->pr[l];
    }
}

/* What every Marschner kernel forms first, per lane: the relative azimuth and its
 * gap to pi (lane_azimuth), each lobe's factor of N_p (M_p / cos^2 theta_d, or d'Eon's
 * 2 M_p / cos theta_b), the residual lobe's over 2 pi, and the angle N_p refracts at
 * as its |sin|, cos and itself (theta_d; d'Eon's: the first angle, the eye's). */
typedef struct block_geometry {
    double phi[BLOCK], gap[BLOCK];
    double mp[MARSCHNER_LOBE_COUNT][BLOCK], res_mp[BLOCK];
    double sin_n[BLOCK], cos_n[BLOCK], theta_n[BLOCK];
} block_geometry;

static void geometry_block(const marschner_model_t *m, block_in *b, int lanes,
                           block_geometry *g)
{
    /* The two forms of M_p in loops of their own: a select would form both. */
    if (m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON) {
        LANES {
            lane_azimuth(b->ap[l], b->bp[l], &g->phi[l], &g->gap[l], &b->scalar[l]);
            /* longitudinal_geometry's d'Eon fields as doubles: a struct here keeps gcc
             * from vectorising the loop */
            double sa, ca, sh, ch, sd, cd, cb;
            longitudinal_deon_angles(b->at[l], b->bt[l], &sa, &ca, &sh, &ch, &sd, &cd, &cb);
            UNROLL for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p)
                g->mp[p][l] =
                    longitudinal_deon_factor_terms(&m->lobe[p], sa, ca, sh, ch, sd, cd, cb);
            double res = longitudinal_deon_factor_terms(&m->residual_lobe, sa, ca, sh, ch, sd,
                                                        cd, cb);
            g->res_mp[l] = res / MARSCHNER_TWO_PI;
            double sin_n = fabs(sa), cos_n = ca; /* N_p refracts at theta_a */
            g->sin_n[l] = sin_n;
            g->cos_n[l] = cos_n;
            g->theta_n[l] = vm_atan_abs(sin_n, cos_n);
        }
        return;
    }
    LANES {
        lane_azimuth(b->ap[l], b->bp[l], &g->phi[l], &g->gap[l], &b->scalar[l]);
        double sin_n, cos_n; /* N_p refracts at theta_d: cos_n = cos theta_d */
        refraction_angle(0, b->at[l], b->bt[l], &sin_n, &cos_n);
        longitudinal_geometry lg;
        longitudinal_geometry_init(&lg, 0, b->at[l], b->bt[l], cos_n);
        UNROLL for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p)
            g->mp[p][l] = longitudinal_gaussian_factor(&m->lobe[p], &lg);
        g->res_mp[l] = longitudinal_gaussian_factor(&m->residual_lobe, &lg) / MARSCHNER_TWO_PI;
        g->sin_n[l] = sin_n;
        g->cos_n[l] = cos_n;
        g->theta_n[l] = vm_atan_abs(sin_n, cos_n);
    }
}

/* The residual lobe's share per channel (the model's table at the refraction
 * angle, power.h); left unset where the model has none (write_block reads it only
 * for a model with the residual). */
static void residual_block(const marschner_model_t *m, const block_geometry *g, int lanes,
                           double res[3][BLOCK])
{
    if (!m->residual) return;
    const power_view t = power_table_view(m->residual_table);
    LANES {
        power_values v = power_table_eval(&t, g->theta_n[l], g->cos_n[l], 0);
        UNROLL for (int c = 0; c < 3; ++c) res[c][l] = g->res_mp[l] * v.p[c];
    }
}

/* CONSERVE's glint (conserved_glint, azimuthal.c) added to TRT's n per channel: the
 * removed power from the model's table at the refraction angle, times the lobe's shape
 * cons (0 where t = 0). */
static void conserved_glint_block(const marschner_model_t *m, const block_geometry *g,
                                  const double *cons, int lanes, double n_trt[3][BLOCK])
{
    const power_view removed = power_table_view(m->removed_table);
    LANES {
        power_values v = power_table_eval(&removed, g->theta_n[l], g->cos_n[l], 0);
        UNROLL for (int c = 0; c < 3; ++c) n_trt[c][l] += v.p[c] * cons[l];
    }
}

/* The lanes marked scalar, again through eval_item (and their azimuths, za not NULL). */
static void fix_scalar_lanes(const marschner_model_t *m, const block_in *b, size_t nb,
                             size_t first, double *rgb, double *lobes, eval_azimuths *za)
{
    for (size_t l = 0; l < nb; ++l)
        if (b->scalar[l] != 0.0)
            eval_item_azimuths(m, b->ti[l], b->pi[l], b->tr[l], b->pr[l], rgb + 3 * (first + l),
                               lobes ? lobes + 9 * (first + l) : NULL,
                               za ? za + first + l : NULL);
}

/* A block's lobe densities for the sampler (eval_azimuths): the R lobe's as
 * eval_item forms it, and TT's and TRT's from each path's cos gamma and
 * dphi/dgamma (cos 0 where a path is not taken, adding an exact 0), summed in
 * eval_item's order; the lanes marked scalar are filled by fix_scalar_lanes. */
typedef struct block_densities {
    double tt_cos[BLOCK], tt_slope[BLOCK];
    double trt_cos[3][BLOCK], trt_slope[3][BLOCK]; /* in the order of the sum */
    double glint_t[BLOCK], glint_dh[BLOCK], phi_c[BLOCK];
    double tt[BLOCK], trt[BLOCK];
} block_densities;

static void write_densities(const marschner_model_t *m, const block_geometry *geo,
                            block_densities *d, int lanes, size_t nb, size_t first,
                            eval_azimuths *za)
{
    const int on_r = m->lobe_on[MARSCHNER_LOBE_R], on_tt = m->lobe_on[MARSCHNER_LOBE_TT],
              on_trt = m->lobe_on[MARSCHNER_LOBE_TRT];
    if (on_tt) LANES { d->tt[l] = pushforward_term(d->tt_cos[l], d->tt_slope[l]); }
    if (on_trt) LANES {
        double sum = 0.0;
        UNROLL for (int k = 0; k < 3; ++k)
            sum += pushforward_term(d->trt_cos[k][l], d->trt_slope[k][l]);
        d->trt[l] = sum;
    }
    for (size_t l = 0; l < nb; ++l) {
        eval_azimuths *z = za + first + l;
        z->ok = 1;
        z->az.phi = geo->phi[l];
        z->az.gap = geo->gap[l];
        if (on_r) z->bare[MARSCHNER_LOBE_R] = 0.25 * sin(0.5 * geo->gap[l]);
        if (on_tt) z->bare[MARSCHNER_LOBE_TT] = d->tt[l];
        if (on_trt) {
            z->bare[MARSCHNER_LOBE_TRT] = d->trt[l];
            z->glint_t = d->glint_t[l];
            z->glint_dh = d->glint_dh[l];
            z->phi_c = d->phi_c[l];
        }
    }
}

/* A Marschner kernel's block written out: S = sum_p M_p N_p over the lobes on, in
 * eval_item's order, then the residual lobe's share res, then the lanes marked
 * scalar evaluated again. */
static void write_block(const marschner_model_t *m, const block_in *b, size_t nb, size_t first,
                        double mp[MARSCHNER_LOBE_COUNT][BLOCK],
                        double n[MARSCHNER_LOBE_COUNT][3][BLOCK], double res[3][BLOCK],
                        double *rgb, double *lobes, eval_azimuths *za)
{
    for (size_t l = 0; l < nb; ++l) {
        double *out = rgb + 3 * (first + l);
        double *lo = lobes ? lobes + 9 * (first + l) : NULL;
        for (int c = 0; c < 3; ++c) {
            double sum = 0.0;
            for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
                double v = 0.0;
                if (m->lobe_on[p]) {
                    v = mp[p][l] * n[p][c][l];
                    sum += v;
                }
                if (lo) lo[3 * p + c] = v;
            }
            out[c] = sum;
            if (m->residual) { /* added last, as eval_item adds it */
                out[c] += res[c][l];
                if (lo) lo[3 * MARSCHNER_LOBE_TRT + c] += res[c][l];
            }
        }
    }
    fix_scalar_lanes(m, b, nb, first, rgb, lobes, za);
}

#endif /* MARSCHNER_SIMD_LANES_H */

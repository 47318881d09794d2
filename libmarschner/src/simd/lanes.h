/* The lane helpers the vector kernels share (kernels.c, exact_kernel.c): blocks in
 * structure-of-arrays form, the azimuth, wrap_angle as selects, the attenuation
 * A(p, h) of one path, and the scalar fallback. Included once per kernel file,
 * compiled with that file's ISA. Internal. */
#ifndef MARSCHNER_SIMD_LANES_H
#define MARSCHNER_SIMD_LANES_H

#include <math.h>
#include <stddef.h>

#include "attenuation.h"
#include "eval_internal.h"
#include "lane_geometry.h"
#include "model_internal.h"
#include "numeric.h"
#include "vmath.h"

#define CAT2(a, b) a##_##b
#define CAT(a, b) CAT2(a, b)
#define ISA_NAME(x) CAT(x, SIMD_ISA)
#define STR2(x) #x
#define STR(x) STR2(x)

#define BLOCK 32
/* The lanes of a block that carry items: a batch of one pays for one lane. The
 * loop's vector body and its scalar remainder do the same IEEE operations (no
 * contraction, no fast math), so a lane's S does not depend on where it falls. */
#define LANES_OF(nb) ((int)(nb))
#define LANES _Pragma("omp simd") for (int l = 0; l < lanes; ++l)
/* Inner loops of a lane (channels, roots, lobes) unrolled completely, so that the
 * lane loop has no loop inside it left to stop its vectorisation. */
#define UNROLL _Pragma("GCC unroll 8")

/* One block's inputs, the tail padded with a harmless direction. */
typedef struct block_in {
    double ti[BLOCK], pi[BLOCK], tr[BLOCK], pr[BLOCK];
    double scalar[BLOCK]; /* 1: evaluate this lane with eval_item afterwards */
} block_in;

static void load_block(block_in *b, size_t nb, const double *ti, const double *pi,
                       const double *tr, const double *pr)
{
    for (size_t l = 0; l < BLOCK; ++l) {
        int in = l < nb;
        b->ti[l] = in ? ti[l] : 0.0;
        b->pi[l] = in ? pi[l] : 0.0;
        b->tr[l] = in ? tr[l] : 0.0;
        b->pr[l] = in ? pr[l] : 1.0;
    }
}

/* The Gaussian M_p's constants per lobe, as arrays the lane loops index. */
static inline void load_gaussian_lobes(const marschner_model_t *m, double alpha[MARSCHNER_LOBE_COUNT],
                                       double norm[MARSCHNER_LOBE_COUNT],
                                       double neg_half_inv_var[MARSCHNER_LOBE_COUNT])
{
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
        alpha[p] = m->lobe[p].alpha;
        norm[p] = m->lobe[p].norm;
        neg_half_inv_var[p] = m->lobe[p].neg_half_inv_var;
    }
}

/* The lanes marked scalar, again through eval_item. */
static void fix_scalar_lanes(const marschner_model_t *m, const block_in *b, size_t nb,
                             size_t first, double *rgb, double *lobes)
{
    for (size_t l = 0; l < nb; ++l)
        if (b->scalar[l] != 0.0)
            eval_item(m, b->ti[l], b->pi[l], b->tr[l], b->pr[l], rgb + 3 * (first + l),
                      lobes ? lobes + 9 * (first + l) : NULL, NULL);
}

/* A Marschner kernel's block written out: S = sum_p M_p N_p over the lobes on, in
 * eval_item's order, the residual lobe added by the scalar code, then the lanes
 * marked scalar evaluated again. */
static void write_block(const marschner_model_t *m, const block_in *b, size_t nb, size_t first,
                        double mp[MARSCHNER_LOBE_COUNT][BLOCK],
                        double n[MARSCHNER_LOBE_COUNT][3][BLOCK], double *rgb,
                        double *lobes)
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
        }
    }
    if (m->residual)
        for (size_t l = 0; l < nb; ++l)
            eval_add_residual(m, b->ti[l], b->pi[l], b->tr[l], rgb + 3 * (first + l),
                              lobes ? lobes + 9 * (first + l) : NULL);
    fix_scalar_lanes(m, b, nb, first, rgb, lobes);
}

/* wrap_angle (numeric.h) for |x| <= 3 pi: its loops run at most once each, here
 * as selects, the same subtractions in the same order. */
VM_INLINE double wrap_once(double x)
{
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    return x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
}

/* refraction_cos_gamma_t (attenuation.h). */
VM_INLINE double lane_cos_gamma_t(double x, double one_minus_x2, double cos_gi)
{
    return sqrt(one_minus_x2 + x * x * cos_gi * cos_gi);
}

/* add_path's A(p, h) per channel at cos gamma_i (azimuthal.c, attenuation.c). */
VM_INLINE void lane_attenuation(double x, double eta_pp, double one_minus_x2,
                                double eta2_minus_1, double cos_theta_t, int p, double cos_gi,
                                const double sigma_a[3], double *a0, double *a1, double *a2)
{
    double f, tf, cos_gt = lane_cos_gamma_t(x, one_minus_x2, cos_gi);
    fresnel_terms(x, eta_pp, one_minus_x2, eta2_minus_1, cos_gi, cos_gt, &f, &tf);
    double surface = tf * tf;
    if (p == 2) surface *= f;
    double path = (double)p * 2.0 * cos_gt / cos_theta_t;
    *a0 = surface * vm_exp(-sigma_a[0] * path);
    *a1 = surface * vm_exp(-sigma_a[1] * path);
    *a2 = surface * vm_exp(-sigma_a[2] * path);
}

#endif /* MARSCHNER_SIMD_LANES_H */

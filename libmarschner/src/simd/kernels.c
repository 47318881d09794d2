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

#include "angles.h"
#include "eval_internal.h"
#include "kernels.h"
#include "model_internal.h"
#include "numeric.h"
#include "vmath.h"

#define CAT2(a, b) a##_##b
#define CAT(a, b) CAT2(a, b)
#define ISA_NAME(x) CAT(x, SIMD_ISA)
#define STR2(x) #x
#define STR(x) STR2(x)

#define BLOCK 32
#define LANES _Pragma("omp simd") for (int l = 0; l < BLOCK; ++l)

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

/* relative_azimuth (angles.h) for |phi_i|, |phi_r| <= 2 pi, where its loops run at
 * most twice each: unrolled into selects. Lanes beyond a turn are marked scalar. */
VM_INLINE void lane_azimuth(double phi_i, double phi_r, double *phi, double *gap,
                            double *scalar)
{
    const double pi_hi = 3.141592653589793, pi_lo = 1.2246467991473532e-16;
    *scalar = (fabs(phi_i) > MARSCHNER_TWO_PI) | (fabs(phi_r) > MARSCHNER_TWO_PI) ? 1.0 : 0.0;
    double hi = phi_r - phi_i;
    double bv = hi - phi_r, lo = (phi_r - (hi - bv)) + (-phi_i - bv);
    /* Twice each way, unrolled: |hi| <= 4 pi. */
#define WRAP_DOWN                                                    \
    do {                                                             \
        int up = (hi > pi_hi) | ((hi == pi_hi) & (lo > pi_lo));      \
        hi = up ? hi - 2.0 * pi_hi : hi;                             \
        lo = up ? lo - 2.0 * pi_lo : lo;                             \
    } while (0)
#define WRAP_UP                                                      \
    do {                                                             \
        int down = (hi < -pi_hi) | ((hi == -pi_hi) & (lo <= -pi_lo)); \
        hi = down ? hi + 2.0 * pi_hi : hi;                           \
        lo = down ? lo + 2.0 * pi_lo : lo;                           \
    } while (0)
    WRAP_DOWN;
    WRAP_DOWN;
    WRAP_UP;
    WRAP_UP;
#undef WRAP_DOWN
#undef WRAP_UP
    double p = hi + lo;
    double g = hi >= 0.0 ? (pi_hi - hi) + (pi_lo - lo) : (pi_hi + hi) + (pi_lo + lo);
    p = g < 0.0 ? pi_hi : p;
    g = g < 0.0 ? 0.0 : g;
    p = p <= -pi_hi ? pi_hi : p;
    *phi = p;
    *gap = g;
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
        load_block(&b, nb, theta_i + first, phi_i + first, theta_r + first, phi_r + first);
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

const simd_kernels ISA_NAME(simd_kernels) = {STR(SIMD_ISA), kajiya_kay_block, NULL};

/* table_item (table.c) over blocks of items: the geometry (the relative azimuth,
 * |theta_d|, cos theta_d, each lobe's Gaussian M_p / cos^2 theta_d) and each lobe's
 * cell and weights in lane loops, then the bilinear interpolation of the float
 * planes item by item, a node's three channels in one vector on AVX2 (AVX2 gathers
 * measured slower here: docs/tables-baked.md). Compiled once per instruction set with SIMD_ISA set to its name
 * (libmarschner/meson.build), like kernels.c, with its flags (-fno-trapping-math,
 * -ffp-contract=off, never -ffast-math). The formulas and their order of IEEE
 * operations are table_item's; only sin and exp are vmath.h's, within an ulp of
 * libm's. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "angles.h"
#include "numeric.h"
#include "lane_geometry.h"
#include "table_kernel.h"
#include "vmath.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#define CAT2(a, b) a##_##b
#define CAT(a, b) CAT2(a, b)
#define ISA_NAME(x) CAT(x, SIMD_ISA)

#define BLOCK 64
/* A block runs only the lanes that carry items; the loops' vector body and scalar
 * remainder do the same IEEE operations, so an item's value does not depend on its
 * batch (kernels.c's LANES_OF). */
#define LANES _Pragma("omp simd") for (int l = 0; l < lanes; ++l)
#define UNROLL _Pragma("GCC unroll 3")

/* One block's intermediates, structure of arrays. */
typedef struct table_block {
    double ti[BLOCK], pi[BLOCK], tr[BLOCK], pr[BLOCK];
    double mp[3][BLOCK];     /* M_p / cos^2 theta_d */
    double fu[3][BLOCK], fv[3][BLOCK];
    int32_t cell[3][BLOCK];  /* the cell's first value in the plane */
} table_block;

/* Lobe p's N_p at one item's cell, per channel: table.c's interpolate. */
VM_INLINE double lane_interpolate(const float *a, int32_t ch, int32_t row, double fu, double fv)
{
    const float *d = a + row;
    double top = (double)a[0] + fv * ((double)a[ch] - (double)a[0]);
    double bottom = (double)d[0] + fv * ((double)d[ch] - (double)d[0]);
    return top + fu * (bottom - top);
}

#if defined(__AVX2__)
/* A three-channel lobe's s = M_p N_p at one item, the channels in lanes 0-2: a node's
 * channels are adjacent, one 4-float load each (the fourth float is the next node's,
 * or the plane's padding, and is not used). */
VM_INLINE __m256d lobe3(const float *a, int32_t row, double fu, double fv, double mp)
{
    const float *d = a + row;
    __m256d vu = _mm256_set1_pd(fu), vv = _mm256_set1_pd(fv);
    __m256d a0 = _mm256_cvtps_pd(_mm_loadu_ps(a)), a1 = _mm256_cvtps_pd(_mm_loadu_ps(a + 3));
    __m256d d0 = _mm256_cvtps_pd(_mm_loadu_ps(d)), d1 = _mm256_cvtps_pd(_mm_loadu_ps(d + 3));
    __m256d top = _mm256_add_pd(a0, _mm256_mul_pd(vv, _mm256_sub_pd(a1, a0)));
    __m256d bottom = _mm256_add_pd(d0, _mm256_mul_pd(vv, _mm256_sub_pd(d1, d0)));
    __m256d n = _mm256_add_pd(top, _mm256_mul_pd(vu, _mm256_sub_pd(bottom, top)));
    return _mm256_mul_pd(_mm256_set1_pd(mp), n);
}

VM_INLINE void store3(double *out, __m256d v)
{
    _mm_storeu_pd(out, _mm256_castpd256_pd128(v));
    _mm_store_sd(out + 2, _mm256_extractf128_pd(v, 1));
}
#endif

/* The block's S = 0 + s_R + s_TT + s_TRT per channel (table_item's order),
 * s_p = M_p N_p, and the shares when lobes is not NULL. */
static void block_values(const table_layout *t, const table_block *b, int lanes, double *rgb,
                         double *lobes)
{
    const float *const pr = t->lobe[0].plane, *const ptt = t->lobe[1].plane,
                       *const ptrt = t->lobe[2].plane;
    const int32_t row_r = t->lobe[0].row, row_tt = t->lobe[1].row, row_trt = t->lobe[2].row;
    for (int l = 0; l < lanes; ++l) {
        double *out = rgb + 3 * l, *share = lobes ? lobes + 9 * l : NULL;
        /* N_R is colourless: one channel. */
        double s_r = pr ? b->mp[0][l] * lane_interpolate(pr + b->cell[0][l], 1, row_r,
                                                         b->fu[0][l], b->fv[0][l])
                        : 0.0;
#if defined(__AVX2__)
        __m256d zero = _mm256_setzero_pd(), sum = zero;
        __m256d s0 = pr ? _mm256_set1_pd(s_r) : zero, s1 = zero, s2 = zero;
        if (pr) sum = _mm256_add_pd(sum, s0);
        if (ptt) {
            s1 = lobe3(ptt + b->cell[1][l], row_tt, b->fu[1][l], b->fv[1][l], b->mp[1][l]);
            sum = _mm256_add_pd(sum, s1);
        }
        if (ptrt) {
            s2 = lobe3(ptrt + b->cell[2][l], row_trt, b->fu[2][l], b->fv[2][l], b->mp[2][l]);
            sum = _mm256_add_pd(sum, s2);
        }
        store3(out, sum);
        if (share) {
            store3(share, s0);
            store3(share + 3, s1);
            store3(share + 6, s2);
        }
#else
        double s[3][3] = {{s_r, s_r, s_r}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
        const float *plane[3] = {pr, ptt, ptrt};
        const int32_t row[3] = {row_r, row_tt, row_trt};
        double sum[3] = {0.0, 0.0, 0.0};
        if (pr)
            for (int c = 0; c < 3; ++c) sum[c] += s[0][c];
        for (int p = 1; p < 3; ++p) {
            if (!plane[p]) continue;
            const float *a = plane[p] + b->cell[p][l];
            for (int c = 0; c < 3; ++c) {
                s[p][c] = b->mp[p][l] * lane_interpolate(a + c, 3, row[p], b->fu[p][l], b->fv[p][l]);
                sum[c] += s[p][c];
            }
        }
        for (int c = 0; c < 3; ++c) out[c] = sum[c];
        if (share)
            for (int p = 0; p < 3; ++p)
                for (int c = 0; c < 3; ++c) share[3 * p + c] = s[p][c];
#endif
    }
}

static void table_eval(const table_layout *t, size_t n, const double *theta_i,
                       const double *phi_i, const double *theta_r, const double *phi_r,
                       double *rgb, double *lobes)
{
    const double td_min = t->theta_d_min;
    double alpha[3], norm[3], nhiv[3], ts[3], ps[3];
    int32_t ch[3], tl[3], pl[3];
    for (int p = 0; p < 3; ++p) {
        const table_lobe_layout *lo = &t->lobe[p];
        alpha[p] = lo->alpha, norm[p] = lo->norm, nhiv[p] = lo->neg_half_inv_var;
        ts[p] = lo->theta_scale, ps[p] = lo->phi_scale;
        ch[p] = lo->channels, tl[p] = lo->theta_last_cell, pl[p] = lo->phi_last_cell;
    }
    table_block b;
    for (size_t first = 0; first < n; first += BLOCK) {
        const int lanes = (int)(n - first < BLOCK ? n - first : BLOCK);
        const double *bti = theta_i + first, *bpi = phi_i + first, *btr = theta_r + first,
                     *bpr = phi_r + first;
        int beyond = 0;
        _Pragma("omp simd reduction(|:beyond)") for (int l = 0; l < lanes; ++l) {
            b.ti[l] = bti[l];
            b.tr[l] = btr[l];
            b.pi[l] = bpi[l];
            b.pr[l] = bpr[l];
            beyond |= (fabs(bpi[l]) > MARSCHNER_TWO_PI) | (fabs(bpr[l]) > MARSCHNER_TWO_PI);
        }
        /* Beyond a turn reduce_angle reduces through libm, as table_item does. */
        if (beyond)
            for (int l = 0; l < lanes; ++l) {
                b.pi[l] = reduce_angle(b.pi[l]);
                b.pr[l] = reduce_angle(b.pr[l]);
            }
        LANES {
            double ti = b.ti[l], tr = b.tr[l];
            /* The azimuths were reduced to within a turn above: the flag stays 0. */
            double phi, gap, beyond_turn;
            lane_azimuth(b.pi[l], b.pr[l], &phi, &gap, &beyond_turn);
            double abs_phi = fabs(phi);
            double cos_td = cos_theta_d(ti, tr);
            double inv_cos2 = 1.0 / (cos_td * cos_td);
            double theta_h = 0.5 * (ti + tr);
            double dt = fabs(0.5 * (tr - ti)) - td_min;
            dt = dt < 0.0 ? 0.0 : dt; /* rounding at the range's ends */
            UNROLL for (int p = 0; p < 3; ++p) {
                double x = theta_h - alpha[p];
                b.mp[p][l] = norm[p] * vm_exp(nhiv[p] * x * x) * inv_cos2;
                /* table.c's interpolate: the cell, clamped to the last, and the
                 * fractions, clamped to [0, 1]. */
                double u = dt * ts[p], v = abs_phi * ps[p];
                int32_t i = (int32_t)u, j = (int32_t)v;
                i = i > tl[p] ? tl[p] : i;
                j = j > pl[p] ? pl[p] : j;
                /* clamp01 whose lower end never acts: i <= u, j <= v */
                double fu = u - (double)i, fv = v - (double)j;
                b.fu[p][l] = fu > 1.0 ? 1.0 : fu;
                b.fv[p][l] = fv > 1.0 ? 1.0 : fv;
                b.cell[p][l] = (i * (pl[p] + 2) + j) * ch[p];
            }
        }
        block_values(t, &b, lanes, rgb + 3 * first, lobes ? lobes + 9 * first : NULL);
    }
}

/* table_item_check's comparisons (eval_angles_ok, then the range of |theta_d|),
 * any failure in a block of lanes as one flag. */
static size_t table_check_from(const table_layout *t, size_t n, const double *theta_i,
                               const double *phi_i, const double *theta_r, const double *phi_r)
{
    const double lo = t->theta_d_min, hi = t->theta_d_max;
    for (size_t first = 0; first < n; first += BLOCK) {
        const int lanes = (int)(n - first < BLOCK ? n - first : BLOCK);
        const double *ti = theta_i + first, *pi = phi_i + first, *tr = theta_r + first,
                     *pr = phi_r + first;
        int bad = 0;
        _Pragma("omp simd reduction(|:bad)") for (int l = 0; l < lanes; ++l) {
            double td = fabs(0.5 * (tr[l] - ti[l]));
            int ok = (fabs(ti[l]) <= MARSCHNER_HALF_PI) & (fabs(tr[l]) <= MARSCHNER_HALF_PI) &
                     (fabs(pi[l]) <= DBL_MAX) & (fabs(pr[l]) <= DBL_MAX) & (td >= lo) & (td <= hi);
            bad |= !ok;
        }
        if (bad) return first;
    }
    return n;
}

const table_kernel ISA_NAME(table_kernel) = {table_check_from, table_eval};

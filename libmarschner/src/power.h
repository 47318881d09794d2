/* Power integrals over the offset h across the fiber (docs/model.md, "Conserved
 * glints" and "The residual lobe"): Gauss-Legendre quadrature in gamma_i
 * (h = sin gamma_i, dh = cos gamma_i dgamma_i) on pieces where the integrand is
 * smooth, graded towards the points where it varies fastest. Internal. */
#ifndef MARSCHNER_POWER_H
#define MARSCHNER_POWER_H

#include "azimuthal.h"
#include "simd/vmath.h"

/* A symmetric Gauss-Legendre rule on [-1, 1]: the nodes x > 0 and their weights. */
typedef struct gauss_rule {
    int half;          /* nodes with x > 0; the rule has 2 half nodes */
    const double *x, *w;
} gauss_rule;

/* The rule of `nodes` points (6, 8, 12, 16 or 24), else NULL. The model uses
 * POWER_NODES for the removed power and POWER_RESIDUAL_NODES for the residual, each
 * chosen by its error against a dense reference (test_power, docs/model.md). */
const gauss_rule *power_rule(int nodes);
#define POWER_NODES 12
#define POWER_RESIDUAL_NODES 16

/* The power the glint suppression removes from the bare TRT lobe, per channel:
 * removed_c = (1/2) int A_c(2, h) (1 - S(phi(2, h))) dh over h in [-1, 1], with S
 * the product of the two suppression factors (1 - t g(w_c; phi -+ phi_c)/g(w_c; 0))
 * and phi(h) the map m. d_removed (or NULL) receives d removed_c / d sigma_a,c. */
void power_trt_removed(const gauss_rule *rule, const exit_map *m, const refraction *r,
                       const glint_params *g, double t, const double sigma_a[3],
                       double removed[3], double d_removed[3]);

/* The power of the paths with p >= 3 chords, per channel: the geometric series
 * (1/2) int A_c(2, h) F T_c / (1 - F T_c) dh, F the internal Fresnel factor and T_c
 * one chord's transmission. d_power (or NULL) receives d power_c / d sigma_a,c. */
void power_residual(const gauss_rule *rule, const refraction *r, const double sigma_a[3],
                    double power[3], double d_power[3]);

/* A power of a circular fiber as a function of the angle N_p refracts at, theta in
 * [0, pi/2], tabulated when the model is made (CONSERVE's removed power, the
 * residual's power) so that no evaluation integrates: Chebyshev polynomials of
 * degree POWER_TABLE_DEGREE on POWER_TABLE_PIECES equal pieces of each of four
 * segments, split where the function may have a kink: eta' = 2 (the caustics merge),
 * eta' = 2 + d_eta' (the glint's fade ends) and 85 deg (for the residual: 30, 60 and
 * 85 deg), per channel, with d/dsigma_a beside (docs/model.md, "Conserved glints").
 * The last segment runs in w = log cos theta, down to cos(fl(pi/2)) = 6.1e-17, where
 * the powers fall to 0 as a power of cos theta at grazing (smooth in w, not in
 * theta). */
#define POWER_TABLE_PIECES 24
#define POWER_TABLE_DEGREE 11
#define POWER_TABLE_VALUES 6 /* the power per channel, then its d/dsigma_a */
typedef struct power_table {
    double edge[5]; /* the segments' ends: 0, eta' = 2, eta' = 2 + d_eta', 85 deg, pi/2 */
    /* per piece and channel: log P and (dP/dsigma_a) / P where that is the closer
     * fit (P spans e^{-sigma L}: relative accuracy however small it gets), else P
     * and dP/dsigma_a (where P falls to 0 at a piece's end: the fade's, grazing) */
    double coef[4][POWER_TABLE_PIECES][POWER_TABLE_DEGREE + 1][POWER_TABLE_VALUES];
    double logs[4][POWER_TABLE_PIECES][3]; /* 1 where the piece holds logs */
    double w_start; /* log cos edge[3], where the last segment begins */
} power_table;

/* The removed power of the glints g (conserve set) on the TRT map of eta (exact or
 * the cubic), and the residual's, each tabulated at sigma_a. */
void power_table_removed_init(power_table *t, double eta, int exact, const glint_params *g,
                              const double sigma_a[3]);
void power_table_residual_init(power_table *t, double eta, const double sigma_a[3]);

/* log cos(fl(pi/2)), the end of the last segment in w. */
#define POWER_TABLE_W_END -37.33197320089372

/* A table as a lane loop reads it: the edges as values, the coefficients through flat
 * pointers (gcc 12 gathers from a pointer formed outside the loop, not from a struct's
 * array indexed inside it). Formed once, before the loop. */
typedef struct power_view {
    const double *coef, *logs;
    double edge[5], w_start;
} power_view;

VM_INLINE power_view power_table_view(const power_table *t)
{
    power_view v;
    v.coef = &t->coef[0][0][0][0];
    v.logs = &t->logs[0][0][0];
    for (int e = 0; e < 5; ++e) v.edge[e] = t->edge[e];
    v.w_start = t->w_start;
    return v;
}

/* Where theta falls: the segment, and its position in [0, 1] along it. */
VM_INLINE int power_table_locate(const power_view *t, double theta, double cos_theta,
                                 double *along)
{
    const double e0 = t->edge[0], e1 = t->edge[1], e2 = t->edge[2], e3 = t->edge[3];
    int seg = theta < e1 ? 0 : (theta < e2 ? 1 : (theta < e3 ? 2 : 3));
    double lo = seg == 0 ? e0 : (seg == 1 ? e1 : e2);
    double hi = seg == 0 ? e1 : (seg == 1 ? e2 : e3);
    double w_lo = t->w_start, w = vm_log(cos_theta);
    double x = seg < 3 ? (hi > lo ? (theta - lo) / (hi - lo) : 0.0)
                       : (w_lo > POWER_TABLE_W_END ? (w - w_lo) / (POWER_TABLE_W_END - w_lo) : 0.0);
    *along = x;
    return seg;
}

/* The table's values at one angle: the power per channel and its d/dsigma_a. Returned
 * by value: an array a lane loop passes by address becomes a per-lane array that the
 * vectoriser must scatter to. */
typedef struct power_values {
    double p[3], d[3];
} power_values;

/* The table at theta in [0, pi/2] (cos_theta its cosine); with_d 0 (a constant at
 * the call: what an evaluation without derivatives needs) leaves d at 0 and skips
 * half the work. */
VM_INLINE power_values power_table_eval(const power_view *t, double theta, double cos_theta,
                                        int with_d)
{
    double along;
    int seg = power_table_locate(t, theta, cos_theta, &along);
    double x = along * POWER_TABLE_PIECES;
    int k = (int)x;
    k = k < 0 ? 0 : (k > POWER_TABLE_PIECES - 1 ? POWER_TABLE_PIECES - 1 : k);
    double y = 2.0 * (x - k) - 1.0; /* in [-1, 1] on the piece */
    int piece = seg * POWER_TABLE_PIECES + k;
    int c0 = piece * ((POWER_TABLE_DEGREE + 1) * POWER_TABLE_VALUES); /* its coefficients */
    double f[POWER_TABLE_VALUES] = {0.0};
    power_values out;
    const int values = with_d ? POWER_TABLE_VALUES : 3;
    _Pragma("GCC unroll 8") for (int v = 0; v < values; ++v) {
        /* Clenshaw's recurrence for sum c_j T_j(y) */
        double b1 = 0.0, b2 = 0.0;
        _Pragma("GCC unroll 16") for (int j = POWER_TABLE_DEGREE; j >= 1; --j) {
            double b0 = 2.0 * y * b1 - b2 + t->coef[c0 + j * POWER_TABLE_VALUES + v];
            b2 = b1;
            b1 = b0;
        }
        f[v] = y * b1 - b2 + t->coef[c0 + v];
    }
    _Pragma("GCC unroll 4") for (int ch = 0; ch < 3; ++ch) {
        double in_logs = t->logs[piece * 3 + ch];
        double p = in_logs != 0.0 ? vm_exp(f[ch]) : f[ch];
        out.p[ch] = p;
        out.d[ch] = !with_d ? 0.0 : in_logs != 0.0 ? p * f[3 + ch] : f[3 + ch];
    }
    return out;
}

/* An elliptical fiber's traced powers (ellipse_residual), tabulated when the model is
 * made over the angle N_p refracts at, |theta| in [0, pi/2], and the azimuth of the
 * direction the beam comes from, folded into [0, pi/2] about the axes (the ellipse is
 * symmetric about both), and interpolated bilinearly (docs/model.md, "The residual
 * lobe" and "The cubic: the paper's eta*"): the p >= 3 paths' power for the residual
 * lobe, and the bare TRT lobe's power beside the power the cubic's TRT carries, whose
 * ratio scales the cubic's TRT to the traced ellipse's power. */
#define ELLIPSE_RESIDUAL_THETA_NODES 19
#define ELLIPSE_RESIDUAL_PHI_NODES 19
typedef struct ellipse_residual_table {
    double power[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    double d_power[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    double trt[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    double d_trt[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    /* what the cubic's own TRT carries at each node (eval_trt_power_init): the bare
     * lobe's power, the suppressed lobe's, and the area of the glint's shape */
    double model_trt[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    double d_model_trt[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    double suppressed_trt[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    double d_suppressed_trt[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES][3];
    double glint_area[ELLIPSE_RESIDUAL_THETA_NODES][ELLIPSE_RESIDUAL_PHI_NODES];
} ellipse_residual_table;

/* residual 0: the TRT planes alone (a model without RESIDUAL); power, d_power stay 0. */
void ellipse_residual_table_init(ellipse_residual_table *t, double eta, double A, double B,
                                 int residual, const double sigma_a[3]);

/* The residual's power (and d power / d sigma_a, or NULL) at refraction angle theta
 * (|sin| and cos given) for a beam from azimuth phi (from v). */
void ellipse_residual_lookup(const ellipse_residual_table *t, double sin_n, double cos_n,
                             double phi, double power[3], double d_power[3]);

/* The traced ellipse's bare TRT power over the cubic's own, per channel (1 where the
 * cubic's is 0), at the same angles, and (d_scale, or NULL) its derivative in
 * sigma_a per channel. */
void ellipse_trt_scale(const ellipse_residual_table *t, double sin_n, double cos_n, double phi,
                       double scale[3], double d_scale[3]);

/* The conserving glint's height on a cubic ellipse: the power the suppression removed
 * at this beam over the glint shape's area, (bare - suppressed) / area, and (d_height,
 * or NULL) its derivative in sigma_a. */
void ellipse_trt_removed(const ellipse_residual_table *t, double sin_n, double cos_n, double phi,
                         double height[3], double d_height[3]);

#endif /* MARSCHNER_POWER_H */

/* Power integrals over the offset h across the fiber (docs/model.md, "Conserved
 * glints" and "The residual lobe"): Gauss-Legendre quadrature in gamma_i
 * (h = sin gamma_i, dh = cos gamma_i dgamma_i) on pieces where the integrand is
 * smooth, graded towards the points where it varies fastest. Internal. */
#ifndef MARSCHNER_POWER_H
#define MARSCHNER_POWER_H

#include "azimuthal.h"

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

void ellipse_residual_table_init(ellipse_residual_table *t, double eta, double A, double B,
                                 const double sigma_a[3]);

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

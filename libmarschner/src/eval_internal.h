/* One evaluation with the derivatives that need the paths themselves, for the
 * gradient (gradient.c). Internal. */
#ifndef MARSCHNER_EVAL_INTERNAL_H
#define MARSCHNER_EVAL_INTERNAL_H

#include <stddef.h>

#include "marschner/model.h"
#include "marschner/result.h"

#include "angles.h"
#include "azimuthal.h"
#include "exit_angle.h"

typedef struct eval_derivatives {
    double sigma_a[9];     /* d S_p,c / d sigma_a,c at [3 p + c]; 0 for R */
    double glint_scale[3]; /* d S_c / d k_G (TRT's glint term at k_G = 1) */
    double residual[3];    /* the residual lobe's share of S_c (in TRT's entry), whose M
                              has alpha 0 and beta_TRT */
} eval_derivatives;

/* Fills m->residual_ellipse's model_trt and d_model_trt, the power its unscaled
 * cubic elliptical TRT carries at each node (eval.c), after the traced powers. */
void eval_trt_power_init(marschner_model_t *m);

/* Whether the four angles are ones the eval calls accept (eval.h). */
int eval_angles_ok(double theta_i, double phi_i, double theta_r, double phi_r);

/* S per channel into rgb, each lobe's share into lobes (or NULL) and, when d is not
 * NULL, the derivatives above, for angles that eval_angles_ok accepts. */
void eval_item(const marschner_model_t *m, double theta_i, double phi_i, double theta_r,
               double phi_r, double *rgb, double *lobes, eval_derivatives *d);

/* Adds the residual lobe (MARSCHNER_FEATURE_RESIDUAL) to an item's S and TRT share,
 * as eval_item does last, for a model with the Gaussian M_p: the vector kernels'
 * scalar tail. */
void eval_add_residual(const marschner_model_t *m, double theta_i, double phi_i, double theta_r,
                       double *rgb, double *lobes);

/* A direction item's error, or MARSCHNER_SUCCESS, in eval.h's order (wi or wr, then
 * the frame), with the vectors scaled (frame.h) for frame_angles into a, b, t and
 * vs; wi may be NULL (the sample calls draw it). */
marschner_result_t dirs_item_scaled(const double *wi, const double *wr, const double *tangent,
                                    const double *v, double a[3], double b[3], double t[3],
                                    double vs[3]);

/* frame.c's conversion as a dirs_angles_fn (simd/kernels.h): dirs_item_scaled,
 * frame_make and frame_angles an item. */
marschner_result_t dirs_angles_scalar(size_t n, const double *wi, const double *wr,
                                      const double *tangent, const double *v, int absolute,
                                      double *theta_i, double *phi_i, double *theta_r,
                                      double *phi_r, size_t *bad_index);

/* Whether eval_block runs the model's vector kernel for a batch of n (else the loop
 * over eval_item). */
int eval_block_vectorised(const marschner_model_t *m, size_t n);

/* S (and lobes, or NULL) of n items whose angles eval_angles_ok accepts; the batch calls'
 * common core: dispatches to the model's vector kernel when it has one. */
void eval_block(const marschner_model_t *m, size_t n, const double *theta_i, const double *phi_i,
                const double *theta_r, const double *phi_r, double *rgb, double *lobes);

/* What the sampler's density (proposal.c) takes from an evaluation of a circular
 * fiber, so that a sample finds the exit-map roots once: the pair's azimuth, each
 * lobe's pushforward density there (R: cos(gamma_i) / 4; TT, TRT: the sum of
 * pushforward_term over the paths, azimuthal.h) and what the glint share needs of
 * the TRT map. The vector kernels fill it too (eval_block_azimuths). */
typedef struct eval_azimuths {
    int ok;                            /* 0 for an elliptical fiber or Kajiya-Kay: unset */
    azimuth az;
    double bare[MARSCHNER_LOBE_COUNT]; /* of the lobes the model computes */
    /* when TRT is computed: its map's glint_strength t, glint_extent dh and caustic
     * azimuth phi_c (azimuthal.h) */
    double glint_t, glint_dh, phi_c;
} eval_azimuths;

/* eval_item (without derivatives) that also fills *za (or NULL). */
void eval_item_azimuths(const marschner_model_t *m, double theta_i, double phi_i,
                        double theta_r, double phi_r, double *rgb, double *lobes,
                        eval_azimuths *za);

/* za's TRT fields from the TRT map m. */
void eval_azimuths_set_trt(eval_azimuths *za, const exit_map *trt, const glint_params *g);

/* eval_block that also fills za[0 .. n) (za[i].ok 0 where the model has none). */
void eval_block_azimuths(const marschner_model_t *m, size_t n, const double *theta_i,
                         const double *phi_i, const double *theta_r, const double *phi_r,
                         double *rgb, eval_azimuths *za);

#endif /* MARSCHNER_EVAL_INTERNAL_H */

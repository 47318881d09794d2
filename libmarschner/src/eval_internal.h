/* One evaluation with the derivatives that need the paths themselves, for the
 * gradient (gradient.c). Internal. */
#ifndef MARSCHNER_EVAL_INTERNAL_H
#define MARSCHNER_EVAL_INTERNAL_H

#include <stddef.h>

#include "marschner/model.h"

typedef struct eval_derivatives {
    double sigma_a[9];     /* d S_p,c / d sigma_a,c at [3 p + c]; 0 for R */
    double glint_scale[3]; /* d S_c / d k_G (TRT's glint term at k_G = 1) */
    double residual[3];    /* the residual lobe's share of S_c (in TRT's entry), whose M
                              has alpha 0 and beta_TRT */
} eval_derivatives;

/* Whether the four angles are ones the eval calls accept (eval.h). */
int eval_angles_ok(double theta_i, double phi_i, double theta_r, double phi_r);

/* S per channel into rgb, each lobe's share into lobes (or NULL) and, when d is not
 * NULL, the derivatives above, for angles that eval_angles_ok accepts. */
void eval_item(const marschner_model_t *m, double theta_i, double phi_i, double theta_r,
               double phi_r, double *rgb, double *lobes, eval_derivatives *d);

/* S (and lobes, or NULL) of n items whose angles eval_angles_ok accepts; the batch calls'
 * common core: dispatches to the model's vector kernel when it has one. */
void eval_block(const marschner_model_t *m, size_t n, const double *theta_i, const double *phi_i,
                const double *theta_r, const double *phi_r, double *rgb, double *lobes);

#endif /* MARSCHNER_EVAL_INTERNAL_H */

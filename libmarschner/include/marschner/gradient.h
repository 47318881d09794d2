/* libmarschner: derivatives of S with respect to the fiber's parameters (since 1.2). */
#ifndef MARSCHNER_GRADIENT_H
#define MARSCHNER_GRADIENT_H

#include <stddef.h>
#include <stdint.h>
#include "export.h"
#include "model.h"
#include "result.h"

MARSCHNER_EXTERN_C_BEGIN

/* The parameters a gradient is taken over, in marschner_params_t's order: the
 * column index k of the layout below. Numbered explicitly; never renumbered. */
enum marschner_param {
    MARSCHNER_PARAM_ETA = 0,
    MARSCHNER_PARAM_SIGMA_A_R = 1,
    MARSCHNER_PARAM_SIGMA_A_G = 2,
    MARSCHNER_PARAM_SIGMA_A_B = 3,
    MARSCHNER_PARAM_ECCENTRICITY = 4,
    MARSCHNER_PARAM_ALPHA_R = 5,
    MARSCHNER_PARAM_ALPHA_TT = 6,
    MARSCHNER_PARAM_ALPHA_TRT = 7,
    MARSCHNER_PARAM_BETA_R = 8,
    MARSCHNER_PARAM_BETA_TT = 9,
    MARSCHNER_PARAM_BETA_TRT = 10,
    MARSCHNER_PARAM_GLINT_SCALE = 11,
    MARSCHNER_PARAM_GLINT_WIDTH = 12,
    MARSCHNER_PARAM_GLINT_FADE = 13,
    MARSCHNER_PARAM_GLINT_LIMIT = 14,
    MARSCHNER_PARAM_COUNT = 15
};

/* A `wanted` mask bit per parameter, and every parameter. */
#define MARSCHNER_PARAM_BIT(k) (UINT32_C(1) << (k))
#define MARSCHNER_PARAM_ALL (MARSCHNER_PARAM_BIT(MARSCHNER_PARAM_COUNT) - UINT32_C(1))

/* S per channel (as marschner_eval_angles_batch, into rgb, which may be NULL) and
 * its derivatives with respect to the parameters set in `wanted`:
 *     grad[(3 * i + c) * MARSCHNER_PARAM_COUNT + k] = d S_c / d param_k
 * for item i, channel c (enum marschner_channel) and parameter k (enum
 * marschner_param), in the units of marschner_params_t (radians, 1/radius). grad
 * has 3 * n * MARSCHNER_PARAM_COUNT doubles; entries of parameters not in `wanted`
 * are not written. Each parameter is taken alone, the lobes untied: for tied lobes
 * add the chain rule (d/d alpha_R = d_R - d_TT / 2 - 3 d_TRT / 2, d/d beta_R =
 * d_R + d_TT / 2 + 2 d_TRT).
 *
 * Analytic: alpha_p and beta_p (the Gaussian M_p; the residual lobe of
 * MARSCHNER_FEATURE_RESIDUAL, in TRT's share, moves with beta_TRT only), sigma_a per
 * channel (each path's T^p; since 1.3 also the conserving glint's height and the
 * residual's power, whose derivative integrals over h the same quadrature forms)
 * and k_G (S is linear in it; 0 with MARSCHNER_GLINT_CONSERVE). Numerical, by a
 * central difference of models re-created at x -+ h with h = 2^-17 |x| (near
 * cbrt(DBL_EPSILON) |x|, which balances truncation against rounding: a relative
 * error near 1e-10 where S is smooth, up to 1e-5 close to the TRT caustic, where S
 * varies fast; up to 3e-4 for an elliptical fiber in exact mode, whose traced roots
 * and caustics leave S a relative noise near 1e-10; d/da at a = 1 in exact mode,
 * one-sided into the traced ellipse where S can curve fast, up to 2e-3 of the
 * item's largest derivative): eta, the eccentricity, w_c, d_eta' and dh_M. Where x
 * + h or x - h is outside the accepted range (a = 1, dh_M = 2, eta at its lower
 * limit) a second-order one-sided difference is taken from the inside. S has kinks
 * (the glint's min(dh_M, ...), its smoothstep ends): there a difference gives the
 * mean of the two sides. The Kajiya-Kay kind does not depend on these parameters:
 * its derivatives are 0.
 *
 * A Marschner-kind model with MARSCHNER_LONGITUDINAL_DEON gets
 * MARSCHNER_ERROR_UNSUPPORTED_OPTION, for any n and `wanted` (since 1.3): the
 * analytic alpha and beta derivatives are the Gaussian's.
 *
 * Angles are checked as by marschner_eval_angles_batch; on any error nothing is
 * written. n = 0 succeeds and writes nothing. Since 1.2. */
MARSCHNER_API marschner_result_t marschner_eval_gradient_batch(
    const marschner_model_t *model, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, uint32_t wanted, double *rgb, double *grad);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_GRADIENT_H */

/* libmarschner: importance sampling omega_i and its density (since 1.3). */
#ifndef MARSCHNER_SAMPLE_H
#define MARSCHNER_SAMPLE_H

#include <stddef.h>
#include "export.h"
#include "model.h"
#include "result.h"

MARSCHNER_EXTERN_C_BEGIN

/* A path tracer's BSDF sampling: omega_r (towards the eye) is known, omega_i
 * (towards the light) is drawn, in the angles and frames of eval.h. Each item uses
 * four uniforms in [0, 1) (u[4 i] .. u[4 i + 3]) and writes
 *   - the drawn direction,
 *   - pdf: its density per unit solid angle, > 0,
 *   - weight[3 i + c] = S'_c cos(theta_i) / pdf, with S' = S / 2 the radiance-form
 *     BCSDF (eval.h): the estimate of L_r per unit L_i, finite everywhere.
 * The draw follows the model (docs/sampling.md): a lobe (or the residual) chosen
 * with probability from its power at theta_r, theta_i from a Gaussian in theta_h
 * cut to [-pi/2, pi/2], and the azimuth from an offset h uniform across the
 * fiber through the lobe's own exit-angle map (cubic or exact), so a circular
 * fiber's azimuth is drawn from the lobe's own shape; TRT adds its glints as a
 * component. Elliptical fibers draw from the circular proposal with a tenth
 * spread uniformly over the sphere, so that pdf > 0 wherever S > 0. The
 * Kajiya-Kay kind draws cosine-weighted: pdf = cos(theta_i) / pi^2.
 * The pdf calls return the density the sample calls draw from: bit for bit the
 * pdf a sample call wrote, given the angles or the wi it wrote, and the weight is
 * S' cos(theta_i) / pdf with the S the eval calls give for them (the vector calls
 * take S and the pdf at the angles the eval and pdf calls find for the wi drawn).
 *
 * Every input is checked before anything is computed, and on any error nothing is
 * written: theta_r and phi_r as in eval.h (MARSCHNER_ERROR_INVALID_ANGLE), each
 * uniform (MARSCHNER_ERROR_INVALID_UNIFORM), vectors and frames as in eval.h. The
 * single-item calls are the batch calls with n = 1, bit for bit; n = 0 succeeds
 * and writes nothing. */

/* Draws theta_i and phi_i (in (-pi, pi]) for each (theta_r, phi_r). Since 1.3. */
MARSCHNER_API marschner_result_t marschner_sample_angles_batch(
    const marschner_model_t *model, size_t n, const double *theta_r, const double *phi_r,
    const double *u, double *theta_i, double *phi_i, double *pdf, double *weight);

/* The density per unit solid angle of omega_i given omega_r. Since 1.3. */
MARSCHNER_API marschner_result_t marschner_pdf_angles_batch(
    const marschner_model_t *model, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, double *pdf);

/* From vectors, three doubles an item (eval.h: tangent u, v the major axis, or
 * NULL where eval.h allows it): wi receives the unit direction drawn. Since 1.3. */
MARSCHNER_API marschner_result_t marschner_sample_dirs_batch(
    const marschner_model_t *model, size_t n, const double *wr, const double *tangent,
    const double *v, const double *u, double *wi, double *pdf, double *weight);

/* The density of wi given wr, from vectors. Since 1.3. */
MARSCHNER_API marschner_result_t marschner_pdf_dirs_batch(
    const marschner_model_t *model, size_t n, const double *wi, const double *wr,
    const double *tangent, const double *v, double *pdf);

/* One item each. Since 1.3. */
MARSCHNER_API marschner_result_t marschner_sample_angles(const marschner_model_t *model,
                                                         double theta_r, double phi_r,
                                                         const double u[4], double *theta_i,
                                                         double *phi_i, double *pdf,
                                                         double weight[3]);
MARSCHNER_API marschner_result_t marschner_pdf_angles(const marschner_model_t *model,
                                                      double theta_i, double phi_i,
                                                      double theta_r, double phi_r,
                                                      double *pdf);
MARSCHNER_API marschner_result_t marschner_sample_dirs(const marschner_model_t *model,
                                                       const double wr[3],
                                                       const double tangent[3],
                                                       const double v[3], const double u[4],
                                                       double wi[3], double *pdf,
                                                       double weight[3]);
MARSCHNER_API marschner_result_t marschner_pdf_dirs(const marschner_model_t *model,
                                                    const double wi[3], const double wr[3],
                                                    const double tangent[3],
                                                    const double v[3], double *pdf);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_SAMPLE_H */

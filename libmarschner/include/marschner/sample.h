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
 * cut to [-pi/2, pi/2] (d'Eon's lobe: his vMF lobe about theta_r - 2 alpha), and
 * the azimuth from an offset h uniform across the fiber through the lobe's own
 * exit-angle map (cubic or exact), so a circular fiber's azimuth is drawn from the
 * lobe's own shape; TRT adds its glints as a component. Elliptical fibers draw
 * from the circular proposal with a tenth spread uniformly over the sphere, every
 * other fiber with 2^-12 of it (since 1.4), so that pdf > 0 and the weight finite
 * wherever S > 0, a lobe whose peak lies outside [-pi/2, pi/2] included (at most
 * 4 pi S' cos(theta_i) / 2^-12). Since 1.4 u[1] and u[2] enter turned by a half
 * (u + 1/2 modulo 1, which keeps the density): u = 0, a low-discrepancy sequence's
 * first point, draws each lobe's median, not its far edge. The Kajiya-Kay kind
 * draws cosine-weighted: pdf = cos(theta_i) / pi^2.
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

/* The same draws from three uniforms an item (u[3 i] .. u[3 i + 2]), for renderers
 * that hand a BSDF three (Mitsuba 3's sample1 and sample2, pbrt's uc and u): the
 * density drawn from is the four-uniform calls' (the pdf calls above give it, bit
 * for bit as there), and every uniform is used at its full precision; only what is
 * left of one after a choice is narrower. Each uniform's role:
 *   - u[0] chooses the lobe (or the residual; an elliptical fiber's uniform share
 *     first); with d'Eon's lobe what it leaves of the chosen lobe's share, rescaled
 *     to [0, 1), is the vMF draw's own azimuth;
 *   - u[1] draws theta_i (the lobe's longitudinal draw);
 *   - u[2] draws the azimuth through the offset h across the fiber; for TRT it also
 *     chooses between the lobe and the glints (share q, q/2 a side), as pbrt-v3/v4
 *     reuse the lobe choice's remainder: the glints take u[2] < q, the lobe the rest,
 *     and what u[2] leaves of that part, rescaled to [0, 1), draws h or the glint's
 *     offset.
 * A remainder after a choice of probability q keeps about b + log2(q) of a b-bit
 * uniform's bits: a double's 53 less log2(1/q), a renderer's 23- or 24-bit float
 * less log2(1/q), so a glint share q of 0.1 leaves about 19 of Mitsuba's 23 bits for
 * the glint's offset (the choices themselves are exact). The four-uniform calls take
 * TRT's choice from u[3] instead. With no glints (q = 0) the three-uniform draw is
 * the four-uniform draw's, bit for bit, for any u[3]. Checks and errors as above. */

/* From angles, as marschner_sample_angles_batch. Since 1.4. */
MARSCHNER_API marschner_result_t marschner_sample_angles3_batch(
    const marschner_model_t *model, size_t n, const double *theta_r, const double *phi_r,
    const double *u, double *theta_i, double *phi_i, double *pdf, double *weight);

/* From vectors, as marschner_sample_dirs_batch. Since 1.4. */
MARSCHNER_API marschner_result_t marschner_sample_dirs3_batch(
    const marschner_model_t *model, size_t n, const double *wr, const double *tangent,
    const double *v, const double *u, double *wi, double *pdf, double *weight);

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

/* libmarschner: evaluating the BCSDF S(omega_i, omega_r). */
#ifndef MARSCHNER_EVAL_H
#define MARSCHNER_EVAL_H

#include <stddef.h>
#include "export.h"
#include "model.h"
#include "result.h"

MARSCHNER_EXTERN_C_BEGIN

/* The radiance-form BCSDF is S' = S / 2: a renderer computes
 * L_r = integral of S' L_i cos(theta_i) d omega_i (docs/tracer.md derives it), and the
 * white furnace is the integral of S' cos(theta_r) d omega_r. The model is
 * far-field: S is integrated over the fiber's width, so the offset h across the
 * fiber where a renderer's ray hit it is not an input (pbrt's HairBxDF is
 * near-field: it takes h and follows each lobe's one path at it). Use it where a
 * fiber is about a pixel wide or less, or average many hits.
 *
 * All calls write S = sum_p M_p N_p / cos^2(theta_d) per channel (RGB) into rgb,
 * and, when `lobes` is not NULL, each lobe's share: lobes[9 * i + 3 * p + c] for
 * item i, lobe p (enum marschner_lobe) and channel c. S is in 1/sr, radiance out
 * per irradiance on the fiber's projected width. With MARSCHNER_LONGITUDINAL_DEON
 * S = 2 sum_p M_p N_p / cos(theta_i), normalised at the eye (since 1.4; params.h);
 * MARSCHNER_FEATURE_RESIDUAL's lobe is added into TRT's share.
 *
 * Angles are in the fiber frame (u along the fiber root to tip, v and w across):
 * theta in [-pi/2, pi/2] from the normal plane towards u, phi any finite value,
 * from v towards w. omega_i points to the light, omega_r to the eye.
 *
 * The Kajiya-Kay kind writes S = K_d + K_s sin^p(T, H), its shading terms
 * K_d sin(T, L) and K_s sin^p(T, H) sin(T, L) divided by the sin(T, L) = cos theta_i
 * that a renderer applies (H the half vector of omega_i and omega_r, T the
 * tangent); its specular term fills lobe R, its diffuse term lobe TT, and TRT is 0.
 *
 * Every input is checked before anything is computed; on any error nothing is
 * written. The single-item calls are the batch calls with n = 1 and give
 * bit-identical results, and an item's S does not depend on the batch it is in.
 * Where the CPU and model have a vector kernel (docs/simd.md) a batch runs it,
 * within 2e-13 relative (times the size of the value's exponent) of the scalar
 * path that MARSCHNER_ISA=scalar selects. Since 1.4 the Kajiya-Kay kind and the
 * circular fiber with the Gaussian M_p, cubic or exact, give the scalar path's bits
 * there; batches of Kajiya-Kay and of that cubic fiber narrower than a vector (a
 * single item among them) run the scalar path, at its cost; in other configurations
 * a single item costs up to twice the scalar path's. */

/* Batch over n items; each array has n entries. rgb has 3n doubles, lobes (or
 * NULL) 9n. n = 0 succeeds and writes nothing. Since 1.0. */
MARSCHNER_API marschner_result_t marschner_eval_angles_batch(
    const marschner_model_t *model, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, double *rgb, double *lobes);

/* One item. Since 1.0. */
MARSCHNER_API marschner_result_t marschner_eval_angles(const marschner_model_t *model,
                                                       double theta_i, double phi_i,
                                                       double theta_r, double phi_r,
                                                       double rgb[3], double lobes[9]);

/* Batch from world-space vectors, three doubles an item: wi towards the light, wr
 * towards the eye, tangent u (root to tip) and v, the frame axis that orients an
 * elliptical cross section (its major axis). None need be unit length; v's part
 * along u is removed, and v must lie at least 1e-9 rad from u's line:
 * |u x v|^2 >= 1e-18 |u|^2 |v|^2, else MARSCHNER_ERROR_INVALID_FRAME (closer, its
 * part across u is too short to give a direction to rounding). v may be NULL for
 * a circular fiber (a = 1, or MARSCHNER_FEATURE_ECCENTRICITY off) and for the
 * Kajiya-Kay kind (since 1.4; 1.3 asked it of a Kajiya-Kay model with a < 1),
 * whose S does not depend on it. A direction along the fiber has azimuth 0.
 * Since 1.0. */
MARSCHNER_API marschner_result_t marschner_eval_dirs_batch(const marschner_model_t *model,
                                                           size_t n, const double *wi,
                                                           const double *wr,
                                                           const double *tangent,
                                                           const double *v, double *rgb,
                                                           double *lobes);

/* One item from vectors; v may be NULL as above. Since 1.0. */
MARSCHNER_API marschner_result_t marschner_eval_dirs(const marschner_model_t *model,
                                                     const double wi[3], const double wr[3],
                                                     const double tangent[3],
                                                     const double v[3], double rgb[3],
                                                     double lobes[9]);

/* Which item of a batch is bad (since 1.3). A batch call that fails writes nothing
 * and names no item; these take the same inputs and return the code that the batch
 * call returns (MARSCHNER_SUCCESS where it would succeed) with *bad_index the first
 * item at fault: the item whose single-item call fails with that code. *bad_index is
 * n when no item is at fault (success, or an error of the arguments as a whole: a
 * NULL array, v NULL for an elliptical fiber). bad_index NULL is
 * MARSCHNER_ERROR_NULL_ARGUMENT.
 *
 * Separate calls rather than batch variants with an index out-parameter: the batch
 * calls keep one form, a renderer that has checked its inputs pays nothing, one
 * that has not calls the checker only after a batch fails (errors are rare and the
 * check costs a few ns an item, no atan2, roots or evaluation), and every batch
 * that takes the same inputs (the angle calls of eval, gradient and pdf, the
 * direction calls of eval and pdf) shares one checker instead of each growing a
 * twin.
 *
 * The angles: theta_i, phi_i, theta_r, phi_r as marschner_eval_angles_batch takes
 * them; the code is MARSCHNER_ERROR_INVALID_ANGLE for a bad item. */
MARSCHNER_API marschner_result_t marschner_check_angles_batch(
    size_t n, const double *theta_i, const double *phi_i, const double *theta_r,
    const double *phi_r, size_t *bad_index);

/* The vectors as marschner_eval_dirs_batch takes them: the code is
 * MARSCHNER_ERROR_INVALID_DIRECTION for a bad wi or wr, else
 * MARSCHNER_ERROR_INVALID_FRAME for a tangent and v that make no frame. */
MARSCHNER_API marschner_result_t marschner_check_dirs_batch(const marschner_model_t *model,
                                                            size_t n, const double *wi,
                                                            const double *wr,
                                                            const double *tangent,
                                                            const double *v,
                                                            size_t *bad_index);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_EVAL_H */

/* Evaluation from vectors in a fiber frame (eval.h): each item checked and turned
 * into angles (frame.h) in blocks on the stack, each block evaluated as the angle
 * calls evaluate theirs (eval_block). */
#include <math.h>
#include <stddef.h>

#include "marschner/eval.h"
#include "eval_internal.h"
#include "frame.h"
#include "model_internal.h"

/* Items per block: 2 KiB of angles, within L1 beside the evaluation's own data. */
#define DIRS_BLOCK 64

marschner_result_t dirs_item_scaled(const double *wi, const double *wr, const double *tangent,
                                    const double *v, double a[3], double b[3], double t[3],
                                    double vs[3])
{
    if ((wi && !direction_scaled(wi, a)) || !direction_scaled(wr, b))
        return MARSCHNER_ERROR_INVALID_DIRECTION;
    if (!direction_scaled(tangent, t) || (v && !direction_scaled(v, vs)) ||
        !frame_ok(t, v ? vs : NULL))
        return MARSCHNER_ERROR_INVALID_FRAME;
    return MARSCHNER_SUCCESS;
}

marschner_result_t dirs_angles_scalar(size_t n, const double *wi, const double *wr,
                                      const double *tangent, const double *v, int absolute,
                                      double *theta_i, double *phi_i, double *theta_r,
                                      double *phi_r, size_t *bad_index)
{
    for (size_t i = 0; i < n; ++i) {
        double a[3], b[3], t[3], vs[3];
        marschner_result_t rc = dirs_item_scaled(wi + 3 * i, wr + 3 * i, tangent + 3 * i,
                                                 v ? v + 3 * i : NULL, a, b, t, vs);
        if (rc != MARSCHNER_SUCCESS) {
            *bad_index = i;
            return rc;
        }
        if (!theta_i) continue;
        frame f;
        frame_make(t, v ? vs : NULL, &f);
        frame_angles(&f, a, b, absolute, theta_i + i, phi_i + i, theta_r + i, phi_r + i);
    }
    *bad_index = n;
    return MARSCHNER_SUCCESS;
}

/* The arguments as a whole; then the first bad item's code and index (n if none),
 * by the model's conversion without its angles. */
static marschner_result_t dirs_check(const marschner_model_t *model, size_t n, const double *wi,
                                     const double *wr, const double *tangent, const double *v,
                                     size_t *bad_index)
{
    *bad_index = n;
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!wi || !wr || !tangent) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (!v && model->elliptical) return MARSCHNER_ERROR_INVALID_FRAME;
    return model->dirs_angles(n, wi, wr, tangent, v, 0, NULL, NULL, NULL, NULL, bad_index);
}

marschner_result_t marschner_check_dirs_batch(const marschner_model_t *model, size_t n,
                                              const double *wi, const double *wr,
                                              const double *tangent, const double *v,
                                              size_t *bad_index)
{
    if (!bad_index) return MARSCHNER_ERROR_NULL_ARGUMENT;
    return dirs_check(model, n, wi, wr, tangent, v, bad_index);
}

marschner_result_t marschner_eval_dirs_batch(const marschner_model_t *model, size_t n,
                                             const double *wi, const double *wr,
                                             const double *tangent, const double *v,
                                             double *rgb, double *lobes)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!wi || !wr || !tangent || !rgb) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (!v && model->elliptical) return MARSCHNER_ERROR_INVALID_FRAME;
    /* Nothing may be written before every item is checked: one block is checked
     * while it is converted, more than one are checked first by the conversion's
     * own tests, without its roots, divisions and inverse trigonometry. Every call
     * of a model converts with the model's conversion (sample.c too), so that
     * sample, pdf and eval agree on a direction to the last bit. */
    if (n > DIRS_BLOCK) {
        size_t bad;
        marschner_result_t rc = dirs_check(model, n, wi, wr, tangent, v, &bad);
        if (rc != MARSCHNER_SUCCESS) return rc;
    }
    double ti[DIRS_BLOCK], pi_[DIRS_BLOCK], tr[DIRS_BLOCK], pr[DIRS_BLOCK];
    for (size_t start = 0; start < n; start += DIRS_BLOCK) {
        size_t count = n - start < DIRS_BLOCK ? n - start : DIRS_BLOCK, bad;
        marschner_result_t rc =
            model->dirs_angles(count, wi + 3 * start, wr + 3 * start, tangent + 3 * start,
                               v ? v + 3 * start : NULL, model->elliptical, ti, pi_, tr, pr, &bad);
        if (rc != MARSCHNER_SUCCESS) return rc; /* only in a first and only block */
        eval_block(model, count, ti, pi_, tr, pr, rgb + 3 * start, lobes ? lobes + 9 * start : NULL);
    }
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_eval_dirs(const marschner_model_t *model, const double wi[3],
                                       const double wr[3], const double tangent[3],
                                       const double v[3], double rgb[3], double lobes[9])
{
    return marschner_eval_dirs_batch(model, 1, wi, wr, tangent, v, rgb, lobes);
}

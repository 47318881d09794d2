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

/* The arguments as a whole; then the first bad item's code and index (n if none). */
static marschner_result_t dirs_check(const marschner_model_t *model, size_t n, const double *wi,
                                     const double *wr, const double *tangent, const double *v,
                                     size_t *bad_index)
{
    *bad_index = n;
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!wi || !wr || !tangent) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (!v && model->elliptical) return MARSCHNER_ERROR_INVALID_FRAME;
    for (size_t i = 0; i < n; ++i) {
        double a[3], b[3], t[3], vs[3];
        marschner_result_t rc = dirs_item_scaled(wi + 3 * i, wr + 3 * i, tangent + 3 * i,
                                                 v ? v + 3 * i : NULL, a, b, t, vs);
        if (rc != MARSCHNER_SUCCESS) {
            *bad_index = i;
            return rc;
        }
    }
    return MARSCHNER_SUCCESS;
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
     * own tests, without its roots, divisions and inverse trigonometry. */
    if (n > DIRS_BLOCK) {
        size_t bad;
        marschner_result_t rc = dirs_check(model, n, wi, wr, tangent, v, &bad);
        if (rc != MARSCHNER_SUCCESS) return rc;
    }
    double ti[DIRS_BLOCK], pi_[DIRS_BLOCK], tr[DIRS_BLOCK], pr[DIRS_BLOCK];
    for (size_t start = 0; start < n; start += DIRS_BLOCK) {
        size_t count = n - start < DIRS_BLOCK ? n - start : DIRS_BLOCK;
        for (size_t k = 0; k < count; ++k) {
            size_t i = start + k;
            double a[3], b[3], t[3], vs[3];
            marschner_result_t rc = dirs_item_scaled(wi + 3 * i, wr + 3 * i, tangent + 3 * i,
                                                     v ? v + 3 * i : NULL, a, b, t, vs);
            if (rc != MARSCHNER_SUCCESS) return rc; /* only in a first and only block */
            frame f;
            frame_make(t, v ? vs : NULL, &f);
            frame_angles(&f, a, b, model->elliptical, &ti[k], &pi_[k], &tr[k], &pr[k]);
        }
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

/* libmarschner: tables of the azimuthal terms (since 1.2). A table holds N_p of a
 * circular fiber over a grid of |theta_d| and |phi| in [0, pi] per lobe (one plane
 * for the colourless N_R, three for TT and TRT) and evaluates S with N_p
 * interpolated bilinearly from it, M_p and 1/cos^2 theta_d computed exactly. Its
 * planes can be read for baking into textures. docs/tables-baked.md gives the
 * resolution rule, the error bound and the measured figures. With
 * MARSCHNER_LONGITUDINAL_DEON (1.3) N_p refracts at theta_i, not theta_d
 * (params.h), so the axis and range called theta_d below are |theta_i| there. */
#ifndef MARSCHNER_TABLE_H
#define MARSCHNER_TABLE_H

#include <stddef.h>
#include <stdint.h>
#include "export.h"
#include "model.h"
#include "result.h"

MARSCHNER_EXTERN_C_BEGIN

/* What to tabulate. Sized by params.h's size rule (the first released size is
 * MARSCHNER_TABLE_DESC_SIZE_1_2; 1.2 and 1.3 took their sizeof alone).
 *
 * Each lobe has a grid of its own. With both counts 0 its resolution is chosen
 * from `tolerance` and `floor`: the grid is refined until, per tabulated lobe and channel, the interpolated N_p
 * differs from the exact one by at most tolerance * max(N_p, floor * N_p,max) at
 * every probe point (the centre of each cell and the middle of each cell edge),
 * N_p,max the lobe's largest node value. With both counts given the grid is that
 * and the probes only measure its error (marschner_table_info_t). */
typedef struct marschner_table_desc {
    size_t size;              /* sizeof(marschner_table_desc_t) of the caller */
    uint32_t lobes;           /* MARSCHNER_FEATURE_R, _TT, _TRT bits to tabulate; each
                                 must be on in the model. Lobes the model computes
                                 but the table does not are evaluated exactly. */
    uint32_t theta_d_count;   /* nodes along |theta_d|, in [2, 65537], or 0 with phi_count 0;
                                 theta_d_count * phi_count at most 2^24 */
    uint32_t phi_count;       /* nodes along |phi| over [0, pi], in [2, 65537], or 0 */
    double theta_d_min;       /* |theta_d| range, 0 <= min < max <= pi/2 */
    double theta_d_max;
    double tolerance;         /* > 0: the relative error the chosen grid keeps */
    double floor;             /* in [0, 1): relative to each lobe's largest value */
    uint32_t max_count;       /* largest count per axis the choice may reach, in [2, 65537] */
    /* Since 1.4: the padding a 1.2 compiler added after max_count, named (never
     * read), so the next field starts past it. */
    uint32_t padding_1_4;
} marschner_table_desc_t;

/* The size of the 1.2 struct's fields: the smallest size accepted. */
#define MARSCHNER_TABLE_DESC_SIZE_1_2 \
    (offsetof(marschner_table_desc_t, max_count) + sizeof(uint32_t))
/* The size of the 1.4 struct, its padding included: sizeof(marschner_table_desc_t). */
#define MARSCHNER_TABLE_DESC_SIZE_1_4 \
    (offsetof(marschner_table_desc_t, padding_1_4) + sizeof(uint32_t))

/* Writes into the fields of *desc that `size` covers: every lobe, counts 0
 * (chosen), |theta_d| in [0, pi/2], tolerance 1e-3, floor 1e-2, max_count 4097.
 * MARSCHNER_ERROR_STRUCT_SIZE for a size the size rule (params.h) refuses.
 * Since 1.2. */
MARSCHNER_API marschner_result_t marschner_table_desc_init(marschner_table_desc_t *desc,
                                                           size_t size);

#define MARSCHNER_TABLE_DESC_INIT(desc) marschner_table_desc_init((desc), sizeof *(desc))

/* An immutable table with its own copy of the model: share it among threads. */
typedef struct marschner_table marschner_table_t;

/* Builds the table of `model`. MARSCHNER_ERROR_INVALID_TABLE for a desc whose
 * counts, range, tolerance, floor or max_count are wrong (NaN, inf, out of range)
 * or whose lobes are empty, unknown or off in the model;
 * MARSCHNER_ERROR_TABLE_UNSUPPORTED for a Kajiya-Kay or elliptical model (one whose
 * eccentricity is < 1 with MARSCHNER_FEATURE_ECCENTRICITY on) or, since 1.3, one
 * with MARSCHNER_FEATURE_RESIDUAL (glint_mode MARSCHNER_GLINT_CONSERVE is tabulated);
 * MARSCHNER_ERROR_TABLE_TOLERANCE if the chosen grid would pass max_count. On
 * error *table is untouched. Since 1.2. */
MARSCHNER_API marschner_result_t marschner_table_create(const marschner_model_t *model,
                                                        const marschner_table_desc_t *desc,
                                                        marschner_table_t **table);

/* Frees a table; NULL is a no-op. Since 1.2. */
MARSCHNER_API void marschner_table_destroy(marschner_table_t *table);

/* What a table holds. Sized by params.h's size rule: the library writes the
 * fields the caller's size covers. */
typedef struct marschner_table_info {
    size_t size;              /* set by the caller: sizeof(marschner_table_info_t) */
    uint32_t lobes;           /* the tabulated lobes' MARSCHNER_FEATURE_* bits */
    uint32_t theta_d_count[3]; /* per lobe (enum marschner_lobe); 0 when not tabulated */
    uint32_t phi_count[3];
    double theta_d_min;
    double theta_d_max;
    size_t memory;            /* bytes of the planes (32-bit floats) */
    /* Per lobe (enum marschner_lobe), the largest probed
     * |N_table - N| / max(N, floor * N_max) over its channels; 0 for a lobe not
     * tabulated. */
    double probe_error[3];
    double node_max[3];       /* N_max per lobe: its largest node value over channels */
} marschner_table_info_t;

/* The size of the 1.2 struct, and of this one (it has no tail padding). */
#define MARSCHNER_TABLE_INFO_SIZE_1_2 (offsetof(marschner_table_info_t, node_max) + 3 * sizeof(double))

/* Fills the fields of *info that info->size covers (the size rule, params.h:
 * MARSCHNER_ERROR_STRUCT_SIZE for a size it refuses, and for a size below
 * MARSCHNER_TABLE_INFO_SIZE_1_2 since 1.4). Since 1.2. */
MARSCHNER_API marschner_result_t marschner_table_get_info(const marschner_table_t *table,
                                                          marschner_table_info_t *info);

/* Copies the plane of one lobe: N_p at node (i, j), |theta_d| = min + (max - min)
 * i / (theta_d_count[lobe] - 1) and |phi| = pi j / (phi_count[lobe] - 1), channel c,
 * into out[(i * phi_count[lobe] + j) * channels + c], 1/rad, with channels 1 for R
 * and 3 for TT and TRT. `count` is the number of floats out holds; it must be at
 * least theta_d_count[lobe] * phi_count[lobe] * channels (MARSCHNER_ERROR_INVALID_TABLE otherwise, or
 * when the lobe is not tabulated). Since 1.2. */
MARSCHNER_API marschner_result_t marschner_table_get(const marschner_table_t *table,
                                                     int32_t lobe, float *out, size_t count);

/* As marschner_eval_angles_batch (eval.h), for the table's model, with each
 * tabulated N_p interpolated bilinearly at (|theta_d|, |phi|).
 * MARSCHNER_ERROR_OUTSIDE_TABLE if an item's |theta_d| lies outside the table's
 * range; nothing is written on any error. The code is the first bad item's (since
 * 1.3; 1.2 returned MARSCHNER_ERROR_INVALID_ANGLE for any batch with a bad angle,
 * even one after an item outside the range). Since 1.2. */
MARSCHNER_API marschner_result_t marschner_table_eval_angles_batch(
    const marschner_table_t *table, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, double *rgb, double *lobes);

/* The first bad item of a batch marschner_table_eval_angles_batch would refuse,
 * as marschner_check_angles_batch (eval.h): MARSCHNER_ERROR_INVALID_ANGLE or
 * MARSCHNER_ERROR_OUTSIDE_TABLE, with *bad_index that item's index (n when no item
 * is at fault). Since 1.3. */
MARSCHNER_API marschner_result_t marschner_table_check_angles_batch(
    const marschner_table_t *table, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, size_t *bad_index);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_TABLE_H */

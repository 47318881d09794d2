/* libmarschner: scene plans (since 1.2). Given what a scene holds (ranges of the
 * fiber parameters), which directions it queries (ranges of theta_i, theta_r and
 * the relative azimuth) and the error it tolerates, a plan decides which lobes
 * and features (params.features) the scene can leave out, with a proven bound on
 * the error that causes anywhere in the scene's domain. docs/plan.md derives the
 * bounds. */
#ifndef MARSCHNER_PLAN_H
#define MARSCHNER_PLAN_H

#include <stddef.h>
#include <stdint.h>
#include "export.h"
#include "model.h"
#include "params.h"
#include "result.h"

MARSCHNER_EXTERN_C_BEGIN

/* A closed interval [min, max]; min == max is one value. */
typedef struct marschner_range {
    double min, max;
} marschner_range_t;

/* A scene, sized by params.h's size rule (its first released size is
 * MARSCHNER_SCENE_SIZE_1_2, its sizeof). Angles in radians. Lobe shifts and widths are given for R;
 * TT and TRT take the tied ranges (alpha_TT = -alpha_R/2, alpha_TRT = -3 alpha_R/2,
 * beta_TT = beta_R/2, beta_TRT = 2 beta_R), whatever the models' own ties.
 *
 * The error of a plan is, per channel and direction pair,
 * |S_plan - S_full| / max(S_full, floor): relative, except where S_full is below
 * `floor`, where it is measured against floor. */
typedef struct marschner_scene {
    size_t size;                      /* sizeof(marschner_scene_t) of the caller */
    int32_t azimuthal;                /* enum marschner_azimuthal of the scene's models */
    marschner_range_t eta;
    marschner_range_t sigma_a[3];     /* per channel, 1/radius; max may be +inf */
    marschner_range_t eccentricity;
    marschner_range_t alpha_r;        /* alpha_R */
    marschner_range_t beta_r;         /* beta_R */
    marschner_range_t glint_scale;    /* k_G */
    marschner_range_t glint_width;    /* w_c */
    marschner_range_t glint_fade;     /* d_eta' */
    marschner_range_t glint_limit;    /* dh_M */
    marschner_range_t theta_i;        /* in [-pi/2, pi/2] */
    marschner_range_t theta_r;        /* in [-pi/2, pi/2] */
    marschner_range_t phi;            /* |phi_r - phi_i| wrapped to [0, pi] */
    double tolerance;                 /* the largest error the scene accepts, > 0 */
    double floor;                     /* S level below which error is absolute, >= 0 */
} marschner_scene_t;

/* The size of the 1.2 struct, and of this one (it has no tail padding). */
#define MARSCHNER_SCENE_SIZE_1_2 (offsetof(marschner_scene_t, floor) + sizeof(double))

/* Writes into the fields of *scene that `size` covers: every range one value, the
 * defaults of marschner_params_init, every direction (theta_i, theta_r in
 * [-pi/2, pi/2], phi in [0, pi]), tolerance 1e-3, floor 0, the cubic mode.
 * MARSCHNER_ERROR_STRUCT_SIZE for a size the size rule (params.h) refuses.
 * Since 1.2. */
MARSCHNER_API marschner_result_t marschner_scene_init(marschner_scene_t *scene, size_t size);

#define MARSCHNER_SCENE_INIT(scene) marschner_scene_init((scene), sizeof *(scene))

/* An immutable plan: share it among threads. */
typedef struct marschner_plan marschner_plan_t;

/* What a plan chose. Sized by params.h's size rule: the library writes the
 * fields the caller's size covers. */
typedef struct marschner_plan_info {
    size_t size;                      /* set by the caller: sizeof(marschner_plan_info_t) */
    /* The MARSCHNER_FEATURE_* bits the scene keeps. GLINTS left out (with TRT kept)
     * means the glint lobe: marschner_plan_model_create then sets k_G = 0 and keeps
     * the caustic's suppression, since the bare TRT that the GLINTS bit off gives
     * (1.3) has peaks no bound covers. */
    uint32_t features;
    double error_bound;               /* bound on the plan's error over the scene, <= tolerance */
    /* The bound each bit would cause alone if it were left out (+inf when none is
     * known), indexed by bit: R, TT, TRT, glints, eccentricity. */
    double omit_bound[5];
    double cost_full;                 /* modelled ns per evaluation of the full model */
    double cost_plan;                 /* modelled ns per evaluation of the plan's model */
    size_t memory;                    /* bytes the plan's models take beyond a full model's */
    uint32_t cells;                   /* cells of the domain the bound was taken over */
    /* Since 1.4: the padding a 1.2 compiler added after cells, named (never
     * written), so the next field starts past it. */
    uint32_t padding_1_4;
} marschner_plan_info_t;

/* The size of the 1.2 struct's fields: the smallest size accepted. */
#define MARSCHNER_PLAN_INFO_SIZE_1_2 (offsetof(marschner_plan_info_t, cells) + sizeof(uint32_t))
/* The size of the 1.4 struct, its padding included: sizeof(marschner_plan_info_t). */
#define MARSCHNER_PLAN_INFO_SIZE_1_4 \
    (offsetof(marschner_plan_info_t, padding_1_4) + sizeof(uint32_t))

/* Validates the scene and makes its plan. MARSCHNER_ERROR_INVALID_SCENE names a
 * range that is NaN, reversed, outside what marschner_params_validate accepts, or
 * a tolerance not > 0 or floor < 0. MARSCHNER_ERROR_UNSUPPORTED_OPTION (since 1.3)
 * for exact mode with eccentricity below 1: exact mode traces an elliptical fiber
 * itself, which the bounds (written for the cubic's eta*) do not cover. On error
 * *plan is untouched. Since 1.2. */
MARSCHNER_API marschner_result_t marschner_plan_create(const marschner_scene_t *scene,
                                                       marschner_plan_t **plan);

/* Frees a plan; NULL is a no-op. Since 1.2. */
MARSCHNER_API void marschner_plan_destroy(marschner_plan_t *plan);

/* Fills the fields of *info that info->size covers (the size rule, params.h:
 * MARSCHNER_ERROR_STRUCT_SIZE for a size it refuses, and for a size below
 * MARSCHNER_PLAN_INFO_SIZE_1_2 since 1.4). Since 1.2. */
MARSCHNER_API marschner_result_t marschner_plan_get_info(const marschner_plan_t *plan,
                                                         marschner_plan_info_t *info);

/* Makes a model of `params` with the plan's features (intersected with
 * params->features). MARSCHNER_ERROR_OUTSIDE_SCENE if a parameter lies outside the
 * scene's ranges or its azimuthal mode differs, since then the bound says nothing.
 * MARSCHNER_ERROR_UNSUPPORTED_OPTION (since 1.3) for params the bounds do not cover:
 * a Marschner-kind params with MARSCHNER_LONGITUDINAL_DEON (the bounds are the
 * Gaussian M_p's), glint_mode MARSCHNER_GLINT_CONSERVE or MARSCHNER_FEATURE_RESIDUAL.
 * The error bound holds for directions inside the scene's ranges. Since 1.2. */
MARSCHNER_API marschner_result_t marschner_plan_model_create(const marschner_plan_t *plan,
                                                             const marschner_params_t *params,
                                                             marschner_model_t **model);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_PLAN_H */

/* The model object's layout. Internal. */
#ifndef MARSCHNER_MODEL_INTERNAL_H
#define MARSCHNER_MODEL_INTERNAL_H

#include "marschner/params.h"

#include "azimuthal.h"
#include "longitudinal.h"
#include "power.h"
#include "proposal.h"
#include "simd/kernels.h"

/* The model's own copies of its tables into `to` (from `from`'s), for a copy of the
 * model that must outlive it (table.c); 0 where memory runs out. */
int model_copy_tables(marschner_model_t *to, const marschner_model_t *from);

/* What model_copy_tables or the model's creation allocated. */
void model_free_tables(marschner_model_t *m);

struct marschner_model {
    marschner_params_t params;           /* as validated, at this library's size */
    longitudinal_lobe lobe[MARSCHNER_LOBE_COUNT];
    glint_params glint;
    double sigma_a[3];
    int kajiya_kay;                      /* the Kajiya-Kay kind */
    int exact;                           /* exact Snell instead of the cubic */
    int elliptical;                      /* a < 1: TRT uses eta*(phi_h) (cubic) */
    /* eta*(phi_h) - 1 = (eta - 1) (b_min + 2 sin^2(phi_h) b_span), both terms >= 0 */
    double eta_star_b_min;               /* 2 a^2 - 1 > 0 */
    double eta_star_b_span;              /* a^-2 - a^2 >= 0 */
    int ellipse_exact;                   /* elliptical in exact mode: every lobe from the
                                            exact 2D trace of the ellipse (exit_ellipse.h) */
    double axis_major, axis_minor;       /* its semi-axes 1/sqrt(a) along v, sqrt(a) along w */
    int lobe_on[MARSCHNER_LOBE_COUNT];   /* params.features' lobe bits: a lobe off is skipped */
    int residual;                        /* MARSCHNER_FEATURE_RESIDUAL: the p >= 3 lobe, in TRT's share */
    longitudinal_lobe residual_lobe;     /* its M: alpha 0, beta_TRT */
    /* A circular fiber's powers as functions of the refraction angle (power.h), made
     * with the model where it needs them (NULL otherwise), one block it owns:
     * CONSERVE's removed power and the residual's power. */
    power_table *removed_table, *residual_table;
    ellipse_residual_table residual_ellipse; /* its power on an elliptical fiber (power.h),
                                                set where elliptical and residual are */
    proposal_table proposal;             /* the sampler's lobe powers (proposal.h) */
    eval_block_fn block_kernel;          /* eval_block's vector kernel, NULL: eval_item's loop */
    const char *isa;                     /* the path it runs: scalar, sse2, avx2, avx512 */
    size_t scalar_below;                 /* smaller batches take eval_item's loop (simd_select) */
    const proposal_kernel *proposal_kernel; /* the sampler's proposal in lanes, NULL:
                                               proposal.c's */
    size_t proposal_scalar_below;        /* smaller batches take proposal.c
                                            (simd_select_proposal) */
    dirs_angles_fn dirs_angles;          /* the direction calls' conversion (every call of a
                                            model the same, for sample/pdf/eval to agree) */
};

#endif /* MARSCHNER_MODEL_INTERNAL_H */

/* Model creation: validate once, precompute everything direction-independent. */
#include <stdlib.h>
#include <string.h>

#include "marschner/model.h"
#include "eval_internal.h"
#include "model_internal.h"
#include "params_internal.h"

marschner_result_t marschner_model_create(const marschner_params_t *params,
                                          marschner_model_t **out)
{
    if (!params || !out) return MARSCHNER_ERROR_NULL_ARGUMENT;
    marschner_result_t rc = marschner_params_validate(params);
    if (rc != MARSCHNER_SUCCESS) return rc;

    marschner_model_t *m = malloc(sizeof *m);
    if (!m) return MARSCHNER_ERROR_OUT_OF_MEMORY;
    params_complete(params, &m->params); /* validated above, so it succeeds */

    const marschner_params_t *p = &m->params;
    int deon = p->longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    for (int l = 0; l < MARSCHNER_LOBE_COUNT; ++l)
        longitudinal_lobe_init(&m->lobe[l], p->alpha[l], p->beta[l], deon);
    /* Glints off: the bare TRT lobe, neither suppressed nor glinting. */
    uint32_t features = p->features;
    glint_params_init(&m->glint, (features & MARSCHNER_FEATURE_GLINTS) != 0, p->glint_scale,
                      p->glint_width, p->glint_fade, p->glint_limit,
                      p->glint_mode == MARSCHNER_GLINT_CONSERVE);
    /* The residual (p >= 3) lobe: TRT's width, unshifted. */
    m->residual = (features & MARSCHNER_FEATURE_RESIDUAL) != 0;
    longitudinal_lobe_init(&m->residual_lobe, 0.0, p->beta[MARSCHNER_LOBE_TRT], deon);
    m->lobe_on[MARSCHNER_LOBE_R] = (features & MARSCHNER_FEATURE_R) != 0;
    m->lobe_on[MARSCHNER_LOBE_TT] = (features & MARSCHNER_FEATURE_TT) != 0;
    m->lobe_on[MARSCHNER_LOBE_TRT] = (features & MARSCHNER_FEATURE_TRT) != 0;
    for (int c = 0; c < 3; ++c) m->sigma_a[c] = p->sigma_a[c];

    m->kajiya_kay = p->kind == MARSCHNER_KIND_KAJIYA_KAY;
    m->exact = p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT;
    /* eta*_1 = 2(eta-1)a^2 - eta + 2 = 1 + (eta-1)(2a^2 - 1) and
     * eta*_2 = 1 + (eta-1)(2/a^2 - 1) (docs/model.md), so
     * eta*(phi_h) = 1 + (eta-1)((2a^2 - 1) + (1 - cos 2 phi_h)(a^-2 - a^2)): written
     * so, eta* - 1 is a sum of non-negative terms that no rounding takes to 0 or
     * below, even for a a few ulp above 1/sqrt(2) or eta near 1. */
    double a = p->eccentricity;
    /* Eccentricity off evaluates as a = 1; Kajiya-Kay has no cross section (it
     * ignores the feature bits), so it never needs v. */
    m->elliptical = !m->kajiya_kay && a < 1.0 && (features & MARSCHNER_FEATURE_ECCENTRICITY);
    m->eta_star_b_min = fma(2.0 * a, a, -1.0);
    m->eta_star_b_span = 1.0 / (a * a) - a * a;
    /* Exact mode traces the ellipse itself; the cubic keeps the paper's eta*. */
    m->ellipse_exact = m->elliptical && m->exact;
    ellipse_axes(a, &m->axis_major, &m->axis_minor);
    /* The traced ellipse's p >= 3 and TRT powers: the residual in both modes (its
     * paths followed to the end only with RESIDUAL), the cubic's TRT power. */
    if (m->elliptical && (m->residual || (!m->exact && m->lobe_on[MARSCHNER_LOBE_TRT])) &&
        !m->kajiya_kay)
    {
        ellipse_residual_table_init(&m->residual_ellipse, p->eta, m->axis_major, m->axis_minor,
                                    m->residual, m->sigma_a);
        if (!m->exact && m->lobe_on[MARSCHNER_LOBE_TRT]) eval_trt_power_init(m);
    }
    /* A circular fiber's CONSERVE and RESIDUAL powers, tabulated once (power.h): no
     * evaluation integrates. */
    m->removed_table = m->residual_table = NULL;
    int need_removed = !m->kajiya_kay && !m->elliptical && m->glint.on && m->glint.conserve &&
                       m->lobe_on[MARSCHNER_LOBE_TRT];
    int need_residual = !m->kajiya_kay && !m->elliptical && m->residual;
    if (need_removed || need_residual) {
        power_table *block = malloc((size_t)(need_removed + need_residual) * sizeof *block);
        if (!block) {
            free(m);
            return MARSCHNER_ERROR_OUT_OF_MEMORY;
        }
        if (need_removed) {
            m->removed_table = block++;
            power_table_removed_init(m->removed_table, p->eta, m->exact, &m->glint, m->sigma_a);
        }
        if (need_residual) {
            m->residual_table = block;
            power_table_residual_init(m->residual_table, p->eta, m->sigma_a);
        }
    }
    if (!m->kajiya_kay) proposal_table_init(&m->proposal, m);
    /* Last: the kernel's choice reads the configuration above. */
    m->block_kernel = simd_select(m, &m->isa, &m->scalar_below);
    m->proposal_kernel = simd_select_proposal(m, &m->proposal_scalar_below);
    m->dirs_angles = simd_select_dirs();

    *out = m;
    return MARSCHNER_SUCCESS;
}

/* The block's start: the first table the model has. */
static power_table *tables_block(const marschner_model_t *m)
{
    return m->removed_table ? m->removed_table : m->residual_table;
}

void model_free_tables(marschner_model_t *m)
{
    free(tables_block(m));
    m->removed_table = m->residual_table = NULL;
}

int model_copy_tables(marschner_model_t *to, const marschner_model_t *from)
{
    int count = (from->removed_table != NULL) + (from->residual_table != NULL);
    to->removed_table = to->residual_table = NULL;
    if (count == 0) return 1;
    power_table *block = malloc((size_t)count * sizeof *block);
    if (!block) return 0;
    memcpy(block, tables_block(from), (size_t)count * sizeof *block);
    if (from->removed_table) to->removed_table = block++;
    if (from->residual_table) to->residual_table = block;
    return 1;
}

void marschner_model_destroy(marschner_model_t *model)
{
    if (!model) return;
    model_free_tables(model);
    free(model);
}

marschner_result_t marschner_model_get_params(const marschner_model_t *model,
                                              marschner_params_t *out)
{
    if (!model || !out) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t size = out->size;
    if (!params_size_ok(size)) return MARSCHNER_ERROR_STRUCT_SIZE; /* as params_init */
    memcpy(out, &model->params, params_fields_size(size));
    out->size = size;
    return MARSCHNER_SUCCESS;
}

/* Parameter defaults and validation. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "marschner/params.h"
#include "numeric.h"
#include "params_internal.h"
#include "struct_size.h"

#define DEG (MARSCHNER_PI / 180.0)

/* Limits, each explained in README.md's parameter table. */
/* 2/sqrt(3) = 1.15470 is where the cubic's TT map turns; the margin keeps TT's
 * slope a1 at least 1e-3 from zero, so N_TT stays finite in rounding. */
#define ETA_MIN_CUBIC 1.155
#define ETA_MIN_EXACT 1.0
#define ETA_MAX 1e6
/* The double nearest 1/sqrt(2), which lies above it: eta*_1 > 1 from it on. */
#define ECCENTRICITY_MIN 0.70710678118654752440
#define WIDTH_MIN 1e-8
#define GLINT_SHAPE_MIN 1e-6 /* d_eta' and dh_M: far above where differences underflow */
#define COEFFICIENT_MAX 1e6  /* k_G, K_d, K_s: far beyond use, far below overflow of S */
#define KK_EXPONENT_MIN 1.0
#define KK_EXPONENT_MAX 1e4

/* The 1.2 struct ends in a uint32_t, so a 1.2 compiler's sizeof pads it to the
 * struct's alignment; those padding bytes are where 1.3's `longitudinal` lies.
 * A 1.2 caller's sizeof is accepted and read as the 1.2 struct. */
typedef struct params_alignment {
    char c;
    marschner_params_t p;
} params_alignment;
#define PARAMS_ALIGN offsetof(params_alignment, p)
#define PARAMS_SIZE_1_2_PADDED \
    ((MARSCHNER_PARAMS_SIZE_1_2 + PARAMS_ALIGN - 1) / PARAMS_ALIGN * PARAMS_ALIGN)

/* params.h's rule: sizeof is the documented size, padding included. */
typedef char params_size_is_documented[sizeof(marschner_params_t) == MARSCHNER_PARAMS_SIZE_1_4 ? 1 : -1];

#define PARAMS_END(field) FIELD_END(marschner_params_t, field)
static const size_t params_field_ends[] = {
    PARAMS_END(eta), PARAMS_END(sigma_a), PARAMS_END(eccentricity), PARAMS_END(alpha),
    PARAMS_END(beta), PARAMS_END(glint_scale), PARAMS_END(glint_width), PARAMS_END(glint_fade),
    PARAMS_END(glint_limit), PARAMS_END(kind), PARAMS_END(azimuthal), PARAMS_END(kk_diffuse),
    PARAMS_END(kk_specular), PARAMS_END(kk_exponent), PARAMS_END(features),
    PARAMS_END(longitudinal), PARAMS_END(glint_mode)};

static const struct_layout params_layout = {
    MARSCHNER_PARAMS_SIZE_1_0, sizeof(marschner_params_t), params_field_ends,
    sizeof params_field_ends / sizeof params_field_ends[0],
    /* Where the padding already ends the 1.2 fields (32-bit ABIs), it is no case. */
    PARAMS_SIZE_1_2_PADDED == MARSCHNER_PARAMS_SIZE_1_2 ? 0 : PARAMS_SIZE_1_2_PADDED,
    MARSCHNER_PARAMS_SIZE_1_2};

int params_size_ok(size_t size) { return struct_fields_covered(&params_layout, size) != 0; }

size_t params_fields_size(size_t size) { return struct_fields_covered(&params_layout, size); }

marschner_result_t marschner_params_init(marschner_params_t *params, size_t size)
{
    if (!params) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (!params_size_ok(size)) return MARSCHNER_ERROR_STRUCT_SIZE;
    marschner_params_t d;
    memset(&d, 0, sizeof d);
    d.size = size;
    d.eta = 1.55;
    d.sigma_a[0] = 0.5;
    d.sigma_a[1] = 0.8;
    d.sigma_a[2] = 1.4;
    d.eccentricity = 1.0;
    d.alpha[MARSCHNER_LOBE_R] = -7.5 * DEG;
    d.beta[MARSCHNER_LOBE_R] = 7.5 * DEG;
    d.glint_scale = 0.5;
    d.glint_width = 15.0 * DEG;
    d.glint_fade = 0.3;
    d.glint_limit = 0.5;
    d.kind = MARSCHNER_KIND_MARSCHNER;
    d.azimuthal = MARSCHNER_AZIMUTHAL_CUBIC;
    d.kk_diffuse[0] = 0.1;
    d.kk_diffuse[1] = 0.07;
    d.kk_diffuse[2] = 0.05;
    d.kk_specular[0] = d.kk_specular[1] = d.kk_specular[2] = 0.3;
    d.kk_exponent = 40.0;
    d.features = MARSCHNER_FEATURE_ALL;
    d.longitudinal = MARSCHNER_LONGITUDINAL_GAUSSIAN;
    d.glint_mode = MARSCHNER_GLINT_SCALE;
    marschner_params_tie_lobes(&d);
    memcpy(params, &d, params_fields_size(size));
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_params_tie_lobes(marschner_params_t *params)
{
    if (!params) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (!params_size_ok(params->size)) return MARSCHNER_ERROR_STRUCT_SIZE;
    double alpha = params->alpha[MARSCHNER_LOBE_R], beta = params->beta[MARSCHNER_LOBE_R];
    params->alpha[MARSCHNER_LOBE_TT] = -0.5 * alpha;
    params->alpha[MARSCHNER_LOBE_TRT] = -1.5 * alpha;
    params->beta[MARSCHNER_LOBE_TT] = 0.5 * beta;
    params->beta[MARSCHNER_LOBE_TRT] = 2.0 * beta;
    return MARSCHNER_SUCCESS;
}

/* x in [lo, hi], false for NaN. */
static int in_range(double x, double lo, double hi) { return x >= lo && x <= hi; }

marschner_result_t params_complete(const marschner_params_t *in, marschner_params_t *out)
{
    if (!in) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (!params_size_ok(in->size)) return MARSCHNER_ERROR_STRUCT_SIZE;
    marschner_params_init(out, sizeof *out);
    memcpy(out, in, params_fields_size(in->size));
    out->size = sizeof *out;
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_params_validate(const marschner_params_t *params)
{
    marschner_params_t full;
    marschner_result_t rc = params_complete(params, &full);
    if (rc != MARSCHNER_SUCCESS) return rc;
    const marschner_params_t *p = &full;
    /* The feature bits of the release whose fields the caller's size covers. */
    uint32_t features_known = params_fields_size(params->size) >= PARAMS_END(longitudinal)
                                  ? MARSCHNER_FEATURE_ALL_1_3
                                  : MARSCHNER_FEATURE_ALL;
    /* The enums first: the bounds on eta depend on the azimuthal mode. */
    if (p->kind != MARSCHNER_KIND_MARSCHNER && p->kind != MARSCHNER_KIND_KAJIYA_KAY)
        return MARSCHNER_ERROR_INVALID_KIND;
    if (p->azimuthal != MARSCHNER_AZIMUTHAL_CUBIC && p->azimuthal != MARSCHNER_AZIMUTHAL_EXACT)
        return MARSCHNER_ERROR_INVALID_AZIMUTHAL;
    double eta_min = p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? ETA_MIN_EXACT : ETA_MIN_CUBIC;
    if (!(p->eta > eta_min && p->eta <= ETA_MAX)) return MARSCHNER_ERROR_INVALID_ETA;
    for (int c = 0; c < 3; ++c)
        if (!(p->sigma_a[c] >= 0.0)) return MARSCHNER_ERROR_INVALID_SIGMA_A;
    if (!(p->eccentricity >= ECCENTRICITY_MIN && p->eccentricity <= 1.0))
        return MARSCHNER_ERROR_INVALID_ECCENTRICITY;
    for (int l = 0; l < MARSCHNER_LOBE_COUNT; ++l)
        if (!in_range(p->alpha[l], -MARSCHNER_HALF_PI, MARSCHNER_HALF_PI))
            return MARSCHNER_ERROR_INVALID_ALPHA;
    for (int l = 0; l < MARSCHNER_LOBE_COUNT; ++l)
        if (!in_range(p->beta[l], WIDTH_MIN, MARSCHNER_PI)) return MARSCHNER_ERROR_INVALID_BETA;
    if (!in_range(p->glint_scale, 0.0, COEFFICIENT_MAX))
        return MARSCHNER_ERROR_INVALID_GLINT_SCALE;
    if (!in_range(p->glint_width, WIDTH_MIN, MARSCHNER_PI))
        return MARSCHNER_ERROR_INVALID_GLINT_WIDTH;
    if (!in_range(p->glint_fade, GLINT_SHAPE_MIN, DBL_MAX))
        return MARSCHNER_ERROR_INVALID_GLINT_FADE;
    if (!in_range(p->glint_limit, GLINT_SHAPE_MIN, 2.0))
        return MARSCHNER_ERROR_INVALID_GLINT_LIMIT;
    for (int c = 0; c < 3; ++c)
        if (!in_range(p->kk_diffuse[c], 0.0, COEFFICIENT_MAX) ||
            !in_range(p->kk_specular[c], 0.0, COEFFICIENT_MAX))
            return MARSCHNER_ERROR_INVALID_KAJIYA_KAY;
    if (!in_range(p->kk_exponent, KK_EXPONENT_MIN, KK_EXPONENT_MAX))
        return MARSCHNER_ERROR_INVALID_KAJIYA_KAY;
    if (p->features & ~features_known) return MARSCHNER_ERROR_INVALID_FEATURES;
    if (p->longitudinal != MARSCHNER_LONGITUDINAL_GAUSSIAN &&
        p->longitudinal != MARSCHNER_LONGITUDINAL_DEON)
        return MARSCHNER_ERROR_INVALID_LONGITUDINAL;
    if (p->glint_mode != MARSCHNER_GLINT_SCALE && p->glint_mode != MARSCHNER_GLINT_CONSERVE)
        return MARSCHNER_ERROR_INVALID_GLINT_MODE;
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_sigma_a_from_melanin(double eumelanin, double pheomelanin,
                                                  double sigma_a[3])
{
    /* d'Eon et al. 2011's absorption per unit concentration and fiber radius. */
    static const double eu[3] = {0.419, 0.697, 1.37}, pheo[3] = {0.187, 0.4, 1.05};
    if (!sigma_a) return MARSCHNER_ERROR_NULL_ARGUMENT;
    /* Finite and >= 0. A sum past DBL_MAX rounds to +inf, an opaque channel; no NaN
     * can arise, every term being finite and >= 0. */
    if (!in_range(eumelanin, 0.0, DBL_MAX) || !in_range(pheomelanin, 0.0, DBL_MAX))
        return MARSCHNER_ERROR_INVALID_MELANIN;
    for (int c = 0; c < 3; ++c) sigma_a[c] = eumelanin * eu[c] + pheomelanin * pheo[c];
    return MARSCHNER_SUCCESS;
}

/* Parameters from fuzzer bytes, and the result result.h documents for them.
 * Only the fields up to 1.2 are touched: later fields keep
 * marschner_params_init's defaults, so the targets stay valid as the struct
 * grows. */
#ifndef MARSCHNER_FUZZ_PARAMS_H
#define MARSCHNER_FUZZ_PARAMS_H

#include <marschner/marschner.h>

#include "fuzz_bytes.h"

/* The limits as result.h states them. */
#define FUZZ_ETA_MIN 1.155  /* the cubic's limit, excluded */
#define FUZZ_ETA_MAX 1e6
#define FUZZ_ECC_MIN 0.70710678118654752440  /* fl(1/sqrt(2)), above it: accepted */
#define FUZZ_WIDTH_MIN 1e-8
#define FUZZ_GLINT_SHAPE_MIN 1e-6 /* d_eta' and dh_M */
#define FUZZ_COEFFICIENT_MAX 1e6  /* k_G, K_d, K_s */
#define FUZZ_KK_EXPONENT_MIN 1.0
#define FUZZ_KK_EXPONENT_MAX 1e4

/* Where every S is asserted finite: the whole accepted domain of eta, a and
 * the widths, less one edge. S is linear in k_G, K_d and K_s, and any value up
 * to 1e6 is accepted, so S may exceed DBL_MAX only where the unscaled S does
 * beyond 1e302; the cap below is the accepted limit itself. The cubic's eta
 * starts one ulp above 1.155, an elliptical fiber's a at fl(1/sqrt(2)) itself
 * and the exact mode's eta one ulp above 1. */
#define FUZZ_LINEAR_SCALE_EVAL_MAX FUZZ_COEFFICIENT_MAX
#define FUZZ_ETA_CUBIC_EVAL_MIN 1.1550000000000002
#define FUZZ_ECC_EVAL_MIN FUZZ_ECC_MIN
#define FUZZ_ETA_ELLIPTICAL_EVAL_MIN 1.0000000000000002

static inline int fuzz_evaluation_checked(const marschner_params_t *p)
{
    int ok = p->glint_scale <= FUZZ_LINEAR_SCALE_EVAL_MAX && p->eccentricity >= FUZZ_ECC_EVAL_MIN;
    for (int c = 0; c < 3; ++c)
        ok &= p->kk_diffuse[c] <= FUZZ_LINEAR_SCALE_EVAL_MAX &&
              p->kk_specular[c] <= FUZZ_LINEAR_SCALE_EVAL_MAX;
    if (p->kind == MARSCHNER_KIND_MARSCHNER && p->azimuthal == MARSCHNER_AZIMUTHAL_CUBIC)
        ok &= p->eta >= FUZZ_ETA_CUBIC_EVAL_MIN;
    if (p->eccentricity < 1.0) ok &= p->eta >= FUZZ_ETA_ELLIPTICAL_EVAL_MIN;
    return ok;
}

#define FUZZ_COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* The double fields of 1.0 and 1.1 in struct order, as pointers into one struct. */
#define FUZZ_FIELD_COUNT 22
static inline void fuzz_param_fields(marschner_params_t *p, double *f[FUZZ_FIELD_COUNT])
{
    double *list[FUZZ_FIELD_COUNT] = {
        &p->eta,      &p->sigma_a[0],  &p->sigma_a[1], &p->sigma_a[2], &p->eccentricity,
        &p->alpha[0], &p->alpha[1],    &p->alpha[2],   &p->beta[0],    &p->beta[1],
        &p->beta[2],  &p->glint_scale, &p->glint_width, &p->glint_fade, &p->glint_limit,
        &p->kk_diffuse[0], &p->kk_diffuse[1], &p->kk_diffuse[2], &p->kk_specular[0],
        &p->kk_specular[1], &p->kk_specular[2], &p->kk_exponent};
    memcpy(f, list, sizeof list);
}

/* The parameters a failure report prints (see fuzz_watch_params). */
static const marschner_params_t *fuzz_watched_params;

static void fuzz_print_watched_params(void)
{
    const marschner_params_t *p = fuzz_watched_params;
    if (!p) return;
    fprintf(stderr, "  params: size %zu eta %.17g sigma_a (%.17g, %.17g, %.17g) a %.17g\n"
                    "  alpha (%.17g, %.17g, %.17g) beta (%.17g, %.17g, %.17g)\n"
                    "  glint scale %.17g width %.17g fade %.17g limit %.17g\n",
            p->size, p->eta, p->sigma_a[0], p->sigma_a[1], p->sigma_a[2], p->eccentricity,
            p->alpha[0], p->alpha[1], p->alpha[2], p->beta[0], p->beta[1], p->beta[2],
            p->glint_scale, p->glint_width, p->glint_fade, p->glint_limit);
    fprintf(stderr, "  kind %d azimuthal %d kk_diffuse (%.17g, %.17g, %.17g) kk_specular "
                    "(%.17g, %.17g, %.17g) kk_exponent %.17g\n",
            (int)p->kind, (int)p->azimuthal, p->kk_diffuse[0], p->kk_diffuse[1],
            p->kk_diffuse[2], p->kk_specular[0], p->kk_specular[1], p->kk_specular[2],
            p->kk_exponent);
    fprintf(stderr, "  features 0x%x\n", (unsigned)p->features);
}

/* Makes every failure report print *p. */
static inline void fuzz_watch_params(const marschner_params_t *p)
{
    fuzz_watched_params = p;
    fuzz_describe = fuzz_print_watched_params;
}

/* A value inside field k's documented range, and inside the domain where S is
 * asserted finite: spread over it, or one of its edges and stiff places. */
static inline double fuzz_valid_field(fuzz_bytes *in, int k, int exact)
{
    static const double eta_cubic[] = {FUZZ_ETA_CUBIC_EVAL_MIN, 1.1550000001, 1.2, 1.55, 2.0, 2.3, 10.0, 1e6};
    static const double eta_exact[] = {1.0000000000000002, 1.000001, 1.01, 1.1547005383792517,
                                       1.55, 2.0, 1e6};
    static const double kk[] = {0.0, 4.9e-324, 0.3, 1.0, FUZZ_LINEAR_SCALE_EVAL_MAX};
    static const double exponent[] = {FUZZ_KK_EXPONENT_MIN, 1.0000000000000002, 40.0,
                                      FUZZ_KK_EXPONENT_MAX};
    static const double sigma[] = {0.0, INFINITY, 4.9e-324, 1e-300, 0.5, 1e300, DBL_MAX};
    static const double ecc[] = {FUZZ_ECC_EVAL_MIN, 0.70710678118654768, 0.7072, 0.75, 0.85, 0.9999999999, 1.0};
    static const double alpha[] = {-FUZZ_HALF_PI, FUZZ_HALF_PI, 0.0, -0.1308996938995747};
    static const double width[] = {FUZZ_WIDTH_MIN, 1e-7, 0.13, 1.0, FUZZ_PI};
    static const double scale[] = {0.0, 0.5, 5.0, 100.0, FUZZ_LINEAR_SCALE_EVAL_MAX};
    static const double fade[] = {FUZZ_GLINT_SHAPE_MIN, 0.3, 1e300, DBL_MAX};
    static const double limit[] = {FUZZ_GLINT_SHAPE_MIN, 1e-3, 0.5, 2.0};
    int pick = fuzz_u8(in) & 1;
    switch (k) {
    case 0:
        if (exact)
            return pick ? fuzz_pick(in, eta_exact, FUZZ_COUNT(eta_exact))
                        : 1.0 + fuzz_log_range(in, 2.220446049250313e-16, FUZZ_ETA_MAX - 1.0);
        return pick ? fuzz_pick(in, eta_cubic, FUZZ_COUNT(eta_cubic))
                    : fuzz_log_range(in, FUZZ_ETA_CUBIC_EVAL_MIN, FUZZ_ETA_MAX);
    case 1: case 2: case 3:
        return pick ? fuzz_pick(in, sigma, FUZZ_COUNT(sigma)) : fuzz_log_range(in, 1e-6, 1e3);
    case 4: return pick ? fuzz_pick(in, ecc, FUZZ_COUNT(ecc))
                        : fuzz_in_range(in, FUZZ_ECC_EVAL_MIN, 1.0);
    case 5: case 6: case 7:
        return pick ? fuzz_pick(in, alpha, FUZZ_COUNT(alpha))
                    : fuzz_in_range(in, -FUZZ_HALF_PI, FUZZ_HALF_PI);
    case 8: case 9: case 10: case 12:
        return pick ? fuzz_pick(in, width, FUZZ_COUNT(width))
                    : fuzz_log_range(in, FUZZ_WIDTH_MIN, FUZZ_PI);
    case 11: return pick ? fuzz_pick(in, scale, FUZZ_COUNT(scale)) : fuzz_in_range(in, 0, 10);
    case 13: return pick ? fuzz_pick(in, fade, FUZZ_COUNT(fade)) : fuzz_log_range(in, 1e-6, 10);
    case 14: return pick ? fuzz_pick(in, limit, FUZZ_COUNT(limit)) : fuzz_log_range(in, 1e-6, 2);
    case 21:
        return pick ? fuzz_pick(in, exponent, FUZZ_COUNT(exponent))
                    : fuzz_log_range(in, FUZZ_KK_EXPONENT_MIN, FUZZ_KK_EXPONENT_MAX);
    default: return pick ? fuzz_pick(in, kk, FUZZ_COUNT(kk)) : fuzz_in_range(in, 0.0, 2.0);
    }
}

/* Values on and around every documented limit, and none at all. */
static inline double fuzz_special(fuzz_bytes *in)
{
    static const double v[] = {0.0, -0.0, NAN, -NAN, INFINITY, -INFINITY, 4.9e-324, -4.9e-324,
                               DBL_MIN, DBL_MAX, -DBL_MAX, 1.0, -1.0, 2.0, 2.0000000000000004,
                               FUZZ_ETA_MIN, 1.1547005383792517, FUZZ_ETA_MAX,
                               1000000.0000000001, FUZZ_ECC_MIN, 0.70710678118654768,
                               FUZZ_HALF_PI, -FUZZ_HALF_PI, 1.5707963267948968, FUZZ_PI,
                               3.1415926535897936, FUZZ_WIDTH_MIN, 9.999999999999998e-9,
                               FUZZ_KK_EXPONENT_MAX, 10000.000000000002, 0.9999999999999999};
    return fuzz_pick(in, v, FUZZ_COUNT(v));
}

/* An enum field: one of its values, any int32, or the default. */
static inline void fuzz_enum_field(fuzz_bytes *in, int32_t *field, int32_t count)
{
    switch (fuzz_u8(in) % 4) {
    case 0: *field = (int32_t)fuzz_u32(in); break;
    case 1: *field = (int32_t)(fuzz_u8(in) % count); break;
    case 2: *field = count; break; /* the first value past the enum */
    default: break;
    }
}

/* Feature bits: every bit, a subset of the defined ones, or any 32 bits. */
static inline uint32_t fuzz_features(fuzz_bytes *in, int any)
{
    uint8_t mode = fuzz_u8(in);
    if (any && mode % 3 == 0) return fuzz_u32(in);
    if (mode % 3 == 1) return (uint32_t)MARSCHNER_FEATURE_ALL_1_3;
    return fuzz_u8(in) & (uint32_t)MARSCHNER_FEATURE_ALL_1_3;
}

/* Fills *p from the bytes: each field raw, in range, special or default. */
static inline void fuzz_any_params(fuzz_bytes *in, marschner_params_t *p)
{
    fuzz_enum_field(in, &p->kind, 2);
    fuzz_enum_field(in, &p->azimuthal, 2);
    fuzz_enum_field(in, &p->longitudinal, 2);
    fuzz_enum_field(in, &p->glint_mode, 2);
    p->features = fuzz_features(in, 1);
    double *f[FUZZ_FIELD_COUNT];
    fuzz_param_fields(p, f);
    for (int k = 0; k < FUZZ_FIELD_COUNT; ++k) {
        switch (fuzz_u8(in) & 3) {
        case 0: *f[k] = fuzz_raw_double(in); break;
        case 1: *f[k] = fuzz_valid_field(in, k, p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT); break;
        case 2: *f[k] = fuzz_special(in); break;
        default: break; /* keep the default */
        }
    }
}

/* Fills *p with values that are all inside their documented ranges, and
 * inside the domain where S is asserted finite. */
static inline void fuzz_valid_params(fuzz_bytes *in, marschner_params_t *p)
{
    uint8_t mode = fuzz_u8(in);
    p->kind = mode & 4 ? MARSCHNER_KIND_KAJIYA_KAY : MARSCHNER_KIND_MARSCHNER;
    p->azimuthal = mode & 2 ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
    p->longitudinal = mode & 8 ? MARSCHNER_LONGITUDINAL_DEON : MARSCHNER_LONGITUDINAL_GAUSSIAN;
    p->glint_mode = mode & 16 ? MARSCHNER_GLINT_CONSERVE : MARSCHNER_GLINT_SCALE;
    p->features = fuzz_features(in, 0);
    int exact = p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT;
    double *f[FUZZ_FIELD_COUNT];
    fuzz_param_fields(p, f);
    uint8_t tie = fuzz_u8(in);
    for (int k = 0; k < FUZZ_FIELD_COUNT; ++k)
        if (fuzz_u8(in) & 1) *f[k] = fuzz_valid_field(in, k, exact);
    /* Often the paper's tied lobes, which keep alpha and beta in range only when
     * alpha_R is within pi/3 and beta_R within pi/2. */
    if ((tie & 1) && fabs(p->alpha[0]) <= FUZZ_PI / 3.0 && p->beta[0] <= FUZZ_HALF_PI &&
        p->beta[0] >= 2.0 * FUZZ_WIDTH_MIN)
        marschner_params_tie_lobes(p);
}

/* Whether x is in [lo, hi] (or (lo, hi] when open_lo); *fuzzy is set when x is
 * within a few ulps of a limit, where either answer is right. */
static inline int fuzz_in(double x, double lo, double hi, int open_lo, int *fuzzy)
{
    if (fuzz_near(x, lo) || fuzz_near(x, hi)) *fuzzy = 1;
    return (open_lo ? x > lo : x >= lo) && x <= hi;
}

/* The bytes of a struct of that size that the library reads, by params.h's size
 * rule: 0 for a size outside [1.0's size, sizeof]; a 1.2 compiler's sizeof, which
 * pads its struct to 8 bytes (x86-64 and aarch64), is read as the 1.2 struct;
 * else the end of the last field the size covers whole. */
static inline size_t fuzz_fields_size(size_t size)
{
    size_t padded_1_2 = (MARSCHNER_PARAMS_SIZE_1_2 + 7) / 8 * 8;
    if (size < MARSCHNER_PARAMS_SIZE_1_0 || size > sizeof(marschner_params_t)) return 0;
    if (size == padded_1_2) return MARSCHNER_PARAMS_SIZE_1_2;
#define FUZZ_END(field) (offsetof(marschner_params_t, field) + sizeof(((marschner_params_t *)0)->field))
    const size_t ends[] = {FUZZ_END(glint_limit), FUZZ_END(kind), FUZZ_END(azimuthal),
                           FUZZ_END(kk_diffuse), FUZZ_END(kk_specular), FUZZ_END(kk_exponent),
                           FUZZ_END(features), FUZZ_END(longitudinal), FUZZ_END(glint_mode)};
#undef FUZZ_END
    size_t used = MARSCHNER_PARAMS_SIZE_1_0;
    for (size_t k = 0; k < sizeof ends / sizeof ends[0]; ++k)
        if (ends[k] <= size) used = ends[k];
    return used;
}

/* The code result.h documents for *given: the enums first (eta's limit depends
 * on the azimuthal mode), then the rest in struct order. Fields past
 * given->size count as marschner_params_init's defaults. */
static inline marschner_result_t fuzz_expected_params(const marschner_params_t *given,
                                                      int *fuzzy)
{
    *fuzzy = 0;
    size_t used = fuzz_fields_size(given->size);
    if (!used) return MARSCHNER_ERROR_STRUCT_SIZE;
    /* A struct without 1.3's fields knows the 1.2 bits alone. */
    uint32_t known = used >= offsetof(marschner_params_t, longitudinal) + sizeof(int32_t)
                         ? (uint32_t)MARSCHNER_FEATURE_ALL_1_3
                         : (uint32_t)MARSCHNER_FEATURE_ALL;
    marschner_params_t full;
    MARSCHNER_PARAMS_INIT(&full);
    memcpy(&full, given, used);
    const marschner_params_t *p = &full;
    if (p->kind != MARSCHNER_KIND_MARSCHNER && p->kind != MARSCHNER_KIND_KAJIYA_KAY)
        return MARSCHNER_ERROR_INVALID_KIND;
    if (p->azimuthal != MARSCHNER_AZIMUTHAL_CUBIC && p->azimuthal != MARSCHNER_AZIMUTHAL_EXACT)
        return MARSCHNER_ERROR_INVALID_AZIMUTHAL;
    double eta_min = p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? 1.0 : FUZZ_ETA_MIN;
    if (!fuzz_in(p->eta, eta_min, FUZZ_ETA_MAX, 1, fuzzy)) return MARSCHNER_ERROR_INVALID_ETA;
    for (int c = 0; c < 3; ++c)
        if (!(p->sigma_a[c] >= 0.0)) return MARSCHNER_ERROR_INVALID_SIGMA_A;
    if (!fuzz_in(p->eccentricity, FUZZ_ECC_MIN, 1.0, 0, fuzzy))
        return MARSCHNER_ERROR_INVALID_ECCENTRICITY;
    for (int l = 0; l < 3; ++l)
        if (!fuzz_in(p->alpha[l], -FUZZ_HALF_PI, FUZZ_HALF_PI, 0, fuzzy))
            return MARSCHNER_ERROR_INVALID_ALPHA;
    for (int l = 0; l < 3; ++l)
        if (!fuzz_in(p->beta[l], FUZZ_WIDTH_MIN, FUZZ_PI, 0, fuzzy))
            return MARSCHNER_ERROR_INVALID_BETA;
    if (!(p->glint_scale >= 0.0 && p->glint_scale <= FUZZ_COEFFICIENT_MAX))
        return MARSCHNER_ERROR_INVALID_GLINT_SCALE;
    if (!fuzz_in(p->glint_width, FUZZ_WIDTH_MIN, FUZZ_PI, 0, fuzzy))
        return MARSCHNER_ERROR_INVALID_GLINT_WIDTH;
    if (!(isfinite(p->glint_fade) && p->glint_fade >= FUZZ_GLINT_SHAPE_MIN))
        return MARSCHNER_ERROR_INVALID_GLINT_FADE;
    if (!fuzz_in(p->glint_limit, FUZZ_GLINT_SHAPE_MIN, 2.0, 0, fuzzy))
        return MARSCHNER_ERROR_INVALID_GLINT_LIMIT;
    for (int c = 0; c < 3; ++c)
        if (!(p->kk_diffuse[c] >= 0.0 && p->kk_diffuse[c] <= FUZZ_COEFFICIENT_MAX &&
              p->kk_specular[c] >= 0.0 && p->kk_specular[c] <= FUZZ_COEFFICIENT_MAX))
            return MARSCHNER_ERROR_INVALID_KAJIYA_KAY;
    if (!fuzz_in(p->kk_exponent, FUZZ_KK_EXPONENT_MIN, FUZZ_KK_EXPONENT_MAX, 0, fuzzy))
        return MARSCHNER_ERROR_INVALID_KAJIYA_KAY;
    if (p->features & ~known) return MARSCHNER_ERROR_INVALID_FEATURES;
    if (p->longitudinal != MARSCHNER_LONGITUDINAL_GAUSSIAN && p->longitudinal != MARSCHNER_LONGITUDINAL_DEON)
        return MARSCHNER_ERROR_INVALID_LONGITUDINAL;
    if (p->glint_mode != MARSCHNER_GLINT_SCALE && p->glint_mode != MARSCHNER_GLINT_CONSERVE)
        return MARSCHNER_ERROR_INVALID_GLINT_MODE;
    return MARSCHNER_SUCCESS;
}

/* The model of parameters the evaluation targets drew as valid: watched for the
 * failure report, and required to be accepted. */
static inline marschner_model_t *fuzz_create_valid_model(const marschner_params_t *p)
{
    fuzz_watch_params(p);
    marschner_model_t *model = NULL;
    marschner_result_t rc = marschner_model_create(p, &model);
    FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS, "valid parameters refused: %s (eta %.17g a %.17g)",
                 marschner_result_name(rc), p->eta, p->eccentricity);
    return model;
}

/* The evaluation targets' model: valid parameters from bytes into *p, and their
 * model where the whole domain is asserted finite (fuzz_evaluation_checked), else
 * NULL (the input is skipped). */
static inline marschner_model_t *fuzz_evaluable_model(fuzz_bytes *in, marschner_params_t *p)
{
    MARSCHNER_PARAMS_INIT(p);
    fuzz_valid_params(in, p);
    if (!fuzz_evaluation_checked(p)) return NULL;
    return fuzz_create_valid_model(p);
}

#endif /* MARSCHNER_FUZZ_PARAMS_H */

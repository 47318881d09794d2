/* The C API as the Python package sees it, checked by the C compiler against
 * <marschner/marschner.h> when the extension is built (cffi out-of-line API mode).
 * Every value written `...` is taken from the header: enum values, macro values,
 * array lengths, and the params struct's size and layout (its trailing `...;`
 * lets the header's struct have fields this file does not list yet). */

/* version.h */
#define MARSCHNER_VERSION_MAJOR ...
#define MARSCHNER_VERSION_MINOR ...
#define MARSCHNER_VERSION_PATCH ...
#define MARSCHNER_VERSION_NUMBER ...
unsigned marschner_version_number(void);
const char *marschner_version_string(void);

/* result.h */
typedef int32_t marschner_result_t;
enum marschner_result_code {
    MARSCHNER_SUCCESS = ...,
    MARSCHNER_ERROR_NULL_ARGUMENT = ...,
    MARSCHNER_ERROR_STRUCT_SIZE = ...,
    MARSCHNER_ERROR_OUT_OF_MEMORY = ...,
    MARSCHNER_ERROR_INVALID_ETA = ...,
    MARSCHNER_ERROR_INVALID_SIGMA_A = ...,
    MARSCHNER_ERROR_INVALID_ECCENTRICITY = ...,
    MARSCHNER_ERROR_INVALID_ALPHA = ...,
    MARSCHNER_ERROR_INVALID_BETA = ...,
    MARSCHNER_ERROR_INVALID_GLINT_SCALE = ...,
    MARSCHNER_ERROR_INVALID_GLINT_WIDTH = ...,
    MARSCHNER_ERROR_INVALID_GLINT_FADE = ...,
    MARSCHNER_ERROR_INVALID_GLINT_LIMIT = ...,
    MARSCHNER_ERROR_INVALID_ANGLE = ...,
    MARSCHNER_ERROR_INVALID_DIRECTION = ...,
    MARSCHNER_ERROR_INVALID_FRAME = ...,
    MARSCHNER_ERROR_INVALID_KIND = ...,
    MARSCHNER_ERROR_INVALID_AZIMUTHAL = ...,
    MARSCHNER_ERROR_INVALID_KAJIYA_KAY = ...,
    MARSCHNER_ERROR_INVALID_FEATURES = ...,
    MARSCHNER_ERROR_INVALID_SCENE = ...,
    MARSCHNER_ERROR_OUTSIDE_SCENE = ...,
    MARSCHNER_ERROR_INVALID_TABLE = ...,
    MARSCHNER_ERROR_TABLE_UNSUPPORTED = ...,
    MARSCHNER_ERROR_TABLE_TOLERANCE = ...,
    MARSCHNER_ERROR_OUTSIDE_TABLE = ...,
    MARSCHNER_ERROR_INVALID_LONGITUDINAL = ...,
    MARSCHNER_ERROR_INVALID_GLINT_MODE = ...,
    MARSCHNER_ERROR_INVALID_MELANIN = ...,
    MARSCHNER_ERROR_UNSUPPORTED_OPTION = ...
};
const char *marschner_result_message(marschner_result_t result);
const char *marschner_result_name(marschner_result_t result);

/* params.h */
enum marschner_lobe {
    MARSCHNER_LOBE_R = ...,
    MARSCHNER_LOBE_TT = ...,
    MARSCHNER_LOBE_TRT = ...,
    MARSCHNER_LOBE_COUNT = ...
};
enum marschner_kind {
    MARSCHNER_KIND_MARSCHNER = ...,
    MARSCHNER_KIND_KAJIYA_KAY = ...
};
enum marschner_azimuthal {
    MARSCHNER_AZIMUTHAL_CUBIC = ...,
    MARSCHNER_AZIMUTHAL_EXACT = ...
};
enum marschner_feature {
    MARSCHNER_FEATURE_R = ...,
    MARSCHNER_FEATURE_TT = ...,
    MARSCHNER_FEATURE_TRT = ...,
    MARSCHNER_FEATURE_GLINTS = ...,
    MARSCHNER_FEATURE_ECCENTRICITY = ...,
    MARSCHNER_FEATURE_ALL = ...,
    MARSCHNER_FEATURE_RESIDUAL = ...,
    MARSCHNER_FEATURE_ALL_1_3 = ...
};
enum marschner_longitudinal {
    MARSCHNER_LONGITUDINAL_GAUSSIAN = ...,
    MARSCHNER_LONGITUDINAL_DEON = ...
};
enum marschner_glint_mode {
    MARSCHNER_GLINT_SCALE = ...,
    MARSCHNER_GLINT_CONSERVE = ...
};
enum marschner_channel {
    MARSCHNER_CHANNEL_R = ...,
    MARSCHNER_CHANNEL_G = ...,
    MARSCHNER_CHANNEL_B = ...,
    MARSCHNER_CHANNEL_COUNT = ...
};
typedef struct marschner_params {
    size_t size;
    double eta;
    double sigma_a[...];
    double eccentricity;
    double alpha[...];
    double beta[...];
    double glint_scale;
    double glint_width;
    double glint_fade;
    double glint_limit;
    int32_t kind;
    int32_t azimuthal;
    double kk_diffuse[...];
    double kk_specular[...];
    double kk_exponent;
    uint32_t features;
    int32_t longitudinal;
    int32_t glint_mode;
    ...;
} marschner_params_t;
#define MARSCHNER_PARAMS_SIZE_1_0 ...
#define MARSCHNER_PARAMS_SIZE_1_1 ...
#define MARSCHNER_PARAMS_SIZE_1_2 ...
#define MARSCHNER_PARAMS_SIZE_1_3 ...
marschner_result_t marschner_params_init(marschner_params_t *params, size_t size);
marschner_result_t marschner_params_tie_lobes(marschner_params_t *params);
marschner_result_t marschner_params_validate(const marschner_params_t *params);
marschner_result_t marschner_sigma_a_from_melanin(double eumelanin, double pheomelanin,
                                                  double sigma_a[3]);

/* model.h */
typedef struct marschner_model marschner_model_t;
marschner_result_t marschner_model_create(const marschner_params_t *params,
                                          marschner_model_t **out);
void marschner_model_destroy(marschner_model_t *model);
marschner_result_t marschner_model_get_params(const marschner_model_t *model,
                                              marschner_params_t *out);

/* eval.h */
marschner_result_t marschner_eval_angles_batch(
    const marschner_model_t *model, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, double *rgb, double *lobes);
marschner_result_t marschner_eval_dirs_batch(const marschner_model_t *model, size_t n,
                                             const double *wi, const double *wr,
                                             const double *tangent, const double *v,
                                             double *rgb, double *lobes);
marschner_result_t marschner_eval_angles(const marschner_model_t *model, double theta_i,
                                         double phi_i, double theta_r, double phi_r,
                                         double rgb[3], double lobes[9]);
marschner_result_t marschner_eval_dirs(const marschner_model_t *model, const double wi[3],
                                       const double wr[3], const double tangent[3],
                                       const double v[3], double rgb[3], double lobes[9]);

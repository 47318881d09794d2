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
    MARSCHNER_ERROR_UNSUPPORTED_OPTION = ...,
    MARSCHNER_ERROR_INVALID_UNIFORM = ...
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
marschner_result_t marschner_check_angles_batch(size_t n, const double *theta_i,
                                                const double *phi_i, const double *theta_r,
                                                const double *phi_r, size_t *bad_index);
marschner_result_t marschner_check_dirs_batch(const marschner_model_t *model, size_t n,
                                              const double *wi, const double *wr,
                                              const double *tangent, const double *v,
                                              size_t *bad_index);
marschner_result_t marschner_eval_angles(const marschner_model_t *model, double theta_i,
                                         double phi_i, double theta_r, double phi_r,
                                         double rgb[3], double lobes[9]);
marschner_result_t marschner_eval_dirs(const marschner_model_t *model, const double wi[3],
                                       const double wr[3], const double tangent[3],
                                       const double v[3], double rgb[3], double lobes[9]);

/* sample.h (since 1.3) */
marschner_result_t marschner_sample_angles_batch(
    const marschner_model_t *model, size_t n, const double *theta_r, const double *phi_r,
    const double *u, double *theta_i, double *phi_i, double *pdf, double *weight);
marschner_result_t marschner_pdf_angles_batch(
    const marschner_model_t *model, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, double *pdf);
marschner_result_t marschner_sample_dirs_batch(
    const marschner_model_t *model, size_t n, const double *wr, const double *tangent,
    const double *v, const double *u, double *wi, double *pdf, double *weight);
marschner_result_t marschner_pdf_dirs_batch(
    const marschner_model_t *model, size_t n, const double *wi, const double *wr,
    const double *tangent, const double *v, double *pdf);
/* sample.h (since 1.4): three uniforms an item */
marschner_result_t marschner_sample_angles3_batch(
    const marschner_model_t *model, size_t n, const double *theta_r, const double *phi_r,
    const double *u, double *theta_i, double *phi_i, double *pdf, double *weight);
marschner_result_t marschner_sample_dirs3_batch(
    const marschner_model_t *model, size_t n, const double *wr, const double *tangent,
    const double *v, const double *u, double *wi, double *pdf, double *weight);

/* gradient.h (since 1.2) */
enum marschner_param {
    MARSCHNER_PARAM_ETA = ...,
    MARSCHNER_PARAM_SIGMA_A_R = ...,
    MARSCHNER_PARAM_SIGMA_A_G = ...,
    MARSCHNER_PARAM_SIGMA_A_B = ...,
    MARSCHNER_PARAM_ECCENTRICITY = ...,
    MARSCHNER_PARAM_ALPHA_R = ...,
    MARSCHNER_PARAM_ALPHA_TT = ...,
    MARSCHNER_PARAM_ALPHA_TRT = ...,
    MARSCHNER_PARAM_BETA_R = ...,
    MARSCHNER_PARAM_BETA_TT = ...,
    MARSCHNER_PARAM_BETA_TRT = ...,
    MARSCHNER_PARAM_GLINT_SCALE = ...,
    MARSCHNER_PARAM_GLINT_WIDTH = ...,
    MARSCHNER_PARAM_GLINT_FADE = ...,
    MARSCHNER_PARAM_GLINT_LIMIT = ...,
    MARSCHNER_PARAM_COUNT = ...
};
#define MARSCHNER_PARAM_ALL ...
marschner_result_t marschner_eval_gradient_batch(
    const marschner_model_t *model, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, uint32_t wanted, double *rgb, double *grad);

/* plan.h (since 1.2) */
typedef struct marschner_range {
    double min, max;
} marschner_range_t;
typedef struct marschner_scene {
    size_t size;
    int32_t azimuthal;
    marschner_range_t eta;
    marschner_range_t sigma_a[...];
    marschner_range_t eccentricity;
    marschner_range_t alpha_r;
    marschner_range_t beta_r;
    marschner_range_t glint_scale;
    marschner_range_t glint_width;
    marschner_range_t glint_fade;
    marschner_range_t glint_limit;
    marschner_range_t theta_i;
    marschner_range_t theta_r;
    marschner_range_t phi;
    double tolerance;
    double floor;
    ...;
} marschner_scene_t;
marschner_result_t marschner_scene_init(marschner_scene_t *scene, size_t size);
typedef struct marschner_plan marschner_plan_t;
typedef struct marschner_plan_info {
    size_t size;
    uint32_t features;
    double error_bound;
    double omit_bound[...];
    double cost_full;
    double cost_plan;
    size_t memory;
    uint32_t cells;
    ...;
} marschner_plan_info_t;
marschner_result_t marschner_plan_create(const marschner_scene_t *scene,
                                         marschner_plan_t **plan);
void marschner_plan_destroy(marschner_plan_t *plan);
marschner_result_t marschner_plan_get_info(const marschner_plan_t *plan,
                                           marschner_plan_info_t *info);
marschner_result_t marschner_plan_model_create(const marschner_plan_t *plan,
                                               const marschner_params_t *params,
                                               marschner_model_t **model);

/* table.h (since 1.2) */
typedef struct marschner_table_desc {
    size_t size;
    uint32_t lobes;
    uint32_t theta_d_count;
    uint32_t phi_count;
    double theta_d_min;
    double theta_d_max;
    double tolerance;
    double floor;
    uint32_t max_count;
    ...;
} marschner_table_desc_t;
marschner_result_t marschner_table_desc_init(marschner_table_desc_t *desc, size_t size);
typedef struct marschner_table marschner_table_t;
marschner_result_t marschner_table_create(const marschner_model_t *model,
                                          const marschner_table_desc_t *desc,
                                          marschner_table_t **table);
void marschner_table_destroy(marschner_table_t *table);
typedef struct marschner_table_info {
    size_t size;
    uint32_t lobes;
    uint32_t theta_d_count[...];
    uint32_t phi_count[...];
    double theta_d_min;
    double theta_d_max;
    size_t memory;
    double probe_error[...];
    double node_max[...];
    ...;
} marschner_table_info_t;
marschner_result_t marschner_table_get_info(const marschner_table_t *table,
                                            marschner_table_info_t *info);
marschner_result_t marschner_table_get(const marschner_table_t *table, int32_t lobe,
                                       float *out, size_t count);
marschner_result_t marschner_table_eval_angles_batch(
    const marschner_table_t *table, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, double *rgb, double *lobes);
marschner_result_t marschner_table_check_angles_batch(
    const marschner_table_t *table, size_t n, const double *theta_i, const double *phi_i,
    const double *theta_r, const double *phi_r, size_t *bad_index);

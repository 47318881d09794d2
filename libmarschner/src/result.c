/* Result codes to names and messages. */
#include "marschner/result.h"

typedef struct result_text {
    const char *name;
    const char *message;
} result_text;

/* Indexed by code; codes are numbered densely from 0. */
static const result_text texts[] = {
    {"MARSCHNER_SUCCESS", "success"},
    {"MARSCHNER_ERROR_NULL_ARGUMENT", "a required pointer argument was NULL"},
    {"MARSCHNER_ERROR_STRUCT_SIZE",
     "a struct's size is below its first released size or above this library's sizeof "
     "(the size rule of marschner/params.h)"},
    {"MARSCHNER_ERROR_OUT_OF_MEMORY", "out of memory"},
    {"MARSCHNER_ERROR_INVALID_ETA",
     "eta must be finite and in (1.155, 1e6] with the cubic (whose TT map turns at "
     "2/sqrt(3) = 1.1547), or in (1, 1e6] with the exact azimuthal mode"},
    {"MARSCHNER_ERROR_INVALID_SIGMA_A",
     "sigma_a must be >= 0 in every channel (NaN and -inf rejected; +inf means opaque)"},
    {"MARSCHNER_ERROR_INVALID_ECCENTRICITY",
     "eccentricity a must be in (1/sqrt(2), 1]: below, eta*_1 falls to 1 or less"},
    {"MARSCHNER_ERROR_INVALID_ALPHA", "a lobe shift alpha must be finite and in [-pi/2, pi/2]"},
    {"MARSCHNER_ERROR_INVALID_BETA", "a lobe width beta must be in [1e-8, pi] radians"},
    {"MARSCHNER_ERROR_INVALID_GLINT_SCALE", "glint_scale k_G must be in [0, 1e6]"},
    {"MARSCHNER_ERROR_INVALID_GLINT_WIDTH",
     "glint_width w_c must be in [1e-8, pi] radians"},
    {"MARSCHNER_ERROR_INVALID_GLINT_FADE", "glint_fade d_eta' must be finite and >= 1e-6"},
    {"MARSCHNER_ERROR_INVALID_GLINT_LIMIT", "glint_limit dh_M must be in [1e-6, 2]"},
    {"MARSCHNER_ERROR_INVALID_ANGLE",
     "an angle is not finite, or a theta is outside [-pi/2, pi/2]"},
    {"MARSCHNER_ERROR_INVALID_DIRECTION", "a direction is not finite or has zero length"},
    {"MARSCHNER_ERROR_INVALID_FRAME",
     "the tangent is not finite or zero, v is not finite or within 1e-9 rad of "
     "parallel to it, or v is NULL for an elliptical fiber of the Marschner kind"},
    {"MARSCHNER_ERROR_INVALID_KIND", "kind must be MARSCHNER_KIND_MARSCHNER or MARSCHNER_KIND_KAJIYA_KAY"},
    {"MARSCHNER_ERROR_INVALID_AZIMUTHAL",
     "azimuthal must be MARSCHNER_AZIMUTHAL_CUBIC or MARSCHNER_AZIMUTHAL_EXACT"},
    {"MARSCHNER_ERROR_INVALID_KAJIYA_KAY",
     "Kajiya-Kay K_d and K_s must be in [0, 1e6], the exponent in [1, 1e4]"},
    {"MARSCHNER_ERROR_INVALID_FEATURES",
     "features has a bit its struct's release does not define (a 1.2-sized struct takes "
     "MARSCHNER_FEATURE_ALL's bits, a 1.3-sized one MARSCHNER_FEATURE_ALL_1_3's)"},
    {"MARSCHNER_ERROR_INVALID_SCENE",
     "a scene range is NaN, has min > max or lies outside the accepted values, or the "
     "tolerance is not > 0 or the floor not >= 0"},
    {"MARSCHNER_ERROR_OUTSIDE_SCENE",
     "the parameters lie outside the plan's scene (or use another azimuthal mode)"},
    {"MARSCHNER_ERROR_INVALID_TABLE",
     "a table desc has counts, a theta_d range, a tolerance, a floor, max_count or lobes "
     "that are NaN, infinite, out of range or off in the model, or the table has no such "
     "lobe or the buffer is too small"},
    {"MARSCHNER_ERROR_TABLE_UNSUPPORTED",
     "tables are made of circular fibers of the Marschner kind only (a = 1 or "
     "eccentricity off), without the residual lobe"},
    {"MARSCHNER_ERROR_TABLE_TOLERANCE",
     "the table's tolerance needs more nodes than max_count per axis allows"},
    {"MARSCHNER_ERROR_OUTSIDE_TABLE", "a direction pair's |theta_d| lies outside the table's range"},
    {"MARSCHNER_ERROR_INVALID_LONGITUDINAL",
     "longitudinal must be MARSCHNER_LONGITUDINAL_GAUSSIAN or MARSCHNER_LONGITUDINAL_DEON"},
    {"MARSCHNER_ERROR_INVALID_GLINT_MODE",
     "glint_mode must be MARSCHNER_GLINT_SCALE or MARSCHNER_GLINT_CONSERVE"},
    {"MARSCHNER_ERROR_INVALID_MELANIN",
     "a melanin concentration must be finite and >= 0"},
    {"MARSCHNER_ERROR_UNSUPPORTED_OPTION",
     "this call does not support an option the model uses (see the call's header)"},
    {"MARSCHNER_ERROR_INVALID_UNIFORM", "a sampling uniform is NaN or outside [0, 1)"},
};

#define TEXT_COUNT ((int)(sizeof texts / sizeof texts[0]))

const char *marschner_result_message(marschner_result_t result)
{
    return result >= 0 && result < TEXT_COUNT ? texts[result].message
                                              : "unknown result code";
}

const char *marschner_result_name(marschner_result_t result)
{
    return result >= 0 && result < TEXT_COUNT ? texts[result].name
                                              : "MARSCHNER_UNKNOWN_RESULT";
}

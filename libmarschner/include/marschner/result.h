/* libmarschner: result codes. Every call that can fail returns one. */
#ifndef MARSCHNER_RESULT_H
#define MARSCHNER_RESULT_H

#include <stdint.h>
#include "export.h"

MARSCHNER_EXTERN_C_BEGIN

/* A fixed-width result, kept apart from the enum so its size never depends on
 * the compiler's choice of enum width. */
typedef int32_t marschner_result_t;

/* Numbered explicitly; a value is never renumbered or reused. On any error a call
 * writes nothing to its outputs. */
enum marschner_result_code {
    MARSCHNER_SUCCESS = 0,
    MARSCHNER_ERROR_NULL_ARGUMENT = 1,        /* a required pointer was NULL */
    MARSCHNER_ERROR_STRUCT_SIZE = 2,          /* a struct's size outside what params.h's
                                                 size rule accepts */
    MARSCHNER_ERROR_OUT_OF_MEMORY = 3,
    MARSCHNER_ERROR_INVALID_ETA = 4,          /* eta not finite or outside (1.155, 1e6]
                                                 (cubic) or (1, 1e6] (exact) */
    MARSCHNER_ERROR_INVALID_SIGMA_A = 5,      /* a channel NaN, negative or -inf (+inf is opaque) */
    MARSCHNER_ERROR_INVALID_ECCENTRICITY = 6, /* a not finite or outside (1/sqrt(2), 1] */
    MARSCHNER_ERROR_INVALID_ALPHA = 7,        /* a lobe shift not finite or |alpha| > pi/2 */
    MARSCHNER_ERROR_INVALID_BETA = 8,         /* a lobe width not finite or outside [1e-8, pi] */
    MARSCHNER_ERROR_INVALID_GLINT_SCALE = 9,  /* k_G outside [0, 1e6] */
    MARSCHNER_ERROR_INVALID_GLINT_WIDTH = 10, /* w_c not finite or outside [1e-8, pi] */
    MARSCHNER_ERROR_INVALID_GLINT_FADE = 11,  /* d_eta' not finite or below 1e-6 */
    MARSCHNER_ERROR_INVALID_GLINT_LIMIT = 12, /* dh_M outside [1e-6, 2] */
    MARSCHNER_ERROR_INVALID_ANGLE = 13,       /* an angle not finite, or |theta| > pi/2 */
    MARSCHNER_ERROR_INVALID_DIRECTION = 14,   /* a direction not finite or of zero length */
    MARSCHNER_ERROR_INVALID_FRAME = 15,       /* tangent zero or not finite; v not finite,
                                                 zero or within 1e-9 rad of the tangent's
                                                 line (eval.h); v missing for an
                                                 elliptical fiber of the Marschner kind */
    MARSCHNER_ERROR_INVALID_KIND = 16,        /* kind is not an enum marschner_kind (1.1) */
    MARSCHNER_ERROR_INVALID_AZIMUTHAL = 17,   /* azimuthal is not an enum marschner_azimuthal (1.1) */
    MARSCHNER_ERROR_INVALID_KAJIYA_KAY = 18,  /* a K_d or K_s not finite or negative, or the
                                                 exponent not in [1, 1e4] (1.1) */
    MARSCHNER_ERROR_INVALID_FEATURES = 19,    /* features has a bit its struct's release
                                                 does not define: outside
                                                 MARSCHNER_FEATURE_ALL for a 1.2-sized
                                                 struct, MARSCHNER_FEATURE_ALL_1_3 for a
                                                 1.3-sized one (1.2) */
    MARSCHNER_ERROR_INVALID_SCENE = 20,       /* a scene range NaN, reversed or outside the
                                                 accepted values; tolerance or floor wrong (1.2) */
    MARSCHNER_ERROR_OUTSIDE_SCENE = 21,       /* parameters outside the plan's scene (1.2) */
    MARSCHNER_ERROR_INVALID_TABLE = 22,       /* a table desc's counts, range, tolerance,
                                                 floor or lobes wrong, or a lobe or buffer
                                                 the table does not have (1.2) */
    MARSCHNER_ERROR_TABLE_UNSUPPORTED = 23,   /* a table of a Kajiya-Kay, elliptical (1.2) or residual (1.3) model */
    MARSCHNER_ERROR_TABLE_TOLERANCE = 24,     /* the tolerance needs more than max_count nodes (1.2) */
    MARSCHNER_ERROR_OUTSIDE_TABLE = 25,       /* |theta_d| outside the table's range (1.2) */
    MARSCHNER_ERROR_INVALID_LONGITUDINAL = 26, /* longitudinal is not an enum
                                                  marschner_longitudinal (1.3) */
    MARSCHNER_ERROR_INVALID_GLINT_MODE = 27,  /* glint_mode is not an enum marschner_glint_mode (1.3) */
    MARSCHNER_ERROR_INVALID_MELANIN = 28,     /* a melanin concentration not finite or
                                                 negative (1.3) */
    MARSCHNER_ERROR_UNSUPPORTED_OPTION = 29,  /* the call cannot serve an option the model
                                                 uses (1.3; see the call's header) */
    MARSCHNER_ERROR_INVALID_UNIFORM = 30      /* a sampling uniform NaN or outside [0, 1) (1.3) */
};

/* Returns a static, NUL-terminated English sentence describing `result`, never
 * NULL ("unknown result code" for a value this version does not define). Since 1.0. */
MARSCHNER_API const char *marschner_result_message(marschner_result_t result);

/* Returns the code's name as a static string, "MARSCHNER_ERROR_INVALID_ETA", or
 * "MARSCHNER_UNKNOWN_RESULT". Since 1.0. */
MARSCHNER_API const char *marschner_result_name(marschner_result_t result);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_RESULT_H */

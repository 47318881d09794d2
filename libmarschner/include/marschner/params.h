/* libmarschner: the fiber's parameters (Marschner et al. 2003, Table 1). */
#ifndef MARSCHNER_PARAMS_H
#define MARSCHNER_PARAMS_H

#include <stddef.h>
#include <stdint.h>
#include "export.h"
#include "result.h"

MARSCHNER_EXTERN_C_BEGIN

/* Lobe indices, the p of the paper: number of internal chords. */
enum marschner_lobe {
    MARSCHNER_LOBE_R = 0,   /* surface reflection */
    MARSCHNER_LOBE_TT = 1,  /* transmission through the fiber */
    MARSCHNER_LOBE_TRT = 2, /* one internal reflection */
    MARSCHNER_LOBE_COUNT = 3
};

/* Which model a marschner_model_t evaluates (since 1.1). */
enum marschner_kind {
    MARSCHNER_KIND_MARSCHNER = 0,  /* Marschner et al. 2003: R, TT, TRT */
    MARSCHNER_KIND_KAJIYA_KAY = 1  /* Kajiya and Kay 1989: the phenomenological baseline */
};

/* How the Marschner kind finds its exit paths (since 1.1). */
enum marschner_azimuthal {
    MARSCHNER_AZIMUTHAL_CUBIC = 0, /* the paper's cubic in gamma_i, roots in closed form */
    MARSCHNER_AZIMUTHAL_EXACT = 1  /* exact Snell, roots by bracketed Newton */
};

/* What a Marschner-kind model computes, as bits of params->features (since 1.2).
 * What is off is left out when the model is made and costs nothing per
 * evaluation. A lobe that is off is exactly 0 in S and in its `lobes` share; the
 * others are bit-identical to the full model's.
 * GLINTS off gives the bare TRT lobe of the model: no caustic suppression and no
 * added glint (since 1.3; in 1.2 the suppression stayed). Its N_TRT has the
 * integrable 1/sqrt peaks of the caustics; in exact mode it is the physical TRT.
 * ECCENTRICITY off evaluates as a = 1 (circular, TRT with eta itself); such a
 * model accepts v = NULL in marschner_eval_dirs.
 * RESIDUAL (since 1.3, off by default) adds the paths with p >= 3 internal chords
 * as one lobe, reported in TRT's share of `lobes`: its power is the geometric
 * series of the p = 2 attenuation, its azimuth uniform and its longitudinal
 * lobe TRT's width, unshifted (Chiang et al. 2016, d'Eon et al. 2011); an
 * elliptical fiber's residual is the circular fiber's of the same eta. It does not
 * need the TRT bit: alone it is TRT's whole share.
 * A struct that does not cover 1.3's fields (a 1.2-sized one) takes the 1.2 bits
 * alone, as 1.2 did: a bit outside MARSCHNER_FEATURE_ALL there, RESIDUAL
 * included, is MARSCHNER_ERROR_INVALID_FEATURES (1.3 gave such a struct the
 * residual lobe).
 * The Kajiya-Kay kind ignores the bits. */
enum marschner_feature {
    MARSCHNER_FEATURE_R = 1,            /* lobe R */
    MARSCHNER_FEATURE_TT = 2,           /* lobe TT */
    MARSCHNER_FEATURE_TRT = 4,          /* lobe TRT */
    MARSCHNER_FEATURE_GLINTS = 8,       /* the TRT caustic's suppression and glint lobe */
    MARSCHNER_FEATURE_ECCENTRICITY = 16, /* the elliptical cross section */
    MARSCHNER_FEATURE_ALL = 31,         /* the 1.2 bits: what marschner_params_init sets */
    MARSCHNER_FEATURE_RESIDUAL = 32,    /* the p >= 3 residual lobe (1.3) */
    MARSCHNER_FEATURE_ALL_1_3 = 63      /* every bit this version defines (1.3) */
};

/* The longitudinal function M_p (since 1.3). */
enum marschner_longitudinal {
    /* The paper's Gaussian g(beta_p; theta_h - alpha_p), S = sum M_p N_p / cos^2 theta_d. */
    MARSCHNER_LONGITUDINAL_GAUSSIAN = 0,
    /* d'Eon et al. 2011's energy-conserving lobe (pbrt-v3's csch(1/v)/(2v)
     * e^{-sin a' sin b / v} I0(cos a' cos b / v), variance v = (2 beta_p)^2), with
     * the model normalised at the eye, the end a path tracer holds fixed (since 1.4;
     * 1.3 normalised it at the light): S(omega_i, omega_r) is the light-normalised
     * form with the two directions exchanged. So every term that depends on one end
     * takes omega_r: the lobe's shift (a' = theta_r - 2 alpha_p, b = theta_i) and its
     * 1/cos theta_i, S = 2 sum M_p N_p / cos theta_i, N_p refracted at theta_r (Bravais'
     * eta' of theta_r, as pbrt-v3/v4 take A_p from the fixed omega_o), and an elliptical
     * fiber traced from the eye's side and normalised per power it intercepts there.
     * Why: at a fixed eye each lobe then integrates over omega_i to its power
     * P_p(theta_r) (M_p cos theta_i integrates to 1 over theta_i, N_p to P_p over phi),
     * so the furnace a renderer sees, the integral of S/2 cos theta_i over omega_i (the
     * sampler's mean weight), is the sum of the lobes' powers: 1 at sigma_a = 0 with
     * CONSERVE glints and the RESIDUAL lobe (docs/model.md, "Energy"). On the specular
     * cone (theta_r = -theta_i) of a narrow lobe it equals the Gaussian's S.
     * Reciprocity is traded for that, as d'Eon and pbrt do: S is not symmetric in
     * theta_i and theta_r, and the light-fixed integral is not normalised.
     * marschner_eval_gradient_batch and marschner_plan_model_create refuse it
     * (MARSCHNER_ERROR_UNSUPPORTED_OPTION). */
    MARSCHNER_LONGITUDINAL_DEON = 1
};

/* How the TRT glint's height is set (since 1.3). */
enum marschner_glint_mode {
    MARSCHNER_GLINT_SCALE = 0,   /* the paper's: k_G times A(2, h_c) dh */
    /* The height that adds back exactly the power the caustic's suppression removes,
     * per channel, at every theta_d and eta'; k_G is not used. */
    MARSCHNER_GLINT_CONSERVE = 1
};

/* Colour channels of every per-channel quantity. */
enum marschner_channel {
    MARSCHNER_CHANNEL_R = 0,
    MARSCHNER_CHANNEL_G = 1,
    MARSCHNER_CHANNEL_B = 2,
    MARSCHNER_CHANNEL_COUNT = 3
};

/* The size rule of every struct that begins with its size: marschner_params_t,
 * marschner_scene_t and marschner_plan_info_t (plan.h), marschner_table_desc_t
 * and marschner_table_info_t (table.h). As OpenEXRCore's initialisers do:
 * - The caller sets `size` to the sizeof it was compiled with (the *_INIT macros
 *   do; an FFI passes the size of its own copy of the struct).
 * - The library reads a field (of a *_info struct: writes it) only when that size
 *   covers the whole field; a field it does not cover takes its default
 *   (*_info: is left as the caller had it).
 * - Accepted: every size from the struct's first released size (its
 *   *_SIZE_1_0 or *_SIZE_1_2 macro) up to this library's sizeof. A released
 *   sizeof is read as that release's struct: the one that differs is the 1.2
 *   marschner_params_t, whose compiler padded it where 1.3 put `longitudinal`,
 *   so its sizeof gets the 1.2 fields alone.
 * - Refused with MARSCHNER_ERROR_STRUCT_SIZE (nothing read or written): a
 *   smaller size, and a larger one. A larger size comes from a newer header
 *   whose fields this library does not know; ignoring them would make a model
 *   other than the one asked for without a word.
 * - A struct only grows at its end, and each ends in explicit padding where a
 *   compiler would pad it, so that its sizeof equals its latest *_SIZE_* macro
 *   on every ABI and a later field never lands in bytes an older caller's sizeof
 *   covers but never set. Padding is never read or written. */

/* Parameters of one fiber. Angles in radians, lengths in fiber radii.
 * Sized by the rule above. Fill it with marschner_params_init, change what you
 * need, and pass it to marschner_model_create, which validates every field. */
typedef struct marschner_params {
    size_t size;                       /* sizeof(marschner_params_t) of the caller */
    double eta;                        /* index of refraction, 1.55 */
    double sigma_a[3];                 /* absorption per channel, 1/radius; +inf is opaque */
    double eccentricity;               /* a: minor over major axis, 1 is circular */
    double alpha[3];                   /* longitudinal shift per lobe, radians */
    double beta[3];                    /* longitudinal width (standard deviation) per lobe */
    double glint_scale;                /* k_G */
    double glint_width;                /* w_c, azimuthal width of the caustic, radians */
    double glint_fade;                 /* d_eta', fade range of the caustic merge */
    double glint_limit;                /* dh_M, caustic intensity limit */
    /* Since 1.1; a 1.0-sized struct gets the defaults. */
    int32_t kind;                      /* enum marschner_kind */
    int32_t azimuthal;                 /* enum marschner_azimuthal */
    double kk_diffuse[3];              /* Kajiya-Kay K_d per channel */
    double kk_specular[3];             /* Kajiya-Kay K_s per channel */
    double kk_exponent;                /* Kajiya-Kay specular exponent */
    /* Since 1.2; a smaller struct gets MARSCHNER_FEATURE_ALL. */
    uint32_t features;                 /* enum marschner_feature bits: what the model computes */
    /* Since 1.3; a smaller struct gets the Gaussian and the scaled glint. */
    int32_t longitudinal;              /* enum marschner_longitudinal */
    int32_t glint_mode;                /* enum marschner_glint_mode */
    /* Since 1.4: the padding a 1.3 compiler added after glint_mode, named (never
     * read), so the next field starts past it. */
    uint32_t padding_1_4;
} marschner_params_t;

/* The size of the 1.0 struct: the smallest size the library accepts. */
#define MARSCHNER_PARAMS_SIZE_1_0 (offsetof(marschner_params_t, glint_limit) + sizeof(double))
/* The size of the 1.1 struct. */
#define MARSCHNER_PARAMS_SIZE_1_1 (offsetof(marschner_params_t, kk_exponent) + sizeof(double))
/* The size of the 1.2 struct (a 1.2 compiler's sizeof pads it: read as this). */
#define MARSCHNER_PARAMS_SIZE_1_2 (offsetof(marschner_params_t, features) + sizeof(uint32_t))
/* The size of the 1.3 struct's fields (a 1.3 compiler's sizeof pads it to 1.4's). */
#define MARSCHNER_PARAMS_SIZE_1_3 (offsetof(marschner_params_t, glint_mode) + sizeof(int32_t))
/* The size of the 1.4 struct, its padding included: sizeof(marschner_params_t). */
#define MARSCHNER_PARAMS_SIZE_1_4 (offsetof(marschner_params_t, padding_1_4) + sizeof(uint32_t))

/* Writes the defaults into the fields of *params that `size` covers and sets
 * params->size = size; MARSCHNER_ERROR_STRUCT_SIZE for a size the size rule above
 * refuses. `size` is sizeof(marschner_params_t) as the caller sees it.
 * Defaults: eta 1.55, sigma_a (0.5, 0.8, 1.4), a 1, alpha_R -7.5 deg and
 * beta_R 7.5 deg with TT and TRT tied to them (marschner_params_tie_lobes),
 * k_G 0.5, w_c 15 deg, d_eta' 0.3, dh_M 0.5; since 1.1 also kind Marschner,
 * azimuthal cubic, Kajiya-Kay K_d (0.1, 0.07, 0.05), K_s (0.3, 0.3, 0.3) and
 * exponent 40; since 1.2 features MARSCHNER_FEATURE_ALL; since 1.3 longitudinal
 * Gaussian and glint mode scale. Since 1.0 (every size in the range since 1.4;
 * 1.0 to 1.3 took the released sizes alone). */
MARSCHNER_API marschner_result_t marschner_params_init(marschner_params_t *params, size_t size);

/* Ties TT and TRT to R as the paper does: alpha_TT = -alpha_R / 2,
 * alpha_TRT = -3 alpha_R / 2, beta_TT = beta_R / 2, beta_TRT = 2 beta_R.
 * Call it after changing alpha_R or beta_R when the lobes are meant to stay tied;
 * any of the six can be set by hand instead. Since 1.0. */
MARSCHNER_API marschner_result_t marschner_params_tie_lobes(marschner_params_t *params);

/* Validates every field, in struct order, and returns the code of the first one
 * that is wrong (MARSCHNER_SUCCESS if none). marschner_model_create calls it too.
 * Since 1.0. */
MARSCHNER_API marschner_result_t marschner_params_validate(const marschner_params_t *params);

/* Absorption from melanin concentrations, as renderers and artists give hair colour
 * (d'Eon et al. 2011, as pbrt-v3 uses it): sigma_a per fiber radius =
 * eumelanin (0.419, 0.697, 1.37) + pheomelanin (0.187, 0.4, 1.05), RGB.
 * Both concentrations must be finite and >= 0, else MARSCHNER_ERROR_INVALID_MELANIN
 * and nothing is written. Every such pair is accepted: a channel whose sum passes
 * the largest double (a concentration above about 1.3e308) is +inf, an opaque
 * channel, as the rounded sum is (1.3 refused those). Since 1.3. */
MARSCHNER_API marschner_result_t marschner_sigma_a_from_melanin(double eumelanin,
                                                                double pheomelanin,
                                                                double sigma_a[3]);

/* Convenience for C callers: marschner_params_init with the compiled sizeof. */
#define MARSCHNER_PARAMS_INIT(params) marschner_params_init((params), sizeof *(params))

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_PARAMS_H */

/* The 1.3 parameters and edges: melanin, the new fields and their sizes (a 1.2
 * caller's padded sizeof included), the eccentricity at the double nearest
 * 1/sqrt(2), get_params' sizes, and reciprocity exactly at phi = +-fl(pi). */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"

#define PI 3.14159265358979323846

/* The 1.2 struct as a 1.2 compiler lays it out: its sizeof has tail padding. */
typedef struct params_1_2 {
    size_t size;
    double eta, sigma_a[3], eccentricity, alpha[3], beta[3];
    double glint_scale, glint_width, glint_fade, glint_limit;
    int32_t kind, azimuthal;
    double kk_diffuse[3], kk_specular[3], kk_exponent;
    uint32_t features;
} params_1_2;

static void check_melanin(void)
{
    /* d'Eon et al. 2011's coefficients, written out here from the paper's table. */
    double s[3] = {-1, -1, -1};
    CHECK(marschner_sigma_a_from_melanin(1.3, 0.2, s) == MARSCHNER_SUCCESS, "melanin");
    CHECK(s[0] == 1.3 * 0.419 + 0.2 * 0.187 && s[1] == 1.3 * 0.697 + 0.2 * 0.4 &&
              s[2] == 1.3 * 1.37 + 0.2 * 1.05,
          "melanin values %g %g %g", s[0], s[1], s[2]);
    CHECK(marschner_sigma_a_from_melanin(0.0, 0.0, s) == MARSCHNER_SUCCESS &&
              s[0] == 0 && s[1] == 0 && s[2] == 0,
          "no melanin is clear");
    const double bad[] = {-1e-300, -1.0, NAN, INFINITY, -INFINITY};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        double out[3] = {7, 7, 7};
        marschner_result_t a = marschner_sigma_a_from_melanin(bad[k], 0.5, out);
        marschner_result_t b = marschner_sigma_a_from_melanin(0.5, bad[k], out);
        CHECK(a == MARSCHNER_ERROR_INVALID_MELANIN && b == MARSCHNER_ERROR_INVALID_MELANIN,
              "melanin %g refused: %s %s", bad[k], marschner_result_name(a),
              marschner_result_name(b));
        CHECK(out[0] == 7 && out[1] == 7 && out[2] == 7, "nothing written for %g", bad[k]);
    }
    CHECK(marschner_sigma_a_from_melanin(1, 1, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL");
}

static void check_fields(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    CHECK(p.longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN && p.glint_mode == MARSCHNER_GLINT_SCALE,
          "1.3 defaults");
    CHECK(p.features == MARSCHNER_FEATURE_ALL, "RESIDUAL is off by default");
    p.longitudinal = 2;
    CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_LONGITUDINAL, "longitudinal 2");
    p.longitudinal = -1;
    CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_LONGITUDINAL, "longitudinal -1");
    p.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    p.glint_mode = 2;
    CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_GLINT_MODE, "glint mode 2");
    p.glint_mode = MARSCHNER_GLINT_CONSERVE;
    p.features = MARSCHNER_FEATURE_ALL_1_3;
    CHECK(marschner_params_validate(&p) == MARSCHNER_SUCCESS, "every 1.3 option");

    /* A 1.2 caller's sizeof, padding filled with what would be a bad longitudinal:
     * read as the 1.2 struct, so the model gets the 1.3 defaults. */
    params_1_2 old;
    memset(&old, 0x5a, sizeof old);
    CHECK(marschner_params_init((marschner_params_t *)(void *)&old, sizeof old) == MARSCHNER_SUCCESS,
          "init with a 1.2 sizeof (%zu)", sizeof old);
    CHECK(old.size == sizeof old, "size kept");
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create((const marschner_params_t *)(const void *)&old, &m) ==
              MARSCHNER_SUCCESS,
          "create from a 1.2 sizeof");
    marschner_params_t got;
    got.size = sizeof got;
    CHECK(m && marschner_model_get_params(m, &got) == MARSCHNER_SUCCESS &&
              got.longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN &&
              got.glint_mode == MARSCHNER_GLINT_SCALE,
          "1.2 struct: 1.3 defaults");

    /* get_params takes exactly the sizes params_init takes. */
    for (size_t size = 0; size <= sizeof got + 16; ++size) {
        marschner_params_t probe;
        marschner_result_t init_rc = marschner_params_init(&probe, size);
        marschner_params_t out;
        memset(&out, 0, sizeof out);
        out.size = size;
        marschner_result_t get_rc = m ? marschner_model_get_params(m, &out) : -1;
        CHECK(init_rc == get_rc, "size %zu: init %s, get_params %s", size,
              marschner_result_name(init_rc), marschner_result_name(get_rc));
    }
    marschner_model_destroy(m);
}

static void check_eccentricity_edge(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eccentricity = 0.7071067811865476; /* the double nearest 1/sqrt(2), above it */
    CHECK(p.eccentricity > 0.70710678118654752440L, "the double lies above 1/sqrt(2)");
    CHECK(marschner_params_validate(&p) == MARSCHNER_SUCCESS, "a = fl(1/sqrt 2) accepted");
    p.eccentricity = nextafter(0.7071067811865476, 0.0);
    CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_ECCENTRICITY,
          "the double below refused");
}

/* S(i, r) = S(r, i): swapping the directions turns phi into -phi. At phi_r -
 * phi_i = -fl(pi), which lies inside (-pi, pi] as +fl(pi) does, both sides must
 * give the same N_R: pi - |phi| = pi - fl(pi) = 1.2e-16 in both cases. */
static void check_reciprocity_at_pi(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create");
    double a[3], b[3], la[9], lb[9];
    marschner_eval_angles(m, 0.3, 0.0, -0.2, PI, a, la);
    marschner_eval_angles(m, -0.2, PI, 0.3, 0.0, b, lb);
    for (int c = 0; c < 3; ++c)
        CHECK(la[c] == lb[c] && la[c] > 0.0, "S_R at +-fl(pi): %.17g %.17g", la[c], lb[c]);
    /* The value itself: N_R = F cos(phi/2) / 4 with cos(phi/2) = (pi - fl(pi)) / 2. */
    CHECK(la[0] < 1e-15, "S_R at fl(pi) is of order pi - fl(pi): %g", la[0]);
    marschner_model_destroy(m);
}

int main(void)
{
    check_melanin();
    check_fields();
    check_eccentricity_edge();
    check_reciprocity_at_pi();
    return check_finish("test_params_1_3");
}

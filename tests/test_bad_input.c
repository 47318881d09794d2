/* Every public call with NULL, NaN, +-inf and out-of-range values returns its
 * documented code and writes nothing to its outputs. */
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"

#define PI 3.14159265358979323846
#define SENTINEL 12345.678

static void fill(double *x, size_t n)
{
    for (size_t k = 0; k < n; ++k) x[k] = SENTINEL;
}

static int untouched(const double *x, size_t n)
{
    for (size_t k = 0; k < n; ++k)
        if (x[k] != SENTINEL) return 0;
    return 1;
}

typedef struct field_case {
    const char *name;
    size_t offset; /* of the double in marschner_params_t */
    double value;
    marschner_result_t code;
} field_case;

#define F(field, v, c) {#field " = " #v, offsetof(marschner_params_t, field), v, c}

static void check_params(void)
{
    marschner_params_t p;
    CHECK(marschner_params_init(NULL, sizeof p) == MARSCHNER_ERROR_NULL_ARGUMENT, "init NULL");
    memset(&p, 0xAB, sizeof p);
    unsigned char before[sizeof p];
    memcpy(before, &p, sizeof p);
    CHECK(marschner_params_init(&p, MARSCHNER_PARAMS_SIZE_1_0 - 1) == MARSCHNER_ERROR_STRUCT_SIZE,
          "too small");
    CHECK(marschner_params_init(&p, sizeof p + 8) == MARSCHNER_ERROR_STRUCT_SIZE, "too large");
    CHECK(marschner_params_init(&p, 0) == MARSCHNER_ERROR_STRUCT_SIZE, "zero size");
    CHECK(!memcmp(before, &p, sizeof p), "a refused init wrote to the struct");
    CHECK(marschner_params_tie_lobes(NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "tie NULL");
    CHECK(marschner_params_validate(NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "validate NULL");

    /* A 1.0-sized struct is accepted and initialised only up to its size. */
    unsigned char buf[sizeof(marschner_params_t) + 16];
    memset(buf, 0xCD, sizeof buf);
    CHECK(marschner_params_init((marschner_params_t *)(void *)buf, MARSCHNER_PARAMS_SIZE_1_0) ==
              MARSCHNER_SUCCESS,
          "1.0 size");
    int tail_ok = 1;
    for (size_t k = MARSCHNER_PARAMS_SIZE_1_0; k < sizeof buf; ++k) tail_ok &= buf[k] == 0xCD;
    CHECK(tail_ok, "init wrote past the caller's size");

    const double nan = NAN, inf = INFINITY;
    const field_case cases[] = {
        F(eta, nan, MARSCHNER_ERROR_INVALID_ETA),
        F(eta, inf, MARSCHNER_ERROR_INVALID_ETA),
        F(eta, -inf, MARSCHNER_ERROR_INVALID_ETA),
        F(eta, 1.0, MARSCHNER_ERROR_INVALID_ETA),
        F(eta, 1.15, MARSCHNER_ERROR_INVALID_ETA),
        F(eta, 0.5, MARSCHNER_ERROR_INVALID_ETA),
        F(eta, 2e6, MARSCHNER_ERROR_INVALID_ETA),
        F(sigma_a[0], nan, MARSCHNER_ERROR_INVALID_SIGMA_A),
        F(sigma_a[1], -1e-300, MARSCHNER_ERROR_INVALID_SIGMA_A),
        F(sigma_a[2], -inf, MARSCHNER_ERROR_INVALID_SIGMA_A),
        F(eccentricity, nan, MARSCHNER_ERROR_INVALID_ECCENTRICITY),
        F(eccentricity, 0.0, MARSCHNER_ERROR_INVALID_ECCENTRICITY),
        F(eccentricity, 0.7071, MARSCHNER_ERROR_INVALID_ECCENTRICITY),
        F(eccentricity, 1.0000001, MARSCHNER_ERROR_INVALID_ECCENTRICITY),
        F(eccentricity, inf, MARSCHNER_ERROR_INVALID_ECCENTRICITY),
        F(alpha[0], nan, MARSCHNER_ERROR_INVALID_ALPHA),
        F(alpha[1], inf, MARSCHNER_ERROR_INVALID_ALPHA),
        F(alpha[2], -2.0, MARSCHNER_ERROR_INVALID_ALPHA),
        F(beta[0], 0.0, MARSCHNER_ERROR_INVALID_BETA),
        F(beta[1], -0.1, MARSCHNER_ERROR_INVALID_BETA),
        F(beta[2], nan, MARSCHNER_ERROR_INVALID_BETA),
        F(beta[0], inf, MARSCHNER_ERROR_INVALID_BETA),
        F(beta[0], 1e-9, MARSCHNER_ERROR_INVALID_BETA),
        F(beta[0], 4.0, MARSCHNER_ERROR_INVALID_BETA),
        F(glint_scale, -0.1, MARSCHNER_ERROR_INVALID_GLINT_SCALE),
        F(glint_scale, inf, MARSCHNER_ERROR_INVALID_GLINT_SCALE),
        F(glint_scale, nan, MARSCHNER_ERROR_INVALID_GLINT_SCALE),
        F(glint_width, 0.0, MARSCHNER_ERROR_INVALID_GLINT_WIDTH),
        F(glint_width, nan, MARSCHNER_ERROR_INVALID_GLINT_WIDTH),
        F(glint_width, 4.0, MARSCHNER_ERROR_INVALID_GLINT_WIDTH),
        F(glint_fade, 0.0, MARSCHNER_ERROR_INVALID_GLINT_FADE),
        F(glint_fade, inf, MARSCHNER_ERROR_INVALID_GLINT_FADE),
        F(glint_fade, nan, MARSCHNER_ERROR_INVALID_GLINT_FADE),
        F(glint_limit, 0.0, MARSCHNER_ERROR_INVALID_GLINT_LIMIT),
        F(glint_limit, 2.5, MARSCHNER_ERROR_INVALID_GLINT_LIMIT),
        F(glint_limit, nan, MARSCHNER_ERROR_INVALID_GLINT_LIMIT),
        F(kk_diffuse[0], -1.0, MARSCHNER_ERROR_INVALID_KAJIYA_KAY),
        F(kk_diffuse[2], nan, MARSCHNER_ERROR_INVALID_KAJIYA_KAY),
        F(kk_specular[1], inf, MARSCHNER_ERROR_INVALID_KAJIYA_KAY),
        F(kk_exponent, 0.5, MARSCHNER_ERROR_INVALID_KAJIYA_KAY),
        F(kk_exponent, 2e4, MARSCHNER_ERROR_INVALID_KAJIYA_KAY),
        F(kk_exponent, nan, MARSCHNER_ERROR_INVALID_KAJIYA_KAY),
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        MARSCHNER_PARAMS_INIT(&p);
        memcpy((char *)&p + cases[k].offset, &cases[k].value, sizeof(double));
        marschner_model_t *sentinel = (marschner_model_t *)&p, *m = sentinel;
        marschner_result_t rc = marschner_model_create(&p, &m);
        CHECK(rc == cases[k].code, "%s: got %s, want %s", cases[k].name, marschner_result_name(rc),
              marschner_result_name(cases[k].code));
        CHECK(marschner_params_validate(&p) == cases[k].code, "validate %s", cases[k].name);
        CHECK(m == sentinel, "%s: create wrote *out on error", cases[k].name);
    }

    /* The enums, and the lower bound of eta that depends on the azimuthal mode. */
    const int32_t bad_enums[] = {-1, 2, 1000};
    for (int k = 0; k < 3; ++k) {
        MARSCHNER_PARAMS_INIT(&p);
        p.kind = bad_enums[k];
        CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_KIND, "kind %d", bad_enums[k]);
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = bad_enums[k];
        CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_AZIMUTHAL, "azimuthal %d",
              bad_enums[k]);
    }
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = 1.1;
    CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_ETA, "eta 1.1 with the cubic");
    p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    CHECK(marschner_params_validate(&p) == MARSCHNER_SUCCESS, "eta 1.1 with exact Snell");
    p.eta = 1.0;
    CHECK(marschner_params_validate(&p) == MARSCHNER_ERROR_INVALID_ETA, "eta 1 with exact Snell");

    /* A caller built against 1.0 gets the 1.1 fields' defaults: the cubic
     * Marschner model, equal to a full-size default struct's. */
    {
        marschner_params_t old;
        memset(&old, 0x7F, sizeof old); /* garbage past the 1.0 fields */
        marschner_params_init(&old, MARSCHNER_PARAMS_SIZE_1_0);
        marschner_model_t *a = NULL, *b = NULL;
        MARSCHNER_PARAMS_INIT(&p);
        CHECK(marschner_model_create(&old, &a) == MARSCHNER_SUCCESS, "1.0-sized create");
        CHECK(marschner_model_create(&p, &b) == MARSCHNER_SUCCESS, "full create");
        double ra[3], rb[3];
        marschner_eval_angles(a, 0.3, 0.1, -0.2, 2.0, ra, NULL);
        marschner_eval_angles(b, 0.3, 0.1, -0.2, 2.0, rb, NULL);
        CHECK(!memcmp(ra, rb, sizeof ra), "a 1.0 struct evaluates as the defaults");
        marschner_params_t back;
        back.size = MARSCHNER_PARAMS_SIZE_1_0;
        memset((char *)&back + sizeof back.size, 0, sizeof back - sizeof back.size);
        CHECK(marschner_model_get_params(a, &back) == MARSCHNER_SUCCESS && back.kind == 0 &&
                  back.size == MARSCHNER_PARAMS_SIZE_1_0,
              "get_params honours a 1.0 size");
        marschner_model_destroy(a);
        marschner_model_destroy(b);
    }

    /* +inf absorption is valid: an opaque fiber keeps R and loses TT and TRT. */
    MARSCHNER_PARAMS_INIT(&p);
    p.sigma_a[0] = p.sigma_a[1] = p.sigma_a[2] = INFINITY;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "sigma_a = inf accepted");
    double rgb[3], lobes[9];
    marschner_eval_angles(m, 0.1, 0.0, -0.2, 3.0, rgb, lobes);
    CHECK(lobes[0] > 0 && lobes[3] == 0 && lobes[6] == 0 && rgb[0] == lobes[0],
          "opaque: R %g TT %g TRT %g", lobes[0], lobes[3], lobes[6]);
    marschner_model_destroy(m);

    CHECK(marschner_model_create(NULL, &m) == MARSCHNER_ERROR_NULL_ARGUMENT, "create NULL params");
    MARSCHNER_PARAMS_INIT(&p);
    CHECK(marschner_model_create(&p, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "create NULL out");
    p.size = 3;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_ERROR_STRUCT_SIZE, "create bad size");
    marschner_model_destroy(NULL); /* a no-op */
}

static void check_eval(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *m = NULL, *ellip = NULL;
    marschner_model_create(&p, &m);
    p.eccentricity = 0.9;
    marschner_model_create(&p, &ellip);

    double out[3 * 4], lobes[9 * 4];
    const double good = 0.3, nan = NAN, inf = INFINITY;
    const double bad_theta[] = {nan, inf, -inf, 1.5707963267948968, -1.6};
    for (int k = 0; k < 5; ++k)
        for (int slot = 0; slot < 4; ++slot) {
            double a[4] = {good, good, good, good};
            a[slot] = slot % 2 ? (k < 3 ? bad_theta[k] : nan) : bad_theta[k];
            fill(out, 3);
            fill(lobes, 9);
            marschner_result_t rc = marschner_eval_angles(m, a[0], a[1], a[2], a[3], out, lobes);
            CHECK(rc == MARSCHNER_ERROR_INVALID_ANGLE, "angle %g in slot %d: %s", a[slot], slot,
                  marschner_result_name(rc));
            CHECK(untouched(out, 3) && untouched(lobes, 9), "wrote on a bad angle");
        }
    /* A batch whose last item is bad writes nothing, not even the good ones. */
    double ti[4] = {0.1, 0.2, 0.3, 0.4}, pi_[4] = {0, 1, 2, 3}, tr[4] = {0, 0, 0, 2.0},
           pr[4] = {0, 0, 0, 0};
    fill(out, 12);
    fill(lobes, 36);
    CHECK(marschner_eval_angles_batch(m, 4, ti, pi_, tr, pr, out, lobes) ==
              MARSCHNER_ERROR_INVALID_ANGLE,
          "bad last item");
    CHECK(untouched(out, 12) && untouched(lobes, 36), "a failed batch wrote");
    /* NULLs. */
    CHECK(marschner_eval_angles(NULL, 0, 0, 0, 0, out, lobes) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL model");
    CHECK(marschner_eval_angles(m, 0, 0, 0, 0, NULL, lobes) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL rgb");
    CHECK(marschner_eval_angles_batch(m, 2, NULL, pi_, tr, pr, out, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL theta_i");
    CHECK(marschner_eval_angles_batch(m, 2, ti, NULL, tr, pr, out, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL phi_i");
    CHECK(marschner_eval_angles_batch(m, 2, ti, pi_, NULL, pr, out, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL theta_r");
    CHECK(marschner_eval_angles_batch(m, 2, ti, pi_, tr, NULL, out, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL phi_r");
    fill(out, 12);
    CHECK(marschner_eval_angles_batch(m, 0, NULL, NULL, NULL, NULL, NULL, NULL) == MARSCHNER_SUCCESS, "n = 0");
    CHECK(marschner_eval_angles_batch(m, 0, ti, pi_, tr, pr, out, NULL) == MARSCHNER_SUCCESS && untouched(out, 12),
          "n = 0 wrote");

    /* Directions. */
    const double x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1}, zero[3] = {0, 0, 0};
    const double nanv[3] = {nan, 0, 0}, infv[3] = {inf, 1, 0}, par[3] = {0, 0, -2};
    struct {
        const char *what;
        const double *wi, *wr, *t, *v;
        const marschner_model_t *model;
        marschner_result_t code;
    } dcases[] = {
        {"zero wi", zero, x, z, y, m, MARSCHNER_ERROR_INVALID_DIRECTION},
        {"NaN wr", x, nanv, z, y, m, MARSCHNER_ERROR_INVALID_DIRECTION},
        {"inf wi", infv, x, z, y, m, MARSCHNER_ERROR_INVALID_DIRECTION},
        {"zero tangent", x, y, zero, y, m, MARSCHNER_ERROR_INVALID_FRAME},
        {"NaN tangent", x, y, nanv, y, m, MARSCHNER_ERROR_INVALID_FRAME},
        {"v along the tangent", x, y, z, par, m, MARSCHNER_ERROR_INVALID_FRAME},
        {"zero v", x, y, z, zero, m, MARSCHNER_ERROR_INVALID_FRAME},
        {"inf v", x, y, z, infv, m, MARSCHNER_ERROR_INVALID_FRAME},
        {"no v, elliptical", x, y, z, NULL, ellip, MARSCHNER_ERROR_INVALID_FRAME},
        {"NULL wi", NULL, y, z, y, m, MARSCHNER_ERROR_NULL_ARGUMENT},
        {"NULL wr", x, NULL, z, y, m, MARSCHNER_ERROR_NULL_ARGUMENT},
        {"NULL tangent", x, y, NULL, y, m, MARSCHNER_ERROR_NULL_ARGUMENT},
        {"NULL model", x, y, z, y, NULL, MARSCHNER_ERROR_NULL_ARGUMENT},
    };
    for (size_t k = 0; k < sizeof dcases / sizeof dcases[0]; ++k) {
        fill(out, 3);
        fill(lobes, 9);
        marschner_result_t rc = marschner_eval_dirs(dcases[k].model, dcases[k].wi, dcases[k].wr,
                                                    dcases[k].t, dcases[k].v, out, lobes);
        CHECK(rc == dcases[k].code, "%s: got %s, want %s", dcases[k].what, marschner_result_name(rc),
              marschner_result_name(dcases[k].code));
        CHECK(untouched(out, 3) && untouched(lobes, 9), "%s: wrote on error", dcases[k].what);
    }
    CHECK(marschner_eval_dirs(m, x, y, z, NULL, out, NULL) == MARSCHNER_SUCCESS, "no v, circular");

    marschner_params_t got;
    got.size = 1;
    CHECK(marschner_model_get_params(m, &got) == MARSCHNER_ERROR_STRUCT_SIZE, "get_params size");
    CHECK(marschner_model_get_params(NULL, &got) == MARSCHNER_ERROR_NULL_ARGUMENT, "get_params NULL");
    got.size = sizeof got;
    CHECK(marschner_model_get_params(ellip, &got) == MARSCHNER_SUCCESS && got.eccentricity == 0.9 &&
              got.size == sizeof got,
          "get_params");
    marschner_model_destroy(m);
    marschner_model_destroy(ellip);
}

static void check_messages(void)
{
    for (int a = 0; a <= MARSCHNER_ERROR_INVALID_KAJIYA_KAY; ++a) {
        CHECK(marschner_result_message(a) && strlen(marschner_result_message(a)) > 5, "message %d", a);
        CHECK(strncmp(marschner_result_name(a), "MARSCHNER_", 10) == 0, "name %d", a);
        for (int b = 0; b < a; ++b) {
            CHECK(strcmp(marschner_result_message(a), marschner_result_message(b)) != 0, "messages %d %d", a, b);
            CHECK(strcmp(marschner_result_name(a), marschner_result_name(b)) != 0, "names %d %d", a, b);
        }
    }
    CHECK(!strcmp(marschner_result_name(MARSCHNER_ERROR_INVALID_ETA), "MARSCHNER_ERROR_INVALID_ETA"), "name text");
    CHECK(!strcmp(marschner_result_message(-1), "unknown result code"), "unknown -1");
    CHECK(!strcmp(marschner_result_message(9999), "unknown result code"), "unknown 9999");
    CHECK(!strcmp(marschner_result_name(9999), "MARSCHNER_UNKNOWN_RESULT"), "unknown name");
}

int main(void)
{
    check_params();
    check_eval();
    check_messages();
    return check_finish("test_bad_input");
}

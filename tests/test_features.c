/* Feature selection (params.features, since 1.2): a lobe that is off is exactly 0
 * and every lobe that is on is bit-identical to the model with every lobe on;
 * ECCENTRICITY off is the full model with a = 1. GLINTS off is the bare TRT
 * (since 1.3): at least the suppressed TRT of k_G = 0 everywhere, and equal to it
 * where the suppression is 1 to rounding; its power is checked against the
 * h-integral of A in test_energy_integral. RESIDUAL (1.3) adds its share to TRT's
 * entry and leaves everything bit-identical when off; since 1.4 an elliptical
 * fiber's residual is its own (the traced ellipse's, test_ellipse_energy), not the
 * circular one's. CONSERVE with glints off is the bare lobe. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define N_DIRS 400

static double ti[N_DIRS], pi_[N_DIRS], tr[N_DIRS], pr[N_DIRS];

static marschner_model_t *make(const marschner_params_t *p)
{
    marschner_model_t *m = NULL;
    marschner_result_t rc = marschner_model_create(p, &m);
    CHECK(rc == MARSCHNER_SUCCESS, "model_create: %s", marschner_result_message(rc));
    return m;
}

static void eval_all(const marschner_model_t *m, double *rgb, double *lobes)
{
    marschner_result_t rc = marschner_eval_angles_batch(m, N_DIRS, ti, pi_, tr, pr, rgb, lobes);
    CHECK(rc == MARSCHNER_SUCCESS, "eval: %s", marschner_result_message(rc));
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* Every combination of the five bits on one fiber. */
static void check_fiber(const marschner_params_t *base, const char *name)
{
    static double full[9 * N_DIRS], no_glint[9 * N_DIRS], circular[9 * N_DIRS],
        circular_no_glint[9 * N_DIRS], lobes[9 * N_DIRS], rgb[3 * N_DIRS];
    marschner_params_t p = *base;
    marschner_model_t *m = make(&p);
    eval_all(m, rgb, full);
    marschner_model_destroy(m);
    p.features = MARSCHNER_FEATURE_ALL & ~(uint32_t)MARSCHNER_FEATURE_GLINTS;
    m = make(&p);
    eval_all(m, rgb, no_glint);
    marschner_model_destroy(m);
    p.eccentricity = 1.0;
    m = make(&p);
    eval_all(m, rgb, circular_no_glint);
    marschner_model_destroy(m);
    p.features = MARSCHNER_FEATURE_ALL;
    m = make(&p);
    eval_all(m, rgb, circular);
    marschner_model_destroy(m);

    /* The residual alone, of the elliptical fiber and of the circular one of the same
     * eta: an elliptical fiber's residual is its own. */
    static double residual[9 * N_DIRS], residual_circular[9 * N_DIRS];
    p = *base;
    p.features = MARSCHNER_FEATURE_RESIDUAL | MARSCHNER_FEATURE_ECCENTRICITY;
    m = make(&p);
    eval_all(m, rgb, residual);
    marschner_model_destroy(m);
    p.eccentricity = 1.0;
    m = make(&p);
    eval_all(m, rgb, residual_circular);
    marschner_model_destroy(m);
    int residual_differs = 0, residual_positive = 0;
    for (int i = 0; i < N_DIRS; ++i)
        for (int c = 0; c < 3; ++c) {
            residual_differs += !same_bits(residual[9 * i + 6 + c], residual_circular[9 * i + 6 + c]);
            residual_positive += residual[9 * i + 6 + c] > 0.0;
        }
    int elliptical = base->eccentricity < 1.0;
    CHECK(elliptical ? residual_differs > 0 : residual_differs == 0,
          "%s: %d residual values differ from the circular fiber's", name, residual_differs);
    CHECK(residual_positive > 0, "%s: the residual is never positive", name);

    /* Every combination of the 1.3 bits: RESIDUAL off is bit-identical to the
     * model without it; on, it adds its share to TRT's entry and to S last. */
    int mismatches = 0, nonzero_off = 0, bad_sum = 0;
    for (uint32_t f = 0; f <= MARSCHNER_FEATURE_ALL_1_3; ++f) {
        p = *base;
        p.features = f;
        m = make(&p);
        eval_all(m, rgb, lobes);
        marschner_model_destroy(m);
        int glints = (f & MARSCHNER_FEATURE_GLINTS) != 0, ecc = (f & MARSCHNER_FEATURE_ECCENTRICITY) != 0;
        const double *ref = ecc ? (glints ? full : no_glint) : (glints ? circular : circular_no_glint);
        for (int i = 0; i < N_DIRS; ++i)
            for (int c = 0; c < 3; ++c) {
                double sum = 0.0;
                const double *res_ref = ecc ? residual : residual_circular;
                double res = (f & MARSCHNER_FEATURE_RESIDUAL) ? res_ref[9 * i + 6 + c] : 0.0;
                for (int l = 0; l < 3; ++l) {
                    double v = lobes[9 * i + 3 * l + c];
                    double want = (f & (1u << l)) ? ref[9 * i + 3 * l + c] : 0.0;
                    if (l == 2 && res != 0.0) {
                        mismatches += !same_bits(v, want + res);
                        sum += want;
                    } else if (f & (1u << l)) {
                        mismatches += !same_bits(v, want);
                        sum += v;
                    } else {
                        nonzero_off += !same_bits(v, 0.0);
                    }
                }
                if (res != 0.0) sum += res;
                /* S is the lobes' sum in the order R, TT, TRT, as the full model adds them. */
                bad_sum += !same_bits(rgb[3 * i + c], sum);
            }
    }
    CHECK(mismatches == 0, "%s: %d lobe values differ from the full model's", name, mismatches);
    CHECK(nonzero_off == 0, "%s: %d values of lobes that are off are not 0", name, nonzero_off);
    CHECK(bad_sum == 0, "%s: %d S values are not the sum of the lobes that are on", name, bad_sum);

    /* The suppression only removes: k_G = 0 with glints on never exceeds the bare
     * lobe, and falls below it somewhere. */
    static double suppressed[9 * N_DIRS];
    p = *base;
    p.glint_scale = 0.0;
    m = make(&p);
    eval_all(m, rgb, suppressed);
    marschner_model_destroy(m);
    int above = 0, differs = 0;
    for (int i = 0; i < N_DIRS; ++i)
        for (int c = 0; c < 3; ++c) {
            double bare = no_glint[9 * i + 6 + c], s = suppressed[9 * i + 6 + c];
            above += s > bare * (1.0 + 1e-12);
            differs += s < bare * (1.0 - 1e-6);
        }
    CHECK(above == 0, "%s: %d suppressed TRT values above the bare lobe", name, above);
    CHECK(differs > 0, "%s: the suppression never lowers TRT", name);

    /* CONSERVE with glints off is the bare lobe, bit for bit; with glints on it
     * differs from the paper's glint. */
    static double conserve_bare[9 * N_DIRS], conserve[9 * N_DIRS];
    p = *base;
    p.glint_mode = MARSCHNER_GLINT_CONSERVE;
    m = make(&p);
    eval_all(m, rgb, conserve);
    marschner_model_destroy(m);
    p.features = MARSCHNER_FEATURE_ALL & ~(uint32_t)MARSCHNER_FEATURE_GLINTS;
    m = make(&p);
    eval_all(m, rgb, conserve_bare);
    marschner_model_destroy(m);
    int bare_differs = 0, conserve_changes = 0;
    for (int k = 0; k < 9 * N_DIRS; ++k) {
        bare_differs += !same_bits(conserve_bare[k], no_glint[k]);
        conserve_changes += !same_bits(conserve[k], full[k]);
    }
    CHECK(bare_differs == 0, "%s: %d values of CONSERVE with glints off differ from the bare lobe",
          name, bare_differs);
    CHECK(conserve_changes > 0, "%s: CONSERVE changes nothing", name);
}

/* The struct's new field: its default, a 1.1-sized struct, and bad bits. */
static void check_field(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    CHECK(p.features == MARSCHNER_FEATURE_ALL, "default features %u", (unsigned)p.features);
    CHECK(MARSCHNER_FEATURE_ALL == (MARSCHNER_FEATURE_R | MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT |
                                    MARSCHNER_FEATURE_GLINTS | MARSCHNER_FEATURE_ECCENTRICITY),
          "ALL is the union of the bits");

    /* A 1.1 caller's struct ends before `features`: the model gets every bit. */
    marschner_params_t old;
    memset(&old, 0xff, sizeof old); /* whatever lies past the 1.1 size is not read */
    CHECK(marschner_params_init(&old, MARSCHNER_PARAMS_SIZE_1_1) == MARSCHNER_SUCCESS, "1.1 init");
    marschner_model_t *m = make(&old);
    marschner_params_t got;
    got.size = sizeof got;
    CHECK(marschner_model_get_params(m, &got) == MARSCHNER_SUCCESS, "get_params");
    CHECK(got.features == MARSCHNER_FEATURE_ALL, "1.1 struct: features %u", (unsigned)got.features);
    marschner_model_destroy(m);

    /* 1.3 defines bit 5 (RESIDUAL); every higher bit is refused. */
    CHECK(MARSCHNER_FEATURE_ALL_1_3 == (MARSCHNER_FEATURE_ALL | MARSCHNER_FEATURE_RESIDUAL),
          "ALL_1_3 is the union of the bits");
    for (int bit = 6; bit < 32; ++bit) {
        p.features = MARSCHNER_FEATURE_ALL | (uint32_t)1u << bit;
        marschner_result_t rc = marschner_params_validate(&p);
        CHECK(rc == MARSCHNER_ERROR_INVALID_FEATURES, "bit %d: %s", bit, marschner_result_name(rc));
        m = (marschner_model_t *)&p; /* must stay untouched on error */
        CHECK(marschner_model_create(&p, &m) == MARSCHNER_ERROR_INVALID_FEATURES &&
                  m == (marschner_model_t *)&p,
              "bit %d: create refuses and writes nothing", bit);
    }
    CHECK(strcmp(marschner_result_name(MARSCHNER_ERROR_INVALID_FEATURES),
                 "MARSCHNER_ERROR_INVALID_FEATURES") == 0,
          "name");
    CHECK(strstr(marschner_result_message(MARSCHNER_ERROR_INVALID_FEATURES), "features") != NULL,
          "message names the field");
}

/* ECCENTRICITY off evaluates as a circular fiber, so directions need no v. */
static void check_dirs_without_v(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eccentricity = 0.85;
    const double wi[3] = {0.3, 0.2, 1.0}, wr[3] = {0.1, -0.4, 0.8}, t[3] = {0.0, 1.0, 0.0};
    double rgb[3];
    marschner_model_t *m = make(&p);
    CHECK(marschner_eval_dirs(m, wi, wr, t, NULL, rgb, NULL) == MARSCHNER_ERROR_INVALID_FRAME,
          "elliptical fiber without v is refused");
    marschner_model_destroy(m);
    p.features &= ~(uint32_t)MARSCHNER_FEATURE_ECCENTRICITY;
    m = make(&p);
    CHECK(marschner_eval_dirs(m, wi, wr, t, NULL, rgb, NULL) == MARSCHNER_SUCCESS,
          "eccentricity off: v may be NULL");
    marschner_model_destroy(m);
}

int main(void)
{
    rng r = {20260702};
    for (int i = 0; i < N_DIRS; ++i) {
        /* Uniform on the sphere, plus a quarter near the specular cone. */
        ti[i] = asin(rng_range(&r, -1.0, 1.0));
        tr[i] = i % 4 == 0 ? -ti[i] + rng_range(&r, -0.2, 0.2) : asin(rng_range(&r, -1.0, 1.0));
        if (fabs(tr[i]) > PI / 2) tr[i] = copysign(PI / 2, tr[i]);
        pi_[i] = rng_range(&r, -PI, PI);
        pr[i] = rng_range(&r, -PI, PI);
    }
    check_field();
    check_dirs_without_v();

    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.glint_scale = 2.0;
    check_fiber(&p, "circular, cubic");
    p.eccentricity = 0.85;
    check_fiber(&p, "elliptical, cubic");
    p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    check_fiber(&p, "elliptical, exact");
    p.eccentricity = 1.0;
    p.sigma_a[0] = 0.0;
    p.sigma_a[2] = INFINITY;
    check_fiber(&p, "circular, exact, clear and opaque channels");
    return check_finish("test_features");
}

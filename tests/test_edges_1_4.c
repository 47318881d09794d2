/* Three edges where 1.3's behaviour and its headers disagreed, each as the header
 * now states it:
 * - v is refused (MARSCHNER_ERROR_INVALID_FRAME) within 1e-9 rad of the tangent's
 *   line, |u x v|^2 < 1e-18 |u|^2 |v|^2, and accepted from there on, by every
 *   direction call, single and batched (the batches run the vector conversion),
 *   at any scale of u and v;
 * - the Kajiya-Kay kind takes v = NULL with a < 1 and the ECCENTRICITY bit on
 *   ("Kajiya-Kay ignores the bits"; 1.3 refused it in eval, sample and pdf_dirs):
 *   its S equals K_d + K_s |T x H|^p from the vectors, and the sampler's pdf is
 *   the pdf call's;
 * - marschner_sigma_a_from_melanin accepts every finite concentration >= 0 (1.3
 *   refused 1.4e308); a channel whose sum passes DBL_MAX is +inf (opaque), which
 *   params accept. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"

#define BATCH 100 /* past the conversion's block of 64: the vector path */

/* Every direction call with v at sine s from the tangent (0, 0, 1), both scaled
 * by `scale` (t) and 1 / scale (v); want: accepted or refused. */
static void check_frame_at(const marschner_model_t *m, const char *model_name, double s,
                           double scale, int accepted)
{
    double t[3 * BATCH], v[3 * BATCH], wi[3 * BATCH], wr[3 * BATCH], u[4 * BATCH];
    for (int i = 0; i < BATCH; ++i) {
        double *ti = t + 3 * i, *vi = v + 3 * i;
        ti[0] = 0.0, ti[1] = 0.0, ti[2] = scale;
        /* |t x v| / (|t| |v|) = s / sqrt(1 + s^2): the sine of the angle. */
        vi[0] = s / scale, vi[1] = 0.0, vi[2] = (i % 2 ? -1.0 : 1.0) / scale;
        wi[3 * i] = 0.3, wi[3 * i + 1] = 0.5, wi[3 * i + 2] = 0.2;
        wr[3 * i] = -0.4, wr[3 * i + 1] = 0.1, wr[3 * i + 2] = -0.6;
        for (int k = 0; k < 4; ++k) u[4 * i + k] = 0.1 + 0.2 * k;
    }
    marschner_result_t want = accepted ? MARSCHNER_SUCCESS : MARSCHNER_ERROR_INVALID_FRAME;
    double rgb[3 * BATCH], pdf[BATCH], weight[3 * BATCH], drawn[3 * BATCH];
    size_t bad = 7;
    for (size_t n = 1; n <= BATCH; n += BATCH - 1) {
        marschner_result_t e = marschner_eval_dirs_batch(m, n, wi, wr, t, v, rgb, NULL);
        marschner_result_t p = marschner_pdf_dirs_batch(m, n, wi, wr, t, v, pdf);
        marschner_result_t q = marschner_sample_dirs_batch(m, n, wr, t, v, u, drawn, pdf, weight);
        marschner_result_t c = marschner_check_dirs_batch(m, n, wi, wr, t, v, &bad);
        CHECK(e == want && p == want && q == want && c == want && bad == (accepted ? n : 0),
              "%s, sine %.6g, scale %g, n %zu: eval %s, pdf %s, sample %s, check %s at %zu; "
              "want %s",
              model_name, s, scale, n, marschner_result_name(e), marschner_result_name(p),
              marschner_result_name(q), marschner_result_name(c), bad,
              marschner_result_name(want));
    }
}

static void check_frame_threshold(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *circular = NULL, *elliptical = NULL;
    CHECK(marschner_model_create(&p, &circular) == MARSCHNER_SUCCESS, "circular");
    p.eccentricity = 0.9;
    CHECK(marschner_model_create(&p, &elliptical) == MARSCHNER_SUCCESS, "elliptical");
    const double scales[] = {1.0, 1e150, 1e-150};
    for (int k = 0; k < 3; ++k) {
        /* 0.1 % either side of the threshold: far beyond the test's rounding. */
        check_frame_at(circular, "circular", 1.001e-9, scales[k], 1);
        check_frame_at(circular, "circular", 0.999e-9, scales[k], 0);
        check_frame_at(elliptical, "elliptical", 1.001e-9, scales[k], 1);
        check_frame_at(elliptical, "elliptical", 0.999e-9, scales[k], 0);
    }
    check_frame_at(elliptical, "elliptical", 0.0, 1.0, 0); /* v along the tangent */
    marschner_model_destroy(circular);
    marschner_model_destroy(elliptical);
}

static void check_kajiya_kay_without_v(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.kind = MARSCHNER_KIND_KAJIYA_KAY;
    p.eccentricity = 0.85;
    p.features = MARSCHNER_FEATURE_ALL; /* ECCENTRICITY on */
    p.kk_exponent = 17.0;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "Kajiya-Kay, a = 0.85");
    const double wi[3] = {0.3, 0.5, 0.2}, wr[3] = {-0.4, 0.1, 0.6}, t[3] = {0.1, 0.2, 1.0};
    const double v[3] = {1.0, 0.0, 0.0};
    double rgb[3], rgb_v[3];
    marschner_result_t rc = marschner_eval_dirs(m, wi, wr, t, NULL, rgb, NULL);
    CHECK(rc == MARSCHNER_SUCCESS, "eval_dirs, v NULL: %s", marschner_result_name(rc));
    CHECK(marschner_eval_dirs(m, wi, wr, t, v, rgb_v, NULL) == MARSCHNER_SUCCESS, "eval_dirs, v");
    /* K_d + K_s |T x H|^p from the vectors themselves. */
    double l = sqrt(wi[0] * wi[0] + wi[1] * wi[1] + wi[2] * wi[2]);
    double e = sqrt(wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]);
    double tl = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    double h[3], hh = 0.0, th = 0.0;
    for (int k = 0; k < 3; ++k) h[k] = wi[k] / l + wr[k] / e, hh += h[k] * h[k], th += h[k] * t[k];
    double cos_th = th / (sqrt(hh) * tl), spec = pow(1.0 - cos_th * cos_th, 0.5 * p.kk_exponent);
    for (int c = 0; c < 3; ++c) {
        double want = p.kk_diffuse[c] + p.kk_specular[c] * spec;
        CHECK(rc == MARSCHNER_SUCCESS && close_rel(rgb[c], want, 1e-12) &&
                  close_rel(rgb_v[c], want, 1e-12),
              "S[%d] %.17g (v NULL), %.17g (v) against %.17g", c, rgb[c], rgb_v[c], want);
    }

    double pdf = -1.0, pdf_again = -1.0, drawn[3], weight[3];
    const double u[4] = {0.3, 0.6, 0.2, 0.8};
    rc = marschner_sample_dirs(m, wr, t, NULL, u, drawn, &pdf, weight);
    CHECK(rc == MARSCHNER_SUCCESS && pdf > 0.0 && isfinite(weight[0]),
          "sample_dirs, v NULL: %s, pdf %g", marschner_result_name(rc), pdf);
    rc = marschner_pdf_dirs(m, drawn, wr, t, NULL, &pdf_again);
    CHECK(rc == MARSCHNER_SUCCESS && close_rel(pdf, pdf_again, 1e-12),
          "pdf_dirs, v NULL: %s, %.17g against the sampler's %.17g", marschner_result_name(rc),
          pdf_again, pdf);
    size_t bad = 5;
    CHECK(marschner_check_dirs_batch(m, 1, wi, wr, t, NULL, &bad) == MARSCHNER_SUCCESS && bad == 1,
          "check_dirs, v NULL");
    marschner_model_destroy(m);

    /* The Marschner kind still needs v for an elliptical fiber. */
    p.kind = MARSCHNER_KIND_MARSCHNER;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "Marschner, a = 0.85");
    CHECK(marschner_eval_dirs(m, wi, wr, t, NULL, rgb, NULL) == MARSCHNER_ERROR_INVALID_FRAME,
          "Marschner kind, a < 1, v NULL refused");
    marschner_model_destroy(m);
}

static void check_melanin_range(void)
{
    /* d'Eon et al. 2011's coefficients, written out from the paper's table. */
    const double eu[3] = {0.419, 0.697, 1.37}, pheo[3] = {0.187, 0.4, 1.05};
    const double cases[][2] = {{1.4e308, 0.0}, {0.0, 1.4e308}, {1e308, 1e308}, {DBL_MAX, DBL_MAX},
                               {1.3e308, 0.0}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        double s[3] = {-1, -1, -1};
        marschner_result_t rc = marschner_sigma_a_from_melanin(cases[k][0], cases[k][1], s);
        CHECK(rc == MARSCHNER_SUCCESS, "melanin (%g, %g): %s", cases[k][0], cases[k][1],
              marschner_result_name(rc));
        for (int c = 0; c < 3; ++c) {
            /* In long double the sum does not overflow: it says which channels pass
             * DBL_MAX, and the others' value. */
            long double exact = (long double)cases[k][0] * eu[c] + (long double)cases[k][1] * pheo[c];
            int over = exact > (long double)DBL_MAX * (1.0L + 0x1p-54L);
            CHECK(over ? s[c] == INFINITY : close_rel(s[c], (double)exact, 1e-15),
                  "melanin (%g, %g), channel %d: %.17g, the sum is %.17Lg", cases[k][0],
                  cases[k][1], c, s[c], exact);
        }
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        memcpy(p.sigma_a, s, sizeof s);
        CHECK(marschner_params_validate(&p) == MARSCHNER_SUCCESS, "params take that sigma_a");
    }
    double s[3];
    CHECK(marschner_sigma_a_from_melanin(1.4e308, 0.0, s) == MARSCHNER_SUCCESS &&
              s[2] == INFINITY && isfinite(s[0]) && isfinite(s[1]),
          "1.4e308 of eumelanin: blue opaque, red and green finite");
}

int main(void)
{
    check_frame_threshold();
    check_kajiya_kay_without_v();
    check_melanin_range();
    return check_finish("test_edges_1_4");
}

/* Fuzz target: a valid model from bytes, then marschner_sample_angles_batch over a
 * batch of outgoing angles and uniforms, any doubles, and the pdf and vector calls
 * on what it drew.
 *
 * Requires: per item in order, MARSCHNER_ERROR_INVALID_ANGLE for a theta_r outside
 * [-pi/2, pi/2] or a phi_r not finite, then MARSCHNER_ERROR_INVALID_UNIFORM for a
 * uniform NaN or outside [0, 1), the first such code, and nothing written;
 * otherwise success with theta_i in [-pi/2, pi/2], phi_i in (-pi, pi], pdf finite
 * and > 0, every weight finite and >= 0, marschner_pdf_angles_batch giving the
 * sample's pdf bit for bit, and the vector calls succeeding with the same promises
 * (marschner_pdf_dirs of the drawn wi the sample's pdf bit for bit); the same of the
 * three-uniform calls on each item's first three uniforms. */
#include <marschner/sample.h>

#include "../fuzz_params.h"

#define MAX_ITEMS 4

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static double fuzz_angle(fuzz_bytes *in, double limit)
{
    static const double edges[] = {0.0, FUZZ_HALF_PI, -FUZZ_HALF_PI, FUZZ_PI, -FUZZ_PI, NAN,
                                   INFINITY, 1.5707963267948968, 1e300, 1.5707963267948961};
    switch (fuzz_u8(in) % 4) {
    case 0: return fuzz_raw_double(in);
    case 1: return fuzz_pick(in, edges, FUZZ_COUNT(edges));
    default: return fuzz_in_range(in, -limit, limit);
    }
}

static double fuzz_uniform(fuzz_bytes *in)
{
    static const double edges[] = {0.0, -0.0, 4.9e-324, 1e-300, 0.5, 0.9999999999999999, 1.0,
                                   -1e-300, NAN, INFINITY};
    switch (fuzz_u8(in) % 8) {
    case 0: return fuzz_raw_double(in);
    case 1: case 2: return fuzz_pick(in, edges, FUZZ_COUNT(edges));
    default: return fuzz_in_range(in, 0.0, 0.9999999999999999);
    }
}

/* The drawn item's promises, for the draw from theta_r, phi_r and u. */
static void require_draw(double ti, double pi_, double pdf, const double w[3], double tr,
                         double pr, const double *u)
{
    FUZZ_REQUIRE(fabs(ti) <= FUZZ_HALF_PI && pi_ > -FUZZ_PI && pi_ <= FUZZ_PI,
                 "drawn angles %.17g %.17g", ti, pi_);
    FUZZ_REQUIRE(isfinite(pdf) && pdf > 0.0,
                 "pdf %g at theta_i %.17g phi_i %.17g, from theta_r %.17g phi_r %.17g u %.17g "
                 "%.17g %.17g %.17g", pdf, ti, pi_, tr, pr, u[0], u[1], u[2], u[3]);
    for (int c = 0; c < 3; ++c)
        FUZZ_REQUIRE(isfinite(w[c]) && w[c] >= 0.0, "weight %g", w[c]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    marschner_params_t p;
    marschner_model_t *model = fuzz_evaluable_model(&in, &p);
    if (!model) return 0;

    size_t n = 1 + fuzz_u8(&in) % MAX_ITEMS;
    double tr[MAX_ITEMS], pr[MAX_ITEMS], u[4 * MAX_ITEMS];
    marschner_result_t expected = MARSCHNER_SUCCESS;
    for (size_t i = 0; i < n; ++i) {
        tr[i] = fuzz_angle(&in, FUZZ_HALF_PI);
        pr[i] = fuzz_angle(&in, 7.0);
        int uniforms_ok = 1;
        for (int k = 0; k < 4; ++k) {
            u[4 * i + k] = fuzz_uniform(&in);
            uniforms_ok &= u[4 * i + k] >= 0.0 && u[4 * i + k] < 1.0;
        }
        if (expected != MARSCHNER_SUCCESS) continue;
        if (!(fabs(tr[i]) <= FUZZ_HALF_PI && isfinite(pr[i])))
            expected = MARSCHNER_ERROR_INVALID_ANGLE;
        else if (!uniforms_ok)
            expected = MARSCHNER_ERROR_INVALID_UNIFORM;
    }

    double ti[MAX_ITEMS], pi_[MAX_ITEMS], pdf[MAX_ITEMS], w[3 * MAX_ITEMS];
    unsigned char untouched[sizeof w];
    memset(ti, 0x5A, sizeof ti);
    memset(pi_, 0x5A, sizeof pi_);
    memset(pdf, 0x5A, sizeof pdf);
    memset(w, 0x5A, sizeof w);
    memset(untouched, 0x5A, sizeof untouched);
    marschner_result_t rc = marschner_sample_angles_batch(model, n, tr, pr, u, ti, pi_, pdf, w);
    FUZZ_REQUIRE(rc == expected, "sample gave %s, expected %s", marschner_result_name(rc),
                 marschner_result_name(expected));
    if (rc != MARSCHNER_SUCCESS) {
        FUZZ_REQUIRE(memcmp(ti, untouched, sizeof ti) == 0 &&
                     memcmp(pi_, untouched, sizeof pi_) == 0 &&
                     memcmp(pdf, untouched, sizeof pdf) == 0 &&
                     memcmp(w, untouched, sizeof w) == 0, "an error wrote output");
        marschner_model_destroy(model);
        return 0;
    }
    double again[MAX_ITEMS];
    FUZZ_REQUIRE(marschner_pdf_angles_batch(model, n, ti, pi_, tr, pr, again) == MARSCHNER_SUCCESS,
                 "pdf refused the sample's angles");
    for (size_t i = 0; i < n; ++i) {
        require_draw(ti[i], pi_[i], pdf[i], w + 3 * i, tr[i], pr[i], u + 4 * i);
        FUZZ_REQUIRE(memcmp(&again[i], &pdf[i], sizeof pdf[i]) == 0,
                     "item %zu: pdf %.17g from sample, %.17g from pdf (theta_r %.17g phi_r "
                     "%.17g u %.17g %.17g %.17g %.17g)", i, pdf[i], again[i], tr[i], pr[i],
                     u[4 * i], u[4 * i + 1], u[4 * i + 2], u[4 * i + 3]);
    }

    /* No hole: at a pair of any accepted angles (theta_i from the input, or the drawn
     * one moved by a few ulp, the sampler's edges), S' cos theta_i > 0 implies a
     * finite pdf > 0 and a weight within the defensive share's bound
     * 4 pi S' cos theta_i / 2^-12 (proposal.c). */
    for (size_t i = 0; i < n; ++i) {
        double ti_pair = fuzz_u8(&in) % 2 ? fuzz_angle(&in, FUZZ_HALF_PI)
                                          : nextafter(ti[i], fuzz_u8(&in) % 2 ? 2.0 : -2.0);
        double pi_pair = fuzz_angle(&in, 7.0);
        if (!(fabs(ti_pair) <= FUZZ_HALF_PI && isfinite(pi_pair))) continue;
        double rgb[3], pair_pdf;
        FUZZ_REQUIRE(marschner_eval_angles(model, ti_pair, pi_pair, tr[i], pr[i], rgb, NULL) ==
                             MARSCHNER_SUCCESS &&
                         marschner_pdf_angles(model, ti_pair, pi_pair, tr[i], pr[i], &pair_pdf) ==
                             MARSCHNER_SUCCESS,
                     "eval or pdf refused an accepted pair");
        FUZZ_REQUIRE(isfinite(pair_pdf) && pair_pdf >= 0.0, "pdf %g", pair_pdf);
        for (int c = 0; c < 3; ++c) {
            double f = 0.5 * rgb[c] * cos(ti_pair);
            if (!(f > 0.0)) continue;
            /* Kajiya-Kay draws cos theta_i / pi^2: its weight is pi^2 S' */
            double w = f / pair_pdf,
                   bound = (p.kind == MARSCHNER_KIND_KAJIYA_KAY
                                ? FUZZ_PI * FUZZ_PI * 0.5 * rgb[c]
                                : 4.0 * FUZZ_PI * f / 0x1p-12) * (1.0 + 1e-12) + 1e-300;
            FUZZ_REQUIRE(pair_pdf > 0.0 && isfinite(w) && w <= bound,
                         "a hole: S' cos theta_i %g but pdf %g (weight %g) at theta_i %.17g "
                         "phi_i %.17g theta_r %.17g phi_r %.17g", f, pair_pdf, w, ti_pair,
                         pi_pair, tr[i], pr[i]);
        }
    }

    /* The same from vectors in a fixed frame: wr at (theta_r, phi_r). */
    static const double tangent[3] = {0.0, 0.0, 1.0}, v[3] = {1.0, 0.0, 0.0};
    for (size_t i = 0; i < n; ++i) {
        double wr[3] = {cos(tr[i]) * cos(pr[i]), cos(tr[i]) * sin(pr[i]), sin(tr[i])};
        double wi[3], pdf_d, w_d[3], back;
        FUZZ_REQUIRE(marschner_sample_dirs(model, wr, tangent, v, u + 4 * i, wi, &pdf_d, w_d) ==
                         MARSCHNER_SUCCESS, "sample_dirs refused item %zu", i);
        double ti_d = atan2(wi[2], hypot(wi[0], wi[1]));
        require_draw(ti_d, 0.0, pdf_d, w_d, tr[i], pr[i], u + 4 * i);
        FUZZ_REQUIRE(marschner_pdf_dirs(model, wi, wr, tangent, v, &back) == MARSCHNER_SUCCESS &&
                         memcmp(&back, &pdf_d, sizeof back) == 0,
                     "item %zu: pdf_dirs of the drawn wi %.17g, the sample's %.17g", i, back, pdf_d);
    }

    /* The three-uniform calls (since 1.4) on each item's first three uniforms: the
     * same promises, the pdf calls' density bit for bit. */
    double u3[3 * MAX_ITEMS], pad[4 * MAX_ITEMS], wi3[3 * MAX_ITEMS], pdf3[MAX_ITEMS];
    for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 4; ++k) {
            pad[4 * i + k] = k < 3 ? u[4 * i + k] : 0.0;
            if (k < 3) u3[3 * i + k] = u[4 * i + k];
        }
    FUZZ_REQUIRE(marschner_sample_angles3_batch(model, n, tr, pr, u3, ti, pi_, pdf, w) ==
                     MARSCHNER_SUCCESS, "sample_angles3 refused what sample_angles took");
    FUZZ_REQUIRE(marschner_pdf_angles_batch(model, n, ti, pi_, tr, pr, again) == MARSCHNER_SUCCESS,
                 "pdf refused the three-uniform sample's angles");
    for (size_t i = 0; i < n; ++i) {
        require_draw(ti[i], pi_[i], pdf[i], w + 3 * i, tr[i], pr[i], pad + 4 * i);
        FUZZ_REQUIRE(memcmp(&again[i], &pdf[i], sizeof pdf[i]) == 0,
                     "item %zu, three uniforms: pdf %.17g from sample, %.17g from pdf", i,
                     pdf[i], again[i]);
        double wr[3] = {cos(tr[i]) * cos(pr[i]), cos(tr[i]) * sin(pr[i]), sin(tr[i])}, back;
        FUZZ_REQUIRE(marschner_sample_dirs3_batch(model, 1, wr, tangent, v, u3 + 3 * i,
                                                  wi3 + 3 * i, pdf3 + i, w) == MARSCHNER_SUCCESS,
                     "sample_dirs3 refused item %zu", i);
        FUZZ_REQUIRE(marschner_pdf_dirs(model, wi3 + 3 * i, wr, tangent, v, &back) ==
                         MARSCHNER_SUCCESS && memcmp(&back, &pdf3[i], sizeof back) == 0,
                     "item %zu: pdf_dirs of the three-uniform wi %.17g, the sample's %.17g", i,
                     back, pdf3[i]);
    }
    marschner_model_destroy(model);
    return 0;
}

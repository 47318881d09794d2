/* Fuzz target: a valid model from bytes, then marschner_eval_gradient_batch over
 * a batch of angles, any doubles, and any `wanted` mask.
 *
 * Requires: MARSCHNER_ERROR_UNSUPPORTED_OPTION for a Marschner-kind model with
 * d'Eon's lobe, whatever the angles; else MARSCHNER_ERROR_INVALID_ANGLE exactly when
 * an angle is (as for marschner_eval_angles_batch), and on either error nothing
 * written; otherwise success, S
 * bit-identical to marschner_eval_angles_batch's, every wanted derivative
 * finite, and every entry of an unwanted parameter left as it was. */
#include <marschner/gradient.h>

#include "../fuzz_params.h"

/* The numerical derivatives step by h = 2^-17 |x|, which underflows to 0 for an
 * x below about 1e-300, and 0/0 is NaN: d_eta' and dh_M, accepted down to the
 * smallest subnormal, are drawn from this up here. */
#define GRADIENT_STEP_MIN_X 1e-290

#define MAX_ITEMS 4
#define GRAD_COUNT (3 * MAX_ITEMS * MARSCHNER_PARAM_COUNT)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static double fuzz_angle(fuzz_bytes *in, double limit)
{
    static const double edges[] = {0.0, FUZZ_HALF_PI, -FUZZ_HALF_PI, FUZZ_PI, -FUZZ_PI, NAN,
                                   INFINITY, 1.5707963267948968, 1e300};
    switch (fuzz_u8(in) % 4) {
    case 0: return fuzz_raw_double(in);
    case 1: return fuzz_pick(in, edges, FUZZ_COUNT(edges));
    default: return fuzz_in_range(in, -limit, limit);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    fuzz_valid_params(&in, &p);
    if (!fuzz_evaluation_checked(&p)) return 0;
    if (p.glint_fade < GRADIENT_STEP_MIN_X || p.glint_limit < GRADIENT_STEP_MIN_X) return 0;
    marschner_model_t *model = fuzz_create_valid_model(&p);

    size_t n = 1 + fuzz_u8(&in) % MAX_ITEMS;
    uint32_t wanted = fuzz_u32(&in);
    double ti[MAX_ITEMS], pi_[MAX_ITEMS], tr[MAX_ITEMS], pr[MAX_ITEMS];
    int valid = 1;
    for (size_t i = 0; i < n; ++i) {
        ti[i] = fuzz_angle(&in, FUZZ_HALF_PI);
        pi_[i] = fuzz_angle(&in, 7.0);
        tr[i] = fuzz_angle(&in, FUZZ_HALF_PI);
        pr[i] = fuzz_angle(&in, 7.0);
        valid &= fabs(ti[i]) <= FUZZ_HALF_PI && fabs(tr[i]) <= FUZZ_HALF_PI &&
                 isfinite(pi_[i]) && isfinite(pr[i]);
    }

    double rgb[3 * MAX_ITEMS], grad[GRAD_COUNT];
    memset(rgb, 0x5A, sizeof rgb);
    memset(grad, 0x5A, sizeof grad);
    unsigned char untouched[sizeof grad];
    memset(untouched, 0x5A, sizeof untouched);
    marschner_result_t rc = marschner_eval_gradient_batch(model, n, ti, pi_, tr, pr, wanted, rgb, grad);
    if (p.kind == MARSCHNER_KIND_MARSCHNER && p.longitudinal == MARSCHNER_LONGITUDINAL_DEON) {
        FUZZ_REQUIRE(rc == MARSCHNER_ERROR_UNSUPPORTED_OPTION, "d'Eon's lobe gave %s",
                     marschner_result_name(rc));
        FUZZ_REQUIRE(memcmp(rgb, untouched, sizeof rgb) == 0 &&
                     memcmp(grad, untouched, sizeof grad) == 0, "an error wrote output");
        marschner_model_destroy(model);
        return 0;
    }
    if (!valid) {
        FUZZ_REQUIRE(rc == MARSCHNER_ERROR_INVALID_ANGLE, "invalid angles gave %s",
                     marschner_result_name(rc));
        FUZZ_REQUIRE(memcmp(rgb, untouched, sizeof rgb) == 0 &&
                     memcmp(grad, untouched, sizeof grad) == 0, "an error wrote output");
        marschner_model_destroy(model);
        return 0;
    }
    FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS, "valid angles gave %s", marschner_result_name(rc));
    double s[3 * MAX_ITEMS];
    FUZZ_REQUIRE(marschner_eval_angles_batch(model, n, ti, pi_, tr, pr, s, NULL) ==
                     MARSCHNER_SUCCESS && memcmp(s, rgb, n * 3 * sizeof(double)) == 0,
                 "S of the gradient call differs from marschner_eval_angles_batch");
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < MARSCHNER_PARAM_COUNT; ++k) {
                size_t at = (3 * i + (size_t)c) * MARSCHNER_PARAM_COUNT + (size_t)k;
                if (wanted & MARSCHNER_PARAM_BIT(k))
                    FUZZ_REQUIRE(isfinite(grad[at]),
                                 "dS_%d/dparam_%d = %g for item %zu at theta_i %.17g phi_i "
                                 "%.17g theta_r %.17g phi_r %.17g", c, k, grad[at], i, ti[i],
                                 pi_[i], tr[i], pr[i]);
                else
                    FUZZ_REQUIRE(memcmp(&grad[at], untouched, sizeof grad[at]) == 0,
                                 "the entry of unwanted parameter %d was written", k);
            }
    marschner_model_destroy(model);
    return 0;
}

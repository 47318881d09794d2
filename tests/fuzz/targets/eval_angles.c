/* Fuzz target: a valid model from bytes, then a batch of angles, any doubles.
 *
 * Requires: MARSCHNER_ERROR_INVALID_ANGLE exactly when some theta is outside
 * [-pi/2, pi/2] or not finite, or some phi is not finite, and then nothing
 * written; otherwise success with every S and lobe finite and non-negative, the
 * lobes summing to S, each item bit-identical to the single-item call, and the
 * batch against the same model made on the scalar path (MARSCHNER_ISA=scalar):
 * bit-identical with the Gaussian M_p, within the documented 2e-13 relative with
 * d'Eon's (docs/simd.md). */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include <stdlib.h>

#include "../fuzz_params.h"

#define MAX_ITEMS 8

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static double fuzz_theta(fuzz_bytes *in)
{
    static const double edges[] = {0.0, -0.0, FUZZ_HALF_PI, -FUZZ_HALF_PI, 1.5707963267948963,
                                   -1.5707963267948963, 1.5707963267948968, NAN, INFINITY,
                                   1e-300, 0.7853981633974483};
    switch (fuzz_u8(in) % 4) {
    case 0: return fuzz_raw_double(in);
    case 1: return fuzz_pick(in, edges, FUZZ_COUNT(edges));
    default: return fuzz_in_range(in, -FUZZ_HALF_PI, FUZZ_HALF_PI);
    }
}

static double fuzz_phi(fuzz_bytes *in)
{
    static const double edges[] = {0.0, -0.0, FUZZ_PI, -FUZZ_PI, 3.1415926535897936,
                                   2.0 * FUZZ_PI, 1e300, -1e300, DBL_MAX, NAN, -INFINITY,
                                   4.9e-324};
    switch (fuzz_u8(in) % 4) {
    case 0: return fuzz_raw_double(in);
    case 1: return fuzz_pick(in, edges, FUZZ_COUNT(edges));
    default: return fuzz_in_range(in, -7.0, 7.0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    marschner_params_t p;
    marschner_model_t *model = fuzz_evaluable_model(&in, &p);
    if (!model) return 0;

    size_t n = 1 + fuzz_u8(&in) % MAX_ITEMS;
    double ti[MAX_ITEMS], pi_[MAX_ITEMS], tr[MAX_ITEMS], pr[MAX_ITEMS];
    int valid = 1;
    for (size_t i = 0; i < n; ++i) {
        ti[i] = fuzz_theta(&in);
        pi_[i] = fuzz_phi(&in);
        tr[i] = fuzz_theta(&in);
        pr[i] = fuzz_phi(&in);
        valid &= fabs(ti[i]) <= FUZZ_HALF_PI && fabs(tr[i]) <= FUZZ_HALF_PI &&
                 isfinite(pi_[i]) && isfinite(pr[i]);
    }

    double rgb[3 * MAX_ITEMS], lobes[9 * MAX_ITEMS];
    memset(rgb, 0x5A, sizeof rgb);
    memset(lobes, 0x5A, sizeof lobes);
    double *lobes_out = fuzz_u8(&in) & 1 ? lobes : NULL;
    marschner_result_t rc = marschner_eval_angles_batch(model, n, ti, pi_, tr, pr, rgb, lobes_out);
    if (!valid) {
        unsigned char untouched[sizeof lobes];
        memset(untouched, 0x5A, sizeof untouched);
        FUZZ_REQUIRE(rc == MARSCHNER_ERROR_INVALID_ANGLE, "invalid angles gave %s",
                     marschner_result_name(rc));
        FUZZ_REQUIRE(memcmp(rgb, untouched, sizeof rgb) == 0 &&
                     memcmp(lobes, untouched, sizeof lobes) == 0, "an error wrote output");
        marschner_model_destroy(model);
        return 0;
    }
    FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS, "valid angles gave %s", marschner_result_name(rc));
    for (size_t i = 0; i < n; ++i) {
        const double *s = rgb + 3 * i;
        FUZZ_REQUIRE(fuzz_finite_nonnegative(s, 3),
                     "S = (%g, %g, %g) at theta_i %.17g phi_i %.17g theta_r %.17g phi_r %.17g, "
                     "eta %.17g a %.17g beta_R %.17g", s[0], s[1], s[2], ti[i], pi_[i], tr[i],
                     pr[i], p.eta, p.eccentricity, p.beta[0]);
        double one[3], one_lobes[9];
        rc = marschner_eval_angles(model, ti[i], pi_[i], tr[i], pr[i], one, one_lobes);
        FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS && memcmp(one, s, sizeof one) == 0,
                     "item %zu of the batch differs from the single call", i);
        if (!lobes_out) continue;
        const double *l = lobes + 9 * i;
        FUZZ_REQUIRE(fuzz_finite_nonnegative(l, 9), "a lobe is negative or not finite");
        FUZZ_REQUIRE(memcmp(one_lobes, l, sizeof one_lobes) == 0, "lobes differ from single");
        for (int c = 0; c < 3; ++c) {
            double sum = l[c] + l[3 + c] + l[6 + c];
            FUZZ_REQUIRE(fabs(sum - s[c]) <= 1e-12 * s[c], "lobes sum to %.17g, S is %.17g",
                         sum, s[c]);
        }
    }
    /* The scalar path's S for the same items (an elliptical fiber has no kernel:
     * nothing to compare). The ISA is read when a model is made. */
    int elliptical = (p.features & MARSCHNER_FEATURE_ECCENTRICITY) && p.eccentricity != 1.0;
    if (!elliptical) {
        const char *was = getenv("MARSCHNER_ISA");
        char saved[32] = "";
        if (was) snprintf(saved, sizeof saved, "%s", was);
        setenv("MARSCHNER_ISA", "scalar", 1);
        marschner_model_t *scalar = NULL;
        rc = marschner_model_create(&p, &scalar);
        if (was) setenv("MARSCHNER_ISA", saved, 1);
        else unsetenv("MARSCHNER_ISA");
        FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS, "the scalar path's model: %s",
                     marschner_result_name(rc));
        double srgb[3 * MAX_ITEMS];
        rc = marschner_eval_angles_batch(scalar, n, ti, pi_, tr, pr, srgb, NULL);
        FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS, "the scalar path gave %s",
                     marschner_result_name(rc));
        int gaussian = p.longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN;
        for (size_t k = 0; k < 3 * n; ++k) {
            double a = rgb[k], b = srgb[k];
            FUZZ_REQUIRE(gaussian ? memcmp(&a, &b, sizeof a) == 0
                                  : fabs(a - b) <= 2e-13 * fmax(fabs(a), fabs(b)),
                         "item %zu channel %zu: %.17g here, %.17g on the scalar path "
                         "(theta_i %.17g phi_i %.17g theta_r %.17g phi_r %.17g, eta %.17g, "
                         "azimuthal %d, longitudinal %d)", k / 3, k % 3, a, b, ti[k / 3],
                         pi_[k / 3], tr[k / 3], pr[k / 3], p.eta, (int)p.azimuthal,
                         (int)p.longitudinal);
        }
        marschner_model_destroy(scalar);
    }
    marschner_model_destroy(model);
    return 0;
}

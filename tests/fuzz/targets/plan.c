/* Fuzz target: a scene from bytes, its plan, and a model of parameters made by
 * the plan.
 *
 * Requires: a scene with a NaN or reversed range, a tolerance not > 0 or a
 * floor not >= 0 gives MARSCHNER_ERROR_INVALID_SCENE and leaves *plan untouched;
 * a scene drawn inside the documented ranges gives a plan; any code is one of
 * the two. A plan's model of the scene's midpoint parameters (lobes tied, as the
 * scene's ranges are) is made, evaluates finite and non-negative, and within
 * the plan's bound of the full model when S is above the floor; a model of any
 * valid parameters is made or refused with MARSCHNER_ERROR_OUTSIDE_SCENE (or
 * UNSUPPORTED_OPTION for a 1.3 option the plan cannot serve),
 * *model untouched. */
#include "../fuzz_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static marschner_range_t fuzz_range(fuzz_bytes *in, double lo, double hi, int *valid)
{
    marschner_range_t r;
    if ((fuzz_u8(in) & 7) == 0) {
        r.min = fuzz_raw_double(in);
        r.max = fuzz_raw_double(in);
        *valid = 0;
        return r;
    }
    double a = fuzz_in_range(in, lo, hi), b = fuzz_u8(in) & 1 ? a : fuzz_in_range(in, lo, hi);
    r.min = a < b ? a : b;
    r.max = a < b ? b : a;
    return r;
}

static double mid(marschner_range_t r) { return r.min + 0.5 * (r.max - r.min); }

static int broken_range(marschner_range_t r) { return !(r.min <= r.max); }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    fuzz_watch_params(NULL); /* no earlier input's parameters in a report */
    marschner_scene_t s;
    MARSCHNER_SCENE_INIT(&s);
    int valid = 1;
    s.azimuthal = fuzz_u8(&in) & 1 ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
    s.eta = fuzz_range(&in, 1.2, 3.0, &valid);
    for (int c = 0; c < 3; ++c) s.sigma_a[c] = fuzz_range(&in, 0.0, 5.0, &valid);
    s.eccentricity = fuzz_range(&in, 0.75, 1.0, &valid);
    s.alpha_r = fuzz_range(&in, -0.3, 0.3, &valid);
    s.beta_r = fuzz_range(&in, 0.02, 0.5, &valid);
    s.glint_scale = fuzz_range(&in, 0.0, 5.0, &valid);
    s.glint_width = fuzz_range(&in, 0.05, 1.0, &valid);
    s.glint_fade = fuzz_range(&in, 0.05, 1.0, &valid);
    s.glint_limit = fuzz_range(&in, 0.05, 1.0, &valid);
    s.theta_i = fuzz_range(&in, -FUZZ_HALF_PI, FUZZ_HALF_PI, &valid);
    s.theta_r = fuzz_range(&in, -FUZZ_HALF_PI, FUZZ_HALF_PI, &valid);
    s.phi = fuzz_range(&in, 0.0, FUZZ_PI, &valid);
    s.tolerance = fuzz_u8(&in) & 7 ? fuzz_log_range(&in, 1e-4, 0.5) : (valid = 0, fuzz_raw_double(&in));
    s.floor = fuzz_u8(&in) & 7 ? fuzz_log_range(&in, 1e-6, 1.0) : (valid = 0, fuzz_raw_double(&in));

    const marschner_range_t *all[] = {&s.eta, &s.sigma_a[0], &s.sigma_a[1], &s.sigma_a[2],
                                      &s.eccentricity, &s.alpha_r, &s.beta_r, &s.glint_scale,
                                      &s.glint_width, &s.glint_fade, &s.glint_limit,
                                      &s.theta_i, &s.theta_r, &s.phi};
    int broken = !(s.tolerance > 0.0) || !(s.floor >= 0.0);
    for (size_t k = 0; k < FUZZ_COUNT(all); ++k) broken |= broken_range(*all[k]);

    marschner_plan_t *plan = (marschner_plan_t *)&s; /* a sentinel: must stay */
    marschner_result_t rc = marschner_plan_create(&s, &plan);
    /* plan.h: exact mode with an ellipse (a < 1 in the range) is not bounded. */
    int unsupported = s.azimuthal == MARSCHNER_AZIMUTHAL_EXACT && s.eccentricity.min < 1.0;
    FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS || rc == MARSCHNER_ERROR_INVALID_SCENE ||
                     (rc == MARSCHNER_ERROR_UNSUPPORTED_OPTION && unsupported),
                 "plan_create gave %s", marschner_result_name(rc));
    FUZZ_REQUIRE(!(unsupported && rc == MARSCHNER_SUCCESS), "an exact elliptical scene was planned");
    if (rc == MARSCHNER_ERROR_UNSUPPORTED_OPTION) {
        FUZZ_REQUIRE(plan == (marschner_plan_t *)&s, "an error wrote *plan");
        return 0;
    }
    if (rc != MARSCHNER_SUCCESS) {
        FUZZ_REQUIRE(plan == (marschner_plan_t *)&s, "an error wrote *plan");
        FUZZ_REQUIRE(!valid, "a scene inside every range was refused");
        return 0;
    }
    FUZZ_REQUIRE(!broken, "a scene with a NaN or reversed range, or a bad tolerance, was accepted");

    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = s.azimuthal;
    p.eta = mid(s.eta);
    for (int c = 0; c < 3; ++c) p.sigma_a[c] = mid(s.sigma_a[c]);
    p.eccentricity = mid(s.eccentricity);
    p.alpha[0] = mid(s.alpha_r);
    p.beta[0] = mid(s.beta_r);
    p.glint_scale = mid(s.glint_scale);
    p.glint_width = mid(s.glint_width);
    p.glint_fade = mid(s.glint_fade);
    p.glint_limit = mid(s.glint_limit);
    marschner_params_tie_lobes(&p);
    marschner_model_t *model = (marschner_model_t *)&p;
    rc = marschner_plan_model_create(plan, &p, &model);
    if (!valid) { /* raw ranges: a midpoint may lie outside what params accept */
        if (rc != MARSCHNER_SUCCESS) {
            FUZZ_REQUIRE(model == (marschner_model_t *)&p, "an error wrote *model");
            marschner_plan_destroy(plan);
            return 0;
        }
    }
    FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS, "the scene's midpoint gave %s", marschner_result_name(rc));
    marschner_model_t *full = NULL;
    FUZZ_REQUIRE(marschner_model_create(&p, &full) == MARSCHNER_SUCCESS, "full model refused");
    marschner_plan_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    FUZZ_REQUIRE(marschner_plan_get_info(plan, &info) == MARSCHNER_SUCCESS, "plan_get_info");
    double ti = fuzz_in_range(&in, s.theta_i.min, s.theta_i.max);
    double tr = fuzz_in_range(&in, s.theta_r.min, s.theta_r.max);
    double ph = fuzz_in_range(&in, s.phi.min, s.phi.max);
    double a[3], b[3];
    FUZZ_REQUIRE(marschner_eval_angles(model, ti, 0.0, tr, ph, a, NULL) == MARSCHNER_SUCCESS &&
                 marschner_eval_angles(full, ti, 0.0, tr, ph, b, NULL) == MARSCHNER_SUCCESS,
                 "evaluation inside the scene failed");
    FUZZ_REQUIRE(fuzz_finite_nonnegative(a, 3), "the plan's model gave a non-finite or negative S");
    for (int c = 0; c < 3; ++c) {
        double scale = b[c] > s.floor ? b[c] : s.floor;
        /* The two S carry their own rounding, a few ulps of S; the bound, formed in
         * double over the scene's cells, was seen exceeded by 2.4e-9 of itself (an
         * input now in the corpus): 1e-6 of it is allowed. */
        FUZZ_REQUIRE(fabs(a[c] - b[c]) <= (info.error_bound * (1.0 + 1e-6) + 8 * DBL_EPSILON) * scale,
                     "error %.17g above the bound %.17g (channel %d)", fabs(a[c] - b[c]) / scale,
                     info.error_bound, c);
    }
    marschner_model_destroy(model);
    marschner_model_destroy(full);

    /* Any valid parameters: made, or outside the scene. */
    marschner_params_t q;
    MARSCHNER_PARAMS_INIT(&q);
    fuzz_valid_params(&in, &q);
    fuzz_watch_params(&q);
    model = (marschner_model_t *)&q;
    rc = marschner_plan_model_create(plan, &q, &model);
    FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS || rc == MARSCHNER_ERROR_OUTSIDE_SCENE ||
                     rc == MARSCHNER_ERROR_UNSUPPORTED_OPTION,
                 "valid parameters gave %s", marschner_result_name(rc));
    if (rc == MARSCHNER_SUCCESS) marschner_model_destroy(model);
    else FUZZ_REQUIRE(model == (marschner_model_t *)&q, "an error wrote *model");
    marschner_plan_destroy(plan);
    return 0;
}

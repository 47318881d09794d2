/* Fuzz target: bytes to marschner_params_t, through validation, model creation,
 * get_params and a few evaluations.
 *
 * Requires: validate and create return the code result.h documents for the
 * fields (in struct order), the same code; a failed create leaves *out alone; a
 * model gives back exactly the fields it was made from; and on success every
 * output is finite and non-negative. */
#include "../fuzz_params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    marschner_params_t p;
    FUZZ_REQUIRE(MARSCHNER_PARAMS_INIT(&p) == MARSCHNER_SUCCESS, "init with sizeof");
    uint8_t size_mode = fuzz_u8(&in);
    fuzz_any_params(&in, &p);
    if (size_mode % 8 == 1) p.size = MARSCHNER_PARAMS_SIZE_1_0;
    if (size_mode % 8 == 2) p.size = fuzz_u32(&in) % (2 * sizeof p + 16);
    if (size_mode % 8 == 3) {
        uint64_t high = fuzz_u32(&in);
        p.size = (size_t)(high << 32 | fuzz_u32(&in));
    }

    fuzz_watch_params(&p);
    int fuzzy;
    marschner_result_t want = fuzz_expected_params(&p, &fuzzy);
    marschner_result_t got = marschner_params_validate(&p);
    FUZZ_REQUIRE(got == want || (fuzzy && got != MARSCHNER_ERROR_STRUCT_SIZE &&
                                 got != MARSCHNER_ERROR_NULL_ARGUMENT),
                 "validate gave %s, result.h documents %s", marschner_result_name(got),
                 marschner_result_name(want));
    FUZZ_REQUIRE(strcmp(marschner_result_name(got), "MARSCHNER_UNKNOWN_RESULT") != 0,
                 "validate returned an undefined code %d", (int)got);

    static char sentinel_storage;
    marschner_model_t *sentinel = (marschner_model_t *)(void *)&sentinel_storage;
    marschner_model_t *model = sentinel;
    marschner_result_t created = marschner_model_create(&p, &model);
    FUZZ_REQUIRE(created == got, "create gave %s, validate %s", marschner_result_name(created),
                 marschner_result_name(got));
    if (created != MARSCHNER_SUCCESS) {
        FUZZ_REQUIRE(model == sentinel, "a failed create wrote *out");
        return 0;
    }
    FUZZ_REQUIRE(model != NULL && model != sentinel, "create succeeded without a model");

    marschner_params_t back;
    memset(&back, 0xA5, sizeof back);
    back.size = p.size;
    FUZZ_REQUIRE(marschner_model_get_params(model, &back) == MARSCHNER_SUCCESS, "get_params");
    FUZZ_REQUIRE(memcmp(&back, &p, fuzz_fields_size(p.size)) == 0,
                 "get_params differs from the fields given");

    for (int k = 0; k < 4 && fuzz_evaluation_checked(&p); ++k) {
        double ti = fuzz_in_range(&in, -FUZZ_HALF_PI, FUZZ_HALF_PI);
        double pi_ = fuzz_in_range(&in, -4.0, 4.0);
        double tr = fuzz_in_range(&in, -FUZZ_HALF_PI, FUZZ_HALF_PI);
        double pr = fuzz_in_range(&in, -4.0, 4.0);
        double rgb[3], lobes[9];
        marschner_result_t rc = marschner_eval_angles(model, ti, pi_, tr, pr, rgb, lobes);
        FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS, "eval at valid angles: %s",
                     marschner_result_name(rc));
        FUZZ_REQUIRE(fuzz_finite_nonnegative(rgb, 3) && fuzz_finite_nonnegative(lobes, 9),
                     "S = (%g, %g, %g) at theta_i %.17g phi_i %.17g theta_r %.17g phi_r %.17g",
                     rgb[0], rgb[1], rgb[2], ti, pi_, tr, pr);
    }
    marschner_model_destroy(model);
    return 0;
}

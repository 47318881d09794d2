/* Fuzz target: the batch checkers against per-item single calls. A valid model
 * from bytes, then up to 4 items of world-space vectors (any doubles, as the
 * eval-dirs target reads them, so its corpus seeds this one), repeated up to 40
 * times so that a batch passes the direction path's first block of 64, with one
 * copy's item spoiled or not; the same doubles also as angles.
 *
 * Requires: marschner_check_dirs_batch and marschner_check_angles_batch return
 * the code and index of the first item whose single-item call fails (n and
 * success when none does; n and the code when v is missing for an elliptical
 * fiber), the batch calls return that code, and a failed batch writes nothing. */
#include "../fuzz_params.h"

#define MAX_ITEMS 4
#define MAX_COPIES 40
#define MAX_N (MAX_ITEMS * MAX_COPIES)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void fuzz_vector(fuzz_bytes *in, double out[3])
{
    static const double parts[] = {0.0, -0.0, 1.0, -1.0, 1e-300, 4.9e-324, 1e300, DBL_MAX,
                                   NAN, INFINITY, 0.5, 1e-9};
    uint8_t mode = fuzz_u8(in);
    for (int k = 0; k < 3; ++k) {
        switch ((mode >> (2 * k)) & 3) {
        case 0: out[k] = fuzz_raw_double(in); break;
        case 1: out[k] = fuzz_pick(in, parts, FUZZ_COUNT(parts)); break;
        default: out[k] = fuzz_in_range(in, -1.0, 1.0); break;
        }
    }
}

static double wi[3 * MAX_N], wr[3 * MAX_N], tg[3 * MAX_N], vv[3 * MAX_N], rgb[3 * MAX_N];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    marschner_params_t p;
    marschner_model_t *model = fuzz_evaluable_model(&in, &p);
    if (!model) return 0;

    size_t items = 1 + fuzz_u8(&in) % MAX_ITEMS;
    int with_v = fuzz_u8(&in) & 1;
    for (size_t i = 0; i < items; ++i) {
        fuzz_vector(&in, wi + 3 * i);
        fuzz_vector(&in, wr + 3 * i);
        fuzz_vector(&in, tg + 3 * i);
        fuzz_vector(&in, vv + 3 * i);
    }
    size_t copies = 1 + fuzz_u8(&in) % MAX_COPIES, n = items * copies;
    for (size_t i = items; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            size_t j = 3 * (i % items) + k;
            wi[3 * i + k] = wi[j], wr[3 * i + k] = wr[j], tg[3 * i + k] = tg[j], vv[3 * i + k] = vv[j];
        }
    /* Spoil one copy's first item, or none. */
    size_t spoil = fuzz_u8(&in) % (copies + 1);
    if (spoil < copies) wi[3 * spoil * items] = NAN;
    const double *v = with_v ? vv : NULL;

    /* The independent check: single-item calls in order. */
    size_t want_index = n;
    marschner_result_t want = MARSCHNER_SUCCESS;
    for (size_t i = 0; i < n; ++i) {
        double one[3];
        marschner_result_t rc = marschner_eval_dirs(model, wi + 3 * i, wr + 3 * i, tg + 3 * i,
                                                    v ? v + 3 * i : NULL, one, NULL);
        if (rc != MARSCHNER_SUCCESS) {
            want = rc, want_index = i;
            break;
        }
    }
    /* A missing v for an elliptical fiber is no item's fault. */
    if (!with_v && p.kind == MARSCHNER_KIND_MARSCHNER && p.eccentricity < 1.0 &&
        (p.features & MARSCHNER_FEATURE_ECCENTRICITY))
        want_index = n;
    size_t index = 12345;
    marschner_result_t got = marschner_check_dirs_batch(model, n, wi, wr, tg, v, &index);
    FUZZ_REQUIRE(got == want && index == want_index, "dirs checker: %s at %zu, single calls: %s at %zu (n %zu)",
                 marschner_result_name(got), index, marschner_result_name(want), want_index, n);
    memset(rgb, 0x5A, sizeof rgb);
    marschner_result_t batch = marschner_eval_dirs_batch(model, n, wi, wr, tg, v, rgb, NULL);
    FUZZ_REQUIRE(batch == want, "dirs batch: %s, single calls: %s", marschner_result_name(batch),
                 marschner_result_name(want));
    unsigned char untouched[sizeof rgb];
    memset(untouched, 0x5A, sizeof untouched);
    if (batch != MARSCHNER_SUCCESS) FUZZ_REQUIRE(!memcmp(rgb, untouched, sizeof rgb), "a failed dirs batch wrote");

    /* The same doubles as angles: theta_i, phi_i, theta_r, phi_r from wi, wr. */
    double ti[MAX_N], pi_[MAX_N], tr[MAX_N], pr[MAX_N];
    for (size_t i = 0; i < n; ++i)
        ti[i] = wi[3 * i], pi_[i] = wi[3 * i + 1], tr[i] = wr[3 * i], pr[i] = wr[3 * i + 2];
    want = MARSCHNER_SUCCESS, want_index = n;
    for (size_t i = 0; i < n; ++i) {
        double one[3];
        marschner_result_t rc = marschner_eval_angles(model, ti[i], pi_[i], tr[i], pr[i], one, NULL);
        if (rc != MARSCHNER_SUCCESS) {
            want = rc, want_index = i;
            break;
        }
    }
    got = marschner_check_angles_batch(n, ti, pi_, tr, pr, &index);
    FUZZ_REQUIRE(got == want && index == want_index, "angles checker: %s at %zu, single calls: %s at %zu",
                 marschner_result_name(got), index, marschner_result_name(want), want_index);
    memset(rgb, 0x5A, sizeof rgb);
    batch = marschner_eval_angles_batch(model, n, ti, pi_, tr, pr, rgb, NULL);
    FUZZ_REQUIRE(batch == want, "angles batch: %s", marschner_result_name(batch));
    if (batch != MARSCHNER_SUCCESS) FUZZ_REQUIRE(!memcmp(rgb, untouched, sizeof rgb), "a failed angles batch wrote");
    marschner_model_destroy(model);
    return 0;
}

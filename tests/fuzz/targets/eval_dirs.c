/* Fuzz target: a valid model from bytes, then a batch of world-space vectors
 * (directions, tangent, optional v), any doubles.
 *
 * Requires: MARSCHNER_ERROR_INVALID_DIRECTION for a direction that is not finite
 * or zero, MARSCHNER_ERROR_INVALID_FRAME for a tangent that is, for a v that is
 * not finite, zero or parallel to the tangent, or for no v with an elliptical
 * fiber whose eccentricity feature is on (the first error in item order),
 * nothing written on error; otherwise success with every S finite and
 * non-negative. */
#include "../fuzz_params.h"

#define MAX_ITEMS 4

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

static int vector_ok(const double *x)
{
    return isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]) &&
           (x[0] != 0.0 || x[1] != 0.0 || x[2] != 0.0);
}

/* sin of the angle between a and b, computed in long double after scaling
 * each by its largest component. */
static long double sine_between(const double *a, const double *b)
{
    long double ma = fmaxl(fabsl(a[0]), fmaxl(fabsl(a[1]), fabsl(a[2])));
    long double mb = fmaxl(fabsl(b[0]), fmaxl(fabsl(b[1]), fabsl(b[2])));
    long double x[3], y[3];
    for (int k = 0; k < 3; ++k) x[k] = a[k] / ma, y[k] = b[k] / mb;
    long double c0 = x[1] * y[2] - x[2] * y[1], c1 = x[2] * y[0] - x[0] * y[2],
                c2 = x[0] * y[1] - x[1] * y[0];
    long double nx = sqrtl(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    long double ny = sqrtl(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
    return sqrtl(c0 * c0 + c1 * c1 + c2 * c2) / (nx * ny);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    marschner_params_t p;
    marschner_model_t *model = fuzz_evaluable_model(&in, &p);
    if (!model) return 0;

    size_t n = 1 + fuzz_u8(&in) % MAX_ITEMS;
    int with_v = fuzz_u8(&in) & 1;
    double wi[3 * MAX_ITEMS], wr[3 * MAX_ITEMS], t[3 * MAX_ITEMS], v[3 * MAX_ITEMS];
    for (size_t i = 0; i < n; ++i) {
        fuzz_vector(&in, wi + 3 * i);
        fuzz_vector(&in, wr + 3 * i);
        fuzz_vector(&in, t + 3 * i);
        fuzz_vector(&in, v + 3 * i);
    }

    /* Allowed results: v's test is "parallel within 1e-9 rad", so a sine between
     * 1e-10 and 1e-8 may go either way. */
    int allow_success = 1, allow_dir = 0, allow_frame = 0;
    /* v is needed for an elliptical fiber, unless the eccentricity feature is off or
     * the kind is Kajiya-Kay's. */
    int needs_v = p.kind == MARSCHNER_KIND_MARSCHNER && p.eccentricity < 1.0 &&
                  (p.features & MARSCHNER_FEATURE_ECCENTRICITY);
    if (!with_v && needs_v) {
        allow_success = 0, allow_frame = 1;
    } else {
        for (size_t i = 0; i < n && allow_success; ++i) {
            if (!vector_ok(wi + 3 * i) || !vector_ok(wr + 3 * i)) {
                allow_success = 0, allow_dir = 1;
            } else if (!vector_ok(t + 3 * i) || (with_v && !vector_ok(v + 3 * i))) {
                allow_success = 0, allow_frame = 1;
            } else if (with_v) {
                long double s = sine_between(t + 3 * i, v + 3 * i);
                if (s < 1e-10L) allow_success = 0, allow_frame = 1;
                else if (s < 1e-8L) allow_frame = 1;
            }
        }
    }

    double rgb[3 * MAX_ITEMS];
    memset(rgb, 0x5A, sizeof rgb);
    marschner_result_t rc = marschner_eval_dirs_batch(model, n, wi, wr, t, with_v ? v : NULL, rgb, NULL);
    FUZZ_REQUIRE((rc == MARSCHNER_SUCCESS && allow_success) ||
                 (rc == MARSCHNER_ERROR_INVALID_DIRECTION && allow_dir) ||
                 (rc == MARSCHNER_ERROR_INVALID_FRAME && allow_frame),
                 "got %s; allowed success %d, direction %d, frame %d", marschner_result_name(rc),
                 allow_success, allow_dir, allow_frame);
    if (rc != MARSCHNER_SUCCESS) {
        unsigned char untouched[sizeof rgb];
        memset(untouched, 0x5A, sizeof untouched);
        FUZZ_REQUIRE(memcmp(rgb, untouched, sizeof rgb) == 0, "an error wrote output");
    } else {
        for (size_t i = 0; i < n; ++i)
            FUZZ_REQUIRE(fuzz_finite_nonnegative(rgb + 3 * i, 3),
                         "S = (%g, %g, %g) for item %zu: wi (%a, %a, %a) wr (%a, %a, %a) "
                         "tangent (%a, %a, %a) v (%a, %a, %a)", rgb[3 * i], rgb[3 * i + 1],
                         rgb[3 * i + 2], i, wi[3 * i], wi[3 * i + 1], wi[3 * i + 2], wr[3 * i],
                         wr[3 * i + 1], wr[3 * i + 2], t[3 * i], t[3 * i + 1], t[3 * i + 2],
                         with_v ? v[3 * i] : 0.0, with_v ? v[3 * i + 1] : 0.0,
                         with_v ? v[3 * i + 2] : 0.0);
    }
    marschner_model_destroy(model);
    return 0;
}

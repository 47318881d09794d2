/* Fuzz target: a table of a valid circular model from bytes (small grids, so
 * that it stays fast), then a batch of angles through it.
 *
 * Requires: table_create gives success, INVALID_TABLE (counts, range,
 * tolerance, floor or max_count out of their documented ranges),
 * TABLE_UNSUPPORTED (Kajiya-Kay, or elliptical with the feature on),
 * TABLE_TOLERANCE (only when the grid is chosen) or UNSUPPORTED_OPTION, and
 * leaves *table untouched on error. The batch gives INVALID_ANGLE for a bad
 * angle, OUTSIDE_TABLE for |theta_d| outside the range, and writes nothing on
 * either; on success every S and lobe is finite and non-negative. */
#include "../fuzz_params.h"

#define MAX_ITEMS 4

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_bytes in = {data, size, 0};
    fuzz_watch_params(NULL); /* no earlier input's parameters in a report */
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    fuzz_valid_params(&in, &p);
    if (!fuzz_evaluation_checked(&p)) return 0;
    if (fuzz_u8(&in) & 3) p.eccentricity = 1.0; /* mostly tables it can make */
    marschner_model_t *model = fuzz_create_valid_model(&p);

    marschner_table_desc_t d;
    MARSCHNER_TABLE_DESC_INIT(&d);
    uint8_t mode = fuzz_u8(&in);
    d.lobes = mode & 8 ? fuzz_u32(&in) : (uint32_t)(1 + fuzz_u8(&in) % 7);
    int valid = (d.lobes & ~7u) == 0 && d.lobes != 0 && (d.lobes & p.features) == d.lobes;
    if (mode & 1) { /* a given grid */
        d.theta_d_count = fuzz_u8(&in) % 10;
        d.phi_count = fuzz_u8(&in) % 10;
        /* both 0 is the chosen grid, at the default tolerance */
        valid &= (d.theta_d_count >= 2 && d.phi_count >= 2) ||
                 (d.theta_d_count == 0 && d.phi_count == 0);
        d.max_count = 33; /* a chosen grid stays small, so the target stays fast */
    } else { /* chosen, within a small max_count */
        d.tolerance = fuzz_u8(&in) & 7 ? fuzz_log_range(&in, 0.02, 1.0) : fuzz_raw_double(&in);
        d.max_count = fuzz_u8(&in) % 34;
        valid &= d.tolerance > 0.0 && d.max_count >= 2;
    }
    if (mode & 2) {
        d.theta_d_min = fuzz_in_range(&in, 0.0, FUZZ_HALF_PI);
        d.theta_d_max = fuzz_in_range(&in, 0.0, FUZZ_HALF_PI);
        valid &= d.theta_d_min < d.theta_d_max;
    }
    if (mode & 4) {
        d.floor = fuzz_raw_double(&in);
        valid &= d.floor >= 0.0 && d.floor < 1.0;
    }
    marschner_table_t *table = (marschner_table_t *)&d; /* a sentinel: must stay */
    marschner_result_t rc = marschner_table_create(model, &d, &table);
    /* table.h: Kajiya-Kay, elliptical and (1.3) residual models are not tabulated. */
    int unsupported = p.kind == MARSCHNER_KIND_KAJIYA_KAY ||
                      (p.eccentricity < 1.0 && (p.features & MARSCHNER_FEATURE_ECCENTRICITY)) ||
                      (p.features & MARSCHNER_FEATURE_RESIDUAL);
    FUZZ_REQUIRE(rc == MARSCHNER_SUCCESS || rc == MARSCHNER_ERROR_INVALID_TABLE ||
                     rc == MARSCHNER_ERROR_TABLE_UNSUPPORTED ||
                     rc == MARSCHNER_ERROR_TABLE_TOLERANCE ||
                     rc == MARSCHNER_ERROR_UNSUPPORTED_OPTION,
                 "table_create gave %s", marschner_result_name(rc));
    if (rc != MARSCHNER_SUCCESS) {
        FUZZ_REQUIRE(table == (marschner_table_t *)&d, "an error wrote *table");
        FUZZ_REQUIRE(rc != MARSCHNER_ERROR_TABLE_TOLERANCE || d.theta_d_count == 0 ||
                         d.phi_count == 0, "a given grid gave TABLE_TOLERANCE");
        FUZZ_REQUIRE(rc != MARSCHNER_ERROR_INVALID_TABLE || !valid || unsupported,
                     "a valid desc gave INVALID_TABLE");
        FUZZ_REQUIRE(rc != MARSCHNER_ERROR_TABLE_UNSUPPORTED || unsupported,
                     "a circular Marschner model gave TABLE_UNSUPPORTED");
        marschner_model_destroy(model);
        return 0;
    }
    FUZZ_REQUIRE(valid && !unsupported, "an invalid desc or model was tabulated");

    marschner_table_info_t info;
    memset(&info, 0, sizeof info);
    info.size = sizeof info;
    FUZZ_REQUIRE(marschner_table_get_info(table, &info) == MARSCHNER_SUCCESS, "table_get_info");
    size_t n = 1 + fuzz_u8(&in) % MAX_ITEMS;
    double ti[MAX_ITEMS], pi_[MAX_ITEMS], tr[MAX_ITEMS], pr[MAX_ITEMS];
    int angles_ok = 1, inside = 1;
    for (size_t i = 0; i < n; ++i) {
        int raw = (fuzz_u8(&in) & 15) == 0;
        ti[i] = raw ? fuzz_raw_double(&in) : fuzz_in_range(&in, -FUZZ_HALF_PI, FUZZ_HALF_PI);
        tr[i] = fuzz_in_range(&in, -FUZZ_HALF_PI, FUZZ_HALF_PI);
        pi_[i] = fuzz_in_range(&in, -7.0, 7.0);
        pr[i] = fuzz_in_range(&in, -7.0, 7.0);
        angles_ok &= fabs(ti[i]) <= FUZZ_HALF_PI;
        /* the table's axis: |theta_d|, or |theta_i| with d'Eon's lobe (table.h) */
        double td = p.longitudinal == MARSCHNER_LONGITUDINAL_DEON ? fabs(ti[i])
                                                                   : fabs(tr[i] - ti[i]) / 2.0;
        /* within an ulp of the range either answer is right */
        if (fuzz_near(td, info.theta_d_min) || fuzz_near(td, info.theta_d_max)) inside = -1;
        else if (inside == 1) inside = td >= info.theta_d_min && td <= info.theta_d_max;
    }
    double rgb[3 * MAX_ITEMS], lobes[9 * MAX_ITEMS];
    memset(rgb, 0x5A, sizeof rgb);
    memset(lobes, 0x5A, sizeof lobes);
    rc = marschner_table_eval_angles_batch(table, n, ti, pi_, tr, pr, rgb, lobes);
    if (rc != MARSCHNER_SUCCESS) {
        unsigned char untouched[sizeof lobes];
        memset(untouched, 0x5A, sizeof untouched);
        FUZZ_REQUIRE(memcmp(rgb, untouched, sizeof rgb) == 0 &&
                     memcmp(lobes, untouched, sizeof lobes) == 0, "an error wrote output");
        FUZZ_REQUIRE((rc == MARSCHNER_ERROR_INVALID_ANGLE && !angles_ok) ||
                         (rc == MARSCHNER_ERROR_OUTSIDE_TABLE && inside != 1),
                     "the batch gave %s (angles ok %d, inside %d)", marschner_result_name(rc),
                     angles_ok, inside);
    } else {
        FUZZ_REQUIRE(angles_ok && inside != 0, "bad or outside angles were evaluated");
        size_t bad = 0;
        while (bad < n && fuzz_finite_nonnegative(rgb + 3 * bad, 3) &&
               fuzz_finite_nonnegative(lobes + 9 * bad, 9))
            ++bad;
        FUZZ_REQUIRE(bad == n,
                     "a table's S or lobe is negative or not finite: item %zu, S (%g, %g, %g), "
                     "TRT (%g, %g, %g) at theta_i %.17g phi_i %.17g theta_r %.17g phi_r %.17g",
                     bad, rgb[3 * bad], rgb[3 * bad + 1], rgb[3 * bad + 2], lobes[9 * bad + 6],
                     lobes[9 * bad + 7], lobes[9 * bad + 8], ti[bad], pi_[bad], tr[bad], pr[bad]);
    }
    marschner_table_destroy(table);
    marschner_model_destroy(model);
    return 0;
}

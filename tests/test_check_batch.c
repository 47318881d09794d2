/* The batch checkers (eval.h, table.h): for batches of many sizes with bad items
 * at many indices k (and a second, different bad item after k), each checker's
 * code and index equal those of an independent per-item check, the first item
 * whose single-item call (marschner_eval_angles, marschner_eval_dirs, a one-item
 * table batch) fails, and its code; the batch call itself returns that code and
 * writes nothing (also where the bad item lies past the direction path's first
 * block of 64). NULL arrays, a NULL bad_index and n = 0 have their documented
 * results. */
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define N_MAX 300
#define SENTINEL 12345.678

static double ti[N_MAX], pi_[N_MAX], tr[N_MAX], pr[N_MAX];
static double wi[3 * N_MAX], wr[3 * N_MAX], tg[3 * N_MAX], vv[3 * N_MAX];
static double out[3 * N_MAX], lobes[9 * N_MAX];

static const size_t sizes[] = {1, 2, 7, 63, 64, 65, 129, 300};

static void fill_out(void)
{
    for (size_t k = 0; k < 3 * N_MAX; ++k) out[k] = SENTINEL;
    for (size_t k = 0; k < 9 * N_MAX; ++k) lobes[k] = SENTINEL;
}

static int out_untouched(void)
{
    for (size_t k = 0; k < 3 * N_MAX; ++k)
        if (out[k] != SENTINEL) return 0;
    for (size_t k = 0; k < 9 * N_MAX; ++k)
        if (lobes[k] != SENTINEL) return 0;
    return 1;
}

/* Good angles; the table's range is the whole of [0, pi/2], so every angle pair is
 * inside it unless a test narrows it. */
static void good_angles(rng *r, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        ti[k] = rng_range(r, -1.5, 1.5), tr[k] = rng_range(r, -1.5, 1.5);
        pi_[k] = rng_range(r, -10, 10), pr[k] = rng_range(r, -10, 10);
    }
}

/* Spoils item k's angles one of five ways. */
static void bad_angle(size_t k, int how)
{
    switch (how % 5) {
    case 0: ti[k] = NAN; break;
    case 1: tr[k] = 1.6; break;
    case 2: pi_[k] = INFINITY; break;
    case 3: pr[k] = -INFINITY; break;
    default: ti[k] = -PI; break;
    }
}

/* The independent per-item check: the first item whose single call fails. */
static marschner_result_t first_bad_angles(const marschner_model_t *m, size_t n, size_t *index)
{
    for (size_t k = 0; k < n; ++k) {
        double rgb[3];
        marschner_result_t rc = marschner_eval_angles(m, ti[k], pi_[k], tr[k], pr[k], rgb, NULL);
        if (rc != MARSCHNER_SUCCESS) {
            *index = k;
            return rc;
        }
    }
    *index = n;
    return MARSCHNER_SUCCESS;
}

static void check_angles(const marschner_model_t *m)
{
    rng r = {11};
    int cases = 0;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        size_t n = sizes[s];
        for (size_t k = 0; k <= n; k += 1 + n / 9) {
            for (int how = 0; how < 5; ++how) {
                good_angles(&r, n);
                if (k < n) bad_angle(k, how);
                if (k + 3 < n) bad_angle(k + 3, how + 1); /* a later one does not count */
                size_t want_index, index = 999999;
                marschner_result_t want = first_bad_angles(m, n, &want_index);
                marschner_result_t got = marschner_check_angles_batch(n, ti, pi_, tr, pr, &index);
                CHECK(got == want && index == want_index, "angles n %zu k %zu: got %s at %zu, want %s at %zu", n,
                      k, marschner_result_name(got), index, marschner_result_name(want), want_index);
                CHECK(want == (k < n ? MARSCHNER_ERROR_INVALID_ANGLE : MARSCHNER_SUCCESS) && want_index == (k < n ? k : n),
                      "the per-item check disagrees with the spoiled item (n %zu k %zu)", n, k);
                fill_out();
                marschner_result_t batch = marschner_eval_angles_batch(m, n, ti, pi_, tr, pr, out, lobes);
                CHECK(batch == want, "angle batch n %zu k %zu: %s", n, k, marschner_result_name(batch));
                if (want != MARSCHNER_SUCCESS) CHECK(out_untouched(), "angle batch n %zu k %zu wrote", n, k);
                ++cases;
            }
        }
    }
    printf("angles: %d cases\n", cases);
    size_t index = 7;
    CHECK(marschner_check_angles_batch(0, NULL, NULL, NULL, NULL, &index) == MARSCHNER_SUCCESS && index == 0,
          "n = 0");
    CHECK(marschner_check_angles_batch(3, ti, pi_, tr, pr, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL index");
    for (int a = 0; a < 4; ++a) {
        const double *x[4] = {ti, pi_, tr, pr};
        x[a] = NULL;
        index = 7;
        CHECK(marschner_check_angles_batch(3, x[0], x[1], x[2], x[3], &index) == MARSCHNER_ERROR_NULL_ARGUMENT &&
                  index == 3,
              "NULL array %d", a);
    }
}

/* A random unit-ish vector at a random scale. */
static void random_vector(rng *r, double *x)
{
    double scale = pow(10.0, rng_range(r, -5, 5));
    for (int j = 0; j < 3; ++j) x[j] = scale * rng_range(r, -1, 1);
    x[0] += scale * 0.05; /* never all zero */
}

static void good_dirs(rng *r, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        random_vector(r, wi + 3 * k);
        random_vector(r, wr + 3 * k);
        random_vector(r, tg + 3 * k);
        double *v = vv + 3 * k, *t = tg + 3 * k;
        /* v well away from the tangent: the tangent turned by a quarter in its plane */
        v[0] = -t[1], v[1] = t[0] + t[2], v[2] = -t[0] * 0.5;
    }
}

/* Spoils item k one of seven ways: wi, wr, the tangent or v. */
static void bad_dir(size_t k, int how)
{
    double *w = wi + 3 * k, *r = wr + 3 * k, *t = tg + 3 * k, *v = vv + 3 * k;
    switch (how % 7) {
    case 0: w[0] = w[1] = w[2] = 0.0; break;
    case 1: r[1] = NAN; break;
    case 2: w[2] = INFINITY; break;
    case 3: t[0] = t[1] = t[2] = 0.0; break;
    case 4: t[1] = -INFINITY; break;
    case 5: for (int j = 0; j < 3; ++j) v[j] = -3.0 * t[j]; break; /* parallel */
    default: v[0] = NAN; break;
    }
}

static marschner_result_t first_bad_dirs(const marschner_model_t *m, size_t n, int with_v, size_t *index)
{
    for (size_t k = 0; k < n; ++k) {
        double rgb[3];
        marschner_result_t rc = marschner_eval_dirs(m, wi + 3 * k, wr + 3 * k, tg + 3 * k,
                                                    with_v ? vv + 3 * k : NULL, rgb, NULL);
        if (rc != MARSCHNER_SUCCESS) {
            *index = k;
            return rc;
        }
    }
    *index = n;
    return MARSCHNER_SUCCESS;
}

static void check_dirs(const marschner_model_t *m, int with_v)
{
    rng r = {23};
    int cases = 0, errors = 0;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        size_t n = sizes[s];
        for (size_t k = 0; k <= n; k += 1 + n / 9) {
            for (int how = 0; how < 7; ++how) {
                if (!with_v && (how == 5 || how == 6)) continue; /* no v to spoil */
                good_dirs(&r, n);
                if (k < n) bad_dir(k, how);
                if (k + 2 < n) bad_dir(k + 2, how + 3);
                size_t want_index, index = 999999;
                const double *v = with_v ? vv : NULL;
                marschner_result_t want = first_bad_dirs(m, n, with_v, &want_index);
                marschner_result_t got = marschner_check_dirs_batch(m, n, wi, wr, tg, v, &index);
                CHECK(got == want && index == want_index, "dirs n %zu k %zu how %d: got %s at %zu, want %s at %zu",
                      n, k, how, marschner_result_name(got), index, marschner_result_name(want), want_index);
                CHECK((want != MARSCHNER_SUCCESS) == (k < n) && want_index == (k < n ? k : n),
                      "the per-item check disagrees with the spoiled item (n %zu k %zu how %d)", n, k, how);
                fill_out();
                marschner_result_t batch = marschner_eval_dirs_batch(m, n, wi, wr, tg, v, out, lobes);
                CHECK(batch == want, "dirs batch n %zu k %zu: %s", n, k, marschner_result_name(batch));
                if (want != MARSCHNER_SUCCESS) CHECK(out_untouched(), "dirs batch n %zu k %zu wrote", n, k);
                errors += want != MARSCHNER_SUCCESS;
                ++cases;
            }
        }
    }
    printf("dirs (v %s): %d cases, %d with a bad item\n", with_v ? "given" : "NULL", cases, errors);
}

static void check_dirs_arguments(const marschner_model_t *round, const marschner_model_t *ellip)
{
    rng r = {5};
    good_dirs(&r, 4);
    size_t index = 7;
    CHECK(marschner_check_dirs_batch(round, 4, wi, wr, tg, vv, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL index");
    CHECK(marschner_check_dirs_batch(NULL, 4, wi, wr, tg, vv, &index) == MARSCHNER_ERROR_NULL_ARGUMENT && index == 4,
          "NULL model");
    CHECK(marschner_check_dirs_batch(round, 0, NULL, NULL, NULL, NULL, &index) == MARSCHNER_SUCCESS && index == 0,
          "n = 0");
    index = 7;
    CHECK(marschner_check_dirs_batch(round, 4, NULL, wr, tg, vv, &index) == MARSCHNER_ERROR_NULL_ARGUMENT && index == 4,
          "NULL wi");
    CHECK(marschner_check_dirs_batch(round, 4, wi, NULL, tg, vv, &index) == MARSCHNER_ERROR_NULL_ARGUMENT && index == 4,
          "NULL wr");
    CHECK(marschner_check_dirs_batch(round, 4, wi, wr, NULL, vv, &index) == MARSCHNER_ERROR_NULL_ARGUMENT && index == 4,
          "NULL tangent");
    CHECK(marschner_check_dirs_batch(round, 4, wi, wr, tg, NULL, &index) == MARSCHNER_SUCCESS && index == 4,
          "v NULL, circular");
    index = 7;
    CHECK(marschner_check_dirs_batch(ellip, 4, wi, wr, tg, NULL, &index) == MARSCHNER_ERROR_INVALID_FRAME && index == 4,
          "v NULL, elliptical: no item at fault");
}

static void check_table(const marschner_model_t *m)
{
    marschner_table_desc_t desc;
    marschner_table_desc_init(&desc, sizeof desc);
    desc.theta_d_min = 0.2, desc.theta_d_max = 0.9; /* a range that items can leave */
    desc.tolerance = 1e-2;
    marschner_table_t *t = NULL;
    CHECK(marschner_table_create(m, &desc, &t) == MARSCHNER_SUCCESS, "table");
    if (!t) return;
    rng r = {31};
    int cases = 0, outside = 0, invalid = 0;
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; ++s) {
        size_t n = sizes[s];
        for (size_t k = 0; k <= n; k += 1 + n / 9) {
            for (int how = 0; how < 6; ++how) {
                /* items inside the range: theta_d = (tr - ti) / 2 in [0.3, 0.8] */
                for (size_t j = 0; j < n; ++j) {
                    double td = rng_range(&r, 0.3, 0.8) * (rng_uniform(&r) < 0.5 ? -1 : 1);
                    double th = rng_range(&r, -0.5, 0.5);
                    ti[j] = th - td, tr[j] = th + td;
                    pi_[j] = rng_range(&r, -4, 4), pr[j] = rng_range(&r, -4, 4);
                }
                if (k < n) {
                    if (how == 5) ti[k] = 0.0, tr[k] = 0.1; /* |theta_d| 0.05 < 0.2 */
                    else bad_angle(k, how);
                }
                if (k + 1 < n) ti[k + 1] = 0.0, tr[k + 1] = 2.0 * 0.95; /* outside, later */
                size_t want_index = n, index = 999999;
                marschner_result_t want = MARSCHNER_SUCCESS;
                for (size_t j = 0; j < n; ++j) {
                    double rgb[3];
                    marschner_result_t rc = marschner_table_eval_angles_batch(t, 1, ti + j, pi_ + j, tr + j, pr + j, rgb, NULL);
                    if (rc != MARSCHNER_SUCCESS) {
                        want = rc, want_index = j;
                        break;
                    }
                }
                marschner_result_t got = marschner_table_check_angles_batch(t, n, ti, pi_, tr, pr, &index);
                CHECK(got == want && index == want_index, "table n %zu k %zu how %d: got %s at %zu, want %s at %zu",
                      n, k, how, marschner_result_name(got), index, marschner_result_name(want), want_index);
                fill_out();
                marschner_result_t batch = marschner_table_eval_angles_batch(t, n, ti, pi_, tr, pr, out, lobes);
                CHECK(batch == want, "table batch n %zu k %zu: %s", n, k, marschner_result_name(batch));
                if (want != MARSCHNER_SUCCESS) CHECK(out_untouched(), "table batch n %zu k %zu wrote", n, k);
                outside += want == MARSCHNER_ERROR_OUTSIDE_TABLE;
                invalid += want == MARSCHNER_ERROR_INVALID_ANGLE;
                ++cases;
            }
        }
    }
    printf("table: %d cases, %d outside the range, %d bad angles\n", cases, outside, invalid);
    CHECK(outside > 0 && invalid > 0, "both kinds of bad item seen");
    size_t index = 7;
    CHECK(marschner_table_check_angles_batch(t, 2, ti, pi_, tr, pr, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT,
          "table NULL index");
    CHECK(marschner_table_check_angles_batch(NULL, 2, ti, pi_, tr, pr, &index) == MARSCHNER_ERROR_NULL_ARGUMENT &&
              index == 2,
          "NULL table");
    CHECK(marschner_table_check_angles_batch(t, 2, ti, NULL, tr, pr, &index) == MARSCHNER_ERROR_NULL_ARGUMENT &&
              index == 2,
          "table NULL phi_i");
    CHECK(marschner_table_check_angles_batch(t, 0, NULL, NULL, NULL, NULL, &index) == MARSCHNER_SUCCESS && index == 0,
          "table n = 0");
    marschner_table_destroy(t);
}

int main(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *round = NULL, *ellip = NULL;
    CHECK(marschner_model_create(&p, &round) == MARSCHNER_SUCCESS, "round model");
    p.eccentricity = 0.85;
    CHECK(marschner_model_create(&p, &ellip) == MARSCHNER_SUCCESS, "elliptical model");
    check_angles(round);
    check_dirs(round, 1);
    check_dirs(round, 0);
    check_dirs(ellip, 1);
    check_dirs_arguments(round, ellip);
    check_table(round);
    marschner_model_destroy(round);
    marschner_model_destroy(ellip);
    return check_finish("test_check_batch");
}

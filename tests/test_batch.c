#define _POSIX_C_SOURCE 200112L /* setenv */
/* The single-item calls equal the batch calls bit for bit, on the dispatched path
 * and on the scalar one; lobes add up to S exactly; evaluation from vectors agrees with evaluation from the angles they
 * were built from, for any frame, scale and v NULL on a circular fiber. */
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define N 4096

static double ti[N], pi_[N], tr[N], pr[N], rgb[3 * N], lob[9 * N], rgb2[3 * N];

/* A direction at (theta, phi) in the frame (u, v, w). */
static void direction(const double *u, const double *v, const double *w, double theta, double phi,
                      double scale, double *out)
{
    for (int k = 0; k < 3; ++k)
        out[k] = scale * (sin(theta) * u[k] + cos(theta) * (cos(phi) * v[k] + sin(phi) * w[k]));
}

static void random_frame(rng *r, double *u, double *v, double *w)
{
    /* A random rotation from two random unit vectors, Gram-Schmidt. */
    double a[3], b[3];
    for (int k = 0; k < 3; ++k) a[k] = rng_range(r, -1, 1), b[k] = rng_range(r, -1, 1);
    double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int k = 0; k < 3; ++k) u[k] = a[k] / la;
    double d = b[0] * u[0] + b[1] * u[1] + b[2] * u[2];
    for (int k = 0; k < 3; ++k) b[k] -= d * u[k];
    double lb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (int k = 0; k < 3; ++k) v[k] = b[k] / lb;
    w[0] = u[1] * v[2] - u[2] * v[1];
    w[1] = u[2] * v[0] - u[0] * v[2];
    w[2] = u[0] * v[1] - u[1] * v[0];
}

static void check_mode(int32_t azimuthal)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = azimuthal;
    p.eccentricity = 0.9;
    marschner_model_t *ellip = NULL, *round = NULL;
    marschner_model_create(&p, &ellip);
    p.eccentricity = 1.0;
    marschner_model_create(&p, &round);

    rng r = {7};
    for (int k = 0; k < N; ++k) {
        ti[k] = rng_range(&r, -PI / 2, PI / 2);
        tr[k] = rng_range(&r, -PI / 2, PI / 2);
        pi_[k] = rng_range(&r, -PI, PI);
        pr[k] = rng_range(&r, -3 * PI, 3 * PI);
    }
    const marschner_model_t *models[2] = {round, ellip};
    for (int e = 0; e < 2; ++e) {
        const marschner_model_t *m = models[e];
        CHECK(marschner_eval_angles_batch(m, N, ti, pi_, tr, pr, rgb, lob) == MARSCHNER_SUCCESS, "batch");
        CHECK(marschner_eval_angles_batch(m, N, ti, pi_, tr, pr, rgb2, NULL) == MARSCHNER_SUCCESS, "batch");
        CHECK(!memcmp(rgb, rgb2, sizeof rgb), "asking for lobes changed S");
        int same = 1, sums = 1;
        for (int k = 0; k < N; ++k) {
            double one[3], lone[9];
            marschner_eval_angles(m, ti[k], pi_[k], tr[k], pr[k], one, lone);
            same &= !memcmp(one, rgb + 3 * k, sizeof one) && !memcmp(lone, lob + 9 * k, sizeof lone);
            for (int c = 0; c < 3; ++c)
                sums &= (lob[9 * k + c] + lob[9 * k + 3 + c]) + lob[9 * k + 6 + c] == rgb[3 * k + c];
        }
        CHECK(same, "single and batch differ (model %d)", e);
        CHECK(sums, "lobes do not add up to S (model %d)", e);

        /* Vectors in random frames, at random scales, against the angles. */
        double worst = 0;
        for (int k = 0; k < N; ++k) {
            if (fabs(ti[k]) > 1.55 || fabs(tr[k]) > 1.55) continue; /* phi ill-defined near the axis */
            double u[3], v[3], w[3], wi[3], wr[3], tan_[3];
            random_frame(&r, u, v, w);
            double scale = pow(10.0, rng_range(&r, -300, 300));
            direction(u, v, w, ti[k], pi_[k], scale, wi);
            direction(u, v, w, tr[k], pr[k], 1.0 / scale, wr);
            for (int j = 0; j < 3; ++j) tan_[j] = u[j] * 3.5;
            /* v need not be unit nor perpendicular: add some u. */
            double vv[3] = {2 * v[0] + 0.3 * u[0], 2 * v[1] + 0.3 * u[1], 2 * v[2] + 0.3 * u[2]};
            double one[3];
            CHECK(marschner_eval_dirs(m, wi, wr, tan_, vv, one, NULL) == MARSCHNER_SUCCESS, "dirs");
            for (int c = 0; c < 3; ++c) {
                double ref = rgb[3 * k + c];
                double err = fabs(one[c] - ref) / fmax(ref, 1e-300);
                if (ref > 1e-200) worst = fmax(worst, err);
            }
            if (e == 0) {
                double none[3];
                marschner_eval_dirs(m, wi, wr, tan_, NULL, none, NULL);
                CHECK(close_rel(none[0], one[0], 1e-9), "v NULL changes a circular fiber: %g %g", none[0], one[0]);
            }
        }
        printf("model %d: dirs vs angles worst relative difference %.3g\n", e, worst);
        /* Angles round-tripped through vectors carry ~1e-16 rad of error; S's
         * sharpest features (glint tails, beta 3.75 deg) amplify that ~1e5-fold.
         * The traced ellipse (exact mode) adds its own relative noise near 1e-10
         * (docs/model.md, "Elliptical fibers"). */
        double limit = e == 1 && azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? 1e-8 : 1e-10;
        CHECK(worst < limit, "dirs and angles differ by %.3g", worst); /* seen: 5.4e-13; 1.3e-10 */
    }
    /* The dirs batch equals its single calls bit for bit too. */
    double wi[3 * 64], wr[3 * 64], t[3 * 64], v[3 * 64], b[3 * 64];
    for (int k = 0; k < 3 * 64; ++k)
        wi[k] = rng_range(&r, -1, 1), wr[k] = rng_range(&r, -1, 1), t[k] = rng_range(&r, -1, 1),
        v[k] = rng_range(&r, -1, 1);
    CHECK(marschner_eval_dirs_batch(ellip, 64, wi, wr, t, v, b, NULL) == MARSCHNER_SUCCESS, "dirs batch");
    int same = 1;
    for (int k = 0; k < 64; ++k) {
        double one[3];
        marschner_eval_dirs(ellip, wi + 3 * k, wr + 3 * k, t + 3 * k, v + 3 * k, one, NULL);
        same &= !memcmp(one, b + 3 * k, sizeof one);
    }
    CHECK(same, "dirs single and batch differ");
    marschner_model_destroy(round);
    marschner_model_destroy(ellip);
}

int main(void)
{
    /* The dispatched path (vector kernels where the CPU has them), then the scalar
     * one: models read MARSCHNER_ISA when they are made. */
    check_mode(MARSCHNER_AZIMUTHAL_CUBIC);
    check_mode(MARSCHNER_AZIMUTHAL_EXACT);
    setenv("MARSCHNER_ISA", "scalar", 1);
    check_mode(MARSCHNER_AZIMUTHAL_CUBIC);
    check_mode(MARSCHNER_AZIMUTHAL_EXACT);
    return check_finish("test_batch");
}

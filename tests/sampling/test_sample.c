/* The sampler's contract (sample.h), checked against independent computations:
 *   - pdf integrates to 1 over the sphere (sphere_quadrature.h) for random fibers;
 *   - the mean weight equals the quadrature of S' cos theta_i (S' = S / 2, from
 *     marschner_eval_angles) within 3 standard errors, per channel;
 *   - the pdf a sample writes is marschner_pdf_angles' bit for bit, and the weight
 *     is S' cos theta_i / pdf from marschner_eval_angles;
 *   - weights and pdfs are finite and > 0 everywhere, theta_r = +-fl(pi/2) included;
 *   - vectors agree with angles; batch and single calls agree bit for bit;
 *   - bad input is refused with its code and nothing written;
 *   - the three-uniform calls (since 1.4): their pdf is the pdf calls' bit for bit,
 *     their mean weight the quadrature's, and with no glints their draw is the
 *     four-uniform draw's bit for bit (test_sample_chi2 fits their histogram).
 * It also prints the weight's coefficient of variation against uniform sphere
 * sampling (docs/sampling.md) and checks importance sampling is the better.
 *
 * The full form (`--full`, .ci/run) draws 200 000 a setup for each mean weight
 * (four and three uniforms) and 400 at each theta_r for the consistency checks;
 * the default 50 000 and 100 (16, every pair of edge values, for the exact
 * ellipse, which has 40 in full). The mean weight's bound is 3 of its own standard
 * errors, which grow as 1/sqrt(draws), so the test keeps its false-alarm rate and
 * only sees a bias twice as large; the consistency checks are exact (bits, 1e-15)
 * on every item either way. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"
#include "../rng.h"
#include "setups.h"
#include "sphere_quadrature.h"

#define PI 3.14159265358979323846
#define HALF_PI 1.5707963267948966
#define SENTINEL -12345.0

static int full_form = 0; /* --full */

typedef struct pair_context {
    const marschner_model_t *m;
    double theta_r, phi_r;
    int channel; /* S' cos theta_i of this channel; -1: the pdf */
} pair_context;

/* Where no lobe's draw lands the pdf is exactly the defensive uniform share's
 * 2^-12 / (4 pi) (proposal.c): TT leaves a circular fiber only at
 * |phi| >= 2 asin(1/eta') (exact map, theta_d 0), so not backwards. */
static void check_zero_outside(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.features = MARSCHNER_FEATURE_TT;
    p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    marschner_model_t *m = NULL;
    marschner_model_create(&p, &m);
    double edge = 2.0 * asin(1.0 / 1.55), pdf = -1.0, rgb[3];
    for (int k = 0; k < 50; ++k) {
        double phi = (edge - 0.05) * (2.0 * k / 49.0 - 1.0); /* relative azimuth inside */
        marschner_pdf_angles(m, 0.0, -phi, 0.0, 0.0, &pdf);
        marschner_eval_angles(m, 0.0, -phi, 0.0, 0.0, rgb, NULL);
        CHECK(pdf == 0x1p-12 / (4.0 * PI) && rgb[1] == 0.0, "TT only at phi %g: pdf %g, S %g",
              phi, pdf, rgb[1]);
    }
    marschner_pdf_angles(m, 0.0, -3.0, 0.0, 0.0, &pdf);
    CHECK(pdf > 1e-3, "TT only at phi 3: pdf %g", pdf);
    marschner_model_destroy(m);
}

static double pair_function(double theta, double phi, void *context)
{
    const pair_context *c = context;
    if (c->channel < 0) {
        double p;
        marschner_pdf_angles(c->m, theta, phi, c->theta_r, c->phi_r, &p);
        return p;
    }
    double rgb[3];
    marschner_eval_angles(c->m, theta, phi, c->theta_r, c->phi_r, rgb, NULL);
    return 0.5 * rgb[c->channel] * cos(theta);
}

static marschner_model_t *random_model(rng *r)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = rng_range(r, 1.3, 2.2);
    p.azimuthal = rng_uniform(r) < 0.5 ? MARSCHNER_AZIMUTHAL_CUBIC : MARSCHNER_AZIMUTHAL_EXACT;
    p.longitudinal = rng_uniform(r) < 0.5 ? MARSCHNER_LONGITUDINAL_GAUSSIAN
                                          : MARSCHNER_LONGITUDINAL_DEON;
    p.glint_mode = rng_uniform(r) < 0.5 ? MARSCHNER_GLINT_SCALE : MARSCHNER_GLINT_CONSERVE;
    p.features = (uint32_t)(1 + (int)(rng_uniform(r) * 63.0)); /* any non-empty subset */
    p.eccentricity = rng_uniform(r) < 0.3 ? rng_range(r, 0.8, 1.0) : 1.0;
    p.alpha[0] = rng_range(r, -10.0, 0.0) * DEG;
    p.beta[0] = rng_range(r, 2.0, 20.0) * DEG;
    marschner_params_tie_lobes(&p);
    for (int c = 0; c < 3; ++c) p.sigma_a[c] = rng_range(r, 0.0, 2.0);
    if (p.eccentricity < 1.0 && p.azimuthal == MARSCHNER_AZIMUTHAL_EXACT)
        p.azimuthal = MARSCHNER_AZIMUTHAL_CUBIC; /* the traced ellipse is 22 us an eval */
    marschner_model_t *m = NULL;
    if (marschner_model_create(&p, &m) != MARSCHNER_SUCCESS) return NULL;
    return m;
}

static void check_pdf_normalised(void)
{
    rng r = {42};
    double worst = 0.0;
    for (int k = 0; k < 12; ++k) {
        marschner_model_t *m = random_model(&r);
        CHECK(m != NULL, "random model %d", k);
        if (!m) continue;
        pair_context c = {m, rng_range(&r, -1.5, 1.5), rng_range(&r, -PI, PI), -1};
        double mass = sphere_integrate(pair_function, &c, 24, 32, 1e-8);
        CHECK(fabs(mass - 1.0) < 1e-3, "random fiber %d, theta_r %g: pdf integrates to %.8f", k,
              c.theta_r, mass);
        worst = fmax(worst, fabs(mass - 1.0));
        marschner_model_destroy(m);
    }
    printf("pdf over the sphere, 12 random fibers: |integral - 1| <= %.2e\n", worst);
}

/* Mean and standard error of each channel's weight over `draws` samples, and the
 * same for uniform sphere sampling (weight S' cos theta_i 4 pi). */
typedef struct estimate {
    double mean[3], se[3], cv[3];
} estimate;

static void finish(estimate *e, const double sum[3], const double sum2[3], int n)
{
    for (int c = 0; c < 3; ++c) {
        double mean = sum[c] / n, var = fmax(0.0, sum2[c] / n - mean * mean);
        e->mean[c] = mean;
        e->se[c] = sqrt(var / n);
        e->cv[c] = mean > 0.0 ? sqrt(var) / mean : 0.0;
    }
}

static void estimate_importance(const marschner_model_t *m, double theta_r, double phi_r,
                                int draws, rng *r, estimate *e)
{
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (int k = 0; k < draws; ++k) {
        double u[4] = {rng_uniform(r), rng_uniform(r), rng_uniform(r), rng_uniform(r)};
        double ti, pi_, pdf, w[3];
        marschner_sample_angles(m, theta_r, phi_r, u, &ti, &pi_, &pdf, w);
        for (int c = 0; c < 3; ++c) sum[c] += w[c], sum2[c] += w[c] * w[c];
    }
    finish(e, sum, sum2, draws);
}

static void estimate_uniform(const marschner_model_t *m, double theta_r, double phi_r,
                             int draws, rng *r, estimate *e)
{
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    for (int k = 0; k < draws; ++k) {
        double ti = asin(2.0 * rng_uniform(r) - 1.0), pi_ = PI * (2.0 * rng_uniform(r) - 1.0);
        double rgb[3];
        marschner_eval_angles(m, ti, pi_, theta_r, phi_r, rgb, NULL);
        for (int c = 0; c < 3; ++c) {
            double w = 0.5 * rgb[c] * cos(ti) * 4.0 * PI;
            sum[c] += w, sum2[c] += w * w;
        }
    }
    finish(e, sum, sum2, draws);
}

static void check_unbiased_and_efficiency(void)
{
    printf("\n%-28s %7s %12s %12s %8s %9s %9s\n", "setup", "theta_r", "mean weight G",
           "quadrature", "z", "CV", "CV unif.");
    rng r = {7};
    for (int i = 0; i < SAMPLING_SETUP_COUNT; ++i) {
        const sampling_setup *s = &sampling_setups[i];
        if (s->slow) continue;
        marschner_model_t *m = sampling_model(s);
        double theta_r = s->theta_r_deg * DEG, phi_r = 0.3;
        estimate imp, uni;
        int draws = full_form ? 200000 : 50000;
        estimate_importance(m, theta_r, phi_r, draws, &r, &imp);
        estimate_uniform(m, theta_r, phi_r, draws, &r, &uni);
        double zmax = 0.0;
        for (int c = 0; c < 3; ++c) {
            pair_context ctx = {m, theta_r, phi_r, c};
            double q = sphere_integrate(pair_function, &ctx, 48, 32, 1e-9);
            double z = (imp.mean[c] - q) / fmax(imp.se[c], 1e-300);
            CHECK(fabs(z) < 3.0 || fabs(imp.mean[c] - q) <= 1e-6 * fabs(q),
                  "%s channel %d: mean weight %.8g, quadrature %.8g (z = %.2f)", s->name, c,
                  imp.mean[c], q, z);
            if (fabs(z) > fabs(zmax)) zmax = z;
            if (c == 1)
                printf("%-28s %7.1f %12.6g %12.6g %8.2f %9.3f %9.3f\n", s->name, s->theta_r_deg,
                       imp.mean[c], q, zmax, imp.cv[c], uni.cv[c]);
        }
        /* Importance sampling must beat uniform sampling clearly on a hair fiber (the
         * Kajiya-Kay kind draws cosine-weighted, about as good as uniform). */
        if (s->kind == MARSCHNER_KIND_MARSCHNER && imp.mean[1] > 0.0)
            CHECK(imp.cv[1] < 0.75 * uni.cv[1], "%s: CV %.3f against uniform %.3f", s->name,
                  imp.cv[1], uni.cv[1]);
        marschner_model_destroy(m);
    }
}

static void check_finite_and_consistent(void)
{
    static const double thetas[] = {-HALF_PI, -HALF_PI + 1e-9, -1.2, -0.3, 0.0, 1e-300, 0.7,
                                    HALF_PI - 1e-12, HALF_PI};
    static const double edges[] = {0.0, 1e-300, 0.5, 1.0 - DBL_EPSILON / 2.0};
    rng r = {99};
    int items = 0;
    double worst_dirs = 0.0, worst_weight = 0.0;
    for (int i = 0; i < SAMPLING_SETUP_COUNT; ++i) {
        const sampling_setup *s = &sampling_setups[i];
        marschner_model_t *m = sampling_model(s);
        int per = s->slow ? (full_form ? 40 : 16) : (full_form ? 400 : 100); /* >= the 16 edges */
        for (size_t t = 0; t < sizeof thetas / sizeof thetas[0]; ++t) {
            for (int k = 0; k < per; ++k) {
                double u[4];
                /* The first 16 take every pair of edge values, the rest are random. */
                for (int j = 0; j < 4; ++j)
                    u[j] = k < 16 ? edges[(k >> (j % 2 ? 2 : 0)) & 3] : rng_uniform(&r);
                double tr = thetas[t], pr = k % 3 == 0 ? 1e6 : rng_range(&r, -PI, PI);
                double ti = SENTINEL, pi_ = SENTINEL, pdf = SENTINEL, w[3];
                marschner_result_t res = marschner_sample_angles(m, tr, pr, u, &ti, &pi_, &pdf, w);
                ++items;
                CHECK(res == MARSCHNER_SUCCESS, "%s: sample returned %d", s->name, res);
                CHECK(fabs(ti) <= HALF_PI && pi_ > -PI && pi_ <= PI,
                      "%s: drawn angles %.17g %.17g", s->name, ti, pi_);
                CHECK(isfinite(pdf) && pdf > 0.0, "%s: pdf %g at theta_r %.17g u %g %g %g %g",
                      s->name, pdf, tr, u[0], u[1], u[2], u[3]);
                for (int c = 0; c < 3; ++c)
                    CHECK(isfinite(w[c]) && w[c] >= 0.0, "%s: weight %g at theta_r %.17g",
                          s->name, w[c], tr);
                double again = SENTINEL, rgb[3];
                marschner_pdf_angles(m, ti, pi_, tr, pr, &again);
                CHECK(memcmp(&again, &pdf, sizeof pdf) == 0,
                      "%s: pdf %.17g from sample, %.17g from pdf", s->name, pdf, again);
                marschner_eval_angles(m, ti, pi_, tr, pr, rgb, NULL);
                for (int c = 0; c < 3; ++c) {
                    double expect = 0.5 * rgb[c] * cos(ti) / pdf;
                    double rel = fabs(w[c] - expect) / fmax(fabs(expect), 1e-300);
                    if (expect != 0.0) worst_weight = fmax(worst_weight, rel);
                    CHECK(rel <= 1e-15 || w[c] == expect, "%s: weight %.17g, S' cos / pdf %.17g",
                          s->name, w[c], expect);
                }
                /* The same draw from vectors in a tilted frame. */
                double tangent[3] = {0.3, -0.5, 0.8}, v[3] = {0.9, 0.1, -0.3};
                double uu[3], vv[3], ww[3], wr[3], wi[3], pdf_d, w_d[3], pdf_back;
                double lt = sqrt(0.09 + 0.25 + 0.64);
                for (int j = 0; j < 3; ++j) uu[j] = tangent[j] / lt;
                double along = v[0] * uu[0] + v[1] * uu[1] + v[2] * uu[2], lv = 0.0;
                for (int j = 0; j < 3; ++j) vv[j] = v[j] - along * uu[j], lv += vv[j] * vv[j];
                for (int j = 0; j < 3; ++j) vv[j] /= sqrt(lv);
                ww[0] = uu[1] * vv[2] - uu[2] * vv[1];
                ww[1] = uu[2] * vv[0] - uu[0] * vv[2];
                ww[2] = uu[0] * vv[1] - uu[1] * vv[0];
                for (int j = 0; j < 3; ++j)
                    wr[j] = sin(tr) * uu[j] + cos(tr) * (cos(pr) * vv[j] + sin(pr) * ww[j]);
                res = marschner_sample_dirs(m, wr, tangent, v, u, wi, &pdf_d, w_d);
                CHECK(res == MARSCHNER_SUCCESS, "%s: sample_dirs returned %d", s->name, res);
                marschner_pdf_dirs(m, wi, wr, tangent, v, &pdf_back);
                /* sample_dirs takes its pdf and S at the angles the pdf and eval calls
                 * find for the wi it returns: the same bits, the axis included. */
                CHECK(memcmp(&pdf_back, &pdf_d, sizeof pdf_d) == 0,
                      "%s: pdf_dirs %.17g against the sample's %.17g (theta_i %.17g theta_r "
                      "%.17g phi_r %.17g)", s->name, pdf_back, pdf_d, ti, tr, pr);
                /* cos theta_i as the length of wi across the fiber, accurate near the axis */
                double s_d[3], sin_i = 0.0, across[3];
                marschner_eval_dirs(m, wi, wr, tangent, v, s_d, NULL);
                for (int j = 0; j < 3; ++j) sin_i += wi[j] * uu[j];
                for (int j = 0; j < 3; ++j) across[j] = wi[j] - sin_i * uu[j];
                double cos_i = sqrt(across[0] * across[0] + across[1] * across[1] +
                                    across[2] * across[2]);
                for (int c = 0; c < 3; ++c) {
                    double expect = 0.5 * s_d[c] * cos_i / pdf_d;
                    double rel = fabs(w_d[c] - expect) / fmax(fabs(expect), 1e-300);
                    if (fabs(ti) < HALF_PI - 1e-4) worst_dirs = fmax(worst_dirs, rel);
                    CHECK(rel < 1e-12 || fabs(ti) >= HALF_PI - 1e-4 || w_d[c] == expect,
                          "%s: weight from vectors %.17g, eval_dirs' S' cos / pdf %.17g", s->name,
                          w_d[c], expect);
                }
                double norm = sqrt(wi[0] * wi[0] + wi[1] * wi[1] + wi[2] * wi[2]);
                CHECK(fabs(norm - 1.0) < 1e-14, "%s: |wi| = %.17g", s->name, norm);
            }
        }
        marschner_model_destroy(m);
    }
    printf("\n%d draws: weights finite, pdf > 0, sample's pdf = pdf() bit for bit, from angles "
           "and from vectors; weight within %.1e of S' cos / pdf (angles), %.1e (vectors, "
           "cos theta_i from the tangent)\n",
           items, worst_weight, worst_dirs);
}

/* A batch (the vector kernels where the model has them: S, and since 1.4 the
 * azimuths the pdf takes) against single items (the scalar path where the kernel
 * gives its bits, simd_select), every setup but the slow exact ellipse. */
static void check_batch_equals_single(void)
{
    enum { N = 37 };
    for (int i = 0; i < SAMPLING_SETUP_COUNT; ++i) {
        const sampling_setup *s = &sampling_setups[i];
        if (s->slow) continue;
        marschner_model_t *m = sampling_model(s);
        rng r = {5 + (uint64_t)i};
        double tr[N], pr[N], u[4 * N], ti[N], pi_[N], pdf[N], w[3 * N], pdf2[N];
        for (int k = 0; k < N; ++k)
            tr[k] = rng_range(&r, -HALF_PI, HALF_PI), pr[k] = rng_range(&r, -9, 9);
        for (int k = 0; k < 4 * N; ++k) u[k] = rng_uniform(&r);
        CHECK(marschner_sample_angles_batch(m, N, tr, pr, u, ti, pi_, pdf, w) ==
                  MARSCHNER_SUCCESS, "%s: batch sample", s->name);
        CHECK(marschner_pdf_angles_batch(m, N, ti, pi_, tr, pr, pdf2) == MARSCHNER_SUCCESS,
              "%s: batch pdf", s->name);
        for (int k = 0; k < N; ++k) {
            double a, b, p, q, x[3];
            marschner_sample_angles(m, tr[k], pr[k], u + 4 * k, &a, &b, &p, x);
            marschner_pdf_angles(m, ti[k], pi_[k], tr[k], pr[k], &q);
            CHECK(memcmp(&a, ti + k, 8) == 0 && memcmp(&b, pi_ + k, 8) == 0 &&
                      memcmp(&p, pdf + k, 8) == 0 && memcmp(x, w + 3 * k, 24) == 0,
                  "%s item %d: single sample differs from the batch", s->name, k);
            CHECK(memcmp(&q, pdf2 + k, 8) == 0 && memcmp(&q, pdf + k, 8) == 0,
                  "%s item %d: pdf %.17g, batch %.17g, sample %.17g", s->name, k, q, pdf2[k],
                  pdf[k]);
        }
        marschner_model_destroy(m);
    }
}

/* Every output still holds SENTINEL. */
static int untouched(const double *x, int n)
{
    for (int k = 0; k < n; ++k)
        if (x[k] != SENTINEL) return 0;
    return 1;
}

static void fill(double *x, int n)
{
    for (int k = 0; k < n; ++k) x[k] = SENTINEL;
}

static void check_bad_input(void)
{
    marschner_model_t *m = sampling_model(&sampling_setups[0]);
    marschner_model_t *ellipse = sampling_model(&sampling_setups[8]);
    double tr[2] = {0.1, 0.2}, pr[2] = {0.3, 0.4}, u[8] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
    double out[12];
#define OUTS out, out + 2, out + 4, out + 6
    fill(out, 12);
    CHECK(marschner_sample_angles_batch(NULL, 2, tr, pr, u, OUTS) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL model");
    CHECK(marschner_sample_angles_batch(m, 2, NULL, pr, u, OUTS) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL theta_r");
    CHECK(marschner_sample_angles_batch(m, 2, tr, pr, NULL, OUTS) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL u");
    CHECK(marschner_sample_angles_batch(m, 2, tr, pr, u, out, out + 2, out + 4, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL weight");
    CHECK(marschner_sample_angles_batch(m, 0, NULL, NULL, NULL, NULL, NULL, NULL, NULL) == MARSCHNER_SUCCESS, "n = 0");
    CHECK(untouched(out, 12), "NULL arguments wrote outputs");
    static const double bad_theta[] = {NAN, INFINITY, -INFINITY, 1.5707963267948968, -2.0};
    for (size_t k = 0; k < sizeof bad_theta / sizeof bad_theta[0]; ++k) {
        double t2[2] = {0.1, bad_theta[k]};
        CHECK(marschner_sample_angles_batch(m, 2, t2, pr, u, OUTS) == MARSCHNER_ERROR_INVALID_ANGLE,
              "theta_r %g", bad_theta[k]);
        double p2[2] = {0.1, bad_theta[k] == -2.0 ? NAN : bad_theta[k]};
        if (isfinite(p2[1])) continue;
        CHECK(marschner_sample_angles_batch(m, 2, tr, p2, u, OUTS) == MARSCHNER_ERROR_INVALID_ANGLE,
              "phi_r %g", p2[1]);
    }
    static const double bad_u[] = {NAN, -0.0 - 1e-300, 1.0, 1.5, INFINITY, -INFINITY};
    for (size_t k = 0; k < sizeof bad_u / sizeof bad_u[0]; ++k)
        for (int j = 0; j < 8; ++j) {
            double u2[8];
            memcpy(u2, u, sizeof u2);
            u2[j] = bad_u[k];
            CHECK(marschner_sample_angles_batch(m, 2, tr, pr, u2, OUTS) == MARSCHNER_ERROR_INVALID_UNIFORM,
                  "u[%d] = %g", j, bad_u[k]);
            double wr[6] = {1, 0, 0, 0, 1, 0}, tg[6] = {0, 0, 1, 0, 0, 1};
            CHECK(marschner_sample_dirs_batch(m, 2, wr, tg, NULL, u2, out, out + 6, out + 8) ==
                      MARSCHNER_ERROR_INVALID_UNIFORM, "dirs: u[%d] = %g", j, bad_u[k]);
        }
    CHECK(untouched(out, 12), "bad angles or uniforms wrote outputs");

    double ti[2] = {0.1, NAN}, pi_[2] = {0.0, 0.0};
    CHECK(marschner_pdf_angles_batch(m, 2, ti, pi_, tr, pr, out) == MARSCHNER_ERROR_INVALID_ANGLE, "pdf NaN theta_i");
    CHECK(marschner_pdf_angles_batch(m, 2, pi_, pi_, tr, pr, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "pdf NULL out");
    CHECK(marschner_pdf_angles_batch(NULL, 2, pi_, pi_, tr, pr, out) == MARSCHNER_ERROR_NULL_ARGUMENT, "pdf NULL model");

    double wr[6] = {1, 0, 0, 0, 0, 0}, tg[6] = {0, 0, 1, 0, 0, 1}, wi[6] = {0, 1, 0, 1, 0, 0};
    CHECK(marschner_sample_dirs_batch(m, 2, wr, tg, NULL, u, out, out + 6, out + 8) == MARSCHNER_ERROR_INVALID_DIRECTION, "zero wr");
    CHECK(marschner_pdf_dirs_batch(m, 2, wi, wr, tg, NULL, out) == MARSCHNER_ERROR_INVALID_DIRECTION, "pdf zero wr");
    wr[3] = 1.0;
    double tg_bad[6] = {0, 0, 1, NAN, 0, 1}, v_par[6] = {0, 0, 2, 0, 0, 3};
    CHECK(marschner_sample_dirs_batch(m, 2, wr, tg_bad, NULL, u, out, out + 6, out + 8) == MARSCHNER_ERROR_INVALID_FRAME, "NaN tangent");
    CHECK(marschner_sample_dirs_batch(m, 2, wr, tg, v_par, u, out, out + 6, out + 8) == MARSCHNER_ERROR_INVALID_FRAME, "v along the tangent");
    CHECK(marschner_sample_dirs_batch(ellipse, 2, wr, tg, NULL, u, out, out + 6, out + 8) == MARSCHNER_ERROR_INVALID_FRAME, "ellipse without v");
    CHECK(marschner_pdf_dirs_batch(ellipse, 2, wi, wr, tg, NULL, out) == MARSCHNER_ERROR_INVALID_FRAME, "pdf: ellipse without v");
    CHECK(marschner_pdf_dirs_batch(m, 2, wi, wr, tg_bad, NULL, out) == MARSCHNER_ERROR_INVALID_FRAME, "pdf: NaN tangent");
    CHECK(untouched(out, 12), "bad vectors wrote outputs");
#undef OUTS
    marschner_model_destroy(m);
    marschner_model_destroy(ellipse);
}

/* The three-uniform calls, against the pdf and eval calls and the quadrature. */
static void check_three_uniforms(void)
{
    enum { N = 2000, CHUNK = 2000 };
    const int draws = full_form ? 200000 : 50000; /* as check_unbiased_and_efficiency */
    rng r = {3};
    double tangent[3] = {0.3, -0.5, 0.8}, v[3] = {0.9, 0.1, -0.3};
    int items = 0, same_as_four = 0;
    printf("\n%-28s %7s %12s %12s %8s  (three uniforms)\n", "setup", "theta_r", "mean weight G",
           "quadrature", "z");
    for (int i = 0; i < SAMPLING_SETUP_COUNT; ++i) {
        const sampling_setup *s = &sampling_setups[i];
        marschner_model_t *m = sampling_model(s);
        static double tr[N], pr[N], u3[3 * N], u4[4 * N], ti[N], pi_[N], pdf[N], w[3 * N],
            again[N], ti4[N], pi4[N], pdf4[N], w4[3 * N], wr[3 * N], tg[3 * N], vv[3 * N],
            wi[3 * N], pdf_d[N], pdf_back[N], w_d[3 * N];
        int n = s->slow ? 64 : 512;
        for (int k = 0; k < n; ++k) {
            tr[k] = k < 8 ? (k - 3.5) / 3.5 * HALF_PI : rng_range(&r, -HALF_PI, HALF_PI);
            pr[k] = rng_range(&r, -PI, PI);
            for (int j = 0; j < 3; ++j) u4[4 * k + j] = u3[3 * k + j] = rng_uniform(&r);
            u4[4 * k + 3] = rng_uniform(&r);
            if (k % 7 == 0) u3[3 * k + 2] = u4[4 * k + 2] = k % 14 ? 0.0 : 1.0 - DBL_EPSILON / 2;
            double ct = cos(tr[k]);
            /* wr in a fixed tilted frame: tangent along z here, the call scales it */
            for (int j = 0; j < 3; ++j) tg[3 * k + j] = tangent[j], vv[3 * k + j] = v[j];
            wr[3 * k] = ct * cos(pr[k]), wr[3 * k + 1] = ct * sin(pr[k]), wr[3 * k + 2] = sin(tr[k]);
        }
        CHECK(marschner_sample_angles3_batch(m, (size_t)n, tr, pr, u3, ti, pi_, pdf, w) ==
                  MARSCHNER_SUCCESS, "%s: sample_angles3", s->name);
        CHECK(marschner_pdf_angles_batch(m, (size_t)n, ti, pi_, tr, pr, again) ==
                  MARSCHNER_SUCCESS, "%s: pdf", s->name);
        marschner_sample_angles_batch(m, (size_t)n, tr, pr, u4, ti4, pi4, pdf4, w4);
        const double *vp = s->eccentricity < 1.0 ? vv : NULL;
        CHECK(marschner_sample_dirs3_batch(m, (size_t)n, wr, tg, vp, u3, wi, pdf_d, w_d) ==
                  MARSCHNER_SUCCESS, "%s: sample_dirs3", s->name);
        marschner_pdf_dirs_batch(m, (size_t)n, wi, wr, tg, vp, pdf_back);
        int glints = (s->features & MARSCHNER_FEATURE_GLINTS) && (s->features & MARSCHNER_FEATURE_TRT);
        for (int k = 0; k < n; ++k, ++items) {
            CHECK(isfinite(pdf[k]) && pdf[k] > 0.0 && fabs(ti[k]) <= HALF_PI,
                  "%s: three uniforms drew theta_i %g with pdf %g", s->name, ti[k], pdf[k]);
            CHECK(memcmp(&again[k], &pdf[k], sizeof pdf[k]) == 0,
                  "%s item %d: pdf %.17g from sample3, %.17g from pdf", s->name, k, pdf[k],
                  again[k]);
            CHECK(memcmp(&pdf_back[k], &pdf_d[k], sizeof pdf_d[k]) == 0,
                  "%s item %d: pdf_dirs %.17g, sample_dirs3 %.17g", s->name, k, pdf_back[k],
                  pdf_d[k]);
            double rgb[3];
            marschner_eval_angles(m, ti[k], pi_[k], tr[k], pr[k], rgb, NULL);
            for (int c = 0; c < 3; ++c) {
                double expect = 0.5 * rgb[c] * cos(ti[k]) / pdf[k];
                CHECK(fabs(w[3 * k + c] - expect) <= 1e-15 * fabs(expect),
                      "%s: weight %.17g, S' cos / pdf %.17g", s->name, w[3 * k + c], expect);
            }
            /* Without glints u[3] is never read: the draws are the same bits. */
            int same = memcmp(&ti[k], &ti4[k], 8) == 0 && memcmp(&pi_[k], &pi4[k], 8) == 0;
            same_as_four += same;
            if (!glints)
                CHECK(same, "%s item %d: no glints, yet three uniforms drew (%.17g, %.17g) and "
                      "four (%.17g, %.17g)", s->name, k, ti[k], pi_[k], ti4[k], pi4[k]);
        }
        /* The mean weight against the quadrature of S' cos theta_i (as
         * check_unbiased_and_efficiency does for four uniforms). */
        if (!s->slow) {
            double theta_r = s->theta_r_deg * DEG, phi_r = 0.3;
            double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
            for (int k = 0; k < CHUNK; ++k) tr[k] = theta_r, pr[k] = phi_r;
            for (int done = 0; done < draws; done += CHUNK) {
                for (int k = 0; k < 3 * CHUNK; ++k) u3[k] = rng_uniform(&r);
                marschner_sample_angles3_batch(m, CHUNK, tr, pr, u3, ti, pi_, pdf, w);
                for (int k = 0; k < 3 * CHUNK; ++k) sum[k % 3] += w[k], sum2[k % 3] += w[k] * w[k];
            }
            estimate e;
            finish(&e, sum, sum2, draws);
            double zmax = 0.0;
            for (int c = 0; c < 3; ++c) {
                pair_context ctx = {m, theta_r, phi_r, c};
                double q = sphere_integrate(pair_function, &ctx, 48, 32, 1e-9);
                double z = (e.mean[c] - q) / fmax(e.se[c], 1e-300);
                CHECK(fabs(z) < 3.0 || fabs(e.mean[c] - q) <= 1e-6 * fabs(q),
                      "%s channel %d, three uniforms: mean weight %.8g, quadrature %.8g (z = "
                      "%.2f)", s->name, c, e.mean[c], q, z);
                if (fabs(z) > fabs(zmax)) zmax = z;
                if (c == 1)
                    printf("%-28s %7.1f %12.6g %12.6g %8.2f\n", s->name, s->theta_r_deg,
                           e.mean[c], q, zmax);
            }
        }
        marschner_model_destroy(m);
    }
    printf("%d draws from three uniforms: pdf = pdf() bit for bit (angles and vectors), "
           "weight S' cos / pdf; %d the four-uniform draw's bits\n", items, same_as_four);

    /* Bad uniforms: the stride is three, so a bad u[5] is item 1's and u[6] is not read. */
    marschner_model_t *m = sampling_model(&sampling_setups[0]);
    double tr2[2] = {0.1, 0.2}, pr2[2] = {0.3, 0.4}, out[12];
    double wr2[6] = {1, 0, 0, 0, 1, 0}, tg2[6] = {0, 0, 1, 0, 0, 1};
    static const double bad_u[] = {NAN, -1e-300, 1.0, INFINITY, -1.0};
    for (size_t b = 0; b < sizeof bad_u / sizeof bad_u[0]; ++b)
        for (int j = 0; j < 6; ++j) {
            double u[7] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, NAN};
            u[j] = bad_u[b];
            fill(out, 12);
            CHECK(marschner_sample_angles3_batch(m, 2, tr2, pr2, u, out, out + 2, out + 4,
                                                 out + 6) == MARSCHNER_ERROR_INVALID_UNIFORM,
                  "three uniforms: u[%d] = %g", j, bad_u[b]);
            CHECK(marschner_sample_dirs3_batch(m, 2, wr2, tg2, NULL, u, out, out + 6, out + 8) ==
                      MARSCHNER_ERROR_INVALID_UNIFORM, "three uniforms, dirs: u[%d] = %g", j,
                  bad_u[b]);
            CHECK(untouched(out, 12), "three uniforms: a bad u[%d] wrote outputs", j);
        }
    double u_ok[7] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, NAN};
    CHECK(marschner_sample_angles3_batch(m, 2, tr2, pr2, u_ok, out, out + 2, out + 4, out + 6) ==
              MARSCHNER_SUCCESS, "three uniforms read past 3 n");
    CHECK(marschner_sample_angles3_batch(m, 2, tr2, pr2, NULL, out, out + 2, out + 4, out + 6) ==
              MARSCHNER_ERROR_NULL_ARGUMENT, "three uniforms: NULL u");
    CHECK(marschner_sample_dirs3_batch(NULL, 2, wr2, tg2, NULL, u_ok, out, out + 6, out + 8) ==
              MARSCHNER_ERROR_NULL_ARGUMENT, "three uniforms: NULL model");
    marschner_model_destroy(m);
}

int main(int argc, char **argv)
{
    full_form = argc > 1 && strcmp(argv[1], "--full") == 0;
    printf("%s form\n", full_form ? "full" : "fast (--full for 4 times the draws)");
    check_bad_input();
    check_zero_outside();
    check_batch_equals_single();
    check_finite_and_consistent();
    check_pdf_normalised();
    check_unbiased_and_efficiency();
    check_three_uniforms();
    return check_finish("test_sample");
}

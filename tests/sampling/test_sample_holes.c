/* No hole in the sampler: wherever S' cos theta_i > 0, the pdf is finite and > 0 and
 * the weight S' cos theta_i / pdf finite and within the defensive share's bound
 * 4 pi S' cos theta_i / 2^-12 (proposal.c), on scans of the places where 1.3 broke:
 *   - d'Eon's R lobe shifted far (alpha_R -60 and -30 deg, beta_R 1.26 deg), where
 *     1.3 gave pdf 0 beside S = 0.287 and pdf 1.8e-263 beside S = 3.04;
 *   - narrow tied lobes whose peak lies outside the theta range (beta_R 0.1 deg, R
 *     only, theta_r 82.48-82.69 deg; TRT only, beta_R 0.05 deg, theta_r near
 *     -75.16 deg), where 1.3 drew theta_i = -pi/2 with pdf +inf or pdf 0;
 *   - pdf_dirs of a TT-only model with alpha_TT = -pi/2 and beta_TT 0.0014648 (NaN);
 *   - sample_dirs with wr along the fiber, TRT or TT only (pdf 0, weight NaN);
 *   - exact mode at eta = 1 + 2^-52, a = 0.9, sigma_a (0.5, inf, 1.4) (S NaN, from a
 *     caustic path of no length at the grazing edge);
 *   - u = 0, a low-discrepancy sequence's first point, which drew theta_i along the
 *     fiber axis with weight 1e-26: it now draws inside the lobe.
 * The sample's pdf must equal pdf_angles' bit for bit throughout. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"
#include "../rng.h"
#include "marschner/marschner.h"

#define PI 3.14159265358979323846
#define HALF_PI 1.5707963267948966
#define DEG (PI / 180.0)
#define DEFENSIVE_SHARE 0x1p-12

static marschner_model_t *make(const marschner_params_t *p)
{
    marschner_model_t *m = NULL;
    marschner_result_t rc = marschner_model_create(p, &m);
    CHECK(rc == MARSCHNER_SUCCESS, "model: %s", marschner_result_message(rc));
    return m;
}

/* The pair's promise: S' cos theta_i > 0 implies a finite pdf > 0 and a bounded
 * weight; the pdf is finite and >= 0 anyway. Returns 1 where it holds. */
static int pair_ok(const marschner_model_t *m, const char *what, double ti, double pi_,
                   double tr, double pr)
{
    double rgb[3], pdf;
    marschner_result_t rc1 = marschner_eval_angles(m, ti, pi_, tr, pr, rgb, NULL);
    marschner_result_t rc2 = marschner_pdf_angles(m, ti, pi_, tr, pr, &pdf);
    if (rc1 != MARSCHNER_SUCCESS || rc2 != MARSCHNER_SUCCESS) {
        CHECK(0, "%s: eval or pdf refused theta_i %.17g theta_r %.17g", what, ti, tr);
        return 0;
    }
    int ok = isfinite(pdf) && pdf >= 0.0;
    for (int c = 0; c < 3; ++c) {
        double f = 0.5 * rgb[c] * cos(ti);
        ok &= isfinite(f) && f >= 0.0;
        if (f > 0.0) {
            double w = f / pdf;
            /* subnormal f rounds its bound: 1e-300 of slack */
            ok &= pdf > 0.0 && isfinite(w) &&
                  w <= 4.0 * PI * f / DEFENSIVE_SHARE * (1 + 1e-12) + 1e-300;
        }
    }
    CHECK(ok, "%s: theta_i %.17g phi_i %.17g theta_r %.17g phi_r %.17g: S %g %g %g, pdf %g",
          what, ti, pi_, tr, pr, rgb[0], rgb[1], rgb[2], pdf);
    return ok;
}

/* Every theta_i on a grid (the edges and their neighbours included) and phi. */
static void scan_pairs(const marschner_model_t *m, const char *what, double tr)
{
    static const double edge_offsets[] = {0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3};
    for (int k = 0; k <= 360; ++k) {
        double ti = -HALF_PI + PI * k / 360.0;
        for (int j = 0; j < 24; ++j) pair_ok(m, what, ti, 0.0, tr, -PI + 2 * PI * (j + 0.5) / 24);
    }
    for (size_t e = 0; e < sizeof edge_offsets / sizeof *edge_offsets; ++e)
        for (int j = 0; j < 24; ++j) {
            double ph = -PI + 2 * PI * (j + 0.5) / 24;
            pair_ok(m, what, -HALF_PI + edge_offsets[e], 0.0, tr, ph);
            pair_ok(m, what, HALF_PI - edge_offsets[e], 0.0, tr, ph);
        }
}

/* Draws from a grid of uniforms at theta_r: each pdf finite and > 0, each weight
 * finite, the pdf equal to pdf_angles' bit for bit. */
static void scan_draws(const marschner_model_t *m, const char *what, double tr)
{
    static const double edges[] = {0.0, 1e-300, 1e-12, 0.25, 0.5, 0.75, 1 - 1e-10,
                                   0.9999999999999999};
    const int n = sizeof edges / sizeof *edges;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c) {
                double u[4] = {edges[a], edges[b], edges[c], edges[(a + b + c) % n]};
                double ti, pi_, pdf, w[3], again;
                marschner_sample_angles(m, tr, 0.3, u, &ti, &pi_, &pdf, w);
                marschner_pdf_angles(m, ti, pi_, tr, 0.3, &again);
                int ok = isfinite(pdf) && pdf > 0.0 && memcmp(&pdf, &again, sizeof pdf) == 0;
                for (int k = 0; k < 3; ++k) ok &= isfinite(w[k]) && w[k] >= 0.0;
                CHECK(ok, "%s: theta_r %.17g u %.17g %.17g %.17g %.17g: theta_i %.17g, pdf %g "
                          "(pdf call %g), weight %g", what, tr, u[0], u[1], u[2], u[3], ti, pdf,
                      again, w[0]);
            }
}

static void deon_shifted(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    p.features = MARSCHNER_FEATURE_R;
    p.beta[0] = 1.26 * DEG;
    static const double alphas[] = {-60, -30};
    for (int a = 0; a < 2; ++a) {
        p.alpha[0] = alphas[a] * DEG;
        marschner_model_t *m = make(&p);
        if (!m) continue;
        pair_ok(m, "d'Eon R, the issue's pair", 30 * DEG, 0.0, -30 * DEG, 0.0);
        pair_ok(m, "d'Eon R, the issue's pair", 80 * DEG, 0.0, -40 * DEG, 0.0);
        for (int t = -89; t <= 89; t += 7) {
            scan_pairs(m, "d'Eon R shifted", t * DEG);
            scan_draws(m, "d'Eon R shifted", t * DEG);
        }
        marschner_model_destroy(m);
    }
}

static void narrow_outside(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.beta[0] = 0.1 * DEG;
    marschner_params_tie_lobes(&p);
    p.features = MARSCHNER_FEATURE_R;
    marschner_model_t *m = make(&p);
    for (double t = 82.48; m && t <= 82.695; t += 0.015) {
        scan_pairs(m, "R, beta 0.1 deg", t * DEG);
        scan_draws(m, "R, beta 0.1 deg", t * DEG);
    }
    if (m) {
        double u[4] = {0.5, 0.9999999999, 0.5, 0.5}, ti, pi_, pdf, w[3];
        marschner_sample_angles(m, 82.6 * DEG, 0.0, u, &ti, &pi_, &pdf, w);
        CHECK(isfinite(pdf) && pdf > 0 && isfinite(w[0]), "the issue's draw: pdf %g weight %g",
              pdf, w[0]);
    }
    marschner_model_destroy(m);
    p.beta[0] = 0.05 * DEG;
    marschner_params_tie_lobes(&p);
    p.features = MARSCHNER_FEATURE_TRT;
    m = make(&p);
    for (double t = -75.3; m && t <= -75.0; t += 0.01) {
        scan_pairs(m, "TRT, beta_R 0.05 deg", t * DEG);
        scan_draws(m, "TRT, beta_R 0.05 deg", t * DEG);
    }
    marschner_model_destroy(m);
}

static void tt_vertical_pdf_dirs(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.features = MARSCHNER_FEATURE_TT;
    p.alpha[1] = -HALF_PI;
    p.beta[1] = 0.0014648;
    marschner_model_t *m = make(&p);
    if (!m) return;
    double wr[3] = {0.2977, -0.8747, -0.3824}, t[3] = {-0.1857, 0.4792, 0.2790};
    double u[4] = {0.2594, 0.2343, 0.9956, 0.4703}, wi[3], pdf, w[3], back;
    marschner_sample_dirs(m, wr, t, NULL, u, wi, &pdf, w);
    marschner_pdf_dirs(m, wi, wr, t, NULL, &back);
    CHECK(isfinite(pdf) && pdf > 0 && memcmp(&pdf, &back, sizeof pdf) == 0 && isfinite(w[0]),
          "TT at alpha -pi/2: pdf %g, pdf_dirs %g, weight %g", pdf, back, w[0]);
    for (int k = -89; k <= 89; k += 4) {
        scan_pairs(m, "TT at alpha -pi/2", k * DEG);
        scan_draws(m, "TT at alpha -pi/2", k * DEG);
    }
    marschner_model_destroy(m);
}

/* wr along the fiber: theta_r = +-fl(pi/2) and within 1e-6 of it. */
static void along_the_fiber(void)
{
    static const uint32_t lobes[] = {MARSCHNER_FEATURE_TRT, MARSCHNER_FEATURE_TT};
    for (int l = 0; l < 2; ++l) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.features = lobes[l];
        marschner_model_t *m = make(&p);
        if (!m) continue;
        double wr[3] = {-0.5404158246100353, 0.15383475949490433, 0.8272155724369559};
        double v[3] = {0.474489381382067, 0.8676221554927069, 0.14863250739273848};
        double u[4] = {0.33279955789655735, 0, 0.2133060815051837, 0.2952281069638576};
        double wi[3], pdf, w[3];
        marschner_sample_dirs(m, wr, wr, v, u, wi, &pdf, w);
        CHECK(isfinite(pdf) && pdf > 0 && isfinite(w[0]), "wr along the fiber: pdf %g weight %g",
              pdf, w[0]);
        rng r = {20 + (uint64_t)l};
        for (int k = 0; k < 4000; ++k) {
            double tr = (k % 2 ? 1 : -1) * (HALF_PI - (k / 2 % 10) * 1e-7);
            double uu[4] = {rng_uniform(&r), rng_uniform(&r), rng_uniform(&r), rng_uniform(&r)};
            double ti, pi_, again;
            marschner_sample_angles(m, tr, 0.0, uu, &ti, &pi_, &pdf, w);
            marschner_pdf_angles(m, ti, pi_, tr, 0.0, &again);
            CHECK(isfinite(pdf) && pdf > 0 && memcmp(&pdf, &again, sizeof pdf) == 0 &&
                      isfinite(w[0]) && isfinite(w[1]) && isfinite(w[2]),
                  "lobe %u, theta_r %.17g: pdf %g weight %g", lobes[l], tr, pdf, w[0]);
        }
        marschner_model_destroy(m);
    }
}

static void exact_near_one(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    p.eta = 1.0000000000000002;
    p.eccentricity = 0.9;
    p.sigma_a[0] = 0.5;
    p.sigma_a[1] = INFINITY;
    p.sigma_a[2] = 1.4;
    static const double opaque[] = {INFINITY, 1e300};
    for (int o = 0; o < 2; ++o) {
        p.sigma_a[1] = opaque[o];
        marschner_model_t *m = make(&p);
        if (!m) continue;
        double rgb[3], lobes[9];
        marschner_eval_angles(m, -0.009201389410650407, -0.6321889791683564, -0.3091862508895191,
                              -0.6645032857109157, rgb, lobes);
        int ok = 1;
        for (int k = 0; k < 9; ++k) ok &= isfinite(lobes[k]) && lobes[k] >= 0;
        CHECK(ok && lobes[7] == 0.0, "eta 1 + 2^-52, sigma_a %g: TRT %g %g %g", opaque[o],
              lobes[6], lobes[7], lobes[8]);
        /* The 0.1 % of directions: random ones. */
        rng r = {7};
        int bad = 0;
        for (int k = 0; k < 3000; ++k) {
            double ti = rng_range(&r, -1.5, 1.5), tr = rng_range(&r, -1.5, 1.5);
            double pi_ = rng_range(&r, -PI, PI), pr = rng_range(&r, -PI, PI);
            marschner_eval_angles(m, ti, pi_, tr, pr, rgb, NULL);
            bad += !(isfinite(rgb[0]) && isfinite(rgb[1]) && isfinite(rgb[2]));
        }
        CHECK(bad == 0, "eta 1 + 2^-52, sigma_a %g: %d of 3000 directions not finite", opaque[o],
              bad);
        marschner_model_destroy(m);
    }
}

/* u = 0: inside the chosen lobe, with a weight within a factor 20 of the furnace
 * (the mean weight, 0.5 to 1 for the default fiber at sigma_a 0). */
static void first_point(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.sigma_a[0] = p.sigma_a[1] = p.sigma_a[2] = 0.0;
    static const int32_t modes[] = {MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_LONGITUDINAL_DEON};
    for (int k = 0; k < 2; ++k) {
        p.longitudinal = modes[k];
        marschner_model_t *m = make(&p);
        if (!m) continue;
        for (int t = -60; t <= 60; t += 30) {
            double u0[2][4] = {{0.5, 0.0, 0.5, 0.5}, {0.0, 0.0, 0.0, 0.0}};
            for (int j = 0; j < 2; ++j) {
                double ti, pi_, pdf, w[3];
                marschner_sample_angles(m, t * DEG, 0.0, u0[j], &ti, &pi_, &pdf, w);
                CHECK(fabs(ti) < 80 * DEG && w[0] > 0.05,
                      "longitudinal %d, theta_r %d deg, u[1] = 0: theta_i %g deg, weight %g", k,
                      t, ti / DEG, w[0]);
            }
        }
        marschner_model_destroy(m);
    }
}

/* Random fibers and pairs, the stiff places included. */
static void random_fibers(void)
{
    rng r = {2026};
    for (int f = 0; f < 60; ++f) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = rng_uniform(&r) < 0.5 ? MARSCHNER_AZIMUTHAL_CUBIC : MARSCHNER_AZIMUTHAL_EXACT;
        p.longitudinal = rng_uniform(&r) < 0.5 ? MARSCHNER_LONGITUDINAL_GAUSSIAN
                                               : MARSCHNER_LONGITUDINAL_DEON;
        p.glint_mode = rng_uniform(&r) < 0.5 ? MARSCHNER_GLINT_SCALE : MARSCHNER_GLINT_CONSERVE;
        p.features = (uint32_t)(1 + (int)(rng_uniform(&r) * 63.0));
        for (int l = 0; l < 3; ++l) {
            p.alpha[l] = rng_range(&r, -80, 80) * DEG;
            p.beta[l] = exp(rng_range(&r, log(0.02), log(40.0))) * DEG;
        }
        marschner_model_t *m = make(&p);
        if (!m) continue;
        for (int k = 0; k < 300; ++k) {
            double tr = rng_range(&r, -HALF_PI, HALF_PI), ti = rng_range(&r, -HALF_PI, HALF_PI);
            pair_ok(m, "random fiber", ti, rng_range(&r, -PI, PI), tr, rng_range(&r, -PI, PI));
        }
        scan_draws(m, "random fiber", rng_range(&r, -HALF_PI, HALF_PI));
        marschner_model_destroy(m);
    }
}

int main(void)
{
    deon_shifted();
    narrow_outside();
    tt_vertical_pdf_dirs();
    along_the_fiber();
    exact_near_one();
    first_point();
    random_fibers();
    return check_finish("test_sample_holes");
}

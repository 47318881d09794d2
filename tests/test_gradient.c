/* marschner_eval_gradient_batch against an independent numerical derivative: a
 * Richardson-extrapolated difference of marschner_eval_angles_batch over models
 * made by the test itself, for every parameter, in both azimuthal modes, on
 * circular and elliptical fibers, and at the edges of the accepted ranges (a = 1,
 * dh_M = 2, sigma_a = 0, k_G = 0), where only one-sided differences exist. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define N 48

static double *field(marschner_params_t *p, int k)
{
    switch (k) {
    case MARSCHNER_PARAM_ETA: return &p->eta;
    case MARSCHNER_PARAM_ECCENTRICITY: return &p->eccentricity;
    case MARSCHNER_PARAM_GLINT_SCALE: return &p->glint_scale;
    case MARSCHNER_PARAM_GLINT_WIDTH: return &p->glint_width;
    case MARSCHNER_PARAM_GLINT_FADE: return &p->glint_fade;
    case MARSCHNER_PARAM_GLINT_LIMIT: return &p->glint_limit;
    default: break;
    }
    if (k <= MARSCHNER_PARAM_SIGMA_A_B) return &p->sigma_a[k - MARSCHNER_PARAM_SIGMA_A_R];
    if (k <= MARSCHNER_PARAM_ALPHA_TRT) return &p->alpha[k - MARSCHNER_PARAM_ALPHA_R];
    return &p->beta[k - MARSCHNER_PARAM_BETA_R];
}

/* S of item i at parameter k moved by t, or 0 with *ok = 0 if that is out of range. */
static int eval_at(const marschner_params_t *base, int k, double t, size_t n, const double *ti,
                   const double *pi_, const double *tr, const double *pr, double *rgb)
{
    marschner_params_t p = *base;
    *field(&p, k) += t;
    marschner_model_t *m;
    if (marschner_model_create(&p, &m) != MARSCHNER_SUCCESS) return 0;
    int ok = marschner_eval_angles_batch(m, n, ti, pi_, tr, pr, rgb, NULL) == MARSCHNER_SUCCESS;
    marschner_model_destroy(m);
    return ok;
}

/* d S / d param_k by differences with step h and h / 2, extrapolated: central
 * (error h^4) where both sides are valid, else one-sided (error h^2). */
static void reference_derivative(const marschner_params_t *p, int k, double h, size_t n,
                                 const double *ti, const double *pi_, const double *tr,
                                 const double *pr, double *out)
{
    static double fp[2][3 * N], fm[2][3 * N], f0[3 * N];
    int central = eval_at(p, k, h, n, ti, pi_, tr, pr, fp[0]) &&
                  eval_at(p, k, -h, n, ti, pi_, tr, pr, fm[0]) &&
                  eval_at(p, k, 0.5 * h, n, ti, pi_, tr, pr, fp[1]) &&
                  eval_at(p, k, -0.5 * h, n, ti, pi_, tr, pr, fm[1]);
    if (central) {
        for (size_t j = 0; j < 3 * n; ++j) {
            double d1 = (fp[0][j] - fm[0][j]) / (2.0 * h), d2 = (fp[1][j] - fm[1][j]) / h;
            out[j] = (4.0 * d2 - d1) / 3.0;
        }
        return;
    }
    /* d/da at a = 1 in exact mode: a < 1 is the traced ellipse, a = 1 the circle,
     * which agree only to the trace's noise (1e-10 of S), a noise a difference
     * through f(1) divides by its step. Then the derivative at 0 of the cubic
     * through four points inside, at -h, -h/2, -h/4 and -h/8 (error h^3). */
    if (k == MARSCHNER_PARAM_ECCENTRICITY && p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT &&
        p->eccentricity == 1.0) {
        static double fk[4][3 * N];
        double x[4] = {-h, -0.5 * h, -0.25 * h, -0.125 * h}, w[4];
        int ok = 1;
        for (int a = 0; a < 4; ++a) ok &= eval_at(p, k, x[a], n, ti, pi_, tr, pr, fk[a]);
        CHECK(ok, "parameter %d: the inside of the range is not valid", k);
        for (int a = 0; a < 4; ++a) { /* L_a'(0), the Lagrange basis' slope at 0 */
            w[a] = 0.0;
            for (int b = 0; b < 4; ++b) {
                if (b == a) continue;
                double term = 1.0 / (x[a] - x[b]);
                for (int c = 0; c < 4; ++c)
                    if (c != a && c != b) term *= (0.0 - x[c]) / (x[a] - x[c]);
                w[a] += term;
            }
        }
        for (size_t j = 0; j < 3 * n; ++j)
            out[j] = w[0] * fk[0][j] + w[1] * fk[1][j] + w[2] * fk[2][j] + w[3] * fk[3][j];
        return;
    }
    /* One side only, the one inside the range: differences with steps h, h/2 and
     * h/4, extrapolated twice (error h^3). */
    static double fq[3 * N];
    double s = eval_at(p, k, -h, n, ti, pi_, tr, pr, fm[0]) ? -1.0 : 1.0;
    int ok = eval_at(p, k, s * h, n, ti, pi_, tr, pr, fm[0]) &&
             eval_at(p, k, s * 0.5 * h, n, ti, pi_, tr, pr, fm[1]) &&
             eval_at(p, k, s * 0.25 * h, n, ti, pi_, tr, pr, fq) &&
             eval_at(p, k, 0.0, n, ti, pi_, tr, pr, f0);
    CHECK(ok, "parameter %d: neither side of the range is valid", k);
    for (size_t j = 0; j < 3 * n; ++j) {
        double d1 = (fm[0][j] - f0[j]) / (s * h), d2 = (fm[1][j] - f0[j]) / (s * 0.5 * h);
        double d4 = (fq[j] - f0[j]) / (s * 0.25 * h);
        double e1 = 2.0 * d2 - d1, e2 = 2.0 * d4 - d2;
        out[j] = (4.0 * e2 - e1) / 3.0;
    }
}

static void check_fiber(const char *name, const marschner_params_t *p, rng *r)
{
    double ti[N], pi_[N], tr[N], pr[N], rgb[3 * N], s[3 * N];
    static double grad[3 * N * MARSCHNER_PARAM_COUNT], ref[3 * N], ref_fine[3 * N];
    for (int i = 0; i < N; ++i) {
        ti[i] = rng_range(r, -70, 70) * DEG;
        tr[i] = rng_range(r, -70, 70) * DEG;
        pi_[i] = rng_range(r, -180, 180) * DEG;
        pr[i] = rng_range(r, -180, 180) * DEG;
    }
    /* An elliptical fiber runs the scalar path whatever MARSCHNER_ISA says
     * (simd/dispatch.c; test_simd checks it): a rerun under it would repeat this
     * run's arithmetic exactly, so it is checked once, in the run without it, after
     * the same draws (the later fibers see the same angles in every run). */
    if (getenv("MARSCHNER_ISA") && p->eccentricity < 1.0 &&
        (p->features & MARSCHNER_FEATURE_ECCENTRICITY)) {
        printf("%s: elliptical, no kernel on any ISA: checked in the run without "
               "MARSCHNER_ISA\n", name);
        return;
    }
    marschner_model_t *m;
    CHECK(marschner_model_create(p, &m) == MARSCHNER_SUCCESS, "%s: model", name);
    CHECK(marschner_eval_gradient_batch(m, N, ti, pi_, tr, pr, MARSCHNER_PARAM_ALL, rgb, grad) ==
              MARSCHNER_SUCCESS, "%s: gradient call", name);
    CHECK(marschner_eval_angles_batch(m, N, ti, pi_, tr, pr, s, NULL) == MARSCHNER_SUCCESS,
          "%s: eval", name);
    CHECK(memcmp(s, rgb, sizeof s) == 0, "%s: S from the gradient call equals the eval call", name);
    marschner_model_destroy(m);

    for (int k = 0; k < MARSCHNER_PARAM_COUNT; ++k) {
        double x = fabs(*field((marschner_params_t *)p, k));
        /* Steps: 1e-4 of the value for scale parameters, 1e-4 rad or 1e-4 for the
         * others, small beside every feature of S (beta, w_c >= a few deg). */
        double h = 1e-4 * (x > 0.1 ? x : 1.0);
        if (k >= MARSCHNER_PARAM_ALPHA_R && k <= MARSCHNER_PARAM_ALPHA_TRT) h = 1e-4;
        /* S near the caustic has a third derivative in a some 1e4 times its first. */
        if (k == MARSCHNER_PARAM_ECCENTRICITY) h = 1e-5;
        reference_derivative(p, k, h, N, ti, pi_, tr, pr, ref);
        /* The same with a quarter of the step: where the two disagree beyond the
         * tolerance S is not smooth on the stencil (an item whose exit azimuth lies
         * next to a TRT caustic that the parameter moves, where S has a 1/sqrt peak
         * in it, or where the traced powers' quadrature noise of an elliptical fiber
         * shows), and the item is left out, counted (at most 24 of the 144 values:
         * up to 17 seen in eta for the elliptical fibers below). */
        reference_derivative(p, k, 0.25 * h, N, ti, pi_, tr, pr, ref_fine);
        /* The tolerance: 1e-6 relative (1e-5 for the library's own differences,
         * whose truncation error reaches that near the caustic), plus the rounding noise of S (taken as
         * 1e-12 S, a few thousand ulps, which covers the condition of S in each
         * parameter) amplified by each difference's steps: the reference's h and,
         * for the parameters the library differences, its 2^-17 x. */
        int differenced = k == MARSCHNER_PARAM_ETA || k == MARSCHNER_PARAM_ECCENTRICITY ||
                          k >= MARSCHNER_PARAM_GLINT_WIDTH;
        double amplification = 1.0 / h + (differenced ? 131072.0 / x : 0.0);
        /* The traced ellipse (gradient.h), also d/da at a = 1 from the inside: in
         * exact mode its traced roots and caustics, and in both modes the traced
         * powers tabulated by quadrature (the cubic's TRT and the residual), leave S
         * a relative noise near 1e-10 to 1e-9 in eta and a, which a step of 2^-17 x
         * amplifies to about 1e-4. */
        int traced = (p->eccentricity < 1.0 || k == MARSCHNER_PARAM_ECCENTRICITY) &&
                     (p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT ||
                      (p->features & (MARSCHNER_FEATURE_TRT | MARSCHNER_FEATURE_RESIDUAL)));
        double diff_tol = traced ? 3e-4 : 1e-5; /* traced: seen up to 2.1e-4 */
        /* S's relative noise in the parameter: rounding (1e-12), or for an elliptical
         * cubic or residual the traced powers' quadrature over s, whose nodes the
         * Fresnel factors' critical-angle kinks cross as eta and a move (its second
         * difference in eta measured up to 1.1e-7 S on 200 items of the conserving
         * elliptical fiber below: twice that; docs/model.md) */
        int tabulated = (p->eccentricity < 1.0 || k == MARSCHNER_PARAM_ECCENTRICITY) &&
                        (p->azimuthal == MARSCHNER_AZIMUTHAL_CUBIC ||
                         (p->features & MARSCHNER_FEATURE_RESIDUAL)) &&
                        (k == MARSCHNER_PARAM_ETA || k == MARSCHNER_PARAM_ECCENTRICITY);
        double noise = tabulated ? 2.2e-7 : 1e-12;
        /* d/da at a = 1 in exact mode is one-sided into the traced ellipse, where S
         * can curve fast (S'' near 2e4 S at theta_d 50 deg, in the glint's fade):
         * the library's second-order difference is then off by up to 1.1e-3 of the
         * item's largest derivative (seen against the reference from inside). */
        int edge_a = traced && p->azimuthal == MARSCHNER_AZIMUTHAL_EXACT &&
                     k == MARSCHNER_PARAM_ECCENTRICITY && p->eccentricity == 1.0;
        if (edge_a) diff_tol = 2e-3;
        double worst = 0.0;
        int bad = 0, unresolved = 0;
        for (int j = 0; j < 3 * N; ++j) {
            double g = grad[(size_t)j * MARSCHNER_PARAM_COUNT + (size_t)k];
            /* At the a = 1 edge, relative to the item's largest derivative: a channel
             * whose derivative cancels to a few percent of it keeps that error. */
            double scale = fabs(ref[j]);
            if (edge_a)
                for (int c = 0; c < 3; ++c) scale = fmax(scale, fabs(ref[j - j % 3 + c]));
            double tol = (differenced ? diff_tol : 1e-6) * scale + noise * s[j] * amplification;
            if (fabs(ref[j] - ref_fine[j]) > tol) {
                ++unresolved;
                continue;
            }
            double ratio = isfinite(g) ? fabs(g - ref[j]) / tol : INFINITY;
            if (tol == 0.0) ratio = g == ref[j] ? 0.0 : INFINITY;
            worst = fmax(worst, ratio);
            bad += ratio > 1.0;
        }
        CHECK(bad == 0, "%s: parameter %d: %d of %d derivatives off, worst %.3g of the tolerance",
              name, k, bad, 3 * N, worst);
        CHECK(unresolved <= 24, "%s: parameter %d: %d of %d values not smooth on the stencil", name,
              k, unresolved, 3 * N);
        printf("%-28s param %2d: worst difference %.2e of the tolerance (%d unresolved)\n", name,
               k, worst, unresolved);
    }
}

static void check_calls(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *m;
    marschner_model_create(&p, &m);
    double ti[2] = {0.1, 0.2}, pi_[2] = {0.0, 0.3}, tr[2] = {-0.2, 0.4}, pr[2] = {1.0, 2.0};
    double rgb[6], grad[2 * 3 * MARSCHNER_PARAM_COUNT];
    for (size_t j = 0; j < sizeof grad / sizeof grad[0]; ++j) grad[j] = -7.0;
    uint32_t only = MARSCHNER_PARAM_BIT(MARSCHNER_PARAM_ALPHA_R) |
                    MARSCHNER_PARAM_BIT(MARSCHNER_PARAM_ETA);
    CHECK(marschner_eval_gradient_batch(m, 2, ti, pi_, tr, pr, only, rgb, grad) ==
              MARSCHNER_SUCCESS, "masked call");
    int untouched = 1, written = 1;
    for (size_t j = 0; j < sizeof grad / sizeof grad[0]; ++j) {
        int k = (int)(j % MARSCHNER_PARAM_COUNT);
        int in = k == MARSCHNER_PARAM_ALPHA_R || k == MARSCHNER_PARAM_ETA;
        if (!in && grad[j] != -7.0) untouched = 0;
        if (in && grad[j] == -7.0) written = 0;
    }
    CHECK(untouched, "parameters outside the mask are not written");
    CHECK(written, "parameters in the mask are written");

    double keep = grad[0];
    double bad_theta[2] = {0.1, 2.0};
    CHECK(marschner_eval_gradient_batch(m, 2, bad_theta, pi_, tr, pr, MARSCHNER_PARAM_ALL, rgb,
                                        grad) == MARSCHNER_ERROR_INVALID_ANGLE, "theta > pi/2");
    double nan_phi[2] = {0.0, NAN};
    CHECK(marschner_eval_gradient_batch(m, 2, ti, nan_phi, tr, pr, MARSCHNER_PARAM_ALL, rgb,
                                        grad) == MARSCHNER_ERROR_INVALID_ANGLE, "NaN phi");
    CHECK(grad[0] == keep, "nothing written on error");
    CHECK(marschner_eval_gradient_batch(m, 2, ti, pi_, tr, pr, MARSCHNER_PARAM_ALL, rgb, NULL) ==
              MARSCHNER_ERROR_NULL_ARGUMENT, "NULL grad with parameters wanted");
    CHECK(marschner_eval_gradient_batch(m, 2, ti, pi_, tr, pr, 0, rgb, NULL) == MARSCHNER_SUCCESS,
          "NULL grad with none wanted");
    CHECK(marschner_eval_gradient_batch(NULL, 2, ti, pi_, tr, pr, 0, rgb, NULL) ==
              MARSCHNER_ERROR_NULL_ARGUMENT, "NULL model");
    CHECK(marschner_eval_gradient_batch(m, 0, NULL, NULL, NULL, NULL, MARSCHNER_PARAM_ALL, NULL,
                                        NULL) == MARSCHNER_SUCCESS, "n = 0");
    marschner_model_destroy(m);

    /* d'Eon's lobe has no analytic alpha and beta derivatives here. */
    p.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    marschner_model_create(&p, &m);
    grad[0] = -7.0;
    CHECK(marschner_eval_gradient_batch(m, 2, ti, pi_, tr, pr, MARSCHNER_PARAM_ALL, rgb, grad) ==
              MARSCHNER_ERROR_UNSUPPORTED_OPTION, "d'Eon: unsupported");
    CHECK(grad[0] == -7.0, "d'Eon: nothing written");
    marschner_model_destroy(m);
    p.longitudinal = MARSCHNER_LONGITUDINAL_GAUSSIAN;

    /* Kajiya-Kay does not depend on the Marschner parameters. */
    p.kind = MARSCHNER_KIND_KAJIYA_KAY;
    marschner_model_create(&p, &m);
    CHECK(marschner_eval_gradient_batch(m, 2, ti, pi_, tr, pr, MARSCHNER_PARAM_ALL, rgb, grad) ==
              MARSCHNER_SUCCESS, "Kajiya-Kay call");
    int zero = 1;
    for (size_t j = 0; j < sizeof grad / sizeof grad[0]; ++j) zero &= grad[j] == 0.0;
    CHECK(zero, "Kajiya-Kay: every derivative is 0");
    marschner_model_destroy(m);
}

int main(void)
{
    rng r = {20030723u};
    check_calls();
    for (int exact = 0; exact < 2; ++exact) {
        const char *mode = exact ? "exact" : "cubic";
        char name[64];
        marschner_params_t p;

        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = exact;
        p.eccentricity = 0.999; /* just inside a = 1, both sides valid */
        snprintf(name, sizeof name, "%s default", mode);
        check_fiber(name, &p, &r);

        /* Untied lobes, elliptical, strong glint, one clear channel. */
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = exact;
        p.eta = 1.6;
        p.eccentricity = 0.88;
        p.sigma_a[0] = 0.0, p.sigma_a[1] = 0.6, p.sigma_a[2] = 2.5;
        p.alpha[0] = -5 * DEG, p.alpha[1] = 2 * DEG, p.alpha[2] = 9 * DEG;
        p.beta[0] = 6 * DEG, p.beta[1] = 4 * DEG, p.beta[2] = 12 * DEG;
        p.glint_scale = 2.0, p.glint_width = 20 * DEG, p.glint_fade = 0.35, p.glint_limit = 0.45;
        snprintf(name, sizeof name, "%s elliptical untied", mode);
        check_fiber(name, &p, &r);

        /* At the edges: a = 1, dh_M = 2, k_G = 0: one-sided differences. */
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = exact;
        p.glint_scale = 0.0, p.glint_limit = 2.0;
        snprintf(name, sizeof name, "%s range edges", mode);
        check_fiber(name, &p, &r);

        /* 1.3: the conserving glint and the residual lobe, whose sigma_a derivatives
         * the quadrature over h forms beside the values. */
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = exact;
        p.eccentricity = 0.9;
        p.sigma_a[0] = 0.0, p.sigma_a[1] = 0.3, p.sigma_a[2] = 2.0;
        p.glint_mode = MARSCHNER_GLINT_CONSERVE;
        p.features = MARSCHNER_FEATURE_ALL_1_3;
        snprintf(name, sizeof name, "%s conserve residual", mode);
        check_fiber(name, &p, &r);
        p.features = MARSCHNER_FEATURE_RESIDUAL | MARSCHNER_FEATURE_R;
        p.glint_mode = MARSCHNER_GLINT_SCALE;
        snprintf(name, sizeof name, "%s residual, no TRT", mode);
        check_fiber(name, &p, &r);
    }
    return check_finish("test_gradient");
}

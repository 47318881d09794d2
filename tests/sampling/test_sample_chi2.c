/* Chi-square goodness of fit of the sampler, as pbrt-v4's and Mitsuba's BSDF tests
 * do it: a histogram over (sin theta_i, phi_i) of draws against the integral of
 * marschner_pdf_angles over each cell (sphere_quadrature.h), cells of expected
 * count below 5 pooled. The p-values must all exceed 0.01 after Sidak's correction
 * for the number of tests. Each setup with TRT's glints is drawn twice, from four
 * uniforms an item and from three (marschner_sample_angles3_batch, since 1.4),
 * against the one pdf; without them the two draws are the same bits.
 *
 * The full form (`--full`, .ci/run) draws 1e6 a setup over every setup; the
 * default draws 2.5e5 and leaves out the exact ellipse (22 us an evaluation). The
 * test is the same: the chi-square statistic's distribution, and so the p-value's
 * threshold, does not depend on the number of draws once cells hold 5 expected
 * counts (pooled below); fewer draws only make it less sensitive (a density off by
 * a relative e in a cell of expected count E moves chi2 by e^2 E, a quarter as
 * much). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../rng.h"
#include "setups.h"
#include "sphere_quadrature.h"

#define CELLS_S 24
#define CELLS_PHI 48
#define CHUNK 4096
#define PI 3.14159265358979323846
#define PHI_R 0.7

static int draws = 250000; /* 1000000 with --full */
static const marschner_model_t *g_model;
static double g_theta_r;

static double pdf_at(double theta, double phi, void *context)
{
    double p = 0.0;
    (void)context;
    marschner_result_t r = marschner_pdf_angles(g_model, theta, phi, g_theta_r, PHI_R, &p);
    if (r != MARSCHNER_SUCCESS || !isfinite(p) || p < 0.0) {
        fprintf(stderr, "pdf failed at theta %.17g phi %.17g: %d %g\n", theta, phi, r, p);
        exit(2);
    }
    return p;
}

/* Q(k/2, x/2), the chi-square distribution's upper tail (Numerical Recipes' gammq:
 * series below a + 1, Lentz's continued fraction above). */
static double chi2_upper(double dof, double x)
{
    double a = 0.5 * dof, z = 0.5 * x;
    if (z <= 0.0) return 1.0;
    double lg = lgamma(a);
    if (z < a + 1.0) {
        double sum = 1.0 / a, term = sum;
        for (int n = 1; n < 100000; ++n) {
            term *= z / (a + n);
            sum += term;
            if (fabs(term) < fabs(sum) * 1e-15) break;
        }
        return 1.0 - sum * exp(-z + a * log(z) - lg);
    }
    double b = z + 1.0 - a, c = 1e300, d = 1.0 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (fabs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (fabs(c) < 1e-300) c = 1e-300;
        d = 1.0 / d;
        double del = d * c;
        h *= del;
        if (fabs(del - 1.0) < 1e-15) break;
    }
    return exp(-z + a * log(z) - lg) * h;
}

/* The histogram of DRAWS draws from `uniforms` (4 or 3) uniforms an item. */
static void draw_histogram(const marschner_model_t *m, const sampling_setup *s, int uniforms,
                           double *observed)
{
    rng r = {0x5eed0000u + (uint64_t)(s - sampling_setups) + 0x1000u * (uint64_t)(4 - uniforms)};
    static double tr[CHUNK], pr[CHUNK], u[4 * CHUNK], ti[CHUNK], pi_[CHUNK], pdf[CHUNK],
        w[3 * CHUNK];
    for (int k = 0; k < CHUNK; ++k) tr[k] = g_theta_r, pr[k] = PHI_R;
    for (int done = 0; done < draws; done += CHUNK) {
        int n = draws - done < CHUNK ? draws - done : CHUNK;
        for (int k = 0; k < uniforms * n; ++k) u[k] = rng_uniform(&r);
        marschner_result_t res =
            uniforms == 4 ? marschner_sample_angles_batch(m, (size_t)n, tr, pr, u, ti, pi_, pdf, w)
                          : marschner_sample_angles3_batch(m, (size_t)n, tr, pr, u, ti, pi_, pdf, w);
        if (res != MARSCHNER_SUCCESS) {
            fprintf(stderr, "%s: sample failed: %s\n", s->name, marschner_result_message(res));
            exit(2);
        }
        for (int k = 0; k < n; ++k) {
            int is = (int)floor((sin(ti[k]) + 1.0) * 0.5 * CELLS_S);
            int ip = (int)floor((pi_[k] + PI) / (2.0 * PI) * CELLS_PHI);
            if (is < 0) is = 0;
            if (is >= CELLS_S) is = CELLS_S - 1;
            if (ip < 0) ip = 0;
            if (ip >= CELLS_PHI) ip = CELLS_PHI - 1;
            observed[is * CELLS_PHI + ip] += 1.0;
        }
    }
}

/* Pearson's statistic of `observed` against `expected`, cells expected below 5
 * pooled into one; the p-value. */
static double chi2_p(const double *observed, const double *expected, double *chi2_out,
                     int *bins_out)
{
    double chi2 = 0.0, pooled_obs = 0.0, pooled_exp = 0.0;
    int bins = 0;
    for (int k = 0; k < CELLS_S * CELLS_PHI; ++k) {
        if (expected[k] < 5.0) {
            pooled_obs += observed[k];
            pooled_exp += expected[k];
            continue;
        }
        double d = observed[k] - expected[k];
        chi2 += d * d / expected[k];
        ++bins;
    }
    if (pooled_exp >= 5.0) {
        double d = pooled_obs - pooled_exp;
        chi2 += d * d / pooled_exp;
        ++bins;
    } else if (pooled_obs > 0.0 && pooled_exp <= 0.0) {
        chi2 = INFINITY; /* draws where the pdf says none can land */
    }
    *chi2_out = chi2;
    *bins_out = bins;
    return chi2_upper(bins - 1, chi2);
}

/* p4 and p3: the p-values of the four- and three-uniform draws. */
static void run_setup(const sampling_setup *s, double *total_mass, double *p4, double *p3)
{
    marschner_model_t *m = sampling_model(s);
    g_model = m;
    g_theta_r = s->theta_r_deg * DEG;
    static double observed[CELLS_S * CELLS_PHI], observed3[CELLS_S * CELLS_PHI],
        expected[CELLS_S * CELLS_PHI];
    for (int k = 0; k < CELLS_S * CELLS_PHI; ++k) observed[k] = observed3[k] = expected[k] = 0.0;
    draw_histogram(m, s, 4, observed);
    /* Without TRT's glints the three-uniform draw is the four-uniform one, bit for
     * bit (test_sample checks it): only the setups with them are drawn again. */
    int glints = s->kind == MARSCHNER_KIND_MARSCHNER && (s->features & MARSCHNER_FEATURE_TRT) &&
                 (s->features & MARSCHNER_FEATURE_GLINTS);
    if (glints) draw_histogram(m, s, 3, observed3);

    /* Expected counts: int pdf cos theta dtheta dphi over each cell. */
    double mass = 0.0;
    sphere_integrand g = {pdf_at, NULL, 0.0};
    for (int is = 0; is < CELLS_S; ++is) {
        double t0 = asin(-1.0 + 2.0 * is / CELLS_S), t1 = asin(-1.0 + 2.0 * (is + 1) / CELLS_S);
        for (int k = 0; k < 6; ++k) {
            double wgt;
            sphere_node(t0, t1, k, &g.theta, &wgt);
            for (int ip = 0; ip < CELLS_PHI; ++ip) {
                double p0 = -PI + 2.0 * PI * ip / CELLS_PHI;
                double e = wgt * cos(g.theta) *
                           sphere_integrate_phi(&g, p0, p0 + 2.0 * PI / CELLS_PHI, 1e-7);
                expected[is * CELLS_PHI + ip] += e * draws;
                mass += e;
            }
        }
    }
    *total_mass = mass;

    marschner_model_destroy(m);
    double chi2, chi2_3;
    int bins, bins3;
    *p4 = chi2_p(observed, expected, &chi2, &bins);
    *p3 = glints ? chi2_p(observed3, expected, &chi2_3, &bins3) : *p4;
    if (glints)
        printf("%-28s theta_r %6.1f: chi2 %10.1f over %4d bins, p = %.4g; three uniforms: "
               "chi2 %10.1f, p = %.4g; pdf mass %.6f\n",
               s->name, s->theta_r_deg, chi2, bins, *p4, chi2_3, *p3, mass);
    else
        printf("%-28s theta_r %6.1f: chi2 %10.1f over %4d bins, p = %.4g (three uniforms: "
               "the same draw); pdf mass %.6f\n",
               s->name, s->theta_r_deg, chi2, bins, *p4, mass);
}

int main(int argc, char **argv)
{
    /* The default leaves out the exact ellipse, whose evaluations take 22 us each. */
    int full = argc > 1 && strcmp(argv[1], "--full") == 0, fast = !full;
    if (full) draws = 1000000;
    printf("%s form: %d draws a setup%s\n", full ? "full" : "fast (--full for all)", draws,
           full ? "" : ", the exact ellipse left out");
    int count = 0;
    for (int i = 0; i < SAMPLING_SETUP_COUNT; ++i) count += !(fast && sampling_setups[i].slow);
    /* Sidak: each of the 2 count p-values must exceed 1 - (1 - 0.01)^(1/(2 count)). */
    double threshold = 1.0 - pow(0.99, 1.0 / (2 * count)), p_min = 1.0, p_max = 0.0;
    for (int i = 0; i < SAMPLING_SETUP_COUNT; ++i) {
        if (fast && sampling_setups[i].slow) continue;
        double mass, p, p3;
        run_setup(&sampling_setups[i], &mass, &p, &p3);
        CHECK(p > threshold, "%s: p = %g <= %g", sampling_setups[i].name, p, threshold);
        CHECK(p3 > threshold, "%s, three uniforms: p = %g <= %g", sampling_setups[i].name, p3,
              threshold);
        p = fmin(p, p3);
        CHECK(fabs(mass - 1.0) < 1e-3, "%s: the pdf integrates to %.8f", sampling_setups[i].name,
              mass);
        p_min = fmin(p_min, p);
        p_max = fmax(p_max, p);
    }
    printf("p-values from %.4g to %.4g over %d setups (threshold %.3g)\n", p_min, p_max, count,
           threshold);
    return check_finish("test_sample_chi2");
}

/* Power of the conserving glint and of the residual lobe, through the public API:
 * - CONSERVE: int N_TRT dphi equals the bare lobe's power (1/2) int A(2, h) dh
 *   (the glint adds back what the suppression removes), at eta 1.55 where there
 *   are caustics, at several theta_d, cubic and exact;
 * - RESIDUAL: int N_res dphi equals (1/2) int A(2, h) F T / (1 - F T) dh;
 * - sigma_a = 0: R + TT + TRT (conserve) + residual powers sum to 1 (the Fresnel
 *   cascade F + (1-F)^2 + (1-F)^2 F + (1-F) F^2 = 1 at every h).
 * The right sides integrate tests/reference.h's independent long-double Fresnel
 * and attenuation in gamma_i by Simpson's rule; the left sides integrate the
 * library's S_p cos^2(theta_d) / M_p over phi by Simpson's rule. */
#include <marschner/marschner.h>

#include "check.h"
#include "reference.h"

#define PI 3.14159265358979323846

/* 1/2 int over h of A(2, h) (residual 0) or A(2, h) F T / (1 - F T) (residual 1). */
static long double h_average(int p, int residual, long double eta, long double td,
                             long double sigma)
{
    const int n = 20000;
    long double step = REF_PI / n, sum = 0, ep = ref_eta_prime(eta, td);
    long double st = sinl(td) / eta, ctt = sqrtl(1 - st * st);
    for (int k = 1; k < n; ++k) { /* A = 0 at the grazing ends */
        long double g = -REF_PI / 2 + k * step, h = sinl(g);
        long double w = k % 2 ? 4 : 2, a;
        if (p == 0) {
            a = ref_fresnel(eta, ref_incidence(td, g));
        } else {
            a = ref_attenuation(p, eta, td, sigma, h);
            if (residual) {
                long double f = ref_fresnel(eta, ref_incidence(td, g));
                long double t = expl(-sigma * 2.0L * cosl(asinl(h / ep)) / ctt);
                a *= f * t / (1 - f * t);
            }
        }
        sum += w * a * cosl(g);
    }
    return 0.5L * sum * step / 3.0L;
}

/* int over phi of lobes[lobe] cos^2(theta_d) / M at theta_h = alpha, channel 0,
 * Simpson on n intervals. */
static double phi_integral(const marschner_model_t *m, int lobe, double alpha, double beta,
                           double td)
{
    const int n = 20000;
    double theta_i = alpha - td, theta_r = alpha + td;
    double td_in = 0.5 * (theta_r - theta_i), th_in = 0.5 * (theta_r + theta_i);
    double mp = (double)ref_gaussian(beta, th_in - alpha), cd2 = cos(td_in) * cos(td_in);
    double step = 2 * PI / n, sum = 0;
    for (int k = 0; k <= n; ++k) {
        double phi = -PI + k * step, rgb[3], lobes[9];
        if (marschner_eval_angles(m, theta_i, 0.0, theta_r, phi, rgb, lobes) != MARSCHNER_SUCCESS) {
            CHECK(0, "eval at theta_i %g theta_r %g", theta_i, theta_r);
            return NAN;
        }
        double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        sum += w * lobes[3 * lobe] * cd2 / mp;
    }
    return sum * step / 3.0;
}

static marschner_model_t *make(int32_t mode, uint32_t features, double sigma, int conserve)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = mode;
    p.features = features;
    p.sigma_a[0] = sigma;
    p.glint_mode = conserve ? MARSCHNER_GLINT_CONSERVE : MARSCHNER_GLINT_SCALE;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create");
    return m;
}

/* The defaults' lobe shifts and widths (params.h), for M at its peak. */
static void lobe_shape(int lobe, double *alpha, double *beta)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    *alpha = p.alpha[lobe];
    *beta = p.beta[lobe];
}

static double lobe_power(int32_t mode, int lobe, int residual, double sigma, double td)
{
    double alpha, beta;
    lobe_shape(lobe, &alpha, &beta);
    uint32_t bits[3] = {MARSCHNER_FEATURE_R, MARSCHNER_FEATURE_TT,
                        MARSCHNER_FEATURE_TRT | MARSCHNER_FEATURE_GLINTS};
    uint32_t features = residual ? MARSCHNER_FEATURE_RESIDUAL : bits[lobe];
    if (residual) alpha = 0.0; /* the residual's M is TRT's width, unshifted */
    marschner_model_t *m = make(mode, features, sigma, 1);
    double got = phi_integral(m, lobe, alpha, beta, td);
    marschner_model_destroy(m);
    return got;
}

/* The stiff places of docs/model.md with both options on: finite, non-negative values
 * (a grading scale that underflows once looped for ever). */
static void check_stiff(void)
{
    const double etas[] = {1.0 + 1e-9, 1.16, 1.55, 1e6};
    const double sig[] = {0.0, 5e-324, 1e-300, 1e-3, 1e3, INFINITY};
    const double widths[] = {1e-8, 1e-3, 0.26, 3.0};
    int bad = 0, count = 0;
    for (size_t a = 0; a < 4; ++a)
        for (size_t b = 0; b < 6; ++b)
            for (size_t w = 0; w < 4; ++w)
                for (int mode = 0; mode < 2; ++mode) {
                    marschner_params_t p;
                    MARSCHNER_PARAMS_INIT(&p);
                    p.azimuthal = mode;
                    p.eta = etas[a];
                    if (!mode && p.eta < 1.16) continue; /* the cubic's range */
                    p.sigma_a[0] = p.sigma_a[1] = p.sigma_a[2] = sig[b];
                    p.glint_width = widths[w];
                    p.glint_mode = MARSCHNER_GLINT_CONSERVE;
                    p.features = MARSCHNER_FEATURE_ALL_1_3;
                    p.eccentricity = 0.85;
                    marschner_model_t *m = NULL;
                    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create eta %g", p.eta);
                    for (int i = 0; i <= 12; ++i)
                        for (int k = 0; k <= 12; ++k) {
                            double ti = (i - 6) * (PI / 12.0), tr = -ti * 0.5 + 0.1;
                            double phi = -PI + k * (2.0 * PI / 12.0), rgb[3], lobes[9];
                            if (marschner_eval_angles(m, ti, 0.3, tr, phi, rgb, lobes) != MARSCHNER_SUCCESS) {
                                ++bad;
                                continue;
                            }
                            for (int c = 0; c < 9; ++c) bad += !(isfinite(lobes[c]) && lobes[c] >= 0.0);
                            ++count;
                        }
                    marschner_model_destroy(m);
                }
    CHECK(bad == 0, "stiff places: %d of %d values not finite and >= 0", bad, count);
    printf("stiff places: %d evaluations, %d bad\n", count, bad);
}

int main(void)
{
    check_stiff();
    /* theta_d up to 75 deg: theta_r = alpha_TRT + theta_d stays below 90 deg. */
    const double tds[] = {0, 20, 40, 45, 47, 60, 75};
    const double sigmas[] = {0.0, 0.4, 2.0};
    for (int mode = 0; mode < 2; ++mode) {
        const char *name = mode ? "exact" : "cubic";
        for (size_t a = 0; a < sizeof tds / sizeof *tds; ++a) {
            double td = tds[a] * PI / 180.0;
            for (size_t b = 0; b < 3; ++b) {
                double s = sigmas[b];
                double trt = lobe_power(mode, MARSCHNER_LOBE_TRT, 0, s, td);
                double want = (double)h_average(2, 0, 1.55L, td, s);
                double err = fabs(trt - want) / want;
                /* Seen <= 1e-9: the suppressed lobe's (phi_c - phi)^(3/2) edges limit
                 * Simpson, the quadrature over h is within 6e-9 (test_power). */
                CHECK(err < 1e-7, "%s conserve theta_d %g sigma %g: %.12g against %.12g", name,
                      tds[a], s, trt, want);
                double res = lobe_power(mode, MARSCHNER_LOBE_TRT, 1, s, td);
                double want_res = (double)h_average(2, 1, 1.55L, td, s);
                double err_res = fabs(res - want_res) / want_res;
                CHECK(err_res < 1e-7, "%s residual theta_d %g sigma %g: %.12g against %.12g",
                      name, tds[a], s, res, want_res);
                printf("%s theta_d %4.1f sigma_a %.1f: TRT conserve %.10f (rel %.1e)  residual "
                       "%.10f (rel %.1e)",
                       name, tds[a], s, trt, err, res, err_res);
                if (s == 0.0) {
                    double r = lobe_power(mode, MARSCHNER_LOBE_R, 0, s, td);
                    double tt = lobe_power(mode, MARSCHNER_LOBE_TT, 0, s, td);
                    double total = r + tt + trt + res;
                    CHECK(fabs(total - 1.0) < 1e-7, "%s theta_d %g: R + TT + TRT + residual = %.12g",
                          name, tds[a], total);
                    printf("  R+TT+TRT+res %.12f", total);
                }
                printf("\n");
            }
        }
    }
    return check_finish("test_power_energy");
}

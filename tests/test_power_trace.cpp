// The conserving glint and the residual lobe against the ray-traced fiber
// (tools/marschner-trace, the physical reference): a smooth circular fiber of
// eta 1.55 and sigma_a (0, 0.2, 1) per channel, traced on the specular cone at
// theta_i 0, 30, 60, 80 deg. The traced power of each path class is its share of
// the intercepted power (the energy budget); its standard error comes from the
// binned N(phi) of the batches. Checks:
//  - the model's residual power P (2 pi N_res on the cone) against the traced P3
//    class, within 10% or 3 standard errors;
//  - with CONSERVE, the model's TRT power (int N_TRT dphi) against the traced TRT
//    class, within 3%, cubic and exact.
// Prints the TRT power ratios model/trace for the paper's glint (SCALE, k_G 0.5),
// glints off (the bare lobe) and CONSERVE, and the residual ratios.
#include "tracer.h"

#include <marschner/marschner.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace marschner_trace;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;
const double sigmas[3] = {0.0, 0.2, 1.0};
int failures = 0, checks = 0;

void check(bool ok, const char *what, double got, double want)
{
    ++checks;
    if (!ok) {
        ++failures;
        std::fprintf(stderr, "failed: %s: model %.6g, trace %.6g\n", what, got, want);
    }
}

marschner_model_t *make(int32_t azimuthal, uint32_t features, int32_t glint_mode)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = 1.55;
    for (int c = 0; c < 3; ++c) p.sigma_a[c] = sigmas[c];
    for (int l = 0; l < 3; ++l) p.alpha[l] = 0.0; // M_p(theta_h = 0) is its peak on the cone
    p.azimuthal = azimuthal;
    p.features = features;
    p.glint_mode = glint_mode;
    marschner_model_t *m = nullptr;
    if (marschner_model_create(&p, &m) != MARSCHNER_SUCCESS) {
        std::fprintf(stderr, "model_create failed\n");
        std::exit(1);
    }
    return m;
}

// M at its peak over cos^2 theta_d: what divides S_p into N_p on the cone.
double peak_weight(const marschner_model_t *m, double theta_d)
{
    marschner_params_t p;
    p.size = sizeof p;
    marschner_model_get_params(m, &p);
    double cd = std::cos(theta_d);
    return 1.0 / (std::sqrt(2.0 * pi) * p.beta[MARSCHNER_LOBE_TRT] * cd * cd);
}

// int N_TRT dphi per channel on the cone theta_r = -theta_i, Simpson on n intervals.
void trt_power(const marschner_model_t *m, double theta_i, int n, double out[3])
{
    double w = peak_weight(m, theta_i), step = 2.0 * pi / n;
    out[0] = out[1] = out[2] = 0.0;
    for (int k = 0; k <= n; ++k) {
        double rgb[3], lobes[9], phi = -pi + k * step;
        marschner_eval_angles(m, theta_i, 0.0, -theta_i, phi, rgb, lobes);
        double s = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        for (int c = 0; c < 3; ++c) out[c] += s * lobes[3 * MARSCHNER_LOBE_TRT + c] / w * step / 3.0;
    }
}

// The residual's power 2 pi N_res (uniform in phi).
void residual_power(const marschner_model_t *m, double theta_i, double out[3])
{
    double rgb[3], lobes[9];
    marschner_eval_angles(m, theta_i, 0.0, -theta_i, 0.3, rgb, lobes);
    for (int c = 0; c < 3; ++c)
        out[c] = 2.0 * pi * lobes[3 * MARSCHNER_LOBE_TRT + c] / peak_weight(m, theta_i);
}

// The standard error of class cls's power from the binned N's.
double class_error(const TraceResult &r, int cls, int c)
{
    double dphi = 2.0 * pi / r.binning.phi_bins, v = 0.0;
    for (int k = 0; k < r.binning.phi_bins; ++k) {
        double s = r.sigma[r.index(cls, 0, k, c)] * dphi;
        v += s * s;
    }
    return std::sqrt(v);
}

} // namespace

int main()
{
    const double thetas[] = {0.0, 30.0, 60.0, 80.0};
    const uint32_t trt_glints = MARSCHNER_FEATURE_TRT | MARSCHNER_FEATURE_GLINTS;
    Fiber fiber;
    fiber.eta = 1.55;
    for (int c = 0; c < 3; ++c) fiber.sigma_a[c] = sigmas[c];
    TraceSettings settings;
    settings.rays = 40000;
    settings.seed = 2016;
    settings.max_paths = 1024;
    Binning binning;
    binning.kind = Binning::cone;
    binning.theta_bins = 1;
    binning.phi_bins = 360;
    std::printf("| theta_i | mode | TRT trace | SCALE/trace | bare/trace | CONSERVE/trace |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (double t : thetas) {
        double theta_i = t * deg;
        TraceResult r = trace(fiber, theta_i, 0.0, settings, binning);
        for (int exact = 0; exact < 2; ++exact) {
            const char *mode = exact ? "exact" : "cubic";
            double scale[3], bare[3], conserve[3];
            marschner_model_t *m = make(exact, trt_glints, MARSCHNER_GLINT_SCALE);
            trt_power(m, theta_i, 20000, scale);
            marschner_model_destroy(m);
            m = make(exact, MARSCHNER_FEATURE_TRT, MARSCHNER_GLINT_SCALE);
            trt_power(m, theta_i, 200000, bare); // 1/sqrt peaks: Simpson to ~1e-3
            marschner_model_destroy(m);
            m = make(exact, trt_glints, MARSCHNER_GLINT_CONSERVE);
            trt_power(m, theta_i, 20000, conserve);
            marschner_model_destroy(m);
            for (int c = 0; c < 3; ++c) {
                double traced = r.budget.exited[class_TRT][c];
                std::printf("| %g | %s, sigma_a %g | %.6f | %.4f | %.4f | %.7f |\n", t, mode, sigmas[c],
                            traced, scale[c] / traced, bare[c] / traced, conserve[c] / traced);
                char what[96];
                std::snprintf(what, sizeof what, "CONSERVE TRT power, %s, theta_i %g, sigma_a %g", mode, t,
                              sigmas[c]);
                check(std::fabs(conserve[c] / traced - 1.0) < 0.03, what, conserve[c], traced);
            }
        }
    }
    std::printf("\n| theta_i | sigma_a | P3 trace | its std. error | residual/trace |\n|---|---|---|---|---|\n");
    for (double t : thetas) {
        double theta_i = t * deg;
        TraceResult r = trace(fiber, theta_i, 0.0, settings, binning);
        double res[3];
        marschner_model_t *m = make(MARSCHNER_AZIMUTHAL_CUBIC, MARSCHNER_FEATURE_RESIDUAL,
                                    MARSCHNER_GLINT_SCALE);
        residual_power(m, theta_i, res);
        marschner_model_destroy(m);
        for (int c = 0; c < 3; ++c) {
            double traced = r.budget.exited[class_P3][c], se = class_error(r, class_P3, c);
            std::printf("| %g | %g | %.6g | %.2g | %.6f |\n", t, sigmas[c], traced, se, res[c] / traced);
            char what[96];
            std::snprintf(what, sizeof what, "residual power, theta_i %g, sigma_a %g", t, sigmas[c]);
            double diff = std::fabs(res[c] - traced);
            check(diff < 0.1 * traced || diff < 3.0 * se, what, res[c], traced);
        }
    }
    std::printf("test_power_trace: %d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}

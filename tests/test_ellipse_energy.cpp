// The power of an elliptical fiber's lobes against the ray-traced fiber
// (tools/marschner-trace, the physical reference): a smooth fiber of eta 1.55,
// axis ratio a = 0.85 and 0.71, sigma_a (0, 0.2, 1) per channel, rotations 0 to
// 90 deg, traced on the specular cone at theta_i 0, 30 and 60 deg. The model's power
// of a lobe is int N_p dphi on the cone (the paper's Gaussian M_p with alpha 0, whose
// peak on the cone divides S_p into N_p; the Gaussian takes the beam from the light,
// as the tracer does). Checks:
//  - exact mode's residual (the p >= 3 paths, traced by the library chord by chord
//    and tabulated over the refraction angle and the rotation) against the traced P3
//    class (plus what the trace leaves inside at sigma_a = 0, which leaves sooner or
//    later): within 2 % or 3 standard errors (or 1e-5 of the power), at every rotation;
//  - exact mode's R, TT and bare TRT against their traced classes within 1 % or 3
//    standard errors, so that the furnace's balance is the trace's (the lobes are
//    integrated by adaptive Simpson, which resolves the bare TRT's caustic peaks);
//  - cubic mode's TRT power within 10 % of the exact mode's at every rotation and
//    theta_i (the issue's: the paper's eta* moves the caustics, not the power), and a
//    cubic ellipse with CONSERVE keeps its own bare TRT power within 1e-3.
// Prints the tables of powers and ratios. MARSCHNER_FULL_TESTS=1 traces 4 times the
// rays (run by hand: 100 s here, against 18 s).
#include "tracer.h"

#include <marschner/marschner.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace marschner_trace;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;
const double sigmas[3] = {0.0, 0.2, 1.0};
int failures = 0, checks = 0;

void check(bool ok, const char *what)
{
    ++checks;
    if (!ok) {
        ++failures;
        std::fprintf(stderr, "failed: %s\n", what);
    }
}

marschner_model_t *make(double a, int32_t azimuthal, uint32_t features, int32_t glint_mode)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = 1.55;
    p.eccentricity = a;
    for (int c = 0; c < 3; ++c) p.sigma_a[c] = sigmas[c];
    for (int l = 0; l < 3; ++l) p.alpha[l] = 0.0; // M_p(theta_h = 0) is its peak on the cone
    p.azimuthal = azimuthal;
    p.features = features | MARSCHNER_FEATURE_ECCENTRICITY;
    p.glint_mode = glint_mode;
    marschner_model_t *m = nullptr;
    if (marschner_model_create(&p, &m) != MARSCHNER_SUCCESS) {
        std::fprintf(stderr, "model_create failed\n");
        std::exit(1);
    }
    return m;
}

// M at its peak over cos^2 theta_d, for lobe l: what divides S_p into N_p on the cone.
double peak_weight(const marschner_model_t *m, int l, double theta_d)
{
    marschner_params_t p;
    p.size = sizeof p;
    marschner_model_get_params(m, &p);
    double cd = std::cos(theta_d);
    return 1.0 / (std::sqrt(2.0 * pi) * p.beta[l] * cd * cd);
}

// Lobe `lobe`'s N_p, channel c, on the cone theta_r = -theta_i at relative azimuth phi.
struct lobe_at {
    const marschner_model_t *m;
    int lobe;
    double theta_i, phi_i, weight;
    double operator()(double phi, double out[3]) const
    {
        double rgb[3], lobes[9];
        marschner_eval_angles(m, theta_i, phi_i, -theta_i, phi_i + phi, rgb, lobes);
        for (int c = 0; c < 3; ++c) out[c] = lobes[3 * lobe + c] / weight;
        return out[0] + out[1] + out[2];
    }
};

// Adaptive Simpson on [a, b] (all three channels; refined on their sum), to a relative
// tolerance of the whole: integrates the bare TRT's caustic peaks (integrable, 1/sqrt)
// and the glints without knowing where they are.
void adaptive(const lobe_at &f, double a, double b, const double fa[3], const double fm[3],
              const double fb[3], const double whole[3], double tol, int depth, double out[3])
{
    double m = 0.5 * (a + b), l[3], r[3], left[3], right[3];
    f(0.5 * (a + m), l);
    f(0.5 * (m + b), r);
    double h = (b - a) / 12.0, err = 0.0, size = 0.0;
    for (int c = 0; c < 3; ++c) {
        left[c] = h * (fa[c] + 4 * l[c] + fm[c]);
        right[c] = h * (fm[c] + 4 * r[c] + fb[c]);
        err += std::fabs(left[c] + right[c] - whole[c]);
        size += std::fabs(left[c] + right[c]);
    }
    if (depth <= 0 || err <= 15 * tol || err <= 1e-15 * size) {
        for (int c = 0; c < 3; ++c) out[c] += left[c] + right[c] + (left[c] + right[c] - whole[c]) / 15;
        return;
    }
    adaptive(f, a, m, fa, l, fm, left, tol / 2, depth - 1, out);
    adaptive(f, m, b, fm, r, fb, right, tol / 2, depth - 1, out);
}

// int N_p dphi per channel on the cone theta_r = -theta_i for light from phi_i: 64
// panels, each refined adaptively to 1e-6 absolute. The residual (in TRT's entry,
// alpha 0 and beta_TRT) with lobe = 2 and a model of the residual alone.
void lobe_power(const marschner_model_t *m, int lobe, double theta_i, double phi_i, double out[3])
{
    lobe_at f{m, lobe, theta_i, phi_i, peak_weight(m, lobe, theta_i)};
    out[0] = out[1] = out[2] = 0.0;
    const int panels = 64;
    for (int k = 0; k < panels; ++k) {
        double a = -pi + 2 * pi * k / panels, b = a + 2 * pi / panels, fa[3], fm[3], fb[3], whole[3];
        f(a, fa);
        f(0.5 * (a + b), fm);
        f(b, fb);
        for (int c = 0; c < 3; ++c) whole[c] = (b - a) / 6 * (fa[c] + 4 * fm[c] + fb[c]);
        adaptive(f, a, b, fa, fm, fb, whole, 1e-6 / panels, 30, out);
    }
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
    const char *full_env = std::getenv("MARSCHNER_FULL_TESTS");
    bool full = full_env && std::strcmp(full_env, "0") != 0;
    const double axes[] = {0.85, 0.71};
    const double rotations[] = {0, 15, 30, 45, 60, 75, 90};
    const double thetas[] = {0, 30, 60};
    TraceSettings settings;
    settings.rays = full ? 400000 : 100000;
    settings.seed = 2027;
    settings.max_paths = 1024;
    Binning binning;
    binning.kind = Binning::cone;
    binning.theta_bins = 1;
    binning.phi_bins = 180;
    std::printf("| a | theta_i | rotation | sigma_a | R, TT, TRT exact/trace | P3 trace | residual/trace |"
                " TRT cubic/exact | cubic CONSERVE/bare |\n|---|---|---|---|---|---|---|---|---|\n");
    for (double a : axes) {
        // The models depend on a alone: made once for every theta_i and rotation.
        // glints off: the bare lobes, whose power the trace tallies
        marschner_model_t *exact = make(a, MARSCHNER_AZIMUTHAL_EXACT,
                                        MARSCHNER_FEATURE_R | MARSCHNER_FEATURE_TT |
                                            MARSCHNER_FEATURE_TRT,
                                        MARSCHNER_GLINT_SCALE);
        marschner_model_t *res = make(a, MARSCHNER_AZIMUTHAL_EXACT, MARSCHNER_FEATURE_RESIDUAL,
                                      MARSCHNER_GLINT_SCALE);
        marschner_model_t *cubic = make(a, MARSCHNER_AZIMUTHAL_CUBIC, MARSCHNER_FEATURE_TRT,
                                        MARSCHNER_GLINT_SCALE);
        marschner_model_t *cubic_c = make(a, MARSCHNER_AZIMUTHAL_CUBIC,
                                          MARSCHNER_FEATURE_TRT | MARSCHNER_FEATURE_GLINTS,
                                          MARSCHNER_GLINT_CONSERVE);
        for (double t : thetas)
            for (double rot : rotations) {
                double theta_i = t * deg, phi_i = -rot * deg; // a tracer rotation psi is phi_i = -psi
                Fiber fiber;
                fiber.eta = 1.55;
                fiber.axis_ratio = a;
                fiber.rotation = rot * deg;
                for (int c = 0; c < 3; ++c) fiber.sigma_a[c] = sigmas[c];
                TraceResult r = trace(fiber, theta_i, 0.0, settings, binning);
                double pw[3][3], p_res[3], p_cubic[3], p_cubic_c[3];
                for (int l = 0; l < 3; ++l) lobe_power(exact, l, theta_i, phi_i, pw[l]);
                lobe_power(res, 2, theta_i, phi_i, p_res);
                lobe_power(cubic, 2, theta_i, phi_i, p_cubic);
                lobe_power(cubic_c, 2, theta_i, phi_i, p_cubic_c);
                for (int c = 0; c < 3; ++c) {
                    double traced[3], se[3];
                    for (int l = 0; l < 3; ++l) {
                        traced[l] = r.budget.exited[l][c];
                        se[l] = class_error(r, l, c);
                    }
                    double p3 = r.budget.exited[class_P3][c] + (sigmas[c] == 0 ? r.budget.residual[c] : 0);
                    double p3_se = class_error(r, class_P3, c);
                    std::printf("| %g | %g | %g | %g | %.4f, %.4f, %.4f | %.5f | %.4f | %.4f | %.6f |\n", a,
                                t, rot, sigmas[c], pw[0][c] / traced[0], pw[1][c] / traced[1],
                                pw[2][c] / traced[2], p3, p_res[c] / p3, p_cubic[c] / pw[2][c],
                                p_cubic_c[c] / p_cubic[c]);
                    char what[160];
                    for (int l = 0; l < 3; ++l) {
                        std::snprintf(what, sizeof what,
                                      "a %g theta_i %g rotation %g sigma_a %g: lobe %d power %.6g, traced %.6g +- %.2g",
                                      a, t, rot, sigmas[c], l, pw[l][c], traced[l], se[l]);
                        double d = std::fabs(pw[l][c] - traced[l]);
                        check(d <= 0.01 * traced[l] || d <= 3 * se[l], what);
                    }
                    std::snprintf(what, sizeof what,
                                  "a %g theta_i %g rotation %g sigma_a %g: residual %.6g, traced P3 %.6g +- %.2g",
                                  a, t, rot, sigmas[c], p_res[c], p3, p3_se);
                    double d = std::fabs(p_res[c] - p3);
                    // 1e-5 of the intercepted power: below it (sigma_a 1, P3 ~ 4e-5) the
                    // s quadrature's 128 nodes resolve the few absorbing paths left to 3 %
                    check(d <= 0.02 * p3 || d <= 3 * p3_se || d <= 1e-5, what);
                    std::snprintf(what, sizeof what,
                                  "a %g theta_i %g rotation %g sigma_a %g: cubic TRT %.6g, exact %.6g",
                                  a, t, rot, sigmas[c], p_cubic[c], pw[2][c]);
                    if (pw[2][c] > 1e-9) check(std::fabs(p_cubic[c] / pw[2][c] - 1) <= 0.1, what);
                    std::snprintf(what, sizeof what,
                                  "a %g theta_i %g rotation %g sigma_a %g: cubic CONSERVE %.6g, bare %.6g",
                                  a, t, rot, sigmas[c], p_cubic_c[c], p_cubic[c]);
                    if (p_cubic[c] > 1e-9) check(std::fabs(p_cubic_c[c] / p_cubic[c] - 1) <= 1e-3, what);
                }
            }
        marschner_model_destroy(exact);
        marschner_model_destroy(res);
        marschner_model_destroy(cubic);
        marschner_model_destroy(cubic_c);
    }
    std::printf("test_ellipse_energy: %d checks, %d failed\n", checks, failures);
    return failures ? 1 : 0;
}

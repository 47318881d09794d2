// The fit's statistics, on tables the library makes at known parameters with
// Gaussian noise of known deviation (so the truth is known independently of the
// fit): every parameter within 3 sigma of the truth on a large table, and over
// many seeds the fraction within 1 sigma near the 68.3% an honest sigma gives.
// Then the bundled measured table (argv[1]) fitted from different starts.
#include <cmath>
#include <cstdio>
#include <string>

#include "fit.h"
#include "synthetic.h"

using namespace marschner_fit;

namespace {

int failures = 0;

void check(bool ok, const std::string &what)
{
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    failures += !ok;
}

constexpr double kDeg = 3.14159265358979323846 / 180.0;

marschner_params_t truth_params()
{
    marschner_params_t t;
    MARSCHNER_PARAMS_INIT(&t);
    t.eta = 1.57;
    t.sigma_a[0] = 0.35, t.sigma_a[1] = 0.9, t.sigma_a[2] = 1.6;
    t.alpha[0] = -5.5 * kDeg;
    t.beta[0] = 8.5 * kDeg;
    marschner_params_tie_lobes(&t);
    return t;
}

// Six free parameters (eta, sigma_a, alpha_R, beta_R) from the library's defaults.
ParameterSet six_free()
{
    ParameterSet s = ParameterSet::defaults(MARSCHNER_AZIMUTHAL_CUBIC);
    s.state[MARSCHNER_PARAM_ETA] = State::free;
    return s;
}

double truth_of(const marschner_params_t &t, int k)
{
    ParameterSet s = ParameterSet::defaults(MARSCHNER_AZIMUTHAL_CUBIC);
    const double v[kParamCount] = {t.eta, t.sigma_a[0], t.sigma_a[1], t.sigma_a[2], t.eccentricity,
                                   t.alpha[0], t.alpha[1], t.alpha[2], t.beta[0], t.beta[1],
                                   t.beta[2], t.glint_scale, t.glint_width, t.glint_fade,
                                   t.glint_limit};
    (void)s;
    return v[k];
}

void recovery()
{
    marschner_params_t truth = truth_params();
    FitOptions o;
    o.jackknife = false; // these check Ceres' covariance, right when the model is
    // One large table: every free parameter within 3 sigma.
    {
        Data d = synthesize(truth, 20000, 0.02, 1e-3, 1);
        FitResult f = fit(d, {six_free()}, o);
        check(f.covariance_ok, "large table: covariance computed");
        for (int k : f.free) {
            double z = (f.params.value[k] - truth_of(truth, k)) / f.covariance_stddev[k];
            char line[160];
            std::snprintf(line, sizeof line, "large table: %s = %.6g, truth %.6g, sigma %.3g, z = %.2f",
                          param_info(k).name, f.params.value[k], truth_of(truth, k), f.covariance_stddev[k], z);
            check(std::fabs(z) < 3.0, line);
        }
        check(std::fabs(f.residual_variance - 1.0) < 0.05,
              "large table: residual variance " + std::to_string(f.residual_variance) +
                  " within 0.05 of 1 (the noise's own)");
    }
    // Many seeds: the fraction of |fit - truth| < 1 sigma.
    const int seeds = 200;
    int within1 = 0, beyond3 = 0, total = 0;
    for (int seed = 100; seed < 100 + seeds; ++seed) {
        Data d = synthesize(truth, 600, 0.02, 1e-3, static_cast<uint64_t>(seed));
        FitResult f = fit(d, {six_free()}, o);
        if (!f.covariance_ok) {
            check(false, "seed " + std::to_string(seed) + ": covariance");
            continue;
        }
        for (int k : f.free) {
            double z = std::fabs(f.params.value[k] - truth_of(truth, k)) / f.covariance_stddev[k];
            within1 += z < 1.0;
            beyond3 += z >= 3.0;
            ++total;
        }
    }
    double fraction = static_cast<double>(within1) / total;
    // Binomial deviation of the fraction for `total` independent checks; the six
    // parameters of one fit are correlated, so the tolerance takes 3 deviations of
    // `seeds` checks, the number of independent fits.
    double sd = std::sqrt(0.6827 * (1 - 0.6827) / seeds);
    char line[200];
    std::snprintf(line, sizeof line,
                  "coverage over %d seeds x 6 parameters: %.3f within 1 sigma (expected 0.683 +- %.3f, "
                  "3 binomial deviations of %d fits)", seeds, fraction, 3 * sd, seeds);
    check(std::fabs(fraction - 0.6827) <= 3 * sd, line);
    // 0.27% of normal deviates pass 3 sigma: 3.2 expected in 1200; Poisson allows 9
    // (P(> 9) = 0.2%).
    check(beyond3 <= 9, "beyond 3 sigma: " + std::to_string(beyond3) + " of " +
                            std::to_string(total) + " (expected about 3, at most 9)");
}

void bundled(const std::string &path)
{
    Data d = load_tables({path}, Weights::none, 1.0);
    FitOptions o;
    o.jackknife = false;
    ParameterSet a = ParameterSet::defaults(MARSCHNER_AZIMUTHAL_CUBIC);
    ParameterSet b = a;
    b.value[MARSCHNER_PARAM_ALPHA_R] = -1.0 * kDeg;
    b.value[MARSCHNER_PARAM_BETA_R] = 12.0 * kDeg;
    for (int c = 0; c < 3; ++c) b.value[MARSCHNER_PARAM_SIGMA_A_R + c] = 2.0;
    ParameterSet c = a;
    c.value[MARSCHNER_PARAM_ALPHA_R] = -12.0 * kDeg;
    c.value[MARSCHNER_PARAM_BETA_R] = 3.0 * kDeg;
    for (int q = 0; q < 3; ++q) c.value[MARSCHNER_PARAM_SIGMA_A_R + q] = 0.1;
    FitResult fa = fit(d, {a}, o), fb = fit(d, {b}, o), fc = fit(d, {c}, o);
    for (int k : fa.free) {
        double worst = std::max(std::fabs(fb.params.value[k] - fa.params.value[k]),
                                std::fabs(fc.params.value[k] - fa.params.value[k]));
        char line[200];
        std::snprintf(line, sizeof line,
                      "bundled table: %s = %.6g from three starts, spread %.2g = %.3f sigma (< 0.01)",
                      param_info(k).name, fa.params.value[k], worst, worst / fa.covariance_stddev[k]);
        check(fa.covariance_ok && worst < 0.01 * fa.covariance_stddev[k], line);
    }
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: test-fit data/brown-fiber.csv\n");
        return 2;
    }
    recovery();
    bundled(argv[1]);
    std::printf("test-fit: %d failed\n", failures);
    return failures ? 1 : 0;
}

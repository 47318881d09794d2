// The fit against fibers of known truth: six fibers (and a seventh, light one) traced by marschner-trace
// (argv[1]) at different absorption, tilt, roughness and cross section, each
// fitted with the defaults (sigma_a, alpha_R, beta_R free; eta and a fixed at
// the fiber's). Every sigma_a channel must lie within 3 reported sigma (the
// jackknife's) of the traced truth; the fractions within 1 and 3 sigma are
// printed for both the jackknife and Ceres' covariance, and no parameter of
// them may be flagged undetermined. The truth is the tracer's input,
// independent of the model. The fast form (the default run) fits the circular
// fibers, one elliptical one (brown) and the light one; the full form (--full,
// .ci/run) all seven: each elliptical fiber takes some 20 s, its models
// tabulating their TRT power.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>

#include "fit.h"
#include "report.h"

using namespace marschner_fit;

namespace {

int failures = 0;

void check(bool ok, const std::string &what)
{
    std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
    failures += !ok;
}

struct Fiber {
    const char *name;
    double sigma_a[3];
    double tilt, roughness, axis_ratio; // degrees, degrees, minor over major
};

// Blond (the issue's), brown, dark, red, elliptical, auburn and elliptical.
const Fiber kFibers[6] = {
    {"blond", {0.2, 0.35, 0.7}, -5.0, 8.0, 1.0},
    {"brown", {0.5, 0.8, 1.4}, -3.0, 5.0, 0.9},
    {"dark", {1.5, 2.2, 3.2}, -7.0, 10.0, 1.0},
    {"red", {0.4, 1.0, 1.8}, -6.0, 7.0, 1.0},
    // 0.85, above the cubic TRT map's fold at a = 0.83: below it each model the fit
    // makes tabulates its power over phi, 1.3 s a model (docs/fit.md, "Cost").
    {"oval", {0.3, 0.5, 0.9}, -4.0, 9.0, 0.85},
    {"auburn", {0.3, 0.6, 1.1}, -8.0, 6.0, 0.9},
};
const bool kInFastForm[6] = {true, true, true, true, false, false};
// A very light fiber, where the fit is biased beyond the jackknife's reach
// (docs/fit.md, "What recovers means"): its figures are printed, and only the
// misfit warning is required.
const Fiber kLight = {"light", {0.1, 0.15, 0.3}, -2.0, 6.0, 0.85};

} // namespace

int main(int argc, char **argv)
{
    bool full = argc == 4 && std::string(argv[3]) == "--full";
    if (argc != 3 && !full) {
        std::fprintf(stderr, "usage: test-fit-traced MARSCHNER_TRACE WORKDIR [--full]\n");
        return 2;
    }
    std::string trace = argv[1], work = argv[2];
    const char *incident = "-30,0,30";
    mkdir(work.c_str(), 0755);
    int within1[2] = {0, 0}, within3[2] = {0, 0}, total = 0;
    for (int n = 0; n < 7; ++n) {
        const Fiber &f = n < 6 ? kFibers[n] : kLight;
        if (n < 6 && !full && !kInFastForm[n]) continue;
        bool counted = n < 6;
        std::string path = work + "/" + f.name + ".csv";
        char command[1024];
        // theta_i at 3 directions, 40k rays each, 36 x 36 bins (about 0.5 s).
        std::snprintf(command, sizeof command,
                      "'%s' --sigma-a %g,%g,%g --tilt %g --roughness %g --axis-ratio %g "
                      "--theta-i %s --rays 40000 --theta-bins 36 --phi-bins 36 --quiet "
                      "--threads 1 '%s'",
                      trace.c_str(), f.sigma_a[0], f.sigma_a[1], f.sigma_a[2], f.tilt,
                      f.roughness, f.axis_ratio, incident, path.c_str());
        if (std::system(command) != 0) {
            check(false, std::string(f.name) + ": the tracer failed: " + command);
            continue;
        }
        Data d = load_tables({path}, kDefaultWeights, 1.0);
        ParameterSet start = ParameterSet::defaults(MARSCHNER_AZIMUTHAL_CUBIC);
        start.value[MARSCHNER_PARAM_ECCENTRICITY] = f.axis_ratio;
        FitResult r = fit(d, {start}, FitOptions());
        check(r.jackknife_groups >= kMinGroups,
              std::string(f.name) + ": jackknife over " + std::to_string(r.jackknife_groups) +
                  " " + r.jackknife_note);
        for (int c = 0; c < 3; ++c) {
            int k = MARSCHNER_PARAM_SIGMA_A_R + c;
            double err = r.params.value[k] - f.sigma_a[c];
            double zj = err / r.jackknife_stddev[k], zc = err / r.covariance_stddev[k];
            if (counted) {
                within1[0] += std::fabs(zj) < 1, within3[0] += std::fabs(zj) < 3;
                within1[1] += std::fabs(zc) < 1, within3[1] += std::fabs(zc) < 3;
                ++total;
            }
            char line[256];
            std::snprintf(line, sizeof line,
                          "%s: %s = %.4f, truth %.3f, jackknife sigma %.4f (z %.2f), Ceres "
                          "sigma %.4f (z %.1f)",
                          f.name, param_info(k).name, r.params.value[k], f.sigma_a[c],
                          r.jackknife_stddev[k], zj, r.covariance_stddev[k], zc);
            if (counted) check(std::fabs(zj) < 3.0, line);
            else std::printf("  (not required) %s\n", line);
        }
        std::printf("  %s: alpha_R %.3f deg (tilt %g), beta_R %.3f deg (roughness %g), reduced "
                    "chi-square %.3g\n",
                    f.name, r.params.value[MARSCHNER_PARAM_ALPHA_R] * 180 / M_PI, f.tilt,
                    r.params.value[MARSCHNER_PARAM_BETA_R] * 180 / M_PI, f.roughness,
                    r.reduced_chi_square);
        // Every parameter of these fibers is determined: the check of undetermined
        // parameters (fit.h) flags none of them.
        std::string flagged;
        for (int k : r.free)
            if (r.undetermined[k]) flagged += std::string(" ") + param_info(k).name;
        char sig[160];
        std::snprintf(sig, sizeof sig, " (Jacobian sigma of sigma_a: %.3g, %.3g, %.3g)",
                      r.jacobian_stddev[MARSCHNER_PARAM_SIGMA_A_R],
                      r.jacobian_stddev[MARSCHNER_PARAM_SIGMA_A_G],
                      r.jacobian_stddev[MARSCHNER_PARAM_SIGMA_A_B]);
        check(flagged.empty(), std::string(f.name) + ": no parameter flagged undetermined" +
                                   (flagged.empty() ? "" : ":" + flagged) + sig);
        // The tracer's table has sigma columns and the model misses it far beyond them.
        std::vector<std::string> w = fit_warnings(d, r, MARSCHNER_AZIMUTHAL_CUBIC);
        bool warned = false, misfit = false;
        for (const auto &s : w) {
            warned = warned || s.find("reduced chi-square") != std::string::npos;
            misfit = misfit || s.find("jackknife sigma is") != std::string::npos;
        }
        if (!counted) check(misfit, "light: the jackknife sigma is warned to exceed Ceres' 3 times");
        check(!(r.reduced_chi_square > 2.0) || warned,
              std::string(f.name) + ": a reduced chi-square above 2 is warned about");
    }
    std::printf("coverage of sigma_a over %d channels: jackknife %d within 1 sigma, %d within 3; "
                "Ceres %d within 1, %d within 3\n",
                total, within1[0], within3[0], within1[1], within3[1]);
    std::printf("test-fit-traced: %d failed\n", failures);
    return failures ? 1 : 0;
}

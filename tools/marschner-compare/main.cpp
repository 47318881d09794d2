// marschner-compare: the model against the traced fiber. For smooth fibers on
// a grid of theta_i, sigma_a and axis ratio a, compares the model's N_p(phi)
// with the tracer's, lobe by lobe and in total, and quantifies docs/model.md's
// corrections from their formulas against the trace (docs/tracer.md).
#include "cli.h"
#include "output_files.h"
#include "table.h"
#include "tracer.h"
#include "share_dir.h"

#include <marschner/marschner.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

using namespace marschner_trace;
namespace tables = marschner_tables;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;
constexpr int lobe_count = MARSCHNER_LOBE_COUNT;
const char *const lobe_names[lobe_count] = {"R", "TT", "TRT"};
constexpr double beta_r = 5.0 * deg; // any width: M is divided out again

// Ways of evaluating the model, one row each in the error tables: the
// azimuthal modes, with and without the glint. Another mode is one more entry.
struct ModelMode {
    const char *name;
    std::function<void(marschner_params_t &)> configure;
};

const std::vector<ModelMode> &model_modes()
{
    static const std::vector<ModelMode> modes = {
        {"cubic", [](marschner_params_t &) {}},
        // The glint's lobe removed and its suppression narrowed to nothing:
        // the cubic's own TRT with its caustic left in.
        {"cubic, no glint", [](marschner_params_t &p) {
             p.glint_scale = 0.0;
             p.glint_width = 1e-6;
         }},
        {"exact", [](marschner_params_t &p) { p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT; }},
        {"exact, no glint", [](marschner_params_t &p) {
             p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
             p.glint_scale = 0.0;
             p.glint_width = 1e-6;
         }},
    };
    return modes;
}

// A library call that failed: the run fails (exit 1).
void check(marschner_result_t r, const char *what)
{
    if (r != MARSCHNER_SUCCESS)
        throw std::runtime_error(std::string(what) + ": " + marschner_result_message(r));
}

struct Case {
    double theta_i, phi_i, axis_ratio; // radians, radians, 1
};

// Per lobe (R, TT, TRT, then the total) and channel: what one case measured.
struct CaseErrors {
    double lobe_energy_trace[lobe_count][3];
    double rel_l1[lobe_count + 1][3]; // L1 of model - trace over the lobe's (total's) power
    double p3_share[3];               // power in p >= 3 over the total
};

// The model's N_p per bin, averaged over `sub` points in each bin: S_p cos^2
// theta_d / M_p(theta_h) on the specular cone, where theta_h = 0 and, with
// alpha = 0, M_p(0) = 1 / (sqrt(2 pi) beta_p).
std::vector<double> model_n(const marschner_params_t &base, const ModelMode &mode, const Case &cs,
                            const double sigma_a[3], int bins, int sub)
{
    marschner_params_t p = base;
    p.eta = 1.55;
    for (int c = 0; c < 3; ++c) p.sigma_a[c] = sigma_a[c];
    p.eccentricity = cs.axis_ratio;
    p.alpha[MARSCHNER_LOBE_R] = 0.0;
    p.beta[MARSCHNER_LOBE_R] = beta_r;
    check(marschner_params_tie_lobes(&p), "tie lobes");
    mode.configure(p);
    marschner_model_t *m = nullptr;
    check(marschner_model_create(&p, &m), "model");
    size_t n = static_cast<size_t>(bins) * sub;
    std::vector<double> ti(n, cs.theta_i), pi_(n, cs.phi_i), tr(n, -cs.theta_i), pr(n), rgb(3 * n),
        lobes(9 * n);
    for (size_t j = 0; j < n; ++j) pr[j] = cs.phi_i - pi + (j + 0.5) * 2.0 * pi / n;
    check(marschner_eval_angles_batch(m, n, ti.data(), pi_.data(), tr.data(), pr.data(), rgb.data(),
                                      lobes.data()),
          "eval");
    marschner_model_destroy(m);
    double cos_td = std::cos(cs.theta_i);
    std::vector<double> out(static_cast<size_t>(lobe_count) * bins * 3, 0.0);
    for (size_t j = 0; j < n; ++j) {
        // The bin of phi_r in (-pi, pi], as the tracer bins it.
        double phr = std::remainder(pr[j], 2.0 * pi);
        int k = std::clamp(static_cast<int>(std::ceil((phr + pi) / (2.0 * pi) * bins)) - 1, 0, bins - 1);
        for (int l = 0; l < lobe_count; ++l) {
            double m_peak = 1.0 / (std::sqrt(2.0 * pi) * p.beta[l]);
            for (int c = 0; c < 3; ++c)
                out[(static_cast<size_t>(l) * bins + k) * 3 + c] +=
                    lobes[9 * j + 3 * l + c] * cos_td * cos_td / m_peak / sub;
        }
    }
    return out;
}

CaseErrors compare(const TraceResult &r, const std::vector<double> &model, int bins)
{
    CaseErrors e{};
    double dphi = 2.0 * pi / bins;
    for (int c = 0; c < 3; ++c) {
        double total = 0.0, total_l1 = 0.0;
        for (int k = 0; k < bins; ++k) total += r.value[r.index(class_all, 0, k, c)] * dphi;
        for (int l = 0; l < lobe_count; ++l) {
            double energy = 0.0, l1 = 0.0;
            for (int k = 0; k < bins; ++k) {
                double t = r.value[r.index(l, 0, k, c)];
                energy += t * dphi;
                l1 += std::fabs(model[(static_cast<size_t>(l) * bins + k) * 3 + c] - t) * dphi;
            }
            e.lobe_energy_trace[l][c] = energy;
            e.rel_l1[l][c] = energy > 0.0 ? l1 / energy : 0.0;
        }
        for (int k = 0; k < bins; ++k) {
            double m = 0.0;
            for (int l = 0; l < lobe_count; ++l) m += model[(static_cast<size_t>(l) * bins + k) * 3 + c];
            total_l1 += std::fabs(m - r.value[r.index(class_all, 0, k, c)]) * dphi;
        }
        e.rel_l1[lobe_count][c] = total_l1 / total;
        double p3 = 0.0;
        for (int k = 0; k < bins; ++k) p3 += r.value[r.index(class_P3, 0, k, c)] * dphi;
        e.p3_share[c] = p3 / total;
    }
    return e;
}

double median(std::vector<double> v)
{
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Unpolarised Fresnel from index n1 into n2 at cos(incidence) c.
double fresnel(double n1, double n2, double c)
{
    double s2 = (n1 / n2) * (n1 / n2) * (1.0 - c * c);
    if (s2 >= 1.0) return 1.0;
    double ct = std::sqrt(1.0 - s2);
    double rs = (n1 * c - n2 * ct) / (n1 * c + n2 * ct);
    double rp = (n2 * c - n1 * ct) / (n2 * c + n1 * ct);
    return 0.5 * (rs * rs + rp * rp);
}

// The paper's 2D Fresnel with eta'' put into Snell's law as well (docs/model.md's
// warning): the s part with eta', the p part with eta'' in both places.
double fresnel_eta_pp_snell(double eta_p, double eta_pp, double c)
{
    double fs = 1.0, fp = 1.0;
    double ss = (1.0 - c * c) / (eta_p * eta_p);
    if (ss < 1.0) {
        double ct = std::sqrt(1.0 - ss), rs = (c - eta_p * ct) / (c + eta_p * ct);
        fs = rs * rs;
    }
    double sp = (1.0 - c * c) / (eta_pp * eta_pp);
    if (sp < 1.0) {
        double ct = std::sqrt(1.0 - sp), rp = (eta_pp * c - ct) / (eta_pp * c + ct);
        fp = rp * rp;
    }
    return 0.5 * (fs + fp);
}

// Power of lobe p of a smooth circular fiber, (1/2) integral of A(p, h) dh,
// with exact Snell (Bravais), the 3D Fresnel, and the internal path per chord
// given by `chord(gamma_t)` in the normal plane (divided by cos theta_t in 3D).
double lobe_power(int p, double eta, double theta, double sigma_a,
                  const std::function<double(double)> &chord,
                  const std::function<double(double, double)> &fresnel_r)
{
    const int n = 20000;
    double sd = std::sin(theta), cd = std::cos(theta);
    double eta_p = std::sqrt(eta * eta - sd * sd) / cd;
    double cos_tt = std::sqrt(1.0 - sd * sd / (eta * eta));
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
        double h = -1.0 + (j + 0.5) * 2.0 / n;
        double gi = std::asin(h), gt = std::asin(h / eta_p);
        if (p == 0) {
            sum += fresnel_r(cd * std::cos(gi), std::cos(gi));
            continue;
        }
        double f_in = fresnel(1.0, eta, cd * std::cos(gi));
        double f_out = fresnel(eta, 1.0, cos_tt * std::cos(gt));
        double t = std::exp(-sigma_a * chord(gt) / cos_tt);
        sum += (1.0 - f_in) * (1.0 - f_out) * std::pow(f_out, p - 1) * std::pow(t, p);
    }
    return sum / n; // (1/2) * sum * (2/n)
}

std::string case_label(const Case &c)
{
    char buf[96];
    std::snprintf(buf, sizeof buf, "theta%g_a%g_phi%g", c.theta_i / deg, c.axis_ratio, c.phi_i / deg);
    return buf;
}

// The curve files of one case, in the order write_curves writes them.
std::vector<std::string> curve_names(const Case &cs)
{
    std::vector<std::string> names;
    std::string base = case_label(cs);
    for (int cls = 0; cls <= class_all; ++cls)
        names.push_back(base + "-trace-" + path_class_name(cls) + ".csv");
    for (int l = 0; l < lobe_count; ++l) names.push_back(base + "-model-" + lobe_names[l] + ".csv");
    return names;
}

// Writes each curve to its temporary file (marschner_tools::OutputFiles).
void write_curves(const marschner_tools::OutputFiles &files, const std::string &dir, const Case &cs,
                  const TraceResult &r, const std::vector<double> &model, const double sigma_a[3], int bins)
{
    auto write = [&](const std::string &name, const std::string &source, const std::string &lobe,
                     const std::function<double(int, int)> &value, const std::function<double(int, int)> &sigma) {
        tables::Table t;
        t.set("source", source);
        t.set("quantity", "N");
        t.set("units", "1/rad");
        t.set("lobe", lobe);
        char s[96];
        std::snprintf(s, sizeof s, "%.17g,%.17g,%.17g", sigma_a[0], sigma_a[1], sigma_a[2]);
        t.set("sigma_a", s);
        t.set("eta", "1.55");
        std::snprintf(s, sizeof s, "%.17g", cs.axis_ratio);
        t.set("axis_ratio", s);
        t.has_sigma = true;
        for (int k = 0; k < bins; ++k) {
            tables::Sample x;
            x.theta_i = cs.theta_i / deg;
            x.phi_i = cs.phi_i / deg;
            x.theta_r = 0.0 - cs.theta_i / deg;
            x.phi_r = -180.0 + (k + 0.5) * 360.0 / bins;
            for (int c = 0; c < 3; ++c) {
                x.value[c] = value(k, c);
                x.sigma[c] = sigma(k, c);
            }
            t.samples.push_back(x);
        }
        tables::WriteOptions wo;
        wo.significant_digits = 9;
        tables::write_table(files.temporary(dir + "/" + name), t, wo);
    };
    std::string base = case_label(cs);
    auto zero = [](int, int) { return 0.0; };
    for (int cls = 0; cls <= class_all; ++cls)
        write(base + "-trace-" + path_class_name(cls) + ".csv", "marschner-trace", path_class_name(cls),
              [&](int k, int c) { return r.value[r.index(cls, 0, k, c)]; },
              [&](int k, int c) { return r.sigma[r.index(cls, 0, k, c)]; });
    for (int l = 0; l < lobe_count; ++l)
        write(base + "-model-" + lobe_names[l] + ".csv", "libmarschner cubic", lobe_names[l],
              [&](int k, int c) { return model[(static_cast<size_t>(l) * bins + k) * 3 + c]; }, zero);
}

const char *const usage =
    "usage: marschner-compare [--rays N] [--bins N] [--curves DIR] [--seed N]\n"
    "Prints the model's error against the traced smooth fiber, per lobe and in\n"
    "total, on a grid of theta_i, sigma_a (one per channel) and axis ratio a,\n"
    "and what docs/model.md's corrections change. --curves writes N(phi) of trace\n"
    "and model as tables for plotting (scripts/plot-compare.py).\n"
    "docs/model.md states the model and its accuracy against the traced fiber\n"
    MARSCHNER_SHARE_NOTE;

int run(int argc, char **argv)
{
    namespace cli = marschner_tools;
    uint64_t rays = 200000, seed = 1;
    int bins = 180;
    std::string curves;
    for (int k = 1; k < argc; ++k) {
        std::string a = argv[k];
        auto value = [&]() -> std::string {
            if (k + 1 >= argc) cli::missing_value(a);
            return argv[++k];
        };
        if (a == "-h" || a == "--help") {
            std::fputs(usage, stdout);
            return CLI_EXIT_SUCCESS;
        } else if (a == "--rays") {
            rays = static_cast<uint64_t>(cli::count(a, value(), 1000, 100000000));
        } else if (a == "--bins") {
            bins = static_cast<int>(cli::count(a, value(), 8, 3600));
        } else if (a == "--seed") {
            seed = static_cast<uint64_t>(cli::count(a, value(), 0, 1LL << 62));
        } else if (a == "--curves") {
            curves = value();
        } else if (!a.empty() && a[0] == '-') {
            cli::unknown_option(a);
        } else {
            throw cli::UsageError("unexpected argument '" + a + "' (--help lists the options)");
        }
    }

    // sigma_a per channel: clear, light brown, dark.
    const double sigma_a[3] = {0.0, 0.5, 2.0};
    const double eta = 1.55;
    std::vector<Case> cases;
    for (double t : {0.0, 20.0, 40.0, 60.0})
        for (double a : {1.0, 0.9, 0.8}) {
            if (a == 1.0)
                cases.push_back({t * deg, 0.0, a});
            else
                for (double p : {0.0, 45.0, 90.0}) cases.push_back({t * deg, p * deg, a});
        }

    marschner_params_t base;
    check(marschner_params_init(&base, sizeof base), "params");
    Fiber fiber;
    fiber.eta = eta;
    for (int c = 0; c < 3; ++c) fiber.sigma_a[c] = sigma_a[c];
    TraceSettings settings;
    settings.rays = rays;
    settings.seed = seed;
    Binning binning;
    binning.kind = Binning::cone;
    binning.phi_bins = bins;

    // Every curve file or none, checked before the traces start.
    std::vector<std::string> curve_paths;
    if (!curves.empty())
        for (const Case &cs : cases)
            if (cs.phi_i == 0.0)
                for (const std::string &name : curve_names(cs)) curve_paths.push_back(curves + "/" + name);
    marschner_tools::OutputFiles files({}, curve_paths);

    const auto &modes = model_modes();
    std::vector<std::vector<CaseErrors>> errors(modes.size());
    std::vector<TraceResult> traces;

    std::printf("# libmarschner %s against marschner-trace: smooth fiber, eta %.2f, sigma_a = "
                "%g / %g / %g (channels R / G / B), %llu rays, %d bins of phi\n\n",
                marschner_version_string(), eta, sigma_a[0], sigma_a[1], sigma_a[2],
                static_cast<unsigned long long>(rays), bins);
    std::printf("## Each case: relative L1 error of N_p (model - trace, over the traced lobe's power)\n\n");
    std::printf("| theta_i | a | phi_i | sigma_a | mode | R | TT | TRT | total | p>=3 share |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (const Case &cs : cases) {
        fiber.axis_ratio = cs.axis_ratio;
        TraceResult r = trace(fiber, cs.theta_i, cs.phi_i, settings, binning);
        for (size_t m = 0; m < modes.size(); ++m) {
            std::vector<double> model = model_n(base, modes[m], cs, sigma_a, bins, 8);
            CaseErrors e = compare(r, model, bins);
            errors[m].push_back(e);
            for (int c = 0; c < 3; ++c)
                std::printf("| %g | %g | %g | %g | %s | %.4f | %.4f | %.4f | %.4f | %.4f |\n",
                            cs.theta_i / deg, cs.axis_ratio, cs.phi_i / deg, sigma_a[c], modes[m].name,
                            e.rel_l1[0][c], e.rel_l1[1][c], e.rel_l1[2][c], e.rel_l1[3][c],
                            e.p3_share[c]);
            if (m == 0 && !curves.empty() && cs.phi_i == 0.0) {
                try {
                    write_curves(files, curves, cs, r, model, sigma_a, bins);
                } catch (const std::exception &e) {
                    throw std::runtime_error(files.user_message(e.what()));
                }
            }
        }
        traces.push_back(r);
    }

    // Summary: median and worst over cases and channels; lobes carrying under
    // 1e-3 of the power (TT, TRT at sigma_a = 2 and grazing) are left out.
    std::printf("\n## Summary: relative L1 error of N_p, median / worst over the grid\n\n");
    std::printf("| mode | fibers | R | TT | TRT | total (with p>=3) |\n|---|---|---|---|---|---|\n");
    for (size_t m = 0; m < modes.size(); ++m)
        for (int group = 0; group < 2; ++group) {
            std::printf("| %s | %s |", modes[m].name, group == 0 ? "circular (a = 1)" : "elliptical (a = 0.9, 0.8)");
            for (int l = 0; l <= lobe_count; ++l) {
                std::vector<double> v;
                double worst = 0.0;
                std::string where;
                for (size_t i = 0; i < cases.size(); ++i) {
                    if ((cases[i].axis_ratio == 1.0) != (group == 0)) continue;
                    for (int c = 0; c < 3; ++c) {
                        if (l < lobe_count && errors[m][i].lobe_energy_trace[l][c] < 1e-3) continue;
                        double x = errors[m][i].rel_l1[l][c];
                        v.push_back(x);
                        if (x > worst) {
                            worst = x;
                            char buf[96];
                            std::snprintf(buf, sizeof buf, "theta_i %g, a %g, phi_i %g, sigma_a %g",
                                          cases[i].theta_i / deg, cases[i].axis_ratio,
                                          cases[i].phi_i / deg, sigma_a[c]);
                            where = buf;
                        }
                    }
                }
                std::printf(" %.3f / %.3f (%s) |", median(v), worst, where.c_str());
            }
            std::printf("\n");
        }

    // What the corrections change, against the trace's lobe powers (circular).
    std::printf("\n## Corrections: lobe power from the formulas against the trace (a = 1)\n\n");
    std::printf("Absorption per chord: the chord 2 cos(gamma_t) against the paper's 2 (1 + cos 2 gamma_t);\n"
                "Fresnel: the 3D form (= docs/model.md's 2D form) against eta'' in Snell's law too.\n"
                "Relative error of each lobe power against the trace's.\n\n");
    std::printf("| theta_i | lobe | sigma_a | trace | chord | paper's | Fresnel 3D | eta'' in Snell |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    auto chord = [](double gt) { return 2.0 * std::cos(gt); };
    auto paper = [](double gt) { return 2.0 * (1.0 + std::cos(2.0 * gt)); };
    for (size_t i = 0; i < cases.size(); ++i) {
        const Case &cs = cases[i];
        if (cs.axis_ratio != 1.0) continue;
        const TraceResult &r = traces[i];
        double sd = std::sin(cs.theta_i), cd = std::cos(cs.theta_i);
        double eta_p = std::sqrt(eta * eta - sd * sd) / cd, eta_pp = eta * eta / eta_p;
        auto f3 = [&](double cos_chi, double) { return fresnel(1.0, eta, cos_chi); };
        auto f2w = [&](double, double cos_g) { return fresnel_eta_pp_snell(eta_p, eta_pp, cos_g); };
        double traced_r = r.budget.exited[class_R][0];
        double pr3 = lobe_power(0, eta, cs.theta_i, 0.0, chord, f3);
        double pr2 = lobe_power(0, eta, cs.theta_i, 0.0, chord, f2w);
        std::printf("| %g | R | any | %.5f | | | %+.2e | %+.2e |\n", cs.theta_i / deg, traced_r,
                    pr3 / traced_r - 1.0, pr2 / traced_r - 1.0);
        for (int p = 1; p <= 2; ++p)
            for (int c = 1; c < 3; ++c) {
                double tr = r.budget.exited[p][c];
                double pc = lobe_power(p, eta, cs.theta_i, sigma_a[c], chord, f3);
                double pp = lobe_power(p, eta, cs.theta_i, sigma_a[c], paper, f3);
                std::printf("| %g | %s | %g | %.5f | %+.2e | %+.2e | | |\n", cs.theta_i / deg,
                            lobe_names[p], sigma_a[c], tr, pc / tr - 1.0, pp / tr - 1.0);
            }
    }
    std::printf("\nMissing paths: p >= 3 carries %.2f%% to %.2f%% of the scattered power over the "
                "grid (sigma_a = 0), %.2f%% to %.2f%% at sigma_a = 0.5.\n",
                [&] { double v = 1; for (auto &e : errors[0]) v = std::min(v, e.p3_share[0]); return 100 * v; }(),
                [&] { double v = 0; for (auto &e : errors[0]) v = std::max(v, e.p3_share[0]); return 100 * v; }(),
                [&] { double v = 1; for (auto &e : errors[0]) v = std::min(v, e.p3_share[1]); return 100 * v; }(),
                [&] { double v = 0; for (auto &e : errors[0]) v = std::max(v, e.p3_share[1]); return 100 * v; }());
    files.commit();
    return CLI_EXIT_SUCCESS;
}

} // namespace

int main(int argc, char **argv)
{
    try {
        return run(argc, argv);
    } catch (const marschner_tools::UsageError &e) {
        std::fprintf(stderr, "marschner-compare: %s\n", e.what());
        return CLI_EXIT_USAGE;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "marschner-compare: %s\n", e.what());
        return CLI_EXIT_FAILURE;
    }
}

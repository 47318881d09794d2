#include "report.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <tuple>
#include <sys/wait.h>
#include <unistd.h>

#include "table.h"

namespace marschner_fit {

namespace {

constexpr double kPi = 3.14159265358979323846;
const char *const kLobeNames[3] = {"R", "TT", "TRT"};

struct Evaluation {
    std::vector<double> rgb, lobes;
};

Evaluation evaluate(const Data &data, const FitResult &fit, int32_t azimuthal)
{
    marschner_params_t p = fit.params.to_params(azimuthal);
    marschner_model_t *model = nullptr;
    if (marschner_model_create(&p, &model) != MARSCHNER_SUCCESS)
        throw FitError("the fitted parameters do not make a model");
    Evaluation e;
    e.rgb.resize(3 * data.size());
    e.lobes.resize(9 * data.size());
    marschner_result_t rc = marschner_eval_angles_batch(
        model, data.size(), data.theta_i.data(), data.phi_i.data(), data.theta_r.data(),
        data.phi_r.data(), e.rgb.data(), e.lobes.data());
    marschner_model_destroy(model);
    if (rc != MARSCHNER_SUCCESS) throw FitError(marschner_result_message(rc));
    return e;
}

// Writes text to path (the caller's temporary file: marschner-fit renames all of
// its outputs into place at once, tools/common/output_files.h).
void write_text_file(const std::string &path, const std::string &text)
{
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f) throw marschner_tables::TableError(path + ": cannot open for writing: " + std::strerror(errno));
    bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    int err = errno;
    if (std::fclose(f) != 0 && ok) ok = false, err = errno;
    if (!ok) throw marschner_tables::TableError(path + ": write error: " + std::strerror(err));
}

std::string number(double x)
{
    std::ostringstream o;
    o << std::setprecision(17) << x;
    return o.str();
}

} // namespace

ResidualSummary summarize_residuals(const Data &data, const FitResult &fit, int32_t azimuthal)
{
    Evaluation e = evaluate(data, fit, azimuthal);
    ResidualSummary s;
    double sum_all = 0, sum[3] = {0, 0, 0};
    for (size_t i = 0; i < data.size(); ++i) {
        int dominant = 0;
        double best = -1;
        for (int p = 0; p < 3; ++p) {
            double v = e.lobes[9 * i + 3 * p] + e.lobes[9 * i + 3 * p + 1] + e.lobes[9 * i + 3 * p + 2];
            if (v > best) best = v, dominant = p;
        }
        for (int c = 0; c < 3; ++c) {
            double r = (e.rgb[3 * i + c] - data.value[3 * i + c]) / data.sigma[3 * i + c];
            sum_all += r * r;
            sum[dominant] += r * r;
            s.all.max = std::max(s.all.max, std::fabs(r));
            s.lobe[dominant].max = std::max(s.lobe[dominant].max, std::fabs(r));
            ++s.all.count;
            ++s.lobe[dominant].count;
        }
    }
    s.all.rms = std::sqrt(sum_all / static_cast<double>(s.all.count));
    for (int p = 0; p < 3; ++p)
        s.lobe[p].rms = s.lobe[p].count ? std::sqrt(sum[p] / static_cast<double>(s.lobe[p].count)) : 0;
    return s;
}

std::vector<std::string> fit_warnings(const Data &data, const FitResult &fit, int32_t azimuthal)
{
    std::vector<std::string> w;
    auto fmt = [](double x) { return (std::ostringstream() << std::setprecision(3) << x).str(); };
    // chi^2/dof has a deviation of sqrt(2/dof), under 0.03 for any table of
    // a thousand samples: 2 is far beyond chance, the misfit itself.
    if (std::isfinite(fit.reduced_chi_square) && fit.reduced_chi_square > 2.0)
        w.push_back("reduced chi-square " + fmt(fit.reduced_chi_square) +
                    " against the tables' own errors: the model does not explain these data "
                    "within them (the residuals are " + fmt(std::sqrt(fit.reduced_chi_square)) +
                    " times the errors); quote the jackknife sigma");
    if (!data.error.empty() && !data.weighted && !std::isfinite(fit.reduced_chi_square))
        w.push_back("the reduced chi-square could not be computed");
    const double deg = kPi / 180.0;
    auto value = [&](int k) { return fit.params.value[k]; };
    auto is_free = [&](int k) { return fit.params.state[k] == State::free; };
    for (int k : fit.free) {
        const ParamInfo &info = param_info(k);
        double lo = lower_bound(k, azimuthal), hi = info.upper;
        double near = 1e-6 * (hi - lo);
        if (value(k) <= lo + near || value(k) >= hi - near)
            w.push_back(std::string(info.name) + " ended at its bound " +
                        fmt(to_display(k, value(k) <= lo + near ? lo : hi)) + display_unit(k) +
                        ": the data push it out of the physical range");
        if (fit.undetermined[k]) {
            // The largest of its sigmas, which made it undetermined.
            double largest = 0;
            for (double x : {fit.jacobian_stddev[k], fit.covariance_stddev[k], fit.jackknife_stddev[k]})
                if (std::isfinite(x)) largest = std::max(largest, x);
            w.push_back(std::string(info.name) + " is not determined by these data: " +
                        (std::isinf(fit.jacobian_stddev[k])
                             ? std::string("the cost is flat along it")
                             : "its one sigma " + fmt(to_display(k, largest)) + display_unit(k) +
                                   " exceeds its size") +
                        ", so its value " + fmt(to_display(k, value(k))) + display_unit(k) +
                        " is arbitrary and no sigma is given (null in the JSON); fix it (--fix " +
                        info.name + " --start " + info.name + "=V) or add data that constrain it "
                        "(more incident angles, or a table where it matters)");
            continue;
        }
        double jk = fit.jackknife_stddev[k], cs = fit.covariance_stddev[k];
        if (std::isfinite(jk) && std::isfinite(cs) && jk > 3.0 * cs)
            w.push_back(std::string(info.name) + ": the jackknife sigma is " + fmt(jk / cs) +
                        " times Ceres' (the misfit, not the noise, limits it)");
    }
    // Plausible hair (Marschner et al. 2003, table 1): alpha_R -10 to -5 deg,
    // beta_R 5 to 10 deg, TT and TRT shifted and widened in fixed ratios.
    for (int k : {MARSCHNER_PARAM_ALPHA_R, MARSCHNER_PARAM_ALPHA_TT, MARSCHNER_PARAM_ALPHA_TRT})
        if (is_free(k) && std::fabs(value(k)) > 15.0 * deg)
            w.push_back(std::string(param_info(k).name) + " = " + fmt(value(k) / deg) +
                        " deg: a cuticle tilt beyond 15 deg is implausible for hair");
    for (int k : {MARSCHNER_PARAM_BETA_R, MARSCHNER_PARAM_BETA_TT, MARSCHNER_PARAM_BETA_TRT})
        if (is_free(k) && value(k) < 1.0 * deg)
            w.push_back(std::string(param_info(k).name) + " = " + fmt(value(k) / deg) +
                        " deg: narrower than any measured fiber's roughness");
    double beta_r = value(MARSCHNER_PARAM_BETA_R);
    if ((is_free(MARSCHNER_PARAM_BETA_TRT) || is_free(MARSCHNER_PARAM_BETA_TT)) &&
        (value(MARSCHNER_PARAM_BETA_TRT) < beta_r / 4 || value(MARSCHNER_PARAM_BETA_TT) < beta_r / 8))
        w.push_back("beta_TT = " + fmt(value(MARSCHNER_PARAM_BETA_TT) / deg) + ", beta_TRT = " +
                    fmt(value(MARSCHNER_PARAM_BETA_TRT) / deg) + " deg against beta_R = " +
                    fmt(beta_r / deg) + " deg: the paper has beta_R/2 and 2 beta_R; below "
                    "beta_R/8 and beta_R/4 the lobes are trading places");
    return w;
}

void print_report(std::ostream &out, const RunInfo &run, const Data &data, const FitResult &fit,
                  const ResidualSummary &res)
{
    const StartResult &best = fit.starts[fit.best];
    out << "marschner-fit: " << data.size() << " samples from";
    for (const auto &t : run.tables) out << " " << t;
    out << "\n  " << fit.residuals << " residuals (3 channels a sample), "
        << (data.weighted ? "each divided by its table sigma" : "unweighted (1/sr)") << "; "
        << fit.free.size() << " free parameters; azimuthal "
        << (run.azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? "exact" : "cubic") << "; loss " << run.loss;
    if (run.loss != "none") out << " (scale " << run.loss_scale << ")";
    out << "\n\n";
    out << "  parameter        value         +- 1 sigma     (Ceres)        start          state\n";
    for (int k = 0; k < kParamCount; ++k) {
        const ParamInfo &info = param_info(k);
        char line[256];
        double v = to_display(k, fit.params.value[k]);
        double s0 = to_display(k, best.start.value[k]);
        std::string state = fit.params.state[k] == State::free   ? "free"
                            : fit.params.state[k] == State::fixed ? "fixed"
                                                                  : std::string("tied to ") +
                                                                        param_info(info.tied_to).name;
        if (fit.params.state[k] == State::free) {
            bool at_bound = fit.params.value[k] <= lower_bound(k, run.azimuthal) ||
                            fit.params.value[k] >= info.upper;
            if (at_bound) state += " (at its bound)";
            auto shown = [&](double x) {
                return std::isfinite(x)
                           ? (std::ostringstream() << std::setprecision(3) << to_display(k, x)).str()
                           : std::string("-");
            };
            std::string sd = fit.undetermined[k] ? "undetermined" : shown(fit.jackknife_stddev[k]);
            std::string cs = fit.undetermined[k] ? "" : "(" + shown(fit.covariance_stddev[k]) + ")";
            std::snprintf(line, sizeof line, "  %-14s %12.6g%-4s %-14s %-14s %12.6g   %s\n", info.name,
                          v, display_unit(k), sd.c_str(), cs.c_str(), s0, state.c_str());
        } else {
            std::snprintf(line, sizeof line, "  %-14s %12.6g%-4s %-14s %-14s %12s   %s\n", info.name, v,
                          display_unit(k), "", "", "", state.c_str());
        }
        out << line;
    }
    if (fit.jackknife_groups)
        out << "  (one sigma: a delete-one jackknife over " << fit.jackknife_groups << " "
            << fit.jackknife_note << ", which includes the model's misfit)\n";
    else
        out << "  jackknife: " << fit.jackknife_note << "\n";
    if (!fit.covariance_note.empty()) out << "  Ceres' uncertainties: " << fit.covariance_note << "\n";
    out << "  (Ceres: its covariance times the residual variance " << std::setprecision(4)
        << fit.residual_variance << ", the cost per degree of freedom; it takes the residuals "
        << "as independent noise)\n";
    if (std::isfinite(fit.reduced_chi_square))
        out << "  reduced chi-square against the tables' errors: " << std::setprecision(4)
            << fit.reduced_chi_square << "\n";
    bool any = false;
    for (size_t a = 0; a < fit.correlation.size(); ++a)
        for (size_t b = a + 1; b < fit.correlation.size(); ++b)
            if (std::fabs(fit.correlation[a][b]) >= 0.5) {
                if (!any) out << "  strongly correlated pairs (|r| >= 0.5):";
                any = true;
                out << " " << param_info(fit.covariance_free[a]).name << "/"
                    << param_info(fit.covariance_free[b]).name
                    << " " << std::setprecision(3) << fit.correlation[a][b] << ";";
            }
    out << (any ? "\n" : "  no pair correlated beyond |r| = 0.5\n");

    out << "\n  cost (1/2 sum of robustified squared residuals): initial " << std::setprecision(6)
        << best.initial_cost << ", final " << best.final_cost << "\n";
    if (fit.starts.size() > 1) {
        double lo = 1e300, hi = 0;
        for (const auto &s : fit.starts)
            if (s.usable) lo = std::min(lo, s.final_cost), hi = std::max(hi, s.final_cost);
        out << "  starts: " << fit.starts.size() << ", best is start " << fit.best + 1
            << "; final costs from " << lo << " to " << hi << "\n";
    }
    int total_iterations = 0;
    for (const auto &s : fit.starts) total_iterations += s.iterations;
    out << "  iterations: " << best.iterations << " (best start; " << total_iterations
        << " over all starts); termination " << best.termination << "\n";
    out << "  residuals" << (data.weighted ? " in sigma" : " in 1/sr") << ": rms "
        << std::setprecision(4) << res.all.rms << ", max " << res.all.max << " over "
        << res.all.count << "\n";
    for (int p = 0; p < 3; ++p)
        out << "    where " << std::left << std::setw(3) << kLobeNames[p] << std::right
            << " dominates: rms " << std::setprecision(4) << res.lobe[p].rms << ", max "
            << res.lobe[p].max << " over " << res.lobe[p].count << "\n";
    out << "  wall time: " << std::setprecision(3) << fit.seconds << " s\n";
    for (const std::string &w : fit_warnings(data, fit, run.azimuthal))
        out << "  warning: " << w << "\n";
}

void write_params_json(const std::string &path, const RunInfo &run, const FitResult &fit)
{
    marschner_params_t p = fit.params.to_params(run.azimuthal);
    std::ostringstream o;
    auto triple = [](const double *v) {
        return "[" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + "]";
    };
    o << "{\n  \"format\": \"marschner-params\",\n  \"format_version\": 2,\n"
      << "  \"azimuthal\": \"" << (run.azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? "exact" : "cubic")
      << "\",\n  \"eta\": " << number(p.eta) << ",\n  \"sigma_a\": " << triple(p.sigma_a)
      << ",\n  \"eccentricity\": " << number(p.eccentricity) << ",\n  \"alpha\": " << triple(p.alpha)
      << ",\n  \"beta\": " << triple(p.beta) << ",\n  \"glint_scale\": " << number(p.glint_scale)
      << ",\n  \"glint_width\": " << number(p.glint_width) << ",\n  \"glint_fade\": "
      << number(p.glint_fade) << ",\n  \"glint_limit\": " << number(p.glint_limit)
      << ",\n  \"longitudinal\": \""
      << (p.longitudinal == MARSCHNER_LONGITUDINAL_DEON ? "deon" : "gaussian")
      << "\",\n  \"glint_mode\": \""
      << (p.glint_mode == MARSCHNER_GLINT_CONSERVE ? "conserve" : "scale")
      << "\",\n  \"features\": " << p.features;
    // The sigma to quote (docs/fit.md, "The parameter file"): the jackknife's when
    // it was computed, else Ceres'; null for a parameter the data do not determine.
    bool jackknife = fit.jackknife_groups > 0;
    const char *method = jackknife ? "jackknife" : fit.covariance_ok ? "covariance" : "none";
    auto sigma_or_null = [&](int k, double sigma) {
        return fit.undetermined[k] || !std::isfinite(sigma) ? std::string("null") : number(sigma);
    };
    for (int k : fit.free)
        o << ",\n  \"stddev_" << param_info(k).name << "\": "
          << sigma_or_null(k, jackknife ? fit.jackknife_stddev[k] : fit.covariance_stddev[k]);
    o << ",\n  \"fit_stddev_method\": \"" << method << "\",\n  \"fit_undetermined\": [";
    bool first = true;
    for (int k : fit.free)
        if (fit.undetermined[k]) {
            o << (first ? "" : ", ") << "\"" << param_info(k).name << "\"";
            first = false;
        }
    o << "]";
    for (int k : fit.free)
        o << ",\n  \"fit_covariance_stddev_" << param_info(k).name
          << "\": " << sigma_or_null(k, fit.covariance_stddev[k]);
    o << ",\n  \"fit_jackknife_groups\": " << fit.jackknife_groups
      << ",\n  \"fit_final_cost\": " << number(fit.starts[fit.best].final_cost)
      << ",\n  \"fit_residual_variance\": " << number(fit.residual_variance)
      << ",\n  \"fit_residuals\": " << fit.residuals << "\n}\n";
    write_text_file(path, o.str());
}

namespace {

struct CurvePoint {
    std::string incident, panel;
    double x;
    size_t sample;
};

std::vector<CurvePoint> curve_points(const Data &data)
{
    // Group by incident direction (degrees, rounded to 1e-6 for the key).
    std::map<std::pair<long long, long long>, std::vector<size_t>> groups;
    auto key = [](double rad) { return std::llround(rad * 180.0 / kPi * 1e6); };
    for (size_t i = 0; i < data.size(); ++i)
        groups[{key(data.theta_i[i]), key(data.phi_i[i])}].push_back(i);
    std::vector<CurvePoint> out;
    for (const auto &g : groups) {
        double ti = data.theta_i[g.second[0]], pi = data.phi_i[g.second[0]];
        std::ostringstream name;
        name << "theta_i " << std::setprecision(4) << ti * 180 / kPi << " phi_i " << pi * 180 / kPi;
        // The theta_r nearest the specular cone and the phi_r nearest phi_i.
        double best_t = 1e9, best_p = 1e9, tr0 = 0, pr0 = 0;
        for (size_t i : g.second) {
            if (std::fabs(data.theta_r[i] + ti) < best_t) best_t = std::fabs(data.theta_r[i] + ti), tr0 = data.theta_r[i];
            double dp = std::remainder(data.phi_r[i] - pi, 2 * kPi);
            if (std::fabs(dp) < best_p) best_p = std::fabs(dp), pr0 = data.phi_r[i];
        }
        std::ostringstream pa, pb;
        pa << "phi_r at theta_r " << std::setprecision(4) << tr0 * 180 / kPi;
        pb << "theta_r at phi_r " << std::setprecision(4) << pr0 * 180 / kPi;
        for (size_t i : g.second) {
            if (data.theta_r[i] == tr0) out.push_back({name.str(), pa.str(), data.phi_r[i] * 180 / kPi, i});
            if (data.phi_r[i] == pr0) out.push_back({name.str(), pb.str(), data.theta_r[i] * 180 / kPi, i});
        }
    }
    std::stable_sort(out.begin(), out.end(), [](const CurvePoint &a, const CurvePoint &b) {
        return std::tie(a.incident, a.panel, a.x) < std::tie(b.incident, b.panel, b.x);
    });
    return out;
}

std::string curves_text(const Data &data, const FitResult &fit, int32_t azimuthal)
{
    Evaluation e = evaluate(data, fit, azimuthal);
    std::ostringstream o;
    o << "incident,panel,x_deg,data_R,data_G,data_B,sigma_R,sigma_G,sigma_B,fit_R,fit_G,fit_B\n";
    o << std::setprecision(9);
    for (const CurvePoint &c : curve_points(data)) {
        o << c.incident << "," << c.panel << "," << c.x;
        for (int c3 = 0; c3 < 3; ++c3) o << "," << data.value[3 * c.sample + c3];
        for (int c3 = 0; c3 < 3; ++c3) o << "," << (data.weighted ? data.sigma[3 * c.sample + c3] : 0.0);
        for (int c3 = 0; c3 < 3; ++c3) o << "," << e.rgb[3 * c.sample + c3];
        o << "\n";
    }
    return o.str();
}

// The plotting script, run by /usr/bin/python3 from its standard input:
const char *const kPython = "/usr/bin/python3";

// argv[1] the curves CSV, argv[2] the PNG to write. Exit code 3: no matplotlib.
const char *const kPlotScript = R"PY(
import csv, sys
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)
rows = list(csv.DictReader(open(sys.argv[1])))
incidents = list(dict.fromkeys(r["incident"] for r in rows))
fig, axes = plt.subplots(len(incidents), 2, figsize=(11, 3.2 * len(incidents)), squeeze=False)
for i, inc in enumerate(incidents):
    panels = sorted(dict.fromkeys(r["panel"] for r in rows if r["incident"] == inc))
    for j, panel in enumerate(panels[:2]):
        ax = axes[i][j]
        pts = [r for r in rows if r["incident"] == inc and r["panel"] == panel]
        x = [float(r["x_deg"]) for r in pts]
        for ch, colour in zip("RGB", ("tab:red", "tab:green", "tab:blue")):
            ax.errorbar(x, [float(r["data_" + ch]) for r in pts],
                        yerr=[float(r["sigma_" + ch]) for r in pts], fmt="o", ms=3,
                        color=colour, alpha=0.6, label="data " + ch)
            ax.plot(x, [float(r["fit_" + ch]) for r in pts], "-", color=colour, label="fit " + ch)
        ax.set_title(inc + ": S against " + panel, fontsize=9)
        ax.set_xlabel(panel.split()[0] + " (deg)")
        ax.set_ylabel("S (1/sr)")
axes[0][0].legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=90, format="png")
)PY";

} // namespace

void write_curves_csv(const std::string &path, const Data &data, const FitResult &fit,
                      int32_t azimuthal)
{
    write_text_file(path, curves_text(data, fit, azimuthal));
}

bool curves_png_available()
{
    if (access(kPython, X_OK) != 0) return false;
    std::string command = std::string(kPython) + " -c 'import matplotlib' >/dev/null 2>&1";
    return std::system(command.c_str()) == 0;
}

void write_curves_png(const std::string &png_path, const Data &data, const FitResult &fit,
                      int32_t azimuthal)
{
    if (png_path.find('\'') != std::string::npos)
        throw UsageError(png_path + ": a plot path may not contain a single quote");
    std::string csv = png_path + ".csv"; // the script's input, beside the PNG, removed after
    write_text_file(csv, curves_text(data, fit, azimuthal));
    std::string command = std::string(kPython) + " - '" + csv + "' '" + png_path + "'";
    FILE *pipe = popen(command.c_str(), "w");
    if (!pipe) {
        std::remove(csv.c_str());
        throw marschner_tables::TableError(png_path + ": cannot run " + kPython);
    }
    std::fputs(kPlotScript, pipe);
    int status = pclose(pipe);
    std::remove(csv.c_str());
    int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code != 0)
        throw marschner_tables::TableError(png_path + ": the plot failed (python exit " +
                                           std::to_string(code) + ")");
}

} // namespace marschner_fit

// marschner-fit: fits the model's parameters to measured tables (docs/fit.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <glog/logging.h>

#include "fit.h"
#include "parameters.h"
#include "output_files.h"
#include "report.h"
#include "synthetic.h"
#include "table.h"
#include "share_dir.h"

using namespace marschner_fit;

namespace {

const char *const kUsage = R"(usage: marschner-fit [options] TABLE.csv|TABLE.exr ...
Fits the Marschner model's parameters to tables of S (docs/tables.md).
By default alpha_R, beta_R and sigma_a (R, G, B) are free, the TT and TRT lobes
tied to R (alpha_TT = -alpha_R/2, alpha_TRT = -3 alpha_R/2, beta_TT = beta_R/2,
beta_TRT = 2 beta_R) and the rest fixed at the library's defaults.
  --free NAMES          free these parameters (a tied lobe becomes untied)
  --fix NAMES           hold these at their start value
  --tie NAMES           tie these TT/TRT lobe parameters to the R lobe (the default)
  --start NAME=V,...    start values; angles in degrees
      NAMES: eta, sigma_a (all three), sigma_a_R, sigma_a_G, sigma_a_B, eccentricity (a),
             alpha_R, alpha_TT, alpha_TRT, beta_R, beta_TT, beta_TRT, glint_scale (k_G),
             glint_width (w_c), glint_fade, glint_limit; comma-separated
  --azimuthal cubic|exact   the model's exit-angle mode (default cubic)
  --loss huber|cauchy|none  robust loss (default huber)   --loss-scale X (default 3 sigma)
  --weights none|auto|sigma residuals in 1/sr (default none: weighting a traced table
                            by its sigma chases the faintest bins, docs/fit.md), or divided
                            by the tables' sigma (auto: when every table has them)
                            --sigma-floor X (default 1: a sigma is at least X times the
                            median positive sigma of its channel)
  --glint-starts on|off     several starts over k_G and w_c when either is free (default on)
  --max-iterations N (default 100)   --threads N (default 1)   --no-covariance
  --no-jackknife            skip the jackknife over incident directions (the
                            uncertainty with the model's misfit; one fit per group)
  --output FILE.json        write the fitted parameters (docs/fit.md)
  --plot FILE.png           data against fit (matplotlib via /usr/bin/python3; without it
                            the curves go to FILE.csv instead)
  --curves FILE.csv         the curves of data against fit as CSV
  --bench N,N,...           no tables: time fits of N synthetic samples with six free
                            parameters (eta, sigma_a, alpha_R, beta_R); --repeats R (default 3)
Example: marschner-fit data/brown-fiber.csv --output fit.json
)" MARSCHNER_SHARE_NOTE;

std::vector<std::string> split(const std::string &text, char sep)
{
    std::vector<std::string> out;
    std::stringstream s(text);
    std::string item;
    while (std::getline(s, item, sep)) out.push_back(item);
    if (!text.empty() && text.back() == sep) out.push_back("");
    return out;
}

double parse_double(const std::string &flag, const std::string &text)
{
    return marschner_tools::number(flag, text);
}

long parse_count(const std::string &flag, const std::string &text, long lo, long hi)
{
    return static_cast<long>(marschner_tools::count(flag, text, lo, hi));
}

// The indices a name stands for ("sigma_a" is all three channels).
std::vector<int> indices_of(const std::string &flag, const std::string &name)
{
    if (name == "sigma_a")
        return {MARSCHNER_PARAM_SIGMA_A_R, MARSCHNER_PARAM_SIGMA_A_G, MARSCHNER_PARAM_SIGMA_A_B};
    int k = param_index(name);
    if (k < 0) throw UsageError(flag + ": unknown parameter '" + name + "' (--help lists them)");
    return {k};
}

struct Options {
    std::vector<std::string> tables;
    FitOptions fit;
    Weights weights = kDefaultWeights;
    double sigma_floor = 1.0;
    bool glint_starts = true;
    std::string output, plot, curves;
    std::vector<size_t> bench;
    int repeats = 3;
    ParameterSet params;
    std::set<int> started;
};

Options parse(int argc, char **argv)
{
    Options o;
    std::vector<std::pair<std::string, std::string>> state_flags, start_flags;
    for (int a = 1; a < argc; ++a) {
        std::string flag = argv[a];
        auto value = [&]() -> std::string {
            if (a + 1 >= argc) marschner_tools::missing_value(flag);
            return argv[++a];
        };
        if (flag == "--help" || flag == "-h") {
            std::cout << kUsage;
            std::exit(0);
        } else if (flag == "--free" || flag == "--fix" || flag == "--tie") {
            state_flags.emplace_back(flag, value());
        } else if (flag == "--start") {
            start_flags.emplace_back(flag, value());
        } else if (flag == "--azimuthal") {
            o.fit.azimuthal = marschner_tools::word(flag, value(), {"cubic", "exact"}) == 0
                                  ? MARSCHNER_AZIMUTHAL_CUBIC
                                  : MARSCHNER_AZIMUTHAL_EXACT;
        } else if (flag == "--loss") {
            static const std::vector<const char *> losses{"huber", "cauchy", "none"};
            o.fit.loss = losses[static_cast<size_t>(marschner_tools::word(flag, value(), losses))];
        } else if (flag == "--loss-scale") {
            o.fit.loss_scale = parse_double(flag, value());
            if (!(o.fit.loss_scale > 0)) throw UsageError("--loss-scale: must be > 0, got " + std::string(argv[a]));
        } else if (flag == "--no-jackknife") {
            o.fit.jackknife = false;
        } else if (flag == "--weights") {
            static const Weights kinds[3] = {Weights::none, Weights::automatic, Weights::sigma};
            o.weights = kinds[marschner_tools::word(flag, value(), {"none", "auto", "sigma"})];
        } else if (flag == "--sigma-floor") {
            o.sigma_floor = parse_double(flag, value());
            if (!(o.sigma_floor > 0)) throw UsageError("--sigma-floor: must be > 0, got " + std::string(argv[a]));
        } else if (flag == "--glint-starts") {
            o.glint_starts = marschner_tools::word(flag, value(), {"on", "off"}) == 0;
        } else if (flag == "--max-iterations") {
            o.fit.max_iterations = static_cast<int>(parse_count(flag, value(), 1, 100000));
        } else if (flag == "--threads") {
            o.fit.threads = static_cast<int>(parse_count(flag, value(), 1, 256));
        } else if (flag == "--no-covariance") {
            o.fit.covariance = false;
        } else if (flag == "--output") {
            o.output = value();
        } else if (flag == "--plot") {
            o.plot = value();
        } else if (flag == "--curves") {
            o.curves = value();
        } else if (flag == "--bench") {
            for (const std::string &n : split(value(), ','))
                o.bench.push_back(static_cast<size_t>(parse_count(flag, n, 100, 10000000))); // 1e7 samples: about 1 GB
        } else if (flag == "--repeats") {
            o.repeats = static_cast<int>(parse_count(flag, value(), 1, 1000));
        } else if (!flag.empty() && flag[0] == '-') {
            marschner_tools::unknown_option(flag);
        } else {
            o.tables.push_back(flag);
        }
    }

    o.params = ParameterSet::defaults(o.fit.azimuthal);
    // Each parameter may be named by one state flag only.
    std::map<int, std::string> named;
    for (const auto &[flag, list] : state_flags)
        for (const std::string &name : split(list, ','))
            for (int k : indices_of(flag, name)) {
                auto it = named.find(k);
                if (it != named.end() && it->second != flag)
                    throw UsageError(std::string("contradictory flags: ") + param_info(k).name +
                                     " is given to both " + it->second + " and " + flag);
                named[k] = flag;
                if (flag == "--tie" && param_info(k).tied_to < 0)
                    throw UsageError(std::string("--tie: ") + param_info(k).name +
                                     " is not a TT or TRT lobe parameter; only those tie to R");
                o.params.state[k] = flag == "--free" ? State::free
                                    : flag == "--fix" ? State::fixed
                                                      : State::tied;
            }
    for (const auto &[flag, list] : start_flags)
        for (const std::string &item : split(list, ',')) {
            auto eq = item.find('=');
            if (eq == std::string::npos)
                throw UsageError("--start takes NAME=VALUE, got '" + item + "'");
            std::string name = item.substr(0, eq);
            double v = parse_double("--start " + name, item.substr(eq + 1));
            for (int k : indices_of(flag, name)) {
                if (o.params.state[k] == State::tied)
                    throw UsageError(std::string("contradictory flags: --start ") + param_info(k).name +
                                     " while it is tied to " + param_info(param_info(k).tied_to).name +
                                     " (--free or --fix it to set its value)");
                o.params.value[k] = from_display(k, v);
                o.started.insert(k);
            }
        }
    // An untied lobe starts where the tie would put it, unless given.
    for (int k = 0; k < kParamCount; ++k)
        if (param_info(k).tied_to >= 0 && o.params.state[k] != State::tied && !o.started.count(k))
            o.params.value[k] = param_info(k).tie_factor * o.params.value[param_info(k).tied_to];
    o.params.apply_ties();
    o.params.check_bounds(o.fit.azimuthal);
    if (o.bench.empty() && o.tables.empty()) throw UsageError("no table given (--help lists the options)");
    if (!o.bench.empty() && !o.tables.empty())
        throw UsageError("contradictory flags: --bench makes its own samples; give no tables");
    return o;
}

// Several starts over the glint's scale and width when either is free: N_TRT's
// glint can fit its peak with a narrow strong lobe or a broad weak one.
std::vector<ParameterSet> starts_of(const Options &o)
{
    std::vector<ParameterSet> starts{o.params};
    bool scale = o.params.state[MARSCHNER_PARAM_GLINT_SCALE] == State::free &&
                 !o.started.count(MARSCHNER_PARAM_GLINT_SCALE);
    bool width = o.params.state[MARSCHNER_PARAM_GLINT_WIDTH] == State::free &&
                 !o.started.count(MARSCHNER_PARAM_GLINT_WIDTH);
    if (!o.glint_starts || (!scale && !width)) return starts;
    starts.clear();
    std::vector<double> scales = scale ? std::vector<double>{0.5, 2.0, 5.0}
                                       : std::vector<double>{o.params.value[MARSCHNER_PARAM_GLINT_SCALE]};
    std::vector<double> widths = width ? std::vector<double>{10.0, 17.5, 25.0}
                                       : std::vector<double>{to_display(MARSCHNER_PARAM_GLINT_WIDTH,
                                                             o.params.value[MARSCHNER_PARAM_GLINT_WIDTH])};
    for (double k : scales)
        for (double w : widths) {
            ParameterSet s = o.params;
            s.value[MARSCHNER_PARAM_GLINT_SCALE] = k;
            s.value[MARSCHNER_PARAM_GLINT_WIDTH] = from_display(MARSCHNER_PARAM_GLINT_WIDTH, w);
            starts.push_back(s);
        }
    return starts;
}

int bench(const Options &o)
{
    // Six free parameters: eta, sigma_a (3), alpha_R, beta_R; truth a brown fiber.
    marschner_params_t truth;
    MARSCHNER_PARAMS_INIT(&truth);
    truth.azimuthal = o.fit.azimuthal;
    truth.eta = 1.58;
    truth.sigma_a[0] = 0.4, truth.sigma_a[1] = 0.7, truth.sigma_a[2] = 1.2;
    truth.alpha[0] = -6.0 * 3.14159265358979323846 / 180.0;
    truth.beta[0] = 8.0 * 3.14159265358979323846 / 180.0;
    marschner_params_tie_lobes(&truth);
    ParameterSet start = ParameterSet::defaults(o.fit.azimuthal);
    start.state[MARSCHNER_PARAM_ETA] = State::free;
    std::cout << "marschner-fit --bench: fits with 6 free parameters, "
              << (o.fit.azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? "exact" : "cubic") << " mode, "
              << o.fit.threads << " thread(s), " << o.repeats << " repeats; covariance "
              << (o.fit.covariance ? "included" : "excluded") << "\n";
    std::cout << "  samples   median s   min s     max s   iterations  us/sample  vs first\n";
    double first = 0;
    for (size_t n : o.bench) {
        Data d = synthesize(truth, n, 0.01, 1e-4, 7 + n);
        std::vector<double> times;
        int iterations = 0;
        for (int r = 0; r < o.repeats; ++r) {
            FitOptions timed = o.fit;
            timed.jackknife = false; // the benchmark times one fit
            FitResult f = fit(d, {start}, timed);
            times.push_back(f.seconds);
            iterations = f.starts[0].iterations;
        }
        std::sort(times.begin(), times.end());
        double median = times[times.size() / 2];
        double per = median / static_cast<double>(n) * 1e6;
        if (first == 0) first = per;
        std::printf("  %8zu  %8.3f  %8.3f  %8.3f  %6d      %8.3f   %6.2f\n", n, median, times.front(),
                    times.back(), iterations, per, per / first);
    }
    std::cout << "  (us/sample constant across sizes means linear growth)\n";
    return 0;
}

} // namespace

int main(int argc, char **argv)
{
    google::InitGoogleLogging(argv[0]);
    FLAGS_minloglevel = 2; // Ceres' own notes off; its errors still reach stderr
    try {
        Options o = parse(argc, argv);
        if (!o.bench.empty()) return bench(o);
        // Every output is known before the fit, checked against the inputs and the
        // others, and written all or none.
        bool png = !o.plot.empty() && curves_png_available();
        std::string plot_file = o.plot.empty() || png ? o.plot : o.plot + ".csv";
        marschner_tools::OutputFiles files(o.tables, {o.output, o.curves, plot_file});
        Data data = load_tables(o.tables, o.weights, o.sigma_floor);
        FitResult result = fit(data, starts_of(o), o.fit);
        RunInfo run{o.tables, o.fit.loss, o.fit.loss_scale, o.fit.azimuthal};
        ResidualSummary residuals = summarize_residuals(data, result, o.fit.azimuthal);
        print_report(std::cout, run, data, result, residuals);
        try {
            if (!o.output.empty()) write_params_json(files.temporary(o.output), run, result);
            if (!o.curves.empty())
                write_curves_csv(files.temporary(o.curves), data, result, o.fit.azimuthal);
            if (png) write_curves_png(files.temporary(plot_file), data, result, o.fit.azimuthal);
            else if (!plot_file.empty())
                write_curves_csv(files.temporary(plot_file), data, result, o.fit.azimuthal);
            files.commit();
        } catch (const std::exception &e) {
            throw std::runtime_error(files.user_message(e.what()));
        }
        if (!o.output.empty()) std::cout << "  parameters: " << o.output << "\n";
        if (!o.curves.empty()) std::cout << "  curves: " << o.curves << "\n";
        if (png) std::cout << "  plot: " << o.plot << "\n";
        else if (!plot_file.empty())
            std::cout << "  plot: no matplotlib for /usr/bin/python3 (Debian's python3-matplotlib "
                         "draws it); curves in " << plot_file << "\n";
        return 0;
    } catch (const UsageError &e) {
        std::cerr << "marschner-fit: " << e.what() << "\n";
        return CLI_EXIT_USAGE;
    } catch (const std::exception &e) {
        std::cerr << "marschner-fit: " << e.what() << "\n";
        return CLI_EXIT_FAILURE;
    }
}

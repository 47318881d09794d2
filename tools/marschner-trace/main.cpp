// marschner-trace: the virtual gonio-photometer. Traces one fiber for a set of
// incident directions and writes the measured table (docs/tracer.md).
#include "cli.h"
#include "output_files.h"
#include "table.h"
#include "tracer.h"
#include "share_dir.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace marschner_trace;
namespace tables = marschner_tables;

namespace {

constexpr double deg = 3.14159265358979323846 / 180.0;
// What one run may hold in memory before it is refused.
constexpr double kMaxBytes = 8.0 * 1073741824.0;

const char *const usage =
    "usage: marschner-trace [options] OUTPUT.csv|OUTPUT.exr\n"
    "Traces one dielectric fiber and writes S (or N on the specular cone) per\n"
    "incident direction. Angles in degrees.\n"
    "  --eta X             index of refraction (1.55)\n"
    "  --sigma-a R,G,B     absorption per channel, 1/radius; 'inf' is opaque (0.5,0.8,1.4)\n"
    "  --axis-ratio A      minor over major axis of the cross section (1)\n"
    "  --rotation DEG      major axis angle from v towards w (0)\n"
    "  --tilt DEG          cuticle tilt alpha, negative towards the root (0)\n"
    "  --roughness DEG     Gaussian deviation beta of the surface normal (0)\n"
    "  --theta-i LIST      incident theta: a,b,c or start:stop:count (0)\n"
    "  --phi-i LIST        incident phi, same forms (0)\n"
    "  --quantity S|N      S over the sphere, or N(phi) on the cone (smooth fibers) (S)\n"
    "  --theta-bins N      theta_r bins over [-90, 90] (90)\n"
    "  --phi-bins N        phi_r bins over (-180, 180] (180)\n"
    "  --rays N            rays per incident direction (100000)\n"
    "  --seed N            random seed (1)\n"
    "  --max-paths N       internal chords followed before the rest is residual (256)\n"
    "  --batches N         independent batches for the standard errors (16)\n"
    "  --threads N         worker threads, 0 for all cores; results do not depend on it (0)\n"
    "  --lobes             also write OUTPUT-R, -TT, -TRT, -P3 (p >= 3) beside OUTPUT\n"
    "  --digits N          significant digits of CSV values (9)\n"
    "  --quiet             no energy summary on stdout\n"
    "data/README.md gives the command that made the bundled table data/brown-fiber.csv\n"
    MARSCHNER_SHARE_NOTE;

using marschner_tools::UsageError;

// What went wrong in a run whose command line was right: exit 1.
class RunError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

std::vector<std::string> split(const std::string &s, char sep)
{
    std::vector<std::string> out;
    std::string part;
    std::istringstream in(s);
    while (std::getline(in, part, sep)) out.push_back(part);
    if (!s.empty() && s.back() == sep) out.push_back("");
    return out;
}

// "a,b,c" or "start:stop:count" (count values evenly spaced, both ends kept),
// every value inside the range lo..hi degrees.
std::vector<double> parse_angle_list(const std::string &option, const std::string &text,
                                     double lo, double hi, cli_ends ends)
{
    std::vector<double> out;
    if (text.find(':') != std::string::npos) {
        auto p = split(text, ':');
        if (p.size() != 3) throw UsageError(option + ": a range is start:stop:count, got '" + text + "'");
        double a = marschner_tools::number_in(option, p[0], lo, hi, ends, "degrees");
        double b = marschner_tools::number_in(option, p[1], lo, hi, ends, "degrees");
        int n = static_cast<int>(marschner_tools::count(option, p[2], 1, 10000));
        if (n == 1 && a != b) throw UsageError(option + ": a range of one value needs start = stop");
        for (int k = 0; k < n; ++k) out.push_back(n == 1 ? a : a + (b - a) * k / (n - 1));
    } else {
        for (const auto &p : split(text, ','))
            out.push_back(marschner_tools::number_in(option, p, lo, hi, ends, "degrees"));
    }
    return out;
}

// The shortest of 15, 16, 17 significant digits that reads back as v.
std::string format_number(double v)
{
    char buf[64];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

std::string join(const double *v, int n)
{
    std::string s;
    for (int k = 0; k < n; ++k) s += (k ? "," : "") + format_number(v[k]);
    return s;
}

std::string with_suffix(const std::string &path, const std::string &suffix)
{
    auto dot = path.find_last_of('.');
    return path.substr(0, dot) + "-" + suffix + path.substr(dot);
}

int run(int argc, char **argv)
{
    Fiber fiber;
    TraceSettings settings;
    Binning binning;
    std::vector<double> theta_i_deg{0.0}, phi_i_deg{0.0};
    bool lobes = false, quiet = false;
    int digits = 9;
    std::string output;
    namespace cli = marschner_tools;

    // Every option and its value is checked here, in the unit the flag takes,
    // before any file is made.
    for (int k = 1; k < argc; ++k) {
        std::string a = argv[k];
        auto value = [&]() -> std::string {
            if (k + 1 >= argc) cli::missing_value(a);
            return argv[++k];
        };
        if (a == "-h" || a == "--help") {
            std::fputs(usage, stdout);
            return CLI_EXIT_SUCCESS;
        } else if (a == "--eta") {
            fiber.eta = cli::number_in(a, value(), 1.0, 1000.0, CLI_OPEN_LOW, "");
        } else if (a == "--sigma-a") {
            std::vector<double> v = cli::numbers(a, value(), 3, true);
            for (int c = 0; c < 3; ++c) {
                if (!(v[c] >= 0.0)) throw UsageError(a + ": every channel must be >= 0 (inf is opaque)");
                fiber.sigma_a[c] = v[c];
            }
        } else if (a == "--axis-ratio") {
            fiber.axis_ratio = cli::number_in(a, value(), 0.1, 1.0, CLI_CLOSED, "");
        } else if (a == "--rotation") {
            fiber.rotation = cli::number(a, value()) * deg;
        } else if (a == "--tilt") {
            fiber.tilt = cli::number_in(a, value(), -30.0, 30.0, CLI_CLOSED, "degrees") * deg;
        } else if (a == "--roughness") {
            // The tracer's limit is 0.5 rad.
            fiber.roughness = std::min(0.5, cli::number_in(a, value(), 0.0, 0.5 / deg, CLI_CLOSED,
                                                           "degrees") * deg);
        } else if (a == "--theta-i") {
            theta_i_deg = parse_angle_list(a, value(), -90.0, 90.0, CLI_OPEN);
        } else if (a == "--phi-i") {
            phi_i_deg = parse_angle_list(a, value(), -180.0, 180.0, CLI_CLOSED);
        } else if (a == "--quantity") {
            binning.kind = cli::word(a, value(), {"S", "N"}) == 0 ? Binning::sphere : Binning::cone;
        } else if (a == "--theta-bins") {
            binning.theta_bins = static_cast<int>(cli::count(a, value(), 1, 100000));
        } else if (a == "--phi-bins") {
            binning.phi_bins = static_cast<int>(cli::count(a, value(), 1, 100000));
        } else if (a == "--rays") {
            settings.rays = static_cast<uint64_t>(cli::count(a, value(), 1, 1LL << 40));
        } else if (a == "--seed") {
            settings.seed = static_cast<uint64_t>(cli::count(a, value(), 0, INT64_MAX));
        } else if (a == "--max-paths") {
            settings.max_paths = static_cast<int>(cli::count(a, value(), 2, 100000));
        } else if (a == "--batches") {
            settings.batches = static_cast<int>(cli::count(a, value(), 2, 1024));
        } else if (a == "--threads") {
            settings.threads = static_cast<int>(cli::count(a, value(), 0, 256));
        } else if (a == "--lobes") {
            lobes = true;
        } else if (a == "--digits") {
            digits = static_cast<int>(cli::count(a, value(), 1, 17));
        } else if (a == "--quiet") {
            quiet = true;
        } else if (!a.empty() && a[0] == '-') {
            cli::unknown_option(a);
        } else if (output.empty()) {
            output = a;
        } else {
            throw UsageError("more than one output file given ('" + output + "' and '" + a + "')");
        }
    }
    if (output.empty()) throw UsageError("no output file given (--help lists the options)");
    try {
        tables::format_of(output);
    } catch (const tables::TableError &e) {
        throw UsageError(e.what());
    }
    if (settings.rays < static_cast<uint64_t>(settings.batches))
        throw UsageError("contradictory flags: --rays " + std::to_string(settings.rays) +
                         " is fewer than --batches " + std::to_string(settings.batches));
    std::string why = check_fiber(fiber);
    if (why.empty()) why = check_settings(settings);
    if (!why.empty()) throw UsageError(why);
    why = check_binning(fiber, binning);
    if (!why.empty()) {
        if (binning.kind == Binning::cone && (fiber.tilt != 0.0 || fiber.roughness > 0.0))
            throw UsageError("contradictory flags: --quantity N (N on the specular cone) needs a "
                             "smooth, untilted fiber; drop --tilt and --roughness");
        throw UsageError(why);
    }
    // Sizes and their products, before anything is allocated: a trace keeps each
    // batch's tally (4 classes x 3 channels), the tables keep every sample of
    // every incident direction in 5 tables.
    uint64_t cells = binning.kind == Binning::cone ? static_cast<uint64_t>(binning.phi_bins)
                                                   : static_cast<uint64_t>(binning.theta_bins) *
                                                         static_cast<uint64_t>(binning.phi_bins);
    double incident = static_cast<double>(theta_i_deg.size()) * static_cast<double>(phi_i_deg.size());
    double bytes = static_cast<double>(cells) *
                   (96.0 * settings.batches + 240.0 + 5.0 * sizeof(tables::Sample) * incident);
    if (bytes > kMaxBytes) {
        char need[64];
        std::snprintf(need, sizeof need, "%.3g GiB; at most %.3g GiB", bytes / 1073741824.0,
                      kMaxBytes / 1073741824.0);
        throw UsageError(std::string("these bins, batches and incident directions need about ") +
                         need + " (fewer bins or directions)");
    }
    std::vector<std::string> outputs{output};
    if (lobes)
        for (int cls = 0; cls < path_class_count; ++cls)
            outputs.push_back(with_suffix(output, path_class_name(cls)));
    // The temporary files are removed by the destructor on every way out.
    marschner_tools::OutputFiles files(std::vector<std::string>{}, outputs);

    // One table per class and the total; rows ordered theta_i, phi_i, theta_r, phi_r.
    std::vector<tables::Table> out(class_all + 1);
    double residual_max = 0.0;
    uint64_t fallbacks = 0;
    if (!quiet)
        std::printf("# energy per incident direction, fractions of the intercepted power, "
                    "per channel R G B\n");
    for (double ti : theta_i_deg)
        for (double pi_ : phi_i_deg) {
            TraceResult r = trace(fiber, ti * deg, pi_ * deg, settings, binning);
            if (binning.kind == Binning::cone && r.off_cone_max > 1e-9)
                throw RunError("internal error: a smooth fiber's exit left the specular cone by " +
                               format_number(r.off_cone_max) + " rad");
            const EnergyBudget &b = r.budget;
            for (int c = 0; c < 3; ++c) residual_max = std::max(residual_max, b.residual[c]);
            fallbacks += b.normal_fallbacks;
            if (!quiet) {
                std::printf("theta_i %g phi_i %g:", ti, pi_);
                for (int cls = 0; cls < path_class_count; ++cls)
                    std::printf("  %s %.6f %.6f %.6f", path_class_name(cls), b.exited[cls][0],
                                b.exited[cls][1], b.exited[cls][2]);
                std::printf("  residual %.3g %.3g %.3g  interactions/ray %.1f  fallbacks %llu\n", b.residual[0], b.residual[1], b.residual[2], double(b.interactions) / double(settings.rays), static_cast<unsigned long long>(b.normal_fallbacks));
            }
            for (int cls = 0; cls <= class_all; ++cls)
                for (int tb = 0; tb < r.binning.theta_bins; ++tb)
                    for (int pb = 0; pb < r.binning.phi_bins; ++pb) {
                        tables::Sample s;
                        s.theta_i = ti;
                        s.phi_i = pi_;
                        s.theta_r = binning.kind == Binning::cone
                                        ? 0.0 - ti
                                        : -90.0 + (tb + 0.5) * 180.0 / r.binning.theta_bins;
                        s.phi_r = -180.0 + (pb + 0.5) * 360.0 / r.binning.phi_bins;
                        for (int c = 0; c < 3; ++c) {
                            s.value[c] = r.value[r.index(cls, tb, pb, c)];
                            s.sigma[c] = r.sigma[r.index(cls, tb, pb, c)];
                        }
                        out[cls].samples.push_back(s);
                    }
        }

    for (int cls = 0; cls <= class_all; ++cls) {
        tables::Table &t = out[cls];
        t.has_sigma = true;
        t.set("source", "marschner-trace");
        t.set("quantity", binning.kind == Binning::cone ? "N" : "S");
        t.set("units", binning.kind == Binning::cone ? "1/rad" : "1/sr");
        t.set("lobe", path_class_name(cls));
        t.set("eta", format_number(fiber.eta));
        t.set("sigma_a", join(fiber.sigma_a, 3));
        t.set("axis_ratio", format_number(fiber.axis_ratio));
        t.set("rotation_deg", format_number(fiber.rotation / deg));
        t.set("tilt_deg", format_number(fiber.tilt / deg));
        t.set("roughness_deg", format_number(fiber.roughness / deg));
        t.set("rays", std::to_string(settings.rays));
        t.set("seed", std::to_string(settings.seed));
        t.set("max_paths", std::to_string(settings.max_paths));
        t.set("batches", std::to_string(settings.batches));
        t.set("theta_bins", std::to_string(binning.kind == Binning::cone ? 1 : binning.theta_bins));
        t.set("phi_bins", std::to_string(binning.phi_bins));
        t.set("residual_max", format_number(residual_max));
        t.set("normal_fallbacks", std::to_string(fallbacks));
    }
    tables::WriteOptions wo;
    wo.significant_digits = digits;
    try {
        tables::write_table(files.temporary(output), out[class_all], wo);
        if (lobes)
            for (int cls = 0; cls < path_class_count; ++cls)
                tables::write_table(files.temporary(outputs[1 + cls]), out[cls], wo);
        files.commit();
    } catch (const std::exception &e) {
        throw RunError(files.user_message(e.what()));
    }
    return CLI_EXIT_SUCCESS;
}

} // namespace

int main(int argc, char **argv)
{
    try {
        return run(argc, argv);
    } catch (const UsageError &e) {
        std::fprintf(stderr, "marschner-trace: %s\n", e.what());
        return CLI_EXIT_USAGE;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "marschner-trace: %s\n", e.what());
        return CLI_EXIT_FAILURE;
    }
}

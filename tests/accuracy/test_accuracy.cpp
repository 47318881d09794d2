// The model against the traced fiber (docs/model.md, "Accuracy against the
// traced fiber"). The reference is marschner-trace's exact ray tracing of the
// same smooth fiber (docs/tracer.md); the three channels carry sigma_a = 0, 0.2
// and 1, so one trace serves all three.
//
//   test-accuracy circular     circular fibers, exact and cubic modes
//   test-accuracy elliptical   a = 0.85 at five rotations, cubic mode
//   test-accuracy report       both, printing the summary table, asserting nothing
#include "compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace accuracy;

namespace {

constexpr uint32_t bare = MARSCHNER_FEATURE_ALL & ~static_cast<uint32_t>(MARSCHNER_FEATURE_GLINTS);
const double sigma_a[channel_count] = {0.0, 0.2, 1.0};

// Noise bounds for a model that is exact. With 32 replicas z would be Student's t
// with 31 degrees of freedom (E z^2 = 1.07, P(|t_31| > 6) = 1.2e-6 a bin, 1e-2 over
// the suite's 9000 bins). A replica's error in a bin is two-point, though (the ray
// of each edge's stratum falls in or out), so the sample variance scatters more:
// over seeds 1, 100, 200 and 2003, chi^2/dof of the 36 TRT bins at theta_i 0
// ranged from 0.77 to 2.1, and is 0.99 at four times the rays. Hence 3.
constexpr double chi2_dof_max = 3.0;
constexpr double max_z_max = 6.0;
// Where the trace's brightest TRT bin may lie from the model's caustic: the bin
// holding the caustic or its neighbour on the bright side, so one bin width for
// the exact map; the cubic's turning point is 1.9 deg past the physical one at
// theta_i = 0 (20.5 against 18.6 deg), so 2 deg plus half a bin.

int failures = 0;

void expect(bool ok, const std::string &what)
{
    std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
    if (!ok) ++failures;
}

std::string fmt(const char *f, double a, double b)
{
    char buf[160];
    std::snprintf(buf, sizeof buf, f, a, b);
    return buf;
}

Case make_case(double theta_deg, double axis_ratio, double rotation_deg)
{
    Case c;
    c.fiber.eta = 1.55;
    for (int k = 0; k < channel_count; ++k) c.fiber.sigma_a[k] = sigma_a[k];
    c.fiber.axis_ratio = axis_ratio;
    c.fiber.rotation = rotation_deg * deg;
    c.theta_i = theta_deg * deg;
    return c;
}

// One traced fiber and what each model mode measured on it.
struct Measured {
    Case fiber_case; // azimuthal and features unset
    marschner_trace::TraceResult trace;
    std::vector<Result> exact_bare, cubic_bare, exact_glints, cubic_glints;
    Caustics exact_caustics, cubic_caustics;
};

std::vector<Result> measure(Case c, int32_t azimuthal, uint32_t features,
                            const marschner_trace::TraceResult &trace, const Settings &s, Caustics *k)
{
    c.azimuthal = azimuthal;
    c.features = features;
    std::vector<char> exclude;
    if (k) {
        *k = caustics(c, trace);
        exclude = caustic_bins(*k, s.bins, 0);
    }
    return compare(trace, model_n(c, s.bins, s.sub), exclude);
}

Measured run(const Case &c, const Settings &s)
{
    Measured m;
    m.fiber_case = c;
    m.trace = trace_case(c, s);
    m.exact_bare = measure(c, MARSCHNER_AZIMUTHAL_EXACT, bare, m.trace, s, &m.exact_caustics);
    m.cubic_bare = measure(c, MARSCHNER_AZIMUTHAL_CUBIC, bare, m.trace, s, &m.cubic_caustics);
    m.exact_glints = measure(c, MARSCHNER_AZIMUTHAL_EXACT, MARSCHNER_FEATURE_ALL, m.trace, s, nullptr);
    m.cubic_glints = measure(c, MARSCHNER_AZIMUTHAL_CUBIC, MARSCHNER_FEATURE_ALL, m.trace, s, nullptr);
    return m;
}

void print_results(const Case &c, const char *mode, const std::vector<Result> &rs)
{
    for (const Result &r : rs)
        std::printf("  theta_i %2g a %g rot %2g sigma_a %-3g %-13s %-3s power %.5f / %.5f  L1 %.5f  "
                    "chi2/dof %9.3g  max|z| %9.3g at %6.1f deg  dof %3d  unmatched %d\n",
                    c.theta_i / deg, c.fiber.axis_ratio, c.fiber.rotation / deg, sigma_a[r.channel], mode,
                    lobe_name(r.lobe), r.power_trace, r.power_model, r.rel_l1, r.chi2_dof, r.max_z,
                    r.max_z_phi / deg, r.dof, r.unmatched);
}

void print_caustics(const Case &c, const char *mode, const Caustics &k)
{
    std::printf("  theta_i %2g a %g rot %2g %-13s TRT caustics: model %7.2f %7.2f deg, trace %7.2f %7.2f deg\n",
                c.theta_i / deg, c.fiber.axis_ratio, c.fiber.rotation / deg, mode, k.model[0] / deg,
                k.model[1] / deg, k.trace[0] / deg, k.trace[1] / deg);
}

// Lobes carrying under 1e-3 of the power are left out of the L1 statistics.
bool counts(const Result &r) { return r.power_trace >= 1e-3; }

// Median and worst of relative L1 and chi^2/dof of one lobe over cases and channels.
void summary_row(const char *label, const std::vector<const std::vector<Result> *> &sets, int lobe)
{
    std::vector<double> l1, chi2;
    for (const auto *rs : sets)
        for (const Result &r : *rs)
            if (r.lobe == lobe && counts(r)) {
                l1.push_back(r.rel_l1);
                chi2.push_back(r.chi2_dof);
            }
    if (l1.empty()) return;
    std::printf("| %s | %s | %.4f / %.4f | %.3g / %.3g |\n", label, lobe_name(lobe), median(l1),
                *std::max_element(l1.begin(), l1.end()), median(chi2), *std::max_element(chi2.begin(), chi2.end()));
}

Settings suite_settings()
{
    Settings s;
    s.rays = 50000;
    s.bins = 360;
    s.sub = 64;
    s.replicas = 32;
    return s;
}

std::vector<Measured> run_circular(const Settings &s)
{
    std::vector<Measured> out;
    for (double t : {0.0, 30.0, 60.0, 80.0}) out.push_back(run(make_case(t, 1.0, 0.0), s));
    return out;
}

std::vector<Measured> run_elliptical(const Settings &s)
{
    std::vector<Measured> out;
    for (double rot : {0.0, 30.0, 45.0, 60.0, 90.0}) out.push_back(run(make_case(0.0, 0.85, rot), s));
    return out;
}

void check_noise(const Case &c, const char *mode, const Result &r)
{
    std::string where = "theta_i " + std::to_string(static_cast<int>(std::lround(c.theta_i / deg))) +
                        " sigma_a " + fmt("%g", sigma_a[r.channel], 0) + " " + mode + " " + lobe_name(r.lobe);
    expect(r.dof >= 10 && r.chi2_dof <= chi2_dof_max,
           where + fmt(": chi^2/dof %.3g <= 3 (%g bins)", r.chi2_dof, r.dof));
    expect(r.max_z <= max_z_max, where + fmt(": max |z| %.3g <= 6 (at %.1f deg)", r.max_z, r.max_z_phi / deg));
}

// Median and worst relative L1 of one lobe over a set, against bounds.
void check_l1(const std::vector<Measured> &ms, std::vector<Result> Measured::*set, int lobe, const char *what,
              double median_max, double worst_max)
{
    std::vector<double> v;
    for (const Measured &m : ms)
        for (const Result &r : m.*set)
            if (r.lobe == lobe && counts(r)) v.push_back(r.rel_l1);
    double worst = *std::max_element(v.begin(), v.end());
    expect(median(v) <= median_max, std::string(what) + fmt(": median relative L1 %.4f <= %.4f", median(v), median_max));
    expect(worst <= worst_max, std::string(what) + fmt(": worst relative L1 %.4f <= %.4f", worst, worst_max));
}

void check_caustic(const Case &c, const char *mode, const Caustics &k, double tol)
{
    for (int side = 0; side < 2; ++side) {
        double d = std::fabs(k.model[side] - k.trace[side]);
        expect(d <= tol, fmt("theta_i %g ", c.theta_i / deg, 0) + fmt("a %g rot %g ", c.fiber.axis_ratio, c.fiber.rotation / deg) +
                             mode + fmt(" TRT caustic: model %.2f deg, trace peak %.2f deg", k.model[side] / deg, k.trace[side] / deg) +
                             fmt(", |difference| <= %.2f deg", tol / deg, 0));
    }
}

void circular(const Settings &s)
{
    std::vector<Measured> ms = run_circular(s);
    double bin = 2.0 * pi / s.bins;
    for (const Measured &m : ms) {
        const Case &c = m.fiber_case;
        print_results(c, "exact bare", m.exact_bare);
        print_results(c, "cubic bare", m.cubic_bare);
        print_results(c, "exact glints", m.exact_glints);
        print_results(c, "cubic glints", m.cubic_glints);
        print_caustics(c, "exact bare", m.exact_caustics);
        print_caustics(c, "cubic bare", m.cubic_caustics);
        // Exact: every lobe within the trace's noise. Cubic: R, which it shares.
        for (const Result &r : m.exact_bare) check_noise(c, "exact", r);
        for (const Result &r : m.cubic_bare)
            if (r.lobe == MARSCHNER_LOBE_R) check_noise(c, "cubic", r);
        // TRT caustics exist where eta' < 2: theta_i 0 and 30 (eta' 1.55, 1.69).
        if (c.theta_i < 45.0 * deg) {
            check_caustic(c, "exact", m.exact_caustics, bin);
            check_caustic(c, "cubic", m.cubic_caustics, 2.0 * deg + 0.5 * bin);
        }
    }
    // The cubic's approximation: bounds 1.25 times the figures measured with it
    // (docs/model.md: TT 0.0136 / 0.042, bare TRT 0.235 / 0.445), so that a change
    // making it worse fails. The exact bare TRT's L1 (0.016 / 0.019) is the
    // caustic bin's, whose integrable infinity the sub-grid averages poorly.
    check_l1(ms, &Measured::cubic_bare, MARSCHNER_LOBE_TT, "cubic TT", 0.017, 0.053);
    check_l1(ms, &Measured::cubic_bare, MARSCHNER_LOBE_TRT, "cubic bare TRT", 0.30, 0.56);
    check_l1(ms, &Measured::exact_bare, MARSCHNER_LOBE_TRT, "exact bare TRT", 0.025, 0.03);
}

void elliptical(const Settings &s)
{
    std::vector<Measured> ms = run_elliptical(s);
    for (const Measured &m : ms) {
        const Case &c = m.fiber_case;
        print_results(c, "cubic bare", m.cubic_bare);
        print_results(c, "cubic glints", m.cubic_glints);
        print_caustics(c, "cubic bare", m.cubic_caustics);
        // eta*(phi_h) is right at 0 and 90 deg only (docs/model.md): there its caustics
        // must sit where the ellipse's are. Measured: 0.3 deg off at 0 (eta*_2, the
        // caustics nearly merged at phi = 0), 5.4 deg at 90 (eta*_1 = 1.245: the
        // cubic's 43.9 deg against the trace's 38.5), hence 4 and 6 deg.
        double rot = c.fiber.rotation / deg;
        if (rot == 0.0) check_caustic(c, "cubic", m.cubic_caustics, 4.0 * deg);
        if (rot == 90.0) check_caustic(c, "cubic", m.cubic_caustics, 6.0 * deg);
    }
}

void report(const Settings &s)
{
    std::vector<Measured> circ = run_circular(s), ell = run_elliptical(s);
    auto sets = [](const std::vector<Measured> &ms, std::vector<Result> Measured::*set) {
        std::vector<const std::vector<Result> *> out;
        for (const Measured &m : ms) out.push_back(&(m.*set));
        return out;
    };
    std::printf("libmarschner %s; %d replicas of about %llu rays, %d bins\n\n", marschner_version_string(),
                s.replicas, static_cast<unsigned long long>(s.rays), s.bins);
    std::printf("| fibers, mode | lobe | relative L1 median / worst | chi^2/dof median / worst |\n|---|---|---|---|\n");
    for (int l = 0; l < lobe_count; ++l) summary_row("circular, exact, glints off", sets(circ, &Measured::exact_bare), l);
    for (int l = 0; l < lobe_count; ++l) summary_row("circular, cubic, glints off", sets(circ, &Measured::cubic_bare), l);
    summary_row("circular, exact, glints on", sets(circ, &Measured::exact_glints), MARSCHNER_LOBE_TRT);
    summary_row("circular, cubic, glints on", sets(circ, &Measured::cubic_glints), MARSCHNER_LOBE_TRT);
    for (int l = 0; l < lobe_count; ++l) summary_row("a = 0.85, cubic, glints off", sets(ell, &Measured::cubic_bare), l);
    summary_row("a = 0.85, cubic, glints on", sets(ell, &Measured::cubic_glints), MARSCHNER_LOBE_TRT);
    std::printf("\n");
    for (const Measured &m : circ) {
        print_caustics(m.fiber_case, "exact bare", m.exact_caustics);
        print_caustics(m.fiber_case, "cubic bare", m.cubic_caustics);
    }
    for (const Measured &m : ell) print_caustics(m.fiber_case, "cubic bare", m.cubic_caustics);
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: test-accuracy circular|elliptical|report\n");
        return 2;
    }
    Settings s = suite_settings();
    std::string what = argv[1];
    if (what == "circular")
        circular(s);
    else if (what == "elliptical")
        elliptical(s);
    else if (what == "report")
        report(s);
    else {
        std::fprintf(stderr, "test-accuracy: unknown case set '%s'\n", argv[1]);
        return 2;
    }
    if (failures) std::printf("%d checks failed\n", failures);
    return failures ? 1 : 0;
}

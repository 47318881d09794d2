// Validation of the tracer against independent computations. Each reference is
// computed here from textbook formulas (Snell's law, unpolarised Fresnel, the
// chord of a circle), never from the tracer's own code:
//   r-lobe        N_R(phi) = F(eta, gamma) cos(phi/2)/4, gamma = -phi/2, at theta = 0
//                 and with the 3D Fresnel at cos chi = cos theta cos gamma at theta != 0
//   paths         N_p for p = 0..3 of a smooth circular fiber from the exact 2D path
//                 map with the Bravais index, integrated over the offset h
//   energy        sigma_a = 0: every path class together carries all the power
//   convergence   the error falls at least as fast as 1/sqrt(rays)
//   reciprocity   S(A -> B) = S(B -> A) for patches of directions, within noise
//   determinism   the same seed gives the same table, whatever the thread count
// Usage: test-trace NAME (one of the above).
#include "table.h"
#include "tracer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

using namespace marschner_trace;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;

int failures = 0;

void check(bool ok, const char *what, double got, double limit)
{
    std::printf("%-4s %-60s %.3e (limit %.3e)\n", ok ? "ok" : "FAIL", what, got, limit);
    if (!ok) ++failures;
}

// Unpolarised Fresnel reflectance from index n1 into n2 at cos(incidence) c.
double fresnel(double n1, double n2, double c)
{
    double s2 = (n1 / n2) * (n1 / n2) * (1.0 - c * c);
    if (s2 >= 1.0) return 1.0;
    double ct = std::sqrt(1.0 - s2);
    double rs = (n1 * c - n2 * ct) / (n1 * c + n2 * ct);
    double rp = (n2 * c - n1 * ct) / (n2 * c + n1 * ct);
    return 0.5 * (rs * rs + rp * rp);
}

double wrap(double x)
{
    double r = std::remainder(x, 2.0 * pi);
    return r <= -pi ? r + 2.0 * pi : r;
}

// The bin average of f over phi bin k of n bins spanning (-pi, pi], by 16-point
// Gauss-Legendre.
double bin_average(const std::function<double(double)> &f, int k, int n)
{
    static const double x[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                                0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                                0.9445750230732326, 0.9894009349916499};
    static const double w[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                                0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                                0.0622535239386479, 0.0271524594117541};
    double lo = -pi + k * 2.0 * pi / n, half = pi / n, mid = lo + half, s = 0.0;
    for (int j = 0; j < 8; ++j) s += w[j] * (f(mid - half * x[j]) + f(mid + half * x[j]));
    return 0.5 * s;
}

// N_R in 3D: phi = -2 gamma for every theta, and F at the true incidence angle,
// cos chi = cos theta cos gamma; N_R = F cos(phi/2) / 4.
double n_r_closed_form(double eta, double theta, double phi)
{
    double gamma = -0.5 * phi;
    return 0.25 * fresnel(1.0, eta, std::cos(theta) * std::cos(gamma)) * std::cos(0.5 * phi);
}

Fiber smooth_fiber(double s0, double s1, double s2)
{
    Fiber f;
    f.eta = 1.55;
    f.sigma_a[0] = s0;
    f.sigma_a[1] = s1;
    f.sigma_a[2] = s2;
    return f;
}

TraceResult trace_cone(const Fiber &f, double theta, uint64_t rays, int bins, uint64_t seed = 7)
{
    TraceSettings s;
    s.rays = rays;
    s.seed = seed;
    Binning b;
    b.kind = Binning::cone;
    b.phi_bins = bins;
    return trace(f, theta, 0.0, s, b);
}

// Relative L1 distance of the traced lobe from a reference, channel c.
double relative_l1(const TraceResult &r, int cls, int c, const std::vector<double> &ref)
{
    double d = 0.0, n = 0.0;
    for (int k = 0; k < r.binning.phi_bins; ++k) {
        d += std::fabs(r.value[r.index(cls, 0, k, c)] - ref[k]);
        n += std::fabs(ref[k]);
    }
    return d / n;
}

void test_r_lobe()
{
    const double eta = 1.55;
    const int bins = 180;
    Fiber opaque = smooth_fiber(INFINITY, INFINITY, INFINITY);
    for (double theta_deg : {0.0, 40.0, -70.0}) {
        double theta = theta_deg * deg;
        TraceResult r = trace_cone(opaque, theta, 400000, bins);
        std::vector<double> ref(bins);
        double worst = 0.0;
        for (int k = 0; k < bins; ++k) {
            ref[k] = bin_average([&](double p) { return n_r_closed_form(eta, theta, p); }, k, bins);
            worst = std::max(worst, std::fabs(r.value[r.index(class_R, 0, k, 0)] - ref[k]));
        }
        double peak = *std::max_element(ref.begin(), ref.end());
        char what[96];
        // Stratified rays: a bin's error is about one ray's share, 1/(rays per
        // bin) ~ 5e-4 of the value; the limits leave a factor 4.
        std::snprintf(what, sizeof what, "R lobe, theta %g deg: relative L1 vs closed form", theta_deg);
        check(relative_l1(r, class_R, 0, ref) < 2e-3, what, relative_l1(r, class_R, 0, ref), 2e-3);
        std::snprintf(what, sizeof what, "R lobe, theta %g deg: worst bin / peak", theta_deg);
        check(worst / peak < 4e-3, what, worst / peak, 4e-3);
        // Opaque: nothing passes the interior.
        double inner = r.budget.exited[class_TT][0] + r.budget.exited[class_TRT][0] +
                       r.budget.exited[class_P3][0];
        std::snprintf(what, sizeof what, "R lobe, theta %g deg: power through an opaque interior", theta_deg);
        check(inner == 0.0, what, inner, 0.0);
    }
    // The 2D Fresnel with eta'' put into Snell's law as well (docs/model.md) differs
    // from the trace at theta = 60 deg by far more than the trace's error: the
    // test would see a wrong Fresnel.
    double theta = 60.0 * deg;
    TraceResult r = trace_cone(opaque, theta, 400000, bins);
    double sd = std::sin(theta), cd = std::cos(theta);
    double eta_p = std::sqrt(eta * eta - sd * sd) / cd, eta_pp = eta * eta / eta_p;
    std::vector<double> wrong(bins);
    for (int k = 0; k < bins; ++k)
        wrong[k] = bin_average(
            [&](double p) {
                double g = -0.5 * p;
                // Both parts with their own index in Snell's law; the p part
                // reflects totally where eta'' < 1 and sin g > eta''.
                double c = std::cos(g);
                double ss2 = (1.0 - c * c) / (eta_p * eta_p), cst = std::sqrt(1.0 - ss2);
                double rs = (c - eta_p * cst) / (c + eta_p * cst);
                double fs = rs * rs, fp = 1.0;
                double s2 = (1.0 - c * c) / (eta_pp * eta_pp);
                if (s2 < 1.0) {
                    double ct = std::sqrt(1.0 - s2);
                    double rp = (eta_pp * c - ct) / (eta_pp * c + ct);
                    fp = rp * rp;
                }
                return 0.25 * 0.5 * (fs + fp) * std::cos(0.5 * p);
            },
            k, bins);
    double e = relative_l1(r, class_R, 0, wrong);
    check(e > 2e-2, "R lobe, theta 60 deg: the eta''-in-Snell Fresnel is told apart", e, 2e-2);
}

// The reference N_p of a smooth circular fiber: rays at offsets h = sin gamma_i
// exit after p chords at phi = 2p gamma_t - 2 gamma_i + p pi (sin gamma_t =
// h / eta', Bravais) with A = F(chi_i) for p = 0 and (1 - F_in)(1 - F_out)
// F_out^(p-1) T^p otherwise; chi the true incidence angles, T = exp(-sigma_a
// 2 cos gamma_t / cos theta_t). Integrated by the midpoint rule over h with
// weight dh / 2 (the fraction of the width).
std::vector<double> reference_paths(double eta, double theta, double sigma_a, int p_lo, int p_hi,
                                    int bins, int points)
{
    std::vector<double> n(bins, 0.0);
    double sd = std::sin(theta), cd = std::cos(theta);
    double eta_p = std::sqrt(eta * eta - sd * sd) / cd;
    double cos_tt = std::sqrt(1.0 - sd * sd / (eta * eta)); // internal inclination
    for (int j = 0; j < points; ++j) {
        double h = -1.0 + (j + 0.5) * 2.0 / points;
        double gi = std::asin(h), gt = std::asin(h / eta_p);
        double f_in = fresnel(1.0, eta, cd * std::cos(gi));
        double f_out = fresnel(eta, 1.0, cos_tt * std::cos(gt));
        double t = std::exp(-sigma_a * 2.0 * std::cos(gt) / cos_tt);
        // a_1 = (1 - F_in)(1 - F_out) T, a_p = a_(p-1) F_out T.
        double a = (1.0 - f_in) * (1.0 - f_out) * t;
        for (int p = 1; p < p_lo; ++p) a *= f_out * t;
        for (int p = p_lo; p <= p_hi && (p == 0 || a > 1e-18); ++p) {
            if (p == 0) a = f_in;
            double phi = wrap(2.0 * p * gt - 2.0 * gi + p * pi);
            int k = static_cast<int>(std::ceil((phi + pi) / (2.0 * pi) * bins)) - 1;
            k = std::clamp(k, 0, bins - 1);
            n[k] += a / points; // (dh / 2) / dphi with dh = 2 / points ...
            if (p == 0) a = (1.0 - f_in) * (1.0 - f_out) * t;
            else a *= f_out * t;
        }
    }
    for (double &v : n) v /= 2.0 * pi / bins; // ... divided by the bin width
    return n;
}

void test_paths()
{
    const double eta = 1.55;
    const int bins = 180;
    Fiber f = smooth_fiber(0.0, 0.4, 1.5);
    const double sig[3] = {0.0, 0.4, 1.5};
    for (double theta_deg : {0.0, 40.0}) {
        double theta = theta_deg * deg;
        TraceResult r = trace_cone(f, theta, 400000, bins);
        for (int p = 0; p <= 2; ++p)
            for (int c = 0; c < 3; ++c) {
                if (p == 0 && c > 0) continue; // R does not depend on sigma_a
                std::vector<double> ref = reference_paths(eta, theta, sig[c], p, p, bins, 2000000);
                double e = relative_l1(r, p, c, ref);
                char what[96];
                std::snprintf(what, sizeof what, "p = %d, theta %g deg, sigma_a %g: relative L1", p,
                              theta_deg, sig[c]);
                check(e < 3e-3, what, e, 3e-3);
            }
        // p >= 3 against the sum of p = 3..256, as many chords as the tracer follows.
        std::vector<double> ref = reference_paths(eta, theta, 0.0, 3, 256, bins, 2000000);
        double e = relative_l1(r, class_P3, 0, ref);
        char what[96];
        std::snprintf(what, sizeof what, "p >= 3, theta %g deg, sigma_a 0: relative L1 (p = 3..256)",
                      theta_deg);
        check(e < 3e-3, what, e, 3e-3);
    }
}

// Integral of a sphere table's S over exit directions with the measure of
// docs/tracer.md: q = S cos theta_r / 2 is the power fraction per steradian.
double sphere_integral(const marschner_tables::Table &t, int theta_bins, int phi_bins)
{
    double total = 0.0, dphi = 2.0 * pi / phi_bins, dth = pi / theta_bins;
    for (const auto &s : t.samples) {
        double th = s.theta_r * deg;
        double domega = dphi * (std::sin(th + 0.5 * dth) - std::sin(th - 0.5 * dth));
        total += s.value[0] * std::cos(th) / 2.0 * domega;
    }
    return total;
}

void test_energy()
{
    // A smooth circular fiber on the specular cone.
    Fiber clear = smooth_fiber(0.0, 0.0, 0.0);
    for (double theta_deg : {0.0, 50.0}) {
        TraceResult r = trace_cone(clear, theta_deg * deg, 200000, 180);
        double sum = 0.0;
        for (int k = 0; k < 180; ++k) sum += r.value[r.index(class_all, 0, k, 0)] * 2.0 * pi / 180;
        char what[96];
        std::snprintf(what, sizeof what, "smooth circle, theta %g: |integral of N + residual - 1|", theta_deg);
        check(std::fabs(sum + r.budget.residual[0] - 1.0) < 1e-9, what,
              std::fabs(sum + r.budget.residual[0] - 1.0), 1e-9);
        std::snprintf(what, sizeof what, "smooth circle, theta %g: residual", theta_deg);
        check(r.budget.residual[0] < 1e-6, what, r.budget.residual[0], 1e-6);
    }

    // A rough, tilted, elliptical fiber over the sphere, through a written table.
    Fiber rough = smooth_fiber(0.0, 0.0, 0.0);
    rough.axis_ratio = 0.85;
    rough.rotation = 25.0 * deg;
    rough.tilt = -4.0 * deg;
    rough.roughness = 8.0 * deg;
    TraceSettings s;
    s.rays = 40000;
    s.max_paths = 1024; // rays trapped by total internal reflection escape late
    Binning b; // 90 x 180
    for (double theta_deg : {-30.0, 60.0}) {
        TraceResult r = trace(rough, theta_deg * deg, 20.0 * deg, s, b);
        marschner_tables::Table t;
        for (int tb = 0; tb < b.theta_bins; ++tb)
            for (int pb = 0; pb < b.phi_bins; ++pb) {
                marschner_tables::Sample x;
                x.theta_i = theta_deg;
                x.phi_i = 20.0;
                x.theta_r = r.theta_center(tb) / deg;
                x.phi_r = r.phi_center(pb) / deg;
                x.value[0] = x.value[1] = x.value[2] = r.value[r.index(class_all, tb, pb, 0)];
                t.samples.push_back(x);
            }
        marschner_tables::write_table("energy.csv", t);
        double integral = sphere_integral(marschner_tables::read_table("energy.csv"), b.theta_bins,
                                          b.phi_bins);
        double exited = 0.0;
        for (int cls = 0; cls < path_class_count; ++cls) exited += r.budget.exited[cls][0];
        char what[96];
        std::snprintf(what, sizeof what, "rough ellipse, theta %g: |exited + residual - 1|", theta_deg);
        check(std::fabs(exited + r.budget.residual[0] - 1.0) < 1e-9, what,
              std::fabs(exited + r.budget.residual[0] - 1.0), 1e-9);
        // Bin centres stand in for each ray's cos theta_r: a second-order error.
        std::snprintf(what, sizeof what, "rough ellipse, theta %g: |sphere integral of S - 1|", theta_deg);
        check(std::fabs(integral + r.budget.residual[0] - 1.0) < 3e-3, what,
              std::fabs(integral + r.budget.residual[0] - 1.0), 3e-3);
        std::snprintf(what, sizeof what, "rough ellipse, theta %g: residual", theta_deg);
        check(r.budget.residual[0] < 1e-6, what, r.budget.residual[0], 1e-6);
    }

    // Absorption only removes power, and never from R (same seed, same rays).
    Fiber brown = rough;
    brown.sigma_a[0] = 0.5;
    brown.sigma_a[1] = 0.8;
    brown.sigma_a[2] = 1.4;
    TraceResult a = trace(brown, 30.0 * deg, 0.0, s, b), z = trace(rough, 30.0 * deg, 0.0, s, b);
    double za = 0.0, aa = 0.0;
    for (int cls = 0; cls < path_class_count; ++cls) {
        za += z.budget.exited[cls][2];
        aa += a.budget.exited[cls][2];
    }
    check(aa < za - 0.1, "absorbing fiber: exited power below the clear one's by 0.1", za - aa, 0.1);
    check(a.budget.exited[class_R][0] == z.budget.exited[class_R][0],
          "absorbing fiber: R power identical to the clear one's",
          std::fabs(a.budget.exited[class_R][0] - z.budget.exited[class_R][0]), 0.0);
}

void test_convergence()
{
    // Error of the R lobe against its closed form as the ray count grows by 4.
    const int bins = 36;
    Fiber opaque = smooth_fiber(INFINITY, INFINITY, INFINITY);
    std::vector<double> ref(bins);
    for (int k = 0; k < bins; ++k)
        ref[k] = bin_average([&](double p) { return n_r_closed_form(1.55, 0.0, p); }, k, bins);
    std::vector<double> n, err;
    for (uint64_t rays = 256; rays <= 262144; rays *= 4) {
        // Averaged over seeds, so one lucky run does not decide.
        double e = 0.0;
        for (uint64_t seed = 1; seed <= 8; ++seed)
            e += relative_l1(trace_cone(opaque, 0.0, rays, bins, seed), class_R, 0, ref) / 8.0;
        n.push_back(std::log(static_cast<double>(rays)));
        err.push_back(std::log(e));
        std::printf("     rays %7llu  mean relative L1 %.3e\n", static_cast<unsigned long long>(rays), e);
    }
    // Least-squares slope of log error against log rays.
    double mn = 0.0, me = 0.0;
    for (size_t k = 0; k < n.size(); ++k) {
        mn += n[k] / n.size();
        me += err[k] / n.size();
    }
    double sxy = 0.0, sxx = 0.0;
    for (size_t k = 0; k < n.size(); ++k) {
        sxy += (n[k] - mn) * (err[k] - me);
        sxx += (n[k] - mn) * (n[k] - mn);
    }
    double slope = sxy / sxx;
    check(slope < -0.5, "convergence: slope of log error against log rays", slope, -0.5);
    for (size_t k = 1; k < err.size(); ++k)
        check(err[k] < err[k - 1], "convergence: the error falls at every step",
              std::exp(err[k] - err[k - 1]), 1.0);
}

void test_reciprocity()
{
    // Patches of 10 x 10 deg aligned with the bins: S averaged over source patch
    // A and exit patch B must equal S averaged over B as source and A as exit.
    Fiber f = smooth_fiber(0.3, 0.8, 2.0);
    f.axis_ratio = 0.85;
    f.rotation = 25.0 * deg;
    f.tilt = -4.0 * deg;
    f.roughness = 8.0 * deg;
    TraceSettings s;
    s.rays = 300000;
    s.seed = 11;
    Binning b;
    b.theta_bins = 18;
    b.phi_bins = 36;
    struct Patch { int theta_bin, phi_bin; };
    // Pairs near R (back-scatter), TT (forward) and between.
    const Patch pairs[][2] = {{{10, 18}, {7, 19}}, {{11, 20}, {7, 2}}, {{8, 23}, {10, 33}}};
    double worst_z = 0.0;
    int compared = 0;
    for (const auto &pair : pairs) {
        TraceResult r[2];
        for (int k = 0; k < 2; ++k) {
            const Patch &p = pair[k];
            SourceSpread src;
            src.theta_lo = (-90.0 + 10.0 * p.theta_bin) * deg;
            src.theta_hi = src.theta_lo + 10.0 * deg;
            src.phi_lo = (-180.0 + 10.0 * p.phi_bin) * deg;
            src.phi_hi = src.phi_lo + 10.0 * deg;
            r[k] = trace_spread(f, src, s, b);
        }
        for (int c = 0; c < 3; ++c) {
            size_t ab = r[0].index(class_all, pair[1].theta_bin, pair[1].phi_bin, c);
            size_t ba = r[1].index(class_all, pair[0].theta_bin, pair[0].phi_bin, c);
            double d = r[0].value[ab] - r[1].value[ba];
            double sd = std::hypot(r[0].sigma[ab], r[1].sigma[ba]);
            double z = std::fabs(d) / sd;
            std::printf("     S(A->B) %.5g +- %.2g   S(B->A) %.5g +- %.2g   z %.2f\n",
                        r[0].value[ab], r[0].sigma[ab], r[1].value[ba], r[1].sigma[ba], z);
            worst_z = std::max(worst_z, z);
            ++compared;
            // The noise must be small against S itself, or the test says nothing.
            check(sd < 0.05 * r[0].value[ab], "reciprocity: noise below 5% of S", sd / r[0].value[ab], 0.05);
        }
    }
    // Nine comparisons of (nearly) normal z-scores: |z| > 4 has odds ~ 6e-4.
    check(worst_z < 4.0, "reciprocity: worst |S(A->B) - S(B->A)| / sigma", worst_z, 4.0);
    (void)compared;
}

std::string table_bytes(const TraceResult &r)
{
    marschner_tables::Table t;
    t.has_sigma = true;
    for (int tb = 0; tb < r.binning.theta_bins; ++tb)
        for (int pb = 0; pb < r.binning.phi_bins; ++pb) {
            marschner_tables::Sample x;
            x.theta_i = r.theta_i / deg;
            x.phi_i = r.phi_i / deg;
            x.theta_r = r.theta_center(tb) / deg;
            x.phi_r = r.phi_center(pb) / deg;
            for (int c = 0; c < 3; ++c) {
                x.value[c] = r.value[r.index(class_all, tb, pb, c)];
                x.sigma[c] = r.sigma[r.index(class_all, tb, pb, c)];
            }
            t.samples.push_back(x);
        }
    marschner_tables::write_table("determinism.csv", t);
    std::ifstream in("determinism.csv", std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void test_determinism()
{
    Fiber f = smooth_fiber(0.5, 0.8, 1.4);
    f.axis_ratio = 0.9;
    f.tilt = -3.0 * deg;
    f.roughness = 5.0 * deg;
    TraceSettings s;
    s.rays = 50000;
    s.seed = 42;
    Binning b;
    b.theta_bins = 36;
    b.phi_bins = 72;
    s.threads = 1;
    std::string one = table_bytes(trace(f, 20.0 * deg, 10.0 * deg, s, b));
    s.threads = 2;
    std::string two = table_bytes(trace(f, 20.0 * deg, 10.0 * deg, s, b));
    s.threads = 3;
    std::string three = table_bytes(trace(f, 20.0 * deg, 10.0 * deg, s, b));
    s.seed = 43;
    std::string other = table_bytes(trace(f, 20.0 * deg, 10.0 * deg, s, b));
    check(one == two && two == three, "determinism: 1, 2 and 3 threads give one table", one == two && two == three ? 0 : 1, 0);
    check(one != other, "determinism: another seed gives another table", one != other ? 0 : 1, 0);
}

} // namespace

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: test-trace r-lobe|paths|energy|convergence|reciprocity|determinism\n");
        return 2;
    }
    std::string name = argv[1];
    if (name == "r-lobe") test_r_lobe();
    else if (name == "paths") test_paths();
    else if (name == "energy") test_energy();
    else if (name == "convergence") test_convergence();
    else if (name == "reciprocity") test_reciprocity();
    else if (name == "determinism") test_determinism();
    else {
        std::fprintf(stderr, "test-trace: unknown test '%s'\n", name.c_str());
        return 2;
    }
    return failures ? 1 : 0;
}

// The model against the traced fiber (compare.h).
#include "compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

using namespace marschner_trace;

namespace accuracy {

namespace {

constexpr double beta_r = 5.0 * deg; // any width: M_p(0) is divided out again

void check(marschner_result_t r, const char *what)
{
    if (r != MARSCHNER_SUCCESS) throw std::runtime_error(std::string(what) + ": " + marschner_result_message(r));
}

marschner_model_t *make_model(const Case &c)
{
    marschner_params_t p;
    check(marschner_params_init(&p, sizeof p), "params");
    p.eta = c.fiber.eta;
    for (int k = 0; k < channel_count; ++k) p.sigma_a[k] = c.fiber.sigma_a[k];
    p.eccentricity = c.fiber.axis_ratio;
    p.alpha[MARSCHNER_LOBE_R] = 0.0;
    p.beta[MARSCHNER_LOBE_R] = beta_r;
    check(marschner_params_tie_lobes(&p), "tie lobes");
    p.azimuthal = c.azimuthal;
    p.features = c.features;
    marschner_model_t *m = nullptr;
    check(marschner_model_create(&p, &m), "model");
    return m;
}

// N_p at each phi (radians, azimuth of omega_r from omega_i): lobes[9 j + 3 p + c].
std::vector<double> eval_n(const Case &c, const std::vector<double> &phi)
{
    size_t n = phi.size();
    double rot = c.fiber.rotation;
    std::vector<double> ti(n, c.theta_i), pi_(n, -rot), tr(n, -c.theta_i), pr(n), rgb(3 * n), lobes(9 * n);
    for (size_t j = 0; j < n; ++j) pr[j] = phi[j] - rot;
    marschner_model_t *m = make_model(c);
    marschner_result_t r =
        marschner_eval_angles_batch(m, n, ti.data(), pi_.data(), tr.data(), pr.data(), rgb.data(), lobes.data());
    marschner_model_destroy(m);
    check(r, "eval");
    // S_p = M_p(0) N_p / cos^2 theta_d on the cone, theta_d = -theta_i.
    double scale = std::cos(c.theta_i) * std::cos(c.theta_i) * std::sqrt(2.0 * pi);
    const double beta[lobe_count] = {beta_r, beta_r / 2.0, 2.0 * beta_r};
    for (size_t j = 0; j < n; ++j)
        for (int l = 0; l < lobe_count; ++l)
            for (int k = 0; k < channel_count; ++k) lobes[9 * j + 3 * l + k] *= scale * beta[l];
    return lobes;
}

} // namespace

const char *lobe_name(int lobe)
{
    static const char *const names[lobe_count] = {"R", "TT", "TRT"};
    return lobe >= 0 && lobe < lobe_count ? names[lobe] : "?";
}

TraceResult trace_case(const Case &c, const Settings &s)
{
    if (s.replicas < 2) throw std::invalid_argument("replicas must be at least 2");
    if (s.rays < 1009u * static_cast<unsigned>(s.replicas)) throw std::invalid_argument("too few rays for the replicas");
    TraceSettings ts;
    ts.rays = s.rays;
    ts.threads = s.threads;
    Binning b;
    b.kind = Binning::cone;
    b.phi_bins = s.bins;
    TraceResult out;
    std::vector<double> sum, sum2;
    for (int r = 0; r < s.replicas; ++r) {
        ts.seed = s.seed + static_cast<uint64_t>(r);
        // Each replica its own count of strata, so that a bin's edges fall at a
        // different place in their strata in each (1009 prime).
        ts.rays = static_cast<uint64_t>(static_cast<int64_t>(s.rays) + (r - s.replicas / 2) * 1009);
        TraceResult one = trace(c.fiber, c.theta_i, 0.0, ts, b);
        if (r == 0) {
            out = one;
            sum.assign(one.value.size(), 0.0);
            sum2.assign(one.value.size(), 0.0);
        }
        // Deviations from the first replica, so the variance does not cancel.
        for (size_t i = 0; i < sum.size(); ++i) {
            double d = one.value[i] - out.value[i];
            sum[i] += d;
            sum2[i] += d * d;
        }
        out.off_cone_max = std::max(out.off_cone_max, one.off_cone_max);
    }
    double n = s.replicas;
    for (size_t i = 0; i < sum.size(); ++i) {
        double d = sum[i] / n;
        // Sample variance of one replica, then of the mean of n.
        double var = std::max(0.0, (sum2[i] - n * d * d) / (n - 1.0));
        out.value[i] += d;
        out.sigma[i] = std::sqrt(var / n);
    }
    return out;
}

std::vector<double> model_n(const Case &c, int bins, int sub)
{
    size_t n = static_cast<size_t>(bins) * sub;
    std::vector<double> phi(n);
    for (size_t j = 0; j < n; ++j) phi[j] = -pi + (j + 0.5) * 2.0 * pi / n;
    std::vector<double> lobes = eval_n(c, phi);
    std::vector<double> out(static_cast<size_t>(lobe_count) * bins * channel_count, 0.0);
    for (size_t j = 0; j < n; ++j) {
        size_t k = j / sub; // sub points per bin, in order
        for (int l = 0; l < lobe_count; ++l)
            for (int ch = 0; ch < channel_count; ++ch)
                out[(l * bins + k) * channel_count + ch] += lobes[9 * j + 3 * l + ch] / sub;
    }
    return out;
}

std::vector<double> model_n_points(const Case &c, int points)
{
    std::vector<double> phi(points);
    for (int j = 0; j < points; ++j) phi[j] = -pi + (j + 1.0) * 2.0 * pi / points;
    std::vector<double> lobes = eval_n(c, phi);
    std::vector<double> out(static_cast<size_t>(lobe_count) * points * channel_count);
    for (int j = 0; j < points; ++j)
        for (int l = 0; l < lobe_count; ++l)
            for (int ch = 0; ch < channel_count; ++ch)
                out[(static_cast<size_t>(l) * points + j) * channel_count + ch] = lobes[9 * j + 3 * l + ch];
    return out;
}

std::vector<Result> compare(const TraceResult &trace, const std::vector<double> &model,
                            const std::vector<char> &exclude)
{
    int bins = trace.binning.phi_bins;
    double dphi = 2.0 * pi / bins;
    std::vector<Result> out;
    for (int l = 0; l < lobe_count; ++l)
        for (int ch = 0; ch < channel_count; ++ch) {
            Result r;
            r.lobe = l;
            r.channel = ch;
            double l1 = 0.0, chi2 = 0.0, peak = 0.0;
            for (int k = 0; k < bins; ++k) peak = std::max(peak, model[(l * bins + k) * channel_count + ch]);
            for (int k = 0; k < bins; ++k) {
                double m = model[(l * bins + k) * channel_count + ch];
                double t = trace.value[trace.index(l, 0, k, ch)];
                double s = trace.sigma[trace.index(l, 0, k, ch)];
                r.power_trace += t * dphi;
                r.power_model += m * dphi;
                l1 += std::fabs(m - t) * dphi;
                if (!(s > 0.0)) {
                    if (m > 1e-9 * peak) ++r.unmatched;
                    continue;
                }
                if (!(s <= resolved_rel_sigma * t) || (!exclude.empty() && exclude[k])) continue;
                double z = (m - t) / s;
                chi2 += z * z;
                ++r.dof;
                if (std::fabs(z) > r.max_z) {
                    r.max_z = std::fabs(z);
                    r.max_z_phi = trace.phi_center(k);
                }
            }
            r.rel_l1 = r.power_trace > 0.0 ? l1 / r.power_trace : (l1 > 0.0 ? INFINITY : 0.0);
            r.chi2_dof = r.dof > 0 ? chi2 / r.dof : 0.0;
            out.push_back(r);
        }
    return out;
}

Caustics caustics(const Case &c, const TraceResult &trace)
{
    Caustics k;
    const int points = 36000; // 0.01 deg apart
    std::vector<double> n = model_n_points(c, points);
    double best[2] = {-1.0, -1.0};
    for (int j = 0; j < points; ++j) {
        double phi = -pi + (j + 1.0) * 2.0 * pi / points;
        if (phi == 0.0) continue;
        int side = phi > 0.0;
        double v = n[(static_cast<size_t>(MARSCHNER_LOBE_TRT) * points + j) * channel_count];
        if (v > best[side]) {
            best[side] = v;
            k.model[side] = phi;
        }
    }
    double tbest[2] = {-1.0, -1.0};
    for (int b = 0; b < trace.binning.phi_bins; ++b) {
        double phi = trace.phi_center(b);
        int side = phi > 0.0;
        double v = trace.value[trace.index(class_TRT, 0, b, 0)];
        if (v > tbest[side]) {
            tbest[side] = v;
            k.trace[side] = phi;
        }
    }
    return k;
}

std::vector<char> caustic_bins(const Caustics &k, int bins, int halo)
{
    std::vector<char> out(bins, 0);
    for (double phi : k.model) {
        int b = std::clamp(static_cast<int>(std::ceil((phi + pi) / (2.0 * pi) * bins)) - 1, 0, bins - 1);
        for (int d = -halo; d <= halo; ++d) out[((b + d) % bins + bins) % bins] = 1;
    }
    return out;
}

std::string describe(const Case &c)
{
    char buf[160];
    std::snprintf(buf, sizeof buf, "theta_i %g, a %g, rot %g, %s, features %u", c.theta_i / deg,
                  c.fiber.axis_ratio, c.fiber.rotation / deg,
                  c.azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? "exact" : "cubic", static_cast<unsigned>(c.features));
    return buf;
}

double median(std::vector<double> v)
{
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace accuracy

// An elliptical fiber (a = 0.85, clear, smooth) against the ray-traced fiber of
// tools/marschner-trace, the physical reference: per lobe R, TT, TRT a
// chi-square of the exact-ellipse model's N_p over 2-degree phi bins against the
// trace's estimate and standard error, and the TRT caustics (the traced TRT's
// peaks) against the model's turning points, within 4 degrees, at rotations of
// the major axis 0, 30, 45, 60 and 90 degrees and theta_i = 0 and 30 degrees.
// The cubic's eta*(phi_h) is evaluated beside it and its figures printed
// (docs/model.md, "Elliptical fibers"). Also: the exact ellipse finite and
// non-negative at the stiff places, its suppressed TRT never above the bare one.
#include "tracer.h"

#include <marschner/marschner.h>

extern "C" {
#include "attenuation.h"
#include "exit_ellipse.h"
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;
constexpr double axis_ratio = 0.85, eta = 1.55, sigma = 0.05;
constexpr int bins = 180, sub = 16;
constexpr double beta_r = 5.0 * deg; // divided out again: any width

int failures = 0;

void expect(bool ok, const char *what, double value, double limit)
{
    std::printf("  %-44s %10.3f (limit %.3f) %s\n", what, value, limit, ok ? "ok" : "FAILED");
    if (!ok) ++failures;
}

// The model's N_p (channel 0) per bin: S_p cos^2 theta_d / M_p(0) on the specular
// cone, with the light at phi_i = -psi (the tracer's rotation psi, light at 0),
// averaged over `sub` points in each bin; err estimates that mean's quadrature
// error as its difference from the mean of every other point (large only in a
// bin holding a caustic).
struct ModelBins {
    std::vector<double> n[3], err[3];
};

ModelBins model_bins(int azimuthal, double theta_i, double psi, bool conserve = false)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = eta;
    for (double &s : p.sigma_a) s = sigma;
    p.eccentricity = axis_ratio;
    p.azimuthal = azimuthal;
    if (conserve) p.glint_mode = MARSCHNER_GLINT_CONSERVE; // glints that keep TRT's power
    else p.features &= ~static_cast<uint32_t>(MARSCHNER_FEATURE_GLINTS); // the bare TRT
    p.alpha[MARSCHNER_LOBE_R] = 0.0;
    p.beta[MARSCHNER_LOBE_R] = beta_r;
    marschner_params_tie_lobes(&p);
    marschner_model_t *m = nullptr;
    if (marschner_model_create(&p, &m) != MARSCHNER_SUCCESS) std::abort();
    size_t n = static_cast<size_t>(bins) * sub;
    std::vector<double> ti(n, theta_i), pi_(n, -psi), tr(n, -theta_i), pr(n), rgb(3 * n), lobes(9 * n);
    for (size_t j = 0; j < n; ++j) pr[j] = -psi - pi + (j + 0.5) * 2.0 * pi / n;
    if (marschner_eval_angles_batch(m, n, ti.data(), pi_.data(), tr.data(), pr.data(), rgb.data(),
                                    lobes.data()) != MARSCHNER_SUCCESS)
        std::abort();
    marschner_model_destroy(m);
    ModelBins out;
    double c2 = std::cos(theta_i) * std::cos(theta_i);
    for (int l = 0; l < 3; ++l) {
        double m_peak = 1.0 / (std::sqrt(2.0 * pi) * p.beta[l]);
        out.n[l].assign(bins, 0.0);
        out.err[l].assign(bins, 0.0);
        for (int k = 0; k < bins; ++k) {
            double sum = 0.0, half = 0.0;
            for (int j = 0; j < sub; ++j) {
                double v = lobes[9 * (k * sub + j) + 3 * l] * c2 / m_peak;
                sum += v;
                if (j % 2) half += v;
            }
            out.n[l][k] = sum / sub;
            out.err[l][k] = std::fabs(sum / sub - half / (sub / 2));
        }
    }
    return out;
}

// Mean of z^2 over the bins where trace or model is non-zero, z the difference
// over the trace's standard error and the model's quadrature error combined,
// leaving out the bins that hold a caustic in `skip` (there the singularity
// 1/sqrt(phi_c - phi) puts a finite power into a sliver that sub-sampling misses;
// the caustic positions are tested on their own). The
// trace's error, itself estimated from 16 batches, is pooled over +-2 bins (it
// varies smoothly), and never below one ray's weight in a bin.
int bin_of(double phi)
{
    return std::clamp(static_cast<int>(std::floor((std::remainder(phi, 2.0 * pi) + pi) / (2.0 * pi) * bins)),
                      0, bins - 1);
}

double chi2_per_bin(const marschner_trace::TraceResult &r, const ModelBins &m, int lobe, double rays,
                    const std::vector<double> &skip)
{
    double one_ray = 1.0 / (rays * 2.0 * pi / bins);
    double sum = 0.0;
    int count = 0;
    for (int k = 0; k < bins; ++k) {
        double t = r.value[r.index(lobe, 0, k, 0)], v = m.n[lobe][k], e = m.err[lobe][k];
        if (t == 0.0 && v == 0.0) continue;
        bool caustic = false;
        for (double c : skip) caustic = caustic || bin_of(c) == k;
        if (caustic) continue;
        double pooled = 0.0;
        for (int j = -2; j <= 2; ++j) {
            double s = r.sigma[r.index(lobe, 0, (k + j + bins) % bins, 0)];
            pooled += s * s / 5.0;
        }
        double var = std::max(pooled, one_ray * one_ray) + e * e;
        double z = (v - t) / std::sqrt(var);
        sum += z * z;
        ++count;
    }
    return count ? sum / count : 0.0;
}

// Relative L1 of the model against the trace over the lobe's power.
double rel_l1(const marschner_trace::TraceResult &r, const ModelBins &m, int lobe)
{
    double l1 = 0.0, power = 0.0;
    for (int k = 0; k < bins; ++k) {
        double t = r.value[r.index(lobe, 0, k, 0)];
        l1 += std::fabs(m.n[lobe][k] - t);
        power += t;
    }
    return power > 0.0 ? l1 / power : 0.0;
}

// Peaks of a periodic binned curve: bins above `frac` of its maximum that are
// the largest within +-3 bins. Returns their centres.
std::vector<double> peaks(const std::vector<double> &v, double frac)
{
    int n = static_cast<int>(v.size());
    double top = *std::max_element(v.begin(), v.end());
    std::vector<double> out;
    for (int k = 0; k < n; ++k) {
        if (!(v[k] > frac * top)) continue;
        bool best = true;
        for (int j = -3; j <= 3 && best; ++j)
            if (j && v[(k + j + n) % n] > v[k]) best = false;
        if (best) out.push_back(-pi + (k + 0.5) * 2.0 * pi / n);
    }
    return out;
}

double angle_gap(double a, double b) { return std::fabs(std::remainder(a - b, 2.0 * pi)); }

// The largest distance from a point of `from` to the nearest point of `to`.
double worst_match(const std::vector<double> &from, const std::vector<double> &to)
{
    double worst = 0.0;
    for (double f : from) {
        double best = HUGE_VAL;
        for (double t : to) best = std::min(best, angle_gap(f, t));
        worst = std::max(worst, best);
    }
    return worst;
}

// The exact ellipse's caustics: the turning points of its TRT map, or where a
// pair has merged (none left), its flattest point, where the glints then sit.
std::vector<double> model_caustics(double theta_i, double psi)
{
    refraction r;
    double td = std::fabs(theta_i); // theta_d = -theta_i on the cone
    refraction_init(&r, eta, eta - 1.0, std::sin(td), std::cos(td));
    double A, B;
    ellipse_axes(axis_ratio, &A, &B);
    ellipse_map m;
    ellipse_map_init(&m, &r, 2, A, B, -psi);
    std::vector<double> out;
    for (int k = 0; k < m.n_caustics; ++k) out.push_back(m.caustic[k].phi);
    if (out.empty()) {
        ellipse_path flat;
        ellipse_trace(&m, m.min_slope_s, &flat);
        out.push_back(flat.phi);
    }
    return out;
}

// The cubic's caustics: peaks of its bare TRT on a fine grid (its eta* depends on
// phi_h, so its caustic is where the curve peaks, not one closed form).
std::vector<double> cubic_caustics(double theta_i, double psi)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = eta;
    for (double &s : p.sigma_a) s = sigma;
    p.eccentricity = axis_ratio;
    p.features &= ~static_cast<uint32_t>(MARSCHNER_FEATURE_GLINTS);
    marschner_model_t *m = nullptr;
    if (marschner_model_create(&p, &m) != MARSCHNER_SUCCESS) std::abort();
    const int n = 7200;
    std::vector<double> v(n);
    for (int k = 0; k < n; ++k) {
        double rgb[3], lobes[9];
        double phi = -pi + (k + 0.5) * 2.0 * pi / n;
        marschner_eval_angles(m, theta_i, -psi, -theta_i, -psi + phi, rgb, lobes);
        v[k] = lobes[6];
    }
    marschner_model_destroy(m);
    return peaks(v, 0.02);
}

void print_list(const char *name, const std::vector<double> &v)
{
    std::printf("  %-10s", name);
    for (double x : v) std::printf(" %7.1f", x / deg);
    std::printf("\n");
}

// The stiff places of docs/model.md on the exact ellipse (along the fiber, phi at 0 and
// +-pi, huge azimuths, eta near 1 and large, a near its limit 1/sqrt 2), with and
// without glints: finite and non-negative everywhere. With glints and k_G = 0 the
// TRT is the suppressed lobe, never above the bare one.
void check_stiff_places()
{
    const double hp = 1.5707963267948966; // fl(pi/2)
    const double thetas[] = {hp, -hp, 0.0, 1e-300, 0.999999 * hp, 0.3};
    const double phis[] = {0.0, pi, -pi, 1e-300, pi / 2, -pi / 2, 1e10, 2.0};
    int bad = 0, above = 0, n = 0;
    for (double e : {1.0 + 1e-9, 1.05, 1.55, 4.0})
        for (double a : {0.85, 0.72, 0.70710678118654768}) {
            marschner_model_t *m[2] = {nullptr, nullptr};
            for (int g = 0; g < 2; ++g) {
                marschner_params_t p;
                MARSCHNER_PARAMS_INIT(&p);
                p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
                p.eta = e;
                p.eccentricity = a;
                p.sigma_a[0] = 0.0, p.sigma_a[1] = 0.3, p.sigma_a[2] = INFINITY;
                p.glint_scale = 0.0;
                if (g) p.features &= ~static_cast<uint32_t>(MARSCHNER_FEATURE_GLINTS);
                if (marschner_model_create(&p, &m[g]) != MARSCHNER_SUCCESS) std::abort();
            }
            for (double ti : thetas)
                for (double tr : thetas)
                    for (double pi_ : phis)
                        for (double pr : phis) {
                            double rgb[3], l[2][9];
                            for (int g = 0; g < 2; ++g) {
                                ++n;
                                bool ok = marschner_eval_angles(m[g], ti, pi_, tr, pr, rgb, l[g]) ==
                                          MARSCHNER_SUCCESS;
                                for (double v : l[g]) ok = ok && std::isfinite(v) && v >= 0.0;
                                if (!ok) ++bad;
                            }
                            for (int c = 0; c < 3; ++c)
                                if (l[0][6 + c] > l[1][6 + c] * (1.0 + 1e-12)) ++above;
                        }
            marschner_model_destroy(m[0]);
            marschner_model_destroy(m[1]);
        }
    std::printf("stiff places: %d evaluations\n", n);
    expect(bad == 0, "not finite or negative", bad, 0.0);
    expect(above == 0, "suppressed TRT above the bare lobe", above, 0.0);
}

} // namespace

int main()
{
    check_stiff_places();
    marschner_trace::TraceSettings settings;
    settings.rays = 200000;
    settings.seed = 7;
    marschner_trace::Binning binning;
    binning.kind = marschner_trace::Binning::cone;
    binning.phi_bins = bins;
    binning.theta_bins = 1;
    const char *lobe_name[3] = {"R", "TT", "TRT"};
    // chi^2 per bin at most 1: on average within one stated standard error (the
    // batches' estimate overstates a stratified error, so the exact model sits
    // near 0.01-0.3; the cubic's eta* is at 200 to 1e6).
    const double chi2_limit = 1.0, caustic_limit = 4.0 * deg;
    for (double theta_i : {0.0, 30.0 * deg}) {
        for (double psi_deg : {0.0, 30.0, 45.0, 60.0, 90.0}) {
            double psi = psi_deg * deg;
            marschner_trace::Fiber fiber;
            fiber.eta = eta;
            for (double &s : fiber.sigma_a) s = sigma;
            fiber.axis_ratio = axis_ratio;
            fiber.rotation = psi;
            auto trace = marschner_trace::trace(fiber, theta_i, 0.0, settings, binning);
            ModelBins exact = model_bins(MARSCHNER_AZIMUTHAL_EXACT, theta_i, psi);
            ModelBins cubic = model_bins(MARSCHNER_AZIMUTHAL_CUBIC, theta_i, psi);
            std::printf("theta_i %.0f, rotation %.0f deg\n", theta_i / deg, psi_deg);
            std::vector<double> after = model_caustics(theta_i, psi), before = cubic_caustics(theta_i, psi);
            std::vector<double> none;
            for (int l = 0; l < 3; ++l) {
                char what[80];
                double c2 = chi2_per_bin(trace, exact, l, settings.rays, l == 2 ? after : none);
                std::printf("  %-4s exact: chi2/bin %8.2f  rel L1 %.4f | cubic: chi2/bin %10.1f  rel L1 %.4f\n",
                            lobe_name[l], c2, rel_l1(trace, exact, l), chi2_per_bin(trace, cubic, l, settings.rays, none),
                            rel_l1(trace, cubic, l));
                std::snprintf(what, sizeof what, "%s exact chi2 per bin", lobe_name[l]);
                expect(c2 < chi2_limit, what, c2, chi2_limit);
            }
            std::vector<double> traced_trt(bins);
            for (int k = 0; k < bins; ++k) traced_trt[k] = trace.value[trace.index(2, 0, k, 0)];
            // Every local peak above 5 % of the traced TRT, and its strongest one.
            std::vector<double> traced = peaks(traced_trt, 0.05), strongest = peaks(traced_trt, 0.999);
            print_list("traced", traced);
            print_list("exact", after);
            print_list("cubic", before);
            double off_before = std::max(worst_match(before, traced), worst_match(strongest, before));
            double off = std::max(worst_match(after, traced), worst_match(strongest, after));
            std::printf("  caustic offset (model's to a traced peak, strongest peak to the model's): "
                        "cubic %.1f deg, exact %.1f deg\n", off_before / deg, off / deg);
            expect(!traced.empty() && !after.empty(), "caustics found (traced, model)", 1.0, 1.0);
            expect(off <= caustic_limit, "exact caustics vs traced peaks [deg]", off / deg,
                   caustic_limit / deg);
            // CONSERVE's glints add back what their suppression removes: TRT's power
            // is the traced fiber's, within 3 % (as for circular fibers).
            ModelBins conserve = model_bins(MARSCHNER_AZIMUTHAL_EXACT, theta_i, psi, true);
            double model_power = 0.0, traced_power = 0.0;
            for (int k = 0; k < bins; ++k) {
                model_power += conserve.n[2][k] * 2.0 * pi / bins;
                traced_power += traced_trt[k] * 2.0 * pi / bins;
            }
            std::printf("  TRT power, CONSERVE / traced: %.4f\n", model_power / traced_power);
            expect(std::fabs(model_power / traced_power - 1.0) <= 0.03,
                   "CONSERVE TRT power / traced - 1", model_power / traced_power - 1.0, 0.03);
        }
    }
    std::printf("test_elliptical: %d failure(s)\n", failures);
    return failures ? 1 : 0;
}

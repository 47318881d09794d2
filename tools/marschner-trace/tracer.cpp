#include "tracer.h"

#include "cross_section.h"
#include "optics.h"
#include "random.h"
#include "vec3.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace marschner_trace {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int max_same_point_events = 16; // re-hits of one point by a perturbed normal
constexpr int max_normal_tries = 1024;

struct PathState {
    Vec3 point, dir;
    bool inside;
    int chords;
    int same_point;
    double w[3];
    uint64_t key; // random stream of this path (RayRandom::branch_key)
};

class Histogram {
public:
    explicit Histogram(const Binning &b) : b_(b), sum_(path_class_count * b.theta_bins * b.phi_bins * 3, 0.0) {}

    void add(int cls, double theta_r, double phi_r, const double w[3], double scale)
    {
        int tb = 0;
        if (b_.kind == Binning::sphere) {
            tb = static_cast<int>(std::floor((theta_r + 0.5 * pi) / pi * b_.theta_bins));
            tb = std::clamp(tb, 0, b_.theta_bins - 1);
        }
        // phi_r in (-pi, pi]: bin k covers (-pi + k d, -pi + (k + 1) d].
        int pb = static_cast<int>(std::ceil((phi_r + pi) / (2.0 * pi) * b_.phi_bins)) - 1;
        pb = std::clamp(pb, 0, b_.phi_bins - 1);
        double *s = &sum_[((static_cast<size_t>(cls) * b_.theta_bins + tb) * b_.phi_bins + pb) * 3];
        for (int c = 0; c < 3; ++c) s[c] += w[c] * scale;
    }

    const std::vector<double> &sum() const { return sum_; }

private:
    Binning b_;
    std::vector<double> sum_;
};

struct BatchResult {
    std::vector<double> sum;
    EnergyBudget budget;
    double off_cone_max = 0.0;
};

class Tracer {
public:
    Tracer(const Fiber &f, const TraceSettings &s, const Binning &b, double theta_i, double phi_i,
           const SourceSpread *spread)
        : fiber_(f), settings_(s), binning_(b), section_(f.axis_ratio, f.rotation),
          theta_i_(theta_i), phi_i_(phi_i), perturbed_(f.tilt != 0.0 || f.roughness > 0.0),
          spread_(spread ? *spread : SourceSpread()), spread_on_(spread != nullptr),
          floor_(1e-12 / static_cast<double>(s.rays))
    {
    }

    BatchResult run_batch(int batch) const
    {
        BatchResult r;
        Histogram h(binning_);
        std::vector<PathState> stack;
        uint64_t n = settings_.rays;
        for (uint64_t j = static_cast<uint64_t>(batch); j < n; j += settings_.batches)
            trace_ray(j, h, r, stack);
        r.sum = h.sum();
        return r;
    }

private:
    // Ray j of stratum j: offset across the shadow, jittered within its stratum.
    void trace_ray(uint64_t j, Histogram &h, BatchResult &r, std::vector<PathState> &stack) const
    {
        RayRandom rng(settings_.seed, j);
        double jitter = rng.uniform();
        double theta_i = theta_i_, phi_i = phi_i_;
        if (spread_on_) {
            // Uniform in solid angle: sin theta uniform, phi uniform.
            double s0 = std::sin(spread_.theta_lo), s1 = std::sin(spread_.theta_hi);
            theta_i = std::asin(s0 + (s1 - s0) * rng.uniform());
            phi_i = spread_.phi_lo + (spread_.phi_hi - spread_.phi_lo) * rng.uniform();
        }
        Vec3 incoming = -1.0 * direction(theta_i, phi_i);
        double len = std::hypot(incoming.x, incoming.y);
        double ex = incoming.x / len, ey = incoming.y / len;
        double s = section_.half_width(ex, ey) *
                   (2.0 * (static_cast<double>(j) + jitter) / static_cast<double>(settings_.rays) - 1.0);
        // Start well behind the fiber, offset s across its shadow.
        double back = 4.0 / std::sqrt(fiber_.axis_ratio);
        Vec3 o{-ey * s - ex * back, ex * s - ey * back, 0.0};
        double weight = 1.0 / static_cast<double>(settings_.rays);
        double t;
        if (!section_.enter(o, incoming, t)) {
            // Only a stratum edge lost to rounding can miss; its power is kept.
            for (int c = 0; c < 3; ++c) r.budget.residual[c] += weight;
            return;
        }
        stack.clear();
        stack.push_back({o + t * incoming, incoming, false, 0, 0, {weight, weight, weight},
                         rng.branch_key(0)});
        while (!stack.empty()) {
            PathState st = stack.back();
            stack.pop_back();
            interact(st, h, r, stack);
        }
    }

    // The shading normal at a surface point: the geometric one tilted by alpha
    // towards u and perturbed by Gaussian angles of deviation beta, drawn in
    // proportion to its projected area towards the ray (rejection).
    Vec3 shading_normal(Vec3 n_geo, Vec3 d, bool inside, RayRandom &rng, BatchResult &r) const
    {
        if (!perturbed_) return n_geo;
        Vec3 u{0.0, 0.0, 1.0};
        Vec3 around = cross(u, n_geo);
        double facing_sign = inside ? 1.0 : -1.0; // facing when sign * d.n > 0
        for (int k = 0; k < max_normal_tries; ++k) {
            double a_l = fiber_.tilt, a_a = 0.0;
            if (fiber_.roughness > 0.0) {
                double g1, g2;
                rng.gaussian_pair(g1, g2);
                a_l += fiber_.roughness * g1;
                a_a = fiber_.roughness * g2;
            }
            Vec3 n = std::cos(a_a) * (std::cos(a_l) * n_geo + std::sin(a_l) * u) +
                     std::sin(a_a) * around;
            double projected = facing_sign * dot(d, n);
            if (fiber_.roughness == 0.0) {
                if (projected > 0.0) return n;
                break; // a fixed tilt facing away: the plain surface serves
            }
            if (rng.uniform() < projected) return n;
        }
        ++r.budget.normal_fallbacks;
        return n_geo;
    }

    void exit_ray(const PathState &st, Histogram &h, BatchResult &r) const
    {
        int cls = std::min(st.chords, static_cast<int>(class_P3));
        double theta_r, phi_r;
        angles_of(st.dir, theta_r, phi_r);
        for (int c = 0; c < 3; ++c) r.budget.exited[cls][c] += st.w[c];
        if (binning_.kind == Binning::cone) {
            r.off_cone_max = std::max(r.off_cone_max, std::fabs(theta_r + theta_i_));
            h.add(cls, theta_r, phi_r, st.w, 1.0);
        } else {
            // S = 2 q / cos theta_r, q the power fraction per steradian (docs/tracer.md).
            h.add(cls, theta_r, phi_r, st.w, 2.0 / std::cos(theta_r));
        }
    }

    void to_residual(const PathState &st, BatchResult &r) const
    {
        for (int c = 0; c < 3; ++c) r.budget.residual[c] += st.w[c];
    }

    // Follows a ray that leaves the surface point st.point with direction st.dir
    // on the side st.inside: it escapes, crosses the interior, or (with a
    // perturbed normal pointing it back) meets the same point again.
    void propagate(PathState st, Vec3 n_geo, Histogram &h, BatchResult &r,
                   std::vector<PathState> &stack) const
    {
        double along = dot(st.dir, n_geo);
        if (!st.inside) {
            if (along >= 0.0) {
                exit_ray(st, h, r); // convex: once outside and leaving, gone for good
                return;
            }
        } else if (along < 0.0) {
            if (st.chords >= settings_.max_paths ||
                std::max(st.w[0], std::max(st.w[1], st.w[2])) < floor_) {
                to_residual(st, r);
                return;
            }
            double t;
            Vec3 next;
            if (!section_.chord(st.point, st.dir, t, next)) {
                to_residual(st, r); // along the axis: never meets the surface again
                return;
            }
            bool any = false;
            for (int c = 0; c < 3; ++c)
                if (st.w[c] > 0.0) {
                    st.w[c] *= std::exp(-fiber_.sigma_a[c] * t);
                    any = any || st.w[c] > 0.0;
                }
            if (!any) return; // all absorbed: its power is in no tally and owed to none
            st.point = next;
            st.chords += 1;
            st.same_point = 0;
            stack.push_back(st);
            return;
        }
        // Pointed back into the surface it just left.
        if (++st.same_point > max_same_point_events) {
            to_residual(st, r);
            return;
        }
        stack.push_back(st);
    }

    void interact(const PathState &st, Histogram &h, BatchResult &r,
                  std::vector<PathState> &stack) const
    {
        ++r.budget.interactions;
        RayRandom rng(st.key);
        Vec3 n_geo = section_.normal(st.point);
        Vec3 n = shading_normal(n_geo, st.dir, st.inside, rng, r);
        double ratio = st.inside ? fiber_.eta : 1.0 / fiber_.eta;
        Scatter sc = scatter_at(st.dir, n, ratio);
        PathState refl = st, trans = st;
        refl.dir = sc.reflected;
        refl.key = rng.branch_key(0);
        trans.key = rng.branch_key(1);
        double f = sc.reflectance;
        for (int c = 0; c < 3; ++c) {
            refl.w[c] = st.w[c] * f;
            trans.w[c] = st.w[c] * (1.0 - f);
        }
        propagate(refl, n_geo, h, r, stack);
        if (f < 1.0) {
            trans.dir = sc.transmitted;
            trans.inside = !st.inside;
            propagate(trans, n_geo, h, r, stack);
        }
    }

    Fiber fiber_;
    TraceSettings settings_;
    Binning binning_;
    CrossSection section_;
    double theta_i_, phi_i_;
    bool perturbed_;
    SourceSpread spread_;
    bool spread_on_;
    double floor_; // weight below which a path inside is residual
};

} // namespace

const char *path_class_name(int c)
{
    static const char *const names[] = {"R", "TT", "TRT", "P3", "all"};
    return c >= 0 && c <= class_all ? names[c] : "?";
}

std::string check_fiber(const Fiber &f)
{
    if (!(std::isfinite(f.eta) && f.eta > 1.0 && f.eta <= 1e3)) return "eta must be a number in (1, 1000]";
    for (double s : f.sigma_a)
        if (!(s >= 0.0)) return "sigma_a must be >= 0 in every channel (inf is opaque)";
    if (!(std::isfinite(f.axis_ratio) && f.axis_ratio >= 0.1 && f.axis_ratio <= 1.0))
        return "the axis ratio a must be a number in [0.1, 1]";
    if (!std::isfinite(f.rotation)) return "the rotation must be a finite angle";
    if (!(std::fabs(f.tilt) <= 0.5 * 3.14159265358979323846 / 3.0))
        return "the tilt alpha must be a number in [-30, 30] degrees";
    if (!(f.roughness >= 0.0 && f.roughness <= 0.5)) return "the roughness beta must be in [0, 0.5] rad (about 28.6 deg)";
    return "";
}

std::string check_settings(const TraceSettings &s)
{
    if (s.rays < 1) return "rays must be at least 1";
    if (s.batches < 2 || s.batches > 1024) return "batches must be in [2, 1024]";
    if (s.rays < static_cast<uint64_t>(s.batches)) return "rays must be at least the number of batches";
    if (s.max_paths < 2 || s.max_paths > 100000) return "max paths must be in [2, 100000]";
    if (s.threads < 0 || s.threads > 256) return "threads must be in [0, 256]";
    return "";
}

std::string check_binning(const Fiber &fiber, const Binning &binning)
{
    if (binning.phi_bins < 1 || binning.phi_bins > 100000 || binning.theta_bins < 1 ||
        binning.theta_bins > 100000)
        return "bin counts must be in [1, 100000]";
    // Their product sizes every tally (and must stay far from int's range).
    if (binning.kind == Binning::sphere &&
        static_cast<uint64_t>(binning.theta_bins) * static_cast<uint64_t>(binning.phi_bins) > kMaxBins)
        return "theta bins x phi bins must be at most " + std::to_string(kMaxBins);
    if (binning.kind == Binning::cone && (fiber.tilt != 0.0 || fiber.roughness > 0.0))
        return "N(phi) on the specular cone needs a smooth, untilted fiber (tilt 0, roughness 0)";
    return "";
}

double TraceResult::phi_center(int k) const
{
    return -pi + (k + 0.5) * 2.0 * pi / binning.phi_bins;
}

double TraceResult::theta_center(int k) const
{
    if (binning.kind == Binning::cone) return -theta_i;
    return -0.5 * pi + (k + 0.5) * pi / binning.theta_bins;
}

static TraceResult run(const Fiber &fiber, double theta_i, double phi_i,
                       const SourceSpread *spread, const TraceSettings &settings,
                       const Binning &binning)
{
    std::string why = check_fiber(fiber);
    if (why.empty()) why = check_settings(settings);
    if (why.empty() && !(std::fabs(theta_i) < 0.5 * pi && std::isfinite(phi_i)))
        why = "theta_i must be inside (-90, 90) degrees and phi_i finite";
    if (why.empty() && spread &&
        !(spread->theta_lo <= spread->theta_hi && spread->phi_lo <= spread->phi_hi &&
          std::fabs(spread->theta_lo) < 0.5 * pi && std::fabs(spread->theta_hi) < 0.5 * pi &&
          std::isfinite(spread->phi_lo) && std::isfinite(spread->phi_hi)))
        why = "the source patch must have lo <= hi, theta inside (-90, 90) degrees";
    if (why.empty() && spread && binning.kind == Binning::cone)
        why = "an extended source needs the sphere binning";
    if (why.empty()) why = check_binning(fiber, binning);
    if (!why.empty()) throw std::invalid_argument(why);

    Binning b = binning;
    if (b.kind == Binning::cone) b.theta_bins = 1;
    Tracer tracer(fiber, settings, b, theta_i, phi_i, spread);

    int batches = settings.batches;
    std::vector<BatchResult> results(batches);
    std::atomic<int> next{0};
    auto worker = [&] {
        for (int k = next++; k < batches; k = next++) results[k] = tracer.run_batch(k);
    };
    int threads = settings.threads > 0 ? settings.threads
                                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::min(threads, batches);
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(worker);
    worker();
    for (auto &t : pool) t.join();

    TraceResult out;
    out.binning = b;
    out.theta_i = theta_i;
    out.phi_i = phi_i;
    size_t per_class = static_cast<size_t>(b.theta_bins) * b.phi_bins * 3;
    out.value.assign((class_all + 1) * per_class, 0.0);
    out.sigma.assign((class_all + 1) * per_class, 0.0);

    // Bin measure: dphi (cone) or the solid angle dphi (sin theta_hi - sin theta_lo).
    double dphi = 2.0 * pi / b.phi_bins;
    std::vector<double> measure(b.theta_bins);
    for (int k = 0; k < b.theta_bins; ++k) {
        if (b.kind == Binning::cone) {
            measure[k] = dphi;
        } else {
            double lo = -0.5 * pi + k * pi / b.theta_bins, hi = lo + pi / b.theta_bins;
            measure[k] = dphi * (std::sin(hi) - std::sin(lo));
        }
    }
    // Each batch holds every batches-th stratum: batches * its sum estimates the total.
    std::vector<double> est(batches);
    for (int cls = 0; cls <= class_all; ++cls)
        for (size_t i = 0; i < per_class; ++i) {
            double mean = 0.0;
            for (int k = 0; k < batches; ++k) {
                double v = 0.0;
                if (cls == class_all)
                    for (int c = 0; c < path_class_count; ++c) v += results[k].sum[c * per_class + i];
                else
                    v = results[k].sum[cls * per_class + i];
                est[k] = batches * v;
                mean += est[k];
            }
            mean /= batches;
            double var = 0.0;
            for (double e : est) var += (e - mean) * (e - mean);
            var /= (batches - 1);
            double m = measure[(i / 3) / b.phi_bins];
            size_t o = cls * per_class + i;
            out.value[o] = mean / m;
            out.sigma[o] = std::sqrt(var / batches) / m;
        }

    for (const BatchResult &r : results) {
        for (int cls = 0; cls < path_class_count; ++cls)
            for (int c = 0; c < 3; ++c) out.budget.exited[cls][c] += r.budget.exited[cls][c];
        for (int c = 0; c < 3; ++c) out.budget.residual[c] += r.budget.residual[c];
        out.budget.normal_fallbacks += r.budget.normal_fallbacks;
        out.budget.interactions += r.budget.interactions;
        out.off_cone_max = std::max(out.off_cone_max, r.off_cone_max);
    }
    return out;
}

TraceResult trace(const Fiber &fiber, double theta_i, double phi_i, const TraceSettings &settings,
                  const Binning &binning)
{
    return run(fiber, theta_i, phi_i, nullptr, settings, binning);
}

TraceResult trace_spread(const Fiber &fiber, const SourceSpread &source,
                         const TraceSettings &settings, const Binning &binning)
{
    return run(fiber, 0.5 * (source.theta_lo + source.theta_hi),
               0.5 * (source.phi_lo + source.phi_hi), &source, settings, binning);
}

} // namespace marschner_trace

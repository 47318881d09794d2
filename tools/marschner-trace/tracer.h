// Exact ray tracing of one infinitely long dielectric fiber lit by a distant
// source (docs/tracer.md): the estimator of N(phi) and S(omega_i, omega_r) per
// path class, with an energy budget that accounts for every ray.
#ifndef MARSCHNER_TRACE_TRACER_H
#define MARSCHNER_TRACE_TRACER_H

#include <cstdint>
#include <string>
#include <vector>

namespace marschner_trace {

// Path classes by the number p of chords through the interior.
enum PathClass { class_R = 0, class_TT = 1, class_TRT = 2, class_P3 = 3, path_class_count = 4 };
// Index of the sum over all classes in results.
constexpr int class_all = path_class_count;
const char *path_class_name(int c); // "R", "TT", "TRT", "P3", "all"

struct Fiber {
    double eta = 1.55;                    // index of refraction inside, 1 outside
    double sigma_a[3] = {0.5, 0.8, 1.4};  // absorption per channel, 1/radius; inf is opaque
    double axis_ratio = 1.0;              // a: minor over major axis of the cross section
    double rotation = 0.0;                // major axis angle from v towards w, radians
    double tilt = 0.0;                    // cuticle tilt alpha, radians; < 0 towards the root
    double roughness = 0.0;               // beta, std. deviation of the normal's angles, radians
};

// An empty string if the fiber can be traced, else what is wrong with it.
std::string check_fiber(const Fiber &fiber);

struct TraceSettings {
    uint64_t rays = 100000; // per incident direction, stratified over the projected width
    uint64_t seed = 1;
    int max_paths = 256;     // chords followed; energy still inside after them is residual
    int batches = 16;       // independent interleaved sets of strata, for the error estimate
    int threads = 0;        // 0: as many as the machine has; results do not depend on it
};

std::string check_settings(const TraceSettings &settings);

// The exit directions tallied: on the specular cone (N(phi), smooth untilted
// fibers only) or over the sphere (S). phi_r bins span (-180, 180] degrees,
// theta_r bins [-90, 90] (one bin on the cone).
// The most bins one trace tallies (theta x phi): 1e7 cells take 1 GB per 10 batches.
constexpr uint64_t kMaxBins = 10000000;

struct Binning {
    enum Kind { cone, sphere } kind = sphere;
    int theta_bins = 90;
    int phi_bins = 180;
};

// An empty string if the fiber can be tallied so (bin counts, their product,
// the cone's smooth untilted fiber), else what is wrong.
std::string check_binning(const Fiber &fiber, const Binning &binning);

// Energy bookkeeping of one incident direction, as fractions of the power
// intercepted by the fiber's projected width.
struct EnergyBudget {
    double exited[path_class_count][3] = {};
    double residual[3] = {};   // still inside after max_paths chords, below the weight
                               // floor (1e-12 of the ray's start), or trapped
    uint64_t normal_fallbacks = 0; // surface normals taken unperturbed after 1024 rejections
    uint64_t interactions = 0;
};

struct TraceResult {
    Binning binning;
    double theta_i = 0.0, phi_i = 0.0; // radians
    // Per (class 0..4, theta bin, phi bin, channel): the estimate and its
    // standard error, N in 1/rad (cone) or S in 1/sr (sphere).
    std::vector<double> value, sigma;
    EnergyBudget budget;
    double off_cone_max = 0.0; // cone: largest |theta_r + theta_i| of an exit, radians

    size_t index(int cls, int theta_bin, int phi_bin, int channel) const
    {
        return ((static_cast<size_t>(cls) * binning.theta_bins + theta_bin) * binning.phi_bins +
                phi_bin) * 3 + channel;
    }
    double phi_center(int k) const;   // radians, of phi_r bin k
    double theta_center(int k) const; // radians, of theta_r bin k (-theta_i on the cone)
};

// An extended distant source: incident directions drawn uniformly in solid
// angle over theta_i in [theta_lo, theta_hi], phi_i in [phi_lo, phi_hi]
// (radians). S is then averaged over the source as well as over each exit bin.
struct SourceSpread {
    double theta_lo = 0.0, theta_hi = 0.0, phi_lo = 0.0, phi_hi = 0.0;
};

// Traces one incident direction omega_i = (theta_i, phi_i), radians, |theta_i| <
// pi/2. Throws std::invalid_argument for a bad fiber, settings or binning.
TraceResult trace(const Fiber &fiber, double theta_i, double phi_i,
                  const TraceSettings &settings, const Binning &binning);

// Traces a source spread over a patch of directions (sphere binning only);
// theta_i and phi_i of the result are the patch's centre.
TraceResult trace_spread(const Fiber &fiber, const SourceSpread &source,
                         const TraceSettings &settings, const Binning &binning);

} // namespace marschner_trace

#endif

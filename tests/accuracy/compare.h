// The model against the traced fiber, lobe by lobe: the pieces the accuracy
// suite is made of. A Case is one fiber lit from one direction and one way of
// evaluating the model; the trace of its fiber is the physical reference
// (docs/tracer.md) and the model's N_p is averaged over the same phi bins.
#ifndef MARSCHNER_ACCURACY_COMPARE_H
#define MARSCHNER_ACCURACY_COMPARE_H

#include "tracer.h"

#include <marschner/marschner.h>

#include <cstdint>
#include <string>
#include <vector>

namespace accuracy {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;
constexpr int lobe_count = MARSCHNER_LOBE_COUNT; // R, TT, TRT
constexpr int channel_count = 3;
const char *lobe_name(int lobe); // "R", "TT", "TRT"

// One fiber (smooth: no tilt, no roughness; sigma_a per channel, axis ratio and
// the major axis' rotation from v towards w), lit at theta_i with phi_i = 0, and
// the model's azimuthal mode and feature bits. The model sees the fiber with its
// major axis along v, so it is evaluated at phi_i = -rotation, phi_r = phi - rotation.
struct Case {
    marschner_trace::Fiber fiber;
    double theta_i = 0.0;                         // radians
    int32_t azimuthal = MARSCHNER_AZIMUTHAL_EXACT; // enum marschner_azimuthal
    uint32_t features = MARSCHNER_FEATURE_ALL;    // enum marschner_feature bits
};

// How finely: rays per trace, phi bins over (-180, 180] deg, model points per bin,
// and independent traces (seeds seed, seed + 1, ...) whose spread is the noise.
struct Settings {
    uint64_t rays = 50000; // per replica, on average; at least 1009 replicas
    int bins = 360;
    int sub = 64;
    int replicas = 32; // the standard errors' degrees of freedom are replicas - 1
    uint64_t seed = 2003;
    int threads = 0;   // the tracer's; 0 is every core
};

// N on the specular cone per path class: the mean of `replicas` traces of the
// case's fiber at (theta_i, 0), with its standard error sd / sqrt(replicas).
// Replicas differ in seed and in their number of strata (about `rays`), so that
// where a bin's edge falls within its stratum differs from one to the next.
// (A stratified trace's own batch errors cannot serve: its batches interleave
// the strata, so each is stratified B times coarser, which overstates the error
// of the whole by about sqrt(B), and in a bin whose edges fall alike in every
// batch they collapse to nearly 0.) It depends on the fiber and theta_i only,
// so one trace serves every model mode.
marschner_trace::TraceResult trace_case(const Case &c, const Settings &s);

// The model's N_p per lobe, bin and channel, index (lobe * bins + bin) * 3 + channel:
// the mean over `sub` points in each bin of S_p cos^2 theta_d / M_p(theta_h) on
// the cone (theta_r = -theta_i, so theta_h = 0; alpha = 0, M_p(0) = 1/(sqrt(2 pi) beta_p)).
std::vector<double> model_n(const Case &c, int bins, int sub);

// The same at `points` equally spaced phi over (-pi, pi], no averaging: for
// finding where the model puts a caustic. Index (lobe * points + j) * 3 + channel.
std::vector<double> model_n_points(const Case &c, int points);

// One lobe and channel of one case.
struct Result {
    int lobe = 0, channel = 0;
    double power_trace = 0.0, power_model = 0.0; // integrals of N over phi
    double rel_l1 = 0.0;   // integral of |model - trace| over the traced power
    double chi2_dof = 0.0; // mean of z^2 over the bins that count, z = (model - trace) / sigma
    double max_z = 0.0;    // largest |z| over those bins
    double max_z_phi = 0.0; // where, radians
    int dof = 0;           // bins that count: resolved by the trace and not excluded
    int unmatched = 0;     // bins the trace left empty where the model is above 1e-9 of the peak
};

// A bin counts in the z statistics when the trace resolves it: its mean known to
// 5% (sigma <= 0.05 value). Past a lobe's ends, where a few rays per replica
// carry under 1e-6 of its power, the replicas' spread is no estimate of the error.
constexpr double resolved_rel_sigma = 0.05;

// Every lobe and channel of a case; `exclude[bin]` (optional, size bins) leaves
// a bin out of the z statistics (not out of L1), as at a caustic whose
// integrable infinity a finite sub-grid cannot average.
std::vector<Result> compare(const marschner_trace::TraceResult &trace, const std::vector<double> &model,
                            const std::vector<char> &exclude = {});

// The TRT caustics, one on each side of phi = 0 (index 0: phi < 0, 1: phi > 0):
// the model's from its own N_TRT at 0.01 deg spacing (its peak is the exit map's
// turning point, where N is infinite), the trace's as the centre of its
// brightest bin of bare TRT. Radians, channel 0.
struct Caustics {
    double model[2] = {0.0, 0.0};
    double trace[2] = {0.0, 0.0};
};
Caustics caustics(const Case &c, const marschner_trace::TraceResult &trace);

// The exclusion mask: bins within `halo` bins of the model's caustics.
std::vector<char> caustic_bins(const Caustics &k, int bins, int halo);

std::string describe(const Case &c); // "theta_i 30, a 1, rot 0, exact, features 23"

double median(std::vector<double> v);

} // namespace accuracy

#endif

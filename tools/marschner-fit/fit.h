// The fit: samples from tables, a Ceres problem over the model's parameters with
// the library's analytic gradient, several starts, and uncertainties.
#ifndef MARSCHNER_FIT_FIT_H
#define MARSCHNER_FIT_FIT_H

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "parameters.h"

namespace marschner_fit {

// Every sample of every table, in radians, with a weight per channel.
struct Data {
    std::vector<double> theta_i, phi_i, theta_r, phi_r;
    std::vector<double> value;  // 3 per sample, S in 1/sr
    std::vector<double> sigma;  // 3 per sample: the deviation each residual is divided by
    bool weighted = false;      // sigma from the tables (else 1: residuals in 1/sr)
    // The tables' own standard errors (floored as for weighting), 3 per sample,
    // whenever every table has them, weighted or not: the reduced chi-square.
    std::vector<double> error;
    size_t size() const { return theta_i.size(); }
};

enum class Weights { automatic, sigma, none };

// Reads the tables (through tools/tables) and checks them for fitting: quantity S,
// non-negative values, sigma in all or none. A sample's sigma is raised to at
// least sigma_floor times the median positive sigma of its table and channel: the
// standard error of a bin that few rays reached is itself unknown (0 where none
// did), and 1/sigma would weigh it without limit. Throws TableError (a table the
// reader refuses), UsageError (no table) or FitError (data the fit cannot use: a
// negative value, a value whose residual's square would overflow, mixed sigma,
// quantity not S), naming the file and the sample.
Data load_tables(const std::vector<std::string> &paths, Weights weights, double sigma_floor);
// The default: unweighted. Weighting a traced table by its Monte Carlo sigma
// makes the fit chase the faintest bins, where the model's own error is
// hundreds of sigma (docs/fit.md, "Weights").
constexpr Weights kDefaultWeights = Weights::none;

struct FitOptions {
    int32_t azimuthal = MARSCHNER_AZIMUTHAL_CUBIC;
    std::string loss = "huber"; // huber, cauchy or none, on each sample's three residuals
    double loss_scale = 3.0;    // in units of the residual (sigma)
    int max_iterations = 100;
    int threads = 1;
    bool covariance = true;
    // A delete-one jackknife over incident directions (fit.cpp): the
    // uncertainty that includes the model's misfit.
    bool jackknife = true;
};

struct StartResult {
    ParameterSet start, end;
    double initial_cost = 0, final_cost = 0;
    int iterations = 0;
    bool usable = false;
    std::string termination;
};

struct FitResult {
    ParameterSet params;          // the best start's result, ties applied
    std::vector<StartResult> starts;
    size_t best = 0;
    double seconds = 0;           // wall time of every start and the covariance
    size_t residuals = 0;
    double residual_variance = 0; // 2 cost / (residuals - free parameters)
    bool covariance_ok = false;
    std::string covariance_note;
    // Ceres' one sigma, scaled by the residual variance, over the determined free
    // parameters; NaN for the others.
    std::array<double, kParamCount> covariance_stddev{};
    std::vector<int> free;                        // indices of the free parameters
    std::vector<int> covariance_free;             // those the covariance is over
    std::vector<std::vector<double>> correlation; // over `covariance_free`
    // The Gauss-Newton one sigma from the Jacobian at the fit (without the
    // robust loss), infinite along a direction the cost is flat in; NaN if not free.
    std::array<double, kParamCount> jacobian_stddev{};
    // The free parameters these data do not determine (docs/fit.md,
    // "Undetermined parameters"): the cost is flat along them (a zero Jacobian
    // column or a null direction through them), or a one sigma (the Jacobian's,
    // Ceres' or the jackknife's) exceeds kUndeterminedRatio of their magnitude.
    // Their values are arbitrary; no sigma is given for them.
    std::array<bool, kParamCount> undetermined{};
    // Delete-one jackknife over groups of samples (incident directions, or
    // (theta_i, phi_i, theta_r) rows when there are fewer than kMinGroups
    // directions): one sigma per parameter, NaN if not free or not computed.
    std::array<double, kParamCount> jackknife_stddev{};
    size_t jackknife_groups = 0;  // 0: not computed
    std::string jackknife_note;   // how the groups were formed, or why none
    // sum ((S_model - S) / error)^2 / (residuals - free) over the tables' own
    // errors; NaN when the tables have none.
    double reduced_chi_square = 0;
};

// A parameter's one sigma beyond max(|value|, kUndeterminedRange * its bounds'
// width) leaves the value undetermined: more than 100 % uncertain, or, near 0, by
// more than 1 % of everything it may be.
constexpr double kUndeterminedRange = 0.01;

// The fewest groups a jackknife is computed over, and the most (more directions
// are merged into this many blocks, each a fit).
constexpr size_t kMinGroups = 5;
constexpr size_t kMaxGroups = 20;

// The index of each sample's group for the jackknife, and how they were formed.
std::vector<size_t> jackknife_groups(const Data &data, size_t &count, std::string &how);

// Fits from each start (all with the same free, fixed and tied states) and keeps
// the lowest final cost. Throws UsageError if no parameter is free, FitError if
// the data are too few or no start gives a valid model.
FitResult fit(const Data &data, const std::vector<ParameterSet> &starts, const FitOptions &options);

} // namespace marschner_fit

#endif

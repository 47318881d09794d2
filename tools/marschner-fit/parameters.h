// The fitted parameters: the fifteen of marschner_eval_gradient_batch, each free,
// fixed or (TT and TRT lobes) tied to the R lobe, with a start value and bounds.
#ifndef MARSCHNER_FIT_PARAMETERS_H
#define MARSCHNER_FIT_PARAMETERS_H

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <marschner/marschner.h>

#include "cli.h"

namespace marschner_fit {

constexpr int kParamCount = MARSCHNER_PARAM_COUNT;

enum class State { fixed, free, tied };

struct ParamInfo {
    const char *name;     // as in flags, the report and the JSON file's stddev_ keys
    const char *alias;    // a second name (the paper's symbol), or nullptr
    bool angle;           // shown in degrees on the command line and in the report
    double lower, upper;  // bounds in library units (radians, 1/radius)
    int tied_to;          // the R lobe parameter it may be tied to, or -1
    double tie_factor;    // value = tie_factor * master when tied
};

// The table of all fifteen, indexed by enum marschner_param.
const ParamInfo &param_info(int k);

// The index of a name or alias (case-sensitive), or -1.
int param_index(const std::string &name);

// A bad flag or parameter name: the message says which and why (exit 2).
using UsageError = marschner_tools::UsageError;

// A run that cannot go on with these data: a table the fit cannot use, a fit
// that fails (exit 1).
class FitError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ParameterSet {
    std::array<State, kParamCount> state{};
    std::array<double, kParamCount> value{}; // library units; tied entries follow their master

    // Library defaults; alpha_R, beta_R and sigma_a free, TT and TRT tied, the rest fixed.
    static ParameterSet defaults(int32_t azimuthal);

    // Sets every tied entry from its master.
    void apply_ties();
    // The library struct for these values (ties applied to a copy).
    marschner_params_t to_params(int32_t azimuthal) const;
    std::vector<int> free_indices() const;
    // Throws UsageError if a value is outside its bounds (or a tied one's master
    // makes it so).
    void check_bounds(int32_t azimuthal) const;
};

// The lower bound of parameter k; eta's depends on the evaluation mode.
double lower_bound(int k, int32_t azimuthal);

// Value in display units (degrees for angles) and back.
double to_display(int k, double v);
double from_display(int k, double v);
const char *display_unit(int k);

} // namespace marschner_fit

#endif

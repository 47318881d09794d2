#include "parameters.h"

#include <cmath>
#include <cstdio>

namespace marschner_fit {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Bounds from physics, inside what the library accepts (README's table): an index
// above 1, absorption >= 0, a in (1/sqrt(2), 1], widths > 0. alpha_R stays within
// +-60 deg so that a tied alpha_TRT = -3 alpha_R / 2 stays within +-90 deg.
const ParamInfo kInfo[kParamCount] = {
    {"eta", nullptr, false, 1.0, 10.0, -1, 0.0},
    {"sigma_a_R", nullptr, false, 0.0, 1e3, -1, 0.0},
    {"sigma_a_G", nullptr, false, 0.0, 1e3, -1, 0.0},
    {"sigma_a_B", nullptr, false, 0.0, 1e3, -1, 0.0},
    {"eccentricity", "a", false, 0.70710678118654752 + 1e-6, 1.0, -1, 0.0},
    {"alpha_R", nullptr, true, -60 * kDeg, 60 * kDeg, -1, 0.0},
    {"alpha_TT", nullptr, true, -90 * kDeg, 90 * kDeg, MARSCHNER_PARAM_ALPHA_R, -0.5},
    {"alpha_TRT", nullptr, true, -90 * kDeg, 90 * kDeg, MARSCHNER_PARAM_ALPHA_R, -1.5},
    {"beta_R", nullptr, true, 0.05 * kDeg, 90 * kDeg, -1, 0.0},
    {"beta_TT", nullptr, true, 0.05 * kDeg, 180 * kDeg, MARSCHNER_PARAM_BETA_R, 0.5},
    {"beta_TRT", nullptr, true, 0.05 * kDeg, 180 * kDeg, MARSCHNER_PARAM_BETA_R, 2.0},
    {"glint_scale", "k_G", false, 0.0, 100.0, -1, 0.0},
    {"glint_width", "w_c", true, 0.5 * kDeg, 180 * kDeg, -1, 0.0},
    {"glint_fade", nullptr, false, 1e-3, 10.0, -1, 0.0},
    {"glint_limit", nullptr, false, 1e-3, 2.0, -1, 0.0},
};

} // namespace

const ParamInfo &param_info(int k) { return kInfo[k]; }

int param_index(const std::string &name)
{
    for (int k = 0; k < kParamCount; ++k)
        if (name == kInfo[k].name || (kInfo[k].alias && name == kInfo[k].alias)) return k;
    return -1;
}

double lower_bound(int k, int32_t azimuthal)
{
    if (k != MARSCHNER_PARAM_ETA) return kInfo[k].lower;
    // The cubic needs eta > 2/sqrt(3) (README); exact Snell any eta > 1.
    return azimuthal == MARSCHNER_AZIMUTHAL_EXACT ? 1.0 + 1e-6 : 1.1547005383792515 + 1e-6;
}

static double *field(marschner_params_t &p, int k)
{
    switch (k) {
    case MARSCHNER_PARAM_ETA: return &p.eta;
    case MARSCHNER_PARAM_ECCENTRICITY: return &p.eccentricity;
    case MARSCHNER_PARAM_GLINT_SCALE: return &p.glint_scale;
    case MARSCHNER_PARAM_GLINT_WIDTH: return &p.glint_width;
    case MARSCHNER_PARAM_GLINT_FADE: return &p.glint_fade;
    case MARSCHNER_PARAM_GLINT_LIMIT: return &p.glint_limit;
    default: break;
    }
    if (k <= MARSCHNER_PARAM_SIGMA_A_B) return &p.sigma_a[k - MARSCHNER_PARAM_SIGMA_A_R];
    if (k <= MARSCHNER_PARAM_ALPHA_TRT) return &p.alpha[k - MARSCHNER_PARAM_ALPHA_R];
    return &p.beta[k - MARSCHNER_PARAM_BETA_R];
}

ParameterSet ParameterSet::defaults(int32_t azimuthal)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = azimuthal;
    ParameterSet s;
    for (int k = 0; k < kParamCount; ++k) {
        s.value[k] = *field(p, k);
        s.state[k] = kInfo[k].tied_to >= 0 ? State::tied : State::fixed;
    }
    for (int k : {MARSCHNER_PARAM_ALPHA_R, MARSCHNER_PARAM_BETA_R, MARSCHNER_PARAM_SIGMA_A_R,
                  MARSCHNER_PARAM_SIGMA_A_G, MARSCHNER_PARAM_SIGMA_A_B})
        s.state[k] = State::free;
    return s;
}

void ParameterSet::apply_ties()
{
    for (int k = 0; k < kParamCount; ++k)
        if (state[k] == State::tied) value[k] = kInfo[k].tie_factor * value[kInfo[k].tied_to];
}

marschner_params_t ParameterSet::to_params(int32_t azimuthal) const
{
    ParameterSet s = *this;
    s.apply_ties();
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = azimuthal;
    for (int k = 0; k < kParamCount; ++k) *field(p, k) = s.value[k];
    return p;
}

std::vector<int> ParameterSet::free_indices() const
{
    std::vector<int> out;
    for (int k = 0; k < kParamCount; ++k)
        if (state[k] == State::free) out.push_back(k);
    return out;
}

// A value as a message shows it: 6 significant digits.
static std::string shown(double x)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

void ParameterSet::check_bounds(int32_t azimuthal) const
{
    ParameterSet s = *this;
    s.apply_ties();
    for (int k = 0; k < kParamCount; ++k) {
        const ParamInfo &info = kInfo[k];
        double lower = lower_bound(k, azimuthal);
        if (!std::isfinite(s.value[k]) || s.value[k] < lower || s.value[k] > info.upper)
            throw UsageError(std::string(info.name) + " = " + shown(to_display(k, s.value[k])) +
                             display_unit(k) + " is outside its bounds [" +
                             shown(to_display(k, lower)) + ", " +
                             shown(to_display(k, info.upper)) + "]" + display_unit(k) +
                             (s.state[k] == State::tied ? " (tied to " +
                                  std::string(kInfo[info.tied_to].name) + ")" : std::string()));
    }
}

double to_display(int k, double v) { return kInfo[k].angle ? v / kDeg : v; }
double from_display(int k, double v) { return kInfo[k].angle ? v * kDeg : v; }
const char *display_unit(int k) { return kInfo[k].angle ? " deg" : ""; }

} // namespace marschner_fit

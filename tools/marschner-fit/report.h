// What a fit is reported as: the text on stdout, the JSON parameter file
// (docs/fit.md) and the curves of data against fit, as CSV or a PNG.
#ifndef MARSCHNER_FIT_REPORT_H
#define MARSCHNER_FIT_REPORT_H

#include <ostream>
#include <string>
#include <vector>

#include "fit.h"

namespace marschner_fit {

struct RunInfo {
    std::vector<std::string> tables;
    std::string loss;
    double loss_scale = 0;
    int32_t azimuthal = MARSCHNER_AZIMUTHAL_CUBIC;
};

// Residual statistics per lobe region: each sample belongs to the lobe that
// dominates the fitted model there (summed over channels).
struct RegionStats {
    size_t count = 0;
    double rms = 0, max = 0;
};

struct ResidualSummary {
    RegionStats all, lobe[3];
};

ResidualSummary summarize_residuals(const Data &data, const FitResult &fit, int32_t azimuthal);

// What a reader of the fit should be told: a reduced chi-square far above 1
// (the model does not explain the data within the tables' errors), a free
// parameter at its bound, an implausible value, uncertainties dominated by the
// misfit. The rules are in docs/fit.md ("Warnings").
std::vector<std::string> fit_warnings(const Data &data, const FitResult &fit, int32_t azimuthal);

void print_report(std::ostream &out, const RunInfo &run, const Data &data, const FitResult &fit,
                  const ResidualSummary &residuals);

// The parameter file (docs/fit.md), written to path.
void write_params_json(const std::string &path, const RunInfo &run, const FitResult &fit);

// Curves of data and fit through each incident direction: S against phi_r on the
// specular cone (theta_r nearest -theta_i) and against theta_r at the phi_r
// nearest phi_i, written to path.
void write_curves_csv(const std::string &path, const Data &data, const FitResult &fit,
                      int32_t azimuthal);

// Whether /usr/bin/python3 with matplotlib is there to draw the curves.
bool curves_png_available();

// A PNG of the curves through /usr/bin/python3 and matplotlib (check
// curves_png_available first), written to png_path; throws on failure.
void write_curves_png(const std::string &png_path, const Data &data, const FitResult &fit,
                      int32_t azimuthal);

} // namespace marschner_fit

#endif

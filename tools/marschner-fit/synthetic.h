// Samples made by the library itself at known parameters, with Gaussian noise of
// a known deviation: the input of the recovery tests and the benchmark.
#ifndef MARSCHNER_FIT_SYNTHETIC_H
#define MARSCHNER_FIT_SYNTHETIC_H

#include <cstdint>

#include "fit.h"

namespace marschner_fit {

// n directions: theta_i uniform in [-60, 60] deg, theta_r in [-80, 80] deg, phi_i
// = 0, phi_r uniform over the circle. Each channel gets sigma = relative S +
// absolute and a value S + sigma N(0, 1); the sigma goes with it as its weight.
Data synthesize(const marschner_params_t &truth, size_t n, double relative, double absolute,
                uint64_t seed);

} // namespace marschner_fit

#endif

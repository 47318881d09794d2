#include "synthetic.h"

#include <random>

namespace marschner_fit {

Data synthesize(const marschner_params_t &truth, size_t n, double relative, double absolute,
                uint64_t seed)
{
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    Data d;
    d.weighted = true;
    for (size_t i = 0; i < n; ++i) {
        d.theta_i.push_back((-60 + 120 * uniform(rng)) * kDeg);
        d.theta_r.push_back((-80 + 160 * uniform(rng)) * kDeg);
        d.phi_i.push_back(0.0);
        d.phi_r.push_back((-180 + 360 * uniform(rng)) * kDeg);
    }
    marschner_model_t *model = nullptr;
    if (marschner_model_create(&truth, &model) != MARSCHNER_SUCCESS)
        throw FitError("synthesize: the true parameters do not make a model");
    std::vector<double> s(3 * n);
    marschner_eval_angles_batch(model, n, d.theta_i.data(), d.phi_i.data(), d.theta_r.data(),
                                d.phi_r.data(), s.data(), nullptr);
    marschner_model_destroy(model);
    for (size_t j = 0; j < 3 * n; ++j) {
        double sigma = relative * s[j] + absolute;
        d.sigma.push_back(sigma);
        d.value.push_back(s[j] + sigma * normal(rng));
    }
    return d;
}

} // namespace marschner_fit

#include "optics.h"

#include <algorithm>

namespace marschner_trace {

double fresnel_unpolarised(double cos_i, double ratio)
{
    double sin2_t = ratio * ratio * (1.0 - cos_i * cos_i);
    if (sin2_t >= 1.0) return 1.0;
    double cos_t = std::sqrt(1.0 - sin2_t);
    // r_s = (n1 cos_i - n2 cos_t)/(n1 cos_i + n2 cos_t), r_p with the cosines swapped.
    double rs = (ratio * cos_i - cos_t) / (ratio * cos_i + cos_t);
    double rp = (cos_i - ratio * cos_t) / (cos_i + ratio * cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

Scatter scatter_at(Vec3 d, Vec3 n, double ratio)
{
    Vec3 nf = dot(d, n) < 0.0 ? n : -1.0 * n; // the normal on the incident side
    double cos_i = std::min(1.0, -dot(d, nf));
    Scatter s;
    s.reflected = d + (2.0 * cos_i) * nf;
    double sin2_t = ratio * ratio * (1.0 - cos_i * cos_i);
    if (sin2_t >= 1.0) return s;
    double cos_t = std::sqrt(1.0 - sin2_t);
    s.reflectance = fresnel_unpolarised(cos_i, ratio);
    s.transmitted = normalized(ratio * d + (ratio * cos_i - cos_t) * nf);
    return s;
}

} // namespace marschner_trace

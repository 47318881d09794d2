// One dielectric interface in 3D: Snell's law and the unpolarised Fresnel
// reflectance at the true angle of incidence.
#ifndef MARSCHNER_TRACE_OPTICS_H
#define MARSCHNER_TRACE_OPTICS_H

#include "vec3.h"

namespace marschner_trace {

struct Scatter {
    double reflectance = 1.0; // unpolarised F; 1 under total internal reflection
    Vec3 reflected;
    Vec3 transmitted;         // meaningful only when reflectance < 1
};

// The ray with unit direction d meets an interface with unit normal n (either
// orientation), going from index n1 into index n2; ratio = n1 / n2.
Scatter scatter_at(Vec3 d, Vec3 n, double ratio);

// Unpolarised Fresnel reflectance for cos(incidence) cos_i in [0, 1] and
// ratio = n1 / n2: the mean of the s and p parts.
double fresnel_unpolarised(double cos_i, double ratio);

} // namespace marschner_trace

#endif

// A small 3-vector for the tracer. World frame = fiber frame: x = v, y = w,
// z = u (the fiber axis, root to tip).
#ifndef MARSCHNER_TRACE_VEC3_H
#define MARSCHNER_TRACE_VEC3_H

#include <cmath>

namespace marschner_trace {

struct Vec3 {
    double x = 0.0, y = 0.0, z = 0.0;
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3 normalized(Vec3 a) { return (1.0 / std::sqrt(dot(a, a))) * a; }

// The direction of (theta, phi): theta from the normal plane towards u, phi
// from v towards w (docs/model.md).
inline Vec3 direction(double theta, double phi)
{
    return {std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta)};
}

// theta and phi of a unit direction; atan2 keeps theta accurate near +-90 deg.
inline void angles_of(Vec3 d, double &theta, double &phi)
{
    theta = std::atan2(d.z, std::hypot(d.x, d.y));
    phi = std::atan2(d.y, d.x);
}

} // namespace marschner_trace

#endif

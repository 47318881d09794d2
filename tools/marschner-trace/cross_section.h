// The fiber's cross section: an ellipse in the normal plane with semi-axes
// 1/sqrt(a) along its major axis and sqrt(a) along its minor one, so its area
// is that of the unit circle for every axis ratio a; the major axis lies at
// angle `rotation` from v towards w.
#ifndef MARSCHNER_TRACE_CROSS_SECTION_H
#define MARSCHNER_TRACE_CROSS_SECTION_H

#include "vec3.h"

namespace marschner_trace {

class CrossSection {
public:
    CrossSection(double axis_ratio, double rotation);

    // Half the width of the shadow the section casts along the normal-plane
    // direction (dx, dy), a unit 2D vector: the support of the ellipse across it.
    double half_width(double dx, double dy) const;

    // The first point where the ray from outside point o with direction d
    // enters (distance along d, >= 0); false if it misses.
    bool enter(Vec3 o, Vec3 d, double &t) const;

    // From a surface point p, the distance along d (pointing inwards) to where
    // the ray leaves the interior, and that exit point, put back on the surface.
    // False if d has no component in the normal plane.
    bool chord(Vec3 p, Vec3 d, double &t, Vec3 &exit) const;

    // Outward unit normal at a surface point (in the normal plane).
    Vec3 normal(Vec3 p) const;

private:
    double a_, b_;   // semi-axes: major, minor
    double mx_, my_; // unit major axis in the normal plane
};

} // namespace marschner_trace

#endif

#include "cross_section.h"

#include <cmath>

namespace marschner_trace {

CrossSection::CrossSection(double axis_ratio, double rotation)
    : a_(1.0 / std::sqrt(axis_ratio)), b_(std::sqrt(axis_ratio)), mx_(std::cos(rotation)),
      my_(std::sin(rotation))
{
}

double CrossSection::half_width(double dx, double dy) const
{
    // Across the shadow: e = (-dy, dx); support h(e) = sqrt(A^2 (e.m)^2 + B^2 (e.m_perp)^2).
    double ex = -dy, ey = dx;
    double em = ex * mx_ + ey * my_, ep = -ex * my_ + ey * mx_;
    return std::sqrt(a_ * a_ * em * em + b_ * b_ * ep * ep);
}

bool CrossSection::enter(Vec3 o, Vec3 d, double &t) const
{
    // In coordinates scaled to the unit circle: |X + t D|^2 = 1.
    double X = (o.x * mx_ + o.y * my_) / a_, Y = (-o.x * my_ + o.y * mx_) / b_;
    double DX = (d.x * mx_ + d.y * my_) / a_, DY = (-d.x * my_ + d.y * mx_) / b_;
    double qa = DX * DX + DY * DY, qb = X * DX + Y * DY, qc = X * X + Y * Y - 1.0;
    if (!(qa > 0.0)) return false;
    double disc = qb * qb - qa * qc;
    if (disc < 0.0) {
        // A ray inside the shadow that rounding puts just off the edge grazes it.
        if (disc < -1e-12 * qb * qb) return false;
        disc = 0.0;
    }
    // The smaller root, written to avoid cancellation (qb < 0 when o is behind).
    double q = -qb + std::sqrt(disc);
    t = qc / q;
    return t >= 0.0;
}

bool CrossSection::chord(Vec3 p, Vec3 d, double &t, Vec3 &exit) const
{
    double X = (p.x * mx_ + p.y * my_) / a_, Y = (-p.x * my_ + p.y * mx_) / b_;
    double DX = (d.x * mx_ + d.y * my_) / a_, DY = (-d.x * my_ + d.y * mx_) / b_;
    double qa = DX * DX + DY * DY;
    if (!(qa > 1e-300)) return false;
    // |X| = 1 at a surface point, so the roots are 0 and -2 (X.D)/|D|^2.
    t = -2.0 * (X * DX + Y * DY) / qa;
    if (!(t > 0.0)) return false;
    double EX = X + t * DX, EY = Y + t * DY;
    double len = std::hypot(EX, EY);
    EX /= len;
    EY /= len;
    double lx = EX * a_, ly = EY * b_;
    exit = {lx * mx_ - ly * my_, lx * my_ + ly * mx_, p.z + t * d.z};
    return true;
}

Vec3 CrossSection::normal(Vec3 p) const
{
    double lx = p.x * mx_ + p.y * my_, ly = -p.x * my_ + p.y * mx_;
    double nx = lx / (a_ * a_), ny = ly / (b_ * b_);
    double len = std::hypot(nx, ny);
    nx /= len;
    ny /= len;
    return {nx * mx_ - ny * my_, nx * my_ + ny * mx_, 0.0};
}

} // namespace marschner_trace

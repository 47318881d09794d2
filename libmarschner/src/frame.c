/* The fiber frame of the direction calls (frame.h). */
#include <float.h>
#include <math.h>

#include "frame.h"

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

int direction_scaled_slow(const double *x, double out[3])
{
    /* Each component on its own: a NaN fails the comparison, and a sum of finite
     * ones can overflow. */
    double a = fabs(x[0]), b = fabs(x[1]), c = fabs(x[2]);
    if (!(a <= DBL_MAX && b <= DBL_MAX && c <= DBL_MAX)) return 0;
    double m = fmax(a, fmax(b, c));
    if (!(m > 0.0)) return 0;
    /* Powers of two are exact; at most three steps from any finite m. A component
     * pushed below 2^-1022 is more than 2^800 below m and loses bits only far below
     * m's rounding. */
    out[0] = x[0], out[1] = x[1], out[2] = x[2];
    for (; m > 0x1p200; m *= 0x1p-400) out[0] *= 0x1p-400, out[1] *= 0x1p-400, out[2] *= 0x1p-400;
    for (; m < 0x1p-200; m *= 0x1p400) out[0] *= 0x1p400, out[1] *= 0x1p400, out[2] *= 0x1p400;
    return 1;
}

/* x / |x| with one root and one division, the components times the reciprocal. */
static void unit(const double *x, double out[3])
{
    double inv = 1.0 / sqrt(dot3(x, x));
    out[0] = x[0] * inv, out[1] = x[1] * inv, out[2] = x[2] * inv;
}

void frame_make(const double *t, const double *v, frame *f)
{
    unit(t, f->u);
    double axis[3] = {0.0, 0.0, 0.0};
    if (!v) {
        int k = 0;
        for (int j = 1; j < 3; ++j)
            if (fabs(f->u[j]) < fabs(f->u[k])) k = j;
        axis[k] = 1.0;
        v = axis;
    }
    /* v's part across u, made unit; frame_ok keeps it at least 1e-9 of |v|. */
    double along = dot3(v, f->u);
    double perp[3] = {v[0] - along * f->u[0], v[1] - along * f->u[1], v[2] - along * f->u[2]};
    /* Once more: the first pass leaves a part along u of rounding over the fraction
     * of v across u, which would tilt theta by as much; the second leaves rounding. */
    along = dot3(perp, f->u);
    for (int k = 0; k < 3; ++k) perp[k] -= along * f->u[k];
    unit(perp, f->v);
    f->w[0] = f->u[1] * f->v[2] - f->u[2] * f->v[1];
    f->w[1] = f->u[2] * f->v[0] - f->u[0] * f->v[2];
    f->w[2] = f->u[0] * f->v[1] - f->u[1] * f->v[0];
}

/* theta from s = |d| sin theta and c = |d| cos theta >= 0 with one division and
 * atan of a ratio within [-1, 1] (cheaper than atan2): atan(s / c) where |s| <= c,
 * pi/2 - atan(c / |s|) beyond, where theta nears +-pi/2 (an absolute error of
 * half an ulp of pi/2 there, as atan2's rounded result has). */
static double theta_of(double s, double c)
{
    static const double half_pi = 1.5707963267948966;
    return fabs(s) <= c ? atan(s / c) : copysign(half_pi - atan(c / fabs(s)), s);
}

/* atan2(y, x) from atan of a ratio within [-1, 1] (cheaper than atan2), the half
 * turn added as pi_hi + pi_lo so that angles near +-pi keep their last bits; 0 for
 * (0, 0), a direction along the fiber (eval.h). */
static double angle_of(double y, double x)
{
    static const double pi_hi = 3.141592653589793, pi_lo = 1.2246467991473532e-16;
    static const double half_pi = 1.5707963267948966;
    if (fabs(y) > fabs(x)) return copysign(half_pi, y) - atan(x / y);
    if (x == 0.0) return 0.0; /* and y = 0 */
    double a = atan(y / x);
    if (x > 0.0) return a;
    return y < 0.0 || (y == 0.0 && signbit(y)) ? (a - pi_lo) - pi_hi : (a + pi_lo) + pi_hi;
}

void frame_angles(const frame *f, const double *wi, const double *wr, int absolute,
                  double *theta_i, double *phi_i, double *theta_r, double *phi_r)
{
    double vi = dot3(wi, f->v), wi_ = dot3(wi, f->w);
    double vr = dot3(wr, f->v), wr_ = dot3(wr, f->w);
    *theta_i = theta_of(dot3(wi, f->u), sqrt(vi * vi + wi_ * wi_));
    *theta_r = theta_of(dot3(wr, f->u), sqrt(vr * vr + wr_ * wr_));
    double cross = vi * wr_ - wi_ * vr, dot = vi * vr + wi_ * wr_;
    if (absolute || (cross == 0.0 && dot == 0.0)) { /* also where one lies along u */
        *phi_i = angle_of(wi_, vi);
        *phi_r = angle_of(wr_, vr);
        return;
    }
    *phi_i = 0.0;
    *phi_r = angle_of(cross, dot); /* the angle from the one projection to the other */
}

void frame_from_angles(const frame *f, double theta, double phi, double d[3])
{
    double st = sin(theta), ct = cos(theta), sp = sin(phi), cp = cos(phi);
    for (int k = 0; k < 3; ++k) d[k] = st * f->u[k] + ct * (cp * f->v[k] + sp * f->w[k]);
}

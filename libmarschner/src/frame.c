/* The fiber frame: orthonormalisation with scaling, and the angles of a direction. */
#include <math.h>
#include <stddef.h>

#include "frame.h"

/* x / |x| with scaling so that huge or tiny components neither overflow nor
 * underflow; 0 for a zero or non-finite vector. */
static int normalize(const double *x, double out[3])
{
    /* Each component on its own: fmax drops NaN, and a sum of finite ones can
     * overflow. */
    if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2])) return 0;
    double m = fmax(fabs(x[0]), fmax(fabs(x[1]), fabs(x[2])));
    if (!(m > 0.0)) return 0;
    double y[3] = {x[0] / m, x[1] / m, x[2] / m};
    double len = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
    for (int k = 0; k < 3; ++k) out[k] = y[k] / len;
    return 1;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

int frame_make(const double *tangent, const double *v, frame *f)
{
    if (!normalize(tangent, f->u)) return 0;
    double vn[3];
    if (v) {
        if (!normalize(v, vn)) return 0;
    } else {
        /* The coordinate axis least aligned with u. */
        int k = 0;
        for (int j = 1; j < 3; ++j)
            if (fabs(f->u[j]) < fabs(f->u[k])) k = j;
        vn[0] = vn[1] = vn[2] = 0.0;
        vn[k] = 1.0;
    }
    double along = dot3(vn, f->u);
    double perp[3] = {vn[0] - along * f->u[0], vn[1] - along * f->u[1],
                      vn[2] - along * f->u[2]};
    /* Parallel within 1e-9 rad leaves a frame that is mostly rounding. */
    if (sqrt(dot3(perp, perp)) < 1e-9 || !normalize(perp, f->v)) return 0;
    cross3(f->u, f->v, f->w);
    return 1;
}

int direction_ok(const double *d)
{
    double unit[3];
    return normalize(d, unit);
}

void frame_to_angles(const frame *f, const double *d, double *theta, double *phi)
{
    double x[3];
    normalize(d, x);
    double s = dot3(x, f->u), pv = dot3(x, f->v), pw = dot3(x, f->w);
    *theta = atan2(s, sqrt(pv * pv + pw * pw)); /* accurate near +-pi/2, unlike asin */
    *phi = atan2(pw, pv);                       /* 0 along the fiber */
}

void frame_from_angles(const frame *f, double theta, double phi, double d[3])
{
    double st = sin(theta), ct = cos(theta), sp = sin(phi), cp = cos(phi);
    for (int k = 0; k < 3; ++k) d[k] = st * f->u[k] + ct * (cp * f->v[k] + sp * f->w[k]);
}

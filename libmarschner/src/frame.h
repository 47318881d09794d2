/* The fiber frame of the direction calls and the angles of a direction in it
 * (eval.h: u along the tangent, v the tangent-free part of the given v, w = u x v).
 * Internal. */
#ifndef MARSCHNER_FRAME_H
#define MARSCHNER_FRAME_H

#include <float.h>
#include <math.h>

typedef struct frame {
    double u[3], v[3], w[3]; /* orthonormal: u along the fiber, w = u x v */
} frame;

/* x scaled by a power of two (exactly) so that its largest component lies within
 * [2^-200, 2^200], into out; 0 for a zero or non-finite vector (frame.c). */
int direction_scaled_slow(const double *x, double out[3]);

/* x, or x scaled by a power of two (exactly), into out, with |x|^2 within
 * [2^-400, 2^401], where products of up to four components neither overflow nor
 * underflow; 0 for a zero or non-finite vector. Angles from atan2 do not depend on
 * the scale. */
static inline int direction_scaled(const double *x, double out[3])
{
    /* |x|^2 in range proves every component finite and one nonzero (a NaN fails
     * the comparison); the rest, rare, takes the component-wise path. */
    double q = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    if (!(q >= 0x1p-400 && q <= 0x1p400)) return direction_scaled_slow(x, out);
    out[0] = x[0], out[1] = x[1], out[2] = x[2];
    return 1;
}

/* Whether a tangent and v (or NULL), as direction_scaled left them, make a frame: v
 * at least 1e-9 rad from parallel to the tangent, |t x v|^2 >= 1e-18 |t|^2 |v|^2,
 * tested without a root or a division (with |t|^2 and |v|^2 within 2^+-401, both
 * sides lie within 2^+-862; a |t x v|^2 that underflows is far below the bound). */
static inline int frame_ok(const double *t, const double *v)
{
    if (!v) return 1;
    double c0 = t[1] * v[2] - t[2] * v[1], c1 = t[2] * v[0] - t[0] * v[2],
           c2 = t[0] * v[1] - t[1] * v[0];
    double tt = t[0] * t[0] + t[1] * t[1] + t[2] * t[2], vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    return c0 * c0 + c1 * c1 + c2 * c2 >= 1e-18 * tt * vv;
}

/* The frame of a tangent and v (or NULL) that frame_ok accepts. With v NULL
 * (circular fibers only) v is the coordinate axis least aligned with u. */
void frame_make(const double *t, const double *v, frame *f);

/* The four angles the evaluation takes, from wi and wr as direction_scaled left
 * them, each from one atan of a ratio within [-1, 1]: theta_i and theta_r, and with
 * `absolute` set phi_i and phi_r; without it phi_i = 0 and phi_r = phi_r - phi_i,
 * the angle between the projections from their cross and dot products (all a
 * circular fiber's S depends on). A direction along the fiber (projections 0) has
 * azimuth 0. */
void frame_angles(const frame *f, const double *wi, const double *wr, int absolute,
                  double *theta_i, double *phi_i, double *theta_r, double *phi_r);

/* The unit direction at (theta, phi) in the frame: sin theta u + cos theta (cos phi v +
 * sin phi w). */
void frame_from_angles(const frame *f, double theta, double phi, double d[3]);

#endif /* MARSCHNER_FRAME_H */

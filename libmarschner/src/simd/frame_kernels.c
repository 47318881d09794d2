/* The direction calls' conversion (kernels.h: dirs_angles_fn) as lane loops: each
 * item checked (direction_scaled's range test and frame_ok, widened), its frame
 * built (frame_make) and its four angles taken (frame_angles) with frame.c's
 * formulas, vm_atan_abs in place of libm's atan of a ratio. Compiled once per
 * instruction set beside kernels.c. An item the widened test does not pass (a
 * vector to scale, or a bad one) goes through dirs_item_scaled, which gives its
 * error or its scaled vectors; either way its angles come from the same lane
 * formulas, so they do not depend on the item's place in a batch. */
#include <math.h>
#include <stddef.h>

#include "eval_internal.h"
#include "frame.h"
#include "kernels.h"
#include "vmath.h"

#define CAT2(a, b) a##_##b
#define CAT(a, b) CAT2(a, b)
#define ISA_NAME(x) CAT(x, SIMD_ISA)

#define LANES_MAX 32
/* As kernels.c: the loop's vector body and scalar remainder do the same IEEE
 * operations (no contraction, no fast math). */
#define LANES _Pragma("omp simd") for (int l = 0; l < lanes; ++l)

/* One block's vectors as direction_scaled leaves them, component-major. */
typedef struct dirs_lanes {
    double a[3][LANES_MAX], b[3][LANES_MAX], t[3][LANES_MAX], v[3][LANES_MAX];
    double slow[LANES_MAX];         /* 1: the widened test did not pass it */
    double vi[LANES_MAX], wi[LANES_MAX]; /* wi's projection, for phi_i below */
    double both_zero[LANES_MAX];    /* relative azimuth of (0, 0): phi_i from wi alone */
} dirs_lanes;

/* direction_scaled's test: |x|^2 within [2^-400, 2^400] (NaN fails). */
VM_INLINE double in_range(double x0, double x1, double x2)
{
    double q = x0 * x0 + x1 * x1 + x2 * x2;
    return q >= 0x1p-400 && q <= 0x1p400 ? 1.0 : 0.0;
}

/* frame.c's theta_of: atan(s / c) where |s| <= c, pi/2 - atan(c / |s|) beyond, in
 * one vm_atan_abs (which makes the same swap at the same comparison). */
VM_INLINE double lane_theta(double s, double c)
{
    return vm_copysign(vm_atan_abs(fabs(s), c), s);
}

/* frame.c's angle_of: atan2(y, x), the half turn subtracted as pi_hi + pi_lo, 0 for
 * (0, 0). */
VM_INLINE double lane_angle(double y, double x)
{
    const double pi_hi = 3.141592653589793, pi_lo = 1.2246467991473532e-16;
    double a = vm_atan_abs(fabs(y), fabs(x)); /* within [0, pi/2] */
    double turned = pi_hi - (a - pi_lo);
    double m = vm_copysign(x < 0.0 ? turned : a, y);
    return x == 0.0 && y == 0.0 ? 0.0 : m; /* +0 whatever the zeros' signs, as angle_of */
}

/* Loads lanes [0, lanes) of the items from first, and marks those the widened test
 * does not pass. */
static void load_lanes(dirs_lanes *d, int lanes, size_t first, const double *wi,
                       const double *wr, const double *tangent, const double *v)
{
    const double *pa = wi + 3 * first, *pb = wr + 3 * first, *pt = tangent + 3 * first;
    LANES {
        double a0 = pa[3 * l], a1 = pa[3 * l + 1], a2 = pa[3 * l + 2];
        double b0 = pb[3 * l], b1 = pb[3 * l + 1], b2 = pb[3 * l + 2];
        double t0 = pt[3 * l], t1 = pt[3 * l + 1], t2 = pt[3 * l + 2];
        d->a[0][l] = a0, d->a[1][l] = a1, d->a[2][l] = a2;
        d->b[0][l] = b0, d->b[1][l] = b1, d->b[2][l] = b2;
        d->t[0][l] = t0, d->t[1][l] = t1, d->t[2][l] = t2;
        double ok = in_range(a0, a1, a2) * in_range(b0, b1, b2) * in_range(t0, t1, t2);
        d->slow[l] = ok != 0.0 ? 0.0 : 1.0;
    }
    if (!v) return;
    const double *pv = v + 3 * first;
    LANES {
        double v0 = pv[3 * l], v1 = pv[3 * l + 1], v2 = pv[3 * l + 2];
        double t0 = d->t[0][l], t1 = d->t[1][l], t2 = d->t[2][l];
        d->v[0][l] = v0, d->v[1][l] = v1, d->v[2][l] = v2;
        /* frame_ok, as frame.h forms it */
        double c0 = t1 * v2 - t2 * v1, c1 = t2 * v0 - t0 * v2, c2 = t0 * v1 - t1 * v0;
        double tt = t0 * t0 + t1 * t1 + t2 * t2, vv = v0 * v0 + v1 * v1 + v2 * v2;
        double frame_fine = c0 * c0 + c1 * c1 + c2 * c2 >= 1e-18 * tt * vv ? 1.0 : 0.0;
        double ok = in_range(v0, v1, v2) * frame_fine;
        d->slow[l] = ok != 0.0 ? d->slow[l] : 1.0;
    }
}

/* Whether any of the flags is set: a vector reduction, so that the loops over the
 * rare lanes (which gcc would vectorise with every lane's work) run only when
 * there are some. */
static __attribute__((noinline)) int any_lane(const double *flag, int lanes)
{
    double any = 0.0;
    for (int l = 0; l < lanes; ++l) any = flag[l] != 0.0 ? 1.0 : any;
    return any != 0.0;
}

/* The lanes the widened test did not pass, through dirs_item_scaled: the first bad
 * item's code (with *bad set), or their scaled vectors into d. */
static marschner_result_t check_slow_lanes(dirs_lanes *d, int lanes, size_t first,
                                           const double *wi, const double *wr,
                                           const double *tangent, const double *v,
                                           size_t *bad)
{
    if (!any_lane(d->slow, lanes)) return MARSCHNER_SUCCESS;
    for (int l = 0; l < lanes; ++l) {
        if (d->slow[l] == 0.0) continue;
        size_t i = first + (size_t)l;
        double a[3], b[3], t[3], vs[3] = {0.0, 0.0, 0.0};
        marschner_result_t rc = dirs_item_scaled(wi + 3 * i, wr + 3 * i, tangent + 3 * i,
                                                 v ? v + 3 * i : NULL, a, b, t, vs);
        if (rc != MARSCHNER_SUCCESS) {
            *bad = i;
            return rc;
        }
        for (int k = 0; k < 3; ++k)
            d->a[k][l] = a[k], d->b[k][l] = b[k], d->t[k][l] = t[k], d->v[k][l] = vs[k];
    }
    return MARSCHNER_SUCCESS;
}

/* frame_make and frame_angles over the lanes, each an expression of frame.c's in
 * the same order; has_v 0 takes the axis least aligned with u. */
VM_INLINE void lanes_angles(dirs_lanes *d, int lanes, int has_v, int absolute, double *theta_i,
                            double *phi_i, double *theta_r, double *phi_r)
{
    LANES {
        double t0 = d->t[0][l], t1 = d->t[1][l], t2 = d->t[2][l];
        double inv_t = 1.0 / sqrt(t0 * t0 + t1 * t1 + t2 * t2);
        double u0 = t0 * inv_t, u1 = t1 * inv_t, u2 = t2 * inv_t;
        /* the first axis of least |u_k| (frame_make's loop keeps the earlier on a tie) */
        double k1 = fabs(u1) < fabs(u0) ? 1.0 : 0.0;
        double least = k1 != 0.0 ? fabs(u1) : fabs(u0);
        double k2 = fabs(u2) < least ? 1.0 : 0.0;
        double e0 = k2 == 0.0 && k1 == 0.0 ? 1.0 : 0.0;
        double e1 = k2 == 0.0 && k1 != 0.0 ? 1.0 : 0.0;
        double e2 = k2 != 0.0 ? 1.0 : 0.0;
        double v0 = has_v ? d->v[0][l] : e0, v1 = has_v ? d->v[1][l] : e1,
               v2 = has_v ? d->v[2][l] : e2;
        double along = v0 * u0 + v1 * u1 + v2 * u2;
        double p0 = v0 - along * u0, p1 = v1 - along * u1, p2 = v2 - along * u2;
        along = p0 * u0 + p1 * u1 + p2 * u2;
        p0 -= along * u0;
        p1 -= along * u1;
        p2 -= along * u2;
        double inv_p = 1.0 / sqrt(p0 * p0 + p1 * p1 + p2 * p2);
        double fv0 = p0 * inv_p, fv1 = p1 * inv_p, fv2 = p2 * inv_p;
        double fw0 = u1 * fv2 - u2 * fv1, fw1 = u2 * fv0 - u0 * fv2, fw2 = u0 * fv1 - u1 * fv0;

        double a0 = d->a[0][l], a1 = d->a[1][l], a2 = d->a[2][l];
        double b0 = d->b[0][l], b1 = d->b[1][l], b2 = d->b[2][l];
        double vi = a0 * fv0 + a1 * fv1 + a2 * fv2, wi_ = a0 * fw0 + a1 * fw1 + a2 * fw2;
        double vr = b0 * fv0 + b1 * fv1 + b2 * fv2, wr_ = b0 * fw0 + b1 * fw1 + b2 * fw2;
        theta_i[l] = lane_theta(a0 * u0 + a1 * u1 + a2 * u2, sqrt(vi * vi + wi_ * wi_));
        theta_r[l] = lane_theta(b0 * u0 + b1 * u1 + b2 * u2, sqrt(vr * vr + wr_ * wr_));
        if (absolute) {
            phi_i[l] = lane_angle(wi_, vi);
            phi_r[l] = lane_angle(wr_, vr);
        } else {
            /* the angle from the one projection to the other; where both products
             * are 0 (one lies along u) the absolute azimuths, phi_i's after the loop */
            double cross = vi * wr_ - wi_ * vr, dot = vi * vr + wi_ * wr_;
            double zero = cross == 0.0 && dot == 0.0 ? 1.0 : 0.0;
            phi_r[l] = lane_angle(zero != 0.0 ? wr_ : cross, zero != 0.0 ? vr : dot);
            phi_i[l] = 0.0;
            d->vi[l] = vi, d->wi[l] = wi_, d->both_zero[l] = zero;
        }
    }
    if (absolute || !any_lane(d->both_zero, lanes)) return;
    for (int l = 0; l < lanes; ++l)
        if (d->both_zero[l] != 0.0) phi_i[l] = lane_angle(d->wi[l], d->vi[l]);
}

/* The four copies, each its own function: has_v and absolute constants in its
 * loop, and d a pointer there (gcc 12 vectorised only two of the four when they
 * were inlined into the caller that holds d). */
#define LANES_ANGLES(name, has_v, absolute)                                                   \
    static __attribute__((noinline)) void name(dirs_lanes *d, int lanes, double *ti,          \
                                               double *pi, double *tr, double *pr)           \
    {                                                                                         \
        lanes_angles(d, lanes, has_v, absolute, ti, pi, tr, pr);                              \
    }
LANES_ANGLES(angles_v_absolute, 1, 1)
LANES_ANGLES(angles_v_relative, 1, 0)
LANES_ANGLES(angles_axis_absolute, 0, 1)
LANES_ANGLES(angles_axis_relative, 0, 0)

static marschner_result_t dirs_angles_block(size_t n, const double *wi, const double *wr,
                                            const double *tangent, const double *v,
                                            int absolute, double *theta_i, double *phi_i,
                                            double *theta_r, double *phi_r, size_t *bad)
{
    dirs_lanes d;
    for (size_t first = 0; first < n; first += LANES_MAX) {
        const int lanes = n - first < LANES_MAX ? (int)(n - first) : LANES_MAX;
        load_lanes(&d, lanes, first, wi, wr, tangent, v);
        marschner_result_t rc = check_slow_lanes(&d, lanes, first, wi, wr, tangent, v, bad);
        if (rc != MARSCHNER_SUCCESS) return rc;
        if (!theta_i) continue;
        double *ti = theta_i + first, *pi = phi_i + first, *tr = theta_r + first,
               *pr = phi_r + first;
        if (v && absolute) angles_v_absolute(&d, lanes, ti, pi, tr, pr);
        else if (v) angles_v_relative(&d, lanes, ti, pi, tr, pr);
        else if (absolute) angles_axis_absolute(&d, lanes, ti, pi, tr, pr);
        else angles_axis_relative(&d, lanes, ti, pi, tr, pr);
    }
    *bad = n;
    return MARSCHNER_SUCCESS;
}

marschner_result_t ISA_NAME(dirs_angles)(size_t n, const double *wi, const double *wr,
                                         const double *tangent, const double *v, int absolute,
                                         double *theta_i, double *phi_i, double *theta_r,
                                         double *phi_r, size_t *bad_index)
{
    return dirs_angles_block(n, wi, wr, tangent, v, absolute, theta_i, phi_i, theta_r, phi_r,
                             bad_index);
}

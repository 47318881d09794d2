/* The direction calls' frame and angles (frame.c) against the same quantities in
 * long double from the unscaled inputs (u = t/|t|, v = the part of v across u,
 * made unit, w = u x v; theta = atan2(d.u, |(d.v, d.w)|), phi = atan2(d.w, d.v)),
 * for random frames and directions at scales from 1e-300 to 1e300, a quarter of
 * them 1e-12 to 0.1 rad from the axis:
 * - theta_i and theta_r within 1e-15 rad (4.5 ulp of 1; seen 4.7e-16);
 * - phi_r - phi_i (circular: one atan2 of cross and dot) within 1e-15 rad over cos
 *   theta of the direction nearer the axis (the projections' length);
 * - phi_i and phi_r (elliptical: an atan2 each) within 1e-15 rad over cos theta and
 *   over the fraction of v across the tangent (v's part across u carries an ulp of
 *   rounding over that fraction, in any double computation of it);
 * - frame_ok refuses v within 1e-9 rad of the tangent's line and accepts v 1.01e-9
 *   rad and more from it; direction_scaled refuses NaN, inf and zero vectors and
 *   scales subnormal and huge ones exactly; a direction along the fiber has theta
 *   fl(pi/2) and azimuth 0. */
#include <float.h>
#include <math.h>

#include "check.h"
#include "frame.h"
#include "rng.h"

#define PI 3.14159265358979323846L

typedef long double ld;

static ld dotl(const ld *a, const ld *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* Reference theta and phi of d in the frame of t and v, in long double. */
static void reference_angles(const double *t, const double *v, const double *d, ld *theta, ld *phi)
{
    ld u[3], p[3], w[3], x[3];
    for (int k = 0; k < 3; ++k) u[k] = t[k], p[k] = v[k], x[k] = d[k];
    /* scale-free: divide by the largest component first, exactly */
    ld mu = fmaxl(fabsl(u[0]), fmaxl(fabsl(u[1]), fabsl(u[2])));
    ld mp = fmaxl(fabsl(p[0]), fmaxl(fabsl(p[1]), fabsl(p[2])));
    ld mx = fmaxl(fabsl(x[0]), fmaxl(fabsl(x[1]), fabsl(x[2])));
    for (int k = 0; k < 3; ++k) u[k] /= mu, p[k] /= mp, x[k] /= mx;
    ld lu = sqrtl(dotl(u, u));
    for (int k = 0; k < 3; ++k) u[k] /= lu;
    ld along = dotl(p, u);
    for (int k = 0; k < 3; ++k) p[k] -= along * u[k];
    ld lp = sqrtl(dotl(p, p));
    for (int k = 0; k < 3; ++k) p[k] /= lp;
    w[0] = u[1] * p[2] - u[2] * p[1], w[1] = u[2] * p[0] - u[0] * p[2], w[2] = u[0] * p[1] - u[1] * p[0];
    ld s = dotl(x, u), pv = dotl(x, p), pw = dotl(x, w);
    *theta = atan2l(s, sqrtl(pv * pv + pw * pw));
    *phi = atan2l(pw, pv);
}

static ld wrap(ld a)
{
    while (a > PI) a -= 2 * PI;
    while (a <= -PI) a += 2 * PI;
    return a;
}

static void random_unit(rng *r, double *x)
{
    double len;
    do {
        for (int k = 0; k < 3; ++k) x[k] = rng_range(r, -1, 1);
        len = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    } while (len < 0.1 || len > 1);
    for (int k = 0; k < 3; ++k) x[k] /= len;
}

/* A direction at theta from the normal plane of unit u, elsewhere random. */
static void direction_at(rng *r, const double *u, double theta, double scale, double *d)
{
    double a[3];
    random_unit(r, a);
    double along = a[0] * u[0] + a[1] * u[1] + a[2] * u[2];
    for (int k = 0; k < 3; ++k) a[k] -= along * u[k];
    double la = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int k = 0; k < 3; ++k) d[k] = scale * (sin(theta) * u[k] + cos(theta) * a[k] / la);
}

static void check_angles(void)
{
    rng r = {20261218};
    double worst_theta = 0, worst_phi = 0, worst_abs = 0;
    int bad_theta = 0, bad_phi = 0;
    for (int n = 0; n < 200000; ++n) {
        double t[3], v[3], wi[3], wr[3];
        random_unit(&r, t);
        random_unit(&r, v);
        double ts = pow(10.0, rng_range(&r, -300, 300)), vs = pow(10.0, rng_range(&r, -300, 300));
        for (int k = 0; k < 3; ++k) t[k] *= ts, v[k] *= vs;
        double u[3], lt = sqrt(t[0] / ts * t[0] / ts + t[1] / ts * t[1] / ts + t[2] / ts * t[2] / ts);
        for (int k = 0; k < 3; ++k) u[k] = t[k] / ts / lt;
        /* Uniform on the sphere, a quarter near the axis (down to 1e-12 rad). */
        double ti = asin(rng_range(&r, -1, 1)), tr = asin(rng_range(&r, -1, 1));
        if (n % 4 == 0) ti = copysign(PI / 2 - pow(10.0, rng_range(&r, -12, -1)), ti);
        direction_at(&r, u, ti, pow(10.0, rng_range(&r, -300, 300)), wi);
        direction_at(&r, u, tr, pow(10.0, rng_range(&r, -300, 300)), wr);

        double a[3], b[3], tsd[3], vsd[3];
        if (!direction_scaled(wi, a) || !direction_scaled(wr, b) || !direction_scaled(t, tsd) ||
            !direction_scaled(v, vsd) || !frame_ok(tsd, vsd))
            continue; /* v near the tangent's line: frame_ok's own check below */
        frame f;
        frame_make(tsd, vsd, &f);
        /* v's part across the tangent, as a fraction of |v|: the frame's rounding
         * grows as its inverse (v - (v.u) u cancels). */
        double tn[3], vn[3];
        for (int k = 0; k < 3; ++k) tn[k] = t[k] / ts, vn[k] = v[k] / vs;
        double cx[3] = {tn[1] * vn[2] - tn[2] * vn[1], tn[2] * vn[0] - tn[0] * vn[2], tn[0] * vn[1] - tn[1] * vn[0]};
        double across = sqrt(cx[0] * cx[0] + cx[1] * cx[1] + cx[2] * cx[2]);
        ld rti, rpi, rtr, rpr;
        reference_angles(t, v, wi, &rti, &rpi);
        reference_angles(t, v, wr, &rtr, &rpr);
        for (int absolute = 0; absolute < 2; ++absolute) {
            double gti, gpi, gtr, gpr;
            frame_angles(&f, a, b, absolute, &gti, &gpi, &gtr, &gpr);
            double e = (double)fmaxl(fabsl(gti - rti), fabsl(gtr - rtr));
            worst_theta = fmax(worst_theta, e);
            bad_theta += !(e <= 1e-15);
            double scale = (double)fminl(cosl(rti), cosl(rtr)); /* the projections' length */
            ld got = absolute ? fmaxl(fabsl(gpi - rpi), fabsl(gpr - rpr))
                              : fabsl(wrap((ld)gpr - gpi - (rpr - rpi)));
            /* The absolute azimuths measure from v's part across u, which double
             * rounds by an ulp over that part's fraction of v; their difference does
             * not depend on it. */
            double ep = (double)got * scale * (absolute ? across : 1.0);
            double *worst = absolute ? &worst_abs : &worst_phi;
            *worst = fmax(*worst, ep);
            bad_phi += !(ep <= 1e-15);
        }
    }
    printf("theta: worst error %.3g rad; phi_r - phi_i: worst error times cos theta %.3g rad; "
           "phi_i, phi_r: worst error times cos theta and v's fraction across u %.3g rad\n",
           worst_theta, worst_phi, worst_abs);
    CHECK(bad_theta == 0, "%d thetas beyond 1e-15 rad (worst %.3g)", bad_theta, worst_theta);
    CHECK(bad_phi == 0, "%d azimuths beyond 1e-15 rad / cos theta (worst %.3g)", bad_phi, worst_phi);
}

static void check_predicates(void)
{
    double out[3];
    const double bad[][3] = {{NAN, 0, 1}, {1, INFINITY, 0}, {0, 0, -INFINITY}, {0, 0, 0}, {-0.0, 0, 0}};
    for (int k = 0; k < 5; ++k) CHECK(!direction_scaled(bad[k], out), "bad vector %d accepted", k);
    const double good[][3] = {{5e-324, 0, 0}, {0, -DBL_MAX, DBL_MAX}, {1e-310, 1e-300, 0}, {1, 2, 3}};
    for (int k = 0; k < 4; ++k) {
        CHECK(direction_scaled(good[k], out), "vector %d refused", k);
        double m = fmax(fabs(out[0]), fmax(fabs(out[1]), fabs(out[2])));
        double q = out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
        CHECK(q >= 0x1p-400 && q <= 0x1p401 && m > 0, "vector %d scaled to |x|^2 = %g", k, q);
        /* the scale is a power of two: ratios of components unchanged */
        for (int j = 0; j < 3; ++j)
            if (good[k][j] != 0 && out[j] != 0)
                CHECK(frexp(out[j], &(int){0}) == frexp(good[k][j], &(int){0}), "vector %d not scaled exactly", k);
    }
    /* A direction exactly along the fiber: theta fl(pi/2), azimuth 0 (eval.h),
     * whatever the signs of its zero projections. */
    {
        double t[3] = {0.0, 0.0, 2.0}, v[3] = {-1.0, 0.0, 0.0}, d[3] = {0.0, 0.0, 5.0}, e[3] = {1.0, 1.0, 0.0};
        double ts[3], vs[3], ds[3], es[3];
        direction_scaled(t, ts), direction_scaled(v, vs), direction_scaled(d, ds), direction_scaled(e, es);
        frame f;
        frame_make(ts, vs, &f);
        for (int absolute = 0; absolute < 2; ++absolute) {
            double a, b, c, g;
            frame_angles(&f, ds, es, absolute, &a, &b, &c, &g);
            CHECK(a == 1.5707963267948966 && b == 0.0 && c == 0.0, "along the fiber: theta %.17g phi %.17g", a, b);
            CHECK(fabs(g + 0.75 * (double)PI) < 1e-15, "the other's azimuth %.17g", g);
        }
    }
    /* v at angle e from the tangent: refused at e <= 0.99e-9, accepted at >= 1.01e-9. */
    for (int k = 0; k < 20; ++k) {
        double e = k < 10 ? 0.99e-9 * pow(10.0, -k) : 1.01e-9 * pow(10.0, k - 10);
        if (e > 1.5) break;
        double t[3] = {0.6, 0.8, 0.0}, v[3] = {0.6 * cos(e) - 0.8 * sin(e), 0.8 * cos(e) + 0.6 * sin(e), 0};
        double ts[3], vs[3];
        direction_scaled(t, ts);
        direction_scaled(v, vs);
        CHECK(frame_ok(ts, vs) == (k >= 10), "frame_ok at %g rad: %d", e, frame_ok(ts, vs));
    }
}

int main(void)
{
    check_angles();
    check_predicates();
    return check_finish("test_frame");
}

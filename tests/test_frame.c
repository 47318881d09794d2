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
 *   fl(pi/2) and azimuth 0.
 * Each of these on every conversion a model can hold (frame.c's, and the vector
 * one of each instruction set this CPU runs, chosen through MARSCHNER_ISA), and:
 * - each vector conversion against frame.c's item by item, on random and stiff
 *   inputs (along the fiber, at the poles, phi at 0 and +-pi, tangent and v not
 *   unit, scales from subnormal to 1e300, v NULL): within 4 ulp of frame.c's angle
 *   (both take atan of a ratio within [-1, 1] and add pi/2 or pi where frame.c
 *   does: vm_atan_abs within 1.6 ulp, libm's atan of the rounded ratio within 1.5,
 *   and frame.c's own subtraction from pi/2 or pi rounds once more), the same
 *   zeros, and an item's angles the same bits alone as in a batch (1, 31, 32, 33
 *   and all items);
 * - bad items rejected with dirs_item_scaled's code at the first bad index. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "eval_internal.h"
#include "frame.h"
#include "model_internal.h"
#include "rng.h"

/* The conversion under test (check_angles, check_predicates). */
static dirs_angles_fn conversion;
static const char *conversion_name;

/* One item through the conversion, from the unscaled vectors. */
static void convert(const double *t, const double *v, const double *wi, const double *wr,
                    int absolute, double *ti, double *pi, double *tr, double *pr)
{
    size_t bad;
    marschner_result_t rc = conversion(1, wi, wr, t, v, absolute, ti, pi, tr, pr, &bad);
    CHECK(rc == MARSCHNER_SUCCESS && bad == 1, "%s: a good item refused", conversion_name);
}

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
            convert(t, v, wi, wr, absolute, &gti, &gpi, &gtr, &gpr);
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
    printf("%s: theta: worst error %.3g rad; phi_r - phi_i: worst error times cos theta %.3g rad; "
           "phi_i, phi_r: worst error times cos theta and v's fraction across u %.3g rad\n",
           conversion_name, worst_theta, worst_phi, worst_abs);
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
        for (int absolute = 0; absolute < 2; ++absolute) {
            double a, b, c, g;
            convert(t, v, d, e, absolute, &a, &b, &c, &g);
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

/* Random and stiff items for the comparison of the conversions. */
#define ITEMS 20000
static double in_wi[3 * ITEMS], in_wr[3 * ITEMS], in_t[3 * ITEMS], in_v[3 * ITEMS];

static void make_items(void)
{
    rng r = {777};
    for (int n = 0; n < ITEMS; ++n) {
        double *t = in_t + 3 * n, *v = in_v + 3 * n, *wi = in_wi + 3 * n, *wr = in_wr + 3 * n;
        random_unit(&r, t);
        do random_unit(&r, v);
        while (fabs(t[0] * v[0] + t[1] * v[1] + t[2] * v[2]) > 0.999);
        double ti = asin(rng_range(&r, -1, 1)), tr = asin(rng_range(&r, -1, 1));
        double e = pow(10.0, rng_range(&r, -300, -1));
        switch (n % 8) {
        case 0: ti = copysign(PI / 2 - e, ti); break;            /* near the pole */
        case 1: ti = copysign(PI / 2, ti), tr = ti; break;       /* along the fiber */
        default: break;
        }
        direction_at(&r, t, ti, 1.0, wi);
        direction_at(&r, t, tr, 1.0, wr);
        switch (n % 16) {
        case 2: /* exactly along the tangent, either way */
            for (int k = 0; k < 3; ++k) wi[k] = (n & 32 ? -3.0 : 0.5) * t[k];
            break;
        case 3: /* tangent and v on axes, directions in their planes: phi at 0 and +-pi */
        case 4: {
            double s = n % 16 == 3 ? 1.0 : -1.0, z = n & 64 ? -0.0 : 0.0;
            t[0] = 0, t[1] = 0, t[2] = 2.5, v[0] = 3.0, v[1] = 0, v[2] = 0.5;
            wi[0] = s * rng_range(&r, 0.1, 1), wi[1] = z, wi[2] = rng_range(&r, -1, 1);
            wr[0] = -s * rng_range(&r, 0.1, 1), wr[1] = n & 128 ? z : -z, wr[2] = rng_range(&r, -1, 1);
            break;
        }
        case 5: /* near phi = +-pi: the projections opposite to within 1e-300 to 0.1 */
            for (int k = 0; k < 3; ++k) wr[k] = -wi[k] + 2.0 * (wi[0] * t[0] + wi[1] * t[1] + wi[2] * t[2]) * t[k];
            wr[n % 3] += e * (n & 32 ? 1 : -1);
            break;
        default: break;
        }
        /* tangent and v not unit, at every scale down to subnormal components */
        double scale[5] = {pow(10.0, rng_range(&r, -300, 300)), 3.7, 1e-310, 0x1p1000, 1.0};
        double st = scale[n % 5], sv = scale[(n / 5) % 5], sd = scale[(n / 25) % 5];
        for (int k = 0; k < 3; ++k) t[k] *= st, v[k] *= sv, wi[k] *= sd, wr[k] *= sd * 0.5;
    }
}

/* |got - ref| in ulp of ref (of the smallest normal below it) */
static double ulps(double got, double ref)
{
    if (got == ref) return 0.0;
    if (!isfinite(got) || !isfinite(ref)) return INFINITY;
    int e;
    frexp(fmax(fabs(ref), DBL_MIN), &e);
    return fabs(got - ref) / ldexp(1.0, e - 53);
}

static double out_s[4][ITEMS], out_v[4][ITEMS], out_1[4][ITEMS];

/* The conversion under test against frame.c's, and alone against in a batch. */
static void check_against_scalar(void)
{
    double worst[4] = {0, 0, 0, 0};
    int at[4] = {0, 0, 0, 0};
    for (int withv = 0; withv < 2; ++withv)
        for (int absolute = 0; absolute < 2; ++absolute) {
            const double *v = withv ? in_v : NULL;
            size_t bad;
            marschner_result_t rs = dirs_angles_scalar(ITEMS, in_wi, in_wr, in_t, v, absolute,
                                                       out_s[0], out_s[1], out_s[2], out_s[3], &bad);
            marschner_result_t rv = conversion(ITEMS, in_wi, in_wr, in_t, v, absolute, out_v[0],
                                               out_v[1], out_v[2], out_v[3], &bad);
            CHECK(rs == MARSCHNER_SUCCESS && rv == MARSCHNER_SUCCESS && bad == ITEMS,
                  "%s: the items refused", conversion_name);
            /* batches of 1, 31, 32, 33 from shifting starts, against the whole */
            const size_t sizes[4] = {1, 31, 32, 33};
            for (size_t start = 0, j = 0; start < ITEMS; ++j) {
                size_t count = sizes[j % 4];
                if (count > ITEMS - start) count = ITEMS - start;
                conversion(count, in_wi + 3 * start, in_wr + 3 * start, in_t + 3 * start,
                           v ? v + 3 * start : NULL, absolute, out_1[0] + start, out_1[1] + start,
                           out_1[2] + start, out_1[3] + start, &bad);
                start += count;
            }
            int moved = 0;
            for (int q = 0; q < 4; ++q)
                moved += memcmp(out_1[q], out_v[q], sizeof out_1[q]) != 0;
            CHECK(moved == 0, "%s: an item's angles depend on its batch (v %d, absolute %d)",
                  conversion_name, withv, absolute);
            for (int q = 0; q < 4; ++q)
                for (int n = 0; n < ITEMS; ++n) {
                    double u = ulps(out_v[q][n], out_s[q][n]);
                    if (!(u <= worst[q])) worst[q] = u, at[q] = n;
                    CHECK(u <= 4.0 && (out_v[q][n] != 0.0 || signbit(out_v[q][n]) == signbit(out_s[q][n])),
                          "%s: item %d angle %d: %.17g against frame.c's %.17g (%.3g ulp)",
                          conversion_name, n, q, out_v[q][n], out_s[q][n], u);
                }
        }
    printf("%s against frame.c, worst ulp: theta_i %.2f, phi_i %.2f, theta_r %.2f, phi_r %.2f "
           "(items %d %d %d %d)\n",
           conversion_name, worst[0], worst[1], worst[2], worst[3], at[0], at[1], at[2], at[3]);
}

/* Bad items: the first one's code and index, as dirs_item_scaled gives them. */
static void check_rejects(void)
{
    enum { M = 70 };
    static double wi[3 * M], wr[3 * M], t[3 * M], v[3 * M], ti[M], pi[M], tr[M], pr[M];
    const double bad_values[] = {NAN, INFINITY, -INFINITY, 0.0};
    for (int which = 0; which < 4; ++which)
        for (int kind = 0; kind < 4; ++kind)
            for (int at = 0; at < M; at += 23) {
                memcpy(wi, in_wi, sizeof wi), memcpy(wr, in_wr, sizeof wr);
                memcpy(t, in_t, sizeof t), memcpy(v, in_v, sizeof v);
                double *target = which == 0 ? wi : which == 1 ? wr : which == 2 ? t : v;
                if (kind == 3) for (int k = 0; k < 3; ++k) target[3 * at + k] = 0.0;
                else target[3 * at + (at % 3)] = bad_values[kind];
                if (which == 3 && kind == 3) /* v along the tangent instead of zero */
                    for (int k = 0; k < 3; ++k) v[3 * at + k] = -2.0 * t[3 * at + k];
                double a[3], b[3], ts[3], vs[3];
                marschner_result_t want = dirs_item_scaled(wi + 3 * at, wr + 3 * at, t + 3 * at,
                                                           v + 3 * at, a, b, ts, vs);
                for (int angles = 0; angles < 2; ++angles) {
                    size_t bad = 12345;
                    marschner_result_t rc = conversion(M, wi, wr, t, v, 1, angles ? ti : NULL, pi,
                                                       tr, pr, &bad);
                    CHECK(want != MARSCHNER_SUCCESS && rc == want && bad == (size_t)at,
                          "%s: bad vector %d kind %d at %d: code %d at %zu, dirs_item_scaled %d",
                          conversion_name, which, kind, at, (int)rc, bad, (int)want);
                }
            }
}

/* Each conversion a model can hold: MARSCHNER_ISA = scalar, sse2, avx2, avx512. */
static void check_every_path(void)
{
    static const char *const isas[] = {"scalar", "sse2", "avx2", "avx512"};
    dirs_angles_fn seen[4];
    int n_seen = 0;
    make_items();
    for (int k = 0; k < 4; ++k) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        setenv("MARSCHNER_ISA", isas[k], 1);
        marschner_model_t *m = NULL;
        marschner_result_t rc = marschner_model_create(&p, &m);
        unsetenv("MARSCHNER_ISA");
        CHECK(rc == MARSCHNER_SUCCESS, "model_create: %s", marschner_result_message(rc));
        if (rc != MARSCHNER_SUCCESS) continue;
        conversion = m->dirs_angles;
        marschner_model_destroy(m);
        int again = 0;
        for (int j = 0; j < n_seen; ++j) again |= seen[j] == conversion;
        if (again) {
            printf("%s: not on this CPU or build (the narrower conversion was tested)\n", isas[k]);
            continue;
        }
        seen[n_seen++] = conversion;
        conversion_name = isas[k];
        CHECK((k == 0) == (conversion == dirs_angles_scalar), "%s: conversion %s frame.c's",
              isas[k], k == 0 ? "is not" : "is");
        check_angles();
        check_predicates();
        check_rejects();
        if (conversion != dirs_angles_scalar) check_against_scalar();
    }
}

int main(void)
{
    check_every_path();
    return check_finish("test_frame");
}

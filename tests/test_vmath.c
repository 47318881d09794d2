/* The vector kernels' elementary functions (libmarschner/src/simd/vmath.h) against
 * long double libm, in ulp of the double result: dense grids and random points over
 * each function's domain, and its edges. The bounds asserted are the header's.
 *
 * Built once per instruction set with the kernels' own flags (tests/meson.build
 * takes them from libmarschner/meson.build's simd_isas), every function is
 * evaluated in `#pragma omp simd` lane loops as the kernels call it, so that the
 * AVX2 and AVX-512 builds run the vector code the kernels run (a scalar call of
 * the same inline function would compile to scalar instructions); isa_guard.c
 * skips a build whose ISA this CPU lacks, before main. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "simd/vmath.h"

static uint64_t rng = 0x9e3779b97f4a7c15u;
static double uniform(double a, double b)
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return a + (b - a) * ((double)(rng >> 11) / 9007199254740992.0);
}

/* |got - ref| in units of the last place of ref (as a double; subnormal ulp at least). */
static double ulp_error(double got, long double ref)
{
    if (isnan(got) || isnan((double)ref)) return isnan(got) && isnan((double)ref) ? 0.0 : INFINITY;
    if (isinf((double)ref) || isinf(got)) return got == (double)ref ? 0.0 : INFINITY;
    int e;
    frexpl(ref, &e);
    long double ulp = ldexpl(1.0L, e - 53);
    if (ulp < 4.9406564584124654e-324L) ulp = 4.9406564584124654e-324L;
    return (double)(fabsl((long double)got - ref) / ulp);
}

typedef struct check {
    const char *name;
    double worst, at;
    long count;
} check;

static void record(check *c, double x, double got, long double ref)
{
    double u = ulp_error(got, ref);
    if (!(u <= c->worst)) c->worst = u, c->at = x;
    ++c->count;
}

static int report(const check *c, double bound)
{
    int ok = c->worst <= bound;
    printf("%-8s %8ld points  max %.3f ulp at %.17g  (bound %.1f)  %s\n", c->name, c->count,
           c->worst, c->at, bound, ok ? "ok" : "FAIL");
    return ok;
}

/* One function over lanes: y[k] = f(x[k]) in a loop the compiler vectorises with the
 * ISA this file is built for (the kernels' flags include -fopenmp-simd). */
typedef void lane_fn(const double *x, double *y, long n);
#define LANES(name, f)                                                                    \
    static void name(const double *x, double *y, long n)                                  \
    {                                                                                     \
        _Pragma("omp simd") for (long k = 0; k < n; ++k) y[k] = f(x[k]);                  \
    }
VM_INLINE double vm_sin_(double x) { return vm_sin(x); }
VM_INLINE double vm_cos_(double x) { return vm_cos(x); }
LANES(lanes_exp, vm_exp)
LANES(lanes_expm1, vm_expm1)
LANES(lanes_log, vm_log)
LANES(lanes_log1p, vm_log1p)
LANES(lanes_sin, vm_sin_)
LANES(lanes_cos, vm_cos_)
LANES(lanes_asin, vm_asin)
LANES(lanes_acos, vm_acos)
LANES(lanes_atan, vm_atan)

static void lanes_atan_abs(const double *y, const double *x, double *out, long n)
{
#pragma omp simd
    for (long k = 0; k < n; ++k) out[k] = vm_atan_abs(y[k], x[k]);
}

#define MAX_POINTS 400064 /* a sweep: 400 001; the atan y/x one 400 024 */
static double xs[MAX_POINTS], ys[MAX_POINTS];

/* The n points of xs through f in lanes, each against ref. */
static void run_lanes(check *c, lane_fn *f, long double (*ref)(long double), long n)
{
    f(xs, ys, n);
    for (long k = 0; k < n; ++k) record(c, xs[k], ys[k], ref((long double)xs[k]));
}

/* One point (an edge, a special value) through the lanes. */
static void one(check *c, lane_fn *f, long double (*ref)(long double), double x)
{
    xs[0] = x;
    run_lanes(c, f, ref, 1);
}

/* Dense over [a, b] plus random points. */
static void sweep(check *c, double a, double b, lane_fn *f, long double (*ref)(long double))
{
    long n = 0;
    for (long k = 0; k <= 200000; ++k) xs[n++] = a + (b - a) * (double)k / 200000.0;
    for (long k = 0; k < 200000; ++k) xs[n++] = uniform(a, b);
    run_lanes(c, f, ref, n);
}
#define SWEEP(chk, a, b, f, ref) sweep(&chk, a, b, f, ref)

static long double sinl_(long double x) { return sinl(x); }
static long double cosl_(long double x) { return cosl(x); }

/* atan(y / x) for y, x >= 0 against atan2l, y and x uniform or log-uniform. */
static double ys_in[MAX_POINTS];
static void sweep_atan_abs(check *c)
{
    long n = 0;
    for (long k = 0; k < 400000; ++k) {
        double y = uniform(0.0, 2.0), x = uniform(0.0, 2.0);
        if (k & 1) y = pow(10.0, uniform(-300.0, 300.0)), x = pow(10.0, uniform(-300.0, 300.0));
        if (k % 4 == 2) x = y * uniform(0.999, 1.001); /* near the diagonal, where ratios swap */
        ys_in[n] = y, xs[n++] = x;
    }
    /* the axes and the diagonal exactly */
    double axis[] = {4.9e-324, DBL_MIN, 1e-300, 0.5, 1.0, 3.0, 1e300, DBL_MAX};
    for (size_t k = 0; k < sizeof axis / sizeof axis[0]; ++k) {
        ys_in[n] = 0.0, xs[n++] = axis[k];
        ys_in[n] = axis[k], xs[n++] = 0.0;
        ys_in[n] = axis[k], xs[n++] = axis[k];
    }
    lanes_atan_abs(ys_in, xs, ys, n);
    for (long k = 0; k < n; ++k)
        record(c, xs[k] == 0.0 ? INFINITY : ys_in[k] / xs[k], ys[k],
               atan2l((long double)ys_in[k], (long double)xs[k]));
}

int main(void)
{
    int ok = 1;
    check c_exp = {"exp", 0, 0, 0}, c_expm1 = {"expm1", 0, 0, 0}, c_log = {"log", 0, 0, 0},
          c_log1p = {"log1p", 0, 0, 0}, c_sin = {"sin", 0, 0, 0}, c_cos = {"cos", 0, 0, 0},
          c_asin = {"asin", 0, 0, 0}, c_acos = {"acos", 0, 0, 0}, c_atan = {"atan", 0, 0, 0},
          c_atan_abs = {"atan y/x", 0, 0, 0};

    SWEEP(c_exp, -750.0, 710.0, lanes_exp, expl);
    SWEEP(c_exp, -2.0, 2.0, lanes_exp, expl);
    SWEEP(c_exp, -1e-6, 1e-6, lanes_exp, expl);
    SWEEP(c_expm1, -40.0, 710.0, lanes_expm1, expm1l);
    SWEEP(c_expm1, -1.5, 1.5, lanes_expm1, expm1l);
    SWEEP(c_expm1, -1e-8, 1e-8, lanes_expm1, expm1l);
    SWEEP(c_log, 1e-300, 1e300, lanes_log, logl);
    SWEEP(c_log, 0.5, 2.0, lanes_log, logl);
    SWEEP(c_log, 1e-12, 1.0, lanes_log, logl);
    SWEEP(c_log1p, -0.999999, 10.0, lanes_log1p, log1pl);
    SWEEP(c_log1p, -1e-6, 1e-6, lanes_log1p, log1pl);
    SWEEP(c_log1p, 0.0, 1e12, lanes_log1p, log1pl);
    SWEEP(c_sin, -10.0, 10.0, lanes_sin, sinl_);
    SWEEP(c_sin, -1e4, 1e4, lanes_sin, sinl_);
    SWEEP(c_cos, -10.0, 10.0, lanes_cos, cosl_);
    SWEEP(c_cos, -1e4, 1e4, lanes_cos, cosl_);
    SWEEP(c_asin, -1.0, 1.0, lanes_asin, asinl);
    SWEEP(c_asin, 0.97, 1.0, lanes_asin, asinl);
    SWEEP(c_acos, -1.0, 1.0, lanes_acos, acosl);
    SWEEP(c_acos, 0.97, 1.0, lanes_acos, acosl);
    SWEEP(c_acos, -1.0, -0.97, lanes_acos, acosl);
    SWEEP(c_atan, -1.0, 1.0, lanes_atan, atanl);
    SWEEP(c_atan, -20.0, 20.0, lanes_atan, atanl);
    SWEEP(c_atan, -1e8, 1e8, lanes_atan, atanl);
    SWEEP(c_atan, 0.43, 0.70, lanes_atan, atanl); /* the reduction's breakpoints 7/16, 11/16 */
    SWEEP(c_atan, 1.40, 2.30, lanes_atan, atanl); /* and their reciprocals */
    sweep_atan_abs(&c_atan_abs);
    /* Log-uniform magnitudes, both signs, where the functions are near-linear. */
    static double tiny[200000], huge[200000];
    for (long k = 0; k < 200000; ++k) {
        tiny[k] = (k & 1 ? -1.0 : 1.0) * pow(10.0, uniform(-300.0, -1.0));
        huge[k] = pow(10.0, uniform(-320.0, 300.0));
    }
    struct { check *c; lane_fn *f; long double (*ref)(long double); } near_linear[] = {
        {&c_exp, lanes_exp, expl},       {&c_expm1, lanes_expm1, expm1l},
        {&c_log1p, lanes_log1p, log1pl}, {&c_sin, lanes_sin, sinl_},
        {&c_asin, lanes_asin, asinl},    {&c_acos, lanes_acos, acosl},
        {&c_atan, lanes_atan, atanl}};
    for (size_t j = 0; j < sizeof near_linear / sizeof near_linear[0]; ++j) {
        memcpy(xs, tiny, sizeof tiny);
        run_lanes(near_linear[j].c, near_linear[j].f, near_linear[j].ref, 200000);
    }
    for (long k = 0; k < 200000; ++k) xs[k] = 1.0 / tiny[k];
    run_lanes(&c_atan, lanes_atan, atanl, 200000);
    memcpy(xs, huge, sizeof huge);
    run_lanes(&c_log, lanes_log, logl, 200000);
    /* Near multiples of pi/2, where the reduction cancels: the 500 nearest doubles. */
    long n = 0;
    for (int m = -8; m <= 8; ++m) {
        double x0 = (double)(m * 1.57079632679489661923132169163975144L);
        double x = x0;
        for (int j = 0; j < 250; ++j) x = nextafter(x, -INFINITY);
        for (int j = 0; j < 500; ++j, x = nextafter(x, INFINITY)) xs[n++] = x;
    }
    run_lanes(&c_sin, lanes_sin, sinl_, n);
    run_lanes(&c_cos, lanes_cos, cosl_, n);
    /* Edges: exact values and the special ones. */
    double edges[] = {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 0.975, -0.975, 709.78, -745.13,
                      -745.2, 710.0, -1e308, 1e308, INFINITY, -INFINITY, DBL_MIN, 4.9e-324};
    for (size_t k = 0; k < sizeof edges / sizeof edges[0]; ++k) {
        double x = edges[k];
        one(&c_exp, lanes_exp, expl, x);
        one(&c_expm1, lanes_expm1, expm1l, x);
        if (x >= 0.0) one(&c_log, lanes_log, logl, x);
        if (x >= -1.0) one(&c_log1p, lanes_log1p, log1pl, x);
        one(&c_atan, lanes_atan, atanl, x);
        if (fabs(x) <= 1.0) {
            one(&c_asin, lanes_asin, asinl, x);
            one(&c_acos, lanes_acos, acosl, x);
        }
    }
    one(&c_exp, lanes_exp, expl, NAN);
    one(&c_sin, lanes_sin, sinl_, NAN);
    one(&c_log, lanes_log, logl, NAN);
    one(&c_atan, lanes_atan, atanl, NAN);
    /* the breakpoints and 1 themselves, and the odd symmetry to the sign of 0 */
    double atan_edges[] = {0.4375, 0.6875, 1.0, 16.0 / 11.0, 16.0 / 7.0, DBL_MAX, 1e-320};
    for (size_t k = 0; k < sizeof atan_edges / sizeof atan_edges[0]; ++k)
        for (int j = -2; j <= 2; ++j) {
            double x = atan_edges[k];
            for (int i = 0; i < (j < 0 ? -j : j); ++i) x = nextafter(x, j < 0 ? 0.0 : INFINITY);
            one(&c_atan, lanes_atan, atanl, x);
            one(&c_atan, lanes_atan, atanl, -x);
        }
    double signs_in[4] = {-0.0, 0.0, -INFINITY, INFINITY}, signs[4];
    lanes_atan(signs_in, signs, 4);
    int signs_ok = signbit(signs[0]) && !signbit(signs[1]) && signs[2] == -1.5707963267948966 &&
                   signs[3] == 1.5707963267948966;
    printf("atan(-0) = -0, atan(+-inf) = +-fl(pi/2): %s\n", signs_ok ? "ok" : "FAIL");
    ok &= signs_ok;

    ok &= report(&c_exp, 1.0);
    ok &= report(&c_expm1, 1.3);
    ok &= report(&c_log, 1.0);
    ok &= report(&c_log1p, 1.0);
    ok &= report(&c_sin, 1.0);
    ok &= report(&c_cos, 1.0);
    ok &= report(&c_asin, 1.0);
    ok &= report(&c_acos, 1.0);
    ok &= report(&c_atan, 1.0);
    ok &= report(&c_atan_abs, 1.6);
#ifdef TEST_VMATH_ISA
    printf("built with the %s kernels' flags\n", TEST_VMATH_ISA);
#endif
    printf(ok ? "all within bounds\n" : "FAILED\n");
    return ok ? 0 : 1;
}

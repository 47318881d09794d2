/* The vector kernels' elementary functions (libmarschner/src/simd/vmath.h) against
 * long double libm, in ulp of the double result: dense grids and random points over
 * each function's domain, and its edges. The bounds asserted are the header's. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>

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

/* Dense over [a, b] plus random points, uniform and log-uniform in magnitude. */
#define SWEEP(chk, a, b, f, ref)                                                          \
    do {                                                                                  \
        for (long k = 0; k <= 200000; ++k) {                                              \
            double x = (a) + ((b) - (a)) * (double)k / 200000.0;                          \
            record(&chk, x, f(x), ref((long double)x));                                   \
        }                                                                                 \
        for (long k = 0; k < 200000; ++k) {                                               \
            double x = uniform((a), (b));                                                 \
            record(&chk, x, f(x), ref((long double)x));                                   \
        }                                                                                 \
    } while (0)

static long double sinl_(long double x) { return sinl(x); }
static long double cosl_(long double x) { return cosl(x); }
static double vsin(double x) { return vm_sin(x); }
static double vcos(double x) { return vm_cos(x); }

/* atan(y / x) for y, x >= 0 against atan2l, y and x uniform or log-uniform. */
static void sweep_atan_abs(check *c)
{
    for (long k = 0; k < 400000; ++k) {
        double y = uniform(0.0, 2.0), x = uniform(0.0, 2.0);
        if (k & 1) y = pow(10.0, uniform(-300.0, 300.0)), x = pow(10.0, uniform(-300.0, 300.0));
        if (k % 4 == 2) x = y * uniform(0.999, 1.001); /* near the diagonal, where ratios swap */
        record(c, y / x, vm_atan_abs(y, x), atan2l(y, x));
    }
    /* the axes and the diagonal exactly */
    double axis[] = {4.9e-324, DBL_MIN, 1e-300, 0.5, 1.0, 3.0, 1e300, DBL_MAX};
    for (size_t k = 0; k < sizeof axis / sizeof axis[0]; ++k) {
        record(c, 0.0, vm_atan_abs(0.0, axis[k]), atan2l(0.0L, axis[k]));
        record(c, INFINITY, vm_atan_abs(axis[k], 0.0), atan2l(axis[k], 0.0L));
        record(c, 1.0, vm_atan_abs(axis[k], axis[k]), atan2l(axis[k], axis[k]));
    }
}

int main(void)
{
    int ok = 1;
    check c_exp = {"exp", 0, 0, 0}, c_expm1 = {"expm1", 0, 0, 0}, c_log = {"log", 0, 0, 0},
          c_log1p = {"log1p", 0, 0, 0}, c_sin = {"sin", 0, 0, 0}, c_cos = {"cos", 0, 0, 0},
          c_asin = {"asin", 0, 0, 0}, c_acos = {"acos", 0, 0, 0}, c_atan = {"atan", 0, 0, 0},
          c_atan_abs = {"atan y/x", 0, 0, 0};

    SWEEP(c_exp, -750.0, 710.0, vm_exp, expl);
    SWEEP(c_exp, -2.0, 2.0, vm_exp, expl);
    SWEEP(c_exp, -1e-6, 1e-6, vm_exp, expl);
    SWEEP(c_expm1, -40.0, 710.0, vm_expm1, expm1l);
    SWEEP(c_expm1, -1.5, 1.5, vm_expm1, expm1l);
    SWEEP(c_expm1, -1e-8, 1e-8, vm_expm1, expm1l);
    SWEEP(c_log, 1e-300, 1e300, vm_log, logl);
    SWEEP(c_log, 0.5, 2.0, vm_log, logl);
    SWEEP(c_log, 1e-12, 1.0, vm_log, logl);
    SWEEP(c_log1p, -0.999999, 10.0, vm_log1p, log1pl);
    SWEEP(c_log1p, -1e-6, 1e-6, vm_log1p, log1pl);
    SWEEP(c_log1p, 0.0, 1e12, vm_log1p, log1pl);
    SWEEP(c_sin, -10.0, 10.0, vsin, sinl_);
    SWEEP(c_sin, -1e4, 1e4, vsin, sinl_);
    SWEEP(c_cos, -10.0, 10.0, vcos, cosl_);
    SWEEP(c_cos, -1e4, 1e4, vcos, cosl_);
    SWEEP(c_asin, -1.0, 1.0, vm_asin, asinl);
    SWEEP(c_asin, 0.97, 1.0, vm_asin, asinl);
    SWEEP(c_acos, -1.0, 1.0, vm_acos, acosl);
    SWEEP(c_acos, 0.97, 1.0, vm_acos, acosl);
    SWEEP(c_acos, -1.0, -0.97, vm_acos, acosl);
    SWEEP(c_atan, -1.0, 1.0, vm_atan, atanl);
    SWEEP(c_atan, -20.0, 20.0, vm_atan, atanl);
    SWEEP(c_atan, -1e8, 1e8, vm_atan, atanl);
    SWEEP(c_atan, 0.43, 0.70, vm_atan, atanl); /* the reduction's breakpoints 7/16, 11/16 */
    SWEEP(c_atan, 1.40, 2.30, vm_atan, atanl); /* and their reciprocals */
    sweep_atan_abs(&c_atan_abs);
    /* Log-uniform magnitudes, both signs, where the functions are near-linear. */
    for (long k = 0; k < 200000; ++k) {
        double x = (k & 1 ? -1.0 : 1.0) * pow(10.0, uniform(-300.0, -1.0));
        record(&c_exp, x, vm_exp(x), expl(x));
        record(&c_expm1, x, vm_expm1(x), expm1l(x));
        record(&c_log1p, x, vm_log1p(x), log1pl(x));
        record(&c_sin, x, vm_sin(x), sinl(x));
        record(&c_asin, x, vm_asin(x), asinl(x));
        record(&c_acos, x, vm_acos(x), acosl(x));
        record(&c_atan, x, vm_atan(x), atanl(x));
        record(&c_atan, 1.0 / x, vm_atan(1.0 / x), atanl(1.0L / x));
        double y = pow(10.0, uniform(-320.0, 300.0));
        record(&c_log, y, vm_log(y), logl(y));
    }
    /* Near multiples of pi/2, where the reduction cancels: the 500 nearest doubles. */
    for (int m = -8; m <= 8; ++m) {
        double x0 = (double)(m * 1.57079632679489661923132169163975144L);
        double x = x0;
        for (int j = 0; j < 250; ++j) x = nextafter(x, -INFINITY);
        for (int j = 0; j < 500; ++j, x = nextafter(x, INFINITY)) {
            record(&c_sin, x, vm_sin(x), sinl(x));
            record(&c_cos, x, vm_cos(x), cosl(x));
        }
    }
    /* Edges: exact values and the special ones. */
    double edges[] = {0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 0.975, -0.975, 709.78, -745.13,
                      -745.2, 710.0, -1e308, 1e308, INFINITY, -INFINITY, DBL_MIN, 4.9e-324};
    for (size_t k = 0; k < sizeof edges / sizeof edges[0]; ++k) {
        double x = edges[k];
        record(&c_exp, x, vm_exp(x), expl(x));
        record(&c_expm1, x, vm_expm1(x), expm1l(x));
        if (x >= 0.0) record(&c_log, x, vm_log(x), logl(x));
        if (x >= -1.0) record(&c_log1p, x, vm_log1p(x), log1pl(x));
        record(&c_atan, x, vm_atan(x), atanl(x));
        if (fabs(x) <= 1.0) {
            record(&c_asin, x, vm_asin(x), asinl(x));
            record(&c_acos, x, vm_acos(x), acosl(x));
        }
    }
    record(&c_exp, NAN, vm_exp(NAN), (long double)NAN);
    record(&c_sin, NAN, vm_sin(NAN), (long double)NAN);
    record(&c_log, NAN, vm_log(NAN), (long double)NAN);
    record(&c_atan, NAN, vm_atan(NAN), (long double)NAN);
    /* the breakpoints and 1 themselves, and the odd symmetry to the sign of 0 */
    double atan_edges[] = {0.4375, 0.6875, 1.0, 16.0 / 11.0, 16.0 / 7.0, DBL_MAX, 1e-320};
    for (size_t k = 0; k < sizeof atan_edges / sizeof atan_edges[0]; ++k)
        for (int j = -2; j <= 2; ++j) {
            double x = atan_edges[k];
            for (int i = 0; i < (j < 0 ? -j : j); ++i) x = nextafter(x, j < 0 ? 0.0 : INFINITY);
            record(&c_atan, x, vm_atan(x), atanl(x));
            record(&c_atan, -x, vm_atan(-x), atanl(-x));
        }
    int signs_ok = signbit(vm_atan(-0.0)) && !signbit(vm_atan(0.0)) &&
                   vm_atan(-INFINITY) == -1.5707963267948966 && vm_atan(INFINITY) == 1.5707963267948966;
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
    printf(ok ? "all within bounds\n" : "FAILED\n");
    return ok ? 0 : 1;
}

/* The normal tail and quantile of the sampler (normal.h) against long double:
 * Phi(x) = erfcl(-x / sqrt 2) / 2 and the quantile's inverse through it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../check.h"
#include "normal.h"

/* normal_tail (since 1.4 its own fitted form, not erfc): Phi(-y) against long
 * double's erfcl over [0, 37.5] (above the subnormals), dense and random, and at its
 * pieces' ends; within 2.5 ulp (2.42 measured), flat: y is exact, so no condition
 * number enters. Inf gives 0, NaN NaN, 0 one half. normal_tail_one, the scalar
 * path's form with a branch to one piece, gives normal_tail's bits throughout. */
static void check_tail(void)
{
    static const double ends[] = {1.0, 3.0, 8.0, 0.25, 0.5, 2.0, 5.5, 37.5};
    double worst = 0.0, at = 0.0;
    unsigned long long s = 88172645463325252ull;
    for (int k = 0; k <= 400000 + 8 * 41; ++k) {
        double y;
        if (k <= 200000) {
            y = 37.5 * k / 200000.0;
        } else if (k <= 400000) {
            s ^= s << 13, s ^= s >> 7, s ^= s << 17;
            y = 37.5 * (double)(s >> 11) * 0x1p-53;
        } else { /* 20 doubles on each side of each end */
            int j = (k - 400001) % 41 - 20;
            y = ends[(k - 400001) / 41];
            for (; j < 0; ++j) y = nextafter(y, 0.0);
            for (; j > 0; --j) y = nextafter(y, 100.0);
        }
        long double ref = 0.5L * erfcl((long double)y / sqrtl(2.0L));
        double got = normal_tail(y), one = normal_tail_one(y);
        CHECK(memcmp(&got, &one, sizeof got) == 0,
              "Phi(-%.17g): %.17g in lanes, %.17g one at a time", y, got, one);
        double ulps = (double)fabsl((got - ref) / ref) / 2.220446049250313e-16;
        if (ulps > worst) worst = ulps, at = y;
        CHECK(ulps <= 2.5, "Phi(-%.17g) = %.17g, long double %.20Lg (%.2f ulp)", y, got, ref, ulps);
    }
    CHECK(normal_tail(0.0) == 0.5 && normal_tail(INFINITY) == 0.0 && normal_tail(40.0) == 0.0 &&
              isnan(normal_tail(NAN)) && normal_tail_one(INFINITY) == 0.0 &&
              normal_tail_one(40.0) == 0.0 && isnan(normal_tail_one(NAN)),
          "tail at 0, inf, 40, NaN: %g %g %g %g", normal_tail(0.0), normal_tail(INFINITY),
          normal_tail(40.0), normal_tail(NAN));
    printf("Phi(-y): within %.2f ulp of long double (y = %.17g)\n", worst, at);
}

int main(void)
{
    check_tail();
    double worst_lower = 0.0, worst_quantile = 0.0;
    /* Phi's relative condition number is about x^2 (d ln Phi / dx ~ |x|), so the
     * bound is a few ulp times 1 + x^2; down to x = -37.5, above the subnormals. */
    for (int k = 0; k <= 4000; ++k) {
        double x = -37.5 + 37.5 * k / 4000.0;
        long double ref = 0.5L * erfcl(-(long double)x / sqrtl(2.0L));
        double got = normal_lower(x);
        double rel = (double)fabsl((got - ref) / ref) / (1.0 + x * x);
        worst_lower = fmax(worst_lower, rel / 2.220446049250313e-16);
        CHECK(rel < 8.0 * 2.220446049250313e-16, "Phi(%g) = %.17g, long double %.20Lg", x, got,
              ref);
    }
    /* The quantile: Phi(q(p)) = p, measured as the error in x, relative to the
     * conditioning dx = dp / phi(x) of one ulp of p. */
    for (int k = 1; k <= 3000; ++k) {
        double p = k <= 1500 ? pow(10.0, -300.0 * k / 1500.0) : 0.5 * (k - 1500) / 1500.0;
        if (p <= 0.0 || p > 0.5) continue; /* the domain (0, 0.5] */
        double x = normal_lower_quantile(p);
        long double px = 0.5L * erfcl(-(long double)x / sqrtl(2.0L));
        long double dens = expl(-0.5L * (long double)x * x) / sqrtl(2.0L * 3.14159265358979323846L);
        double err_x = (double)fabsl((px - p) / dens);
        double ulp_x = fmax(fabs(x), 1.0) * 2.220446049250313e-16;
        worst_quantile = fmax(worst_quantile, err_x / ulp_x);
        CHECK(err_x <= 16.0 * ulp_x && x <= 0.0, "quantile(%g) = %.17g: off by %g in x", p, x,
              err_x);
    }
    normal_interval s;
    normal_interval_init(&s, -1.0, 2.0);
    double at_zero = normal_interval_draw(&s, 0.0);
    CHECK(at_zero > -1.0 && at_zero < -1.0 + 1e-15, "u = 0 draws just above a: %.17g", at_zero);
    normal_interval_init(&s, -1e8, 1.0);
    at_zero = normal_interval_draw(&s, 0.0);
    CHECK(at_zero > -9.0 && exp(-0.5 * at_zero * at_zero) > 0.0,
          "u = 0 with a cut 1e8 out: %.17g, inside the density", at_zero);
    normal_interval_init(&s, -1.0, 2.0);
    CHECK(fabs(s.mass - 0.8185946141203637) < 1e-15, "mass of [-1, 2]: %.17g", s.mass);
    /* Far out (normal.h's NORMAL_FAR), where the mass is below 1e-88 or underflows:
     * the draw's quantile, the density and log(mass) against long double, whose
     * exponent reaches 1e-4951 (erfcl(41 / sqrt 2) = 1e-367 is a normal number there). */
    static const double far[][2] = {{20.0, 21.0}, {40.0, 41.0}, {38.0, 1000.0}, {-41.0, -40.0},
                                    {25.0, 25.5}, {-1e3, -37.9}};
    double worst_far = 0.0;
    for (size_t f = 0; f < sizeof far / sizeof *far; ++f) {
        double a = far[f][0], b = far[f][1];
        normal_interval_init(&s, a, b);
        /* P(X >= x) in the upper tail, P(X <= x) in the lower one, each from its own
         * erfcl so that nothing cancels */
        int upper = a > 0.0;
        long double qa = 0.5L * erfcl((upper ? 1 : -1) * (long double)a / sqrtl(2.0L));
        long double qb = 0.5L * erfcl((upper ? 1 : -1) * (long double)b / sqrtl(2.0L));
        long double mass_ref = upper ? qa - qb : qb - qa; /* P(a <= X <= b) */
        CHECK(fabsl((s.log_mass - logl(mass_ref)) / logl(mass_ref)) < 1e-15,
              "[%g, %g]: log mass %.17g, long double %.20Lg", a, b, s.log_mass, logl(mass_ref));
        for (int k = 0; k < 9; ++k) {
            double u = k == 0 ? 0.0 : k / 9.0;
            double x = normal_interval_draw(&s, u);
            /* where x falls in the interval's CDF, against the u it came from */
            long double v = 0x1p-54L + u * (1.0L - 0x1p-53L);
            long double qx = 0.5L * erfcl((upper ? 1 : -1) * (long double)x / sqrtl(2.0L));
            long double cdf = (upper ? qa - qx : qx - qa) / mass_ref;
            long double dens = expl(-0.5L * (long double)x * x) / sqrtl(2.0L * 3.14159265358979323846L) /
                               mass_ref;
            /* the error in x, in units of one ulp of x */
            double err = (double)(fabsl(cdf - v) / dens) / (fabs(x) * 2.220446049250313e-16);
            worst_far = fmax(worst_far, err);
            CHECK(x >= a && x <= b && err < 64.0, "[%g, %g] at u %g: x %.17g off by %.3g ulp", a,
                  b, u, x, err);
            double got = normal_interval_density(&s, x);
            CHECK(fabsl((got - dens) / dens) < 1e-12, "[%g, %g]: density at %.17g %.17g, long "
                  "double %.20Lg", a, b, x, got, dens);
        }
    }
    printf("far intervals: draws within %.1f ulp of x\n", worst_far);
    normal_interval_init(&s, 8.0, 9.0);
    double x = normal_interval_draw(&s, 0.5), mass = s.mass;
    long double lo = 0.5L * erfcl(8.0L / sqrtl(2.0L)), hi = 0.5L * erfcl(9.0L / sqrtl(2.0L));
    long double mid = 0.5L * erfcl((long double)x / sqrtl(2.0L));
    CHECK(fabsl((mid - hi) / (lo - hi) - 0.5L) < 1e-12, "upper-tail median: %.17g", x);
    CHECK(fabsl((mass - (lo - hi)) / (lo - hi)) < 1e-14, "upper-tail mass %.17g", mass);
    printf("Phi within %.1f ulp (1 + x^2) on [-37.5, 0]; quantile within %.1f ulp of x on [1e-300, 0.5]\n",
           worst_lower, worst_quantile);
    return check_finish("test_normal");
}

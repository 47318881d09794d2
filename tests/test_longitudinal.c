/* d'Eon et al. 2011's longitudinal lobe (longitudinal.c):
 * - longitudinal_i0e(x) = e^{-x} I0(x) against reference.h's long-double ref_i0e
 *   (the integral (1/pi) int_0^pi e^{x (cos t - 1)} dt by the trapezoid rule up to
 *   x = 2000, the asymptotic series beyond); its worst relative error is printed and bounded
 *   by 1e-15 (4.5 ulp; measured 1.23 ulp at x = 28.66; the pieces meet at x = 12);
 * - the normalisation: int M_p cos theta_r dtheta_r over [-pi/2, pi/2] = 1 within
 *   1e-10 for many theta_i, alpha and beta (beta from 1e-5 to pi; 1e-8 for beta =
 *   1e-8, whose width double theta_r resolves only so far), by Gauss-Legendre panels
 *   graded around the lobe's peak;
 * - M_p against pbrt's form csch(1/v)/(2v) e^{-sin ti' sin tr / v} I0(cos ti' cos tr / v)
 *   (reference.h's ref_deon, long double) where it does not overflow (v >= 0.01);
 * - the narrow-lobe limit: at the peak of a lobe with alpha = 0, 2 M_p / cos theta_r
 *   equals the Gaussian's g(beta; 0) / cos^2 theta_d. */
#include <float.h>

#include "check.h"
#include "longitudinal.h"
#include "quadrature.h"
#include "reference.h"

#define PI 3.14159265358979323846

static void test_i0e(void)
{
    double worst = 0, worst_x = 0;
    /* The pieces' edges: the split at 12 and x = 3, below which t = x - 6 is rounded
     * (longitudinal.h); 40 doubles each side of each, and 1e-3 around them. */
    static const double edges[2] = {3.0, 12.0};
    double near[2][100];
    for (int e = 0; e < 2; ++e) {
        double lo = edges[e], hi = edges[e];
        for (int j = 0; j < 40; ++j) {
            lo = nextafter(lo, 0.0);
            hi = nextafter(hi, INFINITY);
            near[e][2 * j] = lo;
            near[e][2 * j + 1] = hi;
        }
        for (int j = 0; j < 20; ++j) near[e][80 + j] = edges[e] + 1e-3 * (j - 9.5) / 9.5;
    }
    for (int k = 0; k <= 603; ++k) {
        /* 0 and 1e-6 ... 1e16 logarithmically, then 10 ... 30 densely (the split at 12),
         * the edges' neighbours, and 1e300 and DBL_MAX. */
        double x = k == 0 ? 0.0 : k <= 220 ? pow(10.0, -6.0 + 22.0 * (k - 1) / 219.0)
                                : k <= 400 ? 10.0 + 20.0 * (k - 221) / 179.0
                                : k <= 600 ? near[(k - 401) / 100][(k - 401) % 100]
                                : k == 601 ? 1e300 : k == 602 ? DBL_MAX : 1e-300;
        long double want = ref_i0e(x);
        double got = longitudinal_i0e(x);
        double err = (double)(fabsl(got - want) / want);
        CHECK(isfinite(got) && err <= 1e-15, "i0e(%.17g) = %.17g, reference %.20Lg (rel %.3g)", x,
              got, want, err);
        if (err > worst) worst = err, worst_x = x;
    }
    printf("i0e: worst relative error %.3g (%.2f ulp) at x = %.6g\n", worst,
           worst / DBL_EPSILON, worst_x);
}

/* The lobe's peak in theta_r: -theta_i' reflected into [-pi/2, pi/2]. */
static double peak(double theta_i, double alpha)
{
    double t = theta_i - 2 * alpha;
    if (t > PI / 2) t = PI - t;
    if (t < -PI / 2) t = -PI - t;
    return -t;
}

/* int over [a, b] of M cos theta_r with panels around the peak p graded by the
 * width w: breakpoints p +- w 2^j. */
static long double integral(const longitudinal_lobe *l, double theta_i, const gauss_legendre *g)
{
    double p = peak(theta_i, l->alpha), w = 0.25 * sqrt(1 / l->inv_v);
    double cuts[256];
    int n = 0;
    cuts[n++] = -PI / 2;
    for (int j = 60; j >= 0; --j) {
        double c = p - w * ldexp(1.0, j - 20);
        if (c > -PI / 2 && c < PI / 2) cuts[n++] = c;
    }
    if (p > -PI / 2 && p < PI / 2) cuts[n++] = p;
    for (int j = 0; j <= 60; ++j) {
        double c = p + w * ldexp(1.0, j - 20);
        if (c > -PI / 2 && c < PI / 2) cuts[n++] = c;
    }
    cuts[n++] = PI / 2;
    long double sum = 0;
    for (int k = 0; k + 1 < n; ++k) {
        long double a = cuts[k], b = cuts[k + 1], mid = (a + b) / 2, half = (b - a) / 2;
        for (int i = 0; i < g->n; ++i) {
            double tr = (double)(mid + half * g->x[i]);
            double cr = cos(tr);
            sum += g->w[i] * half * longitudinal_deon(l, theta_i, tr, cr) * cr;
        }
    }
    return sum;
}

static void test_normalisation(void)
{
    gauss_legendre g;
    gl_init(&g, 24);
    static const double betas[] = {1e-8, 1e-5, 1e-3, 0.02, 0.0654, 0.13, 0.5, 1.0, 2.0, PI};
    static const double alphas[] = {-0.6, -0.1309, 0.0, 0.0654, 0.196, 0.6};
    static const double deg[] = {-89.99, -89.9, -80, -60, -30, 0, 15, 45, 75, 89.9, 89.99};
    double worst = 0, worst_tiny = 0;
    for (size_t b = 0; b < sizeof betas / sizeof *betas; ++b)
        for (size_t a = 0; a < sizeof alphas / sizeof *alphas; ++a)
            for (size_t t = 0; t < sizeof deg / sizeof *deg; ++t) {
                longitudinal_lobe l;
                longitudinal_lobe_init(&l, alphas[a], betas[b], 1);
                double ti = deg[t] * PI / 180;
                double got = (double)integral(&l, ti, &g);
                double err = fabs(got - 1);
                /* A double theta_r is resolved to ~1e-16 rad, 5e-9 of the width of
                 * beta = 1e-8's lobe: the nodes' rounding alone moves the sum by ~1e-9. */
                double tol = betas[b] < 1e-6 ? 1e-8 : 1e-10;
                CHECK(err <= tol, "int M cos = %.15g at theta_i %g deg, alpha %g, beta %g", got,
                      deg[t], alphas[a], betas[b]);
                if (betas[b] < 1e-6 && err > worst_tiny) worst_tiny = err;
                if (betas[b] >= 1e-6 && err > worst) worst = err;
            }
    printf("normalisation: worst |int M cos theta_r - 1| = %.3g (beta >= 1e-5), %.3g (beta 1e-8)\n",
           worst, worst_tiny);
}

static void test_against_pbrt_form(void)
{
    static const double betas[] = {0.05, 0.13, 0.5, 1.0, PI};
    double worst = 0;
    for (size_t b = 0; b < sizeof betas / sizeof *betas; ++b)
        for (int i = 0; i <= 12; ++i)
            for (int r = 0; r <= 12; ++r) {
                double ti = -1.57 + 3.14 * i / 12, tr = -1.57 + 3.14 * r / 12, alpha = -0.1309;
                longitudinal_lobe l;
                longitudinal_lobe_init(&l, alpha, betas[b], 1);
                double got = longitudinal_deon(&l, ti, tr, cos(tr));
                long double want = ref_deon(alpha, betas[b], ti, tr);
                double err = (double)(fabsl(got - want) / want);
                /* exp of an argument up to 50 amplifies its rounding: 50 eps. */
                CHECK(err <= 1e-13, "M = %.17g, pbrt form %.17Lg at %g %g beta %g", got, want, ti,
                      tr, betas[b]);
                if (err > worst) worst = err;
            }
    printf("against pbrt's form: worst relative difference %.3g\n", worst);
}

static void test_narrow_limit(void)
{
    for (int t = -8; t <= 8; ++t) {
        double ti = t * 0.19, beta = 1e-4;
        longitudinal_lobe deon, gauss;
        longitudinal_lobe_init(&deon, 0.0, beta, 1);
        longitudinal_lobe_init(&gauss, 0.0, beta, 0);
        longitudinal_geometry gd, gg;
        longitudinal_geometry_init(&gd, 1, ti, -ti, cos(ti));
        longitudinal_geometry_init(&gg, 0, ti, -ti, cos(ti));
        double d = longitudinal_factor(&deon, &gd), g = longitudinal_factor(&gauss, &gg);
        /* The lobes differ by O(v / cos^2 theta_i) (i0e's 1 / (8x) term), v = 4e-8. */
        double tol = 4 * beta * beta / (cos(ti) * cos(ti));
        CHECK(close_rel(d, g, tol), "narrow peak at %g: d'Eon %.15g, Gaussian %.15g", ti, d, g);
    }
}

int main(void)
{
    test_i0e();
    test_normalisation();
    test_against_pbrt_form();
    test_narrow_limit();
    return check_finish("test_longitudinal");
}

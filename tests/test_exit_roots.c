/* The exit-angle maps and their roots.
 * The paper's cubic phi^(p, gamma) = (6pc/pi - 2) gamma - (8pc/pi^3) gamma^3 + p pi
 * and its closed-form roots, over a dense grid of p, eta' and phi:
 * - every root lies in [-pi/2, pi/2] and satisfies the cubic to 1e-12 relative,
 *   with coefficients recomputed here in long double from c = asin(1/eta');
 * - the root count equals a brute-force sign-change scan on a fine gamma grid
 *   (cases within 1e-7 of a tangency or an end of the range are ambiguous for the
 *   scan and are counted, not compared);
 * - the TT roots lie close to exact Snell's (bisection on 2 gamma_t - 2 gamma_i + pi),
 *   which the original notes' cubic without the -2 gamma_i term does not.
 * Exact Snell's phi(p, gamma) = 2p asin(sin gamma / eta') - 2 gamma + p pi and its
 * bracketed roots: residual within 1e-14 rad of the long double map, counts equal
 * to a sign-change scan, eta' from 1 + 1e-7 to 1e8.
 * Also the bare solver: random cubics, the linear limit a3 -> 0. */
#include "cubic.h"
#include "exit_angle.h"

#include "check.h"
#include "reference.h"

/* A refraction at a given eta': at theta_d = 0, eta' = eta. */
static refraction refraction_at(double eta_prime)
{
    refraction r;
    refraction_init(&r, eta_prime, eta_prime - 1.0, 0.0, 1.0);
    return r;
}

/* The cubic map of path p at a given eta'. */
static exit_map cubic_map(int p, double eta_prime)
{
    refraction r = refraction_at(eta_prime);
    exit_map q;
    exit_cubic_init(&q, &r, p);
    return q;
}

static long double odd_part(long double a1, long double a3, long double g)
{
    return a1 * g + a3 * g * g * g;
}

static double wrap(double x)
{
    while (x > 3.14159265358979323846) x -= 2 * 3.14159265358979323846;
    while (x <= -3.14159265358979323846) x += 2 * 3.14159265358979323846;
    return x;
}

static void check_grid(int p, const double *eta_primes, int n_eta, int *compared, int *ambiguous)
{
    const int n_phi = 601, n_scan = 4001;
    for (int e = 0; e < n_eta; ++e) {
        exit_map q = cubic_map(p, eta_primes[e]);
        /* The coefficients from the same double 1/eta', in long double. The
         * reference a1 = 6pc/pi - 2 cancels where a1 -> 0, so it is compared with
         * an absolute tolerance on the scale of its terms (2). */
        long double c = asinl(1.0L / (long double)eta_primes[e]); /* not the rounded 1/eta' */
        long double a1_ref = 6.0L * p * c / REF_PI - 2.0L;
        long double a3_ref = -8.0L * p * c / (REF_PI * REF_PI * REF_PI);
        CHECK(fabsl(q.a1 - a1_ref) <= 4e-15L && fabsl(q.a3 - a3_ref) <= 1e-15L * fabsl(a3_ref),
              "p %d eta' %.17g: a1 %.17g vs %.17Lg, a3 %.17g vs %.17Lg", p, eta_primes[e], q.a1,
              a1_ref, q.a3, a3_ref);
        long double a1 = q.a1, a3 = q.a3; /* the roots' own equation */
        for (int j = 0; j < n_phi; ++j) {
            double phi = -3.14159265358979323846 + (j + 0.5) * 2 * 3.14159265358979323846 / n_phi;
            double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS];
            int n = exit_cubic_roots(&q, phi, roots, cos_roots);
            for (int k = 0; k < n; ++k) {
                CHECK(fabs(roots[k]) <= 1.5707963267948966, "root %.17g out of range", roots[k]);
                long double best = 1e300L;
                for (int b = -2; b <= 2; ++b) {
                    long double t = (long double)phi - p * REF_PI + 2 * REF_PI * b;
                    long double g = roots[k];
                    long double res = fabsl(odd_part(a1, a3, g) - t) /
                                      (fabsl(a1 * g) + fabsl(a3 * g * g * g) + fabsl(t) + 1e-300L);
                    if (res < best) best = res;
                }
                CHECK(best <= 1e-12L, "p %d eta' %.17g phi %.17g: root %.17g residual %.3Lg", p,
                      eta_primes[e], phi, roots[k], best);
            }
            /* Brute force: sign changes of O(gamma) - target over every branch.
             * Two roots closer than the scan's step hide from it; that happens only
             * within ~1e-5 of a tangency, so such cases are set aside. */
            int count = 0, unsure = 0;
            for (int b = -1; b <= 1; ++b) {
                double t = wrap(phi - p * 3.14159265358979323846) + 2 * 3.14159265358979323846 * b;
                double prev = 0;
                for (int s = 0; s < n_scan; ++s) {
                    double g = -1.5707963267948966 + 3.14159265358979323846 * s / (n_scan - 1);
                    double d = (double)q.a1 * g + q.a3 * g * g * g - t;
                    if (fabs(d) < 1e-5) unsure = 1;
                    if (s > 0 && ((prev < 0) != (d < 0))) ++count;
                    prev = d;
                }
            }
            if (unsure) {
                ++*ambiguous;
                continue;
            }
            ++*compared;
            CHECK(n == count, "p %d eta' %.17g phi %.17g: %d roots, scan finds %d", p,
                  eta_primes[e], phi, n, count);
        }
    }
}

/* Exact Snell's TT root by bisection: phi(h) = 2 asin(h/eta') - 2 asin(h) + pi is
 * strictly decreasing in gamma. */
static double exact_tt_root(double eta_prime, double phi)
{
    double target = phi < 0 ? phi + 2 * 3.14159265358979323846 : phi; /* (0, 2 pi) */
    double lo = -1.5707963267948966, hi = 1.5707963267948966;
    for (int k = 0; k < 200; ++k) {
        double mid = 0.5 * (lo + hi);
        double f = 2 * asin(sin(mid) / eta_prime) - 2 * mid + 3.14159265358979323846 - target;
        if (f > 0) lo = mid; else hi = mid;
    }
    return 0.5 * (lo + hi);
}

static void check_against_snell(void)
{
    /* The cubic's own error grows as eta' -> 1, where the exact map flattens
     * (dphi/dgamma -> 0 at gamma = 0); the bounds are the measured worst errors
     * rounded up, recorded here so a change to the cubic shows. */
    const double eps[] = {1.2, 1.55, 2.0, 3.0, 10.0};
    const double bound[] = {0.25, 0.03, 0.005, 0.01, 0.005};
    for (int e = 0; e < 5; ++e) {
        exit_map q = cubic_map(1, eps[e]);
        double c = asin(1.0 / eps[e]), worst = 0, worst_notes = 0;
        for (int j = 0; j < 199; ++j) {
            /* phi over the inside of TT's range [2c, 2 pi - 2c]. */
            double phi = wrap(2 * c + (j + 0.5) / 199.0 * (2 * 3.14159265358979323846 - 4 * c));
            double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS];
            int n = exit_cubic_roots(&q, phi, roots, cos_roots);
            CHECK(n == 1, "TT has one path at eta' %g phi %g, found %d", eps[e], phi, n);
            if (n != 1) continue;
            double exact = exact_tt_root(eps[e], phi);
            worst = fmax(worst, fabs(roots[0] - exact));
            /* The notes' cubic (6c/pi) g - (8c/pi^3) g^3 + pi, solved for the same phi:
             * its nearest root in range to exact Snell's. */
            double rn[3], best = 1e300;
            double pi3 = 3.14159265358979323846 * 3.14159265358979323846 * 3.14159265358979323846;
            int m = cubic_solve_depressed(-8 * c / pi3, 6 * c / 3.14159265358979323846,
                                          -wrap(phi - 3.14159265358979323846), rn);
            for (int k = 0; k < m; ++k)
                if (fabs(rn[k]) <= 1.5707963267948966) best = fmin(best, fabs(rn[k] - exact));
            worst_notes = fmax(worst_notes, best == 1e300 ? 3.14159265358979323846 : best);
        }
        printf("TT at eta' %5.2f: paper's cubic within %.4f rad of exact Snell, the notes' cubic %.3f rad\n",
               eps[e], worst, worst_notes);
        CHECK(worst < bound[e], "the cubic strays %.3g rad from exact Snell at eta' %g", worst, eps[e]);
        CHECK(worst_notes > 5 * worst, "the notes' cubic is as close (%.3g) at eta' %g", worst_notes,
              eps[e]);
    }
}

static void check_exact_grid(void)
{
    const int n_phi = 401, n_scan = 4001;
    int compared = 0, ambiguous = 0;
    for (int p = 1; p <= 2; ++p)
        for (int e = 0; e < 28; ++e) {
            double ep = e < 20 ? 1.0000001 * pow(1e8 / 1.0000001, e / 19.0)
                               : 1.9 + 0.025 * (e - 20); /* dense around eta' = 2 */
            refraction r = refraction_at(ep);
            exit_map m;
            exit_exact_init(&m, &r, p);
            long double x = m.x;
            for (int j = 0; j < n_phi; ++j) {
                double phi = -3.14159265358979323846 + (j + 0.5) * 2 * 3.14159265358979323846 / n_phi;
                double roots[EXIT_MAX_ROOTS];
                double cos_roots[EXIT_MAX_ROOTS];
                int n = exit_exact_roots(&m, phi, roots, cos_roots);
                for (int k = 0; k < n; ++k) {
                    long double g = roots[k], best = 1e300L;
                    long double o = 2.0L * p * asinl(sinl(g) * x) - 2.0L * g;
                    for (int b = -2; b <= 2; ++b)
                        best = fminl(best, fabsl(o - ((long double)phi - p * REF_PI + 2 * REF_PI * b)));
                    /* asin(x sin g) itself is only as good as its argument,
                     * which rounding moves by ~eps: allow that, times asin's slope. */
                    long double xs = x * sinl(g);
                    long double tol = 1e-14L + 8 * 1.1e-16L * p / sqrtl(1 - xs * xs);
                    /* cosl of the rounded root is itself off by up to ~eps pi/2 absolute */
                    CHECK(fabsl(cos_roots[k] - cosl(g)) <= 1e-15L * cosl(g) + 4e-16L,
                          "cos of root %.17g: %.17g vs %.17Lg", roots[k], cos_roots[k], cosl(g));
                    CHECK(fabs(roots[k]) <= 1.5707963267948966 && best <= tol,
                          "exact p %d eta' %.17g phi %.17g: root %.17g residual %.3Lg", p, ep, phi,
                          roots[k], best);
                }
                int count = 0, unsure = 0;
                for (int b = -1; b <= 1; ++b) {
                    double t = wrap(phi - p * 3.14159265358979323846) + 2 * 3.14159265358979323846 * b;
                    double prev = 0;
                    for (int s = 0; s < n_scan; ++s) {
                        double g = -1.5707963267948966 + 3.14159265358979323846 * s / (n_scan - 1);
                        double d = 2.0 * p * asin(sin(g) * m.x) - 2.0 * g - t;
                        if (fabs(d) < 1e-5) unsure = 1;
                        if (s > 0 && ((prev < 0) != (d < 0))) ++count;
                        prev = d;
                    }
                }
                if (unsure) {
                    ++ambiguous;
                    continue;
                }
                ++compared;
                CHECK(n == count, "exact p %d eta' %.17g phi %.17g: %d roots, scan finds %d", p, ep,
                      phi, n, count);
            }
        }
    printf("exact root counts compared in %d cases, %d ambiguous for the scan\n", compared, ambiguous);
    CHECK(ambiguous * 30 < compared, "too many ambiguous cases: %d of %d", ambiguous, compared);
}

static void check_solver(void)
{
    /* Random cubics with known roots (three real, spread), from a fixed LCG. */
    unsigned long long s = 12345;
    for (int k = 0; k < 20000; ++k) {
        double u[2];
        for (int j = 0; j < 2; ++j) {
            s = s * 6364136223846793005ULL + 1442695040888963407ULL;
            u[j] = (double)(s >> 11) / 9007199254740992.0 * 4 - 2;
        }
        /* Depressed: roots x1, x2, x3 = -(x1 + x2). a3 = 1, a1 = x1x2 + x1x3 + x2x3,
         * a0 = -x1x2x3. */
        long double x1 = u[0], x2 = u[1], x3 = -(x1 + x2);
        long double a1 = x1 * x2 + x1 * x3 + x2 * x3, a0 = -x1 * x2 * x3;
        double scale = k % 2 ? 1.0 : -3.5; /* the sign the model's a3 has */
        double roots[3];
        int n = cubic_solve_depressed(scale, (double)(a1 * scale), (double)(a0 * scale), roots);
        long double gap = fminl(fabsl(x1 - x2), fminl(fabsl(x1 - x3), fabsl(x2 - x3)));
        if (gap < 1e-3L) continue; /* near-double roots: conditioning, not the solver */
        CHECK(n == 3, "three roots expected (%.17Lg %.17Lg %.17Lg), got %d", x1, x2, x3, n);
        for (int j = 0; j < n; ++j) {
            long double d = fminl(fabsl(roots[j] - x1), fminl(fabsl(roots[j] - x2), fabsl(roots[j] - x3)));
            CHECK(d <= 1e-13L * (1 + fabsl(roots[j])) / (gap < 1 ? gap : 1),
                  "root %.17g off by %.3Lg", roots[j], d);
        }
    }
    /* The linear limit: a3 -> 0 leaves a1 x + a0 = 0. */
    for (int e = 1; e <= 300; e += 13) {
        double a3 = -pow(10.0, -e), roots[3];
        int n = cubic_solve_depressed(a3, -2.0, 0.7, roots);
        CHECK(n == 1 && close_rel(roots[0], 0.35, 1e-14 + 10 * fabs(a3)),
              "a3 = %g: %d roots, %.17g", a3, n, roots[0]);
    }
    double roots[3];
    CHECK(cubic_solve_depressed(0.0, -2.0, 0.7, roots) == 1 && roots[0] == 0.35, "a3 = 0");
}

int main(void)
{
    double tt[40], trt[60];
    int n_tt = 0, n_trt = 0;
    /* eta' from near the TT limit 2/sqrt(3) (p = 1) or near 1 (p = 2) to 1e8,
     * dense around eta' = 2 where the TRT caustics meet. */
    for (int k = 0; k < 30; ++k) tt[n_tt++] = 1.1548 * pow(1e8 / 1.1548, k / 29.0);
    for (int k = 0; k < 40; ++k) trt[n_trt++] = 1.0000001 * pow(1e8 / 1.0000001, k / 39.0);
    const double near_two[] = {1.9, 1.99, 1.9999, 2.0 - 1e-9, 2.0, 2.0 + 1e-9, 2.0001, 2.01, 2.1};
    for (int k = 0; k < 9; ++k) trt[n_trt++] = near_two[k];

    int compared = 0, ambiguous = 0;
    check_grid(1, tt, n_tt, &compared, &ambiguous);
    check_grid(2, trt, n_trt, &compared, &ambiguous);
    printf("root counts compared in %d cases, %d ambiguous for the scan\n", compared, ambiguous);
    CHECK(ambiguous * 30 < compared, "too many ambiguous cases: %d of %d", ambiguous, compared);
    check_against_snell();
    check_exact_grid();
    check_solver();
    return check_finish("test_exit_roots");
}

/* The cubic ellipse's TRT power table (eval.c, eval_trt_power_init: what the cubic's
 * bare TRT lobe carries at each beam, to which the model scales it) against two
 * independent long-double computations of the same integral:
 *   - where the map does not fold, over h:
 *         P = (1/2) int A(2, h) / |dG/dphi| dh,  G(phi) = phi - O(gamma; eta*(pi_r + phi/2)),
 *     the exit azimuth phi of each gamma found by scanning G for its one crossing of a
 *     multiple of 2 pi and bisecting, dG/dphi by a central difference, Gauss-Legendre
 *     on 64 panels of 32 nodes in gamma;
 *   - everywhere, along the curves G = 0 mod 2 pi in (gamma, phi) (ref_bare_power_curves),
 *     which is smooth where the table's integral over phi has caustic peaks;
 * A from reference.h, eta*(phi_h) and the cubic map O written from docs/model.md. The
 * table within 1e-7 relative of the curves, the two references within 1e-9 of each
 * other. The nodes include those where the table was wrong before 1.4: at a = 0.84,
 * theta 15 deg, pi_r 60 deg the exit azimuth's Newton iteration settled on no root and
 * gave the power 18 to 26 % high (by channel); at theta 0, pi_r 55 deg its 16 panels
 * missed the peaks of 1 / (dG/dphi) by 0.8 %; below a = 0.835 adaptive Simpson over phi
 * stopped at its depth limit at every caustic and was 1e-4 to 8e-4 off. */
#include <stdio.h>

#include <marschner/marschner.h>

#include "model_internal.h"
#include "power.h"

#include "check.h"
#include "quadrature.h"
#include "reference.h"

typedef struct beam {
    long double eta, a, theta, pi_r;
} beam;

/* c = asin(1 / eta') at eta*(phi_h) = 1 + (eta - 1)((2 a^2 - 1) + 2 cos^2(phi_h)
 * (a^-2 - a^2)), phi_h = pi_r + phi/2 (docs/model.md, "Elliptical fibers"); the cubic's
 * O(gamma) = (12 c / pi - 2) gamma - 16 c / pi^3 gamma^3. */
static long double ref_c(const beam *b, long double phi)
{
    long double ch = cosl(b->pi_r + 0.5L * phi), a2 = b->a * b->a;
    long double star = 1.0L + (b->eta - 1.0L) * ((2.0L * a2 - 1.0L) +
                                                  2.0L * ch * ch * (1.0L / a2 - a2));
    return asinl(1.0L / ref_eta_prime(star, b->theta));
}

/* G = phi - O(gamma) at c = ref_c(phi). */
static long double ref_g_at(long double c, long double gamma, long double phi)
{
    long double o = (12.0L * c / REF_PI - 2.0L) * gamma -
                    16.0L * c / (REF_PI * REF_PI * REF_PI) * gamma * gamma * gamma;
    return phi - o;
}

static long double ref_g(const beam *b, long double gamma, long double phi)
{
    return ref_g_at(ref_c(b, phi), gamma, phi);
}

enum { REF_EXIT_STEPS = 128 };

/* The exit azimuth of gamma and dG/dphi there, c holding ref_c on the scan's steps;
 * returns the crossings' count. */
static int ref_exit(const beam *b, const long double c[REF_EXIT_STEPS + 1], long double gamma,
                    long double *slope)
{
    enum { STEPS = REF_EXIT_STEPS };
    int crossings = 0;
    long double lo = 0.0L, hi = 0.0L, level = 0.0L, prev = 0.0L;
    for (int q = 0; q <= STEPS; ++q) {
        long double phi = -REF_PI + 2.0L * REF_PI * q / STEPS;
        long double at = floorl(ref_g_at(c[q], gamma, phi) / (2.0L * REF_PI));
        if (q > 0 && at != prev) {
            crossings += (int)fabsl(at - prev);
            lo = phi - 2.0L * REF_PI / STEPS, hi = phi, level = at > prev ? at : prev;
        }
        prev = at;
    }
    if (crossings != 1) return crossings;
    for (int it = 0; it < 64; ++it) {
        long double mid = 0.5L * (lo + hi);
        if (ref_g(b, gamma, mid) < 2.0L * REF_PI * level) lo = mid;
        else hi = mid;
    }
    long double phi = 0.5L * (lo + hi), d = 1e-7L;
    *slope = (ref_g(b, gamma, phi + d) - ref_g(b, gamma, phi - d)) / (2.0L * d);
    return 1;
}

/* P for each channel; returns 0 where some gamma leaves towards more than one phi. */
static int ref_bare_power(const beam *b, const double sigma_a[3], long double out[3])
{
    static gauss_legendre gl;
    if (gl.n == 0) gl_init(&gl, 32);
    const int panels = 64;
    long double c[REF_EXIT_STEPS + 1]; /* the exit scan's c(phi), the same for every gamma */
    for (int q = 0; q <= REF_EXIT_STEPS; ++q) c[q] = ref_c(b, -REF_PI + 2.0L * REF_PI * q / REF_EXIT_STEPS);
    out[0] = out[1] = out[2] = 0.0L;
    for (int k = 0; k < panels; ++k)
        for (int j = 0; j < gl.n; ++j) {
            long double half = 0.5L * REF_PI / panels;
            long double gamma = -0.5L * REF_PI + (2 * k + 1) * half + half * gl.x[j], slope;
            if (ref_exit(b, c, gamma, &slope) != 1) return 0;
            long double w = 0.5L * half * gl.w[j] * cosl(gamma) / fabsl(slope);
            for (int c = 0; c < 3; ++c)
                out[c] += w * ref_attenuation(2, b->eta, b->theta, sigma_a[c], sinl(gamma));
        }
    return 1;
}

/* The same P where the map folds, along the exit curves themselves: the points (gamma,
 * phi) with G = 0 mod 2 pi are curves across the strip |gamma| <= pi/2, and with s their
 * arc length |dh| / |dG/dphi| = cos(gamma) ds / |grad G|, so
 *     P = (1/2) sum over the curves of int A(2, sin gamma) cos(gamma) / |grad G| ds,
 * smooth even where the curves turn back over phi (the caustics) or over gamma (the
 * folds). Every root gamma on REF_LINES lines of constant phi starts a curve unless a
 * curve already followed crossed it: followed both ways to the strip's edges, or once
 * around where it closes on itself, by RK4 steps sized by step doubling; dG/dgamma in
 * closed form, dc/dphi by a central difference. */
static void ref_grad(const beam *b, long double gamma, long double phi, long double *gg,
                     long double *gp)
{
    const long double d = 1e-6L, pi3 = REF_PI * REF_PI * REF_PI;
    long double c = ref_c(b, phi), dc = (ref_c(b, phi + d) - ref_c(b, phi - d)) / (2.0L * d);
    *gg = -(12.0L * c / REF_PI - 2.0L) + 48.0L * c / pi3 * gamma * gamma;
    *gp = 1.0L - (12.0L / REF_PI * gamma - 16.0L / pi3 * gamma * gamma * gamma) * dc;
}

/* d(gamma, phi, P_c)/ds along the curve, oriented by sign. */
static void ref_curve_rate(const beam *b, const double sigma_a[3], long double sign,
                           const long double y[5], long double dy[5])
{
    long double gg, gp;
    ref_grad(b, y[0], y[1], &gg, &gp);
    long double norm = sqrtl(gg * gg + gp * gp);
    dy[0] = sign * gp / norm;
    dy[1] = -sign * gg / norm;
    for (int c = 0; c < 3; ++c)
        dy[2 + c] = 0.5L * ref_attenuation(2, b->eta, b->theta, sigma_a[c], sinl(y[0])) *
                    cosl(y[0]) / norm;
}

/* One classical Runge-Kutta step of h in s. */
static void ref_rk4(const beam *b, const double sigma_a[3], long double sign, long double h,
                    long double y[5])
{
    long double k[4][5], t[5];
    ref_curve_rate(b, sigma_a, sign, y, k[0]);
    for (int q = 0; q < 5; ++q) t[q] = y[q] + 0.5L * h * k[0][q];
    ref_curve_rate(b, sigma_a, sign, t, k[1]);
    for (int q = 0; q < 5; ++q) t[q] = y[q] + 0.5L * h * k[1][q];
    ref_curve_rate(b, sigma_a, sign, t, k[2]);
    for (int q = 0; q < 5; ++q) t[q] = y[q] + h * k[2][q];
    ref_curve_rate(b, sigma_a, sign, t, k[3]);
    for (int q = 0; q < 5; ++q) y[q] += h / 6.0L * (k[0][q] + 2 * k[1][q] + 2 * k[2][q] + k[3][q]);
}

/* The curves' points on REF_LINES lines of constant phi (every 0.003 of phi, half the
 * table's grid of root counts): every root gamma of each line, by a scan of 2048 steps
 * of gamma and bisection; visited once a curve through it has been followed. */
enum { REF_LINES = 2048, REF_MAX_ROOTS = 8 };

typedef struct ref_lines {
    int n[REF_LINES];
    long double gamma[REF_LINES][REF_MAX_ROOTS];
    int visited[REF_LINES][REF_MAX_ROOTS];
} ref_lines;

static long double ref_line_phi(int q)
{
    return -REF_PI + 2.0L * REF_PI * (q + 0.5L) / REF_LINES;
}

static void ref_lines_find(const beam *b, ref_lines *l)
{
    enum { STEPS = 2048 };
    for (int q = 0; q < REF_LINES; ++q) {
        long double phi = ref_line_phi(q), prev = 0.0L, c = ref_c(b, phi);
        l->n[q] = 0;
        for (int k = 0; k <= STEPS; ++k) {
            long double gamma = -0.5L * REF_PI + REF_PI * k / STEPS;
            long double at = floorl(ref_g_at(c, gamma, phi) / (2.0L * REF_PI));
            if (k > 0 && at != prev && l->n[q] < REF_MAX_ROOTS) {
                long double lo = gamma - REF_PI / STEPS, hi = gamma,
                            level = 2.0L * REF_PI * (at > prev ? at : prev);
                int rising = at > prev;
                for (int it = 0; it < 80; ++it) {
                    long double mid = 0.5L * (lo + hi);
                    if ((ref_g_at(c, mid, phi) < level) == rising) lo = mid;
                    else hi = mid;
                }
                l->visited[q][l->n[q]] = 0;
                l->gamma[q][l->n[q]++] = 0.5L * (lo + hi);
            }
            prev = at;
        }
    }
}

/* Marks the roots on the lines the step from y0 to y1 crossed. */
static void ref_mark(ref_lines *l, const long double y0[5], const long double y1[5])
{
    long double w = 2.0L * REF_PI / REF_LINES;
    long double u0 = (y0[1] + REF_PI) / w - 0.5L, u1 = (y1[1] + REF_PI) / w - 0.5L;
    long double lo = fminl(u0, u1), hi = fmaxl(u0, u1);
    for (long double u = ceill(lo); u <= hi; u += 1.0L) {
        long double f = (u - u0) / (u1 - u0), gamma = y0[0] + f * (y1[0] - y0[0]);
        int q = (int)(u - REF_LINES * floorl(u / REF_LINES));
        for (int k = 0; k < l->n[q]; ++k)
            if (fabsl(l->gamma[q][k] - gamma) < 1e-3L) l->visited[q][k] = 1;
    }
}

/* One step of h, to 1e-12 in (gamma, phi) and 1e-15 in P by step doubling: returns the
 * step taken and the one to try next in *h. */
static long double ref_step(const beam *b, const double sigma_a[3], long double sign,
                            long double *h, const long double y[5], long double next[5])
{
    for (;;) {
        long double full[5], half[5], err = 0.0L;
        for (int q = 0; q < 5; ++q) full[q] = half[q] = y[q];
        ref_rk4(b, sigma_a, sign, *h, full);
        ref_rk4(b, sigma_a, sign, 0.5L * *h, half);
        ref_rk4(b, sigma_a, sign, 0.5L * *h, half);
        for (int q = 0; q < 5; ++q)
            err = fmaxl(err, fabsl(half[q] - full[q]) / (q < 2 ? 1e-12L : 1e-15L));
        if (err <= 1.0L || *h < 1e-9L) {
            long double taken = *h;
            for (int q = 0; q < 5; ++q) next[q] = half[q] + (half[q] - full[q]) / 15.0L;
            *h *= err > 0.0L ? fminl(2.0L, 0.9L * powl(err, -0.2L)) : 2.0L;
            if (*h > 2e-3L) *h = 2e-3L; /* ref_mark interpolates over it */
            return taken;
        }
        *h *= 0.5L;
    }
}

/* Follows the curve from (gamma0, phi0) in the direction sign to an edge of the strip,
 * or back to it on a closed curve (returns 1); adds its P to out. */
static int ref_follow(const beam *b, const double sigma_a[3], ref_lines *l, long double sign,
                      long double gamma0, long double phi0, long double out[3])
{
    long double y[5] = {gamma0, phi0, 0.0L, 0.0L, 0.0L}, h = 1e-3L, travelled = 0.0L;
    int closed = 0;
    for (long step = 0; step < 10000000; ++step) {
        long double next[5];
        travelled += ref_step(b, sigma_a, sign, &h, y, next);
        int target = -1; /* 0: gamma's edge, 1: back at the start */
        if (fabsl(next[0]) >= 0.5L * REF_PI) target = 0;
        else if (travelled > 0.01L && (y[1] - phi0) * (next[1] - phi0) <= 0.0L &&
                 fabsl(next[0] - gamma0) < 1e-2L)
            target = 1;
        if (target < 0) {
            ref_mark(l, y, next);
            for (int q = 0; q < 5; ++q) y[q] = next[q];
            continue;
        }
        /* the last step: to the edge or the start, by steps sized from the rate */
        long double prev[5];
        for (int q = 0; q < 5; ++q) prev[q] = y[q];
        for (int it = 0; it < 8; ++it) {
            long double rate[5];
            ref_curve_rate(b, sigma_a, sign, y, rate);
            long double goal = target ? phi0 : next[0] > 0.0L ? 0.5L * REF_PI : -0.5L * REF_PI;
            long double hs = (goal - y[target]) / rate[target];
            if (fabsl(hs) < 1e-17L) break;
            ref_rk4(b, sigma_a, sign, hs, y);
        }
        ref_mark(l, prev, y);
        closed = target;
        break;
    }
    for (int c = 0; c < 3; ++c) out[c] += y[2 + c];
    return closed;
}

/* P over every curve: each unvisited root on the lines is followed both ways (one way
 * on a closed curve). */
static void ref_bare_power_curves(const beam *b, const double sigma_a[3], long double out[3])
{
    static ref_lines l;
    ref_lines_find(b, &l);
    out[0] = out[1] = out[2] = 0.0L;
    for (int q = 0; q < REF_LINES; ++q)
        for (int k = 0; k < l.n[q]; ++k) {
            if (l.visited[q][k]) continue;
            l.visited[q][k] = 1;
            if (!ref_follow(b, sigma_a, &l, 1.0L, l.gamma[q][k], ref_line_phi(q), out))
                ref_follow(b, sigma_a, &l, -1.0L, l.gamma[q][k], ref_line_phi(q), out);
        }
}

static double worst;

/* The table's node (i, j) of m against P along the curves, and the h integral against
 * the curves where it applies (two independent references, within 1e-9); closed: the
 * curves include a closed one between the h integral's steps of phi, which it misses. */
static void check_node(const marschner_model_t *m, double a, int i, int j, int closed)
{
    beam b = {m->params.eta, a, REF_PI / 2 * i / (ELLIPSE_RESIDUAL_THETA_NODES - 1),
              REF_PI / 2 * j / (ELLIPSE_RESIDUAL_PHI_NODES - 1)};
    long double over_h[3], want[3];
    int unique = ref_bare_power(&b, m->sigma_a, over_h);
    ref_bare_power_curves(&b, m->sigma_a, want);
    printf("a %.2f theta %4.1f pi_r %4.1f deg (%s):", a, 90.0 * i / 18, 90.0 * j / 18,
           unique ? "h integral" : "folds");
    for (int c = 0; c < 3; ++c) {
        double got = m->residual_ellipse.model_trt[i][j][c];
        double err = fabs(got - (double)want[c]) / (double)want[c];
        if (err > worst) worst = err;
        printf("  %.12Lg %.1e", want[c], err);
        CHECK(err < 1e-7, "a = %g node (%d, %d) channel %d: %.15g against %.15Lg", a, i, j, c,
              got, want[c]);
        if (unique) {
            long double apart = fabsl(over_h[c] - want[c]) / want[c];
            printf(" (h %.0e)", (double)apart);
            CHECK(closed ? apart > 1e-2L : apart < 1e-9L,
                  "a = %g node (%d, %d) channel %d: h integral %.15Lg, curves %.15Lg", a, i, j, c,
                  over_h[c], want[c]);
        }
    }
    printf("\n");
}

int main(void)
{
    /* nodes over h (a >= 0.84) and over phi (a < 0.835): the h integral sees no fold at
     * a = 0.71 node (11, 2) but the curves find a closed one, 12 % of the power */
    static const struct {
        double a;
        int i, j, closed;
    } nodes[] = {
        {0.95, 8, 2, 0}, {0.95, 12, 6, 0}, {0.9, 8, 13, 0}, {0.9, 0, 15, 0}, {0.85, 4, 12, 0},
        {0.85, 10, 16, 0}, {0.84, 3, 12, 0}, {0.84, 0, 11, 0}, {0.84, 2, 11, 0},
        {0.84, 5, 12, 0}, {0.83, 0, 4, 0}, {0.8, 7, 10, 0}, {0.76, 13, 14, 0},
        {0.71, 0, 16, 0}, {0.71, 3, 15, 0}, {0.71, 11, 2, 1},
    };
    marschner_model_t *m = NULL;
    double made_a = 0.0;
    for (size_t k = 0; k < sizeof nodes / sizeof *nodes; ++k) {
        if (!m || made_a != nodes[k].a) {
            marschner_model_destroy(m);
            m = NULL;
            marschner_params_t p;
            MARSCHNER_PARAMS_INIT(&p);
            p.eccentricity = made_a = nodes[k].a;
            marschner_result_t made = marschner_model_create(&p, &m);
            CHECK(made == MARSCHNER_SUCCESS, "a = %g: model", made_a);
            if (made != MARSCHNER_SUCCESS) continue;
        }
        check_node(m, nodes[k].a, nodes[k].i, nodes[k].j, nodes[k].closed);
    }
    marschner_model_destroy(m);
    printf("worst relative error %.1e\n", worst);
    return check_finish("test_trt_power");
}

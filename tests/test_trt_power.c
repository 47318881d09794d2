/* The cubic ellipse's TRT power table (eval.c, eval_trt_power_init: what the cubic's
 * bare TRT lobe carries at each beam, to which the model scales it) against an
 * independent long-double computation of the same integral at nodes where the map
 * does not fold:
 *     P = (1/2) int A(2, h) / |dG/dphi| dh,  G(phi) = phi - O(gamma; eta*(pi_r + phi/2)),
 * the exit azimuth phi of each gamma found by scanning G for its one crossing of a
 * multiple of 2 pi and bisecting, dG/dphi by a central difference, A from
 * reference.h, eta*(phi_h) and the cubic map O written from docs/model.md, Gauss-
 * Legendre on 64 panels of 32 nodes in gamma. Each channel within 1e-6 relative. The
 * nodes include those where the table was wrong before 1.4: at a = 0.84, theta 15
 * deg, pi_r 60 deg the exit azimuth's Newton iteration settled on no root and gave
 * the power 18 to 26 % high (by channel); at theta 0, pi_r 55 deg its 16 panels
 * missed the peaks of 1 / (dG/dphi) by 0.8 %. */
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

/* eta*(phi_h) = 1 + (eta - 1)((2 a^2 - 1) + 2 cos^2(phi_h) (a^-2 - a^2)), phi_h =
 * pi_r + phi/2 (docs/model.md, "Elliptical fibers"), then the cubic's
 * O(gamma) = (12 c / pi - 2) gamma - 16 c / pi^3 gamma^3, c = asin(1 / eta'). */
static long double ref_g(const beam *b, long double gamma, long double phi)
{
    long double ch = cosl(b->pi_r + 0.5L * phi), a2 = b->a * b->a;
    long double star = 1.0L + (b->eta - 1.0L) * ((2.0L * a2 - 1.0L) +
                                                  2.0L * ch * ch * (1.0L / a2 - a2));
    long double c = asinl(1.0L / ref_eta_prime(star, b->theta));
    long double o = (12.0L * c / REF_PI - 2.0L) * gamma -
                    16.0L * c / (REF_PI * REF_PI * REF_PI) * gamma * gamma * gamma;
    return phi - o;
}

/* The exit azimuth of gamma and dG/dphi there; returns the crossings' count. */
static int ref_exit(const beam *b, long double gamma, long double *slope)
{
    enum { STEPS = 128 };
    int crossings = 0;
    long double lo = 0.0L, hi = 0.0L, level = 0.0L, prev = 0.0L;
    for (int q = 0; q <= STEPS; ++q) {
        long double phi = -REF_PI + 2.0L * REF_PI * q / STEPS;
        long double at = floorl(ref_g(b, gamma, phi) / (2.0L * REF_PI));
        if (q > 0 && at != prev) {
            crossings += (int)fabsl(at - prev);
            lo = phi - 2.0L * REF_PI / STEPS, hi = phi, level = at > prev ? at : prev;
        }
        prev = at;
    }
    if (crossings != 1) return crossings;
    for (int it = 0; it < 80; ++it) {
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
    out[0] = out[1] = out[2] = 0.0L;
    for (int k = 0; k < panels; ++k)
        for (int j = 0; j < gl.n; ++j) {
            long double half = 0.5L * REF_PI / panels;
            long double gamma = -0.5L * REF_PI + (2 * k + 1) * half + half * gl.x[j], slope;
            if (ref_exit(b, gamma, &slope) != 1) return 0;
            long double w = 0.5L * half * gl.w[j] * cosl(gamma) / fabsl(slope);
            for (int c = 0; c < 3; ++c)
                out[c] += w * ref_attenuation(2, b->eta, b->theta, sigma_a[c], sinl(gamma));
        }
    return 1;
}

static double worst;

static void check_node(double a, int i, int j)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eccentricity = a;
    marschner_model_t *m = NULL;
    marschner_result_t made = marschner_model_create(&p, &m);
    CHECK(made == MARSCHNER_SUCCESS, "a = %g: model", a);
    if (made != MARSCHNER_SUCCESS) return;
    beam b = {p.eta, a, REF_PI / 2 * i / (ELLIPSE_RESIDUAL_THETA_NODES - 1),
              REF_PI / 2 * j / (ELLIPSE_RESIDUAL_PHI_NODES - 1)};
    long double want[3];
    int unique = ref_bare_power(&b, m->sigma_a, want);
    CHECK(unique, "a = %g node (%d, %d): the map folds", a, i, j);
    if (unique) {
        printf("a %.2f theta %4.1f pi_r %4.1f deg:", a, 90.0 * i / 18, 90.0 * j / 18);
        for (int c = 0; c < 3; ++c) {
            double got = m->residual_ellipse.model_trt[i][j][c];
            double err = fabs(got - (double)want[c]) / (double)want[c];
            if (err > worst) worst = err;
            printf("  %.12Lg %.1e", want[c], err);
            CHECK(err < 1e-6, "a = %g node (%d, %d) channel %d: %.15g against %.15Lg", a, i, j, c,
                  got, want[c]);
        }
        printf("\n");
    }
    marschner_model_destroy(m);
}

int main(void)
{
    static const struct {
        double a;
        int i, j;
    } nodes[] = {
        {0.84, 3, 12}, {0.84, 0, 11}, {0.84, 2, 11}, {0.84, 5, 12}, {0.85, 4, 12},
        {0.85, 10, 16}, {0.9, 8, 13}, {0.9, 0, 15}, {0.95, 8, 2}, {0.95, 12, 6},
    };
    for (size_t k = 0; k < sizeof nodes / sizeof *nodes; ++k)
        check_node(nodes[k].a, nodes[k].i, nodes[k].j);
    printf("worst relative error %.1e\n", worst);
    return check_finish("test_trt_power");
}

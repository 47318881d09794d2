/* Integrals over the sphere of directions omega_i for a fixed omega_r: Gauss-Legendre
 * in theta on bands equal in sin theta, adaptive Simpson in phi (whose integrands
 * have the bare TRT lobe's integrable caustic peaks). An independent check of the
 * sampler's densities and weights. */
#ifndef MARSCHNER_TEST_SPHERE_QUADRATURE_H
#define MARSCHNER_TEST_SPHERE_QUADRATURE_H

#include <math.h>

/* f(theta_i, phi_i, context): a density per unit solid angle. */
typedef double (*sphere_function)(double theta, double phi, void *context);

typedef struct sphere_integrand {
    sphere_function f;
    void *context;
    double theta;
} sphere_integrand;

static inline double sphere_simpson(const sphere_integrand *g, double a, double b, double fa,
                             double fm, double fb, double whole, double eps, int depth)
{
    double m = 0.5 * (a + b);
    double flm = g->f(g->theta, 0.5 * (a + m), g->context);
    double frm = g->f(g->theta, 0.5 * (m + b), g->context);
    double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    if (depth <= 0 || fabs(left + right - whole) <= 15.0 * eps)
        return left + right + (left + right - whole) / 15.0;
    return sphere_simpson(g, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1) +
           sphere_simpson(g, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1);
}

/* The integral of f over phi in [a, b] at g->theta, to about eps absolute. */
static inline double sphere_integrate_phi(const sphere_integrand *g, double a, double b, double eps)
{
    double fa = g->f(g->theta, a, g->context), fb = g->f(g->theta, b, g->context);
    double fm = g->f(g->theta, 0.5 * (a + b), g->context);
    return sphere_simpson(g, a, b, fa, fm, fb, (b - a) / 6.0 * (fa + 4.0 * fm + fb), eps, 22);
}

static const double sphere_gl_x[3] = {0.2386191860831969086, 0.6612093864662645136,
                                      0.9324695142031520278};
static const double sphere_gl_w[3] = {0.4679139345726910473, 0.3607615730481386076,
                                      0.1713244923791703450};

/* The 6-point rule's node g (0..5) on [t0, t1] and its weight. */
static inline void sphere_node(double t0, double t1, int g, double *theta, double *weight)
{
    double x = g < 3 ? -sphere_gl_x[g] : sphere_gl_x[g - 3];
    double half = 0.5 * (t1 - t0);
    *theta = fmin(1.5707963267948966, fmax(-1.5707963267948966, 0.5 * (t0 + t1) + half * x));
    *weight = half * sphere_gl_w[g < 3 ? g : g - 3];
}

/* The integral of f over the sphere: bands of equal theta (fine near the axis,
 * where lobes pile up), phi cells. */
static inline double sphere_integrate(sphere_function f, void *context, int bands, int phi_cells,
                               double eps)
{
    const double pi = 3.14159265358979323846;
    sphere_integrand g = {f, context, 0.0};
    double sum = 0.0;
    for (int b = 0; b < bands; ++b) {
        double t0 = pi * ((double)b / bands - 0.5), t1 = pi * ((double)(b + 1) / bands - 0.5);
        for (int k = 0; k < 6; ++k) {
            double w;
            sphere_node(t0, t1, k, &g.theta, &w);
            double row = 0.0;
            for (int c = 0; c < phi_cells; ++c) {
                double p0 = -pi + 2.0 * pi * c / phi_cells;
                row += sphere_integrate_phi(&g, p0, p0 + 2.0 * pi / phi_cells, eps);
            }
            sum += w * cos(g.theta) * row;
        }
    }
    return sum;
}

#endif /* MARSCHNER_TEST_SPHERE_QUADRATURE_H */

/* The exact exit-angle map phi(p, gamma) = 2p asin(sin gamma / eta') - 2 gamma + p pi
 * and its roots: each monotone piece between the caustics is bracketed, then a
 * Newton step that cannot leave its bracket (bisection where it would). */
#include <float.h>
#include <math.h>

#include "exit_angle.h"
#include "numeric.h"

double exit_map_odd(const exit_map *m, double gamma)
{
    if (!m->exact) return (m->a1 + m->a3 * gamma * gamma) * gamma;
    return 2.0 * m->p * asin(sin(gamma) * m->x) - 2.0 * gamma;
}

double exit_map_slope(const exit_map *m, double gamma)
{
    if (!m->exact) return m->a1 + 3.0 * m->a3 * gamma * gamma;
    /* d/dgamma 2p asin(x sin gamma) = 2p x cos gamma / sqrt(1 - x^2 sin^2 gamma). */
    double s = m->x * sin(gamma);
    return 2.0 * m->p * m->x * cos(gamma) / sqrt((1.0 - s) * (1.0 + s)) - 2.0;
}

void exit_exact_init(exit_map *m, const refraction *r, int p)
{
    exit_cubic_init(m, r, p); /* O(pi/2) = 2pc - pi is exact; the rest is set below */
    m->exact = 1;
    double x = m->x;
    /* TRT: dphi/dgamma = 0 at h_c^2 = (4 - eta'^2)/3 = (4x^2 - 1)/(3x^2), for
     * eta' <= 2. TT is monotone for every eta' > 1. */
    m->caustic = p == 2 && x >= 0.5;
    double hc = m->caustic ? sqrt((2.0 * x - 1.0) * (2.0 * x + 1.0) / 3.0) / x : 0.0;
    m->gamma_c = asin(fmin(hc, 1.0));
    m->o_turn = m->caustic ? exit_map_odd(m, m->gamma_c) : 0.0;
    m->phi_c = wrap_angle(m->o_turn);
    /* d2phi/dh2 = 4 x^3 h / (1 - x^2 h^2)^(3/2) - 2 h / (1 - h^2)^(3/2) at h_c. */
    double u = 1.0 - x * x * hc * hc, v = (1.0 - hc) * (1.0 + hc);
    m->curvature = fabs(4.0 * x * x * x * hc / (u * sqrt(u)) - 2.0 * hc / (v * sqrt(v)));
}

/* The root of O(gamma) = target on [lo, hi], where O is monotone and the target
 * lies between O(lo) = olo and O(hi) = ohi. */
static double solve_piece(const exit_map *m, double lo, double hi, double olo, double ohi,
                          double target)
{
    if (olo == ohi) return 0.5 * (lo + hi);
    double a = lo, b = hi, fa = olo - target;
    /* Start from the chord's crossing, then Newton kept inside [a, b]. */
    double g = lo + (hi - lo) * (target - olo) / (ohi - olo);
    for (int iter = 0; iter < 60; ++iter) {
        double f = exit_map_odd(m, g) - target;
        if (f == 0.0) return g;
        if ((f < 0.0) == (fa < 0.0)) {
            a = g;
            fa = f;
        } else {
            b = g;
        }
        double next = g - f / exit_map_slope(m, g);
        if (!(next > a && next < b)) next = 0.5 * (a + b);
        double step = fabs(next - g);
        g = next;
        if (step <= 2.0 * DBL_EPSILON * fmax(fabs(g), 1e-3) || b - a <= 4.0 * DBL_EPSILON)
            break;
    }
    return g;
}

int exit_exact_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS])
{
    /* Monotone pieces: [-pi/2, -gamma_c], [-gamma_c, gamma_c], [gamma_c, pi/2]
     * with a caustic; the whole interval without. */
    double ends[4] = {-MARSCHNER_HALF_PI, -m->gamma_c, m->gamma_c, MARSCHNER_HALF_PI};
    double vals[4] = {-m->o_end, -m->o_turn, m->o_turn, m->o_end};
    int pieces = 3;
    if (!m->caustic) {
        ends[1] = ends[3];
        vals[1] = vals[3];
        pieces = 1;
    }
    double base = wrap_angle(phi - m->p * MARSCHNER_PI);
    int n = 0;
    for (int k = 0; k < pieces; ++k) {
        double lo = ends[k], hi = ends[k + 1], olo = vals[k], ohi = vals[k + 1];
        if (!(hi > lo)) continue; /* gamma_c = 0 at eta' = 2 */
        double vmin = fmin(olo, ohi), vmax = fmax(olo, ohi);
        for (int b = -1; b <= 1; ++b) {
            double target = base + b * MARSCHNER_TWO_PI; /* O = phi - p pi + 2 pi b */
            if (target < vmin || target > vmax || n >= EXIT_MAX_ROOTS) continue;
            roots[n++] = solve_piece(m, lo, hi, olo, ohi, target);
        }
    }
    return n;
}

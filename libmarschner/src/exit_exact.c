/* The exact exit-angle map phi(p, gamma) = 2p asin(sin gamma / eta') - 2 gamma + p pi
 * and its roots: each monotone piece between the caustics is bracketed, then a
 * Newton step that cannot leave its bracket (bisection where it would). */
#include <float.h>
#include <math.h>

#include "exit_angle.h"
#include "numeric.h"

/* cos gamma_t = sqrt((1 - x^2) + x^2 cos^2 gamma), without cancellation. */
static double cos_gamma_t(const exit_map *m, double cos_g)
{
    return cos_gamma_t_terms(m->x, m->one_minus_x2, cos_g);
}

/* O(gamma) for gamma = pi/2 - u >= 0, u in [0, pi/2]: the exact map works in the
 * distance u from the grazing edge, so that cos gamma = sin u keeps its relative
 * accuracy where paths graze (|h| -> 1, and the caustic as eta' -> 1). */
static double odd_from_edge_slope(const exit_map *m, double u, double *slope);

static double odd_from_edge(const exit_map *m, double u)
{
    double slope;
    return odd_from_edge_slope(m, u, &slope);
}

/* O(pi/2 - u) and, in *slope, dO/dgamma there: one sin, cos and sqrt for both. */
static double odd_from_edge_slope(const exit_map *m, double u, double *slope)
{
    double s = cos(u), cg = sin(u), ct = cos_gamma_t(m, cg); /* sin, cos gamma; cos gamma_t */
    double xs = s * m->x;                                   /* sin gamma_t */
    if (m->p == 1) {
        /* 2 (x cos gamma - cos gamma_t) / cos gamma_t, the difference formed exactly */
        *slope = -2.0 * m->one_minus_x2 / (ct * (m->x * cg + ct));
        /* 2 (gamma_t - gamma) = 2 asin(sin(gamma_t - gamma)) with
         * sin(gamma_t - gamma) = -sin gamma (1 - x^2) / (x cos gamma + cos gamma_t):
         * the difference of two nearly equal angles as eta' -> 1, formed directly.
         * Where they differ by more than 30 deg nothing cancels, but asin near +-1
         * would lose accuracy: subtract instead. */
        double d = -s * m->one_minus_x2 / (m->x * cg + ct);
        if (fabs(d) <= 0.5) return 2.0 * asin(d);
    } else {
        *slope = 4.0 * m->x * cg / ct - 2.0;
    }
    /* gamma_t: asin(x sin gamma) amplifies the rounding of its argument near 1, where
     * paths graze with eta' -> 1; atan2(sin, cos) does not, at a higher cost. */
    double gt = xs <= 0.75 ? asin(xs) : atan2(xs, ct);
    return 2.0 * m->p * gt - MARSCHNER_PI + 2.0 * u;
}

double exit_map_odd(const exit_map *m, double gamma)
{
    if (!m->exact) return (m->a1 + m->a3 * gamma * gamma) * gamma;
    double o = odd_from_edge(m, MARSCHNER_HALF_PI - fabs(gamma));
    return gamma < 0.0 ? -o : o;
}

double exit_map_slope(const exit_map *m, double gamma, double cos_gamma)
{
    if (!m->exact) return m->a1 + 3.0 * m->a3 * gamma * gamma;
    return exit_exact_slope(m->p, m->x, m->one_minus_x2, cos_gamma, cos_gamma_t(m, cos_gamma));
}

void exit_exact_init(exit_map *m, const refraction *r, int p)
{
    exit_cubic_init(m, r, p); /* O(pi/2) = 2pc - pi is exact; the rest is set below */
    m->exact = 1;
    double x = m->x;
    /* The end value from the very function the root finder brackets with, so a
     * target is in range exactly when a root is. */
    m->o_end = odd_from_edge(m, 0.0);
    /* TRT: dphi/dgamma = 0 at h_c^2 = (4 - eta'^2)/3 = (4x^2 - 1)/(3x^2), for
     * eta' <= 2. TT is monotone for every eta' > 1. */
    m->caustic = p == 2 && x >= 0.5;
    if (!m->caustic) {
        m->gamma_c = m->o_turn = m->phi_c = m->curvature = 0.0;
        m->cos_gamma_c = 1.0;
        m->u_c = MARSCHNER_HALF_PI;
        return;
    }
    /* cos^2 gamma_c = 1 - h_c^2 = (1 - x^2) / (3 x^2): exact where gamma_c -> pi/2
     * (eta' -> 1), unlike cos(asin(h_c)). */
    double hc = sqrt((2.0 * x - 1.0) * (2.0 * x + 1.0) / 3.0) / x;
    m->cos_gamma_c = sqrt(m->one_minus_x2 / 3.0) / x;
    m->gamma_c = atan2(hc, m->cos_gamma_c);
    m->u_c = atan2(m->cos_gamma_c, hc);
    m->o_turn = odd_from_edge(m, m->u_c);
    m->phi_c = wrap_angle(m->o_turn);
    /* d2phi/dh2 = 4 x^3 h / (1 - x^2 h^2)^(3/2) - 2 h / (1 - h^2)^(3/2) at h_c, where
     * 1 - x^2 h_c^2 = 4 (1 - x^2) / 3 and 1 - h_c^2 = (1 - x^2) / (3 x^2):
     * |d2phi/dh2| = (3 sqrt(27) / 2) x^3 h_c / (1 - x^2)^(3/2). */
    m->curvature = 1.5 * 5.19615242270663188058 * x * x * x * hc /
                   (m->one_minus_x2 * sqrt(m->one_minus_x2));
}

/* The root u in [ulo, uhi] of O(pi/2 - u) = target, where O is monotone on the
 * piece and the target lies between its end values olo and ohi. Newton in u,
 * kept inside the bracket (bisection where a step would leave it). */
static double solve_piece(const exit_map *m, double ulo, double uhi, double olo, double ohi,
                          double target)
{
    if (olo == ohi) return 0.5 * (ulo + uhi);
    double a = ulo, b = uhi, fa = olo - target;
    double u = ulo + (uhi - ulo) * (target - olo) / (ohi - olo); /* the chord's crossing */
    for (int iter = 0; iter < 60; ++iter) {
        double slope;
        double f = odd_from_edge_slope(m, u, &slope) - target;
        if (f == 0.0) return u;
        if ((f < 0.0) == (fa < 0.0)) {
            a = u;
            fa = f;
        } else {
            b = u;
        }
        double next = u + f / slope; /* dO/du = -dO/dgamma */
        int newton = next > a && next < b;
        if (!newton) next = 0.5 * (a + b);
        double step = fabs(next - u);
        u = next;
        /* A Newton step of 1e-9 relative leaves an error of order its square. */
        if ((newton && step <= 1e-9 * u) || b - a <= 2.0 * DBL_EPSILON * a) break;
    }
    return u;
}

int exit_exact_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS],
                     double cos_roots[EXIT_MAX_ROOTS])
{
    /* O is odd, so the roots at gamma < 0 for a target are those at gamma > 0 for
     * its negative. On gamma in [0, pi/2], in u = pi/2 - gamma: one monotone piece
     * u in [0, pi/2] from O(pi/2) to O(0) = 0, or with a caustic two, split at
     * u_c = pi/2 - gamma_c. */
    double ends[3] = {0.0, m->u_c, MARSCHNER_HALF_PI};
    double vals[3] = {m->o_end, m->o_turn, 0.0};
    int pieces = 2;
    if (!m->caustic) {
        ends[1] = ends[2];
        vals[1] = vals[2];
        pieces = 1;
    }
    double base = wrap_angle(phi - m->p * MARSCHNER_PI);
    int n = 0;
    for (int side = 1; side >= -1; side -= 2)
        for (int k = 0; k < pieces; ++k) {
            double ulo = ends[k], uhi = ends[k + 1], olo = vals[k], ohi = vals[k + 1];
            if (!(uhi > ulo)) continue; /* gamma_c = 0 at eta' = 2 */
            double vmin = fmin(olo, ohi), vmax = fmax(olo, ohi);
            for (int b = -1; b <= 1; ++b) {
                double target = side * (base + b * MARSCHNER_TWO_PI); /* O = phi - p pi + 2 pi b */
                if (target < vmin || target > vmax || n >= EXIT_MAX_ROOTS) continue;
                if (side < 0 && target == 0.0 && uhi == MARSCHNER_HALF_PI) continue; /* gamma = 0 once */
                double u = solve_piece(m, ulo, uhi, olo, ohi, target);
                roots[n] = side * (MARSCHNER_HALF_PI - u);
                cos_roots[n++] = sin(u);
            }
        }
    return n;
}

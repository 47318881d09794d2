/* The paper's cubic exit-angle map phi^(p, gamma) = a1 gamma + a3 gamma^3 + p pi,
 * a1 = 6pc/pi - 2, a3 = -8pc/pi^3, and its roots in closed form. */
#include <math.h>

#include "cubic.h"
#include "exit_angle.h"
#include "exit_cubic_edge.h"
#include "numeric.h"

void exit_cubic_init(exit_map *m, const refraction *r, int p)
{
    double x = r->inv_eta_prime;
    m->p = p;
    m->exact = 0;
    m->x = x;
    m->one_minus_x2 = r->one_minus_x2;
    m->c = r->c;
    /* a1 = (6p/pi)(c - c0) with c0 = pi/(3p), where a1 changes sign. Written as
     * asin(sin(c - c0)) = asin((x^2 - y^2) / (x cos c0 + y cos c)), y = sin c0, so
     * a1 keeps its relative accuracy where it vanishes (eta' = 2 for TRT). */
    double d = p == 2 ? r->c_minus_pi6
                      : asin((x - 0.86602540378443864676) * (x + 0.86602540378443864676) /
                             (0.5 * x + 0.86602540378443864676 * r->cos_c));
    m->a1 = 6.0 * p / MARSCHNER_PI * d;
    m->a3 = -8.0 * p * r->c / (MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI);
    m->o_end = 2.0 * p * r->c - MARSCHNER_PI; /* O(pi/2) = 3pc - pi - pc */
    /* Caustics where dphi/dgamma = a1 + 3 a3 gamma^2 = 0, for a1 >= 0 (only TRT:
     * TT's a1 < 0 for eta' > 2/sqrt(3)). gamma_c^2 = (pi^2/4)(1 - pi/(6c)). */
    m->caustic = p == 2 && m->a1 >= 0.0;
    m->gamma_c = m->caustic ? sqrt(-m->a1 / (3.0 * m->a3)) : 0.0;
    m->o_turn = 2.0 / 3.0 * m->a1 * m->gamma_c; /* O(gamma_c) = gamma_c (a1 - a1/3) */
    m->phi_c = wrap_angle(m->o_turn);
    /* d2phi/dh2 = (d2phi/dgamma2) / cos^2 gamma where dphi/dgamma = 0. */
    double cg = cos(m->gamma_c); /* gamma_c <= (pi/2) sqrt(2/3): no cancellation */
    m->cos_gamma_c = cg;
    m->u_c = MARSCHNER_HALF_PI - m->gamma_c;
    m->curvature = 6.0 * fabs(m->a3) * m->gamma_c / (cg * cg);
}

int exit_cubic_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS],
                     double cos_roots[EXIT_MAX_ROOTS])
{
    /* O spans [-O_max, O_max] on [-pi/2, pi/2]: O_max is |O(pi/2)| or the
     * turning value O(gamma_c), whichever is larger. */
    double o_max = fmax(fabs(m->o_end), m->o_turn);
    double base = wrap_angle(phi - m->p * MARSCHNER_PI);
    int n = 0;
    for (int k = -1; k <= 1; ++k) {
        double target = base + k * MARSCHNER_TWO_PI; /* O(gamma) = phi - p pi + 2 pi k */
        if (fabs(target) > o_max) continue;
        double x[3];
        int count = cubic_solve_depressed(m->a3, m->a1, -target, x);
        for (int j = 0; j < count; ++j)
            if (fabs(x[j]) <= MARSCHNER_HALF_PI && n < EXIT_MAX_ROOTS) {
                cos_roots[n] = exit_cubic_root_cos(m->p, m->c, m->a1, m->a3, phi, target, x[j]);
                roots[n++] = x[j];
            }
    }
    return n;
}

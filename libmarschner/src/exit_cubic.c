/* The paper's cubic exit-angle map phi^(p, gamma) = a1 gamma + a3 gamma^3 + p pi
 * (exit_cubic_map.h) and its roots in closed form. */
#include <math.h>

#include "cubic.h"
#include "exit_angle.h"
#include "exit_cubic_edge.h"
#include "exit_cubic_map.h"
#include "numeric.h"

void exit_cubic_init(exit_map *m, const refraction *r, int p)
{
    double x = r->inv_eta_prime;
    m->p = p;
    m->exact = 0;
    m->x = x;
    m->one_minus_x2 = r->one_minus_x2;
    m->c = r->c;
    exit_cubic_terms(p, x, r->cos_c, r->c, r->c_minus_pi6, &m->a1, &m->a3, &m->o_end);
    m->caustic = p == 2 && m->a1 >= 0.0;
    exit_cubic_caustic(m->a1, m->a3, m->caustic, &m->gamma_c, &m->o_turn, &m->cos_gamma_c,
                       &m->curvature);
    m->phi_c = wrap_angle(m->o_turn);
    m->u_c = MARSCHNER_HALF_PI - m->gamma_c;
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

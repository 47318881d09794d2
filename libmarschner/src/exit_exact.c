/* The exact exit-angle map phi(p, gamma) = 2p asin(sin gamma / eta') - 2 gamma + p pi
 * and its roots: each monotone piece between the caustics is bracketed, then the
 * safeguarded Newton iteration of exit_exact_map.h, which the kernel runs too. */
#include <math.h>

#include "exit_angle.h"
#include "exit_cubic_map.h"
#include "exit_exact_map.h"
#include "numeric.h"

/* cos gamma_t = sqrt((1 - x^2) + x^2 cos^2 gamma), without cancellation. */
static double cos_gamma_t(const exit_map *m, double cos_g)
{
    return cos_gamma_t_terms(m->x, m->one_minus_x2, cos_g);
}

/* O(pi/2 - u), u the distance from the grazing edge (exit_exact_map.h). */
static double odd_from_edge(const exit_map *m, double u)
{
    double slope;
    return exit_exact_odd(m->p, m->x, m->one_minus_x2, u, &slope);
}

double exit_map_odd(const exit_map *m, double gamma)
{
    if (!m->exact) return exit_cubic_odd(m->a1, m->a3, gamma);
    double o = odd_from_edge(m, MARSCHNER_HALF_PI - fabs(gamma));
    return gamma < 0.0 ? -o : o;
}

double exit_map_slope(const exit_map *m, double gamma, double cos_gamma)
{
    if (!m->exact) return exit_cubic_slope(m->a1, m->a3, gamma);
    return exit_exact_slope(m->p, m->x, m->one_minus_x2, cos_gamma, cos_gamma_t(m, cos_gamma));
}

void exit_exact_init(exit_map *m, const refraction *r, int p)
{
    exit_cubic_init(m, r, p); /* O(pi/2) = 2pc - pi is exact; the rest is set below */
    m->exact = 1;
    double x = m->x;
    /* The end value from the very function the root finder brackets with, so a
     * target is in range exactly when a root is; and dO/dgamma there, for a start. */
    m->o_end = exit_exact_odd(p, x, m->one_minus_x2, 0.0, &m->end_slope);
    /* TRT: dphi/dgamma = 0 at h_c (exit_exact_caustic), for eta' <= 2. TT is monotone
     * for every eta' > 1. */
    m->caustic = p == 2 && x >= 0.5;
    if (!m->caustic) {
        m->gamma_c = m->o_turn = m->phi_c = m->curvature = 0.0;
        m->cos_gamma_c = 1.0;
        m->u_c = MARSCHNER_HALF_PI;
        return;
    }
    double hc;
    exit_exact_caustic(x, m->one_minus_x2, &hc, &m->cos_gamma_c, &m->u_c, &m->curvature);
    m->gamma_c = atan2(hc, m->cos_gamma_c);
    m->o_turn = odd_from_edge(m, m->u_c);
    m->phi_c = wrap_angle(m->o_turn);
}

/* The root u in [ulo, uhi] of O(pi/2 - u) = target, from the start `guess`
 * (exact_root_start: outside the bracket, the chord's), by the lanes' iteration
 * (exact_root_step), so that a root takes the same steps on either path. */
static double solve_piece(const exit_map *m, double ulo, double uhi, double olo, double ohi,
                          double target, double guess)
{
    double u, a, b, fa, done;
    exact_root_start(ulo, uhi, olo, ohi, target, 1.0, guess, &u, &a, &b, &fa, &done);
    for (int iter = 0; iter < 60 && done == 0.0; ++iter)
        exact_root_step(m->p, m->x, m->one_minus_x2, target, &u, &a, &b, &fa, &done);
    return u;
}

/* Adds the root of piece [ulo, uhi] (O from olo to ohi) for target, if the target is
 * in its range, as gamma = side (pi/2 - u). */
static void add_root(const exit_map *m, double ulo, double uhi, double olo, double ohi,
                     double target, double guess, double side, double roots[EXIT_MAX_ROOTS],
                     double cos_roots[EXIT_MAX_ROOTS], int *n)
{
    if (!(uhi > ulo) || target < fmin(olo, ohi) || target > fmax(olo, ohi) ||
        *n >= EXIT_MAX_ROOTS)
        return;
    double u = solve_piece(m, ulo, uhi, olo, ohi, target, guess);
    roots[*n] = side * (MARSCHNER_HALF_PI - u);
    cos_roots[(*n)++] = vm_sin(u);
}

int exit_exact_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS],
                     double cos_roots[EXIT_MAX_ROOTS])
{
    /* O is odd, so the roots at gamma < 0 for a target are those at gamma > 0 for
     * its negative. On gamma in [0, pi/2], in u = pi/2 - gamma: one monotone piece
     * u in [0, pi/2] from O(pi/2) to O(0) = 0, or with a caustic two, split at
     * u_c = pi/2 - gamma_c. O = phi - p pi (mod 2 pi): the roots of the targets
     * +-|base| first, in the lanes' order and from their starts (exact_kernel.c's
     * slots B, A, C), then those of the targets a turn away (O beyond a half turn,
     * eta' near 1), which the lanes leave to this path. */
    double base = wrap_angle(phi - m->p * MARSCHNER_PI), abase = fabs(base);
    double side = base < 0.0 ? -1.0 : 1.0; /* gamma's sign where O = +|base| */
    const double h = MARSCHNER_HALF_PI, u_c = m->u_c, o_end = m->o_end, o_turn = m->o_turn;
    int n = 0;
    if (m->caustic) {
        add_root(m, 0.0, u_c, o_end, o_turn, abase,
                 exact_caustic_start(u_c, 0.0, o_turn, o_end, abase), side, roots, cos_roots, &n);
        add_root(m, u_c, h, o_turn, 0.0, abase, exact_caustic_start(u_c, h, o_turn, 0.0, abase),
                 side, roots, cos_roots, &n);
        /* gamma = 0 counts once: with the piece ending at pi/2 (eta' = 2, gamma_c = 0)
         * the first holds it */
        if (!(abase == 0.0 && u_c == h))
            add_root(m, 0.0, u_c, o_end, o_turn, -abase,
                     exact_caustic_start(u_c, 0.0, o_turn, o_end, -abase), -side, roots,
                     cos_roots, &n);
    } else {
        /* dO/du at the edge (u = 0: -dO/dgamma) and at gamma = 0 */
        double k1 = exit_exact_centre_slope(m->p, m->x, m->one_minus_x2);
        add_root(m, 0.0, h, o_end, 0.0, -abase,
                 exact_inverse_hermite(0.0, h, o_end, 0.0, -m->end_slope, k1, -abase), -side,
                 roots, cos_roots, &n);
    }
    double ends[3] = {0.0, u_c, h};
    double vals[3] = {o_end, o_turn, 0.0};
    int pieces = 2;
    if (!m->caustic) {
        ends[1] = ends[2];
        vals[1] = vals[2];
        pieces = 1;
    }
    for (int turn = -1; turn <= 1; turn += 2)
        for (int sign = 1; sign >= -1; sign -= 2)
            for (int k = 0; k < pieces; ++k) {
                double target = sign * (base + turn * MARSCHNER_TWO_PI);
                add_root(m, ends[k], ends[k + 1], vals[k], vals[k + 1], target, -1.0, sign,
                         roots, cos_roots, &n);
            }
    return n;
}

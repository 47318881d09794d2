/* The exit-angle map phi(p, gamma_i) of a path through the fiber's cross section
 * and its inverse: which offsets gamma_i leave towards a given phi. Two forms,
 * the paper's cubic (exit_cubic.c) and exact Snell (exit_exact.c), behind one
 * struct so that N_p and the glints (azimuthal.c) use the same map for roots,
 * slopes and caustics. Internal. */
#ifndef MARSCHNER_EXIT_ANGLE_H
#define MARSCHNER_EXIT_ANGLE_H

#include "attenuation.h"

/* At most 6 roots: two branches phi + 2 pi k, three monotone pieces each. */
#define EXIT_MAX_ROOTS 6

typedef struct exit_map {
    int p;             /* 1 or 2; p = 0 is exact and needs no map */
    int exact;         /* 0: the cubic; 1: exact Snell */
    double x;          /* 1/eta' */
    double one_minus_x2; /* 1 - x^2, without cancellation (attenuation.h) */
    double c;          /* asin(1/eta') */
    double a1, a3;     /* the cubic: O(gamma) = a1 gamma + a3 gamma^3 */
    int caustic;       /* p = 2 and eta' <= 2: dphi/dgamma vanishes at +-gamma_c */
    double gamma_c;    /* >= 0 */
    double cos_gamma_c; /* cos gamma_c, formed without cancellation */
    double u_c;        /* pi/2 - gamma_c, formed without cancellation (exact map) */
    double phi_c;      /* O(gamma_c) wrapped to (-pi, pi] */
    double curvature;  /* |d2phi/dh2| at h_c = sin gamma_c */
    double o_end;      /* O(pi/2) */
    double end_slope;  /* dO/dgamma at pi/2 (the exact map; unset for the cubic) */
    double o_turn;     /* O(gamma_c), 0 without a caustic */
} exit_map;

/* Sets up the map of path p for one refraction (one eta' and theta_d). */
void exit_map_init(exit_map *m, const refraction *r, int p, int exact);

/* Every gamma_i in [-pi/2, pi/2] with phi(p, gamma_i) = phi (mod 2 pi), phi in
 * (-pi, pi], and its cosine (the exact map forms it from the distance to the
 * grazing edge, where cos(gamma_i) of a rounded gamma_i would lose it). Returns the
 * count. */
int exit_map_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS],
                   double cos_roots[EXIT_MAX_ROOTS]);

/* dphi/dgamma_i at gamma (whose cosine is cos_gamma). */
double exit_map_slope(const exit_map *m, double gamma, double cos_gamma);

/* The exact map's dphi/dgamma = 2 - 2p d(gamma_t)/dgamma with d(gamma_t)/dgamma =
 * x cos gamma / cos gamma_t (x = 1/eta', ct = cos gamma_t); for TT the difference
 * 2 (x cos gamma - cos gamma_t) / cos gamma_t written exactly. One form for the
 * scalar path and the lanes (simd/exact_kernel.c). */
VM_INLINE double exit_exact_slope(int p, double x, double one_minus_x2, double cos_gamma,
                                  double ct)
{
    if (p == 1) return -2.0 * one_minus_x2 / (ct * (x * cos_gamma + ct));
    return 4.0 * x * cos_gamma / ct - 2.0;
}

/* The odd part O(gamma) = phi(p, gamma) - p pi. */
double exit_map_odd(const exit_map *m, double gamma);

/* The cubic's pieces, shared with the exact map as its coefficients. */
void exit_cubic_init(exit_map *m, const refraction *r, int p);
int exit_cubic_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS],
                     double cos_roots[EXIT_MAX_ROOTS]);
void exit_exact_init(exit_map *m, const refraction *r, int p);
int exit_exact_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS],
                     double cos_roots[EXIT_MAX_ROOTS]);

#endif /* MARSCHNER_EXIT_ANGLE_H */

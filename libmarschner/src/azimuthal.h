/* The azimuthal scattering functions N_p (Marschner 2003, section 4.2-4.3, with
 * MODEL.md's corrections): exit angles from the paper's cubic phi^(p, gamma_i),
 * their closed-form roots, and the TRT glint replacement. Internal. */
#ifndef MARSCHNER_AZIMUTHAL_H
#define MARSCHNER_AZIMUTHAL_H

#include "attenuation.h"

/* The glint parameters, precomputed per model. */
typedef struct glint_params {
    double scale;        /* k_G */
    double width;        /* w_c */
    double inv_two_var;  /* 1 / (2 w_c^2) */
    double norm;         /* g(w_c; 0) = 1 / (w_c sqrt(2 pi)) */
    double fade;         /* d_eta' */
    double limit;        /* dh_M */
} glint_params;

void glint_params_init(glint_params *g, double scale, double width, double fade,
                       double limit);

/* The paper's cubic phi^(p, gamma) = a1 gamma + a3 gamma^3 + p pi for one p >= 1,
 * with a1 = 6pc/pi - 2, a3 = -8pc/pi^3, c = asin(1/eta'). */
typedef struct phi_cubic {
    double c;
    double a1;
    double a3;
} phi_cubic;

void phi_cubic_init(phi_cubic *q, const refraction *r, int p);

/* N_R(phi): exact, gamma_i = -phi/2. phi in (-pi, pi]. */
double azimuthal_r(const refraction *r, double phi);

/* N_TT(phi) per channel. phi in (-pi, pi]. */
void azimuthal_tt(const refraction *r, double phi, const double sigma_a[3], double out[3]);

/* N_TRT(phi) per channel with the caustic replaced by glints. phi in (-pi, pi]. */
void azimuthal_trt(const refraction *r, double phi, const double sigma_a[3],
                   const glint_params *g, double out[3]);

/* The paper's cubic roots for exit angle phi: every gamma_i in [-pi/2, pi/2]
 * with phi^(p, gamma_i) = phi (mod 2 pi). Returns the count (at most 6). Exposed
 * for tests. */
int phi_cubic_roots(const phi_cubic *q, int p, double phi, double roots[6]);

#endif /* MARSCHNER_AZIMUTHAL_H */

/* N_p of an elliptical fiber (a < 1) in exact mode, in quad precision, for tests
 * and the benchmark only: the exact 2D trace of the ellipse written from
 * docs/model.md, independently of libmarschner/src/exit_ellipse.c (vectors and
 * ray-ellipse intersections, roots bracketed on a grid and refined by the
 * Illinois method, slopes by differences). */
#ifndef MARSCHNER_ELLIPSE_QUAD_H
#define MARSCHNER_ELLIPSE_QUAD_H

#include <quadmath.h>

#include <marschner/params.h>

/* N_p(phi) per channel for lobe p (0 R, 1 TT, 2 TRT) of params' fiber lit from
 * phi_i, refracted at theta_n (theta_d, or theta_i with d'Eon's lobe). TRT takes
 * the glint rule of docs/model.md (glint_mode SCALE) when GLINTS is in
 * params->features and glint_scale > 0: each caustic of the map at full strength,
 * or with none two coincident lobes at its flattest point, faded. */
void quad_ellipse_azimuthal(const marschner_params_t *params, int p, __float128 theta_n,
                            __float128 phi_i, __float128 phi, __float128 out[3]);

#endif /* MARSCHNER_ELLIPSE_QUAD_H */

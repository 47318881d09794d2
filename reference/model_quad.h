/* A quad-precision (__float128) evaluation of the same model as the library, for
 * tests and the benchmark only: the yardstick of every error figure. Written from
 * the model's definitions (docs/model.md) in their plain forms, with roots found by
 * bisection-safeguarded Newton on each monotone piece, not by the library's closed
 * forms; the 3D Fresnel at the true incidence angle stands in for the 2D form.
 * Exact mode on an elliptical fiber (a < 1, ECCENTRICITY on) traces the ellipse
 * (ellipse_quad.h); the cubic keeps the paper's eta*(phi_h) for TRT's exit angles,
 * and takes one factor from the library: its TRT power scale, the library's table of
 * the traced ellipse (power.h), which test_ellipse_energy holds against the
 * ray-traced fiber. Not thread-safe (it keeps a model of the last fiber). */
#ifndef MARSCHNER_MODEL_QUAD_H
#define MARSCHNER_MODEL_QUAD_H

#include <quadmath.h>

#include <marschner/params.h>

/* S per lobe and channel, lobes[3 * p + c], at the given angles (radians, in
 * quad precision so that derivatives can be taken by differences). `exact`
 * selects exact Snell instead of the paper's cubic. Uses only the Marschner
 * fields of *params, longitudinal among them (a full-size struct). */
void quad_eval(const marschner_params_t *params, int exact, __float128 theta_i,
               __float128 phi_i, __float128 theta_r, __float128 phi_r, __float128 lobes[9]);

/* The relative condition number of S's channel-0 total with respect to the
 * rounding of theta_h, theta_d (each to eps (|theta_i| + |theta_r|) / 2) and phi
 * (to eps pi): (|dS/dtheta_h| + |dS/dtheta_d|)(|theta_i| + |theta_r|)/2 +
 * |dS/dphi| pi, over S, plus 1 for S's own rounding. Central differences in quad. */
double quad_condition(const marschner_params_t *params, int exact, double theta_i,
                      double phi_i, double theta_r, double phi_r);

#endif /* MARSCHNER_MODEL_QUAD_H */

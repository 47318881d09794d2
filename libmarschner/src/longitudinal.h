/* The longitudinal scattering function M_p: the Gaussian of Marschner 2003
 * (section 4.4) or the energy-conserving lobe of d'Eon et al. 2011. Internal. */
#ifndef MARSCHNER_LONGITUDINAL_H
#define MARSCHNER_LONGITUDINAL_H

#include <math.h>

/* One lobe's M_p, precomputed per model. */
typedef struct longitudinal_lobe {
    double alpha;            /* shift, radians */
    double norm;             /* Gaussian: 1 / (beta sqrt(2 pi)) */
    double neg_half_inv_var; /* Gaussian: -1 / (2 beta^2) */
    int deon;                /* d'Eon's lobe instead of the Gaussian */
    double two_alpha;        /* d'Eon: theta_i' = theta_i - 2 alpha */
    double inv_v;            /* d'Eon: 1 / v, v = (2 beta)^2, the variance in theta_r */
    double deon_norm;        /* d'Eon: 1 / (v (1 - exp(-2 / v))) */
} longitudinal_lobe;

/* deon selects d'Eon's lobe (MARSCHNER_LONGITUDINAL_DEON). */
void longitudinal_lobe_init(longitudinal_lobe *lobe, double alpha, double beta, int deon);

/* exp(-x) I0(x) for x >= 0, I0 the modified Bessel function of order 0: within
 * 3e-16 relative (tests/test_longitudinal.c). */
double longitudinal_i0e(double x);

/* d'Eon's M_p(theta_i, theta_r), cos_r = cos theta_r:
 * csch(1/v) / (2v) exp(-sin ti' sin tr / v) I0(cos ti' cos tr / v), ti' = ti - 2 alpha,
 * written as exp(-2 sin^2(theta_h - alpha) / v) i0e(cos ti' cos tr / v) / (v (1 - e^{-2/v}))
 * (where cos ti' < 0, I0 is even and the exponent is -2 cos^2(theta_d + alpha) / v),
 * so that nothing overflows or cancels for v from 4e-16 to 4 pi^2. The integral of
 * M_p cos theta_r over theta_r in [-pi/2, pi/2] is 1 for every theta_i'. */
double longitudinal_deon(const longitudinal_lobe *lobe, double theta_i, double theta_r,
                         double cos_r);

/* What every lobe's factor needs of the directions, computed once per item. */
typedef struct longitudinal_geometry {
    double theta_i, theta_r;
    double theta_h;   /* (theta_i + theta_r) / 2 */
    double inv_cos2;  /* 1 / cos^2 theta_d: the Gaussian's */
    double cos_r;     /* cos theta_r: d'Eon's (unset for the Gaussian) */
} longitudinal_geometry;

/* cos_td = cos theta_d > 0; deon asks for cos theta_r too. */
static inline void longitudinal_geometry_init(longitudinal_geometry *g, int deon,
                                              double theta_i, double theta_r, double cos_td)
{
    g->theta_i = theta_i;
    g->theta_r = theta_r;
    g->theta_h = 0.5 * (theta_i + theta_r);
    g->inv_cos2 = 1.0 / (cos_td * cos_td);
    /* |theta_r| <= fl(pi/2) < pi/2, so cos theta_r >= 6e-17 > 0. */
    g->cos_r = deon ? cos(theta_r) : 0.0;
}

/* M_p(theta_h) = g(beta_p; theta_h - alpha_p). */
static inline double longitudinal_eval(const longitudinal_lobe *lobe, double theta_h)
{
    double x = theta_h - lobe->alpha;
    return lobe->norm * exp(lobe->neg_half_inv_var * x * x);
}

/* The factor of N_p in S for this lobe: M_p(theta_h) / cos^2 theta_d for the
 * Gaussian, 2 M_p(theta_i, theta_r) / cos theta_r for d'Eon's (so that the
 * furnace, the integral of S/2 cos theta_r d omega_r, is each lobe's power). */
static inline double longitudinal_factor(const longitudinal_lobe *lobe,
                                         const longitudinal_geometry *g)
{
    if (lobe->deon)
        return 2.0 * longitudinal_deon(lobe, g->theta_i, g->theta_r, g->cos_r) / g->cos_r;
    return longitudinal_eval(lobe, g->theta_h) * g->inv_cos2;
}

#endif /* MARSCHNER_LONGITUDINAL_H */

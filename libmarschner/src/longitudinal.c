/* The longitudinal scattering function M_p: a normalised Gaussian in theta_h, or
 * d'Eon et al. 2011's lobe. */
#include <math.h>

#include "longitudinal.h"
#include "numeric.h"

void longitudinal_lobe_init(longitudinal_lobe *lobe, double alpha, double beta, int deon)
{
    lobe->alpha = alpha;
    lobe->norm = MARSCHNER_INV_SQRT_TWO_PI / beta;
    lobe->neg_half_inv_var = -0.5 / (beta * beta);
    lobe->deon = deon;
    lobe->two_alpha = 2.0 * alpha;
    lobe->cos_alpha = cos(alpha);
    lobe->sin_alpha = sin(alpha);
    lobe->cos_two_alpha = cos(2.0 * alpha);
    lobe->sin_two_alpha = sin(2.0 * alpha);
    /* theta_r = 2 theta_h - theta_i: a width beta in theta_h is 2 beta in theta_r. */
    double v = 4.0 * beta * beta;
    lobe->inv_v = 1.0 / v;
    /* csch(1/v) / (2v) = e^{-1/v} / (v (1 - e^{-2/v})); e^{-1/v} goes to the exponent. */
    lobe->deon_norm = 1.0 / (v * -expm1(-2.0 / v));
}


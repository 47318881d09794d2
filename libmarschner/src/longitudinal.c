/* The longitudinal scattering function M_p: a normalised Gaussian in theta_h. */
#include <math.h>

#include "longitudinal.h"
#include "numeric.h"

void longitudinal_lobe_init(longitudinal_lobe *lobe, double alpha, double beta)
{
    lobe->alpha = alpha;
    lobe->norm = MARSCHNER_INV_SQRT_TWO_PI / beta;
    lobe->neg_half_inv_var = -0.5 / (beta * beta);
}

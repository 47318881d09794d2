/* The model object's layout. Internal. */
#ifndef MARSCHNER_MODEL_INTERNAL_H
#define MARSCHNER_MODEL_INTERNAL_H

#include "marschner/params.h"

#include "azimuthal.h"
#include "longitudinal.h"

struct marschner_model {
    marschner_params_t params;           /* as validated, at this library's size */
    longitudinal_lobe lobe[MARSCHNER_LOBE_COUNT];
    glint_params glint;
    double sigma_a[3];
    int kajiya_kay;                      /* the Kajiya-Kay kind */
    int exact;                           /* exact Snell instead of the cubic */
    int elliptical;                      /* a < 1: TRT uses eta*(phi_h) */
    double eta_star_mean;                /* (eta*_1 + eta*_2) / 2 */
    double eta_star_half_diff;           /* (eta*_1 - eta*_2) / 2 */
    int lobe_on[MARSCHNER_LOBE_COUNT];   /* params.features' lobe bits: a lobe off is skipped */
};

#endif /* MARSCHNER_MODEL_INTERNAL_H */

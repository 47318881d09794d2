/* The fibers the sampling tests draw from: every azimuthal mode, circular and
 * elliptical, glints on, off and conserved, lobe subsets, both longitudinal lobes
 * and the Kajiya-Kay kind, each at one theta_r of -89 to +89 deg. */
#ifndef MARSCHNER_TEST_SAMPLING_SETUPS_H
#define MARSCHNER_TEST_SAMPLING_SETUPS_H

#include <stdio.h>
#include <stdlib.h>

#include "marschner/marschner.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef struct sampling_setup {
    const char *name;
    int32_t azimuthal, longitudinal, glint_mode, kind;
    uint32_t features;
    double eccentricity, beta_r_deg, sigma_a, theta_r_deg;
    int slow; /* the exact ellipse: 22 us an evaluation */
} sampling_setup;

#define ALL MARSCHNER_FEATURE_ALL
#define CUBIC MARSCHNER_AZIMUTHAL_CUBIC
#define EXACT MARSCHNER_AZIMUTHAL_EXACT
#define GAUSS MARSCHNER_LONGITUDINAL_GAUSSIAN
#define DEON MARSCHNER_LONGITUDINAL_DEON
#define SCALE MARSCHNER_GLINT_SCALE
#define CONSERVE MARSCHNER_GLINT_CONSERVE
#define HAIR MARSCHNER_KIND_MARSCHNER
#define NO_GLINTS (ALL & ~MARSCHNER_FEATURE_GLINTS)

static const sampling_setup sampling_setups[] = {
    {"cubic, defaults", CUBIC, GAUSS, SCALE, HAIR, ALL, 1.0, 7.5, 0.0, 30.0, 0},
    {"cubic, glints off", CUBIC, GAUSS, SCALE, HAIR, NO_GLINTS, 1.0, 7.5, 0.0, 0.0, 0},
    {"exact, defaults", EXACT, GAUSS, SCALE, HAIR, ALL, 1.0, 7.5, 0.0, -60.0, 0},
    {"exact, glints off", EXACT, GAUSS, SCALE, HAIR, NO_GLINTS, 1.0, 7.5, 0.5, 60.0, 0},
    {"cubic, R only", CUBIC, GAUSS, SCALE, HAIR, MARSCHNER_FEATURE_R, 1.0, 7.5, 0.5, 89.0, 0},
    {"cubic, TT only", CUBIC, GAUSS, SCALE, HAIR, MARSCHNER_FEATURE_TT, 1.0, 7.5, 0.2, -89.0, 0},
    {"cubic, TRT and glints", CUBIC, GAUSS, SCALE, HAIR,
     MARSCHNER_FEATURE_TRT | MARSCHNER_FEATURE_GLINTS, 1.0, 7.5, 0.0, 10.0, 0},
    {"exact, TT and TRT", EXACT, GAUSS, SCALE, HAIR,
     MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT | MARSCHNER_FEATURE_GLINTS, 1.0, 5.0, 0.3,
     -30.0, 0},
    {"cubic, ellipse a 0.85", CUBIC, GAUSS, SCALE, HAIR, ALL, 0.85, 7.5, 0.2, 20.0, 0},
    {"exact, ellipse a 0.85", EXACT, GAUSS, SCALE, HAIR, ALL, 0.85, 7.5, 0.2, -20.0, 1},
    {"d'Eon, conserve, residual", EXACT, DEON, CONSERVE, HAIR, MARSCHNER_FEATURE_ALL_1_3, 1.0,
     7.5, 0.0, 45.0, 0},
    {"d'Eon, cubic", CUBIC, DEON, SCALE, HAIR, ALL, 1.0, 7.5, 0.5, -89.0, 0},
    {"cubic, conserve", CUBIC, GAUSS, CONSERVE, HAIR, ALL, 1.0, 7.5, 0.0, 0.0, 0},
    {"cubic, rough (beta_R 20)", CUBIC, GAUSS, SCALE, HAIR, ALL, 1.0, 20.0, 0.5, 75.0, 0},
    {"exact, smooth (beta_R 2.5)", EXACT, GAUSS, SCALE, HAIR, ALL, 1.0, 2.5, 0.0, -10.0, 0},
    {"residual only", CUBIC, GAUSS, SCALE, HAIR, MARSCHNER_FEATURE_RESIDUAL, 1.0, 7.5, 0.0,
     50.0, 0},
    {"d'Eon, rough, theta_r 89", EXACT, DEON, CONSERVE, HAIR, MARSCHNER_FEATURE_ALL_1_3, 1.0,
     20.0, 0.0, 89.0, 0},
    {"Kajiya-Kay", CUBIC, GAUSS, SCALE, MARSCHNER_KIND_KAJIYA_KAY, ALL, 1.0, 7.5, 0.0, 40.0,
     0},
};

#define SAMPLING_SETUP_COUNT ((int)(sizeof sampling_setups / sizeof sampling_setups[0]))

static inline marschner_model_t *sampling_model(const sampling_setup *s)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.azimuthal = s->azimuthal;
    p.longitudinal = s->longitudinal;
    p.glint_mode = s->glint_mode;
    p.kind = s->kind;
    p.features = s->features;
    p.eccentricity = s->eccentricity;
    p.beta[0] = s->beta_r_deg * DEG;
    marschner_params_tie_lobes(&p);
    p.sigma_a[0] = s->sigma_a;
    p.sigma_a[1] = 2.0 * s->sigma_a;
    p.sigma_a[2] = 4.0 * s->sigma_a;
    marschner_model_t *m = NULL;
    marschner_result_t r = marschner_model_create(&p, &m);
    if (r != MARSCHNER_SUCCESS) {
        fprintf(stderr, "%s: %s\n", s->name, marschner_result_message(r));
        exit(2);
    }
    return m;
}

#endif /* MARSCHNER_TEST_SAMPLING_SETUPS_H */

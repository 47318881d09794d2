/* A program built only against the installed header and marschner.pc: it checks
 * S_R against the same independent closed form as test_r_lobe and prints the
 * lobes at the reference geometry. */
#include <stdio.h>

#include <marschner/marschner.h>

#include "check.h"
#include "reference.h"

int main(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create");
    for (int j = -170; j <= 170; j += 20) {
        double phi = j * 3.14159265358979323846 / 180.0, rgb[3], lobes[9];
        marschner_eval_angles(m, 0.0, 0.0, 0.0, phi, rgb, lobes);
        long double g = -0.5L * (long double)phi;
        long double want = ref_gaussian(p.beta[0], -p.alpha[0]) * ref_fresnel(p.eta, fabsl(g)) *
                           cosl(g) / 4.0L;
        CHECK(close_rel(lobes[0], (double)want, 1e-12), "phi %d: %.17g vs %.17Lg", j, lobes[0], want);
    }
    double d = 3.14159265358979323846 / 180.0, rgb[3], lobes[9];
    marschner_eval_angles(m, 20 * d, 0, -10 * d, 30 * d, rgb, lobes);
    printf("installed libmarschner %s: S_R %.9g S_TT %.9g S_TRT %.9g (channel R)\n",
           marschner_version_string(), lobes[0], lobes[3], lobes[6]);
    marschner_model_destroy(m);
    return check_finish("install consumer");
}

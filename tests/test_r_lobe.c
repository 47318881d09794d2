/* N_R against its closed form: S_R = M_R(theta_h) F cos(phi/2) / (4 cos^2 theta_d)
 * with F the 3D Fresnel at the true incidence angle, cos chi = cos theta_d cos(phi/2).
 * At theta_i = theta_r = 0 this is F(eta, gamma) cos(phi/2) / 4 (the paper's N_R). */
#include <marschner/marschner.h>

#include "check.h"
#include "reference.h"

int main(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create");

    const double theta_d_deg[] = {0, 5, 20, 45, 60, 70, 80, 85, 89};
    double worst = 0;
    for (size_t k = 0; k < sizeof theta_d_deg / sizeof theta_d_deg[0]; ++k) {
        long double td = theta_d_deg[k] * REF_PI / 180.0L;
        /* theta_h = 0, so every theta_d up to 89 deg keeps |theta| <= 90 deg. */
        double theta_i = (double)-td, theta_r = (double)td;
        /* Recompute theta_d from the rounded inputs, as the library sees them. */
        long double td_in = 0.5L * ((long double)theta_r - (long double)theta_i);
        long double th_in = 0.5L * ((long double)theta_r + (long double)theta_i);
        for (int j = -179; j <= 179; j += 2) {
            double phi = j * 3.14159265358979323846 / 180.0;
            double rgb[3], lobes[9];
            CHECK(marschner_eval_angles(m, theta_i, 0.0, theta_r, phi, rgb, lobes) ==
                      MARSCHNER_SUCCESS,
                  "eval");
            long double g = -0.5L * (long double)phi;
            long double f = ref_fresnel(p.eta, ref_incidence(td_in, g));
            long double mr = ref_gaussian(p.beta[0], th_in - p.alpha[0]);
            long double cd = cosl(td_in);
            long double expect = mr * f * cosl(g) / (4.0L * cd * cd);
            double err = fabs(lobes[0] - (double)expect) / (double)expect;
            if (err > worst) worst = err;
            CHECK(err < 1e-12, "theta_d %g deg phi %d deg: S_R %.17g expected %.17Lg (rel %.3g)",
                  theta_d_deg[k], j, lobes[0], expect, err);
            CHECK(lobes[0] == lobes[1] && lobes[1] == lobes[2], "R is colourless");
        }
    }
    printf("S_R worst relative error against the 3D-Fresnel closed form: %.3g\n", worst);

    /* The paper's N_R at theta_i = theta_r = 0: F(eta, gamma) cos(phi/2) / 4. */
    for (int j = -170; j <= 170; j += 10) {
        double phi = j * 3.14159265358979323846 / 180.0, rgb[3], lobes[9];
        marschner_eval_angles(m, 0.0, 0.0, 0.0, phi, rgb, lobes);
        long double g = -0.5L * (long double)phi;
        long double nr = ref_fresnel(p.eta, fabsl(g)) * cosl(g) / 4.0L;
        long double expect = ref_gaussian(p.beta[0], -p.alpha[0]) * nr;
        CHECK(close_rel(lobes[0], (double)expect, 1e-12), "phi %d: %.17g vs %.17Lg", j,
              lobes[0], expect);
    }
    marschner_model_destroy(m);
    return check_finish("test_r_lobe");
}

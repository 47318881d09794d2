/* The Kajiya-Kay kind against an independent evaluation from vectors:
 * S = K_d + K_s |T x H|^p, H = (L + V) / |L + V|, T the tangent. */
#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"

#define PI 3.14159265358979323846

static void to_vector(double theta, double phi, double *out)
{
    out[0] = sin(theta);                 /* along u = T */
    out[1] = cos(theta) * cos(phi);      /* v */
    out[2] = cos(theta) * sin(phi);      /* w */
}

int main(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.kind = MARSCHNER_KIND_KAJIYA_KAY;
    p.kk_diffuse[0] = 0.2;
    p.kk_specular[2] = 0.7;
    p.kk_exponent = 23.5;
    marschner_model_t *m = NULL;
    CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "create");
    rng r = {99};
    double worst = 0;
    for (int k = 0; k < 20000; ++k) {
        double ti = rng_range(&r, -PI / 2, PI / 2), tr = rng_range(&r, -PI / 2, PI / 2);
        double pi_ = rng_range(&r, -PI, PI), pr = rng_range(&r, -PI, PI);
        double l[3], v[3], h[3];
        to_vector(ti, pi_, l);
        to_vector(tr, pr, v);
        for (int j = 0; j < 3; ++j) h[j] = l[j] + v[j];
        double len = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        if (len < 1e-6) continue; /* H undefined */
        /* |T x H| with T = (1, 0, 0). */
        double sin_th = sqrt(h[1] * h[1] + h[2] * h[2]) / len;
        double spec = pow(sin_th, p.kk_exponent);
        double rgb[3], lobes[9];
        CHECK(marschner_eval_angles(m, ti, pi_, tr, pr, rgb, lobes) == MARSCHNER_SUCCESS, "eval");
        for (int c = 0; c < 3; ++c) {
            double want = p.kk_diffuse[c] + p.kk_specular[c] * spec;
            double err = fabs(rgb[c] - want) / want;
            worst = fmax(worst, err);
            CHECK(err < 1e-12, "S %.17g vs %.17g at %g %g %g %g", rgb[c], want, ti, pi_, tr, pr);
            CHECK(fabs(lobes[c] - p.kk_specular[c] * spec) <= 1e-12 * want,
                  "lobe R is the specular term: %.17g vs %.17g", lobes[c], p.kk_specular[c] * spec);
            CHECK(lobes[3 + c] == p.kk_diffuse[c] && lobes[6 + c] == 0, "lobe TT diffuse, TRT 0");
        }
    }
    printf("Kajiya-Kay worst relative difference from the vector form: %.3g\n", worst);
    /* The specular peak sits on the cone theta_r = -theta_i, where H is normal to T. */
    double rgb[3];
    marschner_eval_angles(m, 0.4, 0.0, -0.4, 2.0, rgb, NULL);
    CHECK(close_rel(rgb[2], p.kk_diffuse[2] + p.kk_specular[2], 1e-15), "peak %g", rgb[2]);
    /* L = -V: the cone's limit, sin(T, H) = 1. */
    marschner_eval_angles(m, 0.4, 0.0, -0.4, PI, rgb, NULL);
    CHECK(isfinite(rgb[0]) && close_rel(rgb[2], p.kk_diffuse[2] + p.kk_specular[2], 1e-12), "L = -V: %g", rgb[2]);
    marschner_model_destroy(m);
    return check_finish("test_kajiya_kay");
}

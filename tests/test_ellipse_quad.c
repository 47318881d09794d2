/* The quad-precision trace of the elliptical fiber (reference/ellipse_quad.c)
 * against an independent computation: at a = 1 - 2^-53, where the ellipse is the
 * unit circle to 1.1e-16, its R, TT and TRT (bare and glinted) must equal the quad
 * circular exact model of reference/model_quad.c, whose roots solve the circle's
 * closed-form phi(h) = 2p asin(h/eta') - 2 asin(h) + p pi. Bound: 1e-12 relative to
 * the lobe's largest channel (the map moves by 1e-16 and a glint's weight is near-singular
 * in it only within 1e-8 rad of a caustic; seeded random directions), and 1e-10 for
 * the glinted TRT past eta' = 2, whose lobes sit at the flattest point, located by
 * golden section on a slope that is flat to second order there (to ~1e-11 in s). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <marschner/marschner.h>

#include "model_quad.h"

#define PI 3.14159265358979323846

static double uniform(unsigned long long *state, double lo, double hi)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*state >> 11) / 9007199254740992.0;
}

int main(void)
{
    unsigned long long seed = 12345;
    int failures = 0;
    double worst[2] = {0, 0};
    for (int glints = 0; glints < 2; ++glints)
        for (int k = 0; k < 300; ++k) {
            marschner_params_t circle;
            MARSCHNER_PARAMS_INIT(&circle);
            circle.eta = uniform(&seed, 1.45, 1.65);
            for (int c = 0; c < 3; ++c) circle.sigma_a[c] = uniform(&seed, 0.0, 2.0);
            circle.glint_scale = glints ? uniform(&seed, 0.5, 5.0) : 0.0;
            if (!glints) circle.features &= ~(unsigned)MARSCHNER_FEATURE_GLINTS;
            marschner_params_t ellipse = circle;
            ellipse.eccentricity = nextafter(1.0, 0.0);
            double ti = asin(uniform(&seed, -0.95, 0.95)), tr = asin(uniform(&seed, -0.95, 0.95));
            double pi_ = uniform(&seed, -PI, PI), pr = uniform(&seed, -PI, PI);
            __float128 lc[9], le[9];
            quad_eval(&circle, 1, ti, pi_, tr, pr, lc);
            quad_eval(&ellipse, 1, ti, pi_, tr, pr, le);
            for (int p = 0; p < 3; ++p) {
                double scale = 0;
                for (int c = 0; c < 3; ++c) scale = fmax(scale, fabs((double)lc[3 * p + c]));
                for (int c = 0; c < 3; ++c) {
                    double err = fabs((double)(le[3 * p + c] - lc[3 * p + c])) / fmax(scale, 1e-300);
                    if (scale == 0) err = fabs((double)le[3 * p + c]) > 0 ? 1 : 0;
                    if (err > worst[glints]) worst[glints] = err;
                    if (err > (glints && p == 2 ? 1e-10 : 1e-12)) {
                        ++failures;
                        fprintf(stderr, "FAIL glints %d lobe %d channel %d: theta_i %.17g phi_i %.17g theta_r %.17g "
                                        "phi_r %.17g eta %.17g: ellipse %.17g circle %.17g (rel %.3g)\n",
                                glints, p, c, ti, pi_, tr, pr, circle.eta, (double)le[3 * p + c],
                                (double)lc[3 * p + c], err);
                    }
                }
            }
        }
    printf("quad ellipse at a = 1 - 2^-53 against the quad circle: worst relative %.3g (bare), %.3g (glints)\n",
           worst[0], worst[1]);
    return failures ? 1 : 0;
}

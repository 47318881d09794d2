/* Virtual indices, 2D Fresnel and absorption (docs/model.md). */
#include <math.h>

#include "attenuation.h"

void refraction_init(refraction *r, double eta, double eta_minus_1, double sin_td,
                     double cos_td)
{
    /* eta^2 - sin^2 = (eta - sin)(eta + sin), with eta - sin written as
     * (eta - 1) + (1 - sin) and 1 - sin = cos^2 / (1 + sin): all terms >= 0, so
     * nothing cancels as eta -> 1 or theta_d -> 90 deg. One sqrt of the product:
     * eta' = 2 exactly stays exact. */
    double eta_minus_s = eta_minus_1 + cos_td * cos_td / (1.0 + sin_td);
    double root = sqrt(eta_minus_s * (eta + sin_td)); /* sqrt(eta^2 - sin^2) */
    r->inv_eta_prime = cos_td / root;
    r->eta_pp = eta * eta * r->inv_eta_prime;
    r->cos_theta_t = root / eta;
    r->eta2_minus_1 = eta_minus_1 * (eta + 1.0);
    /* 1 - x^2 = (eta^2 - 1) / (eta^2 - sin^2 theta_d). */
    r->one_minus_x2 = r->eta2_minus_1 / (root * root);
    r->cos_c = sqrt(r->one_minus_x2);
    /* c - pi/6 as asin(sin(c - pi/6)) = asin((x^2 - 1/4) / (x sqrt(3)/2 + cos(c)/2)),
     * accurate where TRT's a1 = (12/pi)(c - pi/6) vanishes (eta' = 2). For x >= 1/2
     * it also gives c = pi/6 + (c - pi/6) without cancellation, and accurate as
     * x -> 1 where asin(x) is not; below, asin(x) itself is well conditioned. */
    double x = r->inv_eta_prime;
    r->c_minus_pi6 = asin((x - 0.5) * (x + 0.5) / (0.86602540378443864676 * x + 0.5 * r->cos_c));
    r->c = x >= 0.5 ? 0.52359877559829887308 + r->c_minus_pi6 : asin(x);
}

void attenuation_internal(const refraction *r, int p, double cos_gi, double cos_gt,
                          const double sigma_a[3], double out[3])
{
    double f, tf;
    fresnel(r, cos_gi, cos_gt, &f, &tf);
    double surface = tf * tf; /* enter and leave */
    for (int k = 1; k < p; ++k) surface *= f; /* p - 1 internal reflections */
    /* p chords of length 2 cos gamma_t in the normal plane, 1/cos theta_t in 3D. */
    double path = (double)p * 2.0 * cos_gt / r->cos_theta_t;
    for (int c = 0; c < 3; ++c) {
        /* sigma_a = +inf (opaque) gives exp(-inf) = 0; path > 0 always. */
        out[c] = surface * exp(-sigma_a[c] * path);
    }
}

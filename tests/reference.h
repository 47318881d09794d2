/* Independent reference physics for the tests, in long double and written from
 * textbook forms that the library does not use (Fresnel from sines and tangents,
 * angles from Snell's law directly), so agreement is evidence, not tautology. */
#ifndef MARSCHNER_TEST_REFERENCE_H
#define MARSCHNER_TEST_REFERENCE_H

#include <math.h>

#define REF_PI 3.141592653589793238462643383279502884L

/* Unpolarised Fresnel reflectance of a smooth interface from a medium of index 1
 * into index eta at incidence angle chi (radians), from
 * r_s = -sin(chi - t) / sin(chi + t), r_p = tan(chi - t) / tan(chi + t). */
static inline long double ref_fresnel(long double eta, long double chi)
{
    if (chi < 1e-9L) { /* normal incidence: ((eta - 1) / (eta + 1))^2 */
        long double r = (eta - 1.0L) / (eta + 1.0L);
        return r * r;
    }
    if (chi >= REF_PI / 2) return 1.0L;
    long double t = asinl(sinl(chi) / eta);
    long double rs = sinl(chi - t) / sinl(chi + t);
    long double rp = tanl(chi - t) / tanl(chi + t);
    return 0.5L * (rs * rs + rp * rp);
}

/* The true 3D incidence angle on a cylinder for longitudinal angle theta_d and
 * azimuthal offset gamma: cos chi = cos theta_d cos gamma. */
static inline long double ref_incidence(long double theta_d, long double gamma)
{
    return acosl(cosl(theta_d) * cosl(gamma));
}

/* Normalised Gaussian of standard deviation beta. */
static inline long double ref_gaussian(long double beta, long double x)
{
    return expl(-x * x / (2.0L * beta * beta)) / (beta * sqrtl(2.0L * REF_PI));
}

/* eta' = sqrt(eta^2 - sin^2 theta_d) / cos theta_d, as printed in the paper. */
static inline long double ref_eta_prime(long double eta, long double theta_d)
{
    long double s = sinl(theta_d);
    return sqrtl(eta * eta - s * s) / cosl(theta_d);
}

/* A(p, h) of docs/model.md for p >= 1, one channel, from the 3D quantities: the
 * surface factors are the 3D Fresnel at the true incidence angle (the 2D form
 * equals it), each of the p chords 2 cos gamma_t long in the normal plane and
 * 1/cos theta_t longer in 3D (sin theta_t = sin theta_d / eta). */
static inline long double ref_attenuation(int p, long double eta, long double theta_d,
                                          long double sigma_a, long double h)
{
    long double ep = ref_eta_prime(eta, theta_d);
    long double gi = asinl(h), gt = asinl(h / ep);
    long double f = ref_fresnel(eta, ref_incidence(theta_d, gi));
    long double st = sinl(theta_d) / eta;
    long double cos_tt = sqrtl(1.0L - st * st);
    long double t = expl(-sigma_a * 2.0L * cosl(gt) / cos_tt);
    long double a = (1.0L - f) * (1.0L - f);
    for (int k = 1; k < p; ++k) a *= f;
    for (int k = 0; k < p; ++k) a *= t;
    return a;
}

/* e^{-x} I0(x), I0 the modified Bessel function of order 0, for x >= 0:
 * (1/pi) int_0^pi e^{x (cos t - 1)} dt by the trapezoid rule (exponentially accurate
 * for a periodic integrand whose width is 1/sqrt(x)) up to x = 2000,
 * and the asymptotic series (2 pi x)^{-1/2} sum ((2k-1)!!)^2 / (k! (8x)^k) beyond. */
static inline long double ref_i0e(long double x)
{
    if (x <= 2000) {
        /* 2n steps over 2 pi alias only I_{2n}(x) / I0(x) ~ e^{-2 n^2 / x}: nil. */
        const int n = 64 + (int)(40 * sqrtl(x));
        long double h = REF_PI / n, sum = 0.5L * (1 + expl(-2 * x));
        for (int k = 1; k < n; ++k) sum += expl(x * (cosl(k * h) - 1));
        return sum * h / REF_PI;
    }
    long double r = 1 / (8 * x), term = 1, sum = 1;
    for (int k = 1; k < 12; ++k) {
        term *= (2 * k - 1) * (2 * k - 1) * r / k;
        sum += term;
    }
    return sum / sqrtl(2 * REF_PI * x);
}

/* d'Eon et al. 2011's M_p in pbrt-v3's form, csch(1/v) / (2v) e^{-sin ti' sin tr / v}
 * I0(cos ti' cos tr / v), v = (2 beta)^2, ti' = ti - 2 alpha; for v >= 0.01
 * (1/v <= 100, where e^{1/v} does not overflow). */
static inline long double ref_deon(long double alpha, long double beta, long double ti,
                                   long double tr)
{
    long double v = 4 * beta * beta, tp = ti - 2 * alpha;
    long double x = fabsl(cosl(tp) * cosl(tr) / v);
    return expl(x - sinl(tp) * sinl(tr) / v) * ref_i0e(x) / (sinhl(1 / v) * 2 * v);
}

#endif /* MARSCHNER_TEST_REFERENCE_H */

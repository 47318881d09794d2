/* Independent reference physics for the tests, in long double and written from
 * textbook forms that the library does not use (Fresnel from sines and tangents,
 * angles from Snell's law directly), so agreement is evidence, not tautology. */
#ifndef MARSCHNER_TEST_REFERENCE_H
#define MARSCHNER_TEST_REFERENCE_H

#include <math.h>

#define REF_PI 3.141592653589793238462643383279502884L

/* pi/2 as the long double nearest it and the rest (to 1e-40). */
#define REF_HALF_PI_HI 1.570796326794896619256404479703093102216L
#define REF_HALF_PI_LO -2.508278806334166011778664e-20L

/* cosl and sinl for |x| <= 5pi/4 with |x| in (pi/4, 5pi/4) shifted by pi/2 or pi first:
 * glibc reduces any long double argument beyond pi/4 in multiple precision (a
 * quarter of test_table's time was that), and REF_HALF_PI_HI - |x| and
 * 2 REF_HALF_PI_HI - |x| are exact there (Sterbenz), so the shifted argument keeps
 * full precision (within 1 ulp of cosl and sinl on 2e6 points). */
static inline long double ref_shifted(long double a, int *quarters)
{
    *quarters = a > 3 * REF_PI / 4 ? 2 : a > REF_PI / 4 ? 1 : 0;
    return *quarters * REF_HALF_PI_HI - a + *quarters * REF_HALF_PI_LO;
}

static inline long double ref_cos(long double x)
{
    int q;
    long double a = fabsl(x), u;
    if (a > 5 * REF_PI / 4) return cosl(x);
    u = ref_shifted(a, &q); /* u = q pi/2 - a */
    return q == 0 ? cosl(a) : q == 1 ? sinl(u) : -cosl(u);
}

static inline long double ref_sin(long double x)
{
    int q;
    long double a = fabsl(x), u, s;
    if (a > 5 * REF_PI / 4) return sinl(x);
    u = ref_shifted(a, &q);
    s = q == 0 ? sinl(a) : q == 1 ? cosl(u) : sinl(u);
    return x < 0 ? -s : s;
}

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
    long double t = asinl(ref_sin(chi) / eta);
    long double rs = ref_sin(chi - t) / ref_sin(chi + t);
    long double rp = tanl(chi - t) / tanl(chi + t);
    return 0.5L * (rs * rs + rp * rp);
}

/* The true 3D incidence angle on a cylinder for longitudinal angle theta_d and
 * azimuthal offset gamma: cos chi = cos theta_d cos gamma. */
static inline long double ref_incidence(long double theta_d, long double gamma)
{
    return acosl(ref_cos(theta_d) * ref_cos(gamma));
}

/* Normalised Gaussian of standard deviation beta. */
static inline long double ref_gaussian(long double beta, long double x)
{
    return expl(-x * x / (2.0L * beta * beta)) / (beta * sqrtl(2.0L * REF_PI));
}

/* eta' = sqrt(eta^2 - sin^2 theta_d) / cos theta_d, as printed in the paper. */
static inline long double ref_eta_prime(long double eta, long double theta_d)
{
    long double s = ref_sin(theta_d);
    return sqrtl(eta * eta - s * s) / ref_cos(theta_d);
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
    long double st = ref_sin(theta_d) / eta;
    long double cos_tt = sqrtl(1.0L - st * st);
    long double t = expl(-sigma_a * 2.0L * ref_cos(gt) / cos_tt);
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
        for (int k = 1; k < n; ++k) {
            long double term = expl(x * (ref_cos(k * h) - 1));
            sum += term;
            if (term * n < 1e-24L * sum) break; /* the terms fall with k: the rest is nil */
        }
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
    long double x = fabsl(ref_cos(tp) * ref_cos(tr) / v);
    return expl(x - ref_sin(tp) * ref_sin(tr) / v) * ref_i0e(x) / (sinhl(1 / v) * 2 * v);
}

#endif /* MARSCHNER_TEST_REFERENCE_H */

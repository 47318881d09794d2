/* The longitudinal scattering function M_p: a normalised Gaussian in theta_h, or
 * d'Eon et al. 2011's lobe. */
#include <math.h>

#include "longitudinal.h"
#include "numeric.h"

/* Below it the power series, above it the asymptotic series: at 20 both reach
 * ~1e-17 (the asymptotic one's smallest term is near e^{-2x}). */
#define I0E_SWITCH 20.0

void longitudinal_lobe_init(longitudinal_lobe *lobe, double alpha, double beta, int deon)
{
    lobe->alpha = alpha;
    lobe->norm = MARSCHNER_INV_SQRT_TWO_PI / beta;
    lobe->neg_half_inv_var = -0.5 / (beta * beta);
    lobe->deon = deon;
    lobe->two_alpha = 2.0 * alpha;
    /* theta_r = 2 theta_h - theta_i: a width beta in theta_h is 2 beta in theta_r. */
    double v = 4.0 * beta * beta;
    lobe->inv_v = 1.0 / v;
    /* csch(1/v) / (2v) = e^{-1/v} / (v (1 - e^{-2/v})); e^{-1/v} goes to the exponent. */
    lobe->deon_norm = 1.0 / (v * -expm1(-2.0 / v));
}

double longitudinal_i0e(double x)
{
    if (x < I0E_SWITCH) {
        /* I0(x) = sum_k (x^2/4)^k / (k!)^2: positive terms, no cancellation. The
         * rounding d of q enters term k as (1 + d)^k: add d sum k term_k back. */
        double q = 0.25 * x * x, d = 0.25 * fma(x, x, -4.0 * q) / q;
        double term = 1.0, sum = 1.0, moment = 0.0;
        for (int k = 1; term > 1e-17 * sum; ++k) {
            term *= q / ((double)k * k);
            sum += term;
            moment += k * term;
        }
        return (x > 0.0 ? fma(d, moment, sum) : 1.0) * exp(-x);
    }
    /* e^{-x} I0(x) ~ (2 pi x)^{-1/2} sum_k ((2k-1)!!)^2 / (k! (8x)^k), positive terms
     * that fall until k ~ 2x, past 40 terms here. */
    double r = 1.0 / (8.0 * x), d = fma(-8.0 * x, r, 1.0); /* r (1 + d) = 1/(8x) */
    double term = 1.0, sum = 1.0, moment = 0.0;
    for (int k = 1; k < 40 && term > 1e-17 * sum; ++k) {
        double odd = 2.0 * k - 1.0;
        term *= odd * odd * r / k;
        sum += term;
        moment += k * term;
    }
    return fma(d, moment, sum) / sqrt(MARSCHNER_TWO_PI * x);
}

double longitudinal_deon(const longitudinal_lobe *lobe, double theta_i, double theta_r,
                         double cos_r)
{
    double cos_i = cos(theta_i - lobe->two_alpha);
    /* a - b - 1/v = (cos(ti' + tr) - 1) / v = -2 sin^2(theta_h - alpha) / v; with
     * cos ti' < 0, |a| - b - 1/v = -(cos(ti' - tr) + 1) / v = -2 cos^2(theta_d + alpha) / v. */
    double s = cos_i >= 0.0 ? sin(0.5 * (theta_i + theta_r) - lobe->alpha)
                            : cos(0.5 * (theta_r - theta_i) + lobe->alpha);
    double a = fabs(cos_i) * cos_r * lobe->inv_v;
    return exp(-2.0 * s * s * lobe->inv_v) * longitudinal_i0e(a) * lobe->deon_norm;
}

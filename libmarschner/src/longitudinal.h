/* The longitudinal scattering function M_p (Marschner 2003, section 4.4). Internal. */
#ifndef MARSCHNER_LONGITUDINAL_H
#define MARSCHNER_LONGITUDINAL_H

/* A normalised Gaussian lobe g(beta; theta_h - alpha), precomputed per model. */
typedef struct longitudinal_lobe {
    double alpha;       /* shift, radians */
    double norm;        /* 1 / (beta sqrt(2 pi)) */
    double neg_half_inv_var; /* -1 / (2 beta^2) */
} longitudinal_lobe;

void longitudinal_lobe_init(longitudinal_lobe *lobe, double alpha, double beta);

/* M_p(theta_h) = g(beta_p; theta_h - alpha_p). */
static inline double longitudinal_eval(const longitudinal_lobe *lobe, double theta_h)
{
    double x = theta_h - lobe->alpha;
    return lobe->norm * exp(lobe->neg_half_inv_var * x * x);
}

#endif /* MARSCHNER_LONGITUDINAL_H */

/* N_p from the paper's cubic exit-angle map and the TRT glints (MODEL.md). */
#include <math.h>

#include "azimuthal.h"
#include "cubic.h"
#include "numeric.h"

void glint_params_init(glint_params *g, double scale, double width, double fade,
                       double limit)
{
    g->scale = scale;
    g->width = width;
    g->inv_two_var = 0.5 / (width * width);
    g->norm = MARSCHNER_INV_SQRT_TWO_PI / width;
    g->fade = fade;
    g->limit = limit;
}

void phi_cubic_init(phi_cubic *q, const refraction *r, int p)
{
    double x = r->inv_eta_prime; /* sin c */
    double cos_c = sqrt((1.0 - x) * (1.0 + x));
    q->c = asin(x);
    /* a1 = (6p/pi)(c - c0) with c0 = pi/(3p), where a1 changes sign. Written as
     * asin(sin(c - c0)) = asin((x^2 - y^2) / (x cos c0 + y cos c)), y = sin c0, so
     * a1 keeps its relative accuracy where it vanishes (eta' = 2 for TRT). */
    double y = p == 1 ? 0.86602540378443864676 : 0.5;
    double yc = p == 1 ? 0.5 : 0.86602540378443864676;
    double d = asin((x - y) * (x + y) / (x * yc + y * cos_c));
    q->a1 = 6.0 * p / MARSCHNER_PI * d;
    q->a3 = -8.0 * p * q->c / (MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI);
}

int phi_cubic_roots(const phi_cubic *q, int p, double phi, double roots[6])
{
    /* The odd part O(gamma) = a1 gamma + a3 gamma^3 spans [-O_max, O_max] on
     * [-pi/2, pi/2]: O_max is the end value |O(pi/2)| = |2pc - pi| or, where
     * a1 > 0, the turning value O(gamma_c) = 2/3 a1 gamma_c, whichever is larger. */
    double end = fabs(q->a1 * MARSCHNER_HALF_PI +
                      q->a3 * MARSCHNER_HALF_PI * MARSCHNER_HALF_PI * MARSCHNER_HALF_PI);
    double o_max = end;
    if (q->a1 > 0.0) {
        double gc = sqrt(-q->a1 / (3.0 * q->a3));
        double turn = 2.0 / 3.0 * q->a1 * gc;
        if (turn > o_max) o_max = turn;
    }
    /* O(gamma) = phi - p pi + 2 pi k for each k that lands in range. */
    double base = wrap_angle(phi - p * MARSCHNER_PI);
    int n = 0;
    for (int k = -1; k <= 1; ++k) {
        double target = base + k * MARSCHNER_TWO_PI;
        if (fabs(target) > o_max) continue;
        double x[3];
        int m = cubic_solve_depressed(q->a3, q->a1, -target, x);
        for (int j = 0; j < m; ++j)
            if (fabs(x[j]) <= MARSCHNER_HALF_PI && n < 6) roots[n++] = x[j];
    }
    return n;
}

double azimuthal_r(const refraction *r, double phi)
{
    /* phi = -2 gamma_i, |dphi/dh| = 2 / cos gamma_i: N_R = F cos(phi/2) / 4. */
    double gamma = -0.5 * phi;
    double cos_gi = cos(gamma);
    double f, tf;
    fresnel(r, cos_gi, refraction_cos_gamma_t(r, sin(gamma)), &f, &tf);
    return 0.25 * f * cos_gi;
}

void azimuthal_tt(const refraction *r, double phi, const double sigma_a[3], double out[3])
{
    phi_cubic q;
    phi_cubic_init(&q, r, 1);
    double roots[6];
    int n = phi_cubic_roots(&q, 1, phi, roots);
    out[0] = out[1] = out[2] = 0.0;
    for (int j = 0; j < n; ++j) {
        double g = roots[j], cos_gi = cos(g);
        /* a1, a3 < 0 for eta' > 2/sqrt(3): dphi/dgamma never vanishes or cancels. */
        double dphi = fabs(q.a1 + 3.0 * q.a3 * g * g);
        double a[3];
        attenuation_internal(r, 1, cos_gi, refraction_cos_gamma_t(r, sin(g)), sigma_a, a);
        double w = cos_gi / (2.0 * dphi); /* 1 / |2 dphi/dh| */
        for (int c = 0; c < 3; ++c) out[c] += a[c] * w;
    }
}

/* S / |gamma - gamma_0| for one suppression factor S = 1 - g(w_c; d)/g(w_c; 0) of
 * a caustic at gamma_0, where d = O(gamma) - O(gamma_0) = a3 (gamma - gamma_0)^2
 * (gamma + 2 gamma_0) and dist = |gamma - gamma_0|. Near the caustic S ~ d^2, so
 * S / dist ~ dist^3: the ratio is formed without dividing by the vanishing dist. */
static double suppressed_over_distance(const glint_params *g, double a3, double dist,
                                       double far)
{
    double d = a3 * dist * dist * far;
    if (fabs(d) <= MARSCHNER_PI) {
        double x = d * d * g->inv_two_var;
        return one_minus_exp_over(x) * a3 * a3 * dist * dist * dist * far * far *
               g->inv_two_var;
    }
    /* d wraps: the root is far from this caustic (dist > 0.9), divide directly. */
    double dw = wrap_angle(d);
    return -expm1(-dw * dw * g->inv_two_var) / dist;
}

void azimuthal_trt(const refraction *r, double phi, const double sigma_a[3],
                   const glint_params *g, double out[3])
{
    phi_cubic q;
    phi_cubic_init(&q, r, 2);
    double roots[6];
    int n = phi_cubic_roots(&q, 2, phi, roots);
    out[0] = out[1] = out[2] = 0.0;

    /* Caustics where dphi/dgamma = a1 + 3 a3 gamma^2 = 0, at +-gamma_c, exist for
     * a1 >= 0 (eta' <= 2). At eta' = 2 they meet at 0, the limit of both branches
     * of the paper's test, so eta' = 2 takes the caustic branch with gamma_c = 0. */
    int caustic = q.a1 >= 0.0;
    double gamma_c = caustic ? sqrt(-q.a1 / (3.0 * q.a3)) : 0.0;
    double phi_c = caustic ? wrap_angle(2.0 / 3.0 * q.a1 * gamma_c) : 0.0;
    /* Past eta' = 2 the glint fades out: t = 1 - smoothstep(2, 2 + d_eta', eta'). */
    double t = 1.0;
    if (!caustic) {
        double s = clamp01((1.0 / r->inv_eta_prime - 2.0) / g->fade);
        t = 1.0 - s * s * (3.0 - 2.0 * s);
    }

    for (int j = 0; j < n; ++j) {
        double gm = roots[j], cos_gi = cos(gm);
        double w; /* cos gamma_i S+ S- / (2 |dphi/dgamma|), S+- the suppressions */
        if (caustic) {
            /* dphi/dgamma = 3 a3 (gamma - gamma_c)(gamma + gamma_c). */
            double fp = suppressed_over_distance(g, q.a3, fabs(gm - gamma_c), gm + 2.0 * gamma_c);
            double fm = suppressed_over_distance(g, q.a3, fabs(gm + gamma_c), gm - 2.0 * gamma_c);
            w = cos_gi * fp * fm / (6.0 * fabs(q.a3));
        } else {
            /* a1 < 0 strictly here, so |dphi/dgamma| >= |a1| > 0. */
            double s = 1.0 - t * exp(-phi * phi * g->inv_two_var);
            w = cos_gi * s * s / (2.0 * fabs(q.a1 + 3.0 * q.a3 * gm * gm));
        }
        double a[3];
        attenuation_internal(r, 2, cos_gi, refraction_cos_gamma_t(r, sin(gm)), sigma_a, a);
        for (int c = 0; c < 3; ++c) out[c] += a[c] * w;
    }

    if (t > 0.0 && g->scale > 0.0) {
        /* The glint: t k_G A(2, h_c) dh (g(w_c; phi - phi_c) + g(w_c; phi + phi_c)),
         * dh = min(dh_M, 2 sqrt(2 w_c / |d2phi/dh2(h_c)|)) and
         * d2phi/dh2 = d2phi/dgamma2 / cos^2 gamma at the caustic. */
        double cos_c = cos(gamma_c);
        double curv = 6.0 * fabs(q.a3) * gamma_c / (cos_c * cos_c);
        double dh = g->limit;
        if (curv * g->limit * g->limit > 8.0 * g->width)
            dh = 2.0 * sqrt(2.0 * g->width / curv);
        double dp = wrap_angle(phi - phi_c), dm = wrap_angle(phi + phi_c);
        double lobe = g->norm * (exp(-dp * dp * g->inv_two_var) +
                                 exp(-dm * dm * g->inv_two_var));
        double a[3];
        attenuation_internal(r, 2, cos_c, refraction_cos_gamma_t(r, sin(gamma_c)), sigma_a, a);
        double k = t * g->scale * dh * lobe;
        for (int c = 0; c < 3; ++c) out[c] += k * a[c];
    }
}

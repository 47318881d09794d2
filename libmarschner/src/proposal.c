/* The sampling density: lobe choice from each lobe's power at theta_r, theta_h from
 * a truncated Gaussian, the azimuth from a uniform h through the exit-angle map
 * (docs/sampling.md). */
#include <float.h>
#include <math.h>

#include "angles.h"
#include "eval_internal.h"
#include "attenuation.h"
#include "azimuthal.h"
#include "model_internal.h"
#include "normal.h"
#include "numeric.h"
#include "proposal.h"

/* The uniform sphere's share for elliptical fibers, whose lobes can leave where the
 * circular proposal never goes, and for every other model (PROPOSAL_DEFENSIVE_SHARE,
 * 2^-12: it costs a draw's weight at most 1 / (1 - 2^-12) more): it keeps the
 * pdf > 0 wherever S is. */
#define ELLIPSE_UNIFORM_SHARE 0.1

static const double INV_PI_SQUARED = 0.10132118364233777144;

double proposal_component_alpha(const marschner_model_t *m, int c)
{
    return c == PROPOSAL_RESIDUAL ? 0.0 : m->params.alpha[c];
}

double proposal_component_beta(const marschner_model_t *m, int c)
{
    return c == PROPOSAL_RESIDUAL ? m->params.beta[MARSCHNER_LOBE_TRT] : m->params.beta[c];
}

static const longitudinal_lobe *component_lobe(const marschner_model_t *m, int c)
{
    return c == PROPOSAL_RESIDUAL ? &m->residual_lobe : &m->lobe[c];
}

void proposal_deon_lobe(const marschner_model_t *m, int c, longitudinal_lobe *unshifted)
{
    *unshifted = *component_lobe(m, c);
    unshifted->alpha = unshifted->two_alpha = unshifted->sin_alpha = unshifted->sin_two_alpha = 0.0;
    unshifted->cos_alpha = unshifted->cos_two_alpha = 1.0;
}

/* d'Eon's M(theta_i, theta_r - 2 alpha), the density of the vMF draw per unit solid
 * angle (proposal_deon_longitudinal). */
static double deon_proposal(const marschner_model_t *m, int c, double theta_i, double theta_r,
                            double cos_i)
{
    longitudinal_lobe unshifted;
    proposal_deon_lobe(m, c, &unshifted);
    return proposal_deon_longitudinal(&unshifted, theta_r - 2.0 * proposal_component_alpha(m, c),
                                      theta_i, cos_i);
}

/* theta_i from d'Eon's lobe about theta_r - 2 alpha (u1, and w for the vMF's own
 * azimuth): 1 - cos of the angle to the mean is d = -v ln(u + (1 - u) e^{-2/v}). */
static double deon_draw(const marschner_model_t *m, int c, double theta_r, double u1, double w)
{
    const longitudinal_lobe *lobe = component_lobe(m, c);
    double v = 1.0 / lobe->inv_v;
    /* u1 taken into [2^-54, 1 - 2^-53]: never the antipode, where M underflows for a
     * narrow lobe. */
    double u = 0x1p-54 + u1 * (1.0 - 0x1p-53);
    /* Near u = 1 the log of a sum near 1 keeps its accuracy as log1p; below 1/2 the
     * sum is formed directly (1 - u would round to 1 for u = 2^-54). */
    double log_sum = u >= 0.5 ? log1p(-(1.0 - u) * -expm1(-2.0 * lobe->inv_v))
                              : log(u + (1.0 - u) * exp(-2.0 * lobe->inv_v));
    double d = fmin(2.0, -v * log_sum);
    double y = theta_r - 2.0 * proposal_component_alpha(m, c);
    double s = -(1.0 - d) * sin(y) + sqrt(d * (2.0 - d)) * cos(MARSCHNER_TWO_PI * w) * cos(y);
    return asin(s < -1.0 ? -1.0 : (s > 1.0 ? 1.0 : s));
}

int proposal_component_on(const marschner_model_t *m, int c)
{
    return c == PROPOSAL_RESIDUAL ? m->residual : m->lobe_on[c];
}

/* Each component's A_p averaged over h at the two Gauss-Legendre nodes of [0, 1]
 * and over RGB, at refraction angle theta. */
static void refracted_powers(const marschner_model_t *m, double theta, double power[4])
{
    static const double h_nodes[2] = {0.21132486540518711775, 0.78867513459481288225};
    refraction r;
    refraction_init(&r, m->params.eta, m->params.eta - 1.0, fabs(sin(theta)), cos(theta));
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) power[c] = 0.0;
    for (int j = 0; j < 2; ++j) {
        double h = h_nodes[j], cos_gi = sqrt((1.0 - h) * (1.0 + h));
        double cos_gt = refraction_cos_gamma_t(&r, cos_gi), f, tf;
        fresnel(&r, cos_gi, cos_gt, &f, &tf);
        power[MARSCHNER_LOBE_R] += 0.5 * f;
        double tt[3], trt[3], chord = path_attenuation(&r, 1, cos_gi, m->sigma_a, tt);
        path_attenuation(&r, 2, cos_gi, m->sigma_a, trt);
        for (int ch = 0; ch < 3; ++ch) {
            power[MARSCHNER_LOBE_TT] += tt[ch] / 6.0;
            power[MARSCHNER_LOBE_TRT] += trt[ch] / 6.0;
            /* The series F T / (1 - F T), with 1 - F T = (1 - F) + F (1 - T) formed
             * exactly: where it vanishes (grazing, no absorption) so does 1 - F. */
            if (!m->residual) continue;
            double x = -m->sigma_a[ch] * chord, tr = exp(x);
            double rest = tf + f * -expm1(x);
            if (rest > 0.0) power[PROPOSAL_RESIDUAL] += trt[ch] * f * tr / rest / 6.0;
        }
    }
}

/* Component c's power at refraction angle theta from the table of refracted
 * powers, linear in |theta| between its nodes. */
static double refracted_power(const proposal_table *t, int c, double theta)
{
    double x = fabs(theta) * ((PROPOSAL_REFRACTED_NODES - 1) / MARSCHNER_HALF_PI);
    int k = (int)x;
    if (k >= PROPOSAL_REFRACTED_NODES - 1) return t->refracted[PROPOSAL_REFRACTED_NODES - 1][c];
    double f = x - k;
    return (1.0 - f) * t->refracted[k][c] + f * t->refracted[k + 1][c];
}

void proposal_table_init(proposal_table *t, const marschner_model_t *m)
{
    for (int k = 0; k < PROPOSAL_REFRACTED_NODES; ++k)
        refracted_powers(m, MARSCHNER_HALF_PI * k / (PROPOSAL_REFRACTED_NODES - 1),
                         t->refracted[k]);
    /* Over the angles its N_p refracts at across its spread: theta_d = theta_r -
     * alpha -+ beta for the Gaussian, weighted 1/4, 1/2, 1/4; d'Eon's lobe refracts
     * at theta_r itself (angles.h), the same across its spread. */
    int deon = m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    for (int k = 0; k < PROPOSAL_TABLE_NODES; ++k) {
        double theta_r = MARSCHNER_PI * k / (PROPOSAL_TABLE_NODES - 1) - MARSCHNER_HALF_PI;
        for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
            if (deon) {
                t->power[k][c] = refracted_power(t, c, theta_r);
                continue;
            }
            double alpha = proposal_component_alpha(m, c), beta = proposal_component_beta(m, c);
            double centre = theta_r - alpha, sum = 0.0;
            for (int j = -1; j <= 1; ++j) {
                double theta = fmin(MARSCHNER_HALF_PI, fmax(-MARSCHNER_HALF_PI, centre + j * beta));
                sum += (j == 0 ? 0.5 : 0.25) * refracted_power(t, c, theta);
            }
            t->power[k][c] = sum;
        }
    }
}

/* Each component's power for omega_r. */
static void component_powers(const marschner_model_t *m, double theta_r, double power[4])
{
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c)
        power[c] = proposal_power_at(&m->proposal.power[0][0], c, theta_r);
}

void proposal_init(proposal *pr, const marschner_model_t *m, double theta_r)
{
    pr->theta_r = theta_r;
    pr->deon = m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    pr->uniform = 0.0;
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) pr->choice[c] = 0.0;
    if (m->kajiya_kay) return;
    double power[PROPOSAL_COMPONENTS], weight[PROPOSAL_COMPONENTS];
    component_powers(m, theta_r, power);
    /* theta_i in [-pi/2, pi/2] is theta_h in [(theta_r - pi/2) / 2, (theta_r + pi/2) / 2]. */
    double lo = 0.5 * (theta_r - MARSCHNER_HALF_PI), hi = 0.5 * (theta_r + MARSCHNER_HALF_PI);
    int any = 0, in_logs = 0;
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
        weight[c] = 0.0;
        if (!proposal_component_on(m, c) || !(power[c] > 0.0)) continue;
        any = 1;
        if (pr->deon) { /* the vMF draw covers all of [-pi/2, pi/2]: mass 1 */
            weight[c] = power[c];
            continue;
        }
        double alpha = proposal_component_alpha(m, c), beta = proposal_component_beta(m, c);
        normal_interval_init(&pr->range[c], (lo - alpha) / beta, (hi - alpha) / beta);
        weight[c] = power[c] * pr->range[c].mass;
        /* Each component's power times its lobe's mass inside the range; far out
         * in logs, the others as they are, without a log and an exp each. */
        in_logs |= proposal_weight_in_logs(pr->range[c].far, weight[c]);
    }
    if (!any) { /* no lobe carries power here (opaque, lobes off) */
        pr->uniform = 1.0;
        return;
    }
    if (in_logs) {
        double log_weight[PROPOSAL_COMPONENTS], top = -INFINITY;
        for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
            log_weight[c] = -INFINITY;
            if (!proposal_component_on(m, c) || !(power[c] > 0.0)) continue;
            double log_mass = pr->deon ? 0.0 : normal_interval_log_mass(&pr->range[c]);
            log_weight[c] = log(power[c]) + log_mass;
            if (log_weight[c] > top) top = log_weight[c];
        }
        if (!(top > -INFINITY && top < INFINITY)) {
            pr->uniform = 1.0;
            return;
        }
        for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) weight[c] = exp(log_weight[c] - top);
    }
    double total = 0.0;
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) total += weight[c];
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) pr->choice[c] = weight[c] / total;
    /* A defensive share of the uniform sphere keeps the pdf > 0 and the weight finite
     * wherever S is, far outside every lobe's draw included. */
    pr->uniform = m->elliptical ? ELLIPSE_UNIFORM_SHARE : PROPOSAL_DEFENSIVE_SHARE;
}

/* The glint component's share of the TRT azimuth from the map itself (the draw). */
static double glint_share_of(const marschner_model_t *m, const exit_map *trt)
{
    double one_minus_t, t = glint_strength(trt, &m->glint, &one_minus_t);
    return proposal_glint_share(&m->glint, t, glint_extent(trt, &m->glint));
}

/* The density in phi of h uniform on [-1, 1] through the map, as the evaluation
 * forms it (azimuthal.h): the sum of pushforward_term over the paths to phi. */
static double pushforward_density(const exit_map *map, double phi)
{
    double roots[EXIT_MAX_ROOTS], cos_roots[EXIT_MAX_ROOTS], sum = 0.0;
    int n = exit_map_roots(map, phi, roots, cos_roots);
    for (int j = 0; j < n; ++j)
        sum += pushforward_term(cos_roots[j], exit_map_slope(map, roots[j], cos_roots[j]));
    return sum;
}

/* The refraction the model's N_p uses for this pair (angles.h), with eta itself:
 * elliptical fibers take the circular proposal. */
static void proposal_refraction(const marschner_model_t *m, double theta_i, double theta_r,
                                refraction *r)
{
    double sin_n, cos_n;
    if (m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON)
        refraction_angle(1, theta_r, theta_i, &sin_n, &cos_n); /* at the eye, as eval.c */
    else
        refraction_angle(0, theta_i, theta_r, &sin_n, &cos_n);
    refraction_init(r, m->params.eta, m->params.eta - 1.0, sin_n, cos_n);
}

/* Component c's azimuthal density from the lobes' pushforward densities. */
static double component_azimuth(const marschner_model_t *m, int c, const eval_azimuths *za)
{
    if (c == PROPOSAL_RESIDUAL) return 1.0 / MARSCHNER_TWO_PI;
    if (c != MARSCHNER_LOBE_TRT) return za->bare[c];
    double q = proposal_glint_share(&m->glint, za->glint_t, za->glint_dh);
    return proposal_trt_azimuth(&m->glint, q, za->bare[c], za->az.phi, za->phi_c);
}

/* The circular fiber's azimuths as the evaluation finds them, for the components
 * drawn: R's cos(gamma_i) / 4 at phi = -2 gamma_i, TT's and TRT's pushforward. */
static void proposal_azimuths(const proposal *pr, const marschner_model_t *m, double theta_i,
                              double phi_i, double phi_r, eval_azimuths *za)
{
    za->ok = 1;
    /* as eval.c forms it: from the eye's azimuth with d'Eon's lobe (the two directions
     * exchanged), so that the roots, and the pdf, are the same to the bit */
    za->az = pr->deon ? relative_azimuth(reduce_angle(phi_r), reduce_angle(phi_i))
                      : relative_azimuth(reduce_angle(phi_i), reduce_angle(phi_r));
    refraction r;
    proposal_refraction(m, theta_i, pr->theta_r, &r);
    if (pr->choice[MARSCHNER_LOBE_R] > 0.0)
        za->bare[MARSCHNER_LOBE_R] = 0.25 * sin(0.5 * za->az.gap);
    if (pr->choice[MARSCHNER_LOBE_TT] > 0.0) {
        exit_map tt;
        exit_map_init(&tt, &r, 1, m->exact);
        za->bare[MARSCHNER_LOBE_TT] = pushforward_density(&tt, za->az.phi);
    }
    if (pr->choice[MARSCHNER_LOBE_TRT] > 0.0) {
        exit_map trt;
        exit_map_init(&trt, &r, 2, m->exact);
        za->bare[MARSCHNER_LOBE_TRT] = pushforward_density(&trt, za->az.phi);
        eval_azimuths_set_trt(za, &trt, &m->glint);
    }
}

double proposal_pdf_from(const proposal *pr, const marschner_model_t *m, double theta_i,
                         const eval_azimuths *za)
{
    double cos_i = vm_cos(theta_i); /* |theta_i| <= fl(pi/2): >= 6e-17 */
    if (m->kajiya_kay) return cos_i * INV_PI_SQUARED;
    if (pr->uniform >= 1.0) return PROPOSAL_INV_FOUR_PI;
    double theta_h = 0.5 * (theta_i + pr->theta_r), sum = 0.0;
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
        if (!(pr->choice[c] > 0.0)) continue;
        double longitudinal; /* per unit solid angle: d omega = cos theta_i d theta_i d phi_i */
        if (pr->deon) {
            longitudinal = pr->choice[c] * deon_proposal(m, c, theta_i, pr->theta_r, cos_i);
        } else {
            double beta = proposal_component_beta(m, c);
            double x = (theta_h - proposal_component_alpha(m, c)) / beta;
            const normal_interval *range = &pr->range[c];
            longitudinal = range->far ? pr->choice[c] * normal_interval_density(range, x) /
                                            (2.0 * beta * cos_i)
                                      : proposal_gaussian_longitudinal(pr->choice[c], x,
                                                                       range->mass, beta, cos_i);
        }
        if (longitudinal > 0.0) sum += longitudinal * component_azimuth(m, c, za);
    }
    return proposal_mixture(pr->uniform, sum);
}

double proposal_pdf(const proposal *pr, const marschner_model_t *m, double theta_i,
                    double phi_i, double phi_r)
{
    eval_azimuths za;
    if (!m->kajiya_kay && pr->uniform < 1.0)
        proposal_azimuths(pr, m, theta_i, phi_i, phi_r, &za);
    return proposal_pdf_from(pr, m, theta_i, &za);
}

/* The three-uniform draw (sample.h, since 1.4): TRT's choice between its glints (share
 * q, q/2 a side) and its lobe is made by u2 itself, and what u2 leaves of the part it
 * fell in, rescaled to [0, 1), draws the glint offset or h. u_choice takes u2, which
 * falls below q/2 and q exactly where the four-uniform draw's u3 would; the pair has
 * the law of two independent uniforms, so the density is the four-uniform draw's. */
static void trt_uniforms_from_one(double q, double u2, double *u_azimuth, double *u_choice)
{
    double half = 0.5 * q; /* exact */
    double rest = u2 < half ? u2 / half
                            : (u2 < q ? (u2 - half) / half : (u2 - q) / (1.0 - q));
    *u_choice = u2;
    *u_azimuth = rest < 1.0 ? rest : 0x1.fffffffffffffp-1; /* rounding can reach 1 */
}

/* The relative azimuth phi = phi_r - phi_i drawn for component c from u2 (and u3,
 * TRT's choice between its lobe and its glints, or PROPOSAL_CHOICE_FROM_U2). */
static double draw_azimuth(const marschner_model_t *m, int c, const refraction *r, double u2,
                           double u3)
{
    /* h in (-1, 1), never the grazing edge itself, where every lobe's density and S
     * vanish together: 2 u - 1 + 2^-53 does not round to +-1 for u in [0, 1). */
    double gamma = asin(2.0 * u2 - 1.0 + 0x1p-53);
    exit_map map;
    switch (c) {
    case MARSCHNER_LOBE_R:
        return -2.0 * gamma;
    case MARSCHNER_LOBE_TT:
        exit_map_init(&map, r, 1, m->exact);
        return wrap_angle(exit_map_odd(&map, gamma) + MARSCHNER_PI);
    case MARSCHNER_LOBE_TRT: {
        exit_map_init(&map, r, 2, m->exact);
        double q = glint_share_of(m, &map);
        if (u3 == PROPOSAL_CHOICE_FROM_U2) { /* the three-uniform draw */
            trt_uniforms_from_one(q, u2, &u2, &u3);
            gamma = asin(2.0 * u2 - 1.0 + 0x1p-53);
        }
        if (u3 < q) {
            double w = m->glint.width;
            normal_interval cut;
            normal_interval_init(&cut, -MARSCHNER_PI / w, MARSCHNER_PI / w);
            double d = w * normal_interval_draw(&cut, u2);
            return wrap_angle((u3 < 0.5 * q ? map.phi_c : -map.phi_c) + d);
        }
        return wrap_angle(exit_map_odd(&map, gamma) + MARSCHNER_TWO_PI);
    }
    default:
        return MARSCHNER_PI * (2.0 * u2 - 1.0);
    }
}

/* u + 1/2 modulo 1 (a Cranley-Patterson rotation by a half): it preserves the
 * uniform measure, so the density is unchanged, and takes u = 0, a low-discrepancy
 * sequence's first point, to each draw's median instead of the far edge of its
 * lobe (theta_i along the fiber, h at grazing), where S is nil. */
static double half_turn(double u)
{
    return u < 0.5 ? fmin(u + 0.5, 1.0 - 0x1p-53) : u - 0.5;
}

void proposal_draw(const proposal *pr, const marschner_model_t *m, double phi_r,
                   const double u[4], double *theta_i, double *phi_i)
{
    double phi;
    if (m->kajiya_kay) {
        /* cos theta_i / pi^2 per solid angle: sin theta_i is the x of a point uniform
         * in the unit disc, whose density (2/pi) sqrt(1 - x^2) it has. */
        *theta_i = asin(sqrt(u[1]) * cos(MARSCHNER_TWO_PI * u[2]));
        phi = MARSCHNER_PI * (2.0 * u[0] - 1.0);
    } else if (u[0] < pr->uniform) {
        *theta_i = asin(2.0 * half_turn(u[1]) - 1.0);
        phi = MARSCHNER_PI * (2.0 * half_turn(u[2]) - 1.0);
    } else {
        double v = pr->uniform > 0.0 ? (u[0] - pr->uniform) / (1.0 - pr->uniform) : u[0];
        int c = -1;
        double below = 0.0;
        for (int k = 0; k < PROPOSAL_COMPONENTS; ++k) {
            if (!(pr->choice[k] > 0.0)) continue;
            c = k; /* the last one with a share takes what rounding leaves */
            below += pr->choice[k];
            if (v < below) break;
        }
        double u1 = half_turn(u[1]), u2 = half_turn(u[2]);
        if (pr->deon) {
            /* what v leaves of component c's share is uniform again: the vMF's azimuth */
            double rest = (v - (below - pr->choice[c])) / pr->choice[c];
            *theta_i = deon_draw(m, c, pr->theta_r, u1, rest < 0.0 ? 0.0 : (rest >= 1.0 ? 0.0 : rest));
        } else {
            double x = normal_interval_draw(&pr->range[c], u1);
            double theta_h = proposal_component_alpha(m, c) + proposal_component_beta(m, c) * x;
            double t = 2.0 * theta_h - pr->theta_r;
            *theta_i = t < -MARSCHNER_HALF_PI ? -MARSCHNER_HALF_PI
                                              : (t > MARSCHNER_HALF_PI ? MARSCHNER_HALF_PI : t);
        }
        refraction r; /* the exit maps' alone (TT, TRT): R's and the residual's take none */
        if (c == MARSCHNER_LOBE_TT || c == MARSCHNER_LOBE_TRT)
            proposal_refraction(m, *theta_i, pr->theta_r, &r);
        phi = draw_azimuth(m, c, &r, u2, u[3]);
    }
    *phi_i = wrap_angle(reduce_angle(phi_r) - phi);
}

void proposal_draw3(const proposal *pr, const marschner_model_t *m, double phi_r,
                    const double u[3], double *theta_i, double *phi_i)
{
    const double four[4] = {u[0], u[1], u[2], PROPOSAL_CHOICE_FROM_U2};
    proposal_draw(pr, m, phi_r, four, theta_i, phi_i);
}

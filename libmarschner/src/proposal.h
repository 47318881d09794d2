/* The density the sampler draws omega_i from, given omega_r (docs/sampling.md): a
 * mixture over the model's lobes, each a truncated Gaussian in theta_h times the
 * azimuth that a uniform offset h across the fiber takes through the lobe's
 * exit-angle map. Sampling (sample.c) and the pdf calls both use it, so the pdf
 * is the density of what was drawn. Internal. */
#ifndef MARSCHNER_PROPOSAL_H
#define MARSCHNER_PROPOSAL_H

#include "marschner/model.h"

#include "azimuthal.h"
#include "eval_internal.h"
#include "longitudinal.h"
#include "normal.h"
#include "numeric.h"

/* The mixture's components: the three lobes and the p >= 3 residual. */
enum { PROPOSAL_RESIDUAL = 3, PROPOSAL_COMPONENTS = 4 };

/* Nodes of the power tables: even in the refraction angle from 0 to pi/2, and in
 * theta_r from -pi/2 to pi/2. */
#define PROPOSAL_REFRACTED_NODES 17
#define PROPOSAL_TABLE_NODES 33

/* What the lobe choice weighs, made with the model (42 000 instructions): each component's
 * power (its A_p over h, RGB-averaged) against the angle its N_p refracts at, and
 * from it, averaged over the angles across the lobe, against theta_r. */
typedef struct proposal_table {
    double refracted[PROPOSAL_REFRACTED_NODES][PROPOSAL_COMPONENTS];
    double power[PROPOSAL_TABLE_NODES][PROPOSAL_COMPONENTS];
} proposal_table;

/* What depends on theta_r alone: which component is drawn how often, and how.
 * The Gaussian lobes draw theta_h from g(beta; theta_h - alpha) cut to the range
 * theta_i allows; d'Eon's draw theta_i from M(theta_i, theta_r - 2 alpha) cos theta_i
 * (his lobe with the shift moved onto theta_r), exactly as pbrt-v3 does: the
 * projection of a von Mises-Fisher direction. */
typedef struct proposal {
    double theta_r;
    int deon;
    double choice[PROPOSAL_COMPONENTS]; /* probability of each component */
    normal_interval range[PROPOSAL_COMPONENTS]; /* Gaussian: the theta_h range, standardised */
    double uniform;                     /* the uniform sphere's share (defensive, elliptical) */
} proposal;

/* The uniform sphere's density per unit solid angle, 1 / (4 pi). */
#define PROPOSAL_INV_FOUR_PI 0.07957747154594766788
/* The uniform sphere's share of the proposal of a circular fiber (proposal.c). */
#define PROPOSAL_DEFENSIVE_SHARE 0x1p-12
/* Below it a component's weight (power times mass) is taken in logs. */
#define PROPOSAL_WEIGHT_IN_LOGS 0x1p-900
/* The glint component's share of TRT from its power G against the lobe's (about
 * 1 in h): G / (1 + G). For conserved glints G is taken as half the strength t. */
#define PROPOSAL_CONSERVED_GLINT_POWER 0.5

/* The pieces of the mixture's density shared by the scalar path (proposal.c) and
 * the lanes (simd/pdf_kernel.c), branch-free, so that both run the same operations. */

/* Whether a component's weight w = power * mass (its range far or not) is to be taken
 * in logs: a lobe 38 widths outside the range has a mass of 1e-314, which must
 * neither vanish nor, alone, divide its density into an overflow. */
VM_INLINE int proposal_weight_in_logs(int far, double w)
{
    return far | !(w >= PROPOSAL_WEIGHT_IN_LOGS);
}

/* The mixture's density from its lobes' sum and the uniform sphere's share. */
VM_INLINE double proposal_mixture(double uniform, double sum)
{
    return (1.0 - uniform) * sum + uniform * PROPOSAL_INV_FOUR_PI;
}

/* Component c's power at theta_r: the table (power, proposal_table's as one flat
 * array, so that a lane loop gathers from it), linear in theta_r between nodes. */
VM_INLINE double proposal_power_at(const double *power, int c, double theta_r)
{
    double x = (theta_r + MARSCHNER_HALF_PI) * ((PROPOSAL_TABLE_NODES - 1) / MARSCHNER_PI);
    int k = (int)x; /* theta_r >= -fl(pi/2) > -pi/2: k >= 0 */
    k = k > PROPOSAL_TABLE_NODES - 2 ? PROPOSAL_TABLE_NODES - 2 : k;
    double f = x - k;
    int at = k * PROPOSAL_COMPONENTS + c;
    return (1.0 - f) * power[at] + f * power[at + PROPOSAL_COMPONENTS];
}

/* The glint component's share of the TRT azimuth, from its map's glint strength t
 * and extent dh (eval_azimuths). */
VM_INLINE double proposal_glint_share(const glint_params *g, double t, double dh)
{
    double scaled = 2.0 * t * g->scale * dh, conserved = PROPOSAL_CONSERVED_GLINT_POWER * t;
    double power = g->conserve ? conserved : scaled; /* both formed: no load under a branch */
    return t > 0.0 ? power / (1.0 + power) : 0.0;
}

/* The wrapped glint offset's density: a Gaussian of width w_c cut to [-pi, pi]. */
VM_INLINE double proposal_glint_offset_density(const glint_params *g, double d)
{
    return 2.0 * g->norm * g->inv_two_erf * vm_exp(-d * d * g->inv_two_var);
}

/* TRT's azimuthal density: its lobe's pushforward density bare (share 1 - q) and
 * the glints about -+phi_c (q/2 each), phi and phi_c in [-pi, pi]. */
VM_INLINE double proposal_trt_azimuth(const glint_params *g, double q, double bare,
                                      double phi, double phi_c)
{
    double density = (1.0 - q) * bare;
    double glints = 0.5 * q * (proposal_glint_offset_density(g, wrap_once(phi - phi_c)) +
                               proposal_glint_offset_density(g, wrap_once(phi + phi_c)));
    return q > 0.0 ? density + glints : density;
}

/* A Gaussian component's density per unit solid angle of theta_i (share choice,
 * theta_h standardised as x, mass of its range): theta_i = 2 (alpha + beta x) -
 * theta_r, so d theta_i = 2 beta dx, and d omega = cos theta_i d theta_i d phi_i. */
VM_INLINE double proposal_gaussian_longitudinal(double choice, double x, double mass,
                                                double beta, double cos_i)
{
    return choice * normal_near_density(x, mass) / (2.0 * beta * cos_i);
}

/* Component c's shift and width (the residual's: 0 and beta_TRT) and whether the
 * model computes it. */
double proposal_component_alpha(const marschner_model_t *m, int c);
double proposal_component_beta(const marschner_model_t *m, int c);
int proposal_component_on(const marschner_model_t *m, int c);

/* Component c's d'Eon lobe without its shift (the shift moves onto theta_r). */
void proposal_deon_lobe(const marschner_model_t *m, int c, longitudinal_lobe *unshifted);

/* d'Eon's M(theta_i, theta_a), theta_a = theta_r - 2 alpha, of the unshifted lobe: the
 * density of the vMF draw per unit solid angle (his lobe is symmetric in its angles);
 * cos_i = cos theta_i. */
VM_INLINE double proposal_deon_longitudinal(const longitudinal_lobe *unshifted, double theta_a,
                                            double theta_i, double cos_i)
{
    double sa, ca, sh, ch, sd, cd, cb;
    longitudinal_deon_angles(theta_a, theta_i, &sa, &ca, &sh, &ch, &sd, &cd, &cb);
    return longitudinal_deon_terms(unshifted, sa, ca, sh, ch, sd, cd, cos_i);
}

/* Fills the table of a Marschner-kind model m (its params and sigma_a set). */
void proposal_table_init(proposal_table *t, const marschner_model_t *m);

void proposal_init(proposal *pr, const marschner_model_t *m, double theta_r);

/* The density per unit solid angle of omega_i (theta_i, phi_i) for the omega_r of
 * pr (theta_r, phi_r): > 0 wherever S is. */
double proposal_pdf(const proposal *pr, const marschner_model_t *m, double theta_i,
                    double phi_i, double phi_r);

/* The same from the pushforward densities an evaluation at the pair found
 * (eval_item_azimuths, za->ok set): bit for bit proposal_pdf's value, without
 * finding the exit-map roots again. */
double proposal_pdf_from(const proposal *pr, const marschner_model_t *m, double theta_i,
                         const eval_azimuths *za);

/* Draws (theta_i, phi_i) from four uniforms in [0, 1); phi_i in (-pi, pi]. */
void proposal_draw(const proposal *pr, const marschner_model_t *m, double phi_r,
                   const double u[4], double *theta_i, double *phi_i);

/* The same from three uniforms in [0, 1) (sample.h's three-uniform calls): TRT's
 * choice between its lobe and its glints comes from u[2], whose remainder then draws
 * the azimuth; the density is proposal_draw's. It passes proposal_draw this value as
 * u[3], which no checked uniform can be. */
#define PROPOSAL_CHOICE_FROM_U2 (-1.0)
void proposal_draw3(const proposal *pr, const marschner_model_t *m, double phi_r,
                    const double u[3], double *theta_i, double *phi_i);

#endif /* MARSCHNER_PROPOSAL_H */

/* The sampler's proposal and density in lanes: proposal_init and proposal_pdf_from
 * (proposal.c) for a circular fiber, from proposal.h's shared pieces in the same
 * operations, so that a lane's proposal and pdf are the scalar path's to the bit, and
 * a batch narrower than a vector can take the scalar path (sample.c). A lane the
 * pieces do not cover (a lobe's range past NORMAL_FAR, a weight taken in logs, no
 * lobe with power; for the pdf also an evaluation without azimuths) takes the scalar
 * path after its block. Each component the model computes has lane loops of its own,
 * so that a model pays for the lobes it has. Compiled once per instruction set
 * (libmarschner/meson.build). Internal. */

/* d'Eon's i0e rounded as the scalar path rounds it, unfused (longitudinal.h): the
 * same bits, at 12 % more of its instructions. */
#define MARSCHNER_I0E_UNFUSED

#include <math.h>
#include <stddef.h>

#include "eval_internal.h"
#include "kernels.h"
#include "model_internal.h"
#include "normal.h"
#include "proposal.h"

#include "lane_loop.h"

/* What the lanes take of the model: each component's switch, shift and width, and
 * with d'Eon's lobe each one's unshifted lobe. */
typedef struct components {
    int on[PROPOSAL_COMPONENTS], deon;
    double alpha[PROPOSAL_COMPONENTS], beta[PROPOSAL_COMPONENTS];
    longitudinal_lobe unshifted[PROPOSAL_COMPONENTS];
} components;

static void components_of(const marschner_model_t *m, components *k)
{
    k->deon = m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
        k->on[c] = proposal_component_on(m, c);
        k->alpha[c] = proposal_component_alpha(m, c);
        k->beta[c] = proposal_component_beta(m, c);
        if (k->deon) proposal_deon_lobe(m, c, &k->unshifted[c]);
    }
}

/* proposal_init of n items; pr[i] as it fills it, to the bit. */
static void proposal_init_lanes(const marschner_model_t *m, size_t n, const double *theta_r,
                                proposal *pr)
{
    components k;
    components_of(m, &k);
    const double *table = &m->proposal.power[0][0];
    double tr[BLOCK], weight[PROPOSAL_COMPONENTS][BLOCK], lower[PROPOSAL_COMPONENTS][BLOCK],
        upper[PROPOSAL_COMPONENTS][BLOCK], mass[PROPOSAL_COMPONENTS][BLOCK],
        a_arr[PROPOSAL_COMPONENTS][BLOCK], b_arr[PROPOSAL_COMPONENTS][BLOCK], scalar[BLOCK],
        any[BLOCK], total[BLOCK];
    for (size_t first = 0; first < n; first += BLOCK) {
        size_t nb = n - first < BLOCK ? n - first : BLOCK;
        const int lanes = LANES_OF(nb);
        for (size_t l = 0; l < nb; ++l) tr[l] = theta_r[first + l];
        LANES {
            scalar[l] = 0.0;
            any[l] = 0.0;
        }
        for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
            if (!k.on[c]) {
                LANES { weight[c][l] = 0.0; }
                continue;
            }
            const double alpha = k.alpha[c], beta = k.beta[c];
            double *w_c = weight[c], *lo_c = lower[c], *up_c = upper[c], *mass_c = mass[c],
                   *a_c = a_arr[c], *b_c = b_arr[c];
            if (k.deon) LANES { /* the vMF draw covers all of [-pi/2, pi/2]: mass 1 */
                double power = proposal_power_at(table, c, tr[l]);
                int has = power > 0.0;
                any[l] = has ? 1.0 : any[l];
                w_c[l] = has ? power : 0.0;
            }
            if (!k.deon) LANES {
                /* theta_i in [-pi/2, pi/2] is theta_h in [(theta_r - pi/2) / 2,
                 * (theta_r + pi/2) / 2] */
                double lo = 0.5 * (tr[l] - MARSCHNER_HALF_PI);
                double hi = 0.5 * (tr[l] + MARSCHNER_HALF_PI);
                double power = proposal_power_at(table, c, tr[l]);
                double a = (lo - alpha) / beta, b = (hi - alpha) / beta;
                double below, above, ms;
                normal_near_masses(a, b, normal_tail(fabs(a)), normal_tail(fabs(b)), &below,
                                   &above, &ms);
                int has = power > 0.0;
                double w = power * ms;
                int in_logs = proposal_weight_in_logs(normal_is_far(a, b), w);
                scalar[l] = (has & in_logs) ? 1.0 : scalar[l];
                any[l] = has ? 1.0 : any[l];
                w_c[l] = has ? w : 0.0;
                lo_c[l] = below;
                up_c[l] = above;
                mass_c[l] = ms;
                a_c[l] = a;
                b_c[l] = b;
            }
        }
        LANES { total[l] = 0.0; }
        for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
            const double *w_c = weight[c];
            LANES { total[l] += w_c[l]; }
        }
        for (size_t l = 0; l < nb; ++l) {
            proposal *p = pr + first + l;
            if (scalar[l] != 0.0 || any[l] == 0.0) {
                proposal_init(p, m, tr[l]);
                continue;
            }
            p->theta_r = tr[l];
            p->deon = k.deon;
            for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
                p->choice[c] = weight[c][l] / total[l];
                if (!k.on[c] || k.deon) continue;
                normal_interval *r = &p->range[c];
                r->a = a_arr[c][l];
                r->b = b_arr[c][l];
                r->lower = lower[c][l];
                r->upper = upper[c][l];
                r->mass = mass[c][l];
                r->far = 0;
                r->x0 = r->m = 0.0;
                r->log_mass = NAN;
            }
            p->uniform = PROPOSAL_DEFENSIVE_SHARE;
        }
    }
}

/* proposal_pdf_from of n items from their proposals (proposal_init's or the lanes')
 * and the azimuths an evaluation found; to the bit. */
static void proposal_pdf_lanes(const marschner_model_t *m, size_t n, const double *theta_i,
                               const double *phi_i, const double *phi_r,
                               const eval_azimuths *za, const proposal *pr, double *pdf)
{
    components k;
    components_of(m, &k);
    const glint_params *g = &m->glint;
    double ti[BLOCK], theta_h[BLOCK], cos_i[BLOCK], sum[BLOCK], out[BLOCK], scalar[BLOCK];
    double choice[BLOCK], mass[BLOCK], azimuth[BLOCK], longitudinal[BLOCK], tr[BLOCK];
    double phi[BLOCK], phi_c[BLOCK], glint_t[BLOCK], glint_dh[BLOCK];
    for (size_t first = 0; first < n; first += BLOCK) {
        size_t nb = n - first < BLOCK ? n - first : BLOCK;
        const int lanes = LANES_OF(nb);
        for (size_t l = 0; l < nb; ++l) {
            const proposal *p = pr + first + l;
            const eval_azimuths *z = za + first + l;
            int covered = z->ok && p->uniform == PROPOSAL_DEFENSIVE_SHARE;
            for (int c = 0; c < PROPOSAL_COMPONENTS && !k.deon; ++c)
                covered &= !(p->choice[c] > 0.0) || !p->range[c].far;
            scalar[l] = covered ? 0.0 : 1.0;
            ti[l] = theta_i[first + l];
            tr[l] = p->theta_r;
            theta_h[l] = 0.5 * (ti[l] + p->theta_r);
        }
        LANES {
            cos_i[l] = vm_cos(ti[l]);
            sum[l] = 0.0;
        }
        for (int c = 0; c < PROPOSAL_COMPONENTS; ++c) {
            if (!k.on[c]) continue; /* choice 0: never summed */
            for (size_t l = 0; l < nb; ++l) {
                const proposal *p = pr + first + l;
                const eval_azimuths *z = za + first + l;
                int usable = scalar[l] == 0.0;
                choice[l] = p->choice[c];
                /* a range is set where its component has a share (proposal_init) */
                mass[l] = usable && !k.deon && choice[l] > 0.0 ? p->range[c].mass : 1.0;
                if (c < MARSCHNER_LOBE_COUNT) azimuth[l] = usable ? z->bare[c] : 0.0;
                if (c == MARSCHNER_LOBE_TRT) {
                    phi[l] = usable ? z->az.phi : 0.0;
                    phi_c[l] = usable ? z->phi_c : 0.0;
                    glint_t[l] = usable ? z->glint_t : 0.0;
                    glint_dh[l] = usable ? z->glint_dh : 0.0;
                }
            }
            const double alpha = k.alpha[c], beta = k.beta[c];
            if (c == MARSCHNER_LOBE_TRT) LANES {
                double q = proposal_glint_share(g, glint_t[l], glint_dh[l]);
                azimuth[l] = proposal_trt_azimuth(g, q, azimuth[l], phi[l], phi_c[l]);
            }
            /* per unit solid angle: d omega = cos theta_i d theta_i d phi_i */
            const longitudinal_lobe *unshifted = &k.unshifted[c];
            if (k.deon) LANES {
                longitudinal[l] = choice[l] * proposal_deon_longitudinal(unshifted,
                                                                         tr[l] - 2.0 * alpha,
                                                                         ti[l], cos_i[l]);
            }
            if (!k.deon) LANES {
                double x = (theta_h[l] - alpha) / beta;
                longitudinal[l] =
                    proposal_gaussian_longitudinal(choice[l], x, mass[l], beta, cos_i[l]);
            }
            LANES {
                double az = c == PROPOSAL_RESIDUAL ? 1.0 / MARSCHNER_TWO_PI : azimuth[l];
                sum[l] = ((choice[l] > 0.0) & (longitudinal[l] > 0.0))
                             ? sum[l] + longitudinal[l] * az
                             : sum[l];
            }
        }
        LANES {
            out[l] = proposal_mixture(PROPOSAL_DEFENSIVE_SHARE, sum[l]);
        }
        for (size_t l = 0; l < nb; ++l) {
            size_t i = first + l;
            if (scalar[l] == 0.0)
                pdf[i] = out[l];
            else
                pdf[i] = za[i].ok ? proposal_pdf_from(&pr[i], m, theta_i[i], &za[i])
                                  : proposal_pdf(&pr[i], m, theta_i[i], phi_i[i], phi_r[i]);
        }
    }
}

const proposal_kernel ISA_NAME(proposal_kernel) = {proposal_init_lanes, proposal_pdf_lanes};

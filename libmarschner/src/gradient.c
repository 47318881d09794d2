/* d S / d parameter (gradient.h): analytic where S is a closed form in the
 * parameter, a difference of re-created models where the parameter moves the
 * exit-angle roots. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "marschner/gradient.h"
#include "eval_internal.h"
#include "model_internal.h"

/* The parameters taken by differences, and the field that holds each. */
static const int difference_params[] = {MARSCHNER_PARAM_ETA, MARSCHNER_PARAM_ECCENTRICITY,
                                        MARSCHNER_PARAM_GLINT_WIDTH, MARSCHNER_PARAM_GLINT_FADE,
                                        MARSCHNER_PARAM_GLINT_LIMIT};
#define DIFFERENCE_COUNT (sizeof difference_params / sizeof difference_params[0])

static double *param_field(marschner_params_t *p, int k)
{
    switch (k) {
    case MARSCHNER_PARAM_ETA: return &p->eta;
    case MARSCHNER_PARAM_ECCENTRICITY: return &p->eccentricity;
    case MARSCHNER_PARAM_GLINT_WIDTH: return &p->glint_width;
    case MARSCHNER_PARAM_GLINT_FADE: return &p->glint_fade;
    default: return &p->glint_limit;
    }
}

/* f'(x) ~ w0 f(x) + w1 f(x + t1) + w2 f(x + t2): the derivative at 0 of the
 * parabola through the three nodes (central when t2 = -t1, then w0 = 0). */
typedef struct difference {
    int k;
    marschner_model_t *model[2];
    marschner_model_t *center; /* f(x) by another path than the item's, or NULL */
    double w0, w[2];
} difference;

static marschner_result_t model_at(const marschner_model_t *base, int k, double value,
                                   marschner_model_t **out)
{
    marschner_params_t p = base->params;
    *param_field(&p, k) = value;
    return marschner_model_create(&p, out);
}

static void difference_free(difference *d)
{
    marschner_model_destroy(d->model[0]);
    marschner_model_destroy(d->model[1]);
    marschner_model_destroy(d->center);
    d->model[0] = d->model[1] = d->center = NULL;
}

/* Nodes x + h and x - h, or, where one leaves the accepted range, two on the
 * side that stays inside. */
static marschner_result_t difference_init(difference *d, const marschner_model_t *base, int k)
{
    marschner_params_t p = base->params;
    double x = *param_field(&p, k);
    double h = ldexp(fabs(x), -17); /* ~cbrt(DBL_EPSILON) |x|; every such x is > 0 */
    d->k = k;
    d->model[0] = d->model[1] = d->center = NULL;
    double nodes[2][2] = {{x + h, x - h}, {x - h, x - 2.0 * h}};
    double alt[2] = {x + h, x + 2.0 * h};
    marschner_result_t rc = MARSCHNER_SUCCESS;
    double x1 = 0.0, x2 = 0.0;
    for (int attempt = 0; attempt < 3; ++attempt) {
        x1 = attempt < 2 ? nodes[attempt][0] : alt[0];
        x2 = attempt < 2 ? nodes[attempt][1] : alt[1];
        rc = model_at(base, k, x1, &d->model[0]);
        if (rc == MARSCHNER_SUCCESS) rc = model_at(base, k, x2, &d->model[1]);
        if (rc == MARSCHNER_SUCCESS) break;
        difference_free(d);
        if (rc == MARSCHNER_ERROR_OUT_OF_MEMORY) return rc;
    }
    if (rc != MARSCHNER_SUCCESS) return rc;
    /* The nodes as stored, relative to x (exact differences: Sterbenz). */
    double t1 = x1 - x, t2 = x2 - x;
    if (t1 > 0.0 && t2 < 0.0) { /* central: leave f(x) out even where t1 != -t2 by rounding */
        d->w0 = 0.0;
        d->w[0] = 1.0 / (t1 - t2);
        d->w[1] = -d->w[0];
        return MARSCHNER_SUCCESS;
    }
    d->w0 = -(t1 + t2) / (t1 * t2);
    d->w[0] = -t2 / (t1 * (t1 - t2));
    d->w[1] = -t1 / (t2 * (t2 - t1));
    /* d/da at a = 1 in exact mode: the nodes below are traced ellipses, so f(1) is
     * traced too (the same circle to ~1e-8, which a difference would amplify). */
    if (k == MARSCHNER_PARAM_ECCENTRICITY && base->exact &&
        (base->params.features & MARSCHNER_FEATURE_ECCENTRICITY)) {
        rc = model_at(base, k, x, &d->center);
        if (rc != MARSCHNER_SUCCESS) {
            difference_free(d);
            return rc;
        }
        d->center->ellipse_exact = 1;
    }
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_eval_gradient_batch(const marschner_model_t *model, size_t n,
                                                 const double *theta_i, const double *phi_i,
                                                 const double *theta_r, const double *phi_r,
                                                 uint32_t wanted, double *rgb, double *grad)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    /* The analytic alpha and beta derivatives are the Gaussian's. */
    if (!model->kajiya_kay && model->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON)
        return MARSCHNER_ERROR_UNSUPPORTED_OPTION;
    if (n == 0) return MARSCHNER_SUCCESS;
    wanted &= MARSCHNER_PARAM_ALL;
    if (!theta_i || !phi_i || !theta_r || !phi_r || (wanted && !grad))
        return MARSCHNER_ERROR_NULL_ARGUMENT;
    for (size_t i = 0; i < n; ++i)
        if (!eval_angles_ok(theta_i[i], phi_i[i], theta_r[i], phi_r[i]))
            return MARSCHNER_ERROR_INVALID_ANGLE;

    difference diffs[DIFFERENCE_COUNT];
    size_t n_diffs = 0;
    for (size_t j = 0; j < DIFFERENCE_COUNT; ++j) {
        if (!(wanted & MARSCHNER_PARAM_BIT(difference_params[j]))) continue;
        if (model->kajiya_kay) continue; /* written as 0 below */
        marschner_result_t rc = difference_init(&diffs[n_diffs], model, difference_params[j]);
        if (rc != MARSCHNER_SUCCESS) {
            for (size_t q = 0; q < n_diffs; ++q) difference_free(&diffs[q]);
            return rc;
        }
        ++n_diffs;
    }

    const marschner_params_t *p = &model->params;
    for (size_t i = 0; i < n; ++i) {
        double s[3], lobes[9];
        eval_derivatives d;
        eval_item(model, theta_i[i], phi_i[i], theta_r[i], phi_r[i], s, lobes, &d);
        if (rgb && !model->block_kernel) memcpy(rgb + 3 * i, s, sizeof s);
        if (!wanted) continue;
        double theta_h = 0.5 * (theta_i[i] + theta_r[i]);
        for (int c = 0; c < 3; ++c) {
            double *g = grad + (3 * i + (size_t)c) * MARSCHNER_PARAM_COUNT;
            for (int l = 0; l < MARSCHNER_LOBE_COUNT; ++l) {
                /* S_p = g(beta; theta_h - alpha) N_p / cos^2: d/d alpha = S_p x / beta^2,
                 * d/d beta = S_p (x^2 - beta^2) / beta^3, x = theta_h - alpha. */
                double beta = p->beta[l], x = theta_h - p->alpha[l];
                double share = model->kajiya_kay ? 0.0 : lobes[3 * l + c];
                /* The residual in TRT's entry has its own M, at alpha 0 with beta_TRT. */
                double res = l == MARSCHNER_LOBE_TRT ? d.residual[c] : 0.0;
                if (res != 0.0) share = model->lobe_on[l] ? share - res : 0.0;
                if (wanted & MARSCHNER_PARAM_BIT(MARSCHNER_PARAM_ALPHA_R + l))
                    g[MARSCHNER_PARAM_ALPHA_R + l] = share * x / (beta * beta);
                if (wanted & MARSCHNER_PARAM_BIT(MARSCHNER_PARAM_BETA_R + l))
                    g[MARSCHNER_PARAM_BETA_R + l] =
                        share * ((x - beta) * (x + beta)) / (beta * beta * beta) +
                        res * ((theta_h - beta) * (theta_h + beta)) / (beta * beta * beta);
            }
            /* sigma_a of channel c moves channel c only. */
            for (int q = 0; q < 3; ++q)
                if (wanted & MARSCHNER_PARAM_BIT(MARSCHNER_PARAM_SIGMA_A_R + q))
                    g[MARSCHNER_PARAM_SIGMA_A_R + q] =
                        q == c ? d.sigma_a[3 * MARSCHNER_LOBE_TT + c] +
                                     d.sigma_a[3 * MARSCHNER_LOBE_TRT + c]
                               : 0.0;
            if (wanted & MARSCHNER_PARAM_BIT(MARSCHNER_PARAM_GLINT_SCALE))
                g[MARSCHNER_PARAM_GLINT_SCALE] = d.glint_scale[c];
        }
        for (int c = 0; c < 3 && model->kajiya_kay; ++c) /* S depends on none of them */
            for (size_t j = 0; j < DIFFERENCE_COUNT; ++j)
                if (wanted & MARSCHNER_PARAM_BIT(difference_params[j]))
                    grad[(3 * i + (size_t)c) * MARSCHNER_PARAM_COUNT +
                         (size_t)difference_params[j]] = 0.0;
        for (size_t j = 0; j < n_diffs; ++j) {
            double f[3][3];
            for (int m = 0; m < 2; ++m)
                eval_item(diffs[j].model[m], theta_i[i], phi_i[i], theta_r[i], phi_r[i], f[m],
                          NULL, NULL);
            const double *f0 = s;
            if (diffs[j].center) {
                eval_item(diffs[j].center, theta_i[i], phi_i[i], theta_r[i], phi_r[i], f[2],
                          NULL, NULL);
                f0 = f[2];
            }
            for (int c = 0; c < 3; ++c)
                grad[(3 * i + (size_t)c) * MARSCHNER_PARAM_COUNT + (size_t)diffs[j].k] =
                    diffs[j].w0 * f0[c] + diffs[j].w[0] * f[0][c] + diffs[j].w[1] * f[1][c];
        }
    }
    for (size_t j = 0; j < n_diffs; ++j) difference_free(&diffs[j]);
    /* S as the eval call gives it, bit for bit, where that runs a vector kernel
     * (eval_block); the derivatives above are the scalar path's. */
    if (rgb && model->block_kernel) eval_block(model, n, theta_i, phi_i, theta_r, phi_r, rgb, NULL);
    return MARSCHNER_SUCCESS;
}

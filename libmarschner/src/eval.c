/* Evaluation: S = sum_p M_p(theta_h) N_p(phi) / cos^2(theta_d) (or d'Eon's
 * 2 sum_p M_p(theta_i, theta_r) N_p(phi) / cos theta_r) from angles; from vectors
 * in a fiber frame in eval_dirs.c. */
#include <math.h>
#include <stddef.h>

#include "marschner/eval.h"
#include "angles.h"
#include "eval_internal.h"
#include "frame.h"
#include "model_internal.h"
#include "numeric.h"
#include "power.h"

/* The Kajiya-Kay baseline: S = K_d + K_s sin^p(T, H) (eval.h). */
static void eval_kajiya_kay(const marschner_model_t *m, double theta_i, double theta_r,
                            azimuth az, double *rgb, double *lobes)
{
    /* (L + V) across the fiber has squared length perp, along it `along`:
     * perp = (cos ti - cos tr)^2 + 2 cos ti cos tr (1 + cos phi) and
     * along = sin ti + sin tr, written in theta_h, theta_d and pi - |phi| so that
     * nothing cancels where L -> -V. */
    double sh = sin(0.5 * (theta_i + theta_r)), sd = sin(0.5 * (theta_r - theta_i));
    double cd = cos(0.5 * (theta_r - theta_i)), sg = sin(0.5 * az.gap);
    double ci = cos(theta_i), cr = cos(theta_r);
    double perp = 4.0 * (sh * sh * sd * sd + ci * cr * sg * sg);
    double along = 2.0 * sh * cd;
    double total = perp + along * along;
    /* L = -V leaves H undefined; its limit along the specular cone is sin = 1. */
    double sin2 = total > 0.0 ? perp / total : 1.0;
    double spec = pow(sin2, 0.5 * m->params.kk_exponent);
    for (int c = 0; c < 3; ++c) {
        double s = m->params.kk_specular[c] * spec, d = m->params.kk_diffuse[c];
        rgb[c] = s + d;
        if (lobes) {
            lobes[3 * MARSCHNER_LOBE_R + c] = s;
            lobes[3 * MARSCHNER_LOBE_TT + c] = d;
            lobes[3 * MARSCHNER_LOBE_TRT + c] = 0.0;
        }
    }
}

/* N_p of a circular fiber, or of an elliptical one through the paper's
 * eta*(phi_h) in TRT (the cubic's approximation). */
static void eval_circle_or_eta_star(const marschner_model_t *m, const refraction *r, double pi_r,
                                    double sin_n, double cos_n, azimuth az,
                                    double n[][3], azimuthal_derivatives *dn, int want_d,
                                    eval_azimuths *za)
{
    double phi = az.phi;
    if (za) {
        za->ok = !m->elliptical; /* eta*(phi_h) is not the circular proposal's map */
        za->az = az;
    }
    if (m->lobe_on[MARSCHNER_LOBE_R]) {
        double nr = azimuthal_r(r, az.gap);
        n[MARSCHNER_LOBE_R][0] = n[MARSCHNER_LOBE_R][1] = n[MARSCHNER_LOBE_R][2] = nr;
        if (za) za->bare[MARSCHNER_LOBE_R] = 0.25 * sin(0.5 * az.gap);
    }
    if (m->lobe_on[MARSCHNER_LOBE_TT]) {
        exit_map tt;
        exit_map_init(&tt, r, 1, m->exact);
        azimuthal_tt(&tt, r, phi, m->sigma_a, n[MARSCHNER_LOBE_TT],
                     want_d ? &dn[MARSCHNER_LOBE_TT] : NULL,
                     za ? &za->bare[MARSCHNER_LOBE_TT] : NULL);
    }
    if (m->lobe_on[MARSCHNER_LOBE_TRT]) {
        const refraction *r_map = r;
        refraction r_star;
        if (m->elliptical) {
            /* TRT's exit angles see the paper's eta*, taken at the azimuth pi_r of the
             * beam (the light; the eye with d'Eon's lobe) from v, the major axis, not at
             * the paper's phi_h: a map that moves with the other direction does not
             * keep its power over it (0.68-1.63 of the traced ellipse's; 0.95-1.06
             * so, test_ellipse_energy). The formula measures its angle from the minor
             * axis, so it takes pi_r - pi/2: 1 - cos(2 pi_r - pi) = 2 cos^2 pi_r, and
             * light along the major axis meets the tight end of the ellipse, eta*_2.
             * Its Fresnel factors and chords stay eta's (r): eta* places the
             * caustics, it is not the fiber's index. */
            double ch = cos(pi_r);
            double star_minus_1 = (m->params.eta - 1.0) *
                                  (m->eta_star_b_min + 2.0 * ch * ch * m->eta_star_b_span);
            refraction_init(&r_star, 1.0 + star_minus_1, star_minus_1, sin_n, cos_n);
            r_map = &r_star;
        }
        exit_map trt;
        exit_map_init(&trt, r_map, 2, m->exact);
        azimuthal_trt(&trt, r, phi, m->sigma_a, &m->glint, n[MARSCHNER_LOBE_TRT],
                      want_d ? &dn[MARSCHNER_LOBE_TRT] : NULL,
                      za ? &za->bare[MARSCHNER_LOBE_TRT] : NULL);
        if (m->elliptical) {
            /* its power the traced ellipse's for the beam from pi_r (power.h) */
            double scale[3];
            ellipse_trt_scale(&m->residual_ellipse, sin_n, cos_n, pi_r, scale);
            for (int c = 0; c < 3; ++c) {
                n[MARSCHNER_LOBE_TRT][c] *= scale[c];
                if (want_d) {
                    dn[MARSCHNER_LOBE_TRT].sigma_a[c] *= scale[c];
                    dn[MARSCHNER_LOBE_TRT].glint_scale[c] *= scale[c];
                }
            }
        }
        if (za) za->trt = trt;
    }
}

/* N_p of an elliptical fiber from the exact 2D trace of its cross section, light
 * from phi_i (exit_ellipse.h): R in closed form, TT and TRT from their maps. */
static void eval_ellipse(const marschner_model_t *m, const refraction *r, double pi_r,
                         azimuth az, double n[][3], azimuthal_derivatives *dn, int want_d)
{
    double A = m->axis_major, B = m->axis_minor;
    if (m->lobe_on[MARSCHNER_LOBE_R]) {
        double nr = ellipse_r(r, A, B, pi_r, az.phi, az.gap);
        n[MARSCHNER_LOBE_R][0] = n[MARSCHNER_LOBE_R][1] = n[MARSCHNER_LOBE_R][2] = nr;
    }
    ellipse_map map;
    if (m->lobe_on[MARSCHNER_LOBE_TT]) {
        ellipse_map_init(&map, r, 1, A, B, pi_r);
        azimuthal_ellipse_tt(&map, az.phi, m->sigma_a, n[MARSCHNER_LOBE_TT],
                             want_d ? &dn[MARSCHNER_LOBE_TT] : NULL);
    }
    if (m->lobe_on[MARSCHNER_LOBE_TRT]) {
        ellipse_map_init(&map, r, 2, A, B, pi_r);
        azimuthal_ellipse_trt(&map, az.phi, m->sigma_a, &m->glint, n[MARSCHNER_LOBE_TRT],
                              want_d ? &dn[MARSCHNER_LOBE_TRT] : NULL);
    }
}

/* The p >= 3 paths as one lobe, in TRT's share: N = P_c / (2 pi), uniform in phi,
 * with P_c their power (power.h): the circle's from its geometric series at the
 * refraction r, an ellipse's from its traced table at the refraction angle (sin_n,
 * cos_n) and the azimuth pi_r of the beam (the light, or the eye with d'Eon's lobe). */
static void add_residual(const marschner_model_t *m, const refraction *r, double sin_n,
                         double cos_n, double pi_r, const longitudinal_geometry *lg,
                         double *rgb, double *lobes, eval_derivatives *d)
{
    double power[3], d_power[3];
    if (m->elliptical)
        ellipse_residual_lookup(&m->residual_ellipse, sin_n, cos_n, pi_r, power,
                                d ? d_power : NULL);
    else
        power_residual(power_rule(POWER_RESIDUAL_NODES), r, m->sigma_a, power,
                       d ? d_power : NULL);
    double mp = longitudinal_factor(&m->residual_lobe, lg) / MARSCHNER_TWO_PI;
    for (int c = 0; c < 3; ++c) {
        double s = mp * power[c];
        rgb[c] += s;
        if (lobes) lobes[3 * MARSCHNER_LOBE_TRT + c] += s;
        if (d) {
            d->sigma_a[3 * MARSCHNER_LOBE_TRT + c] += mp * d_power[c];
            d->residual[c] = s;
        }
    }
}

void eval_add_residual(const marschner_model_t *m, double theta_i, double phi_i, double theta_r,
                       double *rgb, double *lobes)
{
    /* eval_item's geometry for the paper's Gaussian M_p, which the kernels take. */
    double cos_td = cos_theta_d(theta_i, theta_r);
    longitudinal_geometry lg;
    longitudinal_geometry_init(&lg, 0, theta_i, theta_r, cos_td);
    double sin_n, cos_n;
    refraction_angle(0, theta_i, theta_r, &sin_n, &cos_n);
    refraction r;
    refraction_init(&r, m->params.eta, m->params.eta - 1.0, sin_n, cos_n);
    add_residual(m, &r, sin_n, cos_n, reduce_angle(phi_i), &lg, rgb, lobes, NULL);
}

static void eval_item_full(const marschner_model_t *m, double theta_i, double phi_i,
                           double theta_r, double phi_r, double *rgb, double *lobes,
                           eval_derivatives *d, eval_azimuths *za)
{
    if (za) za->ok = 0;
    double pi_r = reduce_angle(phi_i), pr_r = reduce_angle(phi_r);
    azimuth az = relative_azimuth(pi_r, pr_r);
    if (d) { /* R does not depend on sigma_a or k_G, nor does Kajiya-Kay */
        for (int k = 0; k < 9; ++k) d->sigma_a[k] = 0.0;
        for (int c = 0; c < 3; ++c) d->glint_scale[c] = d->residual[c] = 0.0;
    }
    if (m->kajiya_kay) {
        eval_kajiya_kay(m, theta_i, theta_r, az, rgb, lobes);
        return;
    }
    int deon = m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    if (deon) {
        /* d'Eon's configuration is normalised at the eye, the end a path tracer holds
         * fixed: it is the light-normalised form below with the two directions
         * exchanged, so that the lobe's shift and 1/cos, N_p's refraction and an
         * ellipse's trace and width all take omega_r (docs/model.md, "Energy"). */
        double t = theta_i;
        theta_i = theta_r;
        theta_r = t;
        t = pi_r;
        pi_r = pr_r;
        pr_r = t;
        az = relative_azimuth(pi_r, pr_r);
    }
    /* |theta| <= fl(pi/2) < pi/2, so cos theta_d > 0. */
    double cos_td = cos_theta_d(theta_i, theta_r);
    longitudinal_geometry lg;
    longitudinal_geometry_init(&lg, deon, theta_i, theta_r, cos_td);

    /* N_p refracts at theta_d (the paper) or theta_i (d'Eon's lobe): angles.h. */
    double sin_n, cos_n;
    refraction_angle(deon, theta_i, theta_r, &sin_n, &cos_n);
    refraction r;
    refraction_init(&r, m->params.eta, m->params.eta - 1.0, sin_n, cos_n);

    /* Only the lobes the model computes (params.features); the others stay 0, as do
     * their derivatives. */
    double n[MARSCHNER_LOBE_COUNT][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    azimuthal_derivatives dn[MARSCHNER_LOBE_COUNT] = {{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
                                                      {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
                                                      {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}};
    if (m->ellipse_exact) {
        eval_ellipse(m, &r, pi_r, az, n, dn, d != NULL);
    } else {
        eval_circle_or_eta_star(m, &r, pi_r, sin_n, cos_n, az, n, dn, d != NULL, za);
    }

    rgb[0] = rgb[1] = rgb[2] = 0.0;
    if (lobes)
        for (int k = 0; k < 9; ++k) lobes[k] = 0.0;
    if (d)
        for (int k = 0; k < 9; ++k) d->sigma_a[k] = 0.0;
    if (d) d->glint_scale[0] = d->glint_scale[1] = d->glint_scale[2] = 0.0;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
        if (!m->lobe_on[p]) continue;
        double mp = longitudinal_factor(&m->lobe[p], &lg);
        for (int c = 0; c < 3; ++c) {
            double s = mp * n[p][c];
            rgb[c] += s;
            if (lobes) lobes[3 * p + c] = s;
            if (d && p != MARSCHNER_LOBE_R) d->sigma_a[3 * p + c] = mp * dn[p].sigma_a[c];
            if (d && p == MARSCHNER_LOBE_TRT) d->glint_scale[c] = mp * dn[p].glint_scale[c];
        }
    }
    if (m->residual) add_residual(m, &r, sin_n, cos_n, pi_r, &lg, rgb, lobes, d);
}

void eval_item(const marschner_model_t *m, double theta_i, double phi_i, double theta_r,
               double phi_r, double *rgb, double *lobes, eval_derivatives *d)
{
    eval_item_full(m, theta_i, phi_i, theta_r, phi_r, rgb, lobes, d, NULL);
}

void eval_item_azimuths(const marschner_model_t *m, double theta_i, double phi_i,
                        double theta_r, double phi_r, double *rgb, eval_azimuths *za)
{
    eval_item_full(m, theta_i, phi_i, theta_r, phi_r, rgb, NULL, NULL, za);
}

/* Every batch size runs the kernel where the model has one, so that an item's S does
 * not depend on the batch it is in (test_batch, the threads test, the fuzz targets):
 * one cubic item costs 5 600 instructions there against the scalar path's 2 900
 * (MARSCHNER_ISA=scalar for callers of single items). */
int eval_block_vectorised(const marschner_model_t *m, size_t n)
{
    return m->block_kernel && n > 0;
}

void eval_block(const marschner_model_t *m, size_t n, const double *theta_i, const double *phi_i,
                const double *theta_r, const double *phi_r, double *rgb, double *lobes)
{
    if (eval_block_vectorised(m, n)) {
        m->block_kernel(m, n, theta_i, phi_i, theta_r, phi_r, rgb, lobes);
        return;
    }
    for (size_t i = 0; i < n; ++i)
        eval_item(m, theta_i[i], phi_i[i], theta_r[i], phi_r[i], rgb + 3 * i,
                  lobes ? lobes + 9 * i : NULL, NULL);
}

int eval_angles_ok(double theta_i, double phi_i, double theta_r, double phi_r)
{
    return fabs(theta_i) <= MARSCHNER_HALF_PI && fabs(theta_r) <= MARSCHNER_HALF_PI &&
           isfinite(phi_i) && isfinite(phi_r);
}

marschner_result_t marschner_check_angles_batch(size_t n, const double *theta_i,
                                                const double *phi_i, const double *theta_r,
                                                const double *phi_r, size_t *bad_index)
{
    if (!bad_index) return MARSCHNER_ERROR_NULL_ARGUMENT;
    *bad_index = n;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_i || !phi_i || !theta_r || !phi_r) return MARSCHNER_ERROR_NULL_ARGUMENT;
    for (size_t i = 0; i < n; ++i)
        if (!eval_angles_ok(theta_i[i], phi_i[i], theta_r[i], phi_r[i])) {
            *bad_index = i;
            return MARSCHNER_ERROR_INVALID_ANGLE;
        }
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_eval_angles_batch(const marschner_model_t *model, size_t n,
                                               const double *theta_i, const double *phi_i,
                                               const double *theta_r, const double *phi_r,
                                               double *rgb, double *lobes)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_i || !phi_i || !theta_r || !phi_r || !rgb) return MARSCHNER_ERROR_NULL_ARGUMENT;
    for (size_t i = 0; i < n; ++i)
        if (!eval_angles_ok(theta_i[i], phi_i[i], theta_r[i], phi_r[i]))
            return MARSCHNER_ERROR_INVALID_ANGLE;
    eval_block(model, n, theta_i, phi_i, theta_r, phi_r, rgb, lobes);
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_eval_angles(const marschner_model_t *model, double theta_i,
                                         double phi_i, double theta_r, double phi_r,
                                         double rgb[3], double lobes[9])
{
    return marschner_eval_angles_batch(model, 1, &theta_i, &phi_i, &theta_r, &phi_r, rgb,
                                       lobes);
}

/* The white furnace of an elliptical fiber where a path tracer integrates: for
 * sigma_a = 0 and a fixed eye omega_r = (theta_r, phi_r), with phi_r measured from
 * the major axis v (the rotation),
 *     F(omega_r) = int over the sphere of S'(omega_i, omega_r) cos theta_i d omega_i,
 * S' = S / 2, for d'Eon's lobe with conserving glints and the residual lobe, exact
 * and cubic mode, a from 0.71 (the accepted range starts above 1/sqrt 2) to 1. Exact mode must lie in [0.99, 1.01] (issue: the
 * conserving configuration conserves at the eye on an ellipse too); the cubic's
 * eta*(phi_h) is printed.
 *
 * Quadrature: with d'Eon's configuration every lobe at a fixed eye is a product of
 * a function of theta_i (its M_p / cos theta_i) and one of phi_i (its N_p, refracted
 * at theta_r and traced from the eye's side), so each lobe's double integral is the
 * product of two single ones, each on Gauss-Legendre panels (theta_i graded about the
 * lobe's peak as test_furnace.c does, phi_i on 384 panels of 8 nodes), divided by the
 * lobe's value where the two lines cross. That the lobes factor is checked, not
 * assumed: at 4 pairs per lobe, L(t1, p1) L(t2, p2) = L(t1, p2) L(t2, p1) to 1e-9. The
 * residual lobe shares TRT's entry of `lobes` with its own M, so it is integrated
 * from a second model with the residual alone (a lobe off is exactly 0 and the
 * others bit-identical: test_features), and the furnace is the sum of the two.
 * The full form (MARSCHNER_FULL_TESTS=1, run by hand: more than 5 minutes on one
 * core, against 35 s) takes more fibers, rotations and angles. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "quadrature.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

#define MAX_NODES 4096
/* phi_i panels of 8 nodes: the exact ellipse's TT and TRT at a = 0.71 have features
 * a degree wide, which 96 panels missed by 2 % */
#define PHI_PANELS 384
typedef struct nodes {
    int n;
    double x[MAX_NODES], w[MAX_NODES];
} nodes;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Gauss-Legendre of order `order` on the panels between the sorted cuts in [lo, hi];
 * cuts has room for n_cuts + 2 (lo and hi join them). */
static void panels(nodes *out, double *cuts, int n_cuts, double lo, double hi, int order)
{
    gauss_legendre g;
    gl_init(&g, order);
    int n = 0;
    for (int k = 0; k < n_cuts; ++k)
        if (cuts[k] > lo && cuts[k] < hi) cuts[n++] = cuts[k];
    cuts[n++] = lo;
    cuts[n++] = hi;
    qsort(cuts, (size_t)n, sizeof *cuts, cmp_double);
    out->n = 0;
    for (int k = 0; k + 1 < n; ++k) {
        long double a = cuts[k], b = cuts[k + 1];
        if (b - a < 1e-12L) continue;
        for (int i = 0; i < g.n && out->n < MAX_NODES; ++i) {
            out->x[out->n] = (double)((a + b) / 2 + (b - a) / 2 * g.x[i]);
            out->w[out->n++] = (double)((b - a) / 2 * g.w[i]);
        }
    }
}

/* theta_i panels graded about every lobe's peak 2 alpha_p - theta_r (and its
 * reflection past +-90 deg) by its width 2 beta_p, the residual's (alpha 0) too. */
static void theta_nodes(nodes *out, const marschner_params_t *p, double tr)
{
    double cuts[512];
    int n = 0;
    for (int l = 0; l < 4; ++l) {
        double alpha = l < 3 ? p->alpha[l] : 0.0, w = 2 * p->beta[l < 3 ? l : 2];
        double c0 = 2 * alpha - tr, c = c0;
        if (c > PI / 2) c = PI - c;
        if (c < -PI / 2) c = -PI - c;
        for (int pass = 0; pass < (c != c0 ? 2 : 1); ++pass) {
            double cc = pass ? c0 : c;
            for (int j = -1; j <= 2; ++j) {
                cuts[n++] = cc - w * ldexp(1.0, j);
                cuts[n++] = cc + w * ldexp(1.0, j);
            }
            cuts[n++] = cc;
        }
    }
    for (int k = 1; k < 12; ++k) cuts[n++] = -PI / 2 + k * PI / 12;
    panels(out, cuts, n, -PI / 2, PI / 2, 8);
}

static void phi_nodes(nodes *out)
{
    double cuts[PHI_PANELS + 1]; /* the PHI_PANELS - 1 inner cuts, then panels' two ends */
    for (int k = 1; k < PHI_PANELS; ++k) cuts[k - 1] = -PI + k * 2 * PI / PHI_PANELS;
    panels(out, cuts, PHI_PANELS - 1, -PI, PI, 8);
}

static marschner_model_t *make(double a, int exact, uint32_t features)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.sigma_a[0] = p.sigma_a[1] = p.sigma_a[2] = 0.0;
    p.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    p.glint_mode = MARSCHNER_GLINT_CONSERVE;
    p.features = features;
    p.eccentricity = a;
    p.azimuthal = exact ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
    marschner_model_t *m = NULL;
    marschner_result_t rc = marschner_model_create(&p, &m);
    CHECK(rc == MARSCHNER_SUCCESS, "model a %g: %s", a, marschner_result_message(rc));
    return m;
}

/* Each lobe's entry (channel 0) at n pairs of one fixed eye. */
static void lobes_at(const marschner_model_t *m, int n, const double *ti, const double *pi_,
                     double tr, double pr, double (*out)[3])
{
    static double t_r[MAX_NODES], p_r[MAX_NODES], rgb[3 * MAX_NODES], lobes[9 * MAX_NODES];
    for (int k = 0; k < n; ++k) t_r[k] = tr, p_r[k] = pr;
    marschner_result_t rc = marschner_eval_angles_batch(m, (size_t)n, ti, pi_, t_r, p_r, rgb, lobes);
    CHECK(rc == MARSCHNER_SUCCESS, "eval: %s", marschner_result_name(rc));
    for (int k = 0; k < n; ++k)
        for (int l = 0; l < 3; ++l) out[k][l] = lobes[9 * k + 3 * l];
}

/* The eye-fixed furnace of one model, lobe by lobe, as products of line integrals. */
static double furnace(const marschner_model_t *m, const marschner_params_t *p, double tr,
                      double pr)
{
    static nodes tn, pn;
    static double t_line[MAX_NODES], p_line[MAX_NODES], fixed[MAX_NODES];
    static double lt[MAX_NODES][3], lp[MAX_NODES][3];
    theta_nodes(&tn, p, tr);
    phi_nodes(&pn);
    /* The lines cross at each lobe's own peak theta_i (where its value is largest,
     * so the division is well conditioned) and at the phi_i of largest |value|. */
    double total = 0.0;
    for (int k = 0; k < tn.n; ++k) fixed[k] = pr + 2.5; /* any azimuth: a first look */
    lobes_at(m, tn.n, tn.x, fixed, tr, pr, lt);
    for (int l = 0; l < 3; ++l) {
        int kb = 0;
        for (int k = 0; k < tn.n; ++k)
            if (lt[k][l] > lt[kb][l]) kb = k;
        double t0 = tn.x[kb];
        for (int k = 0; k < pn.n; ++k) t_line[k] = t0, p_line[k] = pn.x[k];
        lobes_at(m, pn.n, t_line, p_line, tr, pr, lp);
        int jb = 0;
        for (int k = 0; k < pn.n; ++k)
            if (lp[k][l] > lp[jb][l]) jb = k;
        double p0 = pn.x[jb];
        if (!(lp[jb][l] > 0.0)) continue; /* the lobe is off */
        for (int k = 0; k < tn.n; ++k) fixed[k] = p0;
        static double lt0[MAX_NODES][3];
        lobes_at(m, tn.n, tn.x, fixed, tr, pr, lt0);
        long double it = 0, ip = 0;
        for (int k = 0; k < tn.n; ++k) it += tn.w[k] * lt0[k][l] * cos(tn.x[k]) * cos(tn.x[k]);
        for (int k = 0; k < pn.n; ++k) ip += pn.w[k] * lp[k][l];
        double cross = lp[jb][l];
        /* factorisation check: L(t1, p1) L(t2, p2) = L(t1, p2) L(t2, p1) */
        double q[4] = {tn.x[kb / 2], tn.x[(kb + tn.n) / 2], pn.x[jb / 2], pn.x[(jb + pn.n) / 2]};
        double ti4[4] = {q[0], q[1], q[0], q[1]}, pi4[4] = {q[2], q[3], q[3], q[2]}, l4[4][3];
        lobes_at(m, 4, ti4, pi4, tr, pr, l4);
        double lhs = l4[0][l] * l4[1][l], rhs = l4[2][l] * l4[3][l];
        CHECK(fabs(lhs - rhs) <= 1e-9 * fmax(fabs(lhs), fabs(rhs)) + 1e-300,
              "lobe %d does not factor at theta_r %g phi_r %g: %.17g against %.17g", l, tr, pr,
              lhs, rhs);
        total += (double)(it * ip) / cross / 2; /* S' = S / 2 */
    }
    return total;
}

int main(void)
{
    const char *full_env = getenv("MARSCHNER_FULL_TESTS");
    int full = full_env && strcmp(full_env, "0") != 0;
    static const double a_fast[] = {0.71, 0.85, 1.0}, a_full[] = {0.71, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0};
    static const double psi_fast[] = {0, 30, 45, 60, 90},
                        psi_full[] = {0, 10, 20, 30, 37.5, 45, 52.5, 60, 70, 80, 90, 135, 200};
    static const double th_fast[] = {-89.9, -60, 0, 30, 80, 89.9},
                        th_full[] = {-89.9, -89, -80, -60, -30, 0, 30, 60, 80, 89, 89.9};
    const double *as = full ? a_full : a_fast, *psis = full ? psi_full : psi_fast;
    const double *ths = full ? th_full : th_fast;
    int na = full ? 7 : 3, npsi = full ? 13 : 5, nth = full ? 11 : 6;
    const uint32_t lobes_only = MARSCHNER_FEATURE_ALL, residual_only =
        MARSCHNER_FEATURE_RESIDUAL | MARSCHNER_FEATURE_ECCENTRICITY;
    printf("| mode | a | rotation (deg) |");
    for (int t = 0; t < nth; ++t) printf(" %g |", ths[t]);
    printf("\n|---|---|---|");
    for (int t = 0; t < nth; ++t) printf("---|");
    printf("\n");
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int exact = 1; exact >= 0; --exact)
        for (int ia = 0; ia < na; ++ia) {
            marschner_model_t *m1 = make(as[ia], exact, lobes_only);
            marschner_model_t *m2 = make(as[ia], exact, residual_only);
            if (!m1 || !m2) continue;
            marschner_params_t p;
            p.size = sizeof p;
            marschner_model_get_params(m1, &p);
            for (int ip = 0; ip < npsi; ++ip) {
                printf("| %s | %g | %g |", exact ? "exact" : "cubic", as[ia], psis[ip]);
                for (int t = 0; t < nth; ++t) {
                    double tr = ths[t] * DEG, pr = psis[ip] * DEG;
                    double f = furnace(m1, &p, tr, pr) + furnace(m2, &p, tr, pr);
                    printf(" %.4f |", f);
                    fflush(stdout);
                    lo[exact] = fmin(lo[exact], f), hi[exact] = fmax(hi[exact], f);
                    if (exact)
                        CHECK(f >= 0.99 && f <= 1.01,
                              "exact, a %g, rotation %g deg, theta_r %g deg: furnace %.6f", as[ia],
                              psis[ip], ths[t], f);
                    else
                        CHECK(isfinite(f) && f > 0, "cubic, a %g: furnace %g", as[ia], f);
                }
                printf("\n");
            }
            marschner_model_destroy(m1);
            marschner_model_destroy(m2);
        }
    printf("eye-fixed furnace on ellipses: exact from %.5f to %.5f, cubic from %.5f to %.5f\n",
           lo[1], hi[1], lo[0], hi[0]);
    return check_finish("test_furnace_ellipse");
}

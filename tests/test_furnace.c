/* The white furnace: for sigma_a = 0 and fixed omega_i = (theta_i, 0), the power
 *     W(theta_i) = int over the sphere of S'(omega_i, omega_r) cos theta_r d omega_r,
 * S' = S / 2, d omega_r = cos theta_r dtheta_r dphi (docs/tracer.md), for every
 * configuration of the table below, both azimuthal modes.
 *
 * Quadrature: Gauss-Legendre panels in theta_r, cut at every lobe's peak
 * 2 alpha_p - theta_i (and its reflection past +-90 deg) and graded by its width
 * 2 beta_p; in phi over [0, pi] (N_p is even for a circular fiber), uniform panels
 * plus panels graded around the TRT caustic phi_c(theta_d) of both exit maps, where
 * the bare TRT (glints off) has integrable 1/sqrt peaks.
 *
 * References, independent of the library's azimuthal code: since
 * int N_p dphi = P_p(theta_d) = 1/2 int A_p dh (test_energy_integral.c) for the
 * bare lobes (and for the conserving glints), a configuration without glints has
 *     W = sum_p int M_p cos theta_r P_p(theta_i) dtheta_r = sum_p P_p(theta_i)
 *                                                                    (d'Eon)
 *     W = sum_p int g_p(theta_h) P_p(theta_d) cos^2 theta_r / (2 cos^2 theta_d) dtheta_r
 *                                                                    (Gaussian)
 * with P_p from reference.h's Fresnel (A_0 = F, A_1 = (1-F)^2, A_2 = (1-F)^2 F) and
 * M_p from reference.h's long-double pbrt form, on the same theta_r nodes (so the
 * check is of the phi integral and the lobes' values: measured within 1.5e-4, and
 * 2.4e-5 with `--refine`, which doubles the panels). With d'Eon's lobe N_p refracts
 * at theta_i, so each lobe's power is P_p(theta_i) across its whole longitudinal
 * spread; refracting at theta_d, as the Gaussian does, each lobe would sample P_p at
 * its own theta_d, near alpha_p - theta_i, and no residual could close the furnace
 * (0.68 at -80 deg). With the paper's glints the furnace has no such reference: a
 * configuration then gives an interval; with conserving glints and the residual it
 * is the target [0.97, 1.001] (at sigma_a = 0 the Fresnel cascade of every
 * p sums to 1). The paper's model must reproduce the
 * figures reported for 1.2 (1.476 at -89 deg, 0.60 at -73 deg). The table of W is
 * printed (docs/model.md, "Energy: the white furnace"). A configuration is one
 * line of `configs`.
 *
 * The full form (`--full`, .ci/run) takes every theta_i of the list; the default
 * half of them (the grazing ends, -73 deg where the paper's W is lowest, 0 and 60
 * deg), each checked as in the full form: the same quadrature, the same bounds. */
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "quadrature.h"
#include "reference.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define NO_GLINTS (MARSCHNER_FEATURE_ALL & ~(uint32_t)MARSCHNER_FEATURE_GLINTS)

enum expect { EXPECT_H_INTEGRAL, EXPECT_INTERVAL };

/* One configuration a line: what W must be. */
typedef struct config {
    const char *name;
    int32_t longitudinal, glint_mode;
    uint32_t features;
    enum expect expect;
    double lo, hi; /* EXPECT_INTERVAL: W in [lo, hi] at every theta_i */
} config;

/* The scaled glint (k_G = 0.5) adds a power that nothing defines: those lines ask
 * for a band around the bare lobes' power (measured 0.60 to 1.81 for the paper's,
 * 0.67 to 1.00 for d'Eon's). */
static const config configs[] = {
    {"paper (Gaussian, glints k_G)", MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_GLINT_SCALE,
     MARSCHNER_FEATURE_ALL, EXPECT_INTERVAL, 0.5, 2.0},
    {"Gaussian, glints off", MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_GLINT_SCALE, NO_GLINTS,
     EXPECT_H_INTEGRAL, 0, 0},
    {"d'Eon, glints off", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_SCALE, NO_GLINTS,
     EXPECT_H_INTEGRAL, 0, 0},
    {"d'Eon, glints k_G", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_SCALE,
     MARSCHNER_FEATURE_ALL, EXPECT_INTERVAL, 0.6, 1.05},
    /* The conserving glint keeps the bare lobe's power: the same reference. */
    {"d'Eon, conserving glints", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_CONSERVE,
     MARSCHNER_FEATURE_ALL, EXPECT_H_INTEGRAL, 0, 0},
    {"Gaussian, conserving glints, residual", MARSCHNER_LONGITUDINAL_GAUSSIAN,
     MARSCHNER_GLINT_CONSERVE, MARSCHNER_FEATURE_ALL_1_3, EXPECT_INTERVAL, 0.5, 2.0},
    /* The target: with the p >= 3 residual all the power, 1 at sigma_a = 0. */
    {"d'Eon, conserving glints, residual", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_CONSERVE,
     MARSCHNER_FEATURE_ALL_1_3, EXPECT_INTERVAL, 0.97, 1.001},
};
#define CONFIGS (sizeof configs / sizeof *configs)

static const double theta_i_deg[] = {-89.9, -89, -80, -73, -60, -30, 0, 30, 60, 80, 89, 89.9};
#define ANGLES (sizeof theta_i_deg / sizeof *theta_i_deg)
/* The default form's angles, those 1.2's figures name (-89, -73) among them. */
static const int in_fast_form[ANGLES] = {1, 1, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};

/* The bare lobes' quadrature error, mostly the TRT's 1/sqrt peaks (measured
 * 1.5e-4 against the reference). */
#define TOL 1e-3

#define MAX_NODES 4096
typedef struct nodes {
    int n;
    double x[MAX_NODES], w[MAX_NODES];
} nodes;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Gauss-Legendre on the panels between the sorted cuts inside [lo, hi]. */
static void panels(nodes *out, double *cuts, int n_cuts, double lo, double hi,
                   const gauss_legendre *g)
{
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
        for (int i = 0; i < g->n && out->n < MAX_NODES; ++i) {
            out->x[out->n] = (double)((a + b) / 2 + (b - a) / 2 * g->x[i]);
            out->w[out->n++] = (double)((b - a) / 2 * g->w[i]);
        }
    }
}

/* Cuts at c +- w 2^j, j = -1 ... 2. */
static int graded(double *cuts, int n, double c, double w)
{
    for (int j = -1; j <= 2; ++j) {
        cuts[n++] = c - w * ldexp(1.0, j);
        cuts[n++] = c + w * ldexp(1.0, j);
    }
    cuts[n++] = c;
    return n;
}

static void theta_nodes(nodes *out, const marschner_params_t *p, double ti, int refine)
{
    gauss_legendre g;
    gl_init(&g, refine ? 16 : 8);
    double cuts[256];
    int n = 0;
    for (int l = 0; l < 3; ++l) {
        double c = 2 * p->alpha[l] - ti, w = 2 * p->beta[l];
        if (c > PI / 2) c = PI - c; /* d'Eon's reflected peak; the Gaussian's edge */
        if (c < -PI / 2) c = -PI - c;
        n = graded(cuts, n, c, w);
        if (c != 2 * p->alpha[l] - ti) n = graded(cuts, n, 2 * p->alpha[l] - ti, w);
    }
    for (int k = 1; k < 12; ++k) cuts[n++] = -PI / 2 + k * PI / 12;
    panels(out, cuts, n, -PI / 2, PI / 2, &g);
}

/* |phi| of the TRT caustic at theta_d, exact Snell and the paper's cubic (MODEL.md);
 * returns how many exist (eta' < 2). */
static int caustics(double eta, double td, double out[2])
{
    double ep = (double)ref_eta_prime(eta, td);
    if (!(ep < 2)) return 0;
    double h = sqrt((4 - ep * ep) / 3), gi = asin(h), gt = asin(h / ep);
    out[0] = fabs(remainder(4 * gt - 2 * gi + 2 * PI, 2 * PI));
    double c = asin(1 / ep), gc = PI / 2 * sqrt(1 - PI / (6 * c));
    double phi = (12 * c / PI - 2) * gc - 16 * c / (PI * PI * PI) * gc * gc * gc + 2 * PI;
    out[1] = fabs(remainder(phi, 2 * PI));
    return 2;
}

static void phi_nodes(nodes *out, double eta, double td, int refine)
{
    gauss_legendre g;
    gl_init(&g, 8);
    double cuts[256], phic[2];
    int n = 0, panels_n = refine ? 48 : 24;
    for (int k = 1; k < panels_n; ++k) cuts[n++] = k * PI / panels_n;
    int nc = caustics(eta, td, phic);
    for (int k = 0; k < nc; ++k)
        for (int j = 0; j <= (refine ? 24 : 12); ++j) {
            cuts[n++] = phic[k] - 0.2 * ldexp(1.0, -j);
            cuts[n++] = phic[k] + 0.2 * ldexp(1.0, -j);
        }
    panels(out, cuts, n, 0, PI, &g);
}

/* W for channel 0 by the quadrature above. */
static double furnace(const marschner_model_t *m, const marschner_params_t *p, double ti,
                      int refine)
{
    static nodes tn, pn;
    static double t_i[MAX_NODES], p_i[MAX_NODES], t_r[MAX_NODES], rgb[3 * MAX_NODES];
    theta_nodes(&tn, p, ti, refine);
    long double total = 0;
    int deon = p->longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    for (int a = 0; a < tn.n; ++a) {
        double tr = tn.x[a];
        /* the caustics at the angle N_p refracts at: theta_i with d'Eon's lobe */
        phi_nodes(&pn, p->eta, deon ? ti : 0.5 * (tr - ti), refine);
        for (int b = 0; b < pn.n; ++b) t_i[b] = ti, p_i[b] = 0, t_r[b] = tr;
        marschner_result_t rc =
            marschner_eval_angles_batch(m, (size_t)pn.n, t_i, p_i, t_r, pn.x, rgb, NULL);
        CHECK(rc == MARSCHNER_SUCCESS, "eval: %s", marschner_result_name(rc));
        long double row = 0;
        int bad = 0;
        for (int b = 0; b < pn.n; ++b) {
            bad += !(isfinite(rgb[3 * b]) && rgb[3 * b] >= 0);
            row += pn.w[b] * rgb[3 * b];
        }
        CHECK(bad == 0, "S not finite or negative at %d phi, theta_i %g theta_r %g", bad, ti, tr);
        /* both halves of phi, S' = S / 2, cos^2 theta_r */
        total += tn.w[a] * row * cos(tr) * cos(tr);
    }
    return (double)total;
}

/* P_p(theta_d) = int_0^{pi/2} A_p(sin g) cos g dg for sigma_a = 0 (A even in h). */
static void powers(double eta, double td, long double out[3])
{
    static gauss_legendre g;
    if (g.n == 0) gl_init(&g, 48);
    out[0] = out[1] = out[2] = 0;
    for (int half = 0; half < 2; ++half)
        for (int i = 0; i < g.n; ++i) {
            long double gam = REF_PI / 8 * (1 + g.x[i]) + half * REF_PI / 4, w = REF_PI / 8 * g.w[i];
            long double f = ref_fresnel(eta, ref_incidence(td, gam));
            out[0] += w * f * cosl(gam);
            out[1] += w * (1 - f) * (1 - f) * cosl(gam);
            out[2] += w * (1 - f) * (1 - f) * f * cosl(gam);
        }
}

/* The bare lobes' W from the h-integral of A, on the same theta_r nodes. */
static double reference(const marschner_params_t *p, double ti, double *pmin, double *pmax)
{
    static nodes tn;
    theta_nodes(&tn, p, ti, 1);
    long double total = 0;
    *pmin = 1, *pmax = 0;
    int deon = p->longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    for (int a = 0; a < tn.n; ++a) {
        long double tr = tn.x[a], td = (tr - ti) / 2, th = (tr + ti) / 2, pw[3];
        /* d'Eon's lobe: N_p refracts at theta_i (docs/model.md, "Energy") */
        powers(p->eta, deon ? ti : (double)td, pw);
        double sum = (double)(pw[0] + pw[1] + pw[2]);
        if (sum < *pmin) *pmin = sum;
        if (sum > *pmax) *pmax = sum;
        for (int l = 0; l < 3; ++l) {
            long double mcos;
            if (p->longitudinal == MARSCHNER_LONGITUDINAL_DEON)
                mcos = ref_deon(p->alpha[l], p->beta[l], ti, tr) * cosl(tr);
            else
                mcos = ref_gaussian(p->beta[l], th - p->alpha[l]) * cosl(tr) * cosl(tr) /
                       (2 * cosl(td) * cosl(td));
            total += tn.w[a] * mcos * pw[l];
        }
    }
    return (double)total;
}

int main(int argc, char **argv)
{
    int refine = 0, full = 0;
    for (int k = 1; k < argc; ++k) {
        refine |= strcmp(argv[k], "--refine") == 0;
        full |= strcmp(argv[k], "--full") == 0;
    }
    printf("%s form (--full: every theta_i; - marks an angle left out)\n\n",
           full ? "full" : "fast");
    printf("| configuration | azimuthal |");
    for (size_t t = 0; t < ANGLES; ++t) printf(" %g |", theta_i_deg[t]);
    double worst_ref = 0, p_lo = 1, p_hi = 0;
    printf("\n|---|---|");
    for (size_t t = 0; t < ANGLES; ++t) printf("---|");
    printf("\n");
    for (size_t c = 0; c < CONFIGS; ++c)
        for (int exact = 0; exact < 2; ++exact) {
            const config *cf = &configs[c];
            marschner_params_t p;
            MARSCHNER_PARAMS_INIT(&p);
            p.sigma_a[0] = p.sigma_a[1] = p.sigma_a[2] = 0.0;
            p.longitudinal = cf->longitudinal;
            p.glint_mode = cf->glint_mode;
            p.features = cf->features;
            p.azimuthal = exact ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
            marschner_model_t *m = NULL;
            marschner_result_t rc = marschner_model_create(&p, &m);
            CHECK(rc == MARSCHNER_SUCCESS, "%s: %s", cf->name, marschner_result_name(rc));
            if (rc != MARSCHNER_SUCCESS) continue;
            printf("| %s | %s |", cf->name, exact ? "exact" : "cubic");
            double w_at[ANGLES];
            for (size_t t = 0; t < ANGLES; ++t) {
                if (!full && !in_fast_form[t]) {
                    w_at[t] = NAN;
                    printf(" - |");
                    continue;
                }
                double ti = theta_i_deg[t] * DEG;
                double w = furnace(m, &p, ti, refine);
                w_at[t] = w;
                printf(" %.4f |", w);
                fflush(stdout);
                if (cf->expect == EXPECT_INTERVAL) {
                    CHECK(w >= cf->lo && w <= cf->hi, "%s (%s) at %g deg: W = %.6g outside [%g, %g]",
                          cf->name, exact ? "exact" : "cubic", theta_i_deg[t], w, cf->lo, cf->hi);
                } else {
                    double pmin, pmax, want = reference(&p, ti, &pmin, &pmax);
                    CHECK(fabs(w - want) <= TOL, "%s (%s) at %g deg: W = %.6g, h-integral %.6g",
                          cf->name, exact ? "exact" : "cubic", theta_i_deg[t], w, want);
                    if (fabs(w - want) > worst_ref) worst_ref = fabs(w - want);
                    if (pmin < p_lo) p_lo = pmin;
                    if (pmax > p_hi) p_hi = pmax;
                }
            }
            printf("\n");
            double lo = 1e300, hi = -1e300;
            for (size_t t = 0; t < ANGLES; ++t)
                if (!isnan(w_at[t])) lo = fmin(lo, w_at[t]), hi = fmax(hi, w_at[t]);
            printf("  (%s, %s: W from %.7f to %.7f)\n", cf->name, exact ? "exact" : "cubic", lo, hi);
            if (cf->longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN &&
                cf->glint_mode == MARSCHNER_GLINT_SCALE && cf->features == MARSCHNER_FEATURE_ALL) {
                /* The figures reported for 1.2 (the paper's model, sigma_a = 0). */
                CHECK(fabs(w_at[1] - 1.476) <= 0.005 && fabs(w_at[3] - 0.60) <= 0.01,
                      "paper: W(-89) = %.4f, W(-73) = %.4f, reported 1.476 and 0.60", w_at[1],
                      w_at[3]);
            }
            marschner_model_destroy(m);
        }
    printf("bare lobes: worst |W - h-integral reference| %.3g; P_{p<=2}(theta_d) in [%.4f, %.4f]\n",
           worst_ref, p_lo, p_hi);
    return check_finish("test_furnace");
}

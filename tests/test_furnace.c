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
 * The full form (`--full`, .ci/run) takes every angle of the list at both ends; the
 * default half of them (the grazing ends, -73 deg where the paper's W is lowest, 0
 * and 60 deg), each checked as in the full form: the same quadrature, the same
 * bounds, the reciprocal models' two furnaces compared at each; the reciprocity
 * grid is the same in both forms. */
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "quadrature.h"
#include "reference.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define NO_GLINTS (MARSCHNER_FEATURE_ALL & ~(uint32_t)MARSCHNER_FEATURE_GLINTS)

enum expect { EXPECT_H_INTEGRAL, EXPECT_INTERVAL, EXPECT_FINITE };

/* What one furnace must be: the h-integral reference, or within [lo, hi] at every
 * angle. */
typedef struct expectation {
    enum expect expect;
    double lo, hi;
} expectation;

/* One configuration a line: what each furnace must be, and whether the model is
 * reciprocal (S(i, r) = S(r, i), so that the two furnaces are equal). */
typedef struct config {
    const char *name;
    int32_t longitudinal, glint_mode;
    uint32_t features;
    int reciprocal;
    expectation eye, light;
} config;

#define H_INTEGRAL {EXPECT_H_INTEGRAL, 0, 0}

/* The scaled glint (k_G = 0.5) adds a power that nothing defines: those lines ask
 * for a band around the bare lobes' power (measured 0.60 to 1.81 for the paper's,
 * 0.67 to 1.00 for d'Eon's). d'Eon's configuration is normalised at the eye; at the
 * light end it is not (its 1/cos theta_i meets cos theta_r: 150 at theta_i = -89.9 deg),
 * and there the furnace is only printed, finite and positive. */
static const config configs[] = {
    {"paper (Gaussian, glints k_G)", MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_GLINT_SCALE,
     MARSCHNER_FEATURE_ALL, 1, {EXPECT_INTERVAL, 0.5, 2.0}, {EXPECT_INTERVAL, 0.5, 2.0}},
    {"Gaussian, glints off", MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_GLINT_SCALE, NO_GLINTS, 1,
     H_INTEGRAL, H_INTEGRAL},
    {"d'Eon, glints off", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_SCALE, NO_GLINTS, 0,
     H_INTEGRAL, H_INTEGRAL},
    {"d'Eon, glints k_G", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_SCALE,
     MARSCHNER_FEATURE_ALL, 0, {EXPECT_INTERVAL, 0.6, 1.05}, {EXPECT_FINITE, 0, 0}},
    /* The conserving glint keeps the bare lobe's power at the fixed end: the same
     * reference there. */
    {"d'Eon, conserving glints", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_CONSERVE,
     MARSCHNER_FEATURE_ALL, 0, H_INTEGRAL, {EXPECT_FINITE, 0, 0}},
    {"Gaussian, conserving glints, residual", MARSCHNER_LONGITUDINAL_GAUSSIAN,
     MARSCHNER_GLINT_CONSERVE, MARSCHNER_FEATURE_ALL_1_3, 1, {EXPECT_INTERVAL, 0.5, 2.1},
     {EXPECT_INTERVAL, 0.5, 2.1}},
    /* The target: with the p >= 3 residual all the power, 1 at sigma_a = 0,
     * where a path tracer integrates. */
    {"d'Eon, conserving glints, residual", MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_CONSERVE,
     MARSCHNER_FEATURE_ALL_1_3, 0, {EXPECT_INTERVAL, 0.999, 1.001}, {EXPECT_FINITE, 0, 0}},
};
#define CONFIGS (sizeof configs / sizeof *configs)

static const double theta_deg[] = {-89.9, -89, -80, -73, -60, -30, 0, 30, 60, 80, 89, 89.9};
#define ANGLES (sizeof theta_deg / sizeof *theta_deg)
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

/* |phi| of the TRT caustic at theta_d, exact Snell and the paper's cubic (docs/model.md);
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

/* Which end the furnace holds fixed. */
enum end { LIGHT_FIXED, EYE_FIXED };

/* The angle N_p refracts at for the pair (theta_i, theta_r): theta_d for the
 * Gaussian, theta_r (the eye) for d'Eon's configuration (docs/model.md, "Energy"). */
static double refraction_at(const marschner_params_t *p, double ti, double tr)
{
    return p->longitudinal == MARSCHNER_LONGITUDINAL_DEON ? tr : 0.5 * (tr - ti);
}

/* The furnace for channel 0 by the quadrature above, with the direction at `fixed`
 * held fixed (phi of the fixed direction 0) and the other integrated over its
 * sphere: W(theta_i) = int S' cos theta_r d omega_r (LIGHT_FIXED) or
 * F(theta_r) = int S' cos theta_i d omega_i (EYE_FIXED, what a path tracer integrates). */
static double furnace(const marschner_model_t *m, const marschner_params_t *p, double fixed,
                      enum end end, int refine)
{
    static nodes tn, pn;
    static double t_i[MAX_NODES], p_i[MAX_NODES], t_r[MAX_NODES], p_r[MAX_NODES],
        rgb[3 * MAX_NODES];
    theta_nodes(&tn, p, fixed, refine);
    long double total = 0;
    for (int a = 0; a < tn.n; ++a) {
        double other = tn.x[a];
        double ti = end == LIGHT_FIXED ? fixed : other, tr = end == LIGHT_FIXED ? other : fixed;
        phi_nodes(&pn, p->eta, refraction_at(p, ti, tr), refine);
        for (int b = 0; b < pn.n; ++b) {
            t_i[b] = ti, t_r[b] = tr;
            /* the integrated direction's azimuth (N_p is even in phi) */
            p_i[b] = end == LIGHT_FIXED ? 0 : pn.x[b];
            p_r[b] = end == LIGHT_FIXED ? pn.x[b] : 0;
        }
        marschner_result_t rc =
            marschner_eval_angles_batch(m, (size_t)pn.n, t_i, p_i, t_r, p_r, rgb, NULL);
        CHECK(rc == MARSCHNER_SUCCESS, "eval: %s", marschner_result_name(rc));
        long double row = 0;
        int bad = 0;
        for (int b = 0; b < pn.n; ++b) {
            bad += !(isfinite(rgb[3 * b]) && rgb[3 * b] >= 0);
            row += pn.w[b] * rgb[3 * b];
        }
        CHECK(bad == 0, "S not finite or negative at %d phi, theta_i %g theta_r %g", bad, ti, tr);
        /* both halves of phi, S' = S / 2, the cosine and d omega's cosine */
        total += tn.w[a] * row * cos(other) * cos(other);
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

/* The bare lobes' furnace from the h-integral of A, on the same theta nodes: with
 * int N_p dphi = P_p the furnace is sum_p int (M-factor) P_p (cos other)^2 dother/2,
 * the M-factor 2 M(theta_r - 2 alpha; theta_i) / cos theta_i for d'Eon's configuration
 * (reference.h's ref_deon with the eye's angle first) and g(theta_h) / cos^2 theta_d
 * for the Gaussian. */
static double reference(const marschner_params_t *p, double fixed, enum end end, double *pmin,
                        double *pmax)
{
    static nodes tn;
    theta_nodes(&tn, p, fixed, 1);
    long double total = 0;
    *pmin = 1, *pmax = 0;
    int deon = p->longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    for (int a = 0; a < tn.n; ++a) {
        long double other = tn.x[a];
        long double ti = end == LIGHT_FIXED ? fixed : other, tr = end == LIGHT_FIXED ? other : fixed;
        long double td = (tr - ti) / 2, th = (tr + ti) / 2, pw[3];
        powers(p->eta, refraction_at(p, (double)ti, (double)tr), pw);
        double sum = (double)(pw[0] + pw[1] + pw[2]);
        if (sum < *pmin) *pmin = sum;
        if (sum > *pmax) *pmax = sum;
        for (int l = 0; l < 3; ++l) {
            long double factor = deon ? 2 * ref_deon(p->alpha[l], p->beta[l], tr, ti) / cosl(ti)
                                      : ref_gaussian(p->beta[l], th - p->alpha[l]) /
                                            (cosl(td) * cosl(td));
            total += tn.w[a] * factor * pw[l] * cosl(other) * cosl(other) / 2;
        }
    }
    return (double)total;
}

/* S(omega_i, omega_r) / S(omega_r, omega_i), channel 0, over a grid of pairs (theta
 * -60, -20, 40, 80 deg, phi 0 to 180 deg; values above 1e-6): [1, 1] for a
 * reciprocal model. *pair_lo, *pair_hi: the same at theta_i 40, theta_r -20 deg
 * alone, the pair the table prints. */
static void reciprocity(const marschner_model_t *m, double *lo, double *hi, double *pair_lo,
                        double *pair_hi)
{
    static const double thetas[] = {-60, -20, 40, 80};
    *lo = *pair_lo = 1e300, *hi = *pair_hi = -1e300;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            if (a == b) continue;
            for (int k = 0; k <= 12; ++k) {
                double ti = thetas[a] * DEG, tr = thetas[b] * DEG, ph = k * 15 * DEG;
                double s1[3], s2[3];
                marschner_eval_angles(m, ti, 0, tr, ph, s1, NULL);
                marschner_eval_angles(m, tr, 0, ti, ph, s2, NULL);
                if (!(s1[0] > 1e-6 && s2[0] > 1e-6)) continue;
                double q = s1[0] / s2[0];
                *lo = fmin(*lo, q), *hi = fmax(*hi, q);
                if (thetas[a] == 40 && thetas[b] == -20)
                    *pair_lo = fmin(*pair_lo, q), *pair_hi = fmax(*pair_hi, q);
            }
        }
}

int main(int argc, char **argv)
{
    int refine = 0, full = 0;
    for (int k = 1; k < argc; ++k) {
        refine |= strcmp(argv[k], "--refine") == 0;
        full |= strcmp(argv[k], "--full") == 0;
    }
    printf("%s form (--full: every angle; - marks an angle left out)\n\n",
           full ? "full" : "fast");
    printf("| configuration | azimuthal | fixed |");
    for (size_t t = 0; t < ANGLES; ++t) printf(" %g |", theta_deg[t]);
    printf(" S(40, -20) / S(-20, 40) |");
    double worst_ref = 0, p_lo = 1, p_hi = 0;
    printf("\n|---|---|---|");
    for (size_t t = 0; t < ANGLES; ++t) printf("---|");
    printf("---|\n");
    for (size_t c = 0; c < CONFIGS; ++c)
        for (int exact = 0; exact < 2; ++exact) {
            const config *cf = &configs[c];
            const char *mode = exact ? "exact" : "cubic";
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
            double q_lo, q_hi, pq_lo, pq_hi;
            reciprocity(m, &q_lo, &q_hi, &pq_lo, &pq_hi);
            double w_at[2][ANGLES];
            for (int end = EYE_FIXED; end >= LIGHT_FIXED; --end) {
                const expectation *ex = end == EYE_FIXED ? &cf->eye : &cf->light;
                const char *fixed = end == EYE_FIXED ? "eye" : "light";
                printf("| %s | %s | %s |", cf->name, mode, fixed);
                for (size_t t = 0; t < ANGLES; ++t) {
                    if (!full && !in_fast_form[t]) {
                        w_at[end][t] = NAN;
                        printf(" - |");
                        continue;
                    }
                    double th = theta_deg[t] * DEG;
                    double w = furnace(m, &p, th, (enum end)end, refine);
                    w_at[end][t] = w;
                    printf(" %.4f |", w);
                    fflush(stdout);
                    CHECK(isfinite(w) && w > 0, "%s (%s, %s fixed) at %g deg: furnace %g",
                          cf->name, mode, fixed, theta_deg[t], w);
                    if (ex->expect == EXPECT_INTERVAL) {
                        CHECK(w >= ex->lo && w <= ex->hi,
                              "%s (%s, %s fixed) at %g deg: furnace %.7g outside [%g, %g]",
                              cf->name, mode, fixed, theta_deg[t], w, ex->lo, ex->hi);
                    } else if (ex->expect == EXPECT_H_INTEGRAL) {
                        double pmin, pmax, want = reference(&p, th, (enum end)end, &pmin, &pmax);
                        CHECK(fabs(w - want) <= TOL * fmax(1, want),
                              "%s (%s, %s fixed) at %g deg: furnace %.6g, h-integral %.6g",
                              cf->name, mode, fixed, theta_deg[t], w, want);
                        double err = fabs(w - want) / fmax(1, want);
                        if (err > worst_ref) worst_ref = err;
                        if (pmin < p_lo) p_lo = pmin;
                        if (pmax > p_hi) p_hi = pmax;
                    }
                }
                if (end == EYE_FIXED)
                    printf(" %.3g to %.3g |\n", pq_lo, pq_hi);
                else
                    printf(" |\n");
                double lo = 1e300, hi = -1e300;
                for (size_t t = 0; t < ANGLES; ++t)
                    if (!isnan(w_at[end][t]))
                        lo = fmin(lo, w_at[end][t]), hi = fmax(hi, w_at[end][t]);
                printf("  (%s, %s, %s fixed: from %.7f to %.7f)\n", cf->name, mode, fixed, lo, hi);
            }
            printf("  (%s, %s: S(i,r)/S(r,i) over the grid from %.4g to %.4g)\n", cf->name, mode,
                   q_lo, q_hi);
            if (cf->reciprocal) {
                /* A reciprocal model's two furnaces are one integral. */
                CHECK(q_lo > 1 - 1e-9 && q_hi < 1 + 1e-9, "%s (%s): S(i,r)/S(r,i) in [%g, %g]",
                      cf->name, mode, q_lo, q_hi);
                for (size_t t = 0; t < ANGLES; ++t)
                    CHECK(isnan(w_at[EYE_FIXED][t]) ||
                              fabs(w_at[EYE_FIXED][t] - w_at[LIGHT_FIXED][t]) <= TOL,
                          "%s (%s) at %g deg: eye-fixed %.6g, light-fixed %.6g", cf->name, mode,
                          theta_deg[t], w_at[EYE_FIXED][t], w_at[LIGHT_FIXED][t]);
            }
            if (cf->longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN &&
                cf->glint_mode == MARSCHNER_GLINT_SCALE && cf->features == MARSCHNER_FEATURE_ALL) {
                /* The figures reported for 1.2 (the paper's model, sigma_a = 0). */
                CHECK(fabs(w_at[LIGHT_FIXED][1] - 1.476) <= 0.005 &&
                          fabs(w_at[LIGHT_FIXED][3] - 0.60) <= 0.01,
                      "paper: W(-89) = %.4f, W(-73) = %.4f, reported 1.476 and 0.60",
                      w_at[LIGHT_FIXED][1], w_at[LIGHT_FIXED][3]);
            }
            marschner_model_destroy(m);
        }
    printf("bare lobes: worst |furnace - h-integral reference| / max(1, reference) %.3g; P_{p<=2} in [%.4f, %.4f]\n",
           worst_ref, p_lo, p_hi);
    return check_finish("test_furnace");
}

/* The stability suite: every stiff and extreme place of the model, each on a dense
 * set of points around it, in both azimuthal modes. At every point: S finite and
 * non-negative per lobe and channel; along each place's sweep no jump beyond what
 * the neighbouring steps allow; and the relative error of S (each channel's total)
 * against the quad-precision evaluation of the same mode (reference/model_quad.c)
 * within
 *     bound = 1e-13 + 64 eps kappa,
 * kappa the relative condition number of S with respect to the rounding of
 * theta_h, theta_d and phi (model_quad.h). The 1e-13 covers the ~10 roundings of
 * a well-conditioned evaluation with margin; where the problem itself is
 * ill-conditioned (merging roots, range edges, steep glint tails, 1/cos^2 theta_d
 * at the axis) the error is bounded by the condition number instead, as no double
 * evaluation from rounded intermediates can do better.
 *
 * Every point is evaluated on each instruction set this CPU and build run (a model
 * made under MARSCHNER_ISA = scalar, sse2, avx2, avx512; tests/isa.h), each
 * against the one quad-precision reference, which takes nearly all the time.
 *
 * `test_stability --markdown FILE` also writes the table of places, bounds and the
 * worst errors seen over every ISA (docs/stability.md is made so). */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "isa.h"
#include "model_quad.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define MAX_POINTS 4096

typedef struct point {
    double ti, pi_, tr, pr;
} point;

typedef struct place {
    const char *name;
    marschner_params_t params;
    int sweep; /* the points form one ordered 1D sweep: check continuity along it */
    int n;
    point pts[MAX_POINTS];
} place;

static place pl; /* one at a time */

static void begin(const char *name)
{
    pl.name = name;
    MARSCHNER_PARAMS_INIT(&pl.params);
    pl.sweep = 0;
    pl.n = 0;
}

static void add(double ti, double pi_, double tr, double pr)
{
    if (pl.n < MAX_POINTS) pl.pts[pl.n++] = (point){ti, pi_, tr, pr};
}

/* Offsets 10^-1 ... 10^-15 on both sides of 0, ordered, with 0 itself. */
static int offsets(double out[31])
{
    int n = 0;
    for (int e = 1; e <= 15; ++e) out[n++] = -pow(10.0, -e);
    out[n++] = 0.0;
    for (int e = 15; e >= 1; --e) out[n++] = pow(10.0, -e);
    /* ordered: -0.1 ... -1e-15, 0, 1e-15 ... 0.1 is not monotone; sort */
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (out[j] < out[i]) { double t = out[i]; out[i] = out[j]; out[j] = t; }
    return n;
}

typedef struct result {
    double worst_err, worst_ratio, worst_kappa;
    int points, failures;
} result;

static const char *const isas[] = {"scalar", "sse2", "avx2", "avx512"};
#define ISAS 4
static int isa_runs[ISAS]; /* whether this CPU and build run each */
static double isa_worst_ratio[ISAS];

static result run_place(int exact)
{
    result res = {0, 0, 0, 0, 0};
    marschner_params_t p = pl.params;
    p.azimuthal = exact ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
    /* The quad reference's ellipse is the paper's eta* (the cubic's); exact mode
     * traces the ellipse itself (tests/accuracy/elliptical.cpp checks it against
     * the traced fiber), so here exact mode runs these fibers circular. */
    if (exact) p.eccentricity = 1.0;
    marschner_model_t *m[ISAS] = {NULL, NULL, NULL, NULL};
    for (int i = 0; i < ISAS; ++i) {
        if (!isa_runs[i]) continue;
        setenv("MARSCHNER_ISA", isas[i], 1);
        marschner_result_t rc = marschner_model_create(&p, &m[i]);
        unsetenv("MARSCHNER_ISA");
        if (rc != MARSCHNER_SUCCESS) {
            CHECK(0, "%s: model rejected", pl.name);
            for (int j = 0; j < i; ++j) marschner_model_destroy(m[j]);
            return res;
        }
    }
    static double tot[ISAS][MAX_POINTS];
    for (int k = 0; k < pl.n; ++k) {
        const point *q = &pl.pts[k];
        __float128 ref[9];
        quad_eval(&p, exact, q->ti, q->pi_, q->tr, q->pr, ref);
        double kappa = quad_condition(&p, exact, q->ti, q->pi_, q->tr, q->pr);
        double bound = 1e-13 + 64 * DBL_EPSILON * kappa;
        for (int i = 0; i < ISAS; ++i) {
            if (!m[i]) continue;
            double rgb[3], lobes[9];
            marschner_result_t rc =
                marschner_eval_angles(m[i], q->ti, q->pi_, q->tr, q->pr, rgb, lobes);
            CHECK(rc == MARSCHNER_SUCCESS, "%s: eval %s", pl.name, marschner_result_name(rc));
            int ok = 1;
            for (int j = 0; j < 9; ++j) ok &= isfinite(lobes[j]) && lobes[j] >= 0;
            CHECK(ok, "%s (%s, %s): not finite or negative at %.17g %.17g %.17g %.17g", pl.name,
                  exact ? "exact" : "cubic", isas[i], q->ti, q->pi_, q->tr, q->pr);
            tot[i][k] = rgb[0];
            for (int c = 0; c < 3; ++c) {
                double want = (double)(ref[c] + ref[3 + c] + ref[6 + c]);
                double err = want > 0 ? fabs(rgb[c] - want) / want : fabs(rgb[c]);
                CHECK(err <= bound, "%s (%s, %s): rel error %.3g > bound %.3g (kappa %.3g) at %.17g %.17g %.17g %.17g: %.17g vs %.17g",
                      pl.name, exact ? "exact" : "cubic", isas[i], err, bound, kappa, q->ti,
                      q->pi_, q->tr, q->pr, rgb[c], want);
                if (err > bound) ++res.failures;
                if (err > res.worst_err) res.worst_err = err, res.worst_kappa = kappa;
                if (err / bound > res.worst_ratio) res.worst_ratio = err / bound;
                if (err / bound > isa_worst_ratio[i]) isa_worst_ratio[i] = err / bound;
            }
        }
        ++res.points;
    }
    if (pl.sweep)
        for (int i = 0; i < ISAS; ++i)
            for (int k = 2; m[i] && k + 2 < pl.n; ++k) {
                /* A step between k and k+1 no larger than 3 times its neighbours'
                 * (sweeps are spaced so that neighbours are comparable), or within the
                 * error bound. */
                const double *t = tot[i];
                double jump = fabs(t[k + 1] - t[k]);
                double near = fmax(fabs(t[k] - t[k - 1]), fabs(t[k + 2] - t[k + 1]));
                double scale = fmax(t[k], t[k + 1]);
                CHECK(jump <= 3 * near + 1e-9 * scale, "%s (%s, %s): jump %.3g between points %d and %d (neighbours %.3g)",
                      pl.name, exact ? "exact" : "cubic", isas[i], jump, k, k + 1, near);
            }
    for (int i = 0; i < ISAS; ++i) marschner_model_destroy(m[i]);
    return res;
}

static FILE *table;

static void report(void)
{
    for (int exact = 0; exact < 2; ++exact) {
        result r = run_place(exact);
        printf("%-44s %-5s %5d points  worst rel error %.2e (kappa %.2e)  worst error/bound %.3f\n",
               pl.name, exact ? "exact" : "cubic", r.points, r.worst_err, r.worst_kappa, r.worst_ratio);
        if (table)
            fprintf(table, "| %s | %s | %d | %.2e | %.2e | %.3f |\n", pl.name, exact ? "exact" : "cubic",
                    r.points, r.worst_err, r.worst_kappa, r.worst_ratio);
    }
}

/* theta_i = -(pi/2 - d1), theta_r = pi/2 - d2: theta_d -> 90 deg. */
static void place_axis_apart(void)
{
    begin("theta_d -> +-90 deg (eta' -> inf, a3 -> 0)");
    for (int e = 1; e <= 16; ++e)
        for (int j = 0; j < 12; ++j) {
            double d = pow(10.0, -e), phi = -PI + (j + 0.5) * PI / 6;
            add(-(PI / 2 - d), 0.0, PI / 2 - d, phi);
            add(PI / 2 - d, 0.0, -(PI / 2 - 2 * d), phi);
        }
    add(-PI / 2, 0.0, PI / 2, 1.0);
    add(PI / 2, 0.0, -PI / 2, -2.0);
    report();
}

static void place_axis_together(void)
{
    begin("theta_i = theta_r -> +-90 deg (along the fiber)");
    for (int e = 0; e <= 16; ++e)
        for (int j = 0; j < 12; ++j) {
            double d = e ? pow(10.0, -e) : 0, phi = -PI + (j + 0.5) * PI / 6;
            add(PI / 2 - d, 0.0, PI / 2 - d, phi);
            add(-(PI / 2 - d), 0.3, -(PI / 2 - 3 * d), phi);
        }
    report();
}

/* phi at phi_c + offsets: the two TRT roots merge, the discriminant -> 0. */
static void place_merging_roots(int exact)
{
    begin(exact ? "merging TRT roots at phi_c (exact caustic)" : "merging TRT roots at phi_c (cubic caustic)");
    const double tds[] = {0, 15 * DEG, 30 * DEG, 40 * DEG, 45 * DEG};
    double off[31];
    int n = offsets(off);
    for (int k = 0; k < 5; ++k) {
        double td = tds[k];
        double s = sin(td), ep = sqrt(1.55 * 1.55 - s * s) / cos(td), c = asin(1 / ep), phic;
        if (exact) {
            double hc = sqrt((4 - ep * ep) / 3);
            phic = 4 * asin(hc / ep) - 2 * asin(hc);
        } else {
            double gc = PI / 2 * sqrt(1 - PI / (6 * c));
            phic = (12 * c / PI - 2) * gc - 16 * c / (PI * PI * PI) * gc * gc * gc;
        }
        for (int j = 0; j < n; ++j) add(-td, 0.0, td, phic + off[j]);
        for (int j = 0; j < n; ++j) add(-td, 0.0, td, -phic + off[j]);
    }
    report();
}

static void place_eta_prime_two(void)
{
    begin("eta' = 2 exactly and within 1e-12");
    /* theta_d where eta' = 2 for eta = 1.55, and points around it. */
    double td2 = asin(sqrt((4 - 1.55 * 1.55) / 3));
    double off[31];
    int n = offsets(off);
    const double phis[] = {0.0, 1e-9, 0.01, 0.1, 0.3};
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < n; ++j) add(-(td2 + off[j]), 0.0, td2 + off[j], phis[k]);
    for (int u = -8; u <= 8; ++u) { /* within a few ulp */
        double td = td2 + u * 2.2e-16;
        add(-td, 0.0, td, 0.0);
        add(-td, 0.0, td, 0.05);
    }
    report();
}

static void place_range_edges(void)
{
    begin("|h| -> 1: TT and TRT range ends, R at phi = +-pi");
    double off[31];
    int n = offsets(off);
    const double tds[] = {0, 20 * DEG, 50 * DEG, 75 * DEG};
    for (int k = 0; k < 4; ++k) {
        double td = tds[k], s = sin(td), ep = sqrt(1.55 * 1.55 - s * s) / cos(td), c = asin(1 / ep);
        for (int j = 0; j < n; ++j) {
            add(-td, 0.0, td, 2 * c + off[j]);
            add(-td, 0.0, td, fabs(4 * c - PI) + off[j]);
            add(-td, 0.0, td, PI + off[j]);
        }
    }
    report();
}

/* TT's and TRT's range ends next to their grazing edges, in the cubic: phi at a
 * distance D = 1e-2 ... 1e-12 inside |phi| = 2c (TT) and pi - 4c (TRT), c =
 * asin(1/eta'), where N_p is of order D^2. eta 644.25... is a fuzzer's finding: TT
 * there erred by 2.1e-8 on the scalar path and 6.8e-8 in the kernels (cos of the
 * rounded root, eps pi/2 against u = pi/2 - |gamma|); exit_cubic_edge.h takes u from
 * the edge's own equation. What is left is the rounding of c itself, a shift of
 * about 2 ulp of 2pc in the edge's azimuth: the bound per lobe is
 *     1e-13 + 32 eps 2pc / D
 * (S ~ D^2 doubles D's relative error; measured up to a tenth of it). Each lobe
 * against the quad-precision model, on every ISA, and the ISAs against the scalar
 * path within eval.h's 2e-13. */
static void place_grazing_edges(void)
{
    const double etas[] = {1.55, 644.2514593140164, 1e3, 1e6};
    const double thetas[][2] = {{0.0, 0.0}, {-0.37424600738734548, 0.50008593277211411},
                                {-1.2, 1.2}};
    double worst = 0.0, worst_ratio = 0.0, worst_isa = 0.0;
    int points = 0;
    for (int e = 0; e < 4; ++e) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.eta = etas[e];
        p.eccentricity = 1.0;
        marschner_model_t *m[ISAS] = {NULL, NULL, NULL, NULL};
        for (int i = 0; i < ISAS; ++i) {
            if (!isa_runs[i]) continue;
            setenv("MARSCHNER_ISA", isas[i], 1);
            CHECK(marschner_model_create(&p, &m[i]) == MARSCHNER_SUCCESS, "eta %g: model", p.eta);
            unsetenv("MARSCHNER_ISA");
        }
        for (int t = 0; t < 3; ++t)
            for (int lobe = 1; lobe <= 2; ++lobe)
                for (int k = 2; k <= 12; ++k)
                    for (int sign = -1; sign <= 1; sign += 2) {
                        double ti = thetas[t][0], tr = thetas[t][1], td = 0.5 * (tr - ti);
                        double ep = sqrt(p.eta * p.eta - sin(td) * sin(td)) / cos(td);
                        double c = asin(1.0 / ep), d = pow(10.0, -k);
                        double edge = lobe == 1 ? 2.0 * c + d : PI - 4.0 * c - d;
                        double phi = sign * edge;
                        __float128 ref[9];
                        quad_eval(&p, 0, ti, 0.0, tr, phi, ref);
                        double bound = 1e-13 + 32.0 * DBL_EPSILON * 2.0 * lobe * c / d;
                        double scalar[9];
                        for (int i = 0; i < ISAS; ++i) {
                            if (!m[i]) continue;
                            double rgb[3], lobes[9];
                            marschner_eval_angles(m[i], ti, 0.0, tr, phi, rgb, lobes);
                            if (i == 0) memcpy(scalar, lobes, sizeof scalar);
                            for (int ch = 0; ch < 3; ++ch) {
                                double v = lobes[3 * lobe + ch], s0 = scalar[3 * lobe + ch];
                                worst_isa = fmax(worst_isa, fabs(v - s0) / s0);
                                double want = (double)ref[3 * lobe + ch];
                                double err = fabs(lobes[3 * lobe + ch] - want) / want;
                                CHECK(want > 0 && err <= bound,
                                      "grazing edge (%s, %s): eta %.17g, phi %.17g (D %g): rel error %.3g > bound %.3g: %.17g vs %.17g",
                                      lobe == 1 ? "TT" : "TRT", isas[i], p.eta, phi, d, err, bound,
                                      lobes[3 * lobe + ch], want);
                                worst = fmax(worst, err);
                                worst_ratio = fmax(worst_ratio, err / bound);
                            }
                        }
                        ++points;
                    }
        for (int i = 0; i < ISAS; ++i) marschner_model_destroy(m[i]);
    }
    printf("%-44s %-5s %5d points  worst rel error %.2e  worst error/bound %.3f\n",
           "TT and TRT next to their grazing edges", "cubic", points, worst, worst_ratio);
    /* The finding itself: features TT | GLINTS, the item in a batch of 4. */
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    p.eta = 644.2514593140164;
    p.features = MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_GLINTS;
    double ti[4], pi_[4], tr[4], pr[4], s0[12];
    for (int k = 0; k < 4; ++k)
        ti[k] = -0.37424600738734548, pi_[k] = 1.2896964537976334, tr[k] = 0.50008593277211411,
        pr[k] = 1.2868839952936373;
    for (int i = 0; i < ISAS; ++i) {
        if (!isa_runs[i]) continue;
        marschner_model_t *m = NULL;
        double rgb[12];
        setenv("MARSCHNER_ISA", isas[i], 1);
        CHECK(marschner_model_create(&p, &m) == MARSCHNER_SUCCESS, "eta 644: model");
        unsetenv("MARSCHNER_ISA");
        CHECK(marschner_eval_angles_batch(m, 4, ti, pi_, tr, pr, rgb, NULL) == MARSCHNER_SUCCESS,
              "eta 644: batch");
        if (i == 0) memcpy(s0, rgb, sizeof s0);
        for (int c = 0; c < 12; ++c) worst_isa = fmax(worst_isa, fabs(rgb[c] - s0[c]) / s0[c]);
        marschner_model_destroy(m);
    }
    printf("  every ISA against the scalar path there: %.2e relative at most\n", worst_isa);
    /* eval.h's bound between the kernels and the scalar path (1.3 exceeded it here:
     * 8.9e-8 at the finding) */
    CHECK(worst_isa <= 2e-13, "grazing edges: ISAs differ by %.3g relative (bound 2e-13)",
          worst_isa);
    if (table)
        fprintf(table, "| TT and TRT next to their grazing edges (bound 1e-13 + 32 eps 2pc / D) | cubic | %d | %.2e | | %.3f |\n",
                points, worst, worst_ratio);
}

static void place_phi_special(void)
{
    begin("phi at 0, +-pi and across the wrap");
    pl.sweep = 1;
    for (int j = -200; j <= 200; ++j) add(0.35, 0.0, -0.1, PI + j * 1e-3); /* across +-pi */
    report();
    begin("phi = 0, +-pi exactly, tiny and huge azimuths");
    const double tds[] = {0, 0.3, 0.9, 1.4};
    for (int k = 0; k < 4; ++k) {
        add(-tds[k], 0.0, tds[k], 0.0);
        add(-tds[k], 0.0, tds[k], PI);
        add(-tds[k], 0.0, tds[k], -PI);
        add(-tds[k], 5e-324, tds[k], 1e-310);
        add(-tds[k], 0x1p60, tds[k], 0x1p60 + 256.0); /* phi = 256 rad exactly */
        add(-tds[k], -0x1p60, tds[k], -0x1p60 - 3.0);
    }
    report();
}

static void place_beta(void)
{
    begin("beta -> 0 (2e-8 rad, TT's 1e-8 the smallest accepted)");
    pl.params.beta[0] = 2e-8;
    marschner_params_tie_lobes(&pl.params);
    for (int j = -20; j <= 20; ++j) {
        double th = pl.params.alpha[0] + j * 2.5e-9;
        add(th - 0.2, 0.0, th + 0.2, 0.4);
    }
    report();
    begin("beta large (pi / 2)");
    pl.params.beta[0] = PI / 2;
    marschner_params_tie_lobes(&pl.params);
    pl.params.beta[2] = PI;
    for (int j = 0; j < 200; ++j) add(-1.5 + j * 0.015, 0.0, 1.5 - j * 0.01, j * 0.031);
    report();
}

/* d'Eon's lobe (longitudinal = DEON): its own beta -> 0 and beta = pi, theta at
 * +-fl(pi/2) where S has 1 / cos theta_r, the specular cone, and grazing incidence
 * where theta_i - 2 alpha passes 90 deg (the reflected branch). */
static void place_deon(void)
{
    static const double tis[] = {-1.5707963267948966, -1.5, -0.9, -0.2, 0.0, 0.4, 1.2, 1.5692, 1.5707963267948966};
    begin("d'Eon: beta -> 0 (2e-8 rad, TT's 1e-8)");
    pl.params.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    pl.params.beta[0] = 2e-8;
    marschner_params_tie_lobes(&pl.params);
    for (size_t i = 0; i < sizeof tis / sizeof *tis; ++i)
        for (int l = 0; l < 3; ++l)
            for (int j = -6; j <= 6; ++j) {
                double tr = 2 * pl.params.alpha[l] - tis[i] + j * 1e-8;
                if (fabs(tr) <= PI / 2) add(tis[i], 0.0, tr, 0.4 + 0.4 * l);
            }
    report();
    begin("d'Eon: beta large (R pi/2, TRT pi)");
    pl.params.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    pl.params.beta[0] = PI / 2;
    marschner_params_tie_lobes(&pl.params);
    pl.params.beta[2] = PI;
    for (int j = 0; j < 200; ++j) add(-1.5 + j * 0.015, 0.0, 1.5 - j * 0.01, j * 0.031);
    report();
    begin("d'Eon: theta_r -> +-pi/2, grazing theta_i");
    pl.params.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    for (size_t i = 0; i < sizeof tis / sizeof *tis; ++i)
        for (int e = 1; e <= 16; ++e)
            for (int j = 0; j < 4; ++j) {
                double d = e == 16 ? 0.0 : pow(10.0, -e), phi = -PI + (j + 0.5) * PI / 2;
                add(tis[i], 0.0, PI / 2 - d, phi);
                add(tis[i], 0.0, -(PI / 2 - d), phi);
            }
    report();
    begin("d'Eon: theta_i = -theta_r (specular cone)");
    pl.params.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    pl.sweep = 1;
    for (int k = 0; k <= 400; ++k) {
        double t = -1.5707963267948966 + k * (3.141592653589793 / 400);
        if (k == 400) t = 1.5707963267948966;
        add(t, 0.0, -t, 2.5);
    }
    report();
}

static void grid(void)
{
    for (int i = 0; i < 9; ++i)
        for (int r = 0; r < 9; ++r)
            for (int j = 0; j < 8; ++j)
                add(-1.4 + i * 0.35, 0.2, -1.4 + r * 0.35, -PI + (j + 0.5) * PI / 4);
}

static void place_sigma(void)
{
    const double sig[] = {0.0, 1e3, 1e300, INFINITY};
    const char *names[] = {"sigma_a = 0", "sigma_a = 1e3", "sigma_a = 1e300", "sigma_a = inf"};
    for (int k = 0; k < 4; ++k) {
        begin(names[k]);
        pl.params.sigma_a[0] = pl.params.sigma_a[1] = pl.params.sigma_a[2] = sig[k];
        grid();
        report();
    }
}

static void place_eccentricity(void)
{
    begin("a = 1 - 1e-15 (elliptical path at circular)");
    pl.params.eccentricity = 1 - 1e-15;
    grid();
    report();
    begin("a = 0.72 (far below 0.85)");
    pl.params.eccentricity = 0.72;
    grid();
    report();
}

static void place_eta(void)
{
    begin("eta = 1.1551 (cubic's limit) / 1 + 1e-9 (exact)");
    /* run each mode at its own limit */
    pl.params.eta = 1.1551;
    grid();
    result r = run_place(0);
    printf("%-44s %-5s %5d points  worst rel error %.2e (kappa %.2e)  worst error/bound %.3f\n", pl.name,
           "cubic", r.points, r.worst_err, r.worst_kappa, r.worst_ratio);
    if (table) fprintf(table, "| eta = 1.1551 (the cubic's lower limit) | cubic | %d | %.2e | %.2e | %.3f |\n", r.points, r.worst_err, r.worst_kappa, r.worst_ratio);
    pl.params.eta = 1 + 1e-9;
    r = run_place(1);
    printf("%-44s %-5s %5d points  worst rel error %.2e (kappa %.2e)  worst error/bound %.3f\n", pl.name,
           "exact", r.points, r.worst_err, r.worst_kappa, r.worst_ratio);
    if (table) fprintf(table, "| eta = 1 + 1e-9 (exact only) | exact | %d | %.2e | %.2e | %.3f |\n", r.points, r.worst_err, r.worst_kappa, r.worst_ratio);
    begin("eta = 1e6");
    pl.params.eta = 1e6;
    grid();
    report();
}

/* Places the fuzzers found: eta = 2 at theta_d = 0 (eta' = 2 exactly, where 1/eta'
 * once rounded below 1/2 into the wrong branch and gave 0/0 in exact mode), and a
 * eccentricity a few ulp above 1/sqrt(2) (eta*_1 once rounded to 1 or below). */
static void place_found_by_fuzzing(void)
{
    begin("eta = 2 at theta_d = 0 (eta' = 2 exactly)");
    pl.params.eta = 2.0;
    for (int j = -40; j <= 40; ++j) add(0.0, 0.0, 0.0, j * 0.05);
    add(0.0, 0.0, 0.0, 0.0);
    report();
    begin("a a few ulp above 1/sqrt(2)");
    pl.params.eccentricity = 0.70710678118654768;
    pl.params.eta = 1.16;
    grid();
    report();
}

static void place_denormal(void)
{
    begin("denormal and tiny angles");
    const double tiny[] = {5e-324, 1e-310, 1e-200, 1e-20};
    for (int k = 0; k < 4; ++k) {
        add(tiny[k], 0.0, -tiny[k], tiny[k]);
        add(0.0, tiny[k], 0.0, -tiny[k]);
        add(tiny[k], -tiny[k], tiny[k], 1.0);
    }
    report();
}

/* Property checks with fixed seeds: random fibers in and beyond the typical
 * ranges, random directions, the same bound. */
static void place_random(void)
{
    rng r = {31337};
    for (int set = 0; set < 12; ++set) {
        begin(set < 6 ? "random typical fibers and directions" : "random wide-range fibers and directions");
        marschner_params_t *p = &pl.params;
        int wide = set >= 6;
        p->eta = wide ? rng_range(&r, 1.16, 4.0) : rng_range(&r, 1.5, 1.6);
        for (int c = 0; c < 3; ++c) p->sigma_a[c] = wide ? pow(10.0, rng_range(&r, -3, 2)) : rng_range(&r, 0.2, 3.0);
        p->eccentricity = wide ? rng_range(&r, 0.72, 1.0) : rng_range(&r, 0.85, 1.0);
        p->alpha[0] = rng_range(&r, -10, -5) * DEG;
        p->beta[0] = rng_range(&r, 5, 10) * DEG;
        marschner_params_tie_lobes(p);
        p->glint_scale = rng_range(&r, 0.5, 5);
        p->glint_width = rng_range(&r, 10, 25) * DEG;
        p->glint_fade = rng_range(&r, 0.2, 0.4);
        for (int k = 0; k < 150; ++k) {
            /* uniform on the sphere: theta = asin(2u - 1) */
            add(asin(rng_range(&r, -1, 1)), rng_range(&r, -PI, PI), asin(rng_range(&r, -1, 1)),
                rng_range(&r, -PI, PI));
        }
        report();
    }
}

int main(int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "--markdown")) {
        table = fopen(argv[2], "w");
        if (!table) {
            fprintf(stderr, "test_stability: cannot write %s\n", argv[2]);
            return 2;
        }
        fprintf(table, "# Stability of libmarschner at the model's stiff and extreme places\n\n"
                       "Made by `build/tests/test_stability --markdown docs/stability.md`.\n"
                       "Error: relative error of S (each channel's total) against the quad-precision\n"
                       "evaluation of the same mode (`reference/model_quad.c`). Bound at each point:\n"
                       "1e-13 + 64 eps kappa, kappa the relative condition number of S with respect to\n"
                       "the rounding of theta_h, theta_d and phi. Every point is also checked finite and\n"
                       "non-negative; sweeps are checked for jumps.\n\n"
                       "| place | mode | points | worst relative error | kappa there | worst error / bound |\n"
                       "|---|---|---|---|---|---|\n");
    }
    for (int i = 0; i < ISAS; ++i) {
        const char *why = isa_unavailable(isas[i]);
        isa_runs[i] = why == NULL;
        printf("%s: %s\n", isas[i], why ? why : "every point is evaluated on it");
    }
    place_axis_apart();
    place_axis_together();
    place_merging_roots(0);
    place_merging_roots(1);
    place_eta_prime_two();
    place_range_edges();
    place_grazing_edges();
    place_phi_special();
    place_beta();
    place_deon();
    place_sigma();
    place_eccentricity();
    place_eta();
    place_denormal();
    place_found_by_fuzzing();
    place_random();
    if (table) fclose(table);
    for (int i = 0; i < ISAS; ++i)
        if (isa_runs[i]) printf("%s: worst error / bound %.3g\n", isas[i], isa_worst_ratio[i]);
    return check_finish("test_stability");
}

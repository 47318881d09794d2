/* marschner-bench: error against run time for every evaluation path.
 *
 * Three fixed, seeded workloads: typical hair (fibers drawn in the typical ranges,
 * directions uniform on the sphere), the same fibers made circular (which tables
 * need), and the stiff set (the model's stiff places); and one per scene file
 * (--scene, docs/plan.md), drawn in the scene's ranges. Every path is a row: each
 * mode (Kajiya-Kay fitted to the exact model, the paper's cubic, exact Snell)
 * through the angle batch, single, direction batch and scalar-ISA batch calls,
 * tables of the exact model at three tolerances, each scene's plan beside its
 * full cubic model, and the sampler (ns per sample; the error of its estimate of
 * the directional albedo, measure_sampling). Per row: median, min and max ns per
 * evaluation over repeats on one thread; the implementation error against the
 * quad-precision evaluation of the same mode (on elliptical fibers in exact mode,
 * the quad trace of the ellipse); the approximation error against the
 * quad-precision exact model, as max and rms relative error and as an
 * energy-weighted relative L1 (sum |S - S_exact| / sum S_exact over the
 * workload); and the error against physics, the relative L1 against each traced
 * table (--trace FILE, repeated: S bin-averaged, or N on the specular cone of a
 * smooth fiber). Prints a table; --out DIR also writes bench.csv and bench.json. */
#define _POSIX_C_SOURCE 200112L /* clock_gettime, setenv */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "timing.h"

#include <marschner/marschner.h>

#include "bench.h"
#include "cli.h"
#include "model_quad.h"
#include "output_files_c.h"
#include "scene_file.h"
#include "share_dir.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define FIBERS 6
static int per_fiber = 1500; /* points per fiber of the fixed workloads (--points) */
#define TRACES 4 /* traced fibers at most (--trace, repeated) */
#define SCENES 4 /* scene files at most (--scene, repeated) */

typedef struct workload {
    const char *name;
    int fibers;
    int n[FIBERS];                  /* points per fiber */
    marschner_params_t params[FIBERS];
    double *ti[FIBERS], *pi_[FIBERS], *tr[FIBERS], *pr[FIBERS];
    double *ref_exact[FIBERS];      /* 3 per point: the quad exact model */
    double *ref_cubic[FIBERS];      /* 3 per point: the quad cubic model */
    double *wi[FIBERS], *wr[FIBERS], *tg[FIBERS], *vv[FIBERS]; /* the same, as vectors */
    double floor_scale;             /* errors below this S are measured at this scale */
    int circular;                   /* every fiber has a = 1: tables apply */
    marschner_plan_t *plan;         /* a scene's workload: its plan; else NULL */
    marschner_plan_info_t plan_info;
    double plan_floor;              /* the scene's floor */
} workload;

/* The run's outputs while they are open: a failure that exits (xmalloc, fail)
 * removes their temporary files on the way out. */
static output_files *open_outputs;
static void remove_temporaries(void)
{
    output_files_close(open_outputs);
    open_outputs = NULL;
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n);
    if (!p) {
        fprintf(stderr, "marschner-bench: out of memory\n");
        exit(1);
    }
    return p;
}

static void alloc_fiber(workload *w, int f, int n)
{
    w->n[f] = n;
    w->ti[f] = xmalloc(n * sizeof(double));
    w->pi_[f] = xmalloc(n * sizeof(double));
    w->tr[f] = xmalloc(n * sizeof(double));
    w->pr[f] = xmalloc(n * sizeof(double));
    w->ref_exact[f] = xmalloc(3 * n * sizeof(double));
    w->ref_cubic[f] = xmalloc(3 * n * sizeof(double));
    w->wi[f] = xmalloc(3 * n * sizeof(double));
    w->wr[f] = xmalloc(3 * n * sizeof(double));
    w->tg[f] = xmalloc(3 * n * sizeof(double));
    w->vv[f] = xmalloc(3 * n * sizeof(double));
}

/* Each point's directions in a frame of its own: a fixed-seed rotation, the
 * tangent and v at scales that are not 1. */
static void make_vectors(workload *w)
{
    bench_seed(777);
    for (int f = 0; f < w->fibers; ++f)
        for (int k = 0; k < w->n[f]; ++k) {
            double u[3], a[3], v[3], x[3], len;
            do {
                for (int j = 0; j < 3; ++j) a[j] = bench_uniform(-1, 1), x[j] = bench_uniform(-1, 1);
                len = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            } while (len < 0.1 || len > 1);
            for (int j = 0; j < 3; ++j) u[j] = a[j] / len;
            double along = x[0] * u[0] + x[1] * u[1] + x[2] * u[2];
            for (int j = 0; j < 3; ++j) v[j] = x[j] - along * u[j];
            len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if (len < 1e-3) v[0] = -u[1], v[1] = u[0], v[2] = 0, len = sqrt(u[0] * u[0] + u[1] * u[1]);
            for (int j = 0; j < 3; ++j) v[j] /= len;
            double ww[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
            double ti = w->ti[f][k], pi_ = w->pi_[f][k], tr = w->tr[f][k], pr = w->pr[f][k];
            for (int j = 0; j < 3; ++j) {
                w->wi[f][3 * k + j] = sin(ti) * u[j] + cos(ti) * (cos(pi_) * v[j] + sin(pi_) * ww[j]);
                w->wr[f][3 * k + j] = 2.0 * (sin(tr) * u[j] + cos(tr) * (cos(pr) * v[j] + sin(pr) * ww[j]));
                w->tg[f][3 * k + j] = 3.0 * u[j];
                w->vv[f][3 * k + j] = 0.5 * v[j];
            }
        }
}

static void make_typical(workload *w, int circular)
{
    w->name = circular ? "circular" : "typical";
    w->circular = circular;
    w->fibers = FIBERS;
    bench_seed(20261214);
    for (int f = 0; f < FIBERS; ++f) {
        marschner_params_t *p = &w->params[f];
        MARSCHNER_PARAMS_INIT(p);
        p->eta = bench_uniform(1.5, 1.6);
        for (int c = 0; c < 3; ++c) p->sigma_a[c] = bench_uniform(0.2, 3.0);
        p->eccentricity = bench_uniform(0.85, 1.0);
        p->alpha[0] = bench_uniform(-10, -5) * DEG;
        p->beta[0] = bench_uniform(5, 10) * DEG;
        marschner_params_tie_lobes(p);
        p->glint_scale = bench_uniform(0.5, 5);
        p->glint_width = bench_uniform(10, 25) * DEG;
        p->glint_fade = bench_uniform(0.2, 0.4);
        if (circular) p->eccentricity = 1.0;
        alloc_fiber(w, f, per_fiber);
        for (int k = 0; k < per_fiber; ++k) { /* uniform on the sphere */
            w->ti[f][k] = asin(bench_uniform(-1, 1));
            w->tr[f][k] = asin(bench_uniform(-1, 1));
            w->pi_[f][k] = bench_uniform(-PI, PI);
            w->pr[f][k] = bench_uniform(-PI, PI);
        }
    }
}

/* The stiff places of docs/model.md, on the default fiber and two variants. */
static void make_stiff(workload *w)
{
    w->name = "stiff";
    w->circular = 0;
    w->fibers = 3;
    bench_seed(424242);
    for (int f = 0; f < 3; ++f) {
        marschner_params_t *p = &w->params[f];
        MARSCHNER_PARAMS_INIT(p);
        if (f == 1) p->eccentricity = 0.75, p->sigma_a[0] = 0.0;
        if (f == 2) p->eta = 1.2, p->beta[0] = 1e-3, marschner_params_tie_lobes(p);
        alloc_fiber(w, f, per_fiber);
        int n = 0;
        double eta = p->eta;
        while (n < per_fiber) {
            int kind = n % 6;
            double e = pow(10.0, -bench_uniform(1, 15)) * (bench_uniform(0, 1) < 0.5 ? -1 : 1);
            double ti, tr, pr;
            double td = bench_uniform(0, 80) * DEG;
            double s = sin(td), ep = sqrt(eta * eta - s * s) / cos(td), c = asin(1 / ep);
            if (kind == 0) { /* theta_d -> 90 deg */
                ti = -(PI / 2 - fabs(e));
                tr = PI / 2 - fabs(e) * bench_uniform(0.5, 2);
                pr = bench_uniform(-PI, PI);
            } else if (kind == 1) { /* along the fiber */
                ti = tr = (bench_uniform(0, 1) < 0.5 ? 1 : -1) * (PI / 2 - fabs(e));
                pr = bench_uniform(-PI, PI);
            } else if (kind == 2 && ep < 2) { /* merging roots at the cubic caustic */
                double gc = PI / 2 * sqrt(1 - PI / (6 * c));
                double phic = (12 * c / PI - 2) * gc - 16 * c / (PI * PI * PI) * gc * gc * gc;
                ti = -td, tr = td, pr = phic + e;
            } else if (kind == 3) { /* eta' = 2 */
                double s2 = (4 - eta * eta) / 3;
                double t2 = s2 > 0 ? asin(sqrt(s2)) : 0.7;
                ti = -(t2 + e * 1e-3), tr = t2 + e * 1e-3, pr = bench_uniform(-0.5, 0.5);
            } else if (kind == 4) { /* |h| -> 1: the TT and TRT range ends */
                ti = -td, tr = td, pr = (bench_uniform(0, 1) < 0.5 ? 2 * c : fabs(4 * c - PI)) + e;
            } else { /* phi at 0 and +-pi */
                ti = -td, tr = td * bench_uniform(-1, 1), pr = (bench_uniform(0, 1) < 0.5 ? 0 : PI) + e;
            }
            w->ti[f][n] = ti, w->tr[f][n] = tr, w->pi_[f][n] = 0.0, w->pr[f][n] = pr;
            ++n;
        }
    }
}

/* A scene of examples/scenes (docs/plan.md) and its plan: fibers drawn uniformly in
 * the scene's ranges (sigma_a up to 4 times its least where it reaches inf), the
 * directions uniform on the sphere within its theta ranges and |phi| range. */
#define SCENE_FIBERS 3
#define SCENE_PER_FIBER 500
static int make_scene(workload *w, const char *file, unsigned long long seed)
{
    marschner_scene_t sc;
    char name[128], error[512];
    if (scene_file_read(file, &sc, name, sizeof name, error, sizeof error) != 0) {
        fprintf(stderr, "marschner-bench: %s\n", error);
        return 0;
    }
    marschner_result_t rc = marschner_plan_create(&sc, &w->plan);
    if (rc != MARSCHNER_SUCCESS) {
        fprintf(stderr, "marschner-bench: plan of %s: %s\n", file, marschner_result_message(rc));
        return 0;
    }
    w->plan_info.size = sizeof w->plan_info;
    marschner_plan_get_info(w->plan, &w->plan_info);
    w->plan_floor = sc.floor;
    static char labels[8][32];
    static int n_labels;
    char *label = labels[n_labels++ % 8];
    const char *slash = strrchr(file, '/');
    snprintf(label, sizeof labels[0], "%s", slash ? slash + 1 : file);
    char *dot = strstr(label, ".scene");
    if (dot) *dot = 0;
    w->name = label;
    w->circular = 0;
    w->fibers = SCENE_FIBERS;
    bench_seed(seed);
#define DRAW(r) bench_uniform((r).min, (r).max)
    for (int f = 0; f < SCENE_FIBERS; ++f) {
        marschner_params_t *p = &w->params[f];
        MARSCHNER_PARAMS_INIT(p);
        p->azimuthal = sc.azimuthal;
        p->eta = DRAW(sc.eta);
        for (int c = 0; c < 3; ++c)
            p->sigma_a[c] = isinf(sc.sigma_a[c].max) ? bench_uniform(sc.sigma_a[c].min, 4 * sc.sigma_a[c].min)
                                                      : DRAW(sc.sigma_a[c]);
        p->eccentricity = DRAW(sc.eccentricity);
        p->alpha[0] = DRAW(sc.alpha_r);
        p->beta[0] = DRAW(sc.beta_r);
        marschner_params_tie_lobes(p);
        p->glint_scale = DRAW(sc.glint_scale);
        p->glint_width = DRAW(sc.glint_width);
        p->glint_fade = DRAW(sc.glint_fade);
        p->glint_limit = DRAW(sc.glint_limit);
        alloc_fiber(w, f, SCENE_PER_FIBER);
        for (int k = 0; k < SCENE_PER_FIBER; ++k) {
            w->ti[f][k] = asin(bench_uniform(sin(sc.theta_i.min), sin(sc.theta_i.max)));
            w->tr[f][k] = asin(bench_uniform(sin(sc.theta_r.min), sin(sc.theta_r.max)));
            w->pi_[f][k] = bench_uniform(-PI, PI);
            double phi = DRAW(sc.phi) * (bench_uniform(0, 1) < 0.5 ? -1 : 1), pr = w->pi_[f][k] + phi;
            w->pr[f][k] = pr > PI ? pr - 2 * PI : pr <= -PI ? pr + 2 * PI : pr;
        }
    }
#undef DRAW
    return 1;
}

static void compute_references(workload *w)
{
    double sum = 0;
    int count = 0;
    for (int f = 0; f < w->fibers; ++f)
        for (int k = 0; k < w->n[f]; ++k) {
            __float128 l[9];
            for (int exact = 0; exact < 2; ++exact) {
                quad_eval(&w->params[f], exact, w->ti[f][k], w->pi_[f][k], w->tr[f][k], w->pr[f][k], l);
                double *out = exact ? w->ref_exact[f] : w->ref_cubic[f];
                for (int c = 0; c < 3; ++c) out[3 * k + c] = (double)(l[c] + l[3 + c] + l[6 + c]);
            }
            sum += log(fmax(w->ref_exact[f][3 * k], 1e-300));
            ++count;
        }
    /* 1e-3 of the geometric mean S: tails far below it are compared at that scale. */
    w->floor_scale = 1e-3 * exp(sum / count);
}

enum { MODE_KK, MODE_CUBIC, MODE_EXACT, MODES };
static const char *mode_names[MODES] = {"kajiya-kay", "cubic", "exact"};

/* How a path evaluates: the angle batch, its single call, the direction batch,
 * the angle batch with the SIMD path capped to scalar (MARSCHNER_ISA, read at model
 * creation), or a table of N_p (of the exact model) at a tolerance. */
enum { CALL_BATCH, CALL_SINGLE, CALL_DIRS, CALL_SCALAR, CALL_TABLE, CALL_PLAN, CALL_SAMPLE };

typedef struct path {
    int mode, call;
    double tolerance; /* tables only; 0: a table row --tables left out */
    const char *name; /* the call's column */
} path;

/* The table rows: up to TABLES tolerances (--tables), each row named by its text. */
#define TABLES 3
static char table_names[TABLES][48] = {"table 1e-1", "table 1e-2", "table 1e-3"};
static path paths[] = {
    {MODE_KK, CALL_BATCH, 0, "batch"},      {MODE_KK, CALL_SINGLE, 0, "single"},
    {MODE_KK, CALL_DIRS, 0, "dirs"},        {MODE_CUBIC, CALL_BATCH, 0, "batch"},
    {MODE_CUBIC, CALL_SINGLE, 0, "single"}, {MODE_CUBIC, CALL_DIRS, 0, "dirs"},
    {MODE_CUBIC, CALL_SCALAR, 0, "scalar"}, {MODE_EXACT, CALL_BATCH, 0, "batch"},
    {MODE_EXACT, CALL_SINGLE, 0, "single"}, {MODE_EXACT, CALL_DIRS, 0, "dirs"},
    {MODE_EXACT, CALL_SCALAR, 0, "scalar"}, {MODE_EXACT, CALL_TABLE, 1e-1, table_names[0]},
    {MODE_EXACT, CALL_TABLE, 1e-2, table_names[1]}, {MODE_EXACT, CALL_TABLE, 1e-3, table_names[2]},
    /* A scene's plan (marschner_plan_model_create), on the scene's own workload. */
    {MODE_CUBIC, CALL_PLAN, 0, "plan"},
    /* marschner_sample_angles_batch: ns per sample; errors of the estimate of the
     * directional albedo (measure_sampling). */
    {MODE_CUBIC, CALL_SAMPLE, 0, "sample"},  {MODE_EXACT, CALL_SAMPLE, 0, "sample"},
};
#define PATHS ((int)(sizeof paths / sizeof paths[0]))

typedef struct row {
    const char *workload, *mode, *call;
    double median, min, max;        /* ns per evaluation */
    double total_max, total_rms;    /* against the quad exact model */
    double total_l1;                /* energy-weighted: sum |S - S_exact| / sum S_exact */
    double impl_max, impl_rms;      /* against the quad model of the same mode */
    double phys_l1[TRACES];         /* against each traced fiber; NaN if not measured */
    int worst_fiber, worst_point;   /* where impl_max was seen */
} row;

/* Kajiya-Kay's sin^p(T, H), written independently of the library: H = L + V from
 * the direction vectors in the fiber frame (T along the first axis), in long double. */
static double kk_specular(double theta_i, double phi_i, double theta_r, double phi_r, double p)
{
    long double h[3] = {sinl(theta_i) + sinl(theta_r),
                        cosl(theta_i) * cosl(phi_i) + cosl(theta_r) * cosl(phi_r),
                        cosl(theta_i) * sinl(phi_i) + cosl(theta_r) * sinl(phi_r)};
    long double across = h[1] * h[1] + h[2] * h[2], total = across + h[0] * h[0];
    return (double)powl(total > 0 ? across / total : 1.0L, 0.5L * p);
}

/* Kajiya-Kay's K_d, K_s per channel and exponent, fitted to the exact model by
 * least squares on the floored relative error, over a grid of exponents. */
static void fit_kajiya_kay(const workload *w, int f, marschner_params_t *p)
{
    double best = HUGE_VAL;
    marschner_params_t trial = *p;
    trial.kind = MARSCHNER_KIND_KAJIYA_KAY;
    int n = w->n[f];
    /* sin^2(T, H) per point once; sin^p = (sin^2)^(p/2) per exponent. */
    double *base = xmalloc(n * sizeof(double)), *sp = xmalloc(n * sizeof(double));
    for (int k = 0; k < n; ++k) base[k] = kk_specular(w->ti[f][k], w->pi_[f][k], w->tr[f][k], w->pr[f][k], 2.0);
    for (int g = 0; g <= 48; ++g) {
        double e = pow(10.0, 3.0 * g / 48.0); /* 1 .. 1000 */
        double cost = 0, kd[3], ks[3];
        for (int k = 0; k < n; ++k) sp[k] = (double)powl(base[k], 0.5L * e);
        for (int c = 0; c < 3; ++c) {
            /* minimise sum wt (kd + ks s - S)^2, wt = 1/max(S, floor)^2 */
            double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
            for (int k = 0; k < n; ++k) {
                double S = w->ref_exact[f][3 * k + c], wt = 1 / pow(fmax(S, w->floor_scale), 2);
                a11 += wt, a12 += wt * sp[k], a22 += wt * sp[k] * sp[k], b1 += wt * S, b2 += wt * sp[k] * S;
            }
            double det = a11 * a22 - a12 * a12;
            kd[c] = det > 0 ? (b1 * a22 - b2 * a12) / det : b1 / a11;
            ks[c] = det > 0 ? (a11 * b2 - a12 * b1) / det : 0;
            if (kd[c] < 0) kd[c] = 0, ks[c] = a22 > 0 ? b2 / a22 : 0;
            if (ks[c] < 0) ks[c] = 0, kd[c] = b1 / a11;
            for (int k = 0; k < n; ++k) {
                double S = w->ref_exact[f][3 * k + c];
                double r = (kd[c] + ks[c] * sp[k] - S) / fmax(S, w->floor_scale);
                cost += r * r;
            }
        }
        if (cost < best) {
            best = cost;
            trial.kk_exponent = e;
            for (int c = 0; c < 3; ++c) trial.kk_diffuse[c] = kd[c], trial.kk_specular[c] = ks[c];
        }
    }
    free(base), free(sp);
    *p = trial;
}

/* Closes f, written in place of the output `path`; 0 with a message naming path
 * if any write or the close failed. */
static int close_out(FILE *f, const char *path)
{
    int failed = ferror(f);
    int err = errno;
    if (fclose(f) != 0 && !failed) failed = 1, err = errno;
    if (failed) fprintf(stderr, "marschner-bench: %s: write error: %s\n", path, strerror(err ? err : EIO));
    return !failed;
}

/* A string as a JSON string's contents: quotes, backslashes and control
 * characters escaped. */
static void json_string(FILE *f, const char *s)
{
    for (; *s; ++s) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
}

/* An evaluator for one path and fiber: its model (and table), made from params. */
typedef struct evaluator {
    marschner_model_t *model;
    marschner_table_t *table;
} evaluator;

static void fail(marschner_result_t rc, const char *what)
{
    fprintf(stderr, "marschner-bench: %s: %s\n", what, marschner_result_message(rc));
    exit(1);
}

/* params as the path needs them; Kajiya-Kay is fitted beforehand by the caller. */
static evaluator evaluator_make(const path *pa, const marschner_params_t *params, const marschner_plan_t *plan)
{
    evaluator e = {NULL, NULL};
    marschner_params_t p = *params;
    p.azimuthal = pa->mode == MODE_EXACT ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
    if (pa->call == CALL_SCALAR) setenv("MARSCHNER_ISA", "scalar", 1);
    marschner_result_t rc =
        pa->call == CALL_PLAN ? marschner_plan_model_create(plan, &p, &e.model) : marschner_model_create(&p, &e.model);
    if (pa->call == CALL_SCALAR) unsetenv("MARSCHNER_ISA");
    if (rc != MARSCHNER_SUCCESS) fail(rc, "model");
    if (pa->call == CALL_TABLE) {
        marschner_table_desc_t d;
        marschner_table_desc_init(&d, sizeof d);
        d.tolerance = pa->tolerance;
        rc = marschner_table_create(e.model, &d, &e.table);
        if (rc != MARSCHNER_SUCCESS) {
            fprintf(stderr, "marschner-bench: table at tolerance %g, eta %g: %s\n", pa->tolerance, p.eta,
                    marschner_result_message(rc));
            exit(1);
        }
    }
    return e;
}

static void evaluator_destroy(evaluator *e)
{
    marschner_table_destroy(e->table);
    marschner_model_destroy(e->model);
}

static void evaluate(const path *pa, const evaluator *e, int n, const double *ti, const double *pi_,
                     const double *tr, const double *pr, const double *wi, const double *wr,
                     const double *tg, const double *vv, double *out)
{
    marschner_result_t rc = MARSCHNER_SUCCESS;
    switch (pa->call) {
    case CALL_SINGLE:
        for (int k = 0; k < n && rc == MARSCHNER_SUCCESS; ++k)
            rc = marschner_eval_angles(e->model, ti[k], pi_[k], tr[k], pr[k], out + 3 * k, NULL);
        break;
    case CALL_DIRS: rc = marschner_eval_dirs_batch(e->model, n, wi, wr, tg, vv, out, NULL); break;
    case CALL_TABLE: rc = marschner_table_eval_angles_batch(e->table, n, ti, pi_, tr, pr, out, NULL); break;
    default: rc = marschner_eval_angles_batch(e->model, n, ti, pi_, tr, pr, out, NULL); break;
    }
    if (rc != MARSCHNER_SUCCESS) fail(rc, "evaluation");
}

/* A traced fiber: a table of S (or, of a smooth fiber, N on the specular cone)
 * from marschner-trace (data/README.md), its fiber's model parameters, and the
 * points its bins are averaged over. */
#define TRACE_SUB 3   /* points per S bin and axis */
#define TRACE_SUB_N 9 /* points per N bin, in phi */
typedef struct trace_data {
    const char *label;           /* the file's name without folder and .csv */
    int quantity_n;              /* a table of N(phi) on the cone, not of S */
    int sub;                     /* points per bin */
    int kk_fitted;
    marschner_params_t kk;       /* Kajiya-Kay fitted to the exact model at the points */
    int bins;                    /* rows of the table */
    double *ti, *pi_, *tr, *pr;  /* bin centres, radians */
    double *s, *sigma;           /* 3 per bin: traced S and its standard error */
    double d_theta, d_phi;       /* bin widths */
    marschner_params_t params;
    workload points;             /* one fiber: TRACE_SUB^2 points per bin */
} trace_data;

/* The most bins a traced table may have here: each becomes 9 points of 22
 * doubles and their errors, about 1.6 KB, so 200000 bins take some 320 MB. */
#define TRACE_MAX_BINS 200000

/* Reads a traced table (CSV or EXR, through tools/tables); 0 with a message if it cannot. */
static int trace_load(const char *file, trace_data *t)
{
    bench_traced_table table;
    char error[1024];
    if (!bench_traced_table_read(file, TRACE_MAX_BINS, &table, error, sizeof error)) {
        fprintf(stderr, "marschner-bench: %s\n", error);
        return 0;
    }
    const char *slash = strrchr(file, '/');
    static char labels[TRACES][64];
    static int n_labels;
    char *label = labels[n_labels++ % TRACES];
    snprintf(label, sizeof labels[0], "%s", slash ? slash + 1 : file);
    char *dot = strrchr(label, '.');
    if (dot && (!strcmp(dot, ".csv") || !strcmp(dot, ".exr"))) *dot = 0;
    t->label = label;
    t->quantity_n = table.quantity_n;
    t->bins = (int)table.bins;
    t->ti = xmalloc(table.bins * sizeof(double)), t->pi_ = xmalloc(table.bins * sizeof(double));
    t->tr = xmalloc(table.bins * sizeof(double)), t->pr = xmalloc(table.bins * sizeof(double));
    t->s = xmalloc(3 * table.bins * sizeof(double)), t->sigma = xmalloc(3 * table.bins * sizeof(double));
    for (size_t b = 0; b < table.bins; ++b) {
        t->ti[b] = table.theta_i[b] * DEG, t->pi_[b] = table.phi_i[b] * DEG;
        t->tr[b] = table.theta_r[b] * DEG, t->pr[b] = table.phi_r[b] * DEG;
        for (int c = 0; c < 3; ++c) t->s[3 * b + c] = table.value[3 * b + c], t->sigma[3 * b + c] = table.sigma[3 * b + c];
    }
    double eta = table.eta, ratio = table.axis_ratio, tilt = table.tilt_deg, rough = table.roughness_deg;
    double tb = table.theta_bins, pb = table.phi_bins, sigma[3] = {table.sigma_a[0], table.sigma_a[1], table.sigma_a[2]};
    bench_traced_table_free(&table);
    t->d_theta = PI / tb, t->d_phi = 2 * PI / pb;
    if (t->quantity_n && (tilt != 0 || rough != 0)) {
        fprintf(stderr, "marschner-bench: %s: N on the cone needs a smooth untilted fiber\n", file);
        return 0;
    }
    /* S of a smooth fiber is a delta on the cone, which no model of beta > 0 bins. */
    if (!t->quantity_n && !(rough > 0)) {
        fprintf(stderr, "marschner-bench: %s: a table of S needs a rough fiber (roughness_deg %g; "
                        "trace a smooth one with --quantity N)\n", file, rough);
        return 0;
    }
    /* The fiber as the model sees it: the tilt is alpha_R, the roughness beta_R
     * (docs/fit.md: fits recover them within 3 and 2 deg), the lobes tied. */
    marschner_params_t *p = &t->params;
    MARSCHNER_PARAMS_INIT(p);
    p->eta = eta, p->eccentricity = ratio;
    for (int c = 0; c < 3; ++c) p->sigma_a[c] = sigma[c];
    p->alpha[0] = tilt * DEG, p->beta[0] = rough * DEG;
    marschner_params_tie_lobes(p);
    if (t->quantity_n) { /* on the cone every lobe's M_p is g(beta; 0): N = S cos^2 theta_d / g(beta; 0) */
        for (int l = 0; l < 3; ++l) p->alpha[l] = 0.0, p->beta[l] = 5 * DEG;
    }
    /* The sub-points: TRACE_SUB^2 per S bin, at the centres of equal parts; TRACE_SUB_N
     * per N bin, in phi on the cone. */
    t->sub = t->quantity_n ? TRACE_SUB_N : TRACE_SUB * TRACE_SUB;
    workload *w = &t->points;
    memset(w, 0, sizeof *w);
    w->name = "traced";
    w->fibers = 1;
    w->params[0] = *p;
    alloc_fiber(w, 0, t->bins * t->sub);
    for (int b = 0; b < t->bins; ++b)
        for (int j = 0; j < t->sub; ++j) {
            int k = b * t->sub + j;
            double dt = ((j / TRACE_SUB) + 0.5) / TRACE_SUB - 0.5, dp = ((j % TRACE_SUB) + 0.5) / TRACE_SUB - 0.5;
            if (t->quantity_n) dt = 0, dp = (j + 0.5) / TRACE_SUB_N - 0.5;
            w->ti[0][k] = t->ti[b], w->pi_[0][k] = t->pi_[b];
            w->tr[0][k] = t->tr[b] + dt * t->d_theta, w->pr[0][k] = t->pr[b] + dp * t->d_phi;
        }
    make_vectors(w);
    return 1;
}

/* The relative L1 of the path's bin-averaged S against the traced S, each bin
 * weighted by its solid angle (cos theta_r); of N, bins of equal width in phi. */
static double trace_error(const trace_data *t, const path *pa, const evaluator *e, double *noise)
{
    const workload *w = &t->points;
    int n = w->n[0];
    double *out = xmalloc(3 * n * sizeof(double));
    evaluate(pa, e, n, w->ti[0], w->pi_[0], w->tr[0], w->pr[0], w->wi[0], w->wr[0], w->tg[0], w->vv[0], out);
    double diff = 0, total = 0, sig = 0;
    for (int b = 0; b < t->bins; ++b) {
        double mean[3] = {0, 0, 0}, wsum = 0;
        for (int j = 0; j < t->sub; ++j) {
            int k = b * t->sub + j;
            double cw = t->quantity_n ? 1.0 : cos(w->tr[0][k]);
            wsum += cw;
            for (int c = 0; c < 3; ++c) mean[c] += cw * out[3 * k + c];
        }
        double solid = cos(t->tr[b]);
        if (t->quantity_n) {
            double cd = cos((t->tr[b] - t->ti[b]) / 2), beta = t->params.beta[0];
            double g0 = 1 / (beta * sqrt(2 * PI));
            for (int c = 0; c < 3; ++c) mean[c] *= cd * cd / g0;
            solid = 1.0;
        }
        for (int c = 0; c < 3; ++c) {
            diff += solid * fabs(mean[c] / wsum - t->s[3 * b + c]);
            total += solid * t->s[3 * b + c];
            sig += solid * t->sigma[3 * b + c];
        }
    }
    free(out);
    if (noise) *noise = sig / total;
    return diff / total;
}

static row measure(const workload *w, const path *pa, int repeats)
{
    row r = {w->name, mode_names[pa->mode], pa->name, 0, 0, 0, 0, 0, 0, 0, 0, {NAN, NAN, NAN, NAN}, 0, 0};
    evaluator ev[FIBERS];
    double *out[FIBERS];
    marschner_params_t used[FIBERS];
    int total = 0;
    for (int f = 0; f < w->fibers; ++f) {
        used[f] = w->params[f];
        if (pa->mode == MODE_KK) fit_kajiya_kay(w, f, &used[f]);
        ev[f] = evaluator_make(pa, &used[f], w->plan);
        out[f] = xmalloc(3 * w->n[f] * sizeof(double));
        total += w->n[f];
    }
    double times[64];
    for (int rep = 0; rep < repeats; ++rep) {
        double t0 = timing_now_ns();
        for (int f = 0; f < w->fibers; ++f)
            evaluate(pa, &ev[f], w->n[f], w->ti[f], w->pi_[f], w->tr[f], w->pr[f], w->wi[f], w->wr[f], w->tg[f],
                     w->vv[f], out[f]);
        times[rep] = (timing_now_ns() - t0) / total;
    }
    qsort(times, repeats, sizeof times[0], timing_cmp_double);
    r.median = times[repeats / 2], r.min = times[0], r.max = times[repeats - 1];

    double sum_t = 0, sum_i = 0, l1 = 0, l1_ref = 0;
    int count = 0;
    for (int f = 0; f < w->fibers; ++f) {
        for (int k = 0; k < w->n[f]; ++k)
            for (int c = 0; c < 3; ++c) {
                double s = out[f][3 * k + c], ex = w->ref_exact[f][3 * k + c];
                double et = fabs(s - ex) / fmax(ex, w->floor_scale);
                double own;
                if (pa->mode == MODE_KK) { /* Kajiya-Kay's own value, in long double */
                    const marschner_params_t *p = &used[f];
                    own = p->kk_diffuse[c] + p->kk_specular[c] * kk_specular(w->ti[f][k], w->pi_[f][k], w->tr[f][k],
                                                                             w->pr[f][k], p->kk_exponent);
                } else {
                    /* a table's own mode is the exact model it tabulates */
                    own = pa->mode == MODE_EXACT ? ex : w->ref_cubic[f][3 * k + c];
                }
                double ei = own > 0 ? fabs(s - own) / own : fabs(s);
                r.total_max = fmax(r.total_max, et);
                if (ei > r.impl_max) r.impl_max = ei, r.worst_fiber = f, r.worst_point = k;
                sum_t += et * et, sum_i += ei * ei;
                l1 += fabs(s - ex), l1_ref += ex;
                ++count;
            }
        free(out[f]);
    }
    r.total_rms = sqrt(sum_t / count), r.impl_rms = sqrt(sum_i / count);
    r.total_l1 = l1 / l1_ref;
    for (int f = 0; f < w->fibers; ++f) evaluator_destroy(&ev[f]);
    return r;
}

/* The sampling rows: the estimate of the directional albedo
 * E_c(omega_r) = int S'_c cos theta_i d omega_i (S' = S / 2, sample.h) as the mean
 * weight of SAMPLE_COUNT draws of marschner_sample_angles_batch, at SAMPLE_DIRS
 * outgoing directions per fiber (the workload's first), against E by quadrature
 * of the library's model (Gauss-Legendre in theta_i, QUAD_THETA nodes; QUAD_PHI
 * uniform in phi_i, periodic): impl against the same mode's E, appr against the
 * exact mode's. Timing: ns per sample of the batch call. */
#define SAMPLE_DIRS 8
#define SAMPLE_COUNT 1024
#define QUAD_THETA 256
#define QUAD_PHI 512

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from Chebyshev guesses). */
static void gauss_legendre(int n, double *x, double *wt)
{
    for (int i = 0; i < n; ++i) {
        double z = cos(PI * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = z;
            for (int k = 2; k <= n; ++k) {
                double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1, p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1);
            double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16) break;
        }
        x[i] = z, wt[i] = 2 / ((1 - z * z) * dp * dp);
    }
}

/* E_c at (theta_r, phi_r) by quadrature of model m. */
static void albedo_quadrature(const marschner_model_t *m, double theta_r, double phi_r, double out[3])
{
    static double x[QUAD_THETA], wt[QUAD_THETA];
    static int ready;
    if (!ready) gauss_legendre(QUAD_THETA, x, wt), ready = 1;
    int n = QUAD_THETA * QUAD_PHI;
    double *ti = xmalloc(n * sizeof(double)), *pi_ = xmalloc(n * sizeof(double));
    double *tr = xmalloc(n * sizeof(double)), *pr = xmalloc(n * sizeof(double)), *s = xmalloc(3 * n * sizeof(double));
    for (int a = 0; a < QUAD_THETA; ++a)
        for (int b = 0; b < QUAD_PHI; ++b) {
            int k = a * QUAD_PHI + b;
            ti[k] = x[a] * PI / 2, pi_[k] = -PI + 2 * PI * (b + 0.5) / QUAD_PHI, tr[k] = theta_r, pr[k] = phi_r;
        }
    marschner_result_t rc = marschner_eval_angles_batch(m, n, ti, pi_, tr, pr, s, NULL);
    if (rc != MARSCHNER_SUCCESS) fail(rc, "albedo quadrature");
    out[0] = out[1] = out[2] = 0;
    for (int a = 0; a < QUAD_THETA; ++a) {
        double c = cos(x[a] * PI / 2), wa = wt[a] * PI / 2 * (2 * PI / QUAD_PHI) * c * c / 2; /* S' cos^2 */
        for (int b = 0; b < QUAD_PHI; ++b)
            for (int ch = 0; ch < 3; ++ch) out[ch] += wa * s[3 * (a * QUAD_PHI + b) + ch];
    }
    free(ti), free(pi_), free(tr), free(pr), free(s);
}

static row measure_sampling(const workload *w, const path *pa, int repeats)
{
    row r = {w->name, mode_names[pa->mode], pa->name, 0, 0, 0, 0, 0, 0, 0, 0, {NAN, NAN, NAN, NAN}, 0, 0};
    int n = SAMPLE_DIRS * SAMPLE_COUNT;
    double *tr = xmalloc(n * sizeof(double)), *pr = xmalloc(n * sizeof(double)), *u = xmalloc(4 * n * sizeof(double));
    double *ti = xmalloc(n * sizeof(double)), *pi_ = xmalloc(n * sizeof(double)), *pdf = xmalloc(n * sizeof(double));
    double *weight = xmalloc(3 * n * sizeof(double));
    double times[64];
    for (int rep = 0; rep < repeats; ++rep) times[rep] = 0;
    double sum_i = 0, sum_t = 0, l1 = 0, l1_ref = 0;
    int count = 0;
    bench_seed(31337);
    for (int f = 0; f < w->fibers; ++f) {
        marschner_params_t p = w->params[f];
        marschner_model_t *m, *ex;
        p.azimuthal = pa->mode == MODE_EXACT ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
        marschner_result_t rc = marschner_model_create(&p, &m);
        if (rc != MARSCHNER_SUCCESS) fail(rc, "sampling model");
        p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
        if ((rc = marschner_model_create(&p, &ex)) != MARSCHNER_SUCCESS) fail(rc, "sampling model");
        for (int k = 0; k < n; ++k) tr[k] = w->tr[f][k / SAMPLE_COUNT], pr[k] = w->pr[f][k / SAMPLE_COUNT];
        for (int k = 0; k < 4 * n; ++k) u[k] = bench_uniform(0, 1);
        for (int rep = 0; rep < repeats; ++rep) {
            double t0 = timing_now_ns();
            rc = marschner_sample_angles_batch(m, n, tr, pr, u, ti, pi_, pdf, weight);
            times[rep] += (timing_now_ns() - t0) / (n * w->fibers);
            if (rc != MARSCHNER_SUCCESS) fail(rc, "sampling");
        }
        for (int d = 0; d < SAMPLE_DIRS; ++d) {
            double est[3] = {0, 0, 0}, own[3], exact[3];
            for (int k = d * SAMPLE_COUNT; k < (d + 1) * SAMPLE_COUNT; ++k)
                for (int c = 0; c < 3; ++c) est[c] += weight[3 * k + c] / SAMPLE_COUNT;
            albedo_quadrature(ex, w->tr[f][d], w->pr[f][d], exact);
            if (pa->mode == MODE_EXACT) own[0] = exact[0], own[1] = exact[1], own[2] = exact[2];
            else albedo_quadrature(m, w->tr[f][d], w->pr[f][d], own);
            for (int c = 0; c < 3; ++c) {
                double ei = fabs(est[c] - own[c]) / own[c], et = fabs(est[c] - exact[c]) / exact[c];
                if (ei > r.impl_max) r.impl_max = ei, r.worst_fiber = f, r.worst_point = d;
                r.total_max = fmax(r.total_max, et);
                sum_i += ei * ei, sum_t += et * et, l1 += fabs(est[c] - exact[c]), l1_ref += exact[c];
                ++count;
            }
        }
        marschner_model_destroy(m);
        marschner_model_destroy(ex);
    }
    qsort(times, repeats, sizeof times[0], timing_cmp_double);
    r.median = times[repeats / 2], r.min = times[0], r.max = times[repeats - 1];
    r.impl_rms = sqrt(sum_i / count), r.total_rms = sqrt(sum_t / count), r.total_l1 = l1 / l1_ref;
    free(tr), free(pr), free(u), free(ti), free(pi_), free(pdf), free(weight);
    return r;
}

/* A plan's own measure on its scene's workload: max over items and channels of
 * |S_plan - S_full| / max(S_full, floor), the library's full model of the same
 * params as S_full (plan.h), beside the plan's bound and the scene's tolerance. */
static double plan_error(const workload *w)
{
    double worst = 0;
    path full = {MODE_CUBIC, CALL_BATCH, 0, "batch"}, planned = {MODE_CUBIC, CALL_PLAN, 0, "plan"};
    for (int f = 0; f < w->fibers; ++f) {
        evaluator a = evaluator_make(&full, &w->params[f], NULL), b = evaluator_make(&planned, &w->params[f], w->plan);
        int n = w->n[f];
        double *sa = xmalloc(3 * n * sizeof(double)), *sb = xmalloc(3 * n * sizeof(double));
        evaluate(&full, &a, n, w->ti[f], w->pi_[f], w->tr[f], w->pr[f], NULL, NULL, NULL, NULL, sa);
        evaluate(&planned, &b, n, w->ti[f], w->pi_[f], w->tr[f], w->pr[f], NULL, NULL, NULL, NULL, sb);
        for (int k = 0; k < 3 * n; ++k) worst = fmax(worst, fabs(sb[k] - sa[k]) / fmax(sa[k], w->plan_floor));
        free(sa), free(sb);
        evaluator_destroy(&a), evaluator_destroy(&b);
    }
    return worst;
}

/* Whether a path is measured at all: a table row --tables left out is not. */
static int path_on(const path *pa) { return pa->call != CALL_TABLE || pa->tolerance > 0.0; }

/* Whether a path has a row on a workload: tables on circular fibers, plans on
 * their scenes (beside the full cubic batch), sampling on the circular fibers. */
static int path_applies(const path *pa, const workload *w)
{
    if (!path_on(pa)) return 0;
    if (w->plan) return pa->call == CALL_PLAN || (pa->mode == MODE_CUBIC && pa->call == CALL_BATCH);
    if (pa->call == CALL_PLAN) return 0;
    if (pa->call == CALL_TABLE || pa->call == CALL_SAMPLE) return w->circular;
    return 1;
}

/* The traced fiber's exact model (double: its 1e-10 does not matter here) at the
 * sub-points, which Kajiya-Kay is fitted to. */
static void trace_references(trace_data *t)
{
    workload *w = &t->points;
    marschner_params_t p = t->params;
    p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    marschner_model_t *m;
    marschner_result_t rc = marschner_model_create(&p, &m);
    if (rc != MARSCHNER_SUCCESS) fail(rc, "traced fiber's model");
    rc = marschner_eval_angles_batch(m, w->n[0], w->ti[0], w->pi_[0], w->tr[0], w->pr[0], w->ref_exact[0], NULL);
    if (rc != MARSCHNER_SUCCESS) fail(rc, "traced fiber's model");
    marschner_model_destroy(m);
    double sum = 0;
    for (int k = 0; k < w->n[0]; ++k) sum += log(fmax(w->ref_exact[0][3 * k], 1e-300));
    w->floor_scale = 1e-3 * exp(sum / w->n[0]);
}

/* A path's error against the traced fiber; a table holds the fiber made circular. */
static double physics(trace_data *t, const path *pa)
{
    marschner_params_t p = t->params;
    if (pa->mode == MODE_KK) {
        if (!t->kk_fitted) t->kk = p, fit_kajiya_kay(&t->points, 0, &t->kk), t->kk_fitted = 1;
        p = t->kk;
    }
    if (pa->call == CALL_TABLE) {
        /* Two traces made circular can be one fiber: its tables are built once. */
        enum { CACHED = 3 * TRACES };
        static marschner_params_t cached_params[CACHED];
        static double cached_tolerance[CACHED];
        static evaluator cached[CACHED];
        static int n_cached;
        p.eccentricity = 1.0;
        for (int k = 0; k < n_cached; ++k)
            if (cached_tolerance[k] == pa->tolerance && !memcmp(&cached_params[k], &p, sizeof p))
                return trace_error(t, pa, &cached[k], NULL);
        if (n_cached < CACHED) {
            cached_params[n_cached] = p, cached_tolerance[n_cached] = pa->tolerance;
            cached[n_cached] = evaluator_make(pa, &p, NULL);
            return trace_error(t, pa, &cached[n_cached++], NULL);
        }
    }
    evaluator e = evaluator_make(pa, &p, NULL);
    double err = trace_error(t, pa, &e, NULL);
    evaluator_destroy(&e);
    return err;
}

static void usage(FILE *out)
{
    fprintf(out, "usage: marschner-bench [--out DIR] [--trace TABLE]... [--scene FILE.scene]...\n"
                 "                       [--repeats N] [--points N] [--tables LIST] [--worst] [--features]\n"
                 "                       [--dirs] [--sampling]\n"
                 "  --out DIR   also write DIR/bench.csv and DIR/bench.json (both or neither)\n"
                 "  --trace     a marschner-trace table (CSV or EXR) of S (or N on the cone): every path's\n"
                 "              error against it (up to 4)\n"
                 "  --scene     a scene file (docs/plan.md): its plan's rows on a workload in its ranges\n"
                 "              (up to 4)\n"
                 "  --repeats N timings per row, 1 to 64 (11)\n"
                 "  --points N  points per fiber of the fixed workloads, 10 to 100000 (1500); fewer\n"
                 "              for a quick, noisier run\n"
                 "  --tables LIST  the tolerances of the table rows, comma-separated, at most 3\n"
                 "              (1e-1,1e-2,1e-3), or none; a table at 1e-3 takes seconds to build\n"
                 "  --worst     also print where each row's largest implementation error was seen\n"
                 "  --features  only ns per evaluation for every combination of params.features\n"
                 "  --dirs      only ns per evaluation of eval_dirs_batch against eval_angles_batch\n"
                 "  --sampling  only ns per sample and pdf beside ns per evaluation\n"
                 MARSCHNER_SHARE_NOTE);
}

/* --tables LIST: each tolerance in (0, 1), the row named "table TEXT"; "none" turns
 * every table row off. */
static int parse_tables(const char *list, cli_error *e)
{
    int slot = 0;
    for (int k = 0; k < PATHS; ++k)
        if (paths[k].call == CALL_TABLE) paths[k].tolerance = 0.0;
    if (!strcmp(list, "none")) return 1;
    const char *at = list;
    for (;;) {
        const char *comma = strchr(at, ',');
        size_t len = comma ? (size_t)(comma - at) : strlen(at);
        char text[32];
        if (slot == TABLES) return cli_fail(e, "--tables: at most %d tolerances in '%s'", TABLES, list);
        if (len == 0 || len >= sizeof text)
            return cli_fail(e, "--tables: '%s' is not a list of tolerances (1e-1,1e-2,1e-3) or none", list);
        memcpy(text, at, len);
        text[len] = 0;
        double tol;
        if (!cli_number_in("--tables", text, 0.0, 1.0, CLI_OPEN, "", &tol, e)) return 0;
        for (int k = 0; k < PATHS; ++k)
            if (paths[k].call == CALL_TABLE && paths[k].name == table_names[slot]) paths[k].tolerance = tol;
        snprintf(table_names[slot], sizeof table_names[slot], "table %s", text);
        ++slot;
        if (!comma) return 1;
        at = comma + 1;
    }
}

static int usage_error(const cli_error *e)
{
    fprintf(stderr, "marschner-bench: %s\n", e->text);
    return CLI_EXIT_USAGE;
}

int main(int argc, char **argv)
{
    const char *out_dir = NULL, *trace_files[TRACES], *scene_files[SCENES];
    int n_traces = 0, n_scenes = 0;
    int repeats = 11, worst = 0, features = 0, dirs = 0, sampling = 0;
    cli_error e;
    for (int k = 1; k < argc; ++k) {
        const char *a = argv[k];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return CLI_EXIT_SUCCESS;
        }
        if (!strcmp(a, "--worst")) worst = 1;
        else if (!strcmp(a, "--features")) features = 1;
        else if (!strcmp(a, "--dirs")) dirs = 1;
        else if (!strcmp(a, "--sampling")) sampling = 1;
        else if (!strcmp(a, "--out") || !strcmp(a, "--trace") || !strcmp(a, "--scene") ||
                 !strcmp(a, "--repeats") || !strcmp(a, "--points") || !strcmp(a, "--tables")) {
            if (k + 1 >= argc) return cli_missing_value(a, &e), usage_error(&e);
            const char *v = argv[++k];
            long long x;
            if (!strcmp(a, "--out")) {
                out_dir = v;
            } else if (!strcmp(a, "--trace")) {
                if (n_traces == TRACES) return cli_fail(&e, "--trace: at most %d tables", TRACES), usage_error(&e);
                trace_files[n_traces++] = v;
            } else if (!strcmp(a, "--scene")) {
                if (n_scenes == SCENES) return cli_fail(&e, "--scene: at most %d files", SCENES), usage_error(&e);
                scene_files[n_scenes++] = v;
            } else if (!strcmp(a, "--tables")) {
                if (!parse_tables(v, &e)) return usage_error(&e);
            } else if (!strcmp(a, "--repeats")) {
                if (!cli_count(a, v, 1, 64, &x, &e)) return usage_error(&e);
                repeats = (int)x;
            } else {
                if (!cli_count(a, v, 10, 100000, &x, &e)) return usage_error(&e);
                per_fiber = (int)x;
            }
        } else if (a[0] == '-') {
            cli_unknown_option(a, &e);
            return usage_error(&e);
        } else {
            cli_fail(&e, "unexpected argument '%s' (--help lists the options)", a);
            return usage_error(&e);
        }
    }
    if ((features || dirs || sampling) && out_dir) {
        cli_fail(&e, "contradictory flags: --out writes the full run's rows; --features, --dirs "
                     "and --sampling only print");
        return usage_error(&e);
    }
    if (features) return bench_features(repeats);
    if (dirs) return bench_dirs(repeats);
    if (sampling) return bench_sampling(repeats);
    /* Both outputs or neither (output_files_c.h), checked before the work starts. */
    char csv_path[4096], json_path[4096], error[1024];
    output_files *outputs = NULL;
    if (out_dir) {
        snprintf(csv_path, sizeof csv_path, "%s/bench.csv", out_dir);
        snprintf(json_path, sizeof json_path, "%s/bench.json", out_dir);
        const char *inputs[TRACES + SCENES], *paths_out[2] = {csv_path, json_path};
        for (int t = 0; t < n_traces; ++t) inputs[t] = trace_files[t];
        for (int t = 0; t < n_scenes; ++t) inputs[n_traces + t] = scene_files[t];
        outputs = output_files_open(inputs, (size_t)(n_traces + n_scenes), paths_out, 2, error, sizeof error);
        if (!outputs) {
            fprintf(stderr, "marschner-bench: %s\n", error);
            return CLI_EXIT_FAILURE;
        }
        open_outputs = outputs;
        atexit(remove_temporaries);
    }
    static trace_data traces[TRACES];
    static double phys[TRACES][PATHS];
    double noise[TRACES];
    for (int t = 0; t < n_traces; ++t) {
        trace_data *trace = &traces[t];
        if (!trace_load(trace_files[t], trace)) return CLI_EXIT_FAILURE; /* remove_temporaries at exit */
        trace_references(trace);
        path exact = {MODE_EXACT, CALL_BATCH, 0, "batch"};
        evaluator e = evaluator_make(&exact, &trace->params, NULL);
        trace_error(trace, &exact, &e, &noise[t]);
        evaluator_destroy(&e);
        for (int k = 0; k < PATHS; ++k)
            phys[t][k] = paths[k].call > CALL_TABLE || !path_on(&paths[k]) ? NAN : physics(trace, &paths[k]);
    }
    enum { MAX_LOADS = 3 + SCENES };
    static workload loads[MAX_LOADS];
    int LOADS = 3;
    make_typical(&loads[0], 0);
    make_typical(&loads[1], 1);
    make_stiff(&loads[2]);
    for (int s = 0; s < n_scenes; ++s)
        if (!make_scene(&loads[LOADS++], scene_files[s], 5000 + s)) return CLI_EXIT_FAILURE; /* remove_temporaries at exit */
    static row rows[MAX_LOADS * PATHS];
    static double plan_errors[MAX_LOADS];
    int n_rows = 0;
    for (int l = 0; l < LOADS; ++l) {
        make_vectors(&loads[l]);
        compute_references(&loads[l]);
        if (loads[l].plan) plan_errors[l] = plan_error(&loads[l]);
        for (int k = 0; k < PATHS; ++k) {
            if (!path_applies(&paths[k], &loads[l])) continue;
            rows[n_rows] = paths[k].call == CALL_SAMPLE ? measure_sampling(&loads[l], &paths[k], repeats)
                                                        : measure(&loads[l], &paths[k], repeats);
            for (int t = 0; t < n_traces; ++t) rows[n_rows].phys_l1[t] = phys[t][k];
            ++n_rows;
        }
    }
    printf("libmarschner %s, %d repeats, one thread; ns per evaluation (median [min, max]).\n"
           "impl: against the mode's own quad-precision evaluation (a table: the exact model; exact on an\n"
           "elliptical fiber: the quad trace of the ellipse);\n"
           "approx: against the quad-precision exact model; max and rms relative, S below 1e-3 of the\n"
           "workload's geometric mean compared at that scale; L1: sum |S - S_exact| / sum S_exact;\n"
           "phys k: relative L1 of the bin-averaged S (or N on the cone) against traced fiber k\n\n",
           marschner_version_string(), repeats);
    for (int t = 0; t < n_traces; ++t)
        printf("phys %d: %s, %s of a fiber eta %.3g, a %.3g, tilt %.3g deg, roughness %.3g deg: %d bins; the trace's own "
               "noise (sum sigma / sum value) %.3g\n",
               t + 1, trace_files[t], traces[t].quantity_n ? "N on the cone" : "S", traces[t].params.eta,
               traces[t].params.eccentricity, traces[t].quantity_n ? 0.0 : traces[t].params.alpha[0] / DEG,
               traces[t].quantity_n ? 0.0 : traces[t].params.beta[0] / DEG, traces[t].bins, noise[t]);
    printf("\n%-13s %-10s %-10s %9s %19s %9s %9s %9s %9s %9s", "workload", "mode", "call", "ns/eval", "[min, max]",
           "impl max", "impl rms", "appr max", "appr rms", "appr L1");
    for (int t = 0; t < n_traces; ++t) printf("    phys %d", t + 1);
    printf("\n");
    for (int k = 0; k < n_rows; ++k) {
        const row *r = &rows[k];
        char range[64];
        snprintf(range, sizeof range, "[%.1f, %.1f]", r->min, r->max);
        printf("%-13s %-10s %-10s %9.1f %19s %9.2e %9.2e %9.2e %9.2e %9.2e", r->workload, r->mode, r->call, r->median,
               range, r->impl_max, r->impl_rms, r->total_max, r->total_rms, r->total_l1);
        for (int t = 0; t < n_traces; ++t) /* "-": no physics measure for this path */
            if (isnan(r->phys_l1[t])) printf(" %9s", "-");
            else printf(" %9.2e", r->phys_l1[t]);
        printf("\n");
    }
    for (int l = 0; l < LOADS; ++l) {
        const workload *w = &loads[l];
        if (!w->plan) continue;
        printf("%s plan: keeps features 0x%x; bound %.3g; measured max |S_plan - S_full| / max(S_full, floor %.3g) "
               "%.3g on its %d items\n",
               w->name, (unsigned)w->plan_info.features, w->plan_info.error_bound, w->plan_floor, plan_errors[l],
               w->n[0] * w->fibers);
    }
    if (worst)
        for (int k = 0; k < n_rows; ++k) {
            const row *r = &rows[k];
            const workload *w = NULL;
            for (int l = 0; l < LOADS; ++l)
                if (r->workload == loads[l].name) w = &loads[l];
            int f = r->worst_fiber, i = r->worst_point;
            printf("worst %s %s %s: fiber %d, theta_i %.17g phi_i %.17g theta_r %.17g phi_r %.17g\n",
                   r->workload, r->mode, r->call, f, w->ti[f][i], w->pi_[f][i], w->tr[f][i], w->pr[f][i]);
        }
    /* Ratios within this run, side by side. */
    printf("\nspeed ratios (median ns), typical:");
    const row *kk = NULL, *cu = NULL, *ex = NULL, *cud = NULL, *exd = NULL;
    for (int k = 0; k < n_rows; ++k) {
        const row *r = &rows[k];
        if (strcmp(r->workload, "typical")) continue;
        int batch = !strcmp(r->call, "batch"), dir = !strcmp(r->call, "dirs");
        if (!strcmp(r->mode, "kajiya-kay") && batch) kk = r;
        if (!strcmp(r->mode, "cubic")) cu = batch ? r : cu, cud = dir ? r : cud;
        if (!strcmp(r->mode, "exact")) ex = batch ? r : ex, exd = dir ? r : exd;
    }
    if (kk && cu && ex && cud && exd)
        printf(" exact/cubic %.2f, cubic/kajiya-kay %.2f, dirs/angles cubic %.2f, exact %.2f\n",
               ex->median / cu->median, cu->median / kk->median, cud->median / cu->median, exd->median / ex->median);
    if (outputs) {
        FILE *f = fopen(output_files_temporary(outputs, 0), "w");
        if (!f) {
            fprintf(stderr, "marschner-bench: %s: cannot write: %s\n", csv_path, strerror(errno));
            return CLI_EXIT_FAILURE; /* remove_temporaries at exit */
        }
        fprintf(f, "workload,mode,call,ns_median,ns_min,ns_max,impl_err_max,impl_err_rms,total_err_max,total_err_rms,"
                   "total_err_l1");
        for (int t = 0; t < n_traces; ++t) fprintf(f, ",phys_err_l1_%s", traces[t].label);
        fprintf(f, "\n");
        for (int k = 0; k < n_rows; ++k) {
            const row *r = &rows[k];
            fprintf(f, "%s,%s,%s,%.3f,%.3f,%.3f,%.6e,%.6e,%.6e,%.6e,%.6e", r->workload, r->mode, r->call, r->median,
                    r->min, r->max, r->impl_max, r->impl_rms, r->total_max, r->total_rms, r->total_l1);
            for (int t = 0; t < n_traces; ++t) /* an empty field where not measured */
                if (isnan(r->phys_l1[t])) fputc(',', f);
                else fprintf(f, ",%.6e", r->phys_l1[t]);
            fprintf(f, "\n");
        }
        if (!close_out(f, csv_path)) return CLI_EXIT_FAILURE; /* remove_temporaries at exit */
        f = fopen(output_files_temporary(outputs, 1), "w");
        if (!f) {
            fprintf(stderr, "marschner-bench: %s: cannot write: %s\n", json_path, strerror(errno));
            return CLI_EXIT_FAILURE; /* remove_temporaries at exit */
        }
        fprintf(f, "{\n  \"library\": \"%s\",\n  \"repeats\": %d,\n  \"traces\": [", marschner_version_string(), repeats);
        for (int t = 0; t < n_traces; ++t)
        {
            fprintf(f, "%s\n    {\"file\": \"", t ? "," : "");
            json_string(f, trace_files[t]);
            fprintf(f, "\", \"label\": \"");
            json_string(f, traces[t].label);
            fprintf(f, "\", \"quantity\": \"%s\", \"noise_l1\": %.6e}", traces[t].quantity_n ? "N" : "S", noise[t]);
        }
        fprintf(f, "\n  ],\n  \"rows\": [\n");
        for (int k = 0; k < n_rows; ++k) {
            const row *r = &rows[k];
            fprintf(f, "    {\"workload\": \"%s\", \"mode\": \"%s\", \"call\": \"%s\", \"ns_median\": %.3f, "
                       "\"ns_min\": %.3f, \"ns_max\": %.3f, \"impl_err_max\": %.6e, \"impl_err_rms\": %.6e, "
                       "\"total_err_max\": %.6e, \"total_err_rms\": %.6e, \"total_err_l1\": %.6e, "
                       "\"phys_err_l1\": [",
                    r->workload, r->mode, r->call, r->median, r->min, r->max, r->impl_max, r->impl_rms, r->total_max,
                    r->total_rms, r->total_l1);
            for (int t = 0; t < n_traces; ++t)
                if (isnan(r->phys_l1[t])) fprintf(f, "%snull", t ? ", " : ""); /* not measured */
                else fprintf(f, "%s%.6e", t ? ", " : "", r->phys_l1[t]);
            fprintf(f, "]}%s\n", k + 1 < n_rows ? "," : "");
        }
        fprintf(f, "  ]\n}\n");
        if (!close_out(f, json_path)) return CLI_EXIT_FAILURE; /* remove_temporaries at exit */
        int committed = output_files_commit(outputs, error, sizeof error);
        remove_temporaries();
        if (!committed) {
            fprintf(stderr, "marschner-bench: %s\n", error);
            return CLI_EXIT_FAILURE;
        }
        printf("wrote %s and %s\n", csv_path, json_path);
    }
    return CLI_EXIT_SUCCESS;
}

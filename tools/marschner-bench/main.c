/* marschner-bench: error against run time for every evaluation mode.
 *
 * Two fixed, seeded workloads: typical hair (fibers drawn in the typical ranges,
 * directions uniform on the sphere) and the stiff set (the model's stiff places).
 * For each mode (Kajiya-Kay fitted to the exact model, the paper's cubic, exact
 * Snell) and call (single, batch): median, min and max ns per evaluation over
 * repeats on one thread; the mode's total error against the quad-precision exact
 * model, and its implementation error against the quad-precision evaluation of the
 * same mode. Prints a table; --out DIR also writes bench.csv and bench.json. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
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
#include "model_quad.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define FIBERS 6
#define PER_FIBER 1500
#define N_MAX (FIBERS * PER_FIBER)

typedef struct workload {
    const char *name;
    int fibers;
    int n[FIBERS];                  /* points per fiber */
    marschner_params_t params[FIBERS];
    double *ti[FIBERS], *pi_[FIBERS], *tr[FIBERS], *pr[FIBERS];
    double *ref_exact[FIBERS];      /* 3 per point: the quad exact model */
    double *ref_cubic[FIBERS];      /* 3 per point: the quad cubic model */
    double floor_scale;             /* errors below this S are measured at this scale */
} workload;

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
}

static void make_typical(workload *w)
{
    w->name = "typical";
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
        alloc_fiber(w, f, PER_FIBER);
        for (int k = 0; k < PER_FIBER; ++k) { /* uniform on the sphere */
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
    w->fibers = 3;
    bench_seed(424242);
    for (int f = 0; f < 3; ++f) {
        marschner_params_t *p = &w->params[f];
        MARSCHNER_PARAMS_INIT(p);
        if (f == 1) p->eccentricity = 0.75, p->sigma_a[0] = 0.0;
        if (f == 2) p->eta = 1.2, p->beta[0] = 1e-3, marschner_params_tie_lobes(p);
        alloc_fiber(w, f, PER_FIBER);
        int n = 0;
        double eta = p->eta;
        while (n < PER_FIBER) {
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

typedef struct row {
    const char *workload, *mode, *call;
    double median, min, max;        /* ns per evaluation */
    double total_max, total_rms;    /* against the quad exact model */
    double impl_max, impl_rms;      /* against the quad model of the same mode */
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
    for (int g = 0; g <= 48; ++g) {
        double e = pow(10.0, 3.0 * g / 48.0); /* 1 .. 1000 */
        double cost = 0, kd[3], ks[3];
        for (int c = 0; c < 3; ++c) {
            /* minimise sum wt (kd + ks s - S)^2, wt = 1/max(S, floor)^2 */
            double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
            for (int k = 0; k < w->n[f]; ++k) {
                double sp = kk_specular(w->ti[f][k], w->pi_[f][k], w->tr[f][k], w->pr[f][k], e);
                double S = w->ref_exact[f][3 * k + c], wt = 1 / pow(fmax(S, w->floor_scale), 2);
                a11 += wt, a12 += wt * sp, a22 += wt * sp * sp, b1 += wt * S, b2 += wt * sp * S;
            }
            double det = a11 * a22 - a12 * a12;
            kd[c] = det > 0 ? (b1 * a22 - b2 * a12) / det : b1 / a11;
            ks[c] = det > 0 ? (a11 * b2 - a12 * b1) / det : 0;
            if (kd[c] < 0) kd[c] = 0, ks[c] = a22 > 0 ? b2 / a22 : 0;
            if (ks[c] < 0) ks[c] = 0, kd[c] = b1 / a11;
            for (int k = 0; k < w->n[f]; ++k) {
                double sp = kk_specular(w->ti[f][k], w->pi_[f][k], w->tr[f][k], w->pr[f][k], e);
                double S = w->ref_exact[f][3 * k + c];
                double r = (kd[c] + ks[c] * sp - S) / fmax(S, w->floor_scale);
                cost += r * r;
            }
        }
        if (cost < best) {
            best = cost;
            trial.kk_exponent = e;
            for (int c = 0; c < 3; ++c) trial.kk_diffuse[c] = kd[c], trial.kk_specular[c] = ks[c];
        }
    }
    *p = trial;
}

static row measure(const workload *w, int mode, int batch, int repeats)
{
    row r = {w->name, mode_names[mode], batch ? "batch" : "single", 0, 0, 0, 0, 0, 0, 0, 0, 0};
    marschner_model_t *models[FIBERS];
    double *out[FIBERS];
    int total = 0;
    for (int f = 0; f < w->fibers; ++f) {
        marschner_params_t p = w->params[f];
        if (mode == MODE_KK) fit_kajiya_kay(w, f, &p);
        p.azimuthal = mode == MODE_EXACT ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
        marschner_result_t rc = marschner_model_create(&p, &models[f]);
        if (rc != MARSCHNER_SUCCESS) {
            fprintf(stderr, "marschner-bench: %s\n", marschner_result_message(rc));
            exit(1);
        }
        out[f] = xmalloc(3 * w->n[f] * sizeof(double));
        total += w->n[f];
    }
    double times[64];
    for (int rep = 0; rep < repeats; ++rep) {
        double t0 = timing_now_ns();
        for (int f = 0; f < w->fibers; ++f) {
            if (batch) {
                marschner_eval_angles_batch(models[f], w->n[f], w->ti[f], w->pi_[f], w->tr[f], w->pr[f], out[f], NULL);
            } else {
                for (int k = 0; k < w->n[f]; ++k)
                    marschner_eval_angles(models[f], w->ti[f][k], w->pi_[f][k], w->tr[f][k], w->pr[f][k],
                                          out[f] + 3 * k, NULL);
            }
        }
        times[rep] = (timing_now_ns() - t0) / total;
    }
    qsort(times, repeats, sizeof times[0], timing_cmp_double);
    r.median = times[repeats / 2], r.min = times[0], r.max = times[repeats - 1];

    double sum_t = 0, sum_i = 0;
    int count = 0;
    for (int f = 0; f < w->fibers; ++f) {
        for (int k = 0; k < w->n[f]; ++k)
            for (int c = 0; c < 3; ++c) {
                double s = out[f][3 * k + c], ex = w->ref_exact[f][3 * k + c];
                double et = fabs(s - ex) / fmax(ex, w->floor_scale);
                double own;
                if (mode == MODE_KK) { /* Kajiya-Kay's own value, in long double */
                    marschner_params_t p;
                    p.size = sizeof p;
                    marschner_model_get_params(models[f], &p);
                    own = p.kk_diffuse[c] + p.kk_specular[c] * kk_specular(w->ti[f][k], w->pi_[f][k], w->tr[f][k],
                                                                           w->pr[f][k], p.kk_exponent);
                } else {
                    own = mode == MODE_EXACT ? ex : w->ref_cubic[f][3 * k + c];
                }
                double ei = own > 0 ? fabs(s - own) / own : fabs(s);
                r.total_max = fmax(r.total_max, et);
                if (ei > r.impl_max) r.impl_max = ei, r.worst_fiber = f, r.worst_point = k;
                sum_t += et * et, sum_i += ei * ei;
                ++count;
            }
        marschner_model_destroy(models[f]);
        free(out[f]);
    }
    r.total_rms = sqrt(sum_t / count), r.impl_rms = sqrt(sum_i / count);
    return r;
}

/* Writes path through a temporary file and a rename, so no half-written file. */
static FILE *open_out(const char *dir, const char *name, char *tmp, char *final, size_t size)
{
    snprintf(final, size, "%s/%s", dir, name);
    snprintf(tmp, size, "%s/.%s.tmp", dir, name);
    FILE *f = fopen(tmp, "w");
    if (!f) fprintf(stderr, "marschner-bench: cannot write %s: %s\n", tmp, strerror(errno));
    return f;
}

static int close_out(FILE *f, const char *tmp, const char *final)
{
    if (fclose(f) != 0 || rename(tmp, final) != 0) {
        fprintf(stderr, "marschner-bench: cannot write %s: %s\n", final, strerror(errno));
        remove(tmp);
        return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    const char *out_dir = NULL;
    int repeats = 11, worst = 0, features = 0, dirs = 0;
    for (int k = 1; k < argc; ++k) {
        if (!strcmp(argv[k], "--out") && k + 1 < argc) out_dir = argv[++k];
        else if (!strcmp(argv[k], "--worst")) worst = 1;
        else if (!strcmp(argv[k], "--features")) features = 1;
        else if (!strcmp(argv[k], "--dirs")) dirs = 1;
        else if (!strcmp(argv[k], "--repeats") && k + 1 < argc) {
            repeats = atoi(argv[++k]);
            if (repeats < 1 || repeats > 64) {
                fprintf(stderr, "marschner-bench: --repeats takes 1 to 64\n");
                return 2;
            }
        } else {
            fprintf(stderr, "usage: marschner-bench [--out DIR] [--repeats N (1-64, default 11)] [--worst] [--features] [--dirs]\n"
                            "  --worst     also print where each row's largest implementation error was seen\n"
                            "  --features  only ns per evaluation for every combination of params.features\n"
                            "  --dirs      only ns per evaluation of eval_dirs_batch against eval_angles_batch\n");
            return 2;
        }
    }
    if (features) return bench_features(repeats);
    if (dirs) return bench_dirs(repeats);
    static workload loads[2];
    make_typical(&loads[0]);
    make_stiff(&loads[1]);
    row rows[2 * MODES * 2];
    int n_rows = 0;
    for (int l = 0; l < 2; ++l) {
        compute_references(&loads[l]);
        for (int mode = 0; mode < MODES; ++mode)
            for (int batch = 1; batch >= 0; --batch) rows[n_rows++] = measure(&loads[l], mode, batch, repeats);
    }
    printf("libmarschner %s, %d repeats, one thread; ns per evaluation (median [min, max]);\n"
           "total error vs the quad-precision exact model, implementation error vs the mode's own\n"
           "quad-precision evaluation; relative, S below 1e-3 of the workload's geometric mean\n"
           "compared at that scale (total error only)\n\n",
           marschner_version_string(), repeats);
    printf("%-8s %-10s %-6s %10s %21s %11s %11s %11s %11s\n", "workload", "mode", "call", "ns/eval",
           "[min, max]", "total max", "total rms", "impl max", "impl rms");
    for (int k = 0; k < n_rows; ++k) {
        const row *r = &rows[k];
        char range[64];
        snprintf(range, sizeof range, "[%.1f, %.1f]", r->min, r->max);
        printf("%-8s %-10s %-6s %10.1f %21s %11.2e %11.2e %11.2e %11.2e\n", r->workload, r->mode, r->call,
               r->median, range, r->total_max, r->total_rms, r->impl_max, r->impl_rms);
    }
    if (worst)
        for (int k = 0; k < n_rows; ++k) {
            const row *r = &rows[k];
            const workload *w = r->workload == loads[0].name ? &loads[0] : &loads[1];
            int f = r->worst_fiber, i = r->worst_point;
            printf("worst %s %s %s: fiber %d, theta_i %.17g phi_i %.17g theta_r %.17g phi_r %.17g\n",
                   r->workload, r->mode, r->call, f, w->ti[f][i], w->pi_[f][i], w->tr[f][i], w->pr[f][i]);
        }
    /* Ratios within this run, side by side. */
    printf("\nbatch speed ratios (median ns): ");
    for (int l = 0; l < 2; ++l) {
        const row *kk = &rows[l * 6 + 0], *cu = &rows[l * 6 + 2], *ex = &rows[l * 6 + 4];
        printf("%s: exact/cubic %.2f, cubic/kajiya-kay %.2f%s", loads[l].name, ex->median / cu->median,
               cu->median / kk->median, l ? "\n" : "; ");
    }
    if (out_dir) {
        char tmp[4096], final[4096];
        FILE *f = open_out(out_dir, "bench.csv", tmp, final, sizeof tmp);
        if (!f) return 1;
        fprintf(f, "workload,mode,call,ns_median,ns_min,ns_max,total_err_max,total_err_rms,impl_err_max,impl_err_rms\n");
        for (int k = 0; k < n_rows; ++k) {
            const row *r = &rows[k];
            fprintf(f, "%s,%s,%s,%.3f,%.3f,%.3f,%.6e,%.6e,%.6e,%.6e\n", r->workload, r->mode, r->call,
                    r->median, r->min, r->max, r->total_max, r->total_rms, r->impl_max, r->impl_rms);
        }
        if (!close_out(f, tmp, final)) return 1;
        f = open_out(out_dir, "bench.json", tmp, final, sizeof tmp);
        if (!f) return 1;
        fprintf(f, "{\n  \"library\": \"%s\",\n  \"repeats\": %d,\n  \"rows\": [\n", marschner_version_string(), repeats);
        for (int k = 0; k < n_rows; ++k) {
            const row *r = &rows[k];
            fprintf(f, "    {\"workload\": \"%s\", \"mode\": \"%s\", \"call\": \"%s\", \"ns_median\": %.3f, "
                       "\"ns_min\": %.3f, \"ns_max\": %.3f, \"total_err_max\": %.6e, \"total_err_rms\": %.6e, "
                       "\"impl_err_max\": %.6e, \"impl_err_rms\": %.6e}%s\n",
                    r->workload, r->mode, r->call, r->median, r->min, r->max, r->total_max, r->total_rms,
                    r->impl_max, r->impl_rms, k + 1 < n_rows ? "," : "");
        }
        fprintf(f, "  ]\n}\n");
        if (!close_out(f, tmp, final)) return 1;
        printf("wrote %s/bench.csv and %s/bench.json\n", out_dir, out_dir);
    }
    return 0;
}

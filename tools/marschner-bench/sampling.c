/* marschner-bench --sampling: ns per sample and per pdf beside ns per evaluation in
 * the same mode, from angles and from vectors, on a typical workload (sample.h). */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "timing.h"

#include <marschner/marschner.h>

#include "bench.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define FIBERS 4
#define PER_FIBER 2000

typedef struct sampling_mode {
    const char *name;
    int32_t kind, azimuthal, longitudinal, glint_mode;
    uint32_t features;
} sampling_mode;

static const sampling_mode modes[] = {
    {"kajiya-kay", MARSCHNER_KIND_KAJIYA_KAY, MARSCHNER_AZIMUTHAL_CUBIC,
     MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_GLINT_SCALE, MARSCHNER_FEATURE_ALL},
    {"cubic", MARSCHNER_KIND_MARSCHNER, MARSCHNER_AZIMUTHAL_CUBIC,
     MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_GLINT_SCALE, MARSCHNER_FEATURE_ALL},
    {"exact", MARSCHNER_KIND_MARSCHNER, MARSCHNER_AZIMUTHAL_EXACT,
     MARSCHNER_LONGITUDINAL_GAUSSIAN, MARSCHNER_GLINT_SCALE, MARSCHNER_FEATURE_ALL},
    {"exact d'Eon+conserve+residual", MARSCHNER_KIND_MARSCHNER, MARSCHNER_AZIMUTHAL_EXACT,
     MARSCHNER_LONGITUDINAL_DEON, MARSCHNER_GLINT_CONSERVE, MARSCHNER_FEATURE_ALL_1_3},
};

enum { CALL_EVAL, CALL_SAMPLE, CALL_PDF, CALL_EVAL_DIRS, CALL_SAMPLE_DIRS, CALL_PDF_DIRS, CALLS };

static double ti[FIBERS][PER_FIBER], pi_[FIBERS][PER_FIBER], tr[FIBERS][PER_FIBER],
    pr[FIBERS][PER_FIBER], u[FIBERS][4 * PER_FIBER], wi[FIBERS][3 * PER_FIBER],
    wr[FIBERS][3 * PER_FIBER], tangent[FIBERS][3 * PER_FIBER];
static double out_a[3 * PER_FIBER], out_b[3 * PER_FIBER], out_c[3 * PER_FIBER],
    out_d[3 * PER_FIBER];

static void run(int call, const marschner_model_t *m, int f)
{
    switch (call) {
    case CALL_EVAL:
        marschner_eval_angles_batch(m, PER_FIBER, ti[f], pi_[f], tr[f], pr[f], out_a, NULL);
        break;
    case CALL_SAMPLE:
        marschner_sample_angles_batch(m, PER_FIBER, tr[f], pr[f], u[f], out_a, out_b, out_c,
                                      out_d);
        break;
    case CALL_PDF:
        marschner_pdf_angles_batch(m, PER_FIBER, ti[f], pi_[f], tr[f], pr[f], out_a);
        break;
    case CALL_EVAL_DIRS:
        marschner_eval_dirs_batch(m, PER_FIBER, wi[f], wr[f], tangent[f], NULL, out_a, NULL);
        break;
    case CALL_SAMPLE_DIRS:
        marschner_sample_dirs_batch(m, PER_FIBER, wr[f], tangent[f], NULL, u[f], out_a, out_b,
                                    out_c);
        break;
    default:
        marschner_pdf_dirs_batch(m, PER_FIBER, wi[f], wr[f], tangent[f], NULL, out_a);
        break;
    }
}

int bench_sampling(int repeats)
{
    marschner_params_t fibers[FIBERS];
    bench_seed(20261218);
    for (int f = 0; f < FIBERS; ++f) {
        marschner_params_t *p = &fibers[f];
        MARSCHNER_PARAMS_INIT(p);
        p->eta = bench_uniform(1.5, 1.6);
        for (int c = 0; c < 3; ++c) p->sigma_a[c] = bench_uniform(0.2, 3.0);
        p->alpha[0] = bench_uniform(-10, -5) * DEG;
        p->beta[0] = bench_uniform(5, 10) * DEG;
        marschner_params_tie_lobes(p);
        for (int k = 0; k < PER_FIBER; ++k) {
            ti[f][k] = asin(bench_uniform(-1, 1));
            tr[f][k] = asin(bench_uniform(-1, 1));
            pi_[f][k] = bench_uniform(-PI, PI);
            pr[f][k] = bench_uniform(-PI, PI);
            for (int j = 0; j < 4; ++j) u[f][4 * k + j] = bench_uniform(0, 1);
            double *a = &wi[f][3 * k], *b = &wr[f][3 * k], *t = &tangent[f][3 * k];
            a[0] = cos(ti[f][k]) * cos(pi_[f][k]), a[1] = cos(ti[f][k]) * sin(pi_[f][k]);
            a[2] = sin(ti[f][k]);
            b[0] = cos(tr[f][k]) * cos(pr[f][k]), b[1] = cos(tr[f][k]) * sin(pr[f][k]);
            b[2] = sin(tr[f][k]);
            t[0] = 0.0, t[1] = 0.0, t[2] = 1.0;
        }
    }
    printf("\nsampling: %d circular fibers x %d directions, batch calls, ns per item (median of "
           "%d)\n",
           FIBERS, PER_FIBER, repeats);
    printf("%-30s %8s %8s %8s %12s %8s %8s %8s %12s\n", "mode", "eval", "sample", "pdf",
           "sample/eval", "eval_d", "sample_d", "pdf_d", "sample/eval");
    for (size_t mi = 0; mi < sizeof modes / sizeof modes[0]; ++mi) {
        marschner_model_t *models[FIBERS];
        for (int k = 0; k < FIBERS; ++k) {
            marschner_params_t p = fibers[k];
            p.kind = modes[mi].kind;
            p.azimuthal = modes[mi].azimuthal;
            p.longitudinal = modes[mi].longitudinal;
            p.glint_mode = modes[mi].glint_mode;
            p.features = modes[mi].features;
            marschner_result_t rc = marschner_model_create(&p, &models[k]);
            if (rc != MARSCHNER_SUCCESS) {
                fprintf(stderr, "marschner-bench: %s\n", marschner_result_message(rc));
                return 1;
            }
        }
        double ns[CALLS];
        for (int call = 0; call < CALLS; ++call) {
            double times[64];
            for (int rep = 0; rep < repeats; ++rep) {
                double t0 = timing_now_ns();
                for (int k = 0; k < FIBERS; ++k) run(call, models[k], k);
                times[rep] = (timing_now_ns() - t0) / (FIBERS * PER_FIBER);
            }
            qsort(times, repeats, sizeof times[0], timing_cmp_double);
            ns[call] = times[repeats / 2];
        }
        for (int k = 0; k < FIBERS; ++k) marschner_model_destroy(models[k]);
        printf("%-30s %8.1f %8.1f %8.1f %12.2f %8.1f %8.1f %8.1f %12.2f\n", modes[mi].name,
               ns[CALL_EVAL], ns[CALL_SAMPLE], ns[CALL_PDF], ns[CALL_SAMPLE] / ns[CALL_EVAL],
               ns[CALL_EVAL_DIRS], ns[CALL_SAMPLE_DIRS], ns[CALL_PDF_DIRS],
               ns[CALL_SAMPLE_DIRS] / ns[CALL_EVAL_DIRS]);
    }
    return 0;
}

/* marschner-bench --features: ns per evaluation for every feature combination
 * (params.features) on a typical workload, in both azimuthal modes. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "timing.h"

#include <marschner/marschner.h>

#include "bench.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define FIBERS 4
#define PER_FIBER 2000

/* The feature bits as a name: "R+TT+TRT+glints+ecc". */
static void feature_name(uint32_t f, char *out, size_t size)
{
    static const char *names[5] = {"R", "TT", "TRT", "glints", "ecc"};
    out[0] = '\0';
    for (int b = 0; b < 5; ++b)
        if (f & (1u << b)) {
            if (out[0]) strncat(out, "+", size - strlen(out) - 1);
            strncat(out, names[b], size - strlen(out) - 1);
        }
    if (!out[0]) snprintf(out, size, "none");
}

/* Glints and eccentricity act only inside TRT: combinations that differ only in
 * them while TRT is off compute the same thing and are listed once. */
static int distinct(uint32_t f)
{
    return (f & MARSCHNER_FEATURE_TRT) ||
           !(f & (MARSCHNER_FEATURE_GLINTS | MARSCHNER_FEATURE_ECCENTRICITY));
}

int bench_features(int repeats)
{
    static double ti[FIBERS][PER_FIBER], pi_[FIBERS][PER_FIBER], tr[FIBERS][PER_FIBER],
        pr[FIBERS][PER_FIBER], out[3 * PER_FIBER];
    marschner_params_t fibers[FIBERS];
    bench_seed(20260702);
    for (int f = 0; f < FIBERS; ++f) {
        marschner_params_t *p = &fibers[f];
        MARSCHNER_PARAMS_INIT(p);
        p->eta = bench_uniform(1.5, 1.6);
        for (int c = 0; c < 3; ++c) p->sigma_a[c] = bench_uniform(0.2, 3.0);
        p->eccentricity = bench_uniform(0.85, 0.95); /* elliptical, so the bit matters */
        p->alpha[0] = bench_uniform(-10, -5) * DEG;
        p->beta[0] = bench_uniform(5, 10) * DEG;
        marschner_params_tie_lobes(p);
        p->glint_scale = bench_uniform(0.5, 5);
        for (int k = 0; k < PER_FIBER; ++k) {
            ti[f][k] = asin(bench_uniform(-1, 1));
            tr[f][k] = asin(bench_uniform(-1, 1));
            pi_[f][k] = bench_uniform(-PI, PI);
            pr[f][k] = bench_uniform(-PI, PI);
        }
    }
    printf("\nfeature combinations: %d elliptical fibers x %d directions, batch calls, ns per "
           "evaluation (median of %d)\n",
           FIBERS, PER_FIBER, repeats);
    printf("%-26s %10s %10s %9s %9s\n", "features", "cubic", "exact", "cubic/all", "exact/all");
    double all[2] = {0, 0};
    for (int pass = 0; pass < 2; ++pass) /* the full model first, for the ratios */
        for (int fi = MARSCHNER_FEATURE_ALL; fi >= 0; --fi) {
            uint32_t f = (uint32_t)fi;
            if (!distinct(f) || (pass == 0) != (f == MARSCHNER_FEATURE_ALL)) continue;
            double ns[2];
            for (int mode = 0; mode < 2; ++mode) {
                marschner_model_t *models[FIBERS];
                for (int k = 0; k < FIBERS; ++k) {
                    marschner_params_t p = fibers[k];
                    p.features = f;
                    p.azimuthal = mode ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
                    marschner_result_t rc = marschner_model_create(&p, &models[k]);
                    if (rc != MARSCHNER_SUCCESS) {
                        fprintf(stderr, "marschner-bench: %s\n", marschner_result_message(rc));
                        return 1;
                    }
                }
                double times[64];
                for (int rep = 0; rep < repeats; ++rep) {
                    double t0 = timing_now_ns();
                    for (int k = 0; k < FIBERS; ++k)
                        marschner_eval_angles_batch(models[k], PER_FIBER, ti[k], pi_[k], tr[k], pr[k],
                                                    out, NULL);
                    times[rep] = (timing_now_ns() - t0) / (FIBERS * PER_FIBER);
                }
                qsort(times, repeats, sizeof times[0], timing_cmp_double);
                ns[mode] = times[repeats / 2];
                for (int k = 0; k < FIBERS; ++k) marschner_model_destroy(models[k]);
            }
            if (pass == 0) all[0] = ns[0], all[1] = ns[1];
            char name[64];
            feature_name(f, name, sizeof name);
            printf("%-26s %10.1f %10.1f %9.2f %9.2f\n", name, ns[0], ns[1], ns[0] / all[0], ns[1] / all[1]);
        }
    return 0;
}

/* marschner-bench --dirs: ns per evaluation of the direction batch call against the
 * angle batch call on the same items, per mode, for round and elliptical fibers. */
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

typedef struct dirs_items {
    double ti[PER_FIBER], pi_[PER_FIBER], tr[PER_FIBER], pr[PER_FIBER];
    double wi[3 * PER_FIBER], wr[3 * PER_FIBER], t[3 * PER_FIBER], v[3 * PER_FIBER];
} dirs_items;

static double unit_random(double *x)
{
    double len;
    do {
        for (int k = 0; k < 3; ++k) x[k] = bench_uniform(-1, 1);
        len = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    } while (len < 0.1 || len > 1.0);
    for (int k = 0; k < 3; ++k) x[k] /= len;
    return len;
}

/* Angles uniform on the sphere, and the same directions in a random frame per item. */
static void make_items(dirs_items *d)
{
    for (int k = 0; k < PER_FIBER; ++k) {
        d->ti[k] = asin(bench_uniform(-1, 1));
        d->tr[k] = asin(bench_uniform(-1, 1));
        d->pi_[k] = bench_uniform(-PI, PI);
        d->pr[k] = bench_uniform(-PI, PI);
        double u[3], a[3], v[3], w[3];
        unit_random(u);
        unit_random(a);
        double along = a[0] * u[0] + a[1] * u[1] + a[2] * u[2];
        for (int j = 0; j < 3; ++j) v[j] = a[j] - along * u[j];
        double lv = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        for (int j = 0; j < 3; ++j) v[j] /= lv;
        w[0] = u[1] * v[2] - u[2] * v[1], w[1] = u[2] * v[0] - u[0] * v[2], w[2] = u[0] * v[1] - u[1] * v[0];
        for (int j = 0; j < 3; ++j) {
            d->wi[3 * k + j] = sin(d->ti[k]) * u[j] + cos(d->ti[k]) * (cos(d->pi_[k]) * v[j] + sin(d->pi_[k]) * w[j]);
            d->wr[3 * k + j] = sin(d->tr[k]) * u[j] + cos(d->tr[k]) * (cos(d->pr[k]) * v[j] + sin(d->pr[k]) * w[j]);
            d->t[3 * k + j] = u[j];
            d->v[3 * k + j] = v[j];
        }
    }
}

int bench_dirs(int repeats)
{
    static dirs_items items[FIBERS];
    static double out[3 * PER_FIBER];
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
        p->glint_scale = bench_uniform(0.5, 5);
        make_items(&items[f]);
    }
    static const char *mode_names[3] = {"kajiya-kay", "cubic", "exact"};
    printf("\ndirection and angle batch calls on the same %d x %d items, ns per evaluation "
           "(median of %d)\n",
           FIBERS, PER_FIBER, repeats);
    printf("%-11s %-10s %10s %10s %10s\n", "mode", "fiber", "angles", "dirs", "dirs/angles");
    for (int mode = 0; mode < 3; ++mode)
        for (int shape = 0; shape < 2; ++shape) {
            if (mode == 0 && shape == 1) continue; /* Kajiya-Kay has no cross section */
            marschner_model_t *models[FIBERS];
            for (int k = 0; k < FIBERS; ++k) {
                marschner_params_t p = fibers[k];
                p.kind = mode == 0 ? MARSCHNER_KIND_KAJIYA_KAY : MARSCHNER_KIND_MARSCHNER;
                p.azimuthal = mode == 2 ? MARSCHNER_AZIMUTHAL_EXACT : MARSCHNER_AZIMUTHAL_CUBIC;
                p.eccentricity = shape ? 0.9 : 1.0;
                marschner_result_t rc = marschner_model_create(&p, &models[k]);
                if (rc != MARSCHNER_SUCCESS) {
                    fprintf(stderr, "marschner-bench: %s\n", marschner_result_message(rc));
                    return 1;
                }
            }
            double ns[2];
            for (int call = 0; call < 2; ++call) {
                double times[64];
                for (int rep = 0; rep < repeats; ++rep) {
                    double t0 = timing_now_ns();
                    for (int k = 0; k < FIBERS; ++k) {
                        const dirs_items *d = &items[k];
                        marschner_result_t rc =
                            call ? marschner_eval_dirs_batch(models[k], PER_FIBER, d->wi, d->wr, d->t, d->v, out, NULL)
                                 : marschner_eval_angles_batch(models[k], PER_FIBER, d->ti, d->pi_, d->tr, d->pr,
                                                               out, NULL);
                        if (rc != MARSCHNER_SUCCESS) {
                            fprintf(stderr, "marschner-bench: %s\n", marschner_result_message(rc));
                            return 1;
                        }
                    }
                    times[rep] = (timing_now_ns() - t0) / (FIBERS * PER_FIBER);
                }
                qsort(times, repeats, sizeof times[0], timing_cmp_double);
                ns[call] = times[repeats / 2];
            }
            for (int k = 0; k < FIBERS; ++k) marschner_model_destroy(models[k]);
            printf("%-11s %-10s %10.1f %10.1f %10.2f\n", mode_names[mode], shape ? "elliptical" : "round", ns[0],
                   ns[1], ns[1] / ns[0]);
        }
    return 0;
}

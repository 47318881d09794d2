/* Many threads evaluating with one shared model give, bit for bit, what one
 * thread gives. Each thread evaluates the whole grid (so every pair of threads
 * reads the model at the same time, as a renderer's would), through both the
 * batch and the single-item calls, from angles and from directions, and also
 * reads the parameters back. Run under ThreadSanitizer it also proves the
 * library does no unsynchronised writing.
 *
 * usage: shared-model [THREADS] [GRID] */
#define _POSIX_C_SOURCE 200809L /* pthreads under -std=c99 */

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <marschner/marschner.h>

#define PI 3.14159265358979323846

typedef struct grid {
    size_t n;
    double *theta_i, *phi_i, *theta_r, *phi_r; /* n each */
    double *wi, *wr, *tangent, *v;             /* 3n each */
} grid;

typedef struct outputs {
    double *rgb, *lobes, *rgb_dirs; /* 3n, 9n, 3n */
} outputs;

typedef struct job {
    const marschner_model_t *model;
    const grid *g;
    outputs out;
    int single_items; /* 1: one call per item; 0: one batch call */
    marschner_result_t rc;
    int params_ok;
} job;

static int outputs_alloc(outputs *o, size_t n)
{
    o->rgb = calloc(3 * n, sizeof(double));
    o->lobes = calloc(9 * n, sizeof(double));
    o->rgb_dirs = calloc(3 * n, sizeof(double));
    return o->rgb && o->lobes && o->rgb_dirs;
}

static void outputs_free(outputs *o)
{
    free(o->rgb);
    free(o->lobes);
    free(o->rgb_dirs);
}

/* A grid over both hemispheres, every azimuth, and the stiff places: theta at
 * +-pi/2, phi at 0 and +-pi. */
static int grid_make(grid *g, size_t side, double eccentric_twist)
{
    size_t n = side * side * 4;
    g->n = n;
    double **scalars[4] = {&g->theta_i, &g->phi_i, &g->theta_r, &g->phi_r};
    double **vectors[4] = {&g->wi, &g->wr, &g->tangent, &g->v};
    for (int k = 0; k < 4; ++k) {
        *scalars[k] = malloc(n * sizeof(double));
        *vectors[k] = malloc(3 * n * sizeof(double));
        if (!*scalars[k] || !*vectors[k]) return 0;
    }
    size_t i = 0;
    for (size_t a = 0; a < side; ++a)
        for (size_t b = 0; b < side; ++b)
            for (int s = 0; s < 4; ++s, ++i) {
                double ti = -PI / 2 + PI * (double)a / (double)(side - 1);
                double tr = (s & 1 ? -1.0 : 1.0) * (-PI / 2 + PI * (double)b / (double)(side - 1));
                double pr = -PI + 2.0 * PI * (double)((a * 7 + b * 3 + (size_t)s) % side) /
                                      (double)(side - 1);
                g->theta_i[i] = ti;
                g->phi_i[i] = s & 2 ? 0.3 : 0.0;
                g->theta_r[i] = tr;
                g->phi_r[i] = pr;
                /* Directions in a tilted frame, so the vector path does real work. */
                double u[3] = {0.0, sin(0.4 + eccentric_twist), cos(0.4 + eccentric_twist)};
                double v[3] = {1.0, 0.0, 0.0};
                double w[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                               u[0] * v[1] - u[1] * v[0]};
                double angles[2][2] = {{ti, g->phi_i[i]}, {tr, pr}};
                double *dirs[2] = {g->wi + 3 * i, g->wr + 3 * i};
                for (int d = 0; d < 2; ++d) {
                    double st = sin(angles[d][0]), ct = cos(angles[d][0]);
                    double cp = cos(angles[d][1]), sp = sin(angles[d][1]);
                    for (int c = 0; c < 3; ++c)
                        dirs[d][c] = st * u[c] + ct * (cp * v[c] + sp * w[c]);
                }
                memcpy(g->tangent + 3 * i, u, sizeof u);
                memcpy(g->v + 3 * i, v, sizeof v);
            }
    return 1;
}

static void grid_free(grid *g)
{
    double *all[8] = {g->theta_i, g->phi_i, g->theta_r, g->phi_r,
                      g->wi, g->wr, g->tangent, g->v};
    for (int k = 0; k < 8; ++k) free(all[k]);
}

static void evaluate(job *j)
{
    const grid *g = j->g;
    if (j->single_items) {
        j->rc = MARSCHNER_SUCCESS;
        for (size_t i = 0; i < g->n && j->rc == MARSCHNER_SUCCESS; ++i) {
            j->rc = marschner_eval_angles(j->model, g->theta_i[i], g->phi_i[i], g->theta_r[i],
                                          g->phi_r[i], j->out.rgb + 3 * i,
                                          j->out.lobes + 9 * i);
            if (j->rc == MARSCHNER_SUCCESS)
                j->rc = marschner_eval_dirs(j->model, g->wi + 3 * i, g->wr + 3 * i,
                                            g->tangent + 3 * i, g->v + 3 * i,
                                            j->out.rgb_dirs + 3 * i, NULL);
        }
    } else {
        j->rc = marschner_eval_angles_batch(j->model, g->n, g->theta_i, g->phi_i, g->theta_r,
                                            g->phi_r, j->out.rgb, j->out.lobes);
        if (j->rc == MARSCHNER_SUCCESS)
            j->rc = marschner_eval_dirs_batch(j->model, g->n, g->wi, g->wr, g->tangent, g->v,
                                              j->out.rgb_dirs, NULL);
    }
    marschner_params_t back;
    memset(&back, 0, sizeof back);
    back.size = sizeof back;
    j->params_ok = marschner_model_get_params(j->model, &back) == MARSCHNER_SUCCESS;
}

static void *thread_main(void *arg)
{
    evaluate(arg);
    return NULL;
}

static int same_bits(const double *a, const double *b, size_t count)
{
    return memcmp(a, b, count * sizeof(double)) == 0;
}

/* Runs `threads` threads on one model and compares each with the reference. */
static int run_model(const char *label, const marschner_params_t *p, int threads, size_t side)
{
    marschner_model_t *model = NULL;
    marschner_result_t rc = marschner_model_create(p, &model);
    if (rc != MARSCHNER_SUCCESS) {
        printf("FAIL: %s: marschner_model_create: %s\n", label, marschner_result_message(rc));
        return 1;
    }
    grid g;
    int failures = 0;
    if (!grid_make(&g, side, p->eccentricity)) {
        printf("FAIL: %s: out of memory\n", label);
        return 1;
    }
    job reference = {model, &g, {0}, 0, 0, 0};
    job *jobs = calloc((size_t)threads, sizeof *jobs);
    pthread_t *ids = calloc((size_t)threads, sizeof *ids);
    if (!jobs || !ids || !outputs_alloc(&reference.out, g.n)) {
        printf("FAIL: %s: out of memory\n", label);
        return 1;
    }
    evaluate(&reference); /* one thread, before any other starts */
    if (reference.rc != MARSCHNER_SUCCESS) {
        printf("FAIL: %s: one thread: %s\n", label, marschner_result_name(reference.rc));
        ++failures;
    }
    for (size_t i = 0; i < 3 * g.n; ++i)
        if (!(isfinite(reference.out.rgb[i]) && reference.out.rgb[i] >= 0.0)) {
            printf("FAIL: %s: S not finite and non-negative at item %zu\n", label, i / 3);
            ++failures;
            break;
        }

    int started = 0;
    for (int t = 0; t < threads; ++t) {
        jobs[t] = (job){model, &g, {0}, t & 1, 0, 0};
        if (!outputs_alloc(&jobs[t].out, g.n) ||
            pthread_create(&ids[t], NULL, thread_main, &jobs[t]) != 0) {
            printf("FAIL: %s: could not start thread %d\n", label, t);
            ++failures;
            break;
        }
        ++started;
    }
    for (int t = 0; t < started; ++t) {
        pthread_join(ids[t], NULL);
        job *j = &jobs[t];
        if (j->rc != MARSCHNER_SUCCESS || !j->params_ok) {
            printf("FAIL: %s: thread %d: %s\n", label, t, marschner_result_name(j->rc));
            ++failures;
        } else if (!same_bits(j->out.rgb, reference.out.rgb, 3 * g.n) ||
                   !same_bits(j->out.lobes, reference.out.lobes, 9 * g.n) ||
                   !same_bits(j->out.rgb_dirs, reference.out.rgb_dirs, 3 * g.n)) {
            printf("FAIL: %s: thread %d (%s) differs from one thread\n", label, t,
                   j->single_items ? "single-item calls" : "batch calls");
            ++failures;
        }
    }
    for (int t = 0; t < threads; ++t) outputs_free(&jobs[t].out);
    outputs_free(&reference.out);
    free(jobs);
    free(ids);
    grid_free(&g);
    marschner_model_destroy(model);
    if (!failures)
        printf("%s: %d threads x %zu items, identical to one thread\n", label, threads, g.n);
    return failures;
}

int main(int argc, char **argv)
{
    int threads = argc > 1 ? atoi(argv[1]) : 8;
    long side = argc > 2 ? atol(argv[2]) : 24;
    if (threads < 1 || threads > 256 || side < 2 || side > 4096) {
        fprintf(stderr, "usage: %s [THREADS 1-256] [GRID 2-4096]\n", argv[0]);
        return 2;
    }
    marschner_params_t circular, elliptical;
    MARSCHNER_PARAMS_INIT(&circular);
    MARSCHNER_PARAMS_INIT(&elliptical);
    elliptical.eccentricity = 0.85;
    int failures = run_model("circular fiber", &circular, threads, (size_t)side) +
                   run_model("elliptical fiber", &elliptical, threads, (size_t)side);
    return failures ? 1 : 0;
}

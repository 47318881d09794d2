/* Draws fibers in the scene's ranges (the first with every parameter at the end
 * that makes left-out lobes largest) and direction pairs uniformly in its angle
 * ranges; compares the plan's models with full models and times both. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "timing.h"

#include "verify.h"

#define PI 3.14159265358979323846
#define MATERIALS 8
#define REPEATS 7

static unsigned long long state;
static double uniform(double lo, double hi)
{
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(state >> 11) / 9007199254740992.0;
}

static double draw(marschner_range_t r, int worst_low)
{
    if (worst_low < 0) return r.min;
    if (worst_low > 0) return r.max;
    if (isinf(r.max)) return uniform(0, 1) < 0.1 ? r.max : r.min + uniform(0, 10.0);
    return uniform(r.min, r.max);
}

int verify_plan(const marschner_scene_t *s, const marschner_plan_t *plan, size_t n,
                verify_result *out)
{
    state = 20260703;
    double *ti = malloc(n * sizeof *ti), *pi_ = malloc(n * sizeof *pi_);
    double *tr = malloc(n * sizeof *tr), *pr = malloc(n * sizeof *pr);
    double *full = malloc(3 * n * sizeof *full), *planned = malloc(3 * n * sizeof *planned);
    marschner_model_t *m_full[MATERIALS] = {NULL}, *m_plan[MATERIALS] = {NULL};
    marschner_table_t *tables[MATERIALS] = {NULL};
    double build_ms[MATERIALS], *tabled = NULL;
    int rc = 0;
    if (!ti || !pi_ || !tr || !pr || !full || !planned) {
        fprintf(stderr, "marschner-plan: out of memory\n");
        rc = 1;
        goto done;
    }
    for (size_t k = 0; k < n; ++k) {
        ti[k] = uniform(s->theta_i.min, s->theta_i.max);
        tr[k] = uniform(s->theta_r.min, s->theta_r.max);
        pi_[k] = uniform(-PI, PI);
        double phi = uniform(s->phi.min, s->phi.max);
        pr[k] = pi_[k] + (uniform(0, 1) < 0.5 ? -phi : phi);
    }
    out->materials = MATERIALS;
    out->evaluations = MATERIALS * n;
    out->max_error = 0.0;
    out->table_materials = 0;
    out->table_note = NULL;
    out->table_error = out->table_vs_plan = 0.0;
    out->table_memory = 0;
    out->table_build_ms = out->ns_table_full = out->ns_table = 0.0;
    marschner_table_desc_t desc;
    MARSCHNER_TABLE_DESC_INIT(&desc);
    desc.tolerance = s->tolerance;
    /* |theta_d| = |theta_r - theta_i| / 2 over the scene's ranges. */
    double d_lo = 0.5 * (s->theta_r.min - s->theta_i.max), d_hi = 0.5 * (s->theta_r.max - s->theta_i.min);
    desc.theta_d_max = fmin(fmax(fabs(d_lo), fabs(d_hi)), 0.5 * PI);
    desc.theta_d_min = d_lo <= 0.0 && d_hi >= 0.0 ? 0.0 : fmin(fabs(d_lo), fabs(d_hi));
    if (!(desc.theta_d_min < desc.theta_d_max)) desc.theta_d_min = fmax(0.0, desc.theta_d_max - 1e-3);
    if (!(desc.theta_d_min < desc.theta_d_max)) desc.theta_d_max = 1e-3;
    marschner_plan_info_t plan_info;
    plan_info.size = sizeof plan_info;
    marschner_plan_get_info(plan, &plan_info);
    desc.lobes = plan_info.features & (MARSCHNER_FEATURE_R | MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT);
    tabled = malloc(3 * n * sizeof *tabled);
    if (!tabled) {
        fprintf(stderr, "marschner-plan: out of memory\n");
        rc = 1;
        goto done;
    }
    for (int m = 0; m < MATERIALS; ++m) {
        /* Material 0: least absorption, the widest and strongest glints, the
         * lowest eta; the others drawn uniformly. */
        int w = m == 0;
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = s->azimuthal;
        p.eta = draw(s->eta, -w);
        for (int c = 0; c < 3; ++c) p.sigma_a[c] = draw(s->sigma_a[c], -w);
        p.eccentricity = draw(s->eccentricity, -w);
        p.alpha[MARSCHNER_LOBE_R] = draw(s->alpha_r, 0);
        p.beta[MARSCHNER_LOBE_R] = draw(s->beta_r, 0);
        marschner_params_tie_lobes(&p);
        p.glint_scale = draw(s->glint_scale, w);
        p.glint_width = draw(s->glint_width, -w);
        p.glint_fade = draw(s->glint_fade, 0);
        p.glint_limit = draw(s->glint_limit, w);
        marschner_result_t r1 = marschner_model_create(&p, &m_full[m]);
        marschner_result_t r2 = marschner_plan_model_create(plan, &p, &m_plan[m]);
        if (r1 != MARSCHNER_SUCCESS || r2 != MARSCHNER_SUCCESS) {
            fprintf(stderr, "marschner-plan: a sampled fiber: %s\n",
                    marschner_result_message(r1 != MARSCHNER_SUCCESS ? r1 : r2));
            rc = 1;
            goto done;
        }
        marschner_eval_angles_batch(m_full[m], n, ti, pi_, tr, pr, full, NULL);
        marschner_eval_angles_batch(m_plan[m], n, ti, pi_, tr, pr, planned, NULL);
        for (size_t k = 0; k < 3 * n; ++k) {
            double e = fabs(planned[k] - full[k]) / fmax(full[k], s->floor);
            if (full[k] == 0.0 && s->floor == 0.0) e = planned[k] == 0.0 ? 0.0 : HUGE_VAL;
            if (!(e <= out->max_error)) out->max_error = e; /* NaN propagates */
        }
        if (!desc.lobes) {
            out->table_note = "the plan keeps no lobe";
            continue;
        }
        double t0 = timing_now_ns();
        marschner_result_t rt = marschner_table_create(m_plan[m], &desc, &tables[m]);
        build_ms[out->table_materials] = (timing_now_ns() - t0) * 1e-6;
        if (rt == MARSCHNER_ERROR_TABLE_UNSUPPORTED) {
            out->table_note = "elliptical materials are not tabulated";
            continue;
        }
        if (rt != MARSCHNER_SUCCESS) {
            out->table_note = marschner_result_message(rt);
            continue;
        }
        marschner_table_info_t ti_info;
        ti_info.size = sizeof ti_info;
        marschner_table_get_info(tables[m], &ti_info);
        if (ti_info.memory > out->table_memory) out->table_memory = ti_info.memory;
        ++out->table_materials;
        marschner_table_eval_angles_batch(tables[m], n, ti, pi_, tr, pr, tabled, NULL);
        for (size_t k = 0; k < 3 * n; ++k) {
            double e = fabs(tabled[k] - full[k]) / fmax(full[k], s->floor);
            double ep = fabs(tabled[k] - planned[k]) / fmax(planned[k], s->floor);
            if (full[k] == 0.0 && s->floor == 0.0) e = tabled[k] == 0.0 ? 0.0 : HUGE_VAL;
            if (planned[k] == 0.0 && s->floor == 0.0) ep = tabled[k] == 0.0 ? 0.0 : HUGE_VAL;
            if (!(e <= out->table_error)) out->table_error = e;
            if (!(ep <= out->table_vs_plan)) out->table_vs_plan = ep;
        }
    }
    if (out->table_materials) {
        qsort(build_ms, (size_t)out->table_materials, sizeof build_ms[0], timing_cmp_double);
        out->table_build_ms = build_ms[out->table_materials / 2];
    }
    double t_full[REPEATS], t_plan[REPEATS];
    for (int rep = 0; rep < REPEATS; ++rep)
        for (int which = 0; which < 2; ++which) {
            double t0 = timing_now_ns();
            for (int m = 0; m < MATERIALS; ++m)
                marschner_eval_angles_batch(which ? m_plan[m] : m_full[m], n, ti, pi_, tr, pr, full, NULL);
            (which ? t_plan : t_full)[rep] = (timing_now_ns() - t0) / (double)(MATERIALS * n);
        }
    qsort(t_full, REPEATS, sizeof t_full[0], timing_cmp_double);
    qsort(t_plan, REPEATS, sizeof t_plan[0], timing_cmp_double);
    out->ns_full = t_full[REPEATS / 2];
    out->ns_plan = t_plan[REPEATS / 2];
    if (out->table_materials) {
        double t_tf[REPEATS], t_tab[REPEATS];
        size_t items = (size_t)out->table_materials * n;
        for (int rep = 0; rep < REPEATS; ++rep)
            for (int which = 0; which < 2; ++which) {
                double t0 = timing_now_ns();
                for (int m = 0; m < MATERIALS; ++m) {
                    if (!tables[m]) continue;
                    if (which)
                        marschner_table_eval_angles_batch(tables[m], n, ti, pi_, tr, pr, full, NULL);
                    else
                        marschner_eval_angles_batch(m_full[m], n, ti, pi_, tr, pr, full, NULL);
                }
                (which ? t_tab : t_tf)[rep] = (timing_now_ns() - t0) / (double)items;
            }
        qsort(t_tf, REPEATS, sizeof t_tf[0], timing_cmp_double);
        qsort(t_tab, REPEATS, sizeof t_tab[0], timing_cmp_double);
        out->ns_table_full = t_tf[REPEATS / 2];
        out->ns_table = t_tab[REPEATS / 2];
    }
done:
    for (int m = 0; m < MATERIALS; ++m) {
        marschner_model_destroy(m_full[m]);
        marschner_model_destroy(m_plan[m]);
        marschner_table_destroy(tables[m]);
    }
    free(tabled);
    free(ti), free(pi_), free(tr), free(pr), free(full), free(planned);
    return rc;
}

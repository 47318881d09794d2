/* Scene plans: the stated bounds hold on dense samples of each scene's domain,
 * for the plan and for each bit left out alone, and are not absurdly loose; bad
 * scenes and parameters outside a scene get their codes. The reference is the
 * full model (every feature on) at the same points. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"
#include "rng.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define N 6000
#define MATERIALS 6

static double ti[N], pi_[N], tr[N], pr[N], full[3 * N], part[3 * N];

static marschner_range_t range(double lo, double hi)
{
    marschner_range_t r = {lo, hi};
    return r;
}

/* The largest |S_bits - S_full| / max(S_full, floor) over the sample and
 * MATERIALS fibers drawn in the scene (the first at the ends that make the
 * left-out parts largest). */
static double measure(const marschner_scene_t *s, uint32_t features, rng *g)
{
    for (int k = 0; k < N; ++k) {
        ti[k] = rng_range(g, s->theta_i.min, s->theta_i.max);
        tr[k] = rng_range(g, s->theta_r.min, s->theta_r.max);
        pi_[k] = rng_range(g, -PI, PI);
        pr[k] = pi_[k] + (k % 2 ? 1 : -1) * rng_range(g, s->phi.min, s->phi.max);
    }
    double worst = 0.0;
    for (int m = 0; m < MATERIALS; ++m) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = s->azimuthal;
#define DRAW(r, low) (m == 0 ? ((low) ? (r).min : (r).max) : rng_range(g, (r).min, isinf((r).max) ? (r).min + 8.0 : (r).max))
        p.eta = DRAW(s->eta, 1);
        for (int c = 0; c < 3; ++c) p.sigma_a[c] = DRAW(s->sigma_a[c], 1);
        p.eccentricity = DRAW(s->eccentricity, 1);
        p.alpha[0] = DRAW(s->alpha_r, 1);
        p.beta[0] = DRAW(s->beta_r, 1);
        marschner_params_tie_lobes(&p);
        p.glint_scale = DRAW(s->glint_scale, 0);
        p.glint_width = DRAW(s->glint_width, 1);
        p.glint_fade = DRAW(s->glint_fade, 1);
        p.glint_limit = DRAW(s->glint_limit, 0);
#undef DRAW
        marschner_model_t *a, *b;
        CHECK(marschner_model_create(&p, &a) == MARSCHNER_SUCCESS, "full model");
        /* As plan.h documents: a plan leaves out the glint lobe by k_G = 0, keeping
         * the suppression (the bare TRT of GLINTS off has unbounded peaks). */
        p.features = features;
        if ((features & MARSCHNER_FEATURE_TRT) && !(features & MARSCHNER_FEATURE_GLINTS)) {
            p.features |= MARSCHNER_FEATURE_GLINTS;
            p.glint_scale = 0.0;
        }
        CHECK(marschner_model_create(&p, &b) == MARSCHNER_SUCCESS, "partial model");
        marschner_eval_angles_batch(a, N, ti, pi_, tr, pr, full, NULL);
        marschner_eval_angles_batch(b, N, ti, pi_, tr, pr, part, NULL);
        for (int k = 0; k < 3 * N; ++k) {
            double e = fabs(part[k] - full[k]) / fmax(full[k], s->floor);
            CHECK(isfinite(e), "error finite (S %g, planned %g)", full[k], part[k]);
            worst = fmax(worst, e);
        }
        marschner_model_destroy(a);
        marschner_model_destroy(b);
    }
    return worst;
}

static void check_scene(const char *name, const marschner_scene_t *s, uint32_t must_leave_out)
{
    rng g = {20260704};
    marschner_plan_t *plan;
    CHECK(marschner_plan_create(s, &plan) == MARSCHNER_SUCCESS, "%s: plan", name);
    marschner_plan_info_t info;
    info.size = sizeof info;
    CHECK(marschner_plan_get_info(plan, &info) == MARSCHNER_SUCCESS, "%s: info", name);
    CHECK(info.error_bound <= s->tolerance, "%s: bound %g within tolerance", name, info.error_bound);
    CHECK((info.features & must_leave_out) == 0, "%s: leaves out %#x (keeps %#x)", name,
          (unsigned)must_leave_out, (unsigned)info.features);
    double e = measure(s, info.features, &g);
    CHECK(e <= info.error_bound, "%s: plan error %g exceeds its bound %g", name, e, info.error_bound);
    printf("%s: keeps %#x, error %.3g, bound %.3g, ratio %.3g\n", name, (unsigned)info.features, e,
           info.error_bound, info.error_bound > 0 ? e / info.error_bound : 0.0);
    /* Each bit left out alone, wherever its bound is finite. */
    static const char *bits[5] = {"R", "TT", "TRT", "glints", "eccentricity"};
    for (int b = 0; b < 5; ++b) {
        double bound = info.omit_bound[b];
        if (!(bound < HUGE_VAL)) continue;
        double eb = measure(s, MARSCHNER_FEATURE_ALL & ~(1u << b), &g);
        CHECK(eb <= bound, "%s without %s: error %g exceeds its bound %g", name, bits[b], eb, bound);
        /* Not absurdly loose where leaving the bit out changes S at all. */
        CHECK(eb == 0.0 || eb >= 1e-4 * bound, "%s without %s: bound %g is %g times the error %g", name,
              bits[b], bound, bound / eb, eb);
        printf("  without %-12s error %.3g, bound %.3g, ratio %.3g\n", bits[b], eb, bound,
               bound > 0 ? eb / bound : 0.0);
    }
    marschner_plan_destroy(plan);
}

static void check_bad_scenes(void)
{
    marschner_scene_t s;
    CHECK(MARSCHNER_SCENE_INIT(&s) == MARSCHNER_SUCCESS, "scene init");
    CHECK(marschner_scene_init(&s, 3) == MARSCHNER_ERROR_STRUCT_SIZE, "tiny size");
    CHECK(marschner_scene_init(NULL, sizeof s) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL scene");
    marschner_plan_t *sentinel = (marschner_plan_t *)&s, *plan = sentinel;
    marschner_scene_t bad;
    for (int k = 0; k < 11; ++k) {
        MARSCHNER_SCENE_INIT(&bad);
        switch (k) {
        case 0: bad.eta = range(1.6, 1.5); break;                /* reversed */
        case 1: bad.sigma_a[1].min = NAN; break;
        case 2: bad.sigma_a[0] = range(-1.0, 1.0); break;        /* outside what params accept */
        case 3: bad.eccentricity = range(0.5, 1.0); break;
        case 4: bad.theta_i = range(-2.0, 0.0); break;
        case 5: bad.phi = range(-0.1, 1.0); break;
        case 6: bad.tolerance = 0.0; break;
        case 7: bad.tolerance = NAN; break;
        case 8: bad.floor = -1.0; break;
        case 9: bad.beta_r = range(0.1, INFINITY); break;
        case 10: bad.azimuthal = 7; break;
        }
        marschner_result_t rc = marschner_plan_create(&bad, &plan);
        CHECK(rc == MARSCHNER_ERROR_INVALID_SCENE, "bad scene %d: %s", k, marschner_result_name(rc));
        CHECK(plan == sentinel, "bad scene %d: nothing written", k);
    }
    CHECK(marschner_plan_create(NULL, &plan) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL");

    MARSCHNER_SCENE_INIT(&s);
    s.sigma_a[0] = range(0.2, 0.4);
    CHECK(marschner_plan_create(&s, &plan) == MARSCHNER_SUCCESS, "plan");
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *m = NULL;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_ERROR_OUTSIDE_SCENE,
          "sigma_a[0] 0.5 outside 0.2..0.4");
    CHECK(m == NULL, "nothing written");
    p.sigma_a[0] = 0.3;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_SUCCESS, "inside");
    marschner_model_destroy(m);
    p.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    m = NULL;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_ERROR_UNSUPPORTED_OPTION &&
              m == NULL, "d'Eon's M_p: the bounds are the Gaussian's");
    p.longitudinal = MARSCHNER_LONGITUDINAL_GAUSSIAN;
    /* 1.3: the bounds cover neither the conserving glint nor the residual. */
    p.glint_mode = MARSCHNER_GLINT_CONSERVE;
    m = NULL;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_ERROR_UNSUPPORTED_OPTION && m == NULL,
          "conserve");
    p.glint_mode = MARSCHNER_GLINT_SCALE;
    p.features = MARSCHNER_FEATURE_ALL_1_3;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_ERROR_UNSUPPORTED_OPTION && m == NULL,
          "residual");
    p.features = MARSCHNER_FEATURE_ALL;
    p.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_ERROR_OUTSIDE_SCENE, "other mode");
    p.azimuthal = MARSCHNER_AZIMUTHAL_CUBIC;
    p.beta[MARSCHNER_LOBE_TRT] *= 1.5;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_ERROR_OUTSIDE_SCENE, "untied beta_TRT");
    p.beta[MARSCHNER_LOBE_TRT] = NAN;
    CHECK(marschner_plan_model_create(plan, &p, &m) == MARSCHNER_ERROR_INVALID_BETA, "NaN beta");
    marschner_plan_destroy(plan);
    CHECK(strcmp(marschner_result_name(MARSCHNER_ERROR_OUTSIDE_SCENE), "MARSCHNER_ERROR_OUTSIDE_SCENE") == 0,
          "name");
}

int main(void)
{
    check_bad_scenes();

    marschner_scene_t s;
    /* Dark hair, front-lit: TT and TRT far below R. */
    MARSCHNER_SCENE_INIT(&s);
    s.sigma_a[0] = range(6, 9), s.sigma_a[1] = range(8, 12), s.sigma_a[2] = range(10, 16);
    s.eccentricity = range(0.9, 1.0);
    s.alpha_r = range(-8 * DEG, -6 * DEG), s.beta_r = range(6 * DEG, 8 * DEG);
    s.glint_scale = range(0.5, 2.0);
    s.theta_i = s.theta_r = range(-40 * DEG, 40 * DEG);
    s.phi = range(0, 60 * DEG);
    s.tolerance = 0.01, s.floor = 1e-3;
    check_scene("dark, front-lit", &s, MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT);

    /* Mixed dark fibers seen from everywhere within 60 degrees. */
    MARSCHNER_SCENE_INIT(&s);
    s.eta = range(1.53, 1.57);
    s.sigma_a[0] = range(4, INFINITY), s.sigma_a[1] = range(6, INFINITY), s.sigma_a[2] = range(9, INFINITY);
    s.eccentricity = range(0.85, 1.0);
    s.alpha_r = range(-10 * DEG, -5 * DEG), s.beta_r = range(5 * DEG, 10 * DEG);
    s.glint_scale = range(0.5, 3.0), s.glint_width = range(10 * DEG, 25 * DEG);
    s.theta_i = s.theta_r = range(-60 * DEG, 60 * DEG);
    s.tolerance = 0.1, s.floor = 0.01;
    check_scene("mixed head", &s, MARSCHNER_FEATURE_GLINTS);

    /* A clear fiber with faint glints: only the glints can go. */
    MARSCHNER_SCENE_INIT(&s);
    s.sigma_a[0] = range(0.2, 0.4);
    s.glint_scale = range(0.0, 0.02);
    s.theta_i = s.theta_r = range(-30 * DEG, 30 * DEG);
    s.tolerance = 0.25, s.floor = 0.02;
    check_scene("clear, faint glints", &s, MARSCHNER_FEATURE_GLINTS);

    /* Exact mode traces an ellipse, which the bounds do not cover: refused, and
     * nothing written; a circular exact scene is planned. */
    MARSCHNER_SCENE_INIT(&s);
    s.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    s.eccentricity = range(0.85, 1.0);
    marschner_plan_t *plan = (marschner_plan_t *)&s;
    CHECK(marschner_plan_create(&s, &plan) == MARSCHNER_ERROR_UNSUPPORTED_OPTION &&
              plan == (marschner_plan_t *)&s,
          "exact elliptical scene refused, plan untouched");
    s.eccentricity = range(1.0, 1.0);
    CHECK(marschner_plan_create(&s, &plan) == MARSCHNER_SUCCESS, "exact circular scene planned");
    if (plan != (marschner_plan_t *)&s) marschner_plan_destroy(plan);
    return check_finish("test_plan");
}

/* Scene plans: which lobes and features a scene can leave out, with a bound on
 * the error that causes (docs/plan.md derives every inequality used here).
 *
 * The domain (theta_i x theta_r x phi) is cut into cells. On each cell and channel
 * the share of S that a left-out bit removes is bounded above, and the share that
 * stays is bounded below; the cos^2 theta_d of S is common to both. A set of bits
 * may be left out when the largest ratio over the cells is within the tolerance;
 * of those sets the plan takes the one its cost model says is cheapest. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "marschner/plan.h"
#include "numeric.h"
#include "params_internal.h"
#include "struct_size.h"

#define CELLS_THETA 32 /* per theta range */
#define CELLS_PHI 24
#define BITS 5
#define SUBSETS (1 << BITS)

struct marschner_plan {
    marschner_scene_t scene; /* at this library's size */
    marschner_plan_info_t info;
};

/* params.h's size rule; sizeof is the documented size, padding included. */
typedef char scene_size_is_documented[sizeof(marschner_scene_t) == MARSCHNER_SCENE_SIZE_1_2 ? 1 : -1];
typedef char info_size_is_documented[sizeof(marschner_plan_info_t) == MARSCHNER_PLAN_INFO_SIZE_1_4 ? 1 : -1];

#define SCENE_END(field) FIELD_END(marschner_scene_t, field)
static const size_t scene_field_ends[] = {
    SCENE_END(azimuthal), SCENE_END(eta), SCENE_END(sigma_a), SCENE_END(eccentricity),
    SCENE_END(alpha_r), SCENE_END(beta_r), SCENE_END(glint_scale), SCENE_END(glint_width),
    SCENE_END(glint_fade), SCENE_END(glint_limit), SCENE_END(theta_i), SCENE_END(theta_r),
    SCENE_END(phi), SCENE_END(tolerance), SCENE_END(floor)};
static const struct_layout scene_layout = {
    MARSCHNER_SCENE_SIZE_1_2, sizeof(marschner_scene_t), scene_field_ends,
    sizeof scene_field_ends / sizeof scene_field_ends[0], 0, 0};

#define INFO_END(field) FIELD_END(marschner_plan_info_t, field)
static const size_t info_field_ends[] = {
    INFO_END(features), INFO_END(error_bound), INFO_END(omit_bound), INFO_END(cost_full),
    INFO_END(cost_plan), INFO_END(memory), INFO_END(cells)};
static const struct_layout info_layout = {
    MARSCHNER_PLAN_INFO_SIZE_1_2, sizeof(marschner_plan_info_t), info_field_ends,
    sizeof info_field_ends / sizeof info_field_ends[0], 0, 0};

static marschner_range_t point(double x)
{
    marschner_range_t r = {x, x};
    return r;
}

marschner_result_t marschner_scene_init(marschner_scene_t *scene, size_t size)
{
    if (!scene) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t covered = struct_fields_covered(&scene_layout, size);
    if (!covered) return MARSCHNER_ERROR_STRUCT_SIZE;
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_scene_t s;
    memset(&s, 0, sizeof s);
    s.size = size;
    s.azimuthal = p.azimuthal;
    s.eta = point(p.eta);
    for (int c = 0; c < 3; ++c) s.sigma_a[c] = point(p.sigma_a[c]);
    s.eccentricity = point(p.eccentricity);
    s.alpha_r = point(p.alpha[MARSCHNER_LOBE_R]);
    s.beta_r = point(p.beta[MARSCHNER_LOBE_R]);
    s.glint_scale = point(p.glint_scale);
    s.glint_width = point(p.glint_width);
    s.glint_fade = point(p.glint_fade);
    s.glint_limit = point(p.glint_limit);
    s.theta_i.min = s.theta_r.min = -MARSCHNER_HALF_PI;
    s.theta_i.max = s.theta_r.max = MARSCHNER_HALF_PI;
    s.phi.min = 0.0;
    s.phi.max = MARSCHNER_PI;
    s.tolerance = 1e-3;
    s.floor = 0.0;
    memcpy(scene, &s, covered);
    return MARSCHNER_SUCCESS;
}

/* ---- Validation ---------------------------------------------------------- */

static int range_ok(marschner_range_t r) { return r.min <= r.max; } /* false for NaN */

/* Both ends of every parameter range make valid parameters: the bounds below use
 * only the ends, and each parameter's validity is an interval. */
static marschner_result_t scene_validate(const marschner_scene_t *s)
{
    const marschner_range_t *ranges[] = {&s->eta, &s->sigma_a[0], &s->sigma_a[1], &s->sigma_a[2],
                                         &s->eccentricity, &s->alpha_r, &s->beta_r,
                                         &s->glint_scale, &s->glint_width, &s->glint_fade,
                                         &s->glint_limit, &s->theta_i, &s->theta_r, &s->phi};
    for (size_t k = 0; k < sizeof ranges / sizeof ranges[0]; ++k)
        if (!range_ok(*ranges[k])) return MARSCHNER_ERROR_INVALID_SCENE;
    for (int end = 0; end < 2; ++end) {
        marschner_params_t p;
        MARSCHNER_PARAMS_INIT(&p);
        p.azimuthal = s->azimuthal;
#define END(r) (end ? (r).max : (r).min)
        p.eta = END(s->eta);
        for (int c = 0; c < 3; ++c) p.sigma_a[c] = END(s->sigma_a[c]);
        p.eccentricity = END(s->eccentricity);
        p.alpha[MARSCHNER_LOBE_R] = END(s->alpha_r);
        p.beta[MARSCHNER_LOBE_R] = END(s->beta_r);
        marschner_params_tie_lobes(&p);
        p.glint_scale = END(s->glint_scale);
        p.glint_width = END(s->glint_width);
        p.glint_fade = END(s->glint_fade);
        p.glint_limit = END(s->glint_limit);
#undef END
        if (marschner_params_validate(&p) != MARSCHNER_SUCCESS) return MARSCHNER_ERROR_INVALID_SCENE;
    }
    if (!(s->theta_i.min >= -MARSCHNER_HALF_PI && s->theta_i.max <= MARSCHNER_HALF_PI &&
          s->theta_r.min >= -MARSCHNER_HALF_PI && s->theta_r.max <= MARSCHNER_HALF_PI &&
          s->phi.min >= 0.0 && s->phi.max <= MARSCHNER_PI))
        return MARSCHNER_ERROR_INVALID_SCENE;
    if (!(s->tolerance > 0.0 && s->tolerance < HUGE_VAL)) return MARSCHNER_ERROR_INVALID_SCENE;
    if (!(s->floor >= 0.0 && s->floor < HUGE_VAL)) return MARSCHNER_ERROR_INVALID_SCENE;
    return MARSCHNER_SUCCESS;
}

/* ---- Bounds on one cell --------------------------------------------------- */

/* max and min of g(beta; x) = exp(-x^2 / (2 beta^2)) / (beta sqrt(2 pi)) over
 * |x| in [x_lo, x_hi] and beta in [b_lo, b_hi]. Over beta at fixed x the function
 * rises to its peak at beta = |x| and falls after, so its maximum is at |x| = x_lo,
 * beta = clamp(x_lo) and its minimum at |x| = x_hi and an end of the beta range. */
static double gauss(double beta, double x)
{
    return MARSCHNER_INV_SQRT_TWO_PI / beta * exp(-0.5 * (x / beta) * (x / beta));
}

static void gaussian_bounds(double x_lo, double x_hi, double b_lo, double b_hi, double *g_max,
                            double *g_min)
{
    double b = x_lo < b_lo ? b_lo : (x_lo > b_hi ? b_hi : x_lo);
    *g_max = gauss(b, x_lo);
    *g_min = fmin(gauss(b_lo, x_hi), gauss(b_hi, x_hi));
}

/* M_p's bounds on a theta_h interval for alpha in [a_lo, a_hi]. */
static void longitudinal_bounds(double h_lo, double h_hi, double a_lo, double a_hi, double b_lo,
                                double b_hi, double *m_max, double *m_min)
{
    double x_lo_signed = h_lo - a_hi, x_hi_signed = h_hi - a_lo; /* theta_h - alpha */
    double x_lo = x_lo_signed > 0.0 ? x_lo_signed : (x_hi_signed < 0.0 ? -x_hi_signed : 0.0);
    double x_hi = fmax(fabs(x_lo_signed), fabs(x_hi_signed));
    gaussian_bounds(x_lo, x_hi, b_lo, b_hi, m_max, m_min);
}

/* eta' = sqrt(eta^2 - sin^2 theta_d) / cos theta_d, rising in eta and |theta_d|. */
static double eta_prime(double eta, double abs_theta_d)
{
    double c = cos(abs_theta_d), s = sin(abs_theta_d);
    return c > 0.0 ? sqrt(eta * eta - s * s) / c : HUGE_VAL;
}

static double smoothstep01(double x)
{
    x = clamp01(x);
    return x * x * (3.0 - 2.0 * x);
}

/* The TT path weight cos gamma / (2 |dphi/dgamma|) is at most 1 / (2 |a1|) (cubic,
 * |a1| = 2 - 6c/pi) or 1 / (2 (2 - 2/eta')) (exact): TT has one path. */
static double tt_geometry(int exact, double ep_lo)
{
    double slope = exact ? 2.0 - 2.0 / ep_lo : 2.0 - 6.0 * asin(1.0 / ep_lo) / MARSCHNER_PI;
    return slope > 0.0 ? 0.5 / slope : HUGE_VAL;
}

/* The cubic's suppressed TRT weight, summed over paths, for eta' in [e0, e1]
 * (docs/plan.md: the caustic and the faded branches). */
static double trt_geometry(double e0, double e1, double w, double fade)
{
    double bound = 0.0;
    double c_hi = asin(1.0 / e0), c_lo = e1 < HUGE_VAL ? asin(1.0 / e1) : 0.0;
    if (e0 <= 2.0) {
        /* Each suppression over its distance is at most K^(1/4), K = a3^2 far^2 /
         * (2 w^2), so a path weighs at most (pi/2 + 2 gamma_c) / (6 sqrt(2) w). */
        double gc = MARSCHNER_HALF_PI * sqrt(fmax(0.0, 1.0 - MARSCHNER_PI / (6.0 * c_hi)));
        double per_path = (MARSCHNER_HALF_PI + 2.0 * gc) / (6.0 * sqrt(2.0) * w);
        /* Three paths unless the map's range reaches past pi (two branches). */
        double a1 = 12.0 / MARSCHNER_PI * (c_hi - MARSCHNER_PI / 6.0);
        double o_max = fmax(fmax(fabs(4.0 * c_hi - MARSCHNER_PI), fabs(4.0 * c_lo - MARSCHNER_PI)),
                            2.0 / 3.0 * fmax(a1, 0.0) * gc);
        bound = (o_max < MARSCHNER_PI ? 3.0 : 6.0) * per_path;
    }
    if (e1 > 2.0) {
        /* One monotone path: weight <= s^2 / (2 |slope|) with s <= (1 - t) + q. */
        double lo = fmax(e0, 2.0);
        double c_top = asin(1.0 / lo); /* <= pi/6 */
        double a1_lo = 12.0 / MARSCHNER_PI * (MARSCHNER_PI / 6.0 - c_top);
        double a1_hi = 12.0 / MARSCHNER_PI * (MARSCHNER_PI / 6.0 - c_lo);
        double a3_lo = 16.0 * c_lo / (MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI);
        double a3_hi = 16.0 * c_top / (MARSCHNER_PI * MARSCHNER_PI * MARSCHNER_PI);
        /* (1 - t)^2 / |a1| with |a1| >= (6/pi)(eta' - 2)/eta' and 1 - t <= 3 x^2. */
        double x1 = fmin(1.0, (e1 - 2.0) / fade);
        double fade_part = 1.5 * MARSCHNER_PI * x1 * x1 * x1 * fmin(e1, 2.0 + fade) / fade;
        if (e1 > 2.0 + fade) {
            double e = fmax(lo, 2.0 + fade);
            fade_part = fmax(fade_part, MARSCHNER_PI * e / (6.0 * (e - 2.0)));
        }
        if (a1_lo > 0.0) {
            double one_minus_t = smoothstep01((e1 - 2.0) / fade);
            fade_part = fmin(fade_part, one_minus_t * one_minus_t / a1_lo);
        }
        double b = a1_hi + 3.0 * a3_hi * MARSCHNER_HALF_PI * MARSCHNER_HALF_PI;
        double q_part = a3_lo > 0.0 ? sqrt(b / (6.0 * a3_lo)) / w : HUGE_VAL;
        double per_path = fade_part + q_part;
        if (a1_lo > 0.0) per_path = fmin(per_path, 0.5 / a1_lo);
        bound = fmax(bound, per_path);
    }
    return bound;
}

/* eta*_1 = 2(eta - 1)a^2 - eta + 2 and eta*_2 = 2(eta - 1)/a^2 - eta + 2. */
static double eta_star(double eta, double a2) { return 2.0 * (eta - 1.0) * a2 - eta + 2.0; }

typedef struct lobe_ranges {
    double alpha_lo[3], alpha_hi[3], beta_lo[3], beta_hi[3];
} lobe_ranges;

static void tied_ranges(const marschner_scene_t *s, lobe_ranges *l)
{
    static const double alpha_factor[3] = {1.0, -0.5, -1.5}, beta_factor[3] = {1.0, 0.5, 2.0};
    for (int p = 0; p < 3; ++p) {
        double a = alpha_factor[p] * s->alpha_r.min, b = alpha_factor[p] * s->alpha_r.max;
        l->alpha_lo[p] = fmin(a, b);
        l->alpha_hi[p] = fmax(a, b);
        l->beta_lo[p] = beta_factor[p] * s->beta_r.min;
        l->beta_hi[p] = beta_factor[p] * s->beta_r.max;
    }
}

/* Each bit's removed share (upper bound, per channel) and the kept R share
 * (lower bound) on one cell, both without the common 1/cos^2 theta_d. */
typedef struct cell_bounds {
    double lobe_up[3][3];  /* [lobe][channel] */
    double glint_up[3];    /* the added glint lobe alone */
    double ecc_up[3];      /* TRT with eta* against TRT with eta */
    double r_low;          /* M_R N_R from below */
    double floor_scale;    /* floor cos^2 theta_d from below */
} cell_bounds;

static void bound_cell(const marschner_scene_t *s, const lobe_ranges *l, double ti0, double ti1,
                       double tr0, double tr1, double phi0, double phi1, cell_bounds *b)
{
    int exact = s->azimuthal == MARSCHNER_AZIMUTHAL_EXACT;
    double h_lo = 0.5 * (ti0 + tr0), h_hi = 0.5 * (ti1 + tr1);
    double d_lo = 0.5 * (tr0 - ti1), d_hi = 0.5 * (tr1 - ti0); /* theta_d */
    double ad_lo = d_lo > 0.0 ? d_lo : (d_hi < 0.0 ? -d_hi : 0.0);
    double ad_hi = fmax(fabs(d_lo), fabs(d_hi));
    double m_max[3], m_min[3];
    for (int p = 0; p < 3; ++p)
        longitudinal_bounds(h_lo, h_hi, l->alpha_lo[p], l->alpha_hi[p], l->beta_lo[p],
                            l->beta_hi[p], &m_max[p], &m_min[p]);

    /* R: F cos(phi/2) / 4 with F <= 1 and F >= r_s^2 / 2 >= F0(eta) / 2, F0 the
     * normal-incidence Fresnel (r_s^2 rises with the angle). */
    double cos_half = cos(0.5 * phi1);
    double f0 = (s->eta.min - 1.0) / (s->eta.min + 1.0);
    f0 *= f0;
    b->r_low = m_min[0] * 0.5 * f0 * cos_half / 4.0;
    double cos_d = cos(fmin(ad_hi, MARSCHNER_HALF_PI));
    b->floor_scale = s->floor * cos_d * cos_d;

    /* The indices TRT sees: eta itself, or eta*(phi_h) between eta*_1 and eta*_2. */
    double a2 = s->eccentricity.min * s->eccentricity.min;
    int elliptical = s->eccentricity.min < 1.0;
    double trt_eta_lo = elliptical ? fmin(s->eta.min, eta_star(s->eta.min, a2)) : s->eta.min;
    double trt_eta_hi = elliptical ? fmax(s->eta.max, 2.0 * (s->eta.max - 1.0) / a2 - s->eta.max + 2.0)
                                   : s->eta.max;

    double tt_geom = tt_geometry(exact, eta_prime(s->eta.min, ad_lo));
    /* TT leaves only towards |phi| >= 2c, c = asin(1/eta') (h -> +-1 in both maps):
     * nearer the forward direction it has no path. */
    if (phi1 < 2.0 * asin(1.0 / eta_prime(s->eta.max, ad_hi))) tt_geom = 0.0;
    double w = s->glint_width.min;
    double glint_geom = s->glint_scale.max * s->glint_limit.max * 2.0 * MARSCHNER_INV_SQRT_TWO_PI / w;
    double trt_geom = exact ? HUGE_VAL
                            : trt_geometry(eta_prime(trt_eta_lo, ad_lo), eta_prime(trt_eta_hi, ad_hi),
                                           w, s->glint_fade.min);
    for (int c = 0; c < 3; ++c) {
        /* A chord absorbs exp(-2 sigma cos gamma_t / cos theta_t) and
         * cos gamma_t / cos theta_t >= sqrt(1 - 1/eta^2). */
        double sigma = s->sigma_a[c].min;
        double t_tt = exp(-2.0 * sigma * sqrt(1.0 - 1.0 / (s->eta.min * s->eta.min)));
        double t_trt = exp(-4.0 * sigma * sqrt(1.0 - 1.0 / (trt_eta_lo * trt_eta_lo)));
        b->lobe_up[0][c] = m_max[0] * 0.25 * cos(0.5 * phi0);
        b->lobe_up[1][c] = m_max[1] * (t_tt > 0.0 ? tt_geom * t_tt : 0.0);
        /* (1 - F)^2 F <= 4/27. */
        double trt_a = 4.0 / 27.0 * t_trt;
        b->glint_up[c] = m_max[2] * (trt_a > 0.0 ? trt_a * glint_geom : 0.0);
        b->lobe_up[2][c] = m_max[2] * (trt_a > 0.0 ? trt_a * (trt_geom + glint_geom) : 0.0);
        b->ecc_up[c] = elliptical ? b->lobe_up[2][c] : 0.0;
    }
}

/* ---- Choosing what to leave out ------------------------------------------ */

/* Modelled ns per evaluation of each part, from marschner-bench --features on
 * the reference machine (docs/plan.md): the base (angles, refraction), R, TT, TRT
 * (circular), the glint lobe and eta*(phi_h). [cubic, exact]. */
static const double cost_base[2] = {60.0, 60.0};
static const double cost_part[2][BITS] = {{20.0, 120.0, 110.0, 40.0, 40.0},
                                           {30.0, 330.0, 300.0, 60.0, 70.0}};

/* The modelled cost of a model computing `kept`; glints and eccentricity cost
 * only inside TRT, eccentricity only for an elliptical fiber. */
static double cost_of(uint32_t kept, int exact, int elliptical)
{
    double t = cost_base[exact];
    for (int b = 0; b < 3; ++b)
        if (kept & (1u << b)) t += cost_part[exact][b];
    if (kept & MARSCHNER_FEATURE_TRT) {
        if (kept & MARSCHNER_FEATURE_GLINTS) t += cost_part[exact][3];
        if ((kept & MARSCHNER_FEATURE_ECCENTRICITY) && elliptical) t += cost_part[exact][4];
    }
    return t;
}

/* The bound on |S_plan - S_full| / max(S_full, floor) on a cell when the bits of
 * `omitted` are left out. */
static double cell_ratio(const cell_bounds *b, uint32_t omitted)
{
    double low = omitted & MARSCHNER_FEATURE_R ? 0.0 : b->r_low;
    double denom = fmax(low, b->floor_scale);
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        double up = 0.0;
        for (int p = 0; p < 3; ++p)
            if (omitted & (1u << p)) up += b->lobe_up[p][c];
        if (!(omitted & MARSCHNER_FEATURE_TRT)) {
            /* TRT stays: without eta* it may move by all of itself (both are >= 0
             * and below the bound), without glints by the glint lobe. */
            if ((omitted & MARSCHNER_FEATURE_ECCENTRICITY) && b->ecc_up[c] > 0.0)
                up += b->ecc_up[c];
            else if (omitted & MARSCHNER_FEATURE_GLINTS)
                up += b->glint_up[c];
        }
        double r = up > 0.0 ? (denom > 0.0 ? up / denom : HUGE_VAL) : 0.0;
        worst = fmax(worst, r);
    }
    return worst;
}

static double cell_edge(marschner_range_t r, int k, int n)
{
    return k == n ? r.max : r.min + (r.max - r.min) * k / n;
}

marschner_result_t marschner_plan_create(const marschner_scene_t *scene, marschner_plan_t **out)
{
    if (!scene || !out) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t covered = struct_fields_covered(&scene_layout, scene->size);
    if (!covered) return MARSCHNER_ERROR_STRUCT_SIZE;
    marschner_scene_t s;
    marschner_scene_init(&s, sizeof s);
    memcpy(&s, scene, covered);
    s.size = sizeof s;
    marschner_result_t rc = scene_validate(&s);
    if (rc != MARSCHNER_SUCCESS) return rc;
    /* The bounds take an ellipse as the paper's eta* in TRT; exact mode traces the
     * ellipse itself (every lobe), which they do not bound. */
    if (s.azimuthal == MARSCHNER_AZIMUTHAL_EXACT && s.eccentricity.min < 1.0)
        return MARSCHNER_ERROR_UNSUPPORTED_OPTION;

    lobe_ranges l;
    tied_ranges(&s, &l);
    double bound[SUBSETS];
    for (int k = 0; k < SUBSETS; ++k) bound[k] = 0.0;
    int ni = s.theta_i.max > s.theta_i.min ? CELLS_THETA : 1;
    int nr = s.theta_r.max > s.theta_r.min ? CELLS_THETA : 1;
    int np = s.phi.max > s.phi.min ? CELLS_PHI : 1;
    for (int i = 0; i < ni; ++i)
        for (int r = 0; r < nr; ++r)
            for (int q = 0; q < np; ++q) {
                cell_bounds b;
                bound_cell(&s, &l, cell_edge(s.theta_i, i, ni), cell_edge(s.theta_i, i + 1, ni),
                           cell_edge(s.theta_r, r, nr), cell_edge(s.theta_r, r + 1, nr),
                           cell_edge(s.phi, q, np), cell_edge(s.phi, q + 1, np), &b);
                for (uint32_t k = 1; k < SUBSETS; ++k) bound[k] = fmax(bound[k], cell_ratio(&b, k));
            }

    marschner_plan_t *plan = malloc(sizeof *plan);
    if (!plan) return MARSCHNER_ERROR_OUT_OF_MEMORY;
    plan->scene = s;
    marschner_plan_info_t *info = &plan->info;
    memset(info, 0, sizeof *info);
    info->size = sizeof *info;
    int exact = s.azimuthal == MARSCHNER_AZIMUTHAL_EXACT;
    int elliptical = s.eccentricity.min < 1.0;
    /* The cheapest set within the tolerance; at equal cost the smaller bound. */
    uint32_t best = 0;
    double best_cost = cost_of(MARSCHNER_FEATURE_ALL, exact, elliptical);
    info->cost_full = best_cost;
    for (uint32_t k = 1; k < SUBSETS; ++k) {
        if (!(bound[k] <= s.tolerance)) continue;
        double cost = cost_of(MARSCHNER_FEATURE_ALL & ~k, exact, elliptical);
        if (cost < best_cost || (cost == best_cost && bound[k] < bound[best])) best = k, best_cost = cost;
    }
    uint32_t kept = MARSCHNER_FEATURE_ALL & ~best;
    /* Without TRT its glints and eta* compute nothing; a circular scene's eta*
     * is eta itself. */
    if (!(kept & MARSCHNER_FEATURE_TRT)) kept &= ~(uint32_t)(MARSCHNER_FEATURE_GLINTS | MARSCHNER_FEATURE_ECCENTRICITY);
    if (!elliptical) kept &= ~(uint32_t)MARSCHNER_FEATURE_ECCENTRICITY;
    info->features = kept;
    info->error_bound = bound[best];
    for (int b = 0; b < BITS; ++b) info->omit_bound[b] = bound[1u << b];
    info->cost_plan = best_cost;
    info->memory = 0;
    info->cells = (uint32_t)(ni * nr * np);
    *out = plan;
    return MARSCHNER_SUCCESS;
}

void marschner_plan_destroy(marschner_plan_t *plan) { free(plan); }

marschner_result_t marschner_plan_get_info(const marschner_plan_t *plan, marschner_plan_info_t *info)
{
    if (!plan || !info) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t size = info->size, covered = struct_fields_covered(&info_layout, size);
    if (!covered) return MARSCHNER_ERROR_STRUCT_SIZE;
    memcpy(info, &plan->info, covered);
    info->size = size;
    return MARSCHNER_SUCCESS;
}

static int within(double x, marschner_range_t r) { return x >= r.min && x <= r.max; }

marschner_result_t marschner_plan_model_create(const marschner_plan_t *plan,
                                               const marschner_params_t *params,
                                               marschner_model_t **model)
{
    if (!plan || !params || !model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    marschner_params_t p;
    marschner_result_t rc = params_complete(params, &p);
    if (rc != MARSCHNER_SUCCESS) return rc;
    rc = marschner_params_validate(&p);
    if (rc != MARSCHNER_SUCCESS) return rc;
    /* The bounds are the Gaussian M_p's, and know neither the conserving glint nor
     * the residual lobe. */
    if ((p.kind == MARSCHNER_KIND_MARSCHNER && p.longitudinal == MARSCHNER_LONGITUDINAL_DEON) ||
        p.glint_mode == MARSCHNER_GLINT_CONSERVE || (p.features & MARSCHNER_FEATURE_RESIDUAL))
        return MARSCHNER_ERROR_UNSUPPORTED_OPTION;
    const marschner_scene_t *s = &plan->scene;
    lobe_ranges l;
    tied_ranges(s, &l);
    int inside = p.kind == MARSCHNER_KIND_MARSCHNER && p.azimuthal == s->azimuthal &&
                 within(p.eta, s->eta) && within(p.eccentricity, s->eccentricity) &&
                 within(p.glint_scale, s->glint_scale) && within(p.glint_width, s->glint_width) &&
                 within(p.glint_fade, s->glint_fade) && within(p.glint_limit, s->glint_limit);
    for (int c = 0; c < 3; ++c) inside = inside && within(p.sigma_a[c], s->sigma_a[c]);
    for (int k = 0; k < 3; ++k) {
        marschner_range_t a = {l.alpha_lo[k], l.alpha_hi[k]}, b = {l.beta_lo[k], l.beta_hi[k]};
        inside = inside && within(p.alpha[k], a) && within(p.beta[k], b);
    }
    if (!inside) return MARSCHNER_ERROR_OUTSIDE_SCENE;
    /* A plan leaves out the glint lobe, not the suppression: the bare TRT lobe's
     * peaks are unbounded. So it keeps the GLINTS bit and sets k_G = 0. */
    uint32_t features = plan->info.features;
    if ((features & MARSCHNER_FEATURE_TRT) && !(features & MARSCHNER_FEATURE_GLINTS)) {
        features |= MARSCHNER_FEATURE_GLINTS;
        p.glint_scale = 0.0;
    }
    p.features &= features;
    return marschner_model_create(&p, model);
}

/* Tables of N_p (table.h): the interpolated N_p stays within the stated bound of
 * the full evaluation on a dense random sample, nodes reproduce it to float
 * rounding, lobes left out of a table are the model's own, and bad input gives a
 * result code and writes nothing. The reference is the model's full evaluation
 * (marschner_eval_angles_batch); N_p is recovered from each lobe's S by the
 * closed-form weight g(beta_p; theta_h - alpha_p) / cos^2 theta_d computed here
 * (d'Eon's lobe: 2 M_p / cos theta_r, M_p from reference.h). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "check.h"
#include "reference.h"
#include "rng.h"
#include <marschner/marschner.h>

#define PI 3.14159265358979323846
#define SAMPLES 40000
/* The documented bound on a dense sample, in units of the tolerance
 * (docs/tables-baked.md): the probes hold the tolerance, points between them
 * 2 times it. */
#define DENSE_FACTOR 2.0

static double weight(const marschner_params_t *p, int lobe, double ti, double tr)
{
    /* d'Eon's configuration, normalised at the eye: 2 M_p(theta_r - 2 alpha; theta_i) /
     * cos theta_i (docs/model.md, "Energy") */
    if (p->longitudinal == MARSCHNER_LONGITUDINAL_DEON)
        return (double)(2 * ref_deon(p->alpha[lobe], p->beta[lobe], tr, ti) / cosl(ti));
    double th = 0.5 * (ti + tr), td = 0.5 * (tr - ti), b = p->beta[lobe];
    double x = th - p->alpha[lobe];
    return exp(-x * x / (2.0 * b * b)) / (b * sqrt(2.0 * PI)) / (cos(td) * cos(td));
}

static double ti_[SAMPLES], pi_[SAMPLES], tr_[SAMPLES], pr_[SAMPLES];
static double full_rgb[3 * SAMPLES], full_lobes[9 * SAMPLES];
static double tab_rgb[3 * SAMPLES], tab_lobes[9 * SAMPLES];

/* Largest |N_tab - N| / max(N, floor N_max) per lobe over the sample. */
static void dense_errors(const marschner_params_t *p, marschner_model_t *model,
                         marschner_table_t *table, double floor, double out[3], rng *g)
{
    marschner_table_info_t info;
    info.size = sizeof info;
    marschner_table_get_info(table, &info);
    for (int k = 0; k < SAMPLES; ++k) {
        /* |theta_d| up to 80 deg, theta_h within 40 deg: where M_p is not all tail. */
        double th = rng_range(g, -0.7, 0.7), td = rng_range(g, -1.399, 1.399);
        ti_[k] = th - td;
        tr_[k] = th + td;
        if (fabs(ti_[k]) > 0.5 * PI || fabs(tr_[k]) > 0.5 * PI) { ti_[k] = -td; tr_[k] = td; }
        /* d'Eon's lobe refracts at theta_r, the table's axis then (table.h): keep
         * |theta_r| within the 80 degrees too. */
        if (p->longitudinal == MARSCHNER_LONGITUDINAL_DEON && fabs(tr_[k]) > 1.399) {
            ti_[k] = -td;
            tr_[k] = td;
        }
        pi_[k] = rng_range(g, -PI, PI);
        pr_[k] = rng_range(g, -PI, PI);
    }
    marschner_eval_angles_batch(model, SAMPLES, ti_, pi_, tr_, pr_, full_rgb, full_lobes);
    CHECK(marschner_table_eval_angles_batch(table, SAMPLES, ti_, pi_, tr_, pr_, tab_rgb,
                                            tab_lobes) == MARSCHNER_SUCCESS, "eval");
    for (int l = 0; l < 3; ++l) out[l] = 0.0;
    for (int k = 0; k < SAMPLES; ++k)
        for (int l = 0; l < 3; ++l) {
            double w = weight(p, l, ti_[k], tr_[k]);
            if (!(w > 1e-200)) continue; /* M_p underflows: N_p is not recoverable */
            for (int c = 0; c < 3; ++c) {
                double nf = full_lobes[9 * k + 3 * l + c] / w;
                double nt = tab_lobes[9 * k + 3 * l + c] / w;
                double e = fabs(nt - nf) / fmax(nf, fmax(floor * info.node_max[l], DBL_MIN));
                if (e > out[l]) out[l] = e;
            }
        }
}

static void check_fiber(const char *name, marschner_params_t *p, double tol, double floor,
                        rng *g)
{
    marschner_model_t *model;
    CHECK(marschner_model_create(p, &model) == MARSCHNER_SUCCESS, "%s: model", name);
    marschner_table_desc_t desc;
    MARSCHNER_TABLE_DESC_INIT(&desc);
    desc.tolerance = tol;
    desc.floor = floor;
    desc.theta_d_max = 1.4; /* the sample's range: 80 degrees */
    marschner_table_t *table = NULL;
    marschner_result_t rc = marschner_table_create(model, &desc, &table);
    CHECK(rc == MARSCHNER_SUCCESS, "%s: table: %s", name, marschner_result_message(rc));
    if (rc != MARSCHNER_SUCCESS) { marschner_model_destroy(model); return; }
    marschner_table_info_t info;
    info.size = sizeof info;
    marschner_table_get_info(table, &info);
    double e[3];
    dense_errors(p, model, table, floor, e, g);
    printf("%s: tol %.0e floor %.0e: R %ux%u TT %ux%u TRT %ux%u nodes, %zu bytes; probe "
           "error R %.2e TT %.2e TRT %.2e; dense/tol R %.2f TT %.2f TRT %.2f\n",
           name, tol, floor, info.theta_d_count[0], info.phi_count[0], info.theta_d_count[1],
           info.phi_count[1], info.theta_d_count[2], info.phi_count[2], info.memory,
           info.probe_error[0], info.probe_error[1], info.probe_error[2], e[0] / tol,
           e[1] / tol, e[2] / tol);
    for (int l = 0; l < 3; ++l) {
        CHECK(info.probe_error[l] <= tol, "%s: lobe %d probe %g", name, l, info.probe_error[l]);
        CHECK(e[l] <= DENSE_FACTOR * tol, "%s: lobe %d dense %g > %g", name, l, e[l],
              DENSE_FACTOR * tol);
    }
    marschner_table_destroy(table);
    marschner_model_destroy(model);
}

/* A node's value is N_p at that node: S at theta_i = -theta_d, theta_r = theta_d
 * (theta_h = 0) and phi equal to the node's, divided by the weight, to float
 * rounding; and a lobe left out of the table is bit-identical to the model's. */
static void check_nodes_and_exact_lobes(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *model;
    marschner_model_create(&p, &model);
    marschner_table_desc_t desc;
    MARSCHNER_TABLE_DESC_INIT(&desc);
    desc.lobes = MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT;
    desc.theta_d_count = 7;
    desc.phi_count = 13;
    desc.theta_d_min = 0.1;
    desc.theta_d_max = 1.3;
    marschner_table_t *table;
    CHECK(marschner_table_create(model, &desc, &table) == MARSCHNER_SUCCESS, "fixed grid");
    static float plane[7 * 13 * 3];
    CHECK(marschner_table_get(table, MARSCHNER_LOBE_TT, plane, 7 * 13 * 3) == MARSCHNER_SUCCESS, "get TT");
    double worst = 0.0;
    for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 13; ++j) {
            double td = 0.1 + 1.2 * i / 6.0, phi = PI * j / 12.0;
            double ti = -td, tr = td, zero = 0.0, rgb[3], lobes[9];
            marschner_eval_angles(model, ti, zero, tr, phi, rgb, lobes);
            double w = weight(&p, MARSCHNER_LOBE_TT, ti, tr);
            for (int c = 0; c < 3; ++c) {
                double n = lobes[3 * MARSCHNER_LOBE_TT + c] / w;
                double e = fabs(plane[(i * 13 + j) * 3 + c] - n) / fmax(n, 1e-30);
                if (n > 1e-6 && e > worst) worst = e;
            }
            double trgb[3], tlobes[9];
            marschner_table_eval_angles_batch(table, 1, &ti, &zero, &tr, &phi, trgb, tlobes);
            /* The model's own formula; the eval call may run a vector kernel, which is
             * within 2e-13 of it times the exponent's size (docs/simd.md). */
            for (int c = 0; c < 3; ++c) {
                double want = lobes[3 * MARSCHNER_LOBE_R + c], got = tlobes[3 * MARSCHNER_LOBE_R + c];
                double cond = want > 0.0 && want < 1.0 ? 1.0 - log(want) : 1.0;
                CHECK(fabs(got - want) <= 2e-13 * cond * fabs(want),
                      "R not tabulated is the model's own at node %d %d", i, j);
            }
        }
    /* 1e-12 of the weight's own rounding beside float's 6e-8. */
    CHECK(worst < 1.2e-7, "node values are N_TT to float rounding: %g", worst);
    /* Row 0 of the R plane does not exist. */
    CHECK(marschner_table_get(table, MARSCHNER_LOBE_R, plane, 7 * 13 * 3) ==
              MARSCHNER_ERROR_INVALID_TABLE, "R is not in the table");
    marschner_table_destroy(table);
    marschner_model_destroy(model);
}

static void check_bad_input(void)
{
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    marschner_model_t *model;
    marschner_model_create(&p, &model);
    marschner_table_desc_t good;
    MARSCHNER_TABLE_DESC_INIT(&good);
    good.theta_d_count = 5;
    good.phi_count = 9;
    marschner_table_t *table = (marschner_table_t *)&good; /* a sentinel: must stay */
    marschner_table_t *sentinel = table;

    CHECK(marschner_table_desc_init(NULL, sizeof good) == MARSCHNER_ERROR_NULL_ARGUMENT, "desc init NULL");
    CHECK(marschner_table_desc_init(&good, 8) == MARSCHNER_ERROR_STRUCT_SIZE, "desc init size");
    CHECK(marschner_table_create(NULL, &good, &table) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL model");
    CHECK(marschner_table_create(model, NULL, &table) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL desc");
    CHECK(marschner_table_create(model, &good, NULL) == MARSCHNER_ERROR_NULL_ARGUMENT, "NULL out");

    struct bad { const char *what; marschner_table_desc_t d; int expect; } cases[16];
    int n = 0;
    const double nan = NAN, inf = INFINITY;
#define BAD(label, field, value, code) \
    do { cases[n].what = label; cases[n].d = good; cases[n].d.field = value; cases[n].expect = code; ++n; } while (0)
    BAD("size", size, sizeof good - 8, MARSCHNER_ERROR_STRUCT_SIZE);
    BAD("theta count 1", theta_d_count, 1, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("phi count 0 alone", phi_count, 0, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("phi count huge", phi_count, 70000, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("NaN min", theta_d_min, nan, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("inf max", theta_d_max, inf, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("negative min", theta_d_min, -0.1, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("max past pi/2", theta_d_max, 1.6, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("empty range", theta_d_max, 0.0, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("tolerance 0", tolerance, 0.0, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("tolerance NaN", tolerance, nan, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("floor 1", floor, 1.0, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("floor NaN", floor, nan, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("no lobes", lobes, 0, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("glint bit", lobes, MARSCHNER_FEATURE_GLINTS, MARSCHNER_ERROR_INVALID_TABLE);
    BAD("max_count 1", max_count, 1, MARSCHNER_ERROR_INVALID_TABLE);
#undef BAD
    for (int k = 0; k < n; ++k) {
        marschner_result_t rc = marschner_table_create(model, &cases[k].d, &table);
        CHECK(rc == cases[k].expect, "%s: got %s", cases[k].what, marschner_result_name(rc));
        CHECK(table == sentinel, "%s: output untouched", cases[k].what);
    }

    /* A lobe off in the model; an elliptical and a Kajiya-Kay model. */
    marschner_params_t q = p;
    q.features = MARSCHNER_FEATURE_R | MARSCHNER_FEATURE_TRT | MARSCHNER_FEATURE_GLINTS;
    marschner_model_t *other;
    marschner_model_create(&q, &other);
    CHECK(marschner_table_create(other, &good, &table) == MARSCHNER_ERROR_INVALID_TABLE, "TT off in the model");
    marschner_model_destroy(other);
    q = p;
    q.eccentricity = 0.9;
    marschner_model_create(&q, &other);
    CHECK(marschner_table_create(other, &good, &table) == MARSCHNER_ERROR_TABLE_UNSUPPORTED, "elliptical");
    marschner_model_destroy(other);
    q.features = MARSCHNER_FEATURE_ALL & ~(uint32_t)MARSCHNER_FEATURE_ECCENTRICITY;
    marschner_model_create(&q, &other);
    marschner_table_t *circ = NULL;
    CHECK(marschner_table_create(other, &good, &circ) == MARSCHNER_SUCCESS, "eccentricity off is circular");
    marschner_table_destroy(circ);
    marschner_model_destroy(other);
    q = p;
    q.kind = MARSCHNER_KIND_KAJIYA_KAY;
    marschner_model_create(&q, &other);
    CHECK(marschner_table_create(other, &good, &table) == MARSCHNER_ERROR_TABLE_UNSUPPORTED, "Kajiya-Kay");
    marschner_model_destroy(other);
    q = p;
    q.features = MARSCHNER_FEATURE_ALL_1_3; /* the residual has no column in a table */
    marschner_model_create(&q, &other);
    marschner_table_t *res_table = NULL;
    CHECK(marschner_table_create(other, &good, &res_table) == MARSCHNER_ERROR_TABLE_UNSUPPORTED &&
              res_table == NULL,
          "residual");
    marschner_model_destroy(other);
    /* A tolerance no grid within max_count reaches. */
    marschner_table_desc_t tight;
    MARSCHNER_TABLE_DESC_INIT(&tight);
    tight.tolerance = 1e-9;
    tight.max_count = 40;
    CHECK(marschner_table_create(model, &tight, &table) == MARSCHNER_ERROR_TABLE_TOLERANCE, "unreachable tolerance");
    CHECK(table == sentinel, "tolerance: output untouched");

    /* The eval and get calls. */
    good.theta_d_min = 0.2;
    good.theta_d_max = 0.6;
    CHECK(marschner_table_create(model, &good, &table) == MARSCHNER_SUCCESS, "small table");
    double ti[2] = {-0.3, 0.1}, tr[2] = {0.3, 0.2}, ph[2] = {0.0, 1.0};
    double rgb[6] = {7, 7, 7, 7, 7, 7}, lobes[18];
    for (int k = 0; k < 18; ++k) lobes[k] = 7.0;
    CHECK(marschner_table_eval_angles_batch(NULL, 2, ti, ph, tr, ph, rgb, lobes) == MARSCHNER_ERROR_NULL_ARGUMENT, "eval NULL table");
    CHECK(marschner_table_eval_angles_batch(table, 2, ti, ph, NULL, ph, rgb, lobes) == MARSCHNER_ERROR_NULL_ARGUMENT, "eval NULL theta_r");
    CHECK(marschner_table_eval_angles_batch(table, 0, NULL, NULL, NULL, NULL, NULL, NULL) == MARSCHNER_SUCCESS, "n = 0");
    /* Item 1 has |theta_d| = 0.05 < 0.2. */
    CHECK(marschner_table_eval_angles_batch(table, 2, ti, ph, tr, ph, rgb, lobes) == MARSCHNER_ERROR_OUTSIDE_TABLE, "outside the range");
    double tr_nan[2] = {0.3, NAN};
    CHECK(marschner_table_eval_angles_batch(table, 2, ti, ph, tr_nan, ph, rgb, lobes) == MARSCHNER_ERROR_INVALID_ANGLE, "NaN angle");
    double ph_inf[2] = {0.0, INFINITY};
    CHECK(marschner_table_eval_angles_batch(table, 2, ti, ph_inf, tr, ph, rgb, lobes) == MARSCHNER_ERROR_INVALID_ANGLE, "inf phi");
    int untouched = 1;
    for (int k = 0; k < 6; ++k) untouched &= rgb[k] == 7.0;
    for (int k = 0; k < 18; ++k) untouched &= lobes[k] == 7.0;
    CHECK(untouched, "failed evals write nothing");
    float small[5 * 9];
    small[0] = 7.0f;
    CHECK(marschner_table_get(table, MARSCHNER_LOBE_TT, small, 5 * 9) == MARSCHNER_ERROR_INVALID_TABLE, "get: buffer too small");
    CHECK(marschner_table_get(table, 3, small, 5 * 9) == MARSCHNER_ERROR_INVALID_TABLE, "get: no lobe 3");
    CHECK(marschner_table_get(table, MARSCHNER_LOBE_TT, NULL, 5 * 9 * 3) == MARSCHNER_ERROR_NULL_ARGUMENT, "get: NULL");
    CHECK(small[0] == 7.0f, "failed gets write nothing");
    CHECK(marschner_table_get(table, MARSCHNER_LOBE_R, small, 5 * 9) == MARSCHNER_SUCCESS, "get R: one channel");
    marschner_table_info_t info;
    info.size = 3;
    CHECK(marschner_table_get_info(table, &info) == MARSCHNER_ERROR_STRUCT_SIZE, "info size");
    CHECK(marschner_table_get_info(NULL, &info) == MARSCHNER_ERROR_NULL_ARGUMENT, "info NULL");
    marschner_table_destroy(table);
    marschner_table_destroy(NULL);
    marschner_model_destroy(model);
}

int main(void)
{
    rng g = {20261214u};
    marschner_params_t p;
    MARSCHNER_PARAMS_INIT(&p);
    check_fiber("default fiber", &p, 1e-2, 1e-2, &g);
    check_fiber("default fiber", &p, 1e-3, 1e-2, &g);
    marschner_params_t blond = p;
    blond.sigma_a[0] = 0.1; blond.sigma_a[1] = 0.15; blond.sigma_a[2] = 0.25;
    blond.glint_scale = 2.0;
    blond.glint_width = 10.0 * PI / 180.0;
    check_fiber("blond, narrow glints", &blond, 1e-2, 1e-2, &g);
    marschner_params_t exact = p;
    exact.azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
    check_fiber("exact Snell", &exact, 1e-2, 1e-2, &g);
    marschner_params_t deon = p;
    deon.longitudinal = MARSCHNER_LONGITUDINAL_DEON;
    check_fiber("d'Eon's M_p", &deon, 1e-2, 1e-2, &g);
    marschner_params_t conserve = p; /* 1.3: the conserving glint, through azimuthal_trt */
    conserve.glint_mode = MARSCHNER_GLINT_CONSERVE;
    check_fiber("conserving glint", &conserve, 1e-2, 1e-2, &g);
    check_nodes_and_exact_lobes();
    check_bad_input();
    return check_finish("test_table");
}

/* Tables of N_p over (|theta_d|, |phi|) for a circular fiber, their resolution
 * chosen from a tolerance, and S with N_p interpolated from them (table.h,
 * docs/tables-baked.md); table_item is the reference of the eval call's vector
 * path (simd/table_kernel.c). */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "marschner/table.h"
#include "angles.h"
#include "azimuthal.h"
#include "eval_internal.h"
#include "model_internal.h"
#include "numeric.h"
#include "simd/kernels.h"
#include "simd/table_kernel.h"
#include "struct_size.h"

/* Sanity limits of a grid: per axis, and nodes in all (7 floats each at most). */
#define TABLE_AXIS_LIMIT 65537u
#define TABLE_NODE_LIMIT (1u << 24)
/* The grid a chosen resolution starts from. */
#define TABLE_START_THETA 9u
#define TABLE_START_PHI 33u

static const int lobe_channels[MARSCHNER_LOBE_COUNT] = {1, 3, 3}; /* N_R is colourless */
static const uint32_t lobe_bit[MARSCHNER_LOBE_COUNT] = {
    MARSCHNER_FEATURE_R, MARSCHNER_FEATURE_TT, MARSCHNER_FEATURE_TRT};

struct marschner_table {
    marschner_model_t model;     /* a copy: the table outlives nothing */
    marschner_table_info_t info; /* at this library's size */
    double theta_scale[MARSCHNER_LOBE_COUNT]; /* (theta_d_count - 1) / (max - min) */
    double phi_scale[MARSCHNER_LOBE_COUNT];   /* (phi_count - 1) / pi */
    int tabulated[MARSCHNER_LOBE_COUNT];
    float *plane[MARSCHNER_LOBE_COUNT]; /* [(i * phi_count + j) * channels + c] */
    const table_kernel *kernel; /* the vector path, NULL: table_item's loop */
    const char *isa;
    table_layout layout;        /* what the kernel reads */
};

/* params.h's size rule; sizeof is the documented size, padding included. */
typedef char desc_size_is_documented[sizeof(marschner_table_desc_t) == MARSCHNER_TABLE_DESC_SIZE_1_4 ? 1 : -1];
typedef char info_size_is_documented[sizeof(marschner_table_info_t) == MARSCHNER_TABLE_INFO_SIZE_1_2 ? 1 : -1];

#define DESC_END(field) FIELD_END(marschner_table_desc_t, field)
static const size_t desc_field_ends[] = {
    DESC_END(lobes), DESC_END(theta_d_count), DESC_END(phi_count), DESC_END(theta_d_min),
    DESC_END(theta_d_max), DESC_END(tolerance), DESC_END(floor), DESC_END(max_count)};
static const struct_layout desc_layout = {
    MARSCHNER_TABLE_DESC_SIZE_1_2, sizeof(marschner_table_desc_t), desc_field_ends,
    sizeof desc_field_ends / sizeof desc_field_ends[0], 0, 0};

#define INFO_END(field) FIELD_END(marschner_table_info_t, field)
static const size_t info_field_ends[] = {
    INFO_END(lobes), INFO_END(theta_d_count), INFO_END(phi_count), INFO_END(theta_d_min),
    INFO_END(theta_d_max), INFO_END(memory), INFO_END(probe_error), INFO_END(node_max)};
static const struct_layout info_layout = {
    MARSCHNER_TABLE_INFO_SIZE_1_2, sizeof(marschner_table_info_t), info_field_ends,
    sizeof info_field_ends / sizeof info_field_ends[0], 0, 0};

marschner_result_t marschner_table_desc_init(marschner_table_desc_t *desc, size_t size)
{
    if (!desc) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t covered = struct_fields_covered(&desc_layout, size);
    if (!covered) return MARSCHNER_ERROR_STRUCT_SIZE;
    marschner_table_desc_t d;
    memset(&d, 0, sizeof d);
    d.size = size;
    d.lobes = MARSCHNER_FEATURE_R | MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT;
    d.theta_d_min = 0.0;
    d.theta_d_max = MARSCHNER_HALF_PI;
    d.tolerance = 1e-3;
    d.floor = 1e-2;
    d.max_count = 4097;
    memcpy(desc, &d, covered);
    return MARSCHNER_SUCCESS;
}

static int desc_ok(const marschner_table_desc_t *d)
{
    if (!(d->theta_d_min >= 0.0 && d->theta_d_min < d->theta_d_max &&
          d->theta_d_max <= MARSCHNER_HALF_PI))
        return 0; /* also refuses NaN */
    if (!(d->tolerance > 0.0 && isfinite(d->tolerance))) return 0;
    if (!(d->floor >= 0.0 && d->floor < 1.0)) return 0;
    if (d->max_count < 2 || d->max_count > TABLE_AXIS_LIMIT) return 0;
    uint32_t all = MARSCHNER_FEATURE_R | MARSCHNER_FEATURE_TT | MARSCHNER_FEATURE_TRT;
    if (d->lobes == 0 || (d->lobes & ~all)) return 0;
    int chosen = d->theta_d_count == 0 && d->phi_count == 0;
    if (!chosen) {
        if (d->theta_d_count < 2 || d->phi_count < 2) return 0;
        if (d->theta_d_count > TABLE_AXIS_LIMIT || d->phi_count > TABLE_AXIS_LIMIT) return 0;
        if ((uint64_t)d->theta_d_count * d->phi_count > TABLE_NODE_LIMIT) return 0;
    }
    return 1;
}

/* The exact N_p per channel of the model's lobe p at one refraction. */
static void exact_lobe(const marschner_model_t *m, const refraction *r, double theta, int p,
                       double phi, double gap, double out[3])
{
    if (p == MARSCHNER_LOBE_R) {
        out[0] = out[1] = out[2] = azimuthal_r(r, gap);
        return;
    }
    exit_map map;
    exit_map_init(&map, r, p, m->exact);
    if (p == MARSCHNER_LOBE_TT) {
        azimuthal_tt(&map, r, phi, m->sigma_a, out, NULL, NULL);
    } else {
        /* CONSERVE's removed power from the model's table at the refraction angle */
        double removed[6], *table = NULL;
        if (m->glint.on && m->glint.conserve && m->removed_table) {
            power_view view = power_table_view(m->removed_table);
            power_values v = power_table_eval(&view, theta, cos(theta), 0);
            for (int c = 0; c < 3; ++c) removed[c] = v.p[c], removed[3 + c] = v.d[c];
            table = removed;
        }
        azimuthal_trt(&map, r, phi, m->sigma_a, &m->glint, table, out, NULL, NULL);
    }
}

static void refraction_at(const marschner_model_t *m, double abs_theta_d, refraction *r)
{
    refraction_init(r, m->params.eta, m->params.eta - 1.0, sin(abs_theta_d), cos(abs_theta_d));
}

/* The k-th of `count` evenly spaced points of [lo, hi], exact at both ends. */
static double axis_point(double lo, double hi, double k, uint32_t count)
{
    double t = k / (double)(count - 1);
    return t < 0.5 ? lo + (hi - lo) * t : hi - (hi - lo) * (1.0 - t);
}

/* Bilinear interpolation of the plane at fractional node (u, v), channel c. */
static double interpolate(const float *plane, uint32_t phi_count, int channels, double u,
                          double v, uint32_t theta_count, int c)
{
    uint32_t i = (uint32_t)u, j = (uint32_t)v;
    if (i > theta_count - 2) i = theta_count - 2;
    if (j > phi_count - 2) j = phi_count - 2;
    /* Clamped: a fraction past the last node (the range's end in rounding) would
     * extrapolate, and a tiny negative N times 1/cos^2 theta_d near 90 deg is a
     * large negative S. */
    double fu = clamp01(u - (double)i), fv = clamp01(v - (double)j);
    const float *a = plane + ((size_t)i * phi_count + j) * (size_t)channels + c;
    const float *b = a + (size_t)phi_count * (size_t)channels;
    double top = (double)a[0] + fv * ((double)a[channels] - (double)a[0]);
    double bottom = (double)b[0] + fv * ((double)b[channels] - (double)b[0]);
    return top + fu * (bottom - top);
}

static void free_planes(marschner_table_t *t)
{
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
        free(t->plane[p]);
        t->plane[p] = NULL;
    }
}

/* The values of lobe p at a grid's nodes and probes: the grid refined along both
 * axes, (2 nt - 1) x (2 np - 1) nodes of `channels` floats, row stride `phi_count`,
 * whose even indices are the grid's nodes and the others its probes. A refinement
 * (refined) keeps the old nodes and makes probes the new nodes, at the same
 * (theta, phi) to the bit (axis_point: k / (count - 1) is the probe's (k / 2) /
 * ((count - 1) / 2), the same quotient), so the next plane is copied from here. */
typedef struct probe_grid {
    float *values;         /* NULL: none kept, the next plane is evaluated */
    uint32_t phi_count;    /* 2 np - 1 */
    int theta_step, phi_step; /* 1 along a split axis, 2 along the other: the next
                                 plane's node (i, j) is this grid's (i * theta_step,
                                 j * phi_step) */
} probe_grid;

/* Fills lobe p's plane at the info's counts and range, from the probes of the grid
 * before it where they were kept; 0 when out of memory. */
static int build_plane(marschner_table_t *t, int p, const probe_grid *from)
{
    const marschner_table_info_t *in = &t->info;
    uint32_t nt = in->theta_d_count[p], np = in->phi_count[p];
    int channels = lobe_channels[p];
    free(t->plane[p]);
    /* Padded by a float, zero: the vector path reads a node's channels 4 at a time. */
    size_t values = (size_t)nt * np * (size_t)channels;
    t->plane[p] = malloc((values + 1) * sizeof(float));
    if (!t->plane[p]) return 0;
    t->plane[p][values] = 0.0f;
    for (uint32_t i = 0; i < nt; ++i) {
        float *row = t->plane[p] + (size_t)i * np * (size_t)channels;
        if (from && from->values) {
            const float *src = from->values + (size_t)i * (size_t)from->theta_step *
                                                  from->phi_count * (size_t)channels;
            for (uint32_t j = 0; j < np; ++j)
                for (int c = 0; c < channels; ++c)
                    row[(size_t)j * channels + c] = src[(size_t)j * from->phi_step * channels + c];
            continue;
        }
        refraction r;
        double theta = axis_point(in->theta_d_min, in->theta_d_max, i, nt);
        refraction_at(&t->model, theta, &r);
        for (uint32_t j = 0; j < np; ++j) {
            double n[3];
            exact_lobe(&t->model, &r, theta, p, axis_point(0.0, MARSCHNER_PI, j, np),
                       axis_point(MARSCHNER_PI, 0.0, j, np), n);
            for (int c = 0; c < channels; ++c) row[(size_t)j * channels + c] = (float)n[c];
        }
    }
    t->theta_scale[p] = (double)(nt - 1) / (in->theta_d_max - in->theta_d_min);
    t->phi_scale[p] = (double)(np - 1) / MARSCHNER_PI;
    return 1;
}

/* The probe errors of lobe p's grid: the largest relative error over channels at
 * the middles of the cells' edges along theta_d (err[0]) and along phi (err[1]),
 * and at the cells' centres (err[2]); their maximum into the info. The nodes and
 * probes go to keep->values where that is not NULL. */
static void probe_errors(marschner_table_t *t, int p, double floor, double err[3],
                         probe_grid *keep)
{
    marschner_table_info_t *in = &t->info;
    uint32_t nt = in->theta_d_count[p], np = in->phi_count[p];
    int channels = lobe_channels[p];
    size_t values = (size_t)nt * np * (size_t)channels;
    in->node_max[p] = 0.0;
    for (size_t k = 0; k < values; ++k) in->node_max[p] = fmax(in->node_max[p], (double)t->plane[p][k]);
    double scale = floor * in->node_max[p];
    if (!(scale > 0.0)) scale = DBL_MIN; /* floor 0 or an all-zero lobe: relative */
    err[0] = err[1] = err[2] = 0.0;
    /* Half-steps: u = i + 1/2 with v on a node (kind 0), v = j + 1/2 with u on a node
     * (kind 1), both halves (kind 2). */
    float *kept = keep->values;
    for (uint32_t i2 = 0; i2 <= 2 * (nt - 1); ++i2) {
        double u = 0.5 * i2;
        refraction r;
        double theta = axis_point(in->theta_d_min, in->theta_d_max, u, nt);
        refraction_at(&t->model, theta, &r);
        for (uint32_t j2 = 0; j2 <= 2 * (np - 1); ++j2) {
            int odd_u = i2 & 1, odd_v = j2 & 1;
            float *dst =
                kept ? kept + ((size_t)i2 * keep->phi_count + j2) * (size_t)channels : NULL;
            if (!odd_u && !odd_v) {
                if (dst) {
                    const float *node = t->plane[p] +
                                        ((size_t)(i2 / 2) * np + j2 / 2) * (size_t)channels;
                    for (int c = 0; c < channels; ++c) dst[c] = node[c];
                }
                continue;
            }
            int kind = odd_u && odd_v ? 2 : (odd_u ? 0 : 1);
            double v = 0.5 * j2, n[3];
            exact_lobe(&t->model, &r, theta, p, axis_point(0.0, MARSCHNER_PI, v, np),
                       axis_point(MARSCHNER_PI, 0.0, v, np), n);
            for (int c = 0; c < channels; ++c) {
                double got = interpolate(t->plane[p], np, channels, u, v, nt, c);
                err[kind] = fmax(err[kind], fabs(got - n[c]) / fmax(n[c], scale));
                if (dst) dst[c] = (float)n[c];
            }
        }
    }
    in->probe_error[p] = fmax(err[0], fmax(err[1], err[2]));
}

/* 2 (count - 1) + 1: every cell split in two, so the old nodes stay nodes. */
static uint32_t refined(uint32_t count) { return 2u * (count - 1u) + 1u; }

/* Builds lobe p's plane, refining a chosen grid until its probes hold the
 * tolerance; a refined plane's nodes are the nodes and probes of the grid before it. */
static marschner_result_t build_lobe(marschner_table_t *t, int p, const marschner_table_desc_t *desc)
{
    marschner_table_info_t *in = &t->info;
    int chosen = desc->theta_d_count == 0;
    uint32_t nt = chosen ? TABLE_START_THETA : desc->theta_d_count;
    uint32_t np = chosen ? TABLE_START_PHI : desc->phi_count;
    if (chosen) { /* a max_count below the start grid starts at max_count */
        if (nt > desc->max_count) nt = desc->max_count;
        if (np > desc->max_count) np = desc->max_count;
    }
    probe_grid probes = {NULL, 0, 1, 1};
    marschner_result_t rc;
    for (;;) {
        in->theta_d_count[p] = nt;
        in->phi_count[p] = np;
        int built = build_plane(t, p, &probes);
        free(probes.values);
        probes.values = NULL;
        if (!built) return MARSCHNER_ERROR_OUT_OF_MEMORY;
        /* Kept where a refinement may follow and the probe grid is within the node
         * limit (a next plane is smaller), so that a build holds at most the plane and
         * 4 times its nodes at once; out of memory, the next plane is evaluated. */
        probes.phi_count = 2 * np - 1;
        uint64_t probe_nodes = (uint64_t)(2 * nt - 1) * probes.phi_count;
        if (chosen && probe_nodes <= TABLE_NODE_LIMIT)
            probes.values = malloc((size_t)probe_nodes * (size_t)lobe_channels[p] * sizeof(float));
        double err[3], tol = desc->tolerance;
        probe_errors(t, p, desc->floor, err, &probes);
        if (!chosen || (err[0] <= tol && err[1] <= tol && err[2] <= tol)) {
            rc = MARSCHNER_SUCCESS;
            break;
        }
        /* Bilinear error is about the sum of the two axes' errors, each falling 4 times
         * a split: split each axis whose own error passes half the tolerance, or, when
         * only the centres fail, the worse axis. */
        int split_theta = err[0] > 0.5 * tol, split_phi = err[1] > 0.5 * tol;
        if (!split_theta && !split_phi) {
            if (err[0] >= err[1]) split_theta = 1;
            else split_phi = 1;
        }
        probes.theta_step = split_theta ? 1 : 2;
        probes.phi_step = split_phi ? 1 : 2;
        if (split_theta) nt = refined(nt);
        if (split_phi) np = refined(np);
        if (nt > desc->max_count || np > desc->max_count || (uint64_t)nt * np > TABLE_NODE_LIMIT) {
            rc = MARSCHNER_ERROR_TABLE_TOLERANCE;
            break;
        }
    }
    free(probes.values);
    return rc;
}

/* The vector path when every lobe the model computes is tabulated and M_p is the
 * Gaussian (table_kernel.h), on the ISA simd_kernels_for_cpu allows. */
static void choose_kernel(marschner_table_t *t)
{
    const marschner_model_t *m = &t->model;
    t->kernel = NULL;
    t->isa = "scalar";
    int fits = m->params.longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) fits &= !m->lobe_on[p] || t->tabulated[p];
    const simd_kernels *k = simd_kernels_for_cpu();
    if (!fits || !k) return;
    table_layout *ly = &t->layout;
    ly->theta_d_min = t->info.theta_d_min;
    ly->theta_d_max = t->info.theta_d_max;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
        table_lobe_layout *lo = &ly->lobe[p];
        int on = m->lobe_on[p];
        uint32_t nt = on ? t->info.theta_d_count[p] : 2, np = on ? t->info.phi_count[p] : 2;
        lo->plane = on ? t->plane[p] : NULL;
        lo->channels = lobe_channels[p];
        lo->theta_last_cell = (int32_t)nt - 2;
        lo->phi_last_cell = (int32_t)np - 2;
        lo->row = (int32_t)np * lobe_channels[p];
        lo->theta_scale = on ? t->theta_scale[p] : 0.0;
        lo->phi_scale = on ? t->phi_scale[p] : 0.0;
        lo->alpha = m->lobe[p].alpha;
        lo->norm = m->lobe[p].norm;
        lo->neg_half_inv_var = m->lobe[p].neg_half_inv_var;
    }
    t->kernel = k->table;
    t->isa = k->isa;
}

const char *table_isa(const marschner_table_t *table) { return table->isa; }

marschner_result_t marschner_table_create(const marschner_model_t *model,
                                          const marschner_table_desc_t *given,
                                          marschner_table_t **table)
{
    if (!model || !given || !table) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t covered = struct_fields_covered(&desc_layout, given->size);
    if (!covered) return MARSCHNER_ERROR_STRUCT_SIZE;
    /* The caller's fields over the defaults, at this library's size. */
    marschner_table_desc_t full;
    marschner_table_desc_init(&full, sizeof full);
    memcpy(&full, given, covered);
    full.size = sizeof full;
    const marschner_table_desc_t *desc = &full;
    if (!desc_ok(desc)) return MARSCHNER_ERROR_INVALID_TABLE;
    /* The residual lobe (uniform in phi, its own M) has no column in the table. */
    if (model->kajiya_kay || model->elliptical || model->residual)
        return MARSCHNER_ERROR_TABLE_UNSUPPORTED;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p)
        if ((desc->lobes & lobe_bit[p]) && !model->lobe_on[p]) return MARSCHNER_ERROR_INVALID_TABLE;

    marschner_table_t *t = calloc(1, sizeof *t);
    if (!t) return MARSCHNER_ERROR_OUT_OF_MEMORY;
    t->model = *model;
    if (!model_copy_tables(&t->model, model)) { /* the table outlives the model */
        free(t);
        return MARSCHNER_ERROR_OUT_OF_MEMORY;
    }
    marschner_table_info_t *in = &t->info;
    in->size = sizeof *in;
    in->lobes = desc->lobes;
    in->theta_d_min = desc->theta_d_min;
    in->theta_d_max = desc->theta_d_max;
    in->memory = 0;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
        t->tabulated[p] = (desc->lobes & lobe_bit[p]) != 0;
        if (!t->tabulated[p]) continue;
        marschner_result_t rc = build_lobe(t, p, desc);
        if (rc != MARSCHNER_SUCCESS) {
            marschner_table_destroy(t);
            return rc;
        }
        in->memory += (size_t)in->theta_d_count[p] * in->phi_count[p] *
                      (size_t)lobe_channels[p] * sizeof(float);
    }
    choose_kernel(t);
    *table = t;
    return MARSCHNER_SUCCESS;
}

void marschner_table_destroy(marschner_table_t *table)
{
    if (!table) return;
    free_planes(table);
    model_free_tables(&table->model);
    free(table);
}

marschner_result_t marschner_table_get_info(const marschner_table_t *table,
                                            marschner_table_info_t *info)
{
    if (!table || !info) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t size = info->size, covered = struct_fields_covered(&info_layout, size);
    if (!covered) return MARSCHNER_ERROR_STRUCT_SIZE;
    memcpy(info, &table->info, covered);
    info->size = size;
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_table_get(const marschner_table_t *table, int32_t lobe,
                                       float *out, size_t count)
{
    if (!table || !out) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (lobe < 0 || lobe >= MARSCHNER_LOBE_COUNT || !table->tabulated[lobe])
        return MARSCHNER_ERROR_INVALID_TABLE;
    size_t values = (size_t)table->info.theta_d_count[lobe] * table->info.phi_count[lobe] *
                    (size_t)lobe_channels[lobe];
    if (count < values) return MARSCHNER_ERROR_INVALID_TABLE;
    memcpy(out, table->plane[lobe], values * sizeof(float));
    return MARSCHNER_SUCCESS;
}

/* Where an item lies on the table's theta_d axis: |theta_d|, or |theta_r| with
 * d'Eon's lobe, whose N_p refracts at the eye (angles.h). */
static double table_axis_angle(const marschner_model_t *m, double theta_i, double theta_r)
{
    if (m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON) return fabs(theta_r);
    return fabs(0.5 * (theta_r - theta_i));
}

/* One item: the tabulated lobes interpolated, the others the model's own. */
static void table_item(const marschner_table_t *t, double theta_i, double phi_i,
                       double theta_r, double phi_r, double *rgb, double *lobes)
{
    const marschner_model_t *m = &t->model;
    azimuth az = relative_azimuth(reduce_angle(phi_i), reduce_angle(phi_r));
    double cos_td = cos_theta_d(theta_i, theta_r);
    int deon = m->params.longitudinal == MARSCHNER_LONGITUDINAL_DEON;
    /* The table's axis is the angle N_p refracts at (angles.h). */
    double abs_td = table_axis_angle(m, theta_i, theta_r), cos_n = deon ? cos(theta_r) : cos_td;
    if (deon) { /* the light-normalised form with the directions exchanged, as eval.c */
        double t_i = theta_i;
        theta_i = theta_r;
        theta_r = t_i;
    }
    longitudinal_geometry lg;
    longitudinal_geometry_init(&lg, deon, theta_i, theta_r, cos_td);
    double dt = abs_td - t->info.theta_d_min, abs_phi = fabs(az.phi);
    if (dt < 0.0) dt = 0.0; /* rounding at the range's ends */
    int exact_needed = 0;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p)
        exact_needed |= m->lobe_on[p] && !t->tabulated[p];
    refraction r;
    if (exact_needed) refraction_init(&r, m->params.eta, m->params.eta - 1.0, sin(abs_td), cos_n);

    rgb[0] = rgb[1] = rgb[2] = 0.0;
    if (lobes)
        for (int k = 0; k < 9; ++k) lobes[k] = 0.0;
    for (int p = 0; p < MARSCHNER_LOBE_COUNT; ++p) {
        if (!m->lobe_on[p]) continue;
        double n[3];
        if (t->tabulated[p]) {
            double u = dt * t->theta_scale[p], v = abs_phi * t->phi_scale[p];
            for (int c = 0; c < lobe_channels[p]; ++c)
                n[c] = interpolate(t->plane[p], t->info.phi_count[p], lobe_channels[p], u, v,
                                   t->info.theta_d_count[p], c);
            if (lobe_channels[p] == 1) n[1] = n[2] = n[0];
        } else {
            exact_lobe(m, &r, abs_td, p, az.phi, az.gap, n);
        }
        double mp = longitudinal_factor(&m->lobe[p], &lg);
        for (int c = 0; c < 3; ++c) {
            double s = mp * n[c];
            rgb[c] += s;
            if (lobes) lobes[3 * p + c] = s;
        }
    }
}

/* An item's error, or MARSCHNER_SUCCESS: its angles, then the table's range. */
static marschner_result_t table_item_check(const marschner_table_t *table, double theta_i,
                                           double phi_i, double theta_r, double phi_r)
{
    if (!eval_angles_ok(theta_i, phi_i, theta_r, phi_r)) return MARSCHNER_ERROR_INVALID_ANGLE;
    double abs_td = table_axis_angle(&table->model, theta_i, theta_r);
    if (abs_td < table->info.theta_d_min || abs_td > table->info.theta_d_max)
        return MARSCHNER_ERROR_OUTSIDE_TABLE;
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_table_check_angles_batch(const marschner_table_t *table, size_t n,
                                                      const double *theta_i,
                                                      const double *phi_i,
                                                      const double *theta_r,
                                                      const double *phi_r, size_t *bad_index)
{
    if (!bad_index) return MARSCHNER_ERROR_NULL_ARGUMENT;
    *bad_index = n;
    if (!table) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_i || !phi_i || !theta_r || !phi_r) return MARSCHNER_ERROR_NULL_ARGUMENT;
    size_t from = table->kernel ? table->kernel->check_from(&table->layout, n, theta_i, phi_i,
                                                            theta_r, phi_r)
                                : 0;
    for (size_t i = from; i < n; ++i) {
        marschner_result_t rc = table_item_check(table, theta_i[i], phi_i[i], theta_r[i], phi_r[i]);
        if (rc != MARSCHNER_SUCCESS) {
            *bad_index = i;
            return rc;
        }
    }
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_table_eval_angles_batch(const marschner_table_t *table, size_t n,
                                                     const double *theta_i, const double *phi_i,
                                                     const double *theta_r, const double *phi_r,
                                                     double *rgb, double *lobes)
{
    if (!table) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_i || !phi_i || !theta_r || !phi_r || !rgb) return MARSCHNER_ERROR_NULL_ARGUMENT;
    /* One checking pass over the inputs (both tests an item; the kernel's, in lanes,
     * says from which block the scalar one must look), then one evaluating pass:
     * nothing is written before every item is checked. */
    size_t from = table->kernel ? table->kernel->check_from(&table->layout, n, theta_i, phi_i,
                                                            theta_r, phi_r)
                                : 0;
    for (size_t i = from; i < n; ++i) {
        marschner_result_t rc = table_item_check(table, theta_i[i], phi_i[i], theta_r[i], phi_r[i]);
        if (rc != MARSCHNER_SUCCESS) return rc;
    }
    if (table->kernel) {
        table->kernel->eval(&table->layout, n, theta_i, phi_i, theta_r, phi_r, rgb, lobes);
        return MARSCHNER_SUCCESS;
    }
    for (size_t i = 0; i < n; ++i)
        table_item(table, theta_i[i], phi_i[i], theta_r[i], phi_r[i], rgb + 3 * i,
                   lobes ? lobes + 9 * i : NULL);
    return MARSCHNER_SUCCESS;
}

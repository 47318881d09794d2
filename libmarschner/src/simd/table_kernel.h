/* The vector path of a table's evaluation (table.c): what a table hands its kernel,
 * and the kernel's two calls. The kernel takes tables whose every lobe the model
 * computes is tabulated, with the paper's Gaussian M_p; table.c keeps its scalar
 * table_item for the others and as the reference. Internal. */
#ifndef MARSCHNER_SIMD_TABLE_KERNEL_H
#define MARSCHNER_SIMD_TABLE_KERNEL_H

#include <stddef.h>
#include <stdint.h>

#include "marschner/table.h"

/* One lobe's plane, [(i * phi_count + j) * channels + c], and its M_p. */
typedef struct table_lobe_layout {
    const float *plane;      /* NULL where the model does not compute the lobe */
    int32_t channels;        /* 1 (R) or 3 */
    int32_t theta_last_cell; /* theta_d_count - 2: the last cell's first node */
    int32_t phi_last_cell;   /* phi_count - 2 */
    int32_t row;             /* phi_count * channels: the next theta_d node */
    double theta_scale;      /* (theta_d_count - 1) / (theta_d_max - theta_d_min) */
    double phi_scale;        /* (phi_count - 1) / pi */
    double alpha, norm, neg_half_inv_var; /* the Gaussian M_p (longitudinal.h) */
} table_lobe_layout;

typedef struct table_layout {
    double theta_d_min, theta_d_max;
    table_lobe_layout lobe[3]; /* R, TT, TRT */
} table_layout;

typedef struct table_kernel {
    /* The index from which table.c's scalar check (table_item_check) must run to
     * find the first bad item: n when every item passes, else the start of the first
     * block that holds one. The same comparisons as the scalar check. */
    size_t (*check_from)(const table_layout *t, size_t n, const double *theta_i,
                         const double *phi_i, const double *theta_r, const double *phi_r);
    /* table_item for n checked items: rgb, and lobes unless NULL. */
    void (*eval)(const table_layout *t, size_t n, const double *theta_i, const double *phi_i,
                 const double *theta_r, const double *phi_r, double *rgb, double *lobes);
} table_kernel;

/* table_kernel.c compiled per ISA (built with MARSCHNER_SIMD only). */
extern const table_kernel table_kernel_sse2;
extern const table_kernel table_kernel_avx2;
extern const table_kernel table_kernel_avx512;

/* The instruction set a table's evaluation runs on: "scalar" (table_item's loop),
 * "sse2", "avx2", "avx512" (table.c; for the tests). */
const char *table_isa(const marschner_table_t *table);

#endif /* MARSCHNER_SIMD_TABLE_KERNEL_H */

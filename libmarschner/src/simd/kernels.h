/* The vector kernels behind eval_block, one table per instruction set: the same
 * source (kernels.c) compiled with each ISA's flags, and picked at model creation
 * (dispatch.c). Internal. */
#ifndef MARSCHNER_SIMD_KERNELS_H
#define MARSCHNER_SIMD_KERNELS_H

#include <stddef.h>

#include "marschner/model.h"

/* eval_block's contract: n items whose angles eval_angles_ok accepts. */
typedef void (*eval_block_fn)(const marschner_model_t *m, size_t n, const double *theta_i,
                              const double *phi_i, const double *theta_r, const double *phi_r,
                              double *rgb, double *lobes);

struct table_kernel; /* table_kernel.h */

typedef struct simd_kernels {
    const char *isa;          /* "sse2", "avx2", "avx512": MARSCHNER_ISA's names */
    eval_block_fn kajiya_kay; /* the Kajiya-Kay kind */
    eval_block_fn cubic;      /* the cubic circular fiber, Gaussian M_p, SCALE glints */
    const struct table_kernel *table; /* a table's evaluation (table_kernel.c) */
} simd_kernels;

#if defined(MARSCHNER_SIMD)
extern const simd_kernels simd_kernels_sse2;
extern const simd_kernels simd_kernels_avx2;
extern const simd_kernels simd_kernels_avx512;
#endif

/* The kernel for m's configuration on the widest ISA this CPU runs, capped by the
 * environment variable MARSCHNER_ISA (scalar, sse2, avx2, avx512; read here, at
 * model creation); NULL where the scalar loop over eval_item is to be used, with
 * *isa set to the path's name either way. */
eval_block_fn simd_select(const marschner_model_t *m, const char **isa);

/* The kernels of the widest ISA this CPU runs, capped by MARSCHNER_ISA (read here);
 * NULL for the scalar path. */
const simd_kernels *simd_kernels_for_cpu(void);

#endif /* MARSCHNER_SIMD_KERNELS_H */

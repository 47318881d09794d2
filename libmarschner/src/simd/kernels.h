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

typedef struct simd_kernels {
    const char *isa;          /* "sse2", "avx2", "avx512": MARSCHNER_ISA's names */
    eval_block_fn kajiya_kay; /* the Kajiya-Kay kind */
    eval_block_fn cubic;      /* the cubic circular fiber, Gaussian M_p, SCALE glints */
    eval_block_fn exact;      /* the same with the exact Snell map (exact_kernel.c) */
} simd_kernels;

/* exact_kernel.c's kernel, one per ISA, for the tables in kernels.c
 * (declared for every build: the kernel files are compiled without MARSCHNER_SIMD). */
void exact_block_eval_sse2(const marschner_model_t *m, size_t n, const double *theta_i,
                           const double *phi_i, const double *theta_r, const double *phi_r,
                           double *rgb, double *lobes);
void exact_block_eval_avx2(const marschner_model_t *m, size_t n, const double *theta_i,
                           const double *phi_i, const double *theta_r, const double *phi_r,
                           double *rgb, double *lobes);
void exact_block_eval_avx512(const marschner_model_t *m, size_t n, const double *theta_i,
                             const double *phi_i, const double *theta_r, const double *phi_r,
                             double *rgb, double *lobes);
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

#endif /* MARSCHNER_SIMD_KERNELS_H */

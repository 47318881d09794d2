/* The vector kernels behind eval_block, one table per instruction set: the same
 * source (kernels.c) compiled with each ISA's flags, and picked at model creation
 * (dispatch.c). Internal. */
#ifndef MARSCHNER_SIMD_KERNELS_H
#define MARSCHNER_SIMD_KERNELS_H

#include <stddef.h>

#include "marschner/model.h"
#include "marschner/result.h"

struct eval_azimuths; /* eval_internal.h */

/* eval_block's contract: n items whose angles eval_angles_ok accepts; za (or NULL)
 * receives what the sampler's density takes from each evaluation
 * (eval_block_azimuths). */
typedef void (*eval_block_fn)(const marschner_model_t *m, size_t n, const double *theta_i,
                              const double *phi_i, const double *theta_r, const double *phi_r,
                              double *rgb, double *lobes, struct eval_azimuths *za);

/* The direction calls' conversion: n items of eval.h's arrays (wi, wr, tangent and
 * v or NULL, 3 doubles an item) each checked as dirs_item_scaled checks it, the
 * first bad one's code returned with its index in *bad_index (n if none), and with
 * theta_i not NULL the angles frame_angles takes (absolute as there) into the four
 * arrays, which may be written in part before an error. An item's angles do not
 * depend on the others. The scalar one is frame.c's (eval_dirs.c). */
typedef marschner_result_t dirs_angles_fn_type(size_t n, const double *wi, const double *wr,
                                               const double *tangent, const double *v,
                                               int absolute, double *theta_i, double *phi_i,
                                               double *theta_r, double *phi_r,
                                               size_t *bad_index);
typedef dirs_angles_fn_type *dirs_angles_fn;
struct table_kernel; /* table_kernel.h */

/* The sampler's proposal and density in lanes (pdf_kernel.c), each to the bit what
 * proposal.c gives: init fills pr[0 .. n) as proposal_init does for each theta_r;
 * pdf gives proposal_pdf_from's value for each item from its proposal and the
 * azimuths an evaluation found (eval_block_azimuths; proposal_pdf's where za->ok
 * is 0, from phi_i and phi_r). */
struct proposal;
typedef struct proposal_kernel {
    void (*init)(const marschner_model_t *m, size_t n, const double *theta_r,
                 struct proposal *pr);
    void (*pdf)(const marschner_model_t *m, size_t n, const double *theta_i,
                const double *phi_i, const double *phi_r, const struct eval_azimuths *za,
                const struct proposal *pr, double *pdf);
} proposal_kernel;

typedef struct simd_kernels {
    const char *isa;          /* "sse2", "avx2", "avx512": MARSCHNER_ISA's names */
    size_t width;             /* doubles a vector holds: 2, 4, 8 */
    eval_block_fn kajiya_kay; /* the Kajiya-Kay kind */
    eval_block_fn cubic;      /* the cubic map, a circular fiber (1.3: elliptical too), every option (dispatch.c) */
    eval_block_fn exact;      /* the same with the exact Snell map (exact_kernel.c) */
    dirs_angles_fn dirs_angles; /* every configuration (frame_kernels.c) */
    const struct table_kernel *table; /* a table's evaluation (table_kernel.c) */
    const proposal_kernel *proposal;  /* the sampler's proposal and density (pdf_kernel.c) */
} simd_kernels;

/* exact_kernel.c's kernel, one per ISA, for the tables in kernels.c
 * (declared for every build: the kernel files are compiled without MARSCHNER_SIMD). */
void exact_block_eval_sse2(const marschner_model_t *m, size_t n, const double *theta_i,
                           const double *phi_i, const double *theta_r, const double *phi_r,
                           double *rgb, double *lobes, struct eval_azimuths *za);
void exact_block_eval_avx2(const marschner_model_t *m, size_t n, const double *theta_i,
                           const double *phi_i, const double *theta_r, const double *phi_r,
                           double *rgb, double *lobes, struct eval_azimuths *za);
void exact_block_eval_avx512(const marschner_model_t *m, size_t n, const double *theta_i,
                             const double *phi_i, const double *theta_r, const double *phi_r,
                             double *rgb, double *lobes, struct eval_azimuths *za);
/* pdf_kernel.c's, one per ISA (declared for every build, as above) */
extern const proposal_kernel proposal_kernel_sse2, proposal_kernel_avx2, proposal_kernel_avx512;
#if defined(MARSCHNER_SIMD)
extern const simd_kernels simd_kernels_sse2;
extern const simd_kernels simd_kernels_avx2;
extern const simd_kernels simd_kernels_avx512;
#endif
/* frame_kernels.c, one per ISA (declared unconditionally: kernels.c names its own) */
dirs_angles_fn_type dirs_angles_sse2, dirs_angles_avx2, dirs_angles_avx512;

/* The direction calls' conversion on the widest ISA this CPU runs, capped by
 * MARSCHNER_ISA as simd_select is; dirs_angles_scalar on the scalar path. */
dirs_angles_fn simd_select_dirs(void);

/* The kernel for m's configuration on the widest ISA this CPU runs, capped by the
 * environment variable MARSCHNER_ISA (scalar, sse2, avx2, avx512; read here, at
 * model creation); NULL where the scalar loop over eval_item is to be used, with
 * *isa set to the path's name either way. *scalar_below: batches of fewer items
 * take the scalar loop even so (0: none), where the kernel gives eval_item's bits
 * (docs/simd.md) and so a batch's S does not depend on which one runs. */
eval_block_fn simd_select(const marschner_model_t *m, const char **isa, size_t *scalar_below);

/* The proposal's kernel for m on the same ISA as simd_select's (NULL: the scalar
 * path): a Marschner-kind fiber whose evaluation has a kernel; batches of fewer than
 * *scalar_below items take proposal.c, which gives the same bits. */
const proposal_kernel *simd_select_proposal(const marschner_model_t *m, size_t *scalar_below);

/* The kernels of the widest ISA this CPU runs, capped by MARSCHNER_ISA (read here);
 * NULL for the scalar path. */
const simd_kernels *simd_kernels_for_cpu(void);

#endif /* MARSCHNER_SIMD_KERNELS_H */

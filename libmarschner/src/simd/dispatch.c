/* Picks the vector kernel at model creation: the widest instruction set that both
 * the CPU and MARSCHNER_ISA allow, and only for the configurations the kernels
 * implement (kernels.h); everything else keeps the scalar loop. */
#include <stdlib.h>
#include <string.h>

#include "eval_internal.h"
#include "kernels.h"
#include "model_internal.h"

enum { ISA_SCALAR, ISA_SSE2, ISA_AVX2, ISA_AVX512 };

/* MARSCHNER_ISA as a cap; unset or unrecognised leaves the widest path. */
static int isa_cap(void)
{
    const char *v = getenv("MARSCHNER_ISA");
    if (!v) return ISA_AVX512;
    if (!strcmp(v, "scalar")) return ISA_SCALAR;
    if (!strcmp(v, "sse2")) return ISA_SSE2;
    if (!strcmp(v, "avx2")) return ISA_AVX2;
    return ISA_AVX512;
}

#if defined(MARSCHNER_SIMD)
static int isa_supported(void)
{
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("fma"))
        return ISA_AVX512;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return ISA_AVX2;
    return ISA_SSE2; /* the x86-64 baseline */
}

/* The cubic kernel's configuration: the cubic map on a circular fiber, either M_p,
 * glints scaled by k_G, conserved (their removed power from the model's table) or
 * off, the residual lobe from its table. */
static int cubic_kernel_fits(const marschner_model_t *m)
{
    /* An elliptical cubic's TRT takes its power from the traced ellipse (power.h):
     * the scalar path. */
    return !m->kajiya_kay && !m->exact && !m->elliptical;
}

/* The exact kernel's: the same with the exact Snell map (an elliptical fiber in exact
 * mode is traced, eval_ellipse). */
static int exact_kernel_fits(const marschner_model_t *m)
{
    return !m->kajiya_kay && m->exact && !m->elliptical;
}
#endif

const simd_kernels *simd_kernels_for_cpu(void)
{
    int cap = isa_cap();
#if defined(MARSCHNER_SIMD)
    int level = isa_supported();
    if (cap < level) level = cap;
    return level == ISA_AVX512 ? &simd_kernels_avx512
           : level == ISA_AVX2 ? &simd_kernels_avx2
           : level == ISA_SSE2 ? &simd_kernels_sse2
                               : NULL;
#else
    (void)cap;
    return NULL;
#endif
}

eval_block_fn simd_select(const marschner_model_t *m, const char **isa, size_t *scalar_below)
{
    *isa = "scalar";
    *scalar_below = 0;
#if defined(MARSCHNER_SIMD)
    const simd_kernels *k = simd_kernels_for_cpu();
    if (!k) return NULL;
    /* SSE2's two lanes do not pay for the cubic kernel's every-branch work: it measured
     * 4300 instructions and 840 ns per evaluation against the scalar loop's 2650 and
     * 460 (docs/simd.md), so the cubic stays scalar there; the exact kernel likewise
     * (8 800 instructions an item against the scalar path's 5 100). */
    int two_lanes = k == &simd_kernels_sse2;
    eval_block_fn fn = m->kajiya_kay           ? k->kajiya_kay
                       : two_lanes             ? NULL
                       : cubic_kernel_fits(m)  ? k->cubic
                       : exact_kernel_fits(m)  ? k->exact
                                               : NULL;
    if (fn) *isa = k->isa;
    /* Kajiya-Kay and the cubic kernel with the Gaussian M_p are eval_item's formulas
     * throughout, to the bit (test_simd), so a batch narrower than a vector, which
     * would pay the kernel's fixed cost for a lane or two, takes the scalar loop:
     * one cubic item measured 4 115 instructions in the AVX2 kernel against the
     * scalar path's 3 206, and 1.8 times its time on AVX-512 (docs/simd.md). */
    if (fn && (m->kajiya_kay ||
               (fn == k->cubic && m->params.longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN)))
        *scalar_below = k->width;
    return fn;
#else
    (void)m;
    return NULL;
#endif
}

const proposal_kernel *simd_select_proposal(const marschner_model_t *m, size_t *scalar_below)
{
    *scalar_below = 0;
#if defined(MARSCHNER_SIMD)
    const simd_kernels *k = simd_kernels_for_cpu();
    /* Where S has a Marschner kernel, which finds the azimuths the density takes. The
     * lanes give the scalar path's bits, so a batch narrower than a vector takes it:
     * a lone item's pdf measured 737 ns in the lanes on AVX-512, 419 before them. */
    if (!k || !m->block_kernel || m->kajiya_kay) return NULL;
    *scalar_below = k->width;
    return k->proposal;
#else
    (void)m;
    return NULL;
#endif
}

dirs_angles_fn simd_select_dirs(void)
{
    const simd_kernels *k = simd_kernels_for_cpu();
    return k ? k->dirs_angles : dirs_angles_scalar;
}

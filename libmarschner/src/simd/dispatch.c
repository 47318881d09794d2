/* Picks the vector kernel at model creation: the widest instruction set that both
 * the CPU and MARSCHNER_ISA allow, and only for the configurations the kernels
 * implement (kernels.h); everything else keeps the scalar loop. */
#include <stdlib.h>
#include <string.h>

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

/* The cubic kernel's configuration: the cubic map (circular fiber, or elliptical
 * with the paper's eta* in TRT), the paper's Gaussian M_p, glints scaled by k_G or
 * off (CONSERVE with glints off is the bare lobe too); the residual lobe is added
 * by the scalar code after the kernel's lobes. */
static int cubic_kernel_fits(const marschner_model_t *m)
{
    return !m->kajiya_kay && !m->exact &&
           m->params.longitudinal == MARSCHNER_LONGITUDINAL_GAUSSIAN &&
           !(m->glint.conserve && m->glint.on);
}
#endif

eval_block_fn simd_select(const marschner_model_t *m, const char **isa)
{
    *isa = "scalar";
    int cap = isa_cap();
#if defined(MARSCHNER_SIMD)
    int level = isa_supported();
    if (cap < level) level = cap;
    const simd_kernels *k = level == ISA_AVX512 ? &simd_kernels_avx512
                            : level == ISA_AVX2 ? &simd_kernels_avx2
                            : level == ISA_SSE2 ? &simd_kernels_sse2
                                                : NULL;
    if (!k) return NULL;
    /* SSE2's two lanes do not pay for the cubic kernel's every-branch work: it measured
     * 4300 instructions and 840 ns per evaluation against the scalar loop's 2650 and
     * 460 (docs/simd.md), so the cubic stays scalar there. */
    eval_block_fn cubic = level == ISA_SSE2 ? NULL : k->cubic;
    eval_block_fn fn = m->kajiya_kay ? k->kajiya_kay : cubic_kernel_fits(m) ? cubic : NULL;
    if (fn) *isa = k->isa;
    return fn;
#else
    (void)m;
    (void)cap;
    return NULL;
#endif
}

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

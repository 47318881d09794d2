/* The instruction sets of the batch calls' vector kernels (docs/simd.md) and
 * whether this CPU and build run one: the rule of libmarschner/src/simd/dispatch.c
 * (isa_supported), which test_simd checks this copy against. The tests that run
 * once per ISA (meson suite 'isa', tests/meson.build) skip through isa_guard.c
 * where it says no, since the library would quietly take a narrower path. */
#ifndef MARSCHNER_TEST_ISA_H
#define MARSCHNER_TEST_ISA_H

#include <string.h>

/* NULL where this CPU and build run `isa` ("scalar", "sse2", "avx2", "avx512"),
 * else why not. TEST_SIMD_KERNELS is 1 where the library has kernels. */
static inline const char *isa_unavailable(const char *isa)
{
    if (!strcmp(isa, "scalar")) return NULL;
    if (strcmp(isa, "sse2") && strcmp(isa, "avx2") && strcmp(isa, "avx512"))
        return "not an instruction set of the kernels (scalar, sse2, avx2, avx512)";
#if TEST_SIMD_KERNELS && defined(__x86_64__) && defined(__GNUC__)
    __builtin_cpu_init();
    if (!strcmp(isa, "sse2")) return NULL; /* the x86-64 baseline */
    if (!strcmp(isa, "avx2"))
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")
                   ? NULL
                   : "this CPU lacks AVX2 or FMA";
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                   __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("fma")
               ? NULL
               : "this CPU lacks one of AVX-512F, AVX-512DQ, AVX-512VL and FMA";
#else
    return "this build has no vector kernels (-Dsimd=disabled, or not x86-64 with gcc or clang)";
#endif
}

/* The ISA a model gets without MARSCHNER_ISA: the widest this CPU and build run. */
static inline const char *isa_widest(void)
{
    static const char *const order[] = {"avx512", "avx2", "sse2"};
    for (int k = 0; k < 3; ++k)
        if (!isa_unavailable(order[k])) return order[k];
    return "scalar";
}

#endif

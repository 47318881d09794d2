/* The lane loop of the kernels that share lanes.h (kernels.c, exact_kernel.c) and of
 * pdf_kernel.c: blocks of items, one `omp simd` loop per stage, each kernel's name
 * per instruction set. Internal. */
#ifndef MARSCHNER_SIMD_LANE_LOOP_H
#define MARSCHNER_SIMD_LANE_LOOP_H

#define CAT2(a, b) a##_##b
#define CAT(a, b) CAT2(a, b)
#define ISA_NAME(x) CAT(x, SIMD_ISA)
#define STR2(x) #x
#define STR(x) STR2(x)

#define BLOCK 32
/* The lanes of a block that carry items: a batch of one pays for one lane (rounding
 * up to a whole vector measured slower: 978 ns for one item on AVX-512, against 700
 * in the loop's scalar remainder). The loop's vector body and its scalar remainder do the same IEEE operations
 * (no contraction, no fast math), so a lane's S does not depend on where it falls. */
#define LANES_OF(nb) ((int)(nb))
#define LANES _Pragma("omp simd") for (int l = 0; l < lanes; ++l)
/* Inner loops of a lane (channels, roots, lobes) unrolled completely, so that the
 * lane loop has no loop inside it left to stop its vectorisation. */
#define UNROLL _Pragma("GCC unroll 8")

#endif /* MARSCHNER_SIMD_LANE_LOOP_H */

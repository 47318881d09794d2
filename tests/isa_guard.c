/* Linked into every test that runs once per instruction set (tests/meson.build's
 * isa_rerun_tests and test_vmath_<isa>), and run before main:
 *   - MARSCHNER_TEST_ISA (test_vmath_<isa>, built with that ISA's flags): skipped
 *     where this CPU or build does not run it;
 *   - MARSCHNER_ISA (a rerun NAME@ISA of a test whose NAME ran on the dispatched
 *     path): skipped where this CPU or build does not run it, where the library
 *     would quietly take a narrower path, and where it is the widest this CPU
 *     runs, which NAME, without MARSCHNER_ISA, ran on.
 * A skip says why and exits with meson's skip code 77. Compiled with the default
 * flags, so that it runs on any x86-64 CPU before a test built with AVX-512's
 * flags executes any of their instructions. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "isa.h"

static void skip(const char *variable, const char *isa, const char *why)
{
    printf("SKIP: %s=%s: %s\n", variable, isa, why);
    fflush(stdout);
    exit(77);
}

__attribute__((constructor)) static void isa_guard(void)
{
    const char *built = getenv("MARSCHNER_TEST_ISA");
    if (built) {
        const char *why = isa_unavailable(built);
        if (why) skip("MARSCHNER_TEST_ISA", built, why);
        printf("MARSCHNER_TEST_ISA=%s: built with its flags; this CPU runs it\n", built);
    }
    const char *isa = getenv("MARSCHNER_ISA");
    if (!isa) return;
    const char *why = isa_unavailable(isa);
    if (why) skip("MARSCHNER_ISA", isa, why);
    if (!strcmp(isa, isa_widest()))
        skip("MARSCHNER_ISA", isa,
             "the widest ISA this CPU runs, the dispatched path, on which this test "
             "ran without MARSCHNER_ISA");
    printf("MARSCHNER_ISA=%s: this CPU and build run it\n", isa);
}

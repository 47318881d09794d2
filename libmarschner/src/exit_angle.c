/* Dispatch between the two exit-angle maps. */
#include <math.h>

#include "exit_angle.h"

void exit_map_init(exit_map *m, const refraction *r, int p, int exact)
{
    if (exact)
        exit_exact_init(m, r, p);
    else
        exit_cubic_init(m, r, p);
}

int exit_map_roots(const exit_map *m, double phi, double roots[EXIT_MAX_ROOTS],
                   double cos_roots[EXIT_MAX_ROOTS])
{
    if (m->exact) return exit_exact_roots(m, phi, roots, cos_roots);
    return exit_cubic_roots(m, phi, roots, cos_roots);
}

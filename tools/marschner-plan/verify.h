/* Checking a plan on a dense sample of its scene's domain. */
#ifndef MARSCHNER_PLAN_VERIFY_H
#define MARSCHNER_PLAN_VERIFY_H

#include <stddef.h>

#include <marschner/marschner.h>

typedef struct verify_result {
    int materials;         /* fibers drawn in the scene's parameter ranges */
    size_t evaluations;    /* direction pairs, over all materials */
    double max_error;      /* largest |S_plan - S_full| / max(S_full, floor), any channel */
    double ns_full, ns_plan; /* ns per evaluation, batch calls, median of repeats */
} verify_result;

/* n direction pairs per material; returns 0 on success, else prints why. */
int verify_plan(const marschner_scene_t *scene, const marschner_plan_t *plan, size_t n,
                verify_result *out);

#endif /* MARSCHNER_PLAN_VERIFY_H */

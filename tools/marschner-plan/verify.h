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
    /* Tables of N_p (table.h) of the plan's models, for the circular materials only,
     * at the scene's tolerance over its |theta_d| range. */
    int table_materials;   /* materials tabulated (0: none is circular, or a table failed) */
    const char *table_note; /* why none was made, or NULL */
    double table_error;    /* largest error of the table's S against the full model's */
    double table_vs_plan;  /* ... against the plan's model: the interpolation alone */
    size_t table_memory;   /* the largest table's bytes */
    double table_build_ms; /* median time to build one table */
    double ns_table_full;  /* ns per evaluation of the full models of those materials */
    double ns_table;       /* ... of their tables */
} verify_result;

/* n direction pairs per material; returns 0 on success, else prints why. */
int verify_plan(const marschner_scene_t *scene, const marschner_plan_t *plan, size_t n,
                verify_result *out);

#endif /* MARSCHNER_PLAN_VERIFY_H */

/* The scene file format of docs/plan.md: `key = value` lines. */
#ifndef MARSCHNER_PLAN_SCENE_FILE_H
#define MARSCHNER_PLAN_SCENE_FILE_H

#include <stddef.h>

#include <marschner/plan.h>

MARSCHNER_EXTERN_C_BEGIN

/* Reads `path` into *scene (starting from marschner_scene_init's defaults) and
 * its name. Returns 0 on success; on error writes a message naming the file, the
 * line and what was wrong into `error`. */
int scene_file_read(const char *path, marschner_scene_t *scene, char *name, size_t name_size,
                    char *error, size_t error_size);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_PLAN_SCENE_FILE_H */

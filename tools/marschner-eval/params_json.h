/* Reading the flat JSON parameter file that marschner-fit writes (docs/fit.md). */
#ifndef MARSCHNER_EVAL_PARAMS_JSON_H
#define MARSCHNER_EVAL_PARAMS_JSON_H

#include <stddef.h>

#include <marschner/marschner.h>

/* Sets the fields the file names in *params (others keep their values). Returns
 * 1, or 0 with a message "FILE:LINE: problem" in error (of error_size bytes). */
int params_json_read(const char *path, marschner_params_t *params, char *error,
                     size_t error_size);

#endif

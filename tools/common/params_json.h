/* Reading the flat JSON parameter file that marschner-fit writes (docs/fit.md). */
#ifndef MARSCHNER_TOOLS_PARAMS_JSON_H
#define MARSCHNER_TOOLS_PARAMS_JSON_H

#include <stddef.h>

#include <marschner/marschner.h>

MARSCHNER_EXTERN_C_BEGIN

/* Sets the fields the file names in *params (others keep their values); format
 * versions 1 (1.3) and 2 (1.4: the fit's record may hold null and strings). Returns
 * 1, or 0 with a message "FILE:LINE: problem" in error (of error_size bytes);
 * a key given twice, a directory and a file over 64 KiB are refused. */
int params_json_read(const char *path, marschner_params_t *params, char *error,
                     size_t error_size);

MARSCHNER_EXTERN_C_END

#endif

/* output_files.h for C: a run's output files, all or none. Each output is
 * written to its temporary file; output_files_commit renames them all into
 * place or none. */
#ifndef MARSCHNER_TOOLS_OUTPUT_FILES_C_H
#define MARSCHNER_TOOLS_OUTPUT_FILES_C_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct output_files output_files;

/* Checks the outputs against the inputs and each other and makes their
 * temporary files (OutputFiles' constructor). NULL with a message naming the
 * path in error when it cannot. */
output_files *output_files_open(const char *const *inputs, size_t input_count,
                                const char *const *outputs, size_t output_count, char *error,
                                size_t error_size);

/* The temporary file to write in place of outputs[k]. */
const char *output_files_temporary(const output_files *files, size_t k);

/* Renames every temporary file into place, or none: 1, or 0 with a message. */
int output_files_commit(output_files *files, char *error, size_t error_size);

/* Removes the temporary files not committed and frees files (NULL is allowed). */
void output_files_close(output_files *files);

#ifdef __cplusplus
}
#endif

#endif /* MARSCHNER_TOOLS_OUTPUT_FILES_C_H */

/* Parameters as the library holds them. Internal. */
#ifndef MARSCHNER_PARAMS_INTERNAL_H
#define MARSCHNER_PARAMS_INTERNAL_H

#include "marschner/params.h"

/* Copies the caller's struct, of whatever size it declares, into a struct of this
 * library's size with the defaults in every field the caller's size leaves out. */
marschner_result_t params_complete(const marschner_params_t *in, marschner_params_t *out);

/* Whether size is that of a released marschner_params_t (1.0 to this version). */
int params_size_ok(size_t size);

/* How many bytes of a struct of that (accepted) size hold fields: the size itself,
 * less the padding of a 1.2 compiler's sizeof. */
size_t params_fields_size(size_t size);

#endif /* MARSCHNER_PARAMS_INTERNAL_H */

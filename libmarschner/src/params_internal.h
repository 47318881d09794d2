/* Parameters as the library holds them. Internal. */
#ifndef MARSCHNER_PARAMS_INTERNAL_H
#define MARSCHNER_PARAMS_INTERNAL_H

#include "marschner/params.h"

/* Copies the caller's struct, of whatever size it declares, into a struct of this
 * library's size with the defaults in every field the caller's size leaves out. */
marschner_result_t params_complete(const marschner_params_t *in, marschner_params_t *out);

#endif /* MARSCHNER_PARAMS_INTERNAL_H */

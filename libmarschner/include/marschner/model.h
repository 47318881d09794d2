/* libmarschner: the model object. */
#ifndef MARSCHNER_MODEL_H
#define MARSCHNER_MODEL_H

#include "export.h"
#include "params.h"
#include "result.h"

MARSCHNER_EXTERN_C_BEGIN

/* An opaque, immutable model: validated parameters plus everything that does not
 * depend on direction. Once created it is never written, so any number of threads
 * may evaluate with one model at once. The library keeps no global or per-thread
 * mutable state. */
typedef struct marschner_model marschner_model_t;

/* Validates *params (see marschner_params_validate), precomputes, and stores a new
 * model in *out. On error *out is left untouched. Since 1.0.
 * Make models once, not per shading point: what is precomputed depends on the
 * options. Medians on one core of a shared x86-64 server, release build, eta 1.55
 * (they move by a third with the machine's load): 7 us for the paper's circular
 * fiber; 28 ms with d'Eon's lobe, CONSERVE and RESIDUAL (their power tables); an
 * elliptical fiber in exact mode 6 us, 50 to 75 ms with RESIDUAL; in the cubic,
 * whose TRT power is tabulated from the traced ellipse, 60 ms at a = 0.9, 110 ms
 * at a = 0.84, 0.45 s at a = 0.8 and 0.7 s at a = 0.71 (below a = 0.835 the cubic's
 * map folds and the power is integrated over phi). */
MARSCHNER_API marschner_result_t marschner_model_create(const marschner_params_t *params,
                                                        marschner_model_t **out);

/* Frees a model made by marschner_model_create; NULL is a no-op. Since 1.0. */
MARSCHNER_API void marschner_model_destroy(marschner_model_t *model);

/* Copies the model's parameters into *out, honouring out->size as set by the
 * caller (at least MARSCHNER_PARAMS_SIZE_1_0). Since 1.0. */
MARSCHNER_API marschner_result_t marschner_model_get_params(const marschner_model_t *model,
                                                            marschner_params_t *out);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_MODEL_H */

/* Expands every public macro and names every public type, so that the header
 * test compiles their bodies, not just their definitions. Compiled as C99, C11
 * and C++17 by compile_header.py; never linked. */
#include <marschner/marschner.h>

#include <string.h>

/* A negative array size if the 1.0 struct were not a prefix of the struct. */
typedef char marschner_size_1_0_fits[MARSCHNER_PARAMS_SIZE_1_0 <= sizeof(marschner_params_t) ? 1 : -1];

unsigned header_use_version(void);
unsigned header_use_version(void)
{
    const char *text = MARSCHNER_VERSION_STRING;
    return (unsigned)MARSCHNER_VERSION_NUMBER + (unsigned)strlen(text);
}

marschner_result_t header_use_api(const marschner_model_t *model);
marschner_result_t header_use_api(const marschner_model_t *model)
{
    marschner_params_t params;
    marschner_result_t rc = MARSCHNER_PARAMS_INIT(&params);
    double rgb[MARSCHNER_CHANNEL_COUNT];
    double lobes[MARSCHNER_LOBE_COUNT * MARSCHNER_CHANNEL_COUNT];
    if (rc != MARSCHNER_SUCCESS) return rc;
    return marschner_eval_angles(model, 0.0, 0.0, 0.0, 0.0, rgb, lobes);
}

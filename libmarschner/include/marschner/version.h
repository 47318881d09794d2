/* libmarschner: compile-time and run-time version. */
#ifndef MARSCHNER_VERSION_H
#define MARSCHNER_VERSION_H

#include "export.h"

#define MARSCHNER_VERSION_MAJOR 1
#define MARSCHNER_VERSION_MINOR 3
#define MARSCHNER_VERSION_PATCH 0
/* MAJOR * 10000 + MINOR * 100 + PATCH: 10300 for 1.3.0. */
#define MARSCHNER_VERSION_NUMBER \
    (MARSCHNER_VERSION_MAJOR * 10000 + MARSCHNER_VERSION_MINOR * 100 + MARSCHNER_VERSION_PATCH)

#define MARSCHNER_STRINGIFY_(x) #x
#define MARSCHNER_STRINGIFY(x) MARSCHNER_STRINGIFY_(x)
#define MARSCHNER_VERSION_STRING                                              \
    MARSCHNER_STRINGIFY(MARSCHNER_VERSION_MAJOR) "." MARSCHNER_STRINGIFY(   \
        MARSCHNER_VERSION_MINOR) "." MARSCHNER_STRINGIFY(MARSCHNER_VERSION_PATCH)

MARSCHNER_EXTERN_C_BEGIN

/* Returns MARSCHNER_VERSION_NUMBER of the library actually loaded, so a program
 * can check it against the header it was compiled with. Since 1.0. */
MARSCHNER_API unsigned marschner_version_number(void);

/* Returns the loaded library's version as a static string, "1.0.0". Since 1.0. */
MARSCHNER_API const char *marschner_version_string(void);

MARSCHNER_EXTERN_C_END

#endif /* MARSCHNER_VERSION_H */

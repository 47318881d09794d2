/* The run-time version query. */
#include "marschner/version.h"

unsigned marschner_version_number(void) { return MARSCHNER_VERSION_NUMBER; }

const char *marschner_version_string(void) { return MARSCHNER_VERSION_STRING; }

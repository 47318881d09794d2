/* The run-time version query matches the header the program was built with. */
#include <stdio.h>
#include <string.h>

#include <marschner/marschner.h>

#include "check.h"

int main(void)
{
    CHECK(marschner_version_number() == MARSCHNER_VERSION_NUMBER, "%u vs %d",
          marschner_version_number(), MARSCHNER_VERSION_NUMBER);
    CHECK(!strcmp(marschner_version_string(), MARSCHNER_VERSION_STRING), "%s vs %s",
          marschner_version_string(), MARSCHNER_VERSION_STRING);
    CHECK(MARSCHNER_VERSION_NUMBER / 10000 == MARSCHNER_VERSION_MAJOR, "number encodes major");
    char expect[32];
    snprintf(expect, sizeof expect, "%d.%d.%d", MARSCHNER_VERSION_MAJOR, MARSCHNER_VERSION_MINOR,
             MARSCHNER_VERSION_PATCH);
    CHECK(!strcmp(expect, marschner_version_string()), "string %s", marschner_version_string());
    /* meson.build's project version is the release's one source: the header must agree. */
    CHECK(!strcmp(MARSCHNER_PROJECT_VERSION, MARSCHNER_VERSION_STRING), "meson %s vs header %s",
          MARSCHNER_PROJECT_VERSION, MARSCHNER_VERSION_STRING);
    return check_finish("test_version");
}

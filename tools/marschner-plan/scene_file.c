/* Parses a scene file: one `key = value` a line, `#` starts a comment. A value is a
 * number or a range `min..max`; sigma_a takes three; angles are in degrees. */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_file.h"

#define PI 3.14159265358979323846

typedef struct key {
    const char *name;
    size_t offset;  /* of the first marschner_range_t */
    int count;      /* ranges it takes */
    int degrees;    /* given in degrees, stored in radians */
} key;

#define RANGE(field, count, degrees) {#field, offsetof(marschner_scene_t, field), count, degrees}
static const key keys[] = {
    RANGE(eta, 1, 0),         RANGE(sigma_a, 3, 0),     RANGE(eccentricity, 1, 0),
    RANGE(alpha_r, 1, 1),     RANGE(beta_r, 1, 1),      RANGE(glint_scale, 1, 0),
    RANGE(glint_width, 1, 1), RANGE(glint_fade, 1, 0),  RANGE(glint_limit, 1, 0),
    RANGE(theta_i, 1, 1),     RANGE(theta_r, 1, 1),     RANGE(phi, 1, 1),
};

/* Degrees to radians, with 90 and 180 landing on the doubles pi/2 and pi, which
 * a product could round past. */
static double radians(double deg)
{
    if (fabs(deg) == 90.0) return copysign(PI / 2, deg);
    if (fabs(deg) == 180.0) return copysign(PI, deg);
    return deg * (PI / 180.0);
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s)) ++s;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
    return s;
}

/* A whole token as a number ("inf" allowed); 0 if it is not one. */
static int number(const char *text, double *out)
{
    if (!*text) return 0;
    errno = 0;
    char *end;
    double x = strtod(text, &end);
    if (*end || errno == ERANGE || isnan(x)) return 0;
    *out = x;
    return 1;
}

static int parse_range(char *token, marschner_range_t *r)
{
    char *dots = strstr(token, "..");
    if (!dots) {
        if (!number(token, &r->min)) return 0;
        r->max = r->min;
        return 1;
    }
    *dots = '\0';
    return number(token, &r->min) && number(dots + 2, &r->max);
}

int scene_file_read(const char *path, marschner_scene_t *scene, char *name, size_t name_size,
                    char *error, size_t error_size)
{
    MARSCHNER_SCENE_INIT(scene);
    snprintf(name, name_size, "%s", path);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(error, error_size, "%s: cannot open: %s", path, strerror(errno));
        return 1;
    }
    char line[1024];
    int number_of_line = 0, rc = 0;
    while (!rc && fgets(line, sizeof line, f)) {
        ++number_of_line;
        if (!strchr(line, '\n') && !feof(f)) {
            snprintf(error, error_size, "%s:%d: line longer than %zu characters", path,
                     number_of_line, sizeof line - 2);
            rc = 1;
            break;
        }
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        char *text = trim(line);
        if (!*text) continue;
        char *eq = strchr(text, '=');
        if (!eq) {
            snprintf(error, error_size, "%s:%d: expected `key = value`", path, number_of_line);
            rc = 1;
            break;
        }
        *eq = '\0';
        char *k = trim(text), *v = trim(eq + 1);
        if (!strcmp(k, "name")) {
            snprintf(name, name_size, "%s", v);
            continue;
        }
        if (!strcmp(k, "azimuthal")) {
            if (!strcmp(v, "cubic")) scene->azimuthal = MARSCHNER_AZIMUTHAL_CUBIC;
            else if (!strcmp(v, "exact")) scene->azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
            else {
                snprintf(error, error_size, "%s:%d: azimuthal is `cubic` or `exact`, not `%s`", path,
                         number_of_line, v);
                rc = 1;
            }
            continue;
        }
        if (!strcmp(k, "tolerance") || !strcmp(k, "floor")) {
            double x;
            if (!number(v, &x)) {
                snprintf(error, error_size, "%s:%d: %s takes one number, not `%s`", path,
                         number_of_line, k, v);
                rc = 1;
            } else if (!strcmp(k, "tolerance")) {
                scene->tolerance = x;
            } else {
                scene->floor = x;
            }
            continue;
        }
        const key *found = NULL;
        for (size_t j = 0; j < sizeof keys / sizeof keys[0]; ++j)
            if (!strcmp(k, keys[j].name)) found = &keys[j];
        if (!found) {
            snprintf(error, error_size, "%s:%d: unknown key `%s`", path, number_of_line, k);
            rc = 1;
            break;
        }
        marschner_range_t *r = (marschner_range_t *)((char *)scene + found->offset);
        int n = 0;
        char *save = NULL;
        for (char *tok = strtok_r(v, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
            if (n == found->count || !parse_range(tok, &r[n])) {
                n = -1;
                break;
            }
            if (found->degrees) r[n].min = radians(r[n].min), r[n].max = radians(r[n].max);
            ++n;
        }
        if (n != found->count) {
            snprintf(error, error_size, "%s:%d: %s takes %d number(s) or min..max range(s)", path,
                     number_of_line, k, found->count);
            rc = 1;
        }
    }
    if (!rc && ferror(f)) {
        snprintf(error, error_size, "%s: read error", path);
        rc = 1;
    }
    fclose(f);
    return rc;
}

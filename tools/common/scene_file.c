/* Parses a scene file: one `key = value` a line, `#` starts a comment. A value is a
 * number or a range `min..max`; sigma_a takes three; angles are in degrees. */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "scene_file.h"
#include "cli.h"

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

/* A whole token as a decimal number ("inf" allowed), by the tools' one number
 * parser (cli.h); 0 if it is not one. */
static int number(const char *text, double *out)
{
    cli_error ignored;
    return cli_number("", text, 1, out, &ignored);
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

/* One line into buf (at most size - 1 characters, without the newline). Returns
 * its length, -1 at the end of the file, -2 for a line too long, -3 for a NUL. */
static long read_line(FILE *f, char *buf, size_t size)
{
    size_t n = 0;
    int c;
    while ((c = fgetc(f)) != EOF && c != '\n') {
        if (c == '\0') return -3;
        if (n + 1 >= size) return -2;
        buf[n++] = (char)c;
    }
    if (c == EOF && n == 0) return -1;
    buf[n] = '\0';
    return (long)n;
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
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        snprintf(error, error_size, "%s: is a directory, not a scene file", path);
        return 1;
    }
    char line[1024];
    /* Keys seen: the table's, then name, azimuthal, tolerance and floor. */
    enum { KEY_COUNT = sizeof keys / sizeof keys[0] };
    static const char *const others[4] = {"name", "azimuthal", "tolerance", "floor"};
    int seen[KEY_COUNT + 4] = {0};
    int number_of_line = 0, rc = 0;
    long length;
    while (!rc && (length = read_line(f, line, sizeof line)) != -1) {
        ++number_of_line;
        if (length == -2 || length == -3) {
            if (length == -2)
                snprintf(error, error_size, "%s:%d: line longer than %zu characters", path,
                         number_of_line, sizeof line - 1);
            else
                snprintf(error, error_size, "%s:%d: a NUL byte: not a scene file", path,
                         number_of_line);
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
        int slot = -1;
        for (int j = 0; j < KEY_COUNT; ++j)
            if (!strcmp(k, keys[j].name)) slot = j;
        for (int j = 0; j < 4; ++j)
            if (!strcmp(k, others[j])) slot = KEY_COUNT + j;
        if (slot >= 0 && seen[slot]++) {
            snprintf(error, error_size, "%s:%d: `%s` given twice", path, number_of_line, k);
            rc = 1;
            break;
        }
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
        if (slot < 0) {
            snprintf(error, error_size, "%s:%d: unknown key `%s`", path, number_of_line, k);
            rc = 1;
            break;
        }
        const key *found = &keys[slot];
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

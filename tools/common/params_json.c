/* A reader for one flat JSON object whose values are numbers, strings or arrays
 * of numbers: the parameter file of docs/fit.md, not JSON at large. */
/* fileno and fstat are POSIX. */
#define _POSIX_C_SOURCE 200809L
#include "params_json.h"
#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct reader {
    const char *path, *p;
    int line;
    char *error;
    size_t error_size;
} reader;

static int fail(reader *r, const char *format, ...)
{
    int n = snprintf(r->error, r->error_size, "%s:%d: ", r->path, r->line);
    va_list args;
    va_start(args, format);
    if (n >= 0 && (size_t)n < r->error_size) vsnprintf(r->error + n, r->error_size - (size_t)n, format, args);
    va_end(args);
    return 0;
}

static void skip_space(reader *r)
{
    while (*r->p && isspace((unsigned char)*r->p)) {
        if (*r->p == '\n') ++r->line;
        ++r->p;
    }
}

static int expect(reader *r, char c)
{
    skip_space(r);
    if (*r->p != c) return fail(r, "expected '%c', found %s", c, *r->p ? "other text" : "the end");
    ++r->p;
    return 1;
}

/* A string without escapes (the file's keys and values need none). */
static int read_string(reader *r, char *out, size_t size)
{
    if (!expect(r, '"')) return 0;
    size_t n = 0;
    while (*r->p && *r->p != '"') {
        if (*r->p == '\\' || *r->p == '\n') return fail(r, "escapes and line breaks are not allowed in strings");
        if (n + 1 >= size) return fail(r, "string too long");
        out[n++] = *r->p++;
    }
    if (*r->p != '"') return fail(r, "unterminated string");
    ++r->p;
    out[n] = '\0';
    return 1;
}

/* A number: the token of JSON's number characters, by the tools' one number
 * parser (cli.h: no inf, nan or hex, nothing beyond a double's range). */
static int read_number(reader *r, const char *key, double *out)
{
    skip_space(r);
    size_t n = strspn(r->p, "0123456789+-.eE");
    char token[64];
    cli_error e;
    if (n == 0) return fail(r, "%s: expected a finite number", key);
    if (n >= sizeof token) return fail(r, "%s: a number of more than %d characters", key, (int)sizeof token - 1);
    memcpy(token, r->p, n);
    token[n] = '\0';
    if (!cli_number(key, token, 0, out, &e)) return fail(r, "%s", e.text);
    r->p += n;
    return 1;
}

/* An absorption coefficient: a finite number, or a positive one past the double
 * range (1e999, as the Python binding's to_json writes an opaque channel), +inf. */
static int read_sigma(reader *r, const char *key, double *out)
{
    skip_space(r);
    size_t n = strspn(r->p, "0123456789+-.eE");
    char token[64];
    if (n > 0 && n < sizeof token && *r->p != '-' && *r->p != '+') {
        memcpy(token, r->p, n);
        token[n] = '\0';
        char *end;
        errno = 0;
        double x = strtod(token, &end);
        if (*end == '\0' && errno == ERANGE && x == HUGE_VAL) {
            *out = INFINITY;
            r->p += n;
            return 1;
        }
    }
    return read_number(r, key, out);
}

static int read_triple(reader *r, const char *key, double out[3])
{
    int sigma = !strcmp(key, "sigma_a");
    if (!expect(r, '[')) return 0;
    for (int c = 0; c < 3; ++c) {
        if (c > 0 && !expect(r, ',')) return 0;
        if (!(sigma ? read_sigma(r, key, &out[c]) : read_number(r, key, &out[c]))) return 0;
    }
    skip_space(r);
    if (*r->p != ']') return fail(r, "%s: expected three numbers", key);
    ++r->p;
    return 1;
}

/* A value of the fit's record: a number, a string, null (a sigma the data do
 * not determine, docs/fit.md), or an array of those (the undetermined names). */
static int skip_record_value(reader *r, const char *key)
{
    char text[64];
    double x;
    skip_space(r);
    if (*r->p == '[') {
        ++r->p;
        skip_space(r);
        if (*r->p == ']') {
            ++r->p;
            return 1;
        }
        for (;;) {
            skip_space(r);
            if (*r->p == '[') return fail(r, "%s: nested arrays are not allowed", key);
            if (!skip_record_value(r, key)) return 0;
            skip_space(r);
            if (*r->p == ',') {
                ++r->p;
                continue;
            }
            return expect(r, ']');
        }
    }
    if (*r->p == '"') return read_string(r, text, sizeof text);
    if (!strncmp(r->p, "null", 4)) {
        r->p += 4;
        return 1;
    }
    return read_number(r, key, &x);
}

static int read_value(reader *r, const char *key, marschner_params_t *p, int *seen_format,
                      int *seen_sigma_a)
{
    double x;
    char text[64];
    if (!strcmp(key, "format")) {
        if (!read_string(r, text, sizeof text)) return 0;
        if (strcmp(text, "marschner-params")) return fail(r, "format is '%s', not marschner-params", text);
        *seen_format = 1;
        return 1;
    }
    if (!strcmp(key, "format_version")) {
        if (!read_number(r, key, &x)) return 0;
        /* 2 (1.4) differs only in the fit's record: null and strings in it. */
        if (x != 1 && x != 2) return fail(r, "format_version %g; this reader knows 1 and 2", x);
        return 1;
    }
    if (!strcmp(key, "azimuthal")) {
        if (!read_string(r, text, sizeof text)) return 0;
        if (!strcmp(text, "cubic")) p->azimuthal = MARSCHNER_AZIMUTHAL_CUBIC;
        else if (!strcmp(text, "exact")) p->azimuthal = MARSCHNER_AZIMUTHAL_EXACT;
        else return fail(r, "azimuthal is cubic or exact, not '%s'", text);
        return 1;
    }
    if (!strcmp(key, "longitudinal")) {
        if (!read_string(r, text, sizeof text)) return 0;
        if (!strcmp(text, "gaussian")) p->longitudinal = MARSCHNER_LONGITUDINAL_GAUSSIAN;
        else if (!strcmp(text, "deon")) p->longitudinal = MARSCHNER_LONGITUDINAL_DEON;
        else return fail(r, "longitudinal is gaussian or deon, not '%s'", text);
        return 1;
    }
    if (!strcmp(key, "glint_mode")) {
        if (!read_string(r, text, sizeof text)) return 0;
        if (!strcmp(text, "scale")) p->glint_mode = MARSCHNER_GLINT_SCALE;
        else if (!strcmp(text, "conserve")) p->glint_mode = MARSCHNER_GLINT_CONSERVE;
        else return fail(r, "glint_mode is scale or conserve, not '%s'", text);
        return 1;
    }
    if (!strcmp(key, "features")) {
        if (!read_number(r, key, &x)) return 0;
        if (!(x >= 0 && x <= MARSCHNER_FEATURE_ALL_1_3) || x != floor(x))
            return fail(r, "features: %g is not a combination of the feature bits (0 to %d)", x,
                        (int)MARSCHNER_FEATURE_ALL_1_3);
        p->features = (uint32_t)x;
        return 1;
    }
    if (!strcmp(key, "melanin")) {
        /* [eumelanin, pheomelanin]: sigma_a as marschner_sigma_a_from_melanin gives it. */
        double c[2];
        if (!expect(r, '[') || !read_number(r, key, &c[0]) || !expect(r, ',') ||
            !read_number(r, key, &c[1]) || !expect(r, ']'))
            return 0;
        if (*seen_sigma_a) return fail(r, "melanin and sigma_a both given: give one");
        if (marschner_sigma_a_from_melanin(c[0], c[1], p->sigma_a) != MARSCHNER_SUCCESS)
            return fail(r, "melanin: %s", marschner_result_message(MARSCHNER_ERROR_INVALID_MELANIN));
        *seen_sigma_a = 1;
        return 1;
    }
    if (!strcmp(key, "sigma_a")) {
        if (*seen_sigma_a) return fail(r, "melanin and sigma_a both given: give one");
        *seen_sigma_a = 1;
        return read_triple(r, key, p->sigma_a);
    }
    if (!strcmp(key, "kind")) {
        /* The Python binding's to_json writes kajiya_kay; the tools' --kind spells it
         * kajiya-kay. */
        if (!read_string(r, text, sizeof text)) return 0;
        if (!strcmp(text, "marschner")) p->kind = MARSCHNER_KIND_MARSCHNER;
        else if (!strcmp(text, "kajiya_kay") || !strcmp(text, "kajiya-kay"))
            p->kind = MARSCHNER_KIND_KAJIYA_KAY;
        else return fail(r, "kind is marschner or kajiya_kay, not '%s'", text);
        return 1;
    }
    if (!strcmp(key, "kk_diffuse")) return read_triple(r, key, p->kk_diffuse);
    if (!strcmp(key, "kk_specular")) return read_triple(r, key, p->kk_specular);
    if (!strcmp(key, "kk_exponent")) return read_number(r, key, &p->kk_exponent);
    if (!strcmp(key, "alpha")) return read_triple(r, key, p->alpha);
    if (!strcmp(key, "beta")) return read_triple(r, key, p->beta);
    static const struct { const char *name; size_t offset; } scalars[] = {
        {"eta", offsetof(marschner_params_t, eta)},
        {"eccentricity", offsetof(marschner_params_t, eccentricity)},
        {"glint_scale", offsetof(marschner_params_t, glint_scale)},
        {"glint_width", offsetof(marschner_params_t, glint_width)},
        {"glint_fade", offsetof(marschner_params_t, glint_fade)},
        {"glint_limit", offsetof(marschner_params_t, glint_limit)},
    };
    for (size_t k = 0; k < sizeof scalars / sizeof scalars[0]; ++k)
        if (!strcmp(key, scalars[k].name))
            return read_number(r, key, (double *)((char *)p + scalars[k].offset));
    /* The fit's record of itself, read and left aside. */
    if (!strncmp(key, "stddev_", 7) || !strncmp(key, "fit_", 4)) return skip_record_value(r, key);
    return fail(r, "unknown key '%s'", key);
}

int params_json_read(const char *path, marschner_params_t *params, char *error, size_t error_size)
{
    reader r = {path, NULL, 1, error, error_size};
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(error, error_size, "%s: cannot open: %s", path, strerror(errno));
        return 0;
    }
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        snprintf(error, error_size, "%s: is a directory, not a parameter file", path);
        return 0;
    }
    char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    int too_long = !feof(f);
    fclose(f);
    if (too_long) {
        snprintf(error, error_size, "%s: larger than a parameter file can be (64 KiB)", path);
        return 0;
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        snprintf(error, error_size, "%s: contains a NUL byte: not a parameter file", path);
        return 0;
    }
    r.p = buf;
    marschner_params_t p = *params;
    int seen_format = 0, seen_sigma_a = 0;
    /* The keys read so far, for refusing one given twice (a file has a few dozen). */
    char keys[64][64];
    int key_count = 0;
    if (!expect(&r, '{')) return 0;
    skip_space(&r);
    if (*r.p != '}') {
        for (;;) {
            char key[64];
            if (!read_string(&r, key, sizeof key) || !expect(&r, ':')) return 0;
            for (int k = 0; k < key_count; ++k)
                if (!strcmp(keys[k], key)) return fail(&r, "key '%s' given twice", key);
            if (key_count == 64) return fail(&r, "more than 64 keys");
            strcpy(keys[key_count++], key);
            if (!read_value(&r, key, &p, &seen_format, &seen_sigma_a)) return 0;
            skip_space(&r);
            if (*r.p == ',') { ++r.p; continue; }
            break;
        }
    }
    if (!expect(&r, '}')) return 0;
    skip_space(&r);
    if (*r.p) return fail(&r, "text after the closing brace");
    if (!seen_format) return fail(&r, "no \"format\": \"marschner-params\" entry");
    *params = p;
    return 1;
}

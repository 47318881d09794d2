/* The tools' option values (cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_fail(cli_error *e, const char *format, ...)
{
    va_list args;
    va_start(args, format);
    vsnprintf(e->text, sizeof e->text, format, args);
    va_end(args);
    return 0;
}

/* A value as a message quotes it: at most 40 characters. */
static const char *shown(const char *text, char *buf, size_t size)
{
    if (strlen(text) <= 40) return text;
    snprintf(buf, size, "%.40s...", text);
    return buf;
}

int cli_number(const char *flag, const char *text, int allow_inf, double *out, cli_error *e)
{
    char buf[64];
    const char *digits = text + (*text == '+' || *text == '-');
    if (!strcmp(digits, "inf") || !strcmp(digits, "infinity")) {
        if (!allow_inf) return cli_fail(e, "%s: '%s' is not a finite number", flag, text);
        *out = *text == '-' ? -INFINITY : INFINITY;
        return 1;
    }
    /* strtod alone would also take hex, nan, leading spaces and a trailing part. */
    if (!*text || strspn(text, "+-.0123456789eE") != strlen(text))
        return cli_fail(e, "%s: '%s' is not a number", flag, shown(text, buf, sizeof buf));
    char *end;
    errno = 0;
    double x = strtod(text, &end);
    if (end == text || *end)
        return cli_fail(e, "%s: '%s' is not a number", flag, shown(text, buf, sizeof buf));
    /* ERANGE also flags an underflow, whose result (0 or a subnormal) is kept. */
    if (errno == ERANGE && fabs(x) > 1.0)
        return cli_fail(e, "%s: '%s' is beyond the range of a double", flag, shown(text, buf, sizeof buf));
    *out = x;
    return 1;
}

int cli_number_in(const char *flag, const char *text, double lo, double hi, enum cli_ends ends,
                  const char *unit, double *out, cli_error *e)
{
    double x;
    if (!cli_number(flag, text, 0, &x, e)) return 0;
    int below = (ends & CLI_OPEN_LOW) ? !(x > lo) : !(x >= lo);
    int above = (ends & CLI_OPEN_HIGH) ? !(x < hi) : !(x <= hi);
    if (below || above)
        return cli_fail(e, "%s: %s is outside %c%.6g, %.6g%c%s%s", flag, text,
                        (ends & CLI_OPEN_LOW) ? '(' : '[', lo, hi, (ends & CLI_OPEN_HIGH) ? ')' : ']',
                        unit && *unit ? " " : "", unit ? unit : "");
    *out = x;
    return 1;
}

int cli_count(const char *flag, const char *text, long long lo, long long hi, long long *out,
              cli_error *e)
{
    char buf[64];
    const char *digits = text + (*text == '+' || *text == '-');
    int whole = *digits && strspn(digits, "0123456789") == strlen(digits);
    errno = 0;
    char *end;
    long long x = whole ? strtoll(text, &end, 10) : 0;
    if (!whole || errno == ERANGE || x < lo || x > hi)
        return cli_fail(e, "%s: '%s' is not a whole number in [%lld, %lld]", flag,
                        shown(text, buf, sizeof buf), lo, hi);
    *out = x;
    return 1;
}

int cli_numbers(const char *flag, const char *text, int count, int allow_inf, double *out,
                cli_error *e)
{
    char buf[64];
    const char *at = text;
    for (int k = 0; k < count; ++k) {
        const char *comma = strchr(at, ',');
        size_t n = comma ? (size_t)(comma - at) : strlen(at);
        if ((k + 1 < count) != (comma != NULL) || n >= sizeof buf)
            return cli_fail(e, "%s needs %d comma-separated numbers, got '%s'", flag, count, text);
        memcpy(buf, at, n);
        buf[n] = '\0';
        if (!cli_number(flag, buf, allow_inf, &out[k], e)) return 0;
        at = comma ? comma + 1 : at + n;
    }
    return 1;
}

/* "A, B or C" into buf. */
static const char *listed(const char *const *words, int n, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int k = 0; k < n; ++k) {
        size_t used = strlen(buf);
        snprintf(buf + used, size - used, "%s%s", k == 0 ? "" : k + 1 < n ? ", " : " or ", words[k]);
    }
    return buf;
}

int cli_word(const char *flag, const char *text, const char *const *words, int n, int *out,
             cli_error *e)
{
    for (int k = 0; k < n; ++k)
        if (!strcmp(text, words[k])) {
            *out = k;
            return 1;
        }
    char all[256], buf[64];
    return cli_fail(e, "%s takes %s, not '%s'", flag, listed(words, n, all, sizeof all),
                    shown(text, buf, sizeof buf));
}

int cli_word_set(const char *flag, const char *text, const char *const *words, int n,
                 unsigned *out, cli_error *e)
{
    char all[256], item[64];
    unsigned bits = 0;
    const char *at = text;
    for (;;) {
        const char *comma = strchr(at, ',');
        size_t len = comma ? (size_t)(comma - at) : strlen(at);
        int found = -1;
        if (len < sizeof item) {
            memcpy(item, at, len);
            item[len] = '\0';
            for (int k = 0; k < n; ++k)
                if (!strcmp(item, words[k])) found = k;
        } else {
            snprintf(item, sizeof item, "%.40s...", at);
        }
        if (found < 0)
            return cli_fail(e, "%s: '%s' is not one of %s (comma-separated)", flag, item,
                            listed(words, n, all, sizeof all));
        if (bits & (1u << found))
            return cli_fail(e, "%s: '%s' is named twice", flag, item);
        bits |= 1u << found;
        if (!comma) break;
        at = comma + 1;
    }
    *out = bits;
    return 1;
}

void cli_unknown_option(const char *option, cli_error *e)
{
    char buf[64];
    cli_fail(e, "unknown option '%s' (--help lists the options)", shown(option, buf, sizeof buf));
}

void cli_missing_value(const char *option, cli_error *e)
{
    cli_fail(e, "%s needs a value (--help lists the options)", option);
}

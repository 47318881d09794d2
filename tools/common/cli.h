/* The command-line conventions every tool follows, and the one parser of option
 * values they share (README.md, "Command-line tools").
 *
 * Exit status: 0 success; 1 the run failed (an input missing or malformed, a
 * model refused, a write failed); 2 the command line is wrong (an unknown
 * option, a missing, malformed or out-of-range value, contradictory flags).
 * --help prints the usage to stdout and exits 0. A message names the flag and
 * the value, in the unit the flag takes. */
#ifndef MARSCHNER_TOOLS_CLI_H
#define MARSCHNER_TOOLS_CLI_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { CLI_EXIT_SUCCESS = 0, CLI_EXIT_FAILURE = 1, CLI_EXIT_USAGE = 2 };

/* Where a message goes: "FLAG: what is wrong". */
typedef struct cli_error {
    char text[512];
} cli_error;

/* Which ends of a range belong to it. */
enum cli_ends { CLI_CLOSED = 0, CLI_OPEN_LOW = 1, CLI_OPEN_HIGH = 2, CLI_OPEN = 3 };

/* A decimal number making up the whole of text: digits, one sign, a point, an
 * exponent (no hex, no nan, no spaces); "inf" and "-inf" only when allow_inf. A
 * value beyond the range of a double is refused (one below it, a subnormal, is
 * kept). Returns 1, or 0 with e set. */
int cli_number(const char *flag, const char *text, int allow_inf, double *out, cli_error *e);

/* A finite number in the range lo..hi with the given ends, in `unit` (a word
 * such as "degrees", or "" for none), which the message names. */
int cli_number_in(const char *flag, const char *text, double lo, double hi, enum cli_ends ends,
                  const char *unit, double *out, cli_error *e);

/* A whole decimal number in [lo, hi]. */
int cli_count(const char *flag, const char *text, long long lo, long long hi, long long *out,
              cli_error *e);

/* Exactly `count` comma-separated numbers, each as cli_number takes it. */
int cli_numbers(const char *flag, const char *text, int count, int allow_inf, double *out,
                cli_error *e);

/* One of `n` words; *out is its index. The message lists them. */
int cli_word(const char *flag, const char *text, const char *const *words, int n, int *out,
             cli_error *e);

/* A comma-separated list of the words (each at most once); bit k of *out set
 * for words[k]. At least one. */
int cli_word_set(const char *flag, const char *text, const char *const *words, int n,
                 unsigned *out, cli_error *e);

/* The messages of the option loop. */
void cli_unknown_option(const char *option, cli_error *e);
void cli_missing_value(const char *option, cli_error *e);

/* Sets e from a printf format; returns 0, so that a check can end with it. */
int cli_fail(cli_error *e, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#ifdef __cplusplus
}

#include <stdexcept>
#include <string>
#include <vector>

namespace marschner_tools {

// A command-line problem: the tool prints it and exits CLI_EXIT_USAGE.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The parsers above, throwing UsageError.
inline double number(const std::string &flag, const std::string &text, bool allow_inf = false)
{
    cli_error e;
    double x = 0;
    if (!cli_number(flag.c_str(), text.c_str(), allow_inf, &x, &e)) throw UsageError(e.text);
    return x;
}

inline double number_in(const std::string &flag, const std::string &text, double lo, double hi,
                        cli_ends ends, const char *unit)
{
    cli_error e;
    double x = 0;
    if (!cli_number_in(flag.c_str(), text.c_str(), lo, hi, ends, unit, &x, &e))
        throw UsageError(e.text);
    return x;
}

inline long long count(const std::string &flag, const std::string &text, long long lo, long long hi)
{
    cli_error e;
    long long x = 0;
    if (!cli_count(flag.c_str(), text.c_str(), lo, hi, &x, &e)) throw UsageError(e.text);
    return x;
}

inline std::vector<double> numbers(const std::string &flag, const std::string &text, int n,
                                   bool allow_inf = false)
{
    cli_error e;
    std::vector<double> out(static_cast<size_t>(n));
    if (!cli_numbers(flag.c_str(), text.c_str(), n, allow_inf, out.data(), &e))
        throw UsageError(e.text);
    return out;
}

inline int word(const std::string &flag, const std::string &text,
                const std::vector<const char *> &words)
{
    cli_error e;
    int k = 0;
    if (!cli_word(flag.c_str(), text.c_str(), words.data(), static_cast<int>(words.size()), &k, &e))
        throw UsageError(e.text);
    return k;
}

inline unsigned word_set(const std::string &flag, const std::string &text,
                         const std::vector<const char *> &words)
{
    cli_error e;
    unsigned bits = 0;
    if (!cli_word_set(flag.c_str(), text.c_str(), words.data(), static_cast<int>(words.size()),
                      &bits, &e))
        throw UsageError(e.text);
    return bits;
}

[[noreturn]] inline void unknown_option(const std::string &option)
{
    cli_error e;
    cli_unknown_option(option.c_str(), &e);
    throw UsageError(e.text);
}

[[noreturn]] inline void missing_value(const std::string &option)
{
    cli_error e;
    cli_missing_value(option.c_str(), &e);
    throw UsageError(e.text);
}

} // namespace marschner_tools
#endif

#endif /* MARSCHNER_TOOLS_CLI_H */

/* The hevlab command: subcommand table and shared option helpers. */
#ifndef CLI_H
#define CLI_H

#include <stdbool.h>

#include "host/util/host_error.h"

/* A subcommand: argv[0] is the subcommand word. Returns the process exit status. */
typedef struct {
    const char *name;    /* "cycle", "road", "bench", ... */
    const char *summary; /* one line for `hevlab --help` */
    int (*run)(int argc, char **argv);
} cli_command_t;

/* The table lives in host/cli/commands.c: one line per subcommand. */
extern const cli_command_t cli_commands[];

/* Prints "hevlab: message" on stderr. */
void cli_usage_message(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* cli_usage_message, then EXIT_BAD_INPUT as the expression's value: a macro, so that the status is
 * visible where it is returned (clang-tidy's analyzer took an unknown function's status for 0 and
 * followed paths that cannot happen). */
#define cli_usage_error(...) (cli_usage_message(__VA_ARGS__), EXIT_BAD_INPUT)
/* True if argv has -h or --help. */
bool cli_wants_help(int argc, char **argv);
/* Strict number parsing: the whole string must be a finite decimal number (host/util/decimal.h:
 * no blanks, no hexadecimal, no inf/nan). */
bool cli_parse_double(const char *s, double *out);
/* A whole number in [lo, hi] in cli_parse_double's syntax (no fraction, no truncation). */
bool cli_parse_long_in(const char *s, long lo, long hi, long *out);
/* A SOC window "LO,HI" (fractions): two numbers in cli_parse_double's syntax, 0 <= LO < HI <= 1. */
bool cli_parse_soc_window(const char *s, double *lo, double *hi);
/* A VCU parameter: "ID=VALUE" (val non-NULL) or "ID" (val NULL), the id a whole number 0..255 (a
 * wire uint8), the value one in the int32 range. 0, or a usage error "TOOL: OPT '...': ..." and
 * its exit status (2). Whether the setting takes that value is the caller's check. */
int cli_parse_param(const char *tool, const char *opt, const char *v, long *pid, long *val);

#endif

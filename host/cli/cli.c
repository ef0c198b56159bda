/* Shared helpers of the hevlab subcommands: usage errors, --help detection, strict numbers. */
#include "host/cli/cli.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/util/decimal.h"
#include "host/util/host_error.h"

int cli_usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("hevlab: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return EXIT_BAD_INPUT;
}

bool cli_wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            return true;
    return false;
}

bool cli_parse_double(const char *s, double *out)
{
    if (!s)
        return false;
    double v;
    const char *end = decimal_parse(s, &v);
    if (!end || *end != '\0' || !isfinite(v))
        return false;
    *out = v;
    return true;
}

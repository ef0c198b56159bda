/* Shared helpers of the hevlab subcommands: usage errors, --help detection, strict numbers. */
#include "host/cli/cli.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/util/decimal.h"
#include "host/util/host_error.h"

void cli_usage_message(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("hevlab: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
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

bool cli_parse_long_in(const char *s, long lo, long hi, long *out)
{
    double d;
    if (!cli_parse_double(s, &d) || d != floor(d) || d < (double)lo || d > (double)hi)
        return false;
    *out = (long)d;
    return true;
}

bool cli_parse_soc_window(const char *s, double *lo, double *hi)
{
    char buf[64];
    if (strlen(s) >= sizeof buf)
        return false;
    snprintf(buf, sizeof buf, "%s", s);
    char *comma = strchr(buf, ',');
    if (!comma)
        return false;
    *comma = '\0';
    return cli_parse_double(buf, lo) && cli_parse_double(comma + 1, hi) && *lo >= 0.0 &&
           *lo < *hi && *hi <= 1.0;
}

int cli_parse_param(const char *tool, const char *opt, const char *v, long *pid, long *val)
{
    char buf[64];
    if (strlen(v) >= sizeof buf)
        return cli_usage_error("%s: %s '%.40s...' is too long", tool, opt, v);
    snprintf(buf, sizeof buf, "%s", v);
    char *eq = strchr(buf, '=');
    if (val ? !eq : eq != NULL)
        return cli_usage_error("%s: %s needs ID%s (got '%s')", tool, opt, val ? "=VALUE" : "", v);
    if (eq)
        *eq = '\0';
    if (!cli_parse_long_in(buf, 0, 255, pid))
        return cli_usage_error("%s: %s '%s': the parameter id must be a whole number 0..255", tool,
                               opt, v);
    if (val && !cli_parse_long_in(eq + 1, INT32_MIN, INT32_MAX, val))
        return cli_usage_error("%s: %s '%s': the value must be a whole number in "
                               "[-2147483648, 2147483647] (scaled as docs/protocol-serial.md says)",
                               tool, opt, v);
    return 0;
}

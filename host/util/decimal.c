/* Strict decimal numbers (see decimal.h): strtod, but only on the decimal syntax. */
#include "host/util/decimal.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

const char *decimal_parse(const char *s, double *out)
{
    while (*s == ' ' || *s == '\t')
        s++;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || errno == ERANGE)
        return NULL;
    /* strtod has checked the grammar; a span of only these characters is a decimal number
     * (hexadecimal needs an x, inf and nan letters beyond e) */
    if (strspn(s, "0123456789+-.eE") < (size_t)(end - s))
        return NULL;
    *out = v;
    return end;
}

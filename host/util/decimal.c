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

const char *decimal_parse_whole(const char *s, unsigned long long max, unsigned long long *out)
{
    if (*s < '0' || *s > '9')
        return NULL;
    unsigned long long v = 0;
    for (; *s >= '0' && *s <= '9'; s++) {
        unsigned d = (unsigned)(*s - '0');
        if (d > max || v > (max - d) / 10u)
            return NULL;
        v = v * 10u + d;
    }
    *out = v;
    return s;
}

/* One case's result: figures as text, a one-line error. */
#include "host/sweep/sweep_result.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void sweep_result_clear(sweep_result_t *r)
{
    r->ok = true;
    r->error[0] = '\0';
    r->seconds = 0.0;
    r->count = 0;
}

void sweep_result_text(sweep_result_t *r, const char *name, const char *value)
{
    if (r->count >= SWEEP_MAX_FIGURES)
        return;
    snprintf(r->name[r->count], SWEEP_FIGURE_NAME, "%s", name);
    snprintf(r->value[r->count], SWEEP_FIGURE_VALUE, "%s", value);
    r->count++;
}

void sweep_result_num(sweep_result_t *r, const char *name, double value)
{
    char v[SWEEP_FIGURE_VALUE];
    snprintf(v, sizeof v, "%.9g", value);
    sweep_result_text(r, name, v);
}

void sweep_result_fail(sweep_result_t *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->error, sizeof r->error, fmt, ap);
    va_end(ap);
    for (char *c = r->error; *c; c++)
        if (*c == '\t' || *c == '\n' || *c == '\r')
            *c = ' ';
    r->ok = false;
}

/* The settings of each command a sweep may fix or vary (the options of hevlab road, bench sim, hev
 * sim). */
#ifndef SWEEP_OPTIONS_H
#define SWEEP_OPTIONS_H

#include <stdbool.h>
#include <stddef.h>

#include "host/sweep/sweep_file.h"

typedef struct {
    const char *name;         /* as written in the sweep file: "brake", "scale_max_mph" */
    unsigned commands;        /* 1 << sweep_command_t of the commands that have it */
    const char *const *words; /* the accepted words (NULL-terminated), or NULL for a number */
    double min, max;          /* a number: accepted range */
    bool whole;               /* a number: a whole one */
} sweep_option_t;

/* The option of a command by name, or NULL. */
const sweep_option_t *sweep_option_find(sweep_command_t cmd, const char *name);
/* "brake, repeat or scale_max_mph": the options of a command, for messages. */
void sweep_option_names(sweep_command_t cmd, char *out, size_t len);
/* True when value is acceptable for o; else false with the problem in msg. */
bool sweep_option_check(const sweep_option_t *o, const char *value, char *msg, size_t len);

#endif

/* The settings of each command a sweep may fix or vary: names, accepted words or ranges. */
#include "host/sweep/sweep_options.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host/util/ini_file.h"

#define ROAD (1u << SWEEP_CMD_ROAD)
#define BENCH (1u << SWEEP_CMD_BENCH)
#define HEV (1u << SWEEP_CMD_HEV)

static const char *const on_off[] = {"on", "off", NULL};
static const char *const bench_modes[] = {"drive-cycle", "driver", NULL};
static const char *const shafts[] = {"torsional", "rigid", NULL};
static const char *const hev_configs[] = {"electric", "series", "parallel", "split", NULL};

/* The ranges are those of the commands' own options (docs/cli.md). */
static const sweep_option_t options[] = {
    {"brake", ROAD | BENCH, on_off, 0, 0, false},
    {"repeat", ROAD | HEV, NULL, 1, 1000, true},
    {"scale_max_mph", ROAD, NULL, 1e-3, 300, false},
    {"mode", BENCH, bench_modes, 0, 0, false},
    {"feedforward", BENCH, on_off, 0, 0, false},
    {"period_ms", BENCH, NULL, 0.1, 50, false},
    {"duration_s", BENCH, NULL, 1e-3, 1e6, false},
    {"shaft", BENCH, shafts, 0, 0, false},
    {"config", HEV, hev_configs, 0, 0, false},
    {"scale_mph", HEV, NULL, 0, 200, false},
    {"soc0", HEV, NULL, 0, 1, false},
    {"cs_level", HEV, NULL, 0.05, 0.95, false},
};

const sweep_option_t *sweep_option_find(sweep_command_t cmd, const char *name)
{
    for (size_t i = 0; i < sizeof options / sizeof options[0]; i++)
        if ((options[i].commands & (1u << cmd)) && !strcmp(options[i].name, name))
            return &options[i];
    return NULL;
}

void sweep_option_names(sweep_command_t cmd, char *out, size_t len)
{
    size_t n = 0, k = 0, used = 0;
    for (size_t i = 0; i < sizeof options / sizeof options[0]; i++)
        n += (options[i].commands & (1u << cmd)) != 0;
    out[0] = '\0';
    for (size_t i = 0; i < sizeof options / sizeof options[0] && used < len; i++) {
        if (!(options[i].commands & (1u << cmd)))
            continue;
        const char *sep = k == 0 ? "" : k + 1 == n ? " or " : ", ";
        int w = snprintf(out + used, len - used, "%s%s", sep, options[i].name);
        if (w < 0)
            break;
        used += (size_t)w;
        k++;
    }
}

bool sweep_option_check(const sweep_option_t *o, const char *value, char *msg, size_t len)
{
    if (o->words) {
        for (const char *const *w = o->words; *w; w++)
            if (!strcmp(*w, value))
                return true;
        char names[160] = "";
        for (const char *const *w = o->words; *w; w++) {
            size_t u = strlen(names);
            snprintf(names + u, sizeof names - u, "%s%s",
                     w == o->words ? ""
                     : w[1]        ? ", "
                                   : " or ",
                     *w);
        }
        snprintf(msg, len, "%s '%s' is not %s", o->name, value, names);
        return false;
    }
    double x;
    if (!ini_parse_number(value, &x)) {
        snprintf(msg, len, "%s = '%s' is not a number", o->name, value);
        return false;
    }
    if (x < o->min || x > o->max) {
        snprintf(msg, len, "%s = %s is outside its range %g .. %g", o->name, value, o->min, o->max);
        return false;
    }
    if (o->whole && x != floor(x)) {
        snprintf(msg, len, "%s must be a whole number (got %s)", o->name, value);
        return false;
    }
    return true;
}

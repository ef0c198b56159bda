/* Source URIs: one table of schemes, each opening its source. */
#include "host/panel/panel_source.h"

#include <stdio.h>
#include <string.h>

static int open_hev(const char *rest, panel_source_t *out, char *err, size_t err_len)
{
    (void)rest;
    return panel_src_hev_open(out, err, err_len);
}

static int open_bench(const char *rest, panel_source_t *out, char *err, size_t err_len)
{
    (void)rest;
    return panel_src_bench_open(out, err, err_len);
}

static int open_serial(const char *rest, panel_source_t *out, char *err, size_t err_len)
{
    return panel_src_serial_open(rest, false, out, err, err_len);
}

static int open_pty(const char *rest, panel_source_t *out, char *err, size_t err_len)
{
    return panel_src_serial_open(rest, true, out, err, err_len);
}

static int open_bus(const char *rest, panel_source_t *out, char *err, size_t err_len)
{
    (void)out;
    snprintf(err, err_len,
             "--source bus:%.200s: not available yet (the HIL loop [hil] has not landed; "
             "use sim:bench)",
             rest);
    return -1;
}

static const struct {
    const char *scheme; /* with its colon */
    bool exact;         /* the whole URI (no argument) */
    int (*open)(const char *rest, panel_source_t *out, char *err, size_t err_len);
} schemes[] = {
    {"sim:hev", true, open_hev}, {"sim:bench", true, open_bench}, {"serial:", false, open_serial},
    {"pty:", false, open_pty},   {"bus:", false, open_bus},
};

int panel_source_open(const char *uri, panel_source_t *out, char *err, size_t err_len)
{
    memset(out, 0, sizeof *out);
    for (size_t i = 0; i < sizeof schemes / sizeof schemes[0]; i++) {
        size_t n = strlen(schemes[i].scheme);
        if (schemes[i].exact ? strcmp(uri, schemes[i].scheme) : strncmp(uri, schemes[i].scheme, n))
            continue;
        const char *rest = uri + n;
        if (!schemes[i].exact && !*rest) {
            snprintf(err, err_len, "--source %s needs a device or path after the colon", uri);
            return -1;
        }
        if (schemes[i].open(rest, out, err, err_len))
            return -1;
        out->uri = uri;
        return 0;
    }
    snprintf(err, err_len,
             "--source '%.200s' is unknown (sim:hev, sim:bench, serial:DEV, pty:PATH, bus:URI)",
             uri);
    return -1;
}

int panel_name_index(const char *const *names, const char *name)
{
    for (int i = 0; names && names[i]; i++)
        if (!strcmp(names[i], name))
            return i;
    return -1;
}

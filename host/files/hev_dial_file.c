/* Dial trace reader: strict numbers, increasing time, fractions in [0, 1], one-line errors. */
#include "host/files/hev_dial_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/util/input_file.h"

#define DIAL_MAX_POINTS 1000000u
#define DIAL_MAX_TIME_S 1e6 /* as cycle files: float times stay meaningful, runs end */

static int dial_fail(char *err, size_t len, const char *path, unsigned line, const char *what)
{
    snprintf(err, len, "%s:%u: %s", path, line, what);
    return -1;
}

static int dial_push(hev_dial_t *d, uint32_t *cap, float t, float v)
{
    if (d->count == *cap) {
        uint32_t n = *cap ? *cap * 2u : 256u;
        float *a = realloc(d->time_s, n * sizeof *a), *b;
        if (!a)
            return -1;
        d->time_s = a;
        b = realloc(d->dial_frac, n * sizeof *b);
        if (!b)
            return -1;
        d->dial_frac = b;
        *cap = n;
    }
    d->time_s[d->count] = t;
    d->dial_frac[d->count] = v;
    d->count++;
    return 0;
}

static const char *dial_row(hev_dial_t *d, uint32_t *cap, char *line)
{
    char *comma = strchr(line, ',');
    double t, v;
    if (!comma)
        return "expected 'time_s,dial_frac'";
    *comma = '\0';
    if (!cli_parse_double(line, &t) || !cli_parse_double(comma + 1, &v))
        return "not a number";
    if (v < 0.0 || v > 1.0)
        return "dial_frac outside [0, 1]";
    if (fabs(t) > DIAL_MAX_TIME_S)
        return "time_s beyond the 1e6 s limit";
    if (d->count == 0 && t != 0.0)
        return "the trace must start at time_s = 0";
    if (d->count && !(t > d->time_s[d->count - 1]))
        return "time_s not strictly increasing";
    if (d->count >= DIAL_MAX_POINTS || dial_push(d, cap, (float)t, (float)v) != 0)
        return "too many points";
    return NULL;
}

int hev_dial_load(const char *path, hev_dial_t *d, char *err, size_t err_len)
{
    memset(d, 0, sizeof *d);
    char open_why[128];
    FILE *f = input_file_open(path, open_why, sizeof open_why);
    if (!f) {
        snprintf(err, err_len, "%s: cannot open: %s", path, open_why);
        return -1;
    }
    char line[256];
    unsigned lineno = 0;
    uint32_t cap = 0;
    int header = 0, rc = 0;
    while (rc == 0 && fgets(line, sizeof line, f)) {
        lineno++;
        if (lineno == 1 && !strncmp(line, "\xef\xbb\xbf", 3))
            memmove(line, line + 3, strlen(line + 3) + 1); /* UTF-8 byte-order mark */
        if (!strchr(line, '\n') && !feof(f)) {
            rc = dial_fail(err, err_len, path, lineno, "line longer than 254 characters");
            break;
        }
        line[strcspn(line, "\r\n")] = '\0';
        if (!line[0] || line[0] == '#')
            continue;
        if (!header) {
            header = 1;
            if (strcmp(line, "time_s,dial_frac") != 0)
                rc = dial_fail(err, err_len, path, lineno, "expected header 'time_s,dial_frac'");
            continue;
        }
        const char *why = dial_row(d, &cap, line);
        if (why)
            rc = dial_fail(err, err_len, path, lineno, why);
    }
    int read_errno = ferror(f) ? (errno ? errno : EIO) : 0;
    fclose(f);
    if (rc == 0 && read_errno) {
        snprintf(err, err_len, "%s: cannot read: %s", path, strerror(read_errno));
        rc = -1;
    }
    if (rc == 0 && !header) {
        snprintf(err, err_len, "%s: empty file (no header 'time_s,dial_frac')", path);
        rc = -1;
    }
    if (rc == 0 && d->count < 2)
        rc = dial_fail(err, err_len, path, lineno, "need at least two samples");
    if (rc == 0 &&
        drive_cycle_init_array(&d->trace, d->time_s, d->dial_frac, d->count, 1.0f) != CORE_OK)
        rc = dial_fail(err, err_len, path, lineno, "invalid trace");
    if (rc != 0)
        hev_dial_free(d);
    return rc;
}

void hev_dial_free(hev_dial_t *d)
{
    free(d->time_s);
    free(d->dial_frac);
    d->time_s = d->dial_frac = NULL;
    d->count = 0;
}

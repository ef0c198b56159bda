/* Build tool (host): the drive-cycle reader of cycle_pack, with file:line errors. */
#include "firmware/tools/cycle_pack_read.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common/vehicle/cycle_code.h"

/* A whole number of the line at *p (strtod, then finite); 0 when it parses, -1 otherwise. */
static int parse_number(char **p, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(*p, &end);
    if (end == *p || errno != 0 || !isfinite(*x))
        return -1;
    *p = end;
    return 0;
}

int cycle_pack_read(const char *path, uint16_t *v, uint16_t *n, char *err, size_t err_len)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, err_len, "%s: %s", path, strerror(errno));
        return -1;
    }
    char line[256];
    unsigned lineno = 0;
    int rc = 0;
    *n = 0;
    while (rc == 0 && fgets(line, sizeof line, f)) {
        lineno++;
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            snprintf(err, err_len, "%s:%u: line longer than %zu characters", path, lineno,
                     sizeof line - 2);
            rc = -1;
            break;
        }
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
            line[--len] = '\0';
        if (lineno == 1) {
            if (strcmp(line, PACK_HEADER) != 0) {
                snprintf(err, err_len, "%s:1: header '%s' expected, found '%s'", path, PACK_HEADER,
                         line);
                rc = -1;
            }
            continue;
        }
        char *p = line;
        double t, mps;
        if (parse_number(&p, &t) != 0 || *p++ != ',' || parse_number(&p, &mps) != 0 || *p) {
            snprintf(err, err_len, "%s:%u: 'time_s,speed_mps' expected, found '%s'", path, lineno,
                     line);
            rc = -1;
        } else if (t != (double)*n) {
            snprintf(err, err_len, "%s:%u: time %g s, expected %u s (1 Hz from 0)", path, lineno, t,
                     (unsigned)*n);
            rc = -1;
        } else if (*n >= PACK_MAX_SAMPLES) {
            snprintf(err, err_len, "%s:%u: more than %u samples", path, lineno, PACK_MAX_SAMPLES);
            rc = -1;
        } else {
            double d = mps / CYCLE_IMAGE_MPS_PER_RAW;
            if (!(d >= 0.0) || d + 0.5 >= (double)CYCLE_CODE_VALUE_MAX + 1.0) {
                snprintf(err, err_len, "%s:%u: speed %g m/s outside 0..%.4f m/s", path, lineno, mps,
                         CYCLE_CODE_VALUE_MAX * CYCLE_IMAGE_MPS_PER_RAW);
                rc = -1;
            } else
                v[(*n)++] = (uint16_t)(d + 0.5);
        }
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, err_len, "%s: read error", path);
        rc = -1;
    }
    fclose(f);
    if (rc == 0 && *n < 2) {
        snprintf(err, err_len, "%s: %u samples, at least 2 needed", path, (unsigned)*n);
        rc = -1;
    }
    return rc;
}

/* OCV measurement CSV reader: header check, strict numbers, increasing SOC, one-line errors. */
#include "host/files/hev_ocv_csv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/util/input_file.h"

#define LINE_MAX_CHARS 256

static int fail(char *err, size_t len, const char *path, unsigned line, const char *what)
{
    snprintf(err, len, "%s:%u: %s", path, line, what);
    return -1;
}

static void strip(char *s)
{
    size_t n = strlen(s);
    while (n && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
}

/* Splits line at commas in place; returns the number of fields (at most max) or -1 if more. */
static int split_fields(char *line, char **field, int max)
{
    int n = 0;
    for (char *p = line;; p++) {
        if (n == max)
            return -1;
        field[n++] = p;
        p = strchr(p, ',');
        if (!p)
            return n;
        *p = '\0';
    }
}

/* The header: soc_frac first, then the voltage columns; picks the one to read (*col). */
static int parse_header(char *line, const char *column, hev_ocv_points_t *out, int *ncols, int *col,
                        char *why, size_t why_len)
{
    char *field[HEV_OCV_CSV_MAX_COLUMNS];
    int n = split_fields(line, field, HEV_OCV_CSV_MAX_COLUMNS);
    if (n < 2 || strcmp(field[0], "soc_frac") != 0) {
        snprintf(why, why_len,
                 "expected header 'soc_frac,<voltage column>[,...]' (at most %d columns)",
                 HEV_OCV_CSV_MAX_COLUMNS);
        return -1;
    }
    *ncols = n;
    *col = -1;
    if (!column && n > 2) {
        snprintf(why, why_len, "%d voltage columns: name one with --column (first: '%s')", n - 1,
                 field[1]);
        return -1;
    }
    for (int k = 1; k < n; k++)
        if (!column || !strcmp(field[k], column))
            *col = k;
    if (*col < 0) {
        snprintf(why, why_len, "no voltage column '%s'", column);
        return -1;
    }
    const char *vcol = field[*col];
    size_t len = strlen(vcol);
    if (!len) {
        snprintf(why, why_len, "empty column name");
        return -1;
    }
    out->per_cell = len > 9 && !strcmp(vcol + len - 9, "_per_cell");
    return 0;
}

static int parse_row(char *line, int ncols, int col, double *soc, double *v)
{
    char *field[HEV_OCV_CSV_MAX_COLUMNS];
    if (split_fields(line, field, HEV_OCV_CSV_MAX_COLUMNS) != ncols)
        return -1;
    return cli_parse_double(field[0], soc) && cli_parse_double(field[col], v) ? 0 : -1;
}

static int check_point(const hev_ocv_points_t *out, double soc, double v, const char **why)
{
    if (soc < 0.0 || soc > 1.0)
        *why = "soc_frac outside [0, 1]";
    else if (!(v > 0.0 && v < 1000.0))
        *why = "voltage outside (0, 1000) V";
    else if (out->count && !(soc > out->soc_frac[out->count - 1]))
        *why = "soc_frac not strictly increasing";
    else if (out->count >= HEV_OCV_CSV_MAX_POINTS)
        *why = "too many points (max 1000)";
    else
        return 0;
    return -1;
}

int hev_ocv_csv_load(const char *path, const char *column, hev_ocv_points_t *out, char *err,
                     size_t err_len)
{
    char open_why[128];
    FILE *f = input_file_open(path, open_why, sizeof open_why);
    if (!f) {
        snprintf(err, err_len, "%s: cannot open: %s", path, open_why);
        return -1;
    }
    char line[LINE_MAX_CHARS];
    unsigned lineno = 0;
    bool header = false;
    int ncols = 2, col = 1;
    out->count = 0;
    int rc = 0;
    while (rc == 0 && fgets(line, sizeof line, f)) {
        lineno++;
        if (lineno == 1 && !strncmp(line, "\xef\xbb\xbf", 3))
            memmove(line, line + 3, strlen(line + 3) + 1); /* UTF-8 byte-order mark */
        if (!strchr(line, '\n') && !feof(f)) {
            rc = fail(err, err_len, path, lineno, "line too long");
            break;
        }
        strip(line);
        if (!line[0] || line[0] == '#')
            continue;
        if (!header) {
            char why[160];
            if (parse_header(line, column, out, &ncols, &col, why, sizeof why) != 0)
                rc = fail(err, err_len, path, lineno, why);
            header = true;
            continue;
        }
        double soc, v;
        const char *why = ncols == 2 ? "expected two numbers 'soc_frac,voltage'"
                                     : "expected one number per header column";
        if (parse_row(line, ncols, col, &soc, &v) != 0 || check_point(out, soc, v, &why) != 0) {
            rc = fail(err, err_len, path, lineno, why);
            break;
        }
        out->soc_frac[out->count] = soc;
        out->voltage_v[out->count] = v;
        out->count++;
    }
    int read_errno = ferror(f) ? (errno ? errno : EIO) : 0;
    fclose(f);
    if (rc == 0 && read_errno) {
        snprintf(err, err_len, "%s: cannot read: %s", path, strerror(read_errno));
        return -1;
    }
    if (rc == 0 && !header) {
        snprintf(err, err_len, "%s: empty file (no header 'soc_frac,<voltage column>')", path);
        rc = -1;
    }
    return rc;
}

/* Numeric CSV tables with a header row: reader with file:line errors, column lookup, interpolation.
 */
#include "host/util/trace_csv.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/util/decimal.h"
#include "host/util/input_file.h"

#define CSV_MAX_COLS 64
#define CSV_MAX_LINE 4096

static void chomp(char *s)
{
    size_t n = strlen(s);
    while (n && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' '))
        s[--n] = '\0';
}

static int parse_header(csv_table_t *t, char *line)
{
    char *save = NULL;
    for (char *tok = strtok_r(line, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (t->cols >= CSV_MAX_COLS)
            return -1;
        while (*tok == ' ')
            tok++;
        t->names[t->cols] = strdup(tok);
        if (!t->names[t->cols])
            return -1;
        t->cols++;
    }
    return t->cols ? 0 : -1;
}

static int parse_row(const csv_table_t *t, char *line, double *out)
{
    size_t c = 0;
    const char *p = line;
    while (c < t->cols) {
        double v;
        const char *end = decimal_parse(p, &v);
        if (!end || !isfinite(v))
            return -1;
        out[c++] = v;
        while (*end == ' ')
            end++;
        if (c < t->cols) {
            if (*end != ',')
                return -1;
            p = end + 1;
        } else if (*end != '\0') {
            return -1;
        }
    }
    return 0;
}

int csv_table_read(const char *path, csv_table_t *t, char *err, size_t err_len)
{
    memset(t, 0, sizeof *t);
    char why[128];
    FILE *f = input_file_open(path, why, sizeof why);
    if (!f) {
        snprintf(err, err_len, "%s: cannot open (%s)", path, why);
        return -1;
    }
    t->names = calloc(CSV_MAX_COLS, sizeof *t->names);
    size_t cap = 0;
    char line[CSV_MAX_LINE];
    int lineno = 0, rc = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (lineno == 1 && !strncmp(line, "\xef\xbb\xbf", 3))
            memmove(line, line + 3, strlen(line + 3) + 1); /* UTF-8 byte-order mark */
        bool cut = !strchr(line, '\n');
        if (cut && !feof(f)) {
            snprintf(err, err_len, "%s:%d: line too long", path, lineno);
            rc = -1;
            break;
        }
        chomp(line);
        if (cut && t->cols && line[0] != '#' && line[0] != '\0') {
            t->cut_line = lineno; /* the last line, without its newline: not read */
            break;
        }
        if (line[0] == '#' || line[0] == '\0')
            continue;
        if (!t->cols) {
            if (parse_header(t, line)) {
                snprintf(err, err_len, "%s:%d: bad header (1 to %d comma-separated names)", path,
                         lineno, CSV_MAX_COLS);
                rc = -1;
                break;
            }
            continue;
        }
        if (t->rows == cap) {
            cap = cap ? 2 * cap : 1024;
            double *nd = realloc(t->data, cap * t->cols * sizeof *nd);
            if (!nd) {
                snprintf(err, err_len, "%s:%d: out of memory", path, lineno);
                rc = -1;
                break;
            }
            t->data = nd;
        }
        if (parse_row(t, line, t->data + t->rows * t->cols)) {
            snprintf(err, err_len, "%s:%d: expected %zu finite numbers separated by commas", path,
                     lineno, t->cols);
            rc = -1;
            break;
        }
        t->rows++;
    }
    int read_errno = ferror(f) ? (errno ? errno : EIO) : 0;
    fclose(f);
    if (rc == 0 && read_errno) {
        snprintf(err, err_len, "%s: cannot read: %s", path, strerror(read_errno));
        rc = -1;
    }
    if (rc == 0 && !t->cols) {
        snprintf(err, err_len, "%s: empty file (no header line)", path);
        rc = -1;
    }
    if (rc == 0 && t->rows < 2) {
        snprintf(err, err_len, "%s:%d: fewer than 2 data rows%s", path, lineno,
                 t->cut_line ? " (the last line has no newline and is not read)" : "");
        rc = -1;
    }
    if (rc)
        csv_table_free(t);
    return rc;
}

int csv_table_column(const csv_table_t *t, const char *name)
{
    for (size_t i = 0; i < t->cols; i++)
        if (!strcmp(t->names[i], name))
            return (int)i;
    return -1;
}

int csv_table_cut_note(const csv_table_t *t, const char *path, char *note, size_t note_len)
{
    if (!t->cut_line)
        return 0;
    snprintf(note, note_len,
             "%s:%d: the last line has no newline (a run killed mid-row leaves one): not read",
             path, t->cut_line);
    return 1;
}

void csv_table_free(csv_table_t *t)
{
    if (t->names)
        for (size_t i = 0; i < t->cols; i++)
            free(t->names[i]);
    free(t->names);
    free(t->data);
    memset(t, 0, sizeof *t);
}

double csv_table_interp(const csv_table_t *t, int col_x, int col_y, double x, size_t *cursor)
{
    size_t n = t->rows;
    if (x <= csv_table_at(t, 0, col_x))
        return csv_table_at(t, 0, col_y);
    if (x >= csv_table_at(t, n - 1, col_x))
        return csv_table_at(t, n - 1, col_y);
    size_t i = *cursor < n - 1 ? *cursor : 0;
    if (csv_table_at(t, i, col_x) > x)
        i = 0;
    while (i + 1 < n - 1 && csv_table_at(t, i + 1, col_x) <= x)
        i++;
    *cursor = i;
    double x0 = csv_table_at(t, i, col_x), x1 = csv_table_at(t, i + 1, col_x);
    double y0 = csv_table_at(t, i, col_y), y1 = csv_table_at(t, i + 1, col_y);
    return x1 > x0 ? y0 + (y1 - y0) * (x - x0) / (x1 - x0) : y1;
}

/* CSV log -> .xlsx with libxlsxwriter in constant-memory mode (rows written in order). */
#include "host/panel/panel_xlsx.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <xlsxwriter.h>

#define XLSX_LINE_MAX 4096
#define XLSX_ROWS_MAX 1048575u /* Excel's sheet limit, header row excluded */

static void put_meta(lxw_worksheet *run, lxw_row_t row, const char *line, lxw_format *bold)
{
    const char *colon = strchr(line, ':');
    char key[128] = "";
    if (colon && (size_t)(colon - line) < sizeof key) {
        memcpy(key, line, (size_t)(colon - line));
        key[colon - line] = '\0';
        worksheet_write_string(run, row, 0, key, bold);
        worksheet_write_string(run, row, 1, colon[1] == ' ' ? colon + 2 : colon + 1, NULL);
    } else {
        worksheet_write_string(run, row, 0, line, NULL);
    }
}

static void put_row(lxw_worksheet *log, lxw_row_t row, char *line, lxw_format *bold)
{
    lxw_col_t col = 0;
    for (char *field = line, *next; field; field = next, col++) {
        next = strchr(field, ',');
        if (next)
            *next++ = '\0';
        if (row == 0) {
            worksheet_write_string(log, row, col, field, bold);
            continue;
        }
        char *end;
        double v = strtod(field, &end);
        if (*field && *end == '\0')
            worksheet_write_number(log, row, col, v, NULL);
        else if (*field)
            worksheet_write_string(log, row, col, field, NULL);
    }
}

int panel_xlsx_from_csv(const char *csv_path, const char *xlsx_path, char *err, size_t err_len)
{
    FILE *in = fopen(csv_path, "r");
    if (!in)
        return snprintf(err, err_len, "%s: cannot open: %s", csv_path, strerror(errno)), -1;
    lxw_workbook_options opt = {.constant_memory = LXW_TRUE, .tmpdir = NULL};
    lxw_workbook *wb = workbook_new_opt(xlsx_path, &opt);
    if (!wb) {
        fclose(in);
        return snprintf(err, err_len, "%s: cannot create the workbook", xlsx_path), -1;
    }
    lxw_worksheet *log = workbook_add_worksheet(wb, "log");
    lxw_worksheet *run = workbook_add_worksheet(wb, "run");
    lxw_format *bold = workbook_add_format(wb);
    format_set_bold(bold);
    char line[XLSX_LINE_MAX];
    lxw_row_t log_row = 0, meta_row = 0;
    int rc = 0;
    while (fgets(line, sizeof line, in)) {
        size_t n = strlen(line);
        if (n && line[n - 1] != '\n' && !feof(in)) {
            rc =
                (snprintf(err, err_len, "%s: a line longer than %d bytes", csv_path, XLSX_LINE_MAX),
                 -1);
            break;
        }
        while (n && (line[n - 1] == '\n' || line[n - 1] == '\r'))
            line[--n] = '\0';
        if (line[0] == '#')
            put_meta(run, meta_row++, line[1] == ' ' ? line + 2 : line + 1, bold);
        else if (n && log_row <= XLSX_ROWS_MAX)
            put_row(log, log_row++, line, bold);
    }
    fclose(in);
    lxw_error e = workbook_close(wb);
    if (rc == 0 && e != LXW_NO_ERROR)
        rc = (snprintf(err, err_len, "%s: %s", xlsx_path, lxw_strerror(e)), -1);
    if (rc)
        remove(xlsx_path);
    return rc;
}

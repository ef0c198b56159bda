/* A run's CSV log as an Excel workbook (libxlsxwriter): a "log" sheet with the rows, a "run" sheet
 * with the metadata. */
#ifndef PANEL_XLSX_H
#define PANEL_XLSX_H

#include <stddef.h>

/* Writes xlsx_path from the panel log csv_path (metadata "# key: value" lines, a header, numeric
 * rows; an empty field becomes an empty cell). 0, or -1 with one line in err. */
int panel_xlsx_from_csv(const char *csv_path, const char *xlsx_path, char *err, size_t err_len);

#endif

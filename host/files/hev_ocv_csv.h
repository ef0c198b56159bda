/* Reader of OCV-vs-SOC measurement CSV files (soc_frac, voltage) for `hevlab ocv-fit`. */
#ifndef HEV_OCV_CSV_H
#define HEV_OCV_CSV_H

#include <stdbool.h>
#include <stddef.h>

#define HEV_OCV_CSV_MAX_POINTS 1000

typedef struct {
    size_t count;
    double soc_frac[HEV_OCV_CSV_MAX_POINTS];
    double voltage_v[HEV_OCV_CSV_MAX_POINTS]; /* as written in the file */
    bool per_cell;                            /* header's voltage column ends in "_per_cell" */
} hev_ocv_points_t;

#define HEV_OCV_CSV_MAX_COLUMNS 16

/* Header line "soc_frac,<voltage column>[,<voltage column>...]" then one row per point with as
 * many numbers; '#' comments and blank lines skipped. column: the voltage column to read, or NULL
 * when the file has exactly one. SOC in [0,1] strictly increasing, voltage in (0, 1000) V. On
 * error returns -1 with "FILE:LINE: problem" in err. */
int hev_ocv_csv_load(const char *path, const char *column, hev_ocv_points_t *out, char *err,
                     size_t err_len);

#endif

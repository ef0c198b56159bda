/* `hevlab sweep report DIR`: the best cases by a figure, and that figure against a parameter (PNG).
 */
#ifndef SWEEP_REPORT_H
#define SWEEP_REPORT_H

#include <stdbool.h>
#include <stddef.h>

typedef struct {
    const char *dir;
    const char *x; /* a varied parameter to plot against (NULL: no plot) */
    const char
        *y;      /* a figure (NULL: kwh_per_mi for road, energy_wh.net for bench, fuel_g for hev) */
    size_t best; /* rows to print */
    bool maximise; /* the largest figure is best (default: the smallest) */
} sweep_report_opts_t;

/* Prints the best cases (their parameters and the figure); with x, writes DIR/Y_vs_X.png through
 * gnuplot (one point per ok case). Exit status (2: not a sweep, unknown x or y). */
int sweep_report_run(const sweep_report_opts_t *o);

#endif

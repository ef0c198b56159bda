/* Runs gnuplot on a script to make PNG plots (gnuplot-nox, pngcairo or png terminal). */
#ifndef PLOT_H
#define PLOT_H

#include <stddef.h>

/* Writes `script` to gnuplot's stdin. The script sets its own output file; it should start with
 * plot_png_terminal() (the best PNG terminal this gnuplot has). Returns 0, or -1 with a one-line
 * message in err (gnuplot missing, or it exited non-zero). */
int plot_run(const char *script, char *err, size_t err_len);

/* "set terminal pngcairo size W,H" if available, else "set terminal png size W,H". */
const char *plot_png_terminal(void);

#endif

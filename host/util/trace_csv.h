/* Numeric CSV tables with a header row (traces): read, find a column, interpolate. */
#ifndef TRACE_CSV_H
#define TRACE_CSV_H

#include <stddef.h>

typedef struct {
    size_t rows, cols;
    char **names; /* cols column names */
    double *data; /* rows x cols, row-major */
    int cut_line; /* the line number of a last line without its newline, not read; 0 = none */
} csv_table_t;

/* Reads FILE: lines starting with '#' are comments, the first other line is the header, every
 * further line has cols finite numbers. A last line without its newline is not read (a writer
 * killed mid-row leaves one: it may parse and still be cut inside a number): its number is in
 * cut_line, for the caller's note (csv_table_cut_note). Returns 0, or -1 with "FILE:LINE:
 * problem" in err. */
int csv_table_read(const char *path, csv_table_t *t, char *err, size_t err_len);
/* Column index of `name`, or -1. */
int csv_table_column(const csv_table_t *t, const char *name);
static inline double csv_table_at(const csv_table_t *t, size_t row, int col)
{
    return t->data[row * t->cols + (size_t)col];
}
void csv_table_free(csv_table_t *t);
/* When t->cut_line: writes "FILE:LINE: ..." (the line not read, why) to note; returns 1, else 0. */
int csv_table_cut_note(const csv_table_t *t, const char *path, char *note, size_t note_len);

/* Linear interpolation of column y against column x (x non-decreasing), held beyond the ends.
 * *cursor remembers the last segment: monotonic queries cost O(1). */
double csv_table_interp(const csv_table_t *t, int col_x, int col_y, double x, size_t *cursor);

#endif

/* Rows of a text file written whole: gathered in a buffer, written in one piece when it is full and
 * at least once a second. */
#ifndef ROW_WRITER_H
#define ROW_WRITER_H

#include <stddef.h>
#include <stdio.h>

/* So a run killed at any instant (kill -9) leaves a file of whole rows, up to the rows of its
 * last second of wall time: the stream is made unbuffered and receives only whole rows, one
 * fwrite (one write(2)) per buffer. 64 KiB hold about 400 bench rows or 800 hev rows. */
#define ROW_WRITER_BYTES 65536u
#define ROW_WRITER_PERIOD_S 1.0 /* longest time a finished row waits in the buffer */

typedef struct {
    FILE *f;
    char buf[ROW_WRITER_BYTES];
    size_t len;
    double last_write_s; /* CLOCK_MONOTONIC */
    int err_no;          /* 0, or errno of the failed write (the writer then drops every row) */
} row_writer_t;

/* Takes f (just opened for writing) and makes it unbuffered. */
void row_writer_init(row_writer_t *w, FILE *f);
/* Appends one or more whole lines (fmt ends in \n); writes the buffer first when they would not
 * fit, and after them when ROW_WRITER_PERIOD_S has passed since the last write. 0, or -1 once
 * a write failed (err_no). */
int row_writer_printf(row_writer_t *w, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Writes what is buffered. 0 or -1 (err_no). */
int row_writer_flush(row_writer_t *w);

#endif

/* Rows written whole (see row_writer.h): a row buffer in front of an unbuffered stream. */
#include "host/sink/row_writer.h"

#include <errno.h>
#include <stdarg.h>
#include <time.h>

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void row_writer_init(row_writer_t *w, FILE *f)
{
    w->f = f;
    w->len = 0;
    w->err_no = 0;
    w->last_write_s = mono_s();
    setvbuf(f, NULL, _IONBF, 0);
}

int row_writer_flush(row_writer_t *w)
{
    if (w->err_no)
        return -1;
    w->last_write_s = mono_s();
    if (w->len == 0)
        return 0;
    errno = 0;
    size_t n = fwrite(w->buf, 1, w->len, w->f);
    if (n != w->len) {
        w->err_no = errno ? errno : EIO;
        return -1;
    }
    w->len = 0;
    return 0;
}

int row_writer_printf(row_writer_t *w, const char *fmt, ...)
{
    if (w->err_no)
        return -1;
    for (int attempt = 0; attempt < 2; attempt++) {
        size_t room = sizeof w->buf - w->len;
        va_list ap;
        va_start(ap, fmt);
        int n = vsnprintf(w->buf + w->len, room, fmt, ap);
        va_end(ap);
        if (n < 0) {
            w->err_no = EINVAL;
            return -1;
        }
        if ((size_t)n < room) {
            w->len += (size_t)n;
            if (mono_s() - w->last_write_s >= ROW_WRITER_PERIOD_S)
                return row_writer_flush(w);
            return 0;
        }
        /* the rows do not fit behind the buffered ones: write those, then try again */
        if (attempt == 0 && row_writer_flush(w))
            return -1;
    }
    w->err_no = EMSGSIZE; /* one row longer than the buffer */
    return -1;
}

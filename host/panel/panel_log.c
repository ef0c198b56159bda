/* CSV run log: rows collected in a buffer and written whole with write(2), so a killed run leaves
 * whole rows. */
#include "host/panel/panel_log.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/panel/panel_signals.h"

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static int write_all(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t k = write(fd, p, n);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            return -1;
        p += k;
        n -= (size_t)k;
    }
    return 0;
}

static void flush_rows(panel_log_t *l)
{
    if (l->len && !l->err_no && write_all(l->fd, l->buf, l->len))
        l->err_no = errno ? errno : EIO;
    l->len = 0;
    l->last_flush_ns = mono_ns();
}

/* Appends text (whole lines) to the buffer, writing first when it would not fit. */
static void append(panel_log_t *l, const char *text, size_t n)
{
    if (l->len + n > PANEL_LOG_BUF_BYTES)
        flush_rows(l);
    if (n > PANEL_LOG_BUF_BYTES)
        return;
    memcpy(l->buf + l->len, text, n);
    l->len += n;
}

void panel_log_note(panel_log_t *l, const char *key, const char *value)
{
    char line[512];
    int n = snprintf(line, sizeof line, "# %s: %s\n", key, value);
    if (n > 0)
        append(l, line, (size_t)n < sizeof line ? (size_t)n : sizeof line - 1);
}

int panel_log_open(panel_log_t *l, const char *path, sample_kind_t kind,
                   const panel_log_meta_t *meta, size_t meta_count, char *err, size_t err_len)
{
    memset(l, 0, sizeof *l);
    l->kind = kind;
    l->buf = malloc(PANEL_LOG_BUF_BYTES);
    if (!l->buf) {
        snprintf(err, err_len, "%s: out of memory", path);
        return -1;
    }
    l->fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (l->fd < 0) {
        snprintf(err, err_len, "%s: cannot create: %s", path, strerror(errno));
        free(l->buf);
        l->buf = NULL;
        return -1;
    }
    panel_log_note(l, "hevlab panel log", PANEL_HEVLAB_VERSION);
    for (size_t i = 0; i < meta_count; i++)
        panel_log_note(l, meta[i].key, meta[i].value);
    char header[2048];
    size_t n = panel_signals_header(kind, header, sizeof header);
    append(l, header, n);
    flush_rows(l);
    if (l->err_no) {
        snprintf(err, err_len, "%s: write failed: %s", path, strerror(l->err_no));
        close(l->fd);
        free(l->buf);
        l->buf = NULL;
        return -1;
    }
    return 0;
}

static int log_put(void *ctx, const sample_t *s)
{
    panel_log_t *l = ctx;
    if (l->err_no)
        return -1;
    char row[2048];
    size_t n = panel_signals_row(s, row, sizeof row);
    if (s->kind != l->kind || n == 0)
        return 0;
    append(l, row, n);
    l->rows++;
    if (mono_ns() - l->last_flush_ns >= PANEL_LOG_FLUSH_NS)
        flush_rows(l);
    return l->err_no ? -1 : 0;
}

static int log_close(void *ctx, char *err, size_t err_len)
{
    panel_log_t *l = ctx;
    if (!l->buf)
        return 0;
    flush_rows(l);
    int rc = 0;
    if (close(l->fd) && !l->err_no)
        l->err_no = errno;
    if (l->err_no) {
        snprintf(err, err_len, "run log: write failed: %s", strerror(l->err_no));
        rc = -1;
    }
    free(l->buf);
    l->buf = NULL;
    return rc;
}

sample_sink_t panel_log_bind(panel_log_t *l)
{
    return (sample_sink_t){.ctx = l, .name = "panel log", .put = log_put, .close = log_close};
}

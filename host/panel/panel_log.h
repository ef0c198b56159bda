/* The run log of the panel: CSV with metadata lines and units in the header, flushed at whole rows
 * every second. */
#ifndef PANEL_LOG_H
#define PANEL_LOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "host/sink/sample_sink.h"

#define PANEL_LOG_META_MAX 16
#define PANEL_LOG_FLUSH_NS 1000000000LL /* whole rows reach the file at least this often */
#define PANEL_LOG_BUF_BYTES (64u * 1024u)
/* hevlab has no release number yet: the log names the format and the program. */
#define PANEL_HEVLAB_VERSION "hevlab 0.1-dev (panel log format 1)"

/* One "# key: value" line at the top of the file. */
typedef struct {
    const char *key, *value;
} panel_log_meta_t;

typedef struct {
    int fd;
    sample_kind_t kind;
    char *buf; /* complete rows not yet written */
    size_t len;
    int64_t last_flush_ns;
    uint64_t rows;
    int err_no; /* the first failed write (0 = none): further rows are dropped */
} panel_log_t;

/* Creates path (refuses to replace a file) and writes the metadata lines, then the header of
 * the kind's signals (host/panel/panel_signals). 0, or -1 with "PATH: problem" in err. */
int panel_log_open(panel_log_t *l, const char *path, sample_kind_t kind,
                   const panel_log_meta_t *meta, size_t meta_count, char *err, size_t err_len);
/* The log as a sink: put() adds one row and writes the buffered rows once a second (or when
 * the buffer is full); close() writes the rest and closes the file. */
sample_sink_t panel_log_bind(panel_log_t *l);
/* Appends a trailing "# key: value" line (how the run ended) before close. */
void panel_log_note(panel_log_t *l, const char *key, const char *value);

#endif

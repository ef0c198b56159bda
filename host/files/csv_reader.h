/* Strict CSV reader (RFC 4180: commas, double-quoted fields, "" escapes): whole file, size limits,
 * file:line:column errors. */
#ifndef CSV_READER_H
#define CSV_READER_H

#include <stddef.h>

#define CSV_MAX_FILE_BYTES (8u << 20) /* 8 MiB: FASTSim's 68-vehicle database is ~60 kB */
#define CSV_MAX_RECORDS 20000
#define CSV_MAX_FIELDS 512 /* per record */
#define CSV_MAX_FIELD_BYTES 8192

typedef struct {
    const char *text; /* unquoted, NUL-terminated (inside the table's buffer) */
    int line, column; /* where the field starts (1-based; column in bytes) */
} csv_field_t;

typedef struct {
    size_t count;
    csv_field_t *fields;
    int line; /* first line of the record */
} csv_record_t;

typedef struct {
    const char *path;
    size_t count; /* records, the header included */
    csv_record_t *records;
    char *text; /* owned storage of every field */
    csv_field_t *field_store;
} csv_table_t;

/* Reads path whole. Blank lines are skipped; a UTF-8 byte-order mark is skipped; CR LF and LF
 * both end a record; a quoted field may hold commas, quotes ("") and line breaks. Refused with
 * "PATH:LINE:COLUMN: problem" in err, returning -1: cannot open or read, a NUL byte, the file
 * over CSV_MAX_FILE_BYTES, more than CSV_MAX_RECORDS records or CSV_MAX_FIELDS fields, a field
 * over CSV_MAX_FIELD_BYTES, a quote inside an unquoted field, text after a closing quote, a
 * quoted field never closed (reported where it opened). 0 on success (free with csv_free). */
int csv_read(const char *path, csv_table_t *out, char *err, size_t err_len);

void csv_free(csv_table_t *t);

#endif

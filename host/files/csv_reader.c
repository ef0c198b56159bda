/* Strict CSV reader: RFC 4180 fields, limits, errors naming file:line:column. */
#include "host/files/csv_reader.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/util/input_file.h"

typedef struct {
    const char *path;
    char *err;
    size_t err_len;
} ctx_t;

static int fail(const ctx_t *c, int line, int col, const char *msg)
{
    if (line > 0)
        snprintf(c->err, c->err_len, "%s:%d:%d: %s", c->path, line, col, msg);
    else
        snprintf(c->err, c->err_len, "%s: %s", c->path, msg);
    return -1;
}

/* Reads the whole file into a NUL-terminated buffer (*len bytes). */
static char *slurp(const ctx_t *c, size_t *len)
{
    char why[160];
    FILE *f = input_file_open(c->path, why, sizeof why);
    if (!f) {
        snprintf(c->err, c->err_len, "%s: cannot open: %s", c->path, why);
        return NULL;
    }
    /* grown as the file is read (64 KiB, doubling): an 8 MiB buffer for every file held the fuzz
     * target at 9 files/s under ASan; one more byte than the limit shows a file over it */
    size_t cap = 64u << 10, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap || ferror(f) || cap > CSV_MAX_FILE_BYTES)
            break;
        size_t next = 2 * cap > CSV_MAX_FILE_BYTES ? CSV_MAX_FILE_BYTES + 1u : 2 * cap;
        char *grown = realloc(buf, next + 1);
        if (!grown) {
            free(buf);
            buf = NULL;
        } else {
            buf = grown;
            cap = next;
        }
    }
    if (!buf) {
        fclose(f);
        fail(c, 0, 0, "out of memory");
        return NULL;
    }
    int read_err = ferror(f) ? errno : 0;
    fclose(f);
    if (read_err) {
        snprintf(c->err, c->err_len, "%s: cannot read: %s", c->path, strerror(read_err));
        free(buf);
        return NULL;
    }
    if (n > CSV_MAX_FILE_BYTES) {
        snprintf(c->err, c->err_len, "%s: larger than %u bytes (a CSV reader limit)", c->path,
                 CSV_MAX_FILE_BYTES);
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

int csv_read(const char *path, csv_table_t *out, char *err, size_t err_len)
{
    *out = (csv_table_t){.path = path};
    ctx_t c = {path, err, err_len};
    size_t len;
    char *in = slurp(&c, &len);
    if (!in)
        return -1;
    if (memchr(in, '\0', len)) {
        size_t at = (size_t)((char *)memchr(in, '\0', len) - in);
        int line = 1, col = 1;
        for (size_t i = 0; i < at; i++, col++)
            if (in[i] == '\n') {
                line++;
                col = 0;
            }
        free(in);
        return fail(&c, line, col, "NUL byte (not a text file)");
    }
    /* Output text is never longer than the input (quotes and separators become NULs). */
    char *text = malloc(len + 1);
    size_t fields_cap = 1024, records_cap = 64;
    csv_field_t *fields = malloc(fields_cap * sizeof *fields);
    size_t *rec_first = malloc(records_cap * sizeof *rec_first);
    int *rec_line = malloc(records_cap * sizeof *rec_line);
    size_t nfields = 0, nrec = 0;
    int rc = -1;
    if (!text || !fields || !rec_first || !rec_line) {
        fail(&c, 0, 0, "out of memory");
        goto done;
    }
    size_t i = 0, o = 0;
    int line = 1, col = 1;
    if (len >= 3 && (unsigned char)in[0] == 0xEF && (unsigned char)in[1] == 0xBB &&
        (unsigned char)in[2] == 0xBF) {
        i = 3; /* UTF-8 byte-order mark */
    }
    while (i < len) {
        /* a record: skip a blank line */
        if (in[i] == '\n' || (in[i] == '\r' && i + 1 < len && in[i + 1] == '\n')) {
            i += in[i] == '\r' ? 2 : 1;
            line++;
            col = 1;
            continue;
        }
        if (nrec == CSV_MAX_RECORDS) {
            fail(&c, line, col, "more than 20000 records (a CSV reader limit)");
            goto done;
        }
        if (nrec == records_cap) {
            records_cap *= 2;
            size_t *rf = realloc(rec_first, records_cap * sizeof *rf);
            int *rl = rf ? realloc(rec_line, records_cap * sizeof *rl) : NULL;
            if (rf)
                rec_first = rf;
            if (rl)
                rec_line = rl;
            if (!rf || !rl) {
                fail(&c, 0, 0, "out of memory");
                goto done;
            }
        }
        rec_first[nrec] = nfields;
        rec_line[nrec] = line;
        nrec++;
        size_t in_record = 0;
        for (;;) { /* one field */
            if (in_record == CSV_MAX_FIELDS) {
                fail(&c, line, col, "more than 512 fields in a record (a CSV reader limit)");
                goto done;
            }
            if (nfields == fields_cap) {
                fields_cap *= 2;
                csv_field_t *nf = realloc(fields, fields_cap * sizeof *nf);
                if (!nf) {
                    fail(&c, 0, 0, "out of memory");
                    goto done;
                }
                fields = nf;
            }
            csv_field_t *fd = &fields[nfields++];
            in_record++;
            fd->line = line;
            fd->column = col;
            fd->text = (const char *)(uintptr_t)o; /* offset until the buffer is final */
            size_t start = o;
            if (i < len && in[i] == '"') {
                int open_line = line, open_col = col;
                i++;
                col++;
                for (;;) {
                    if (i >= len) {
                        fail(&c, open_line, open_col, "quoted field is never closed");
                        goto done;
                    }
                    char ch = in[i];
                    if (ch == '"') {
                        if (i + 1 < len && in[i + 1] == '"') {
                            text[o++] = '"';
                            i += 2;
                            col += 2;
                        } else {
                            i++;
                            col++;
                            break;
                        }
                    } else {
                        text[o++] = ch;
                        i++;
                        if (ch == '\n') {
                            line++;
                            col = 1;
                        } else {
                            col++;
                        }
                    }
                    if (o - start > CSV_MAX_FIELD_BYTES) {
                        fail(&c, fd->line, fd->column,
                             "field longer than 8192 bytes (a CSV reader limit)");
                        goto done;
                    }
                }
                if (i < len && in[i] != ',' && in[i] != '\n' &&
                    !(in[i] == '\r' && i + 1 < len && in[i + 1] == '\n')) {
                    fail(&c, line, col, "text after the closing quote of a field");
                    goto done;
                }
            } else {
                while (i < len && in[i] != ',' && in[i] != '\n' &&
                       !(in[i] == '\r' && i + 1 < len && in[i + 1] == '\n')) {
                    if (in[i] == '"') {
                        fail(&c, line, col,
                             "quote inside an unquoted field (quote the whole field)");
                        goto done;
                    }
                    text[o++] = in[i++];
                    col++;
                    if (o - start > CSV_MAX_FIELD_BYTES) {
                        fail(&c, fd->line, fd->column,
                             "field longer than 8192 bytes (a CSV reader limit)");
                        goto done;
                    }
                }
            }
            text[o++] = '\0';
            if (i < len && in[i] == ',') {
                i++;
                col++;
                continue;
            }
            /* end of the record: LF, CR LF or the end of the file */
            if (i < len) {
                i += in[i] == '\r' ? 2 : 1;
                line++;
                col = 1;
            }
            break;
        }
    }
    out->records = malloc((nrec ? nrec : 1) * sizeof *out->records);
    if (!out->records) {
        fail(&c, 0, 0, "out of memory");
        goto done;
    }
    for (size_t f = 0; f < nfields; f++)
        fields[f].text = text + (size_t)(uintptr_t)fields[f].text;
    for (size_t r = 0; r < nrec; r++) {
        size_t end = r + 1 < nrec ? rec_first[r + 1] : nfields;
        out->records[r] = (csv_record_t){
            .count = end - rec_first[r], .fields = fields + rec_first[r], .line = rec_line[r]};
    }
    out->count = nrec;
    out->text = text;
    out->field_store = fields;
    text = NULL;
    fields = NULL;
    rc = 0;
done:
    free(in);
    free(text);
    free(fields);
    free(rec_first);
    free(rec_line);
    if (rc != 0) {
        free(out->records);
        *out = (csv_table_t){.path = path};
    }
    return rc;
}

void csv_free(csv_table_t *t)
{
    if (!t)
        return;
    free(t->records);
    free(t->text);
    free(t->field_store);
    *t = (csv_table_t){0};
}

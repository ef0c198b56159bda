/* Strict INI reading shared by the parameter-file loaders (inih with counted lines). */
#include "host/util/ini_file.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/files/cycle_file.h"

int ini_file_fail(ini_file_t *f, const char *fmt, ...)
{
    if (!f->failed) {
        char msg[320];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, sizeof msg, fmt, ap);
        va_end(ap);
        snprintf(f->err, f->err_len, "%s:%d: %s", f->path, f->line, msg);
        f->failed = true;
        f->fail_line = f->line;
    }
    return 0;
}

bool ini_parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    double d = strtod(s, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    if (end == s || *end || errno == ERANGE || !isfinite(d))
        return false;
    *out = d;
    return true;
}

/* What the reader keeps beyond ini_file_t (which is the first member, so the handlers' pointer
 * converts back): the keys seen so far, the indentation of the current line, the read error. */
typedef struct {
    ini_file_t f;
    char **seen;     /* "section\nname" of every key so far, malloc'd */
    int *seen_line;
    size_t seen_count, seen_cap;
    bool indented;   /* the current line starts with a blank (inih: a continuation line) */
    int read_errno;  /* fgets failed with this (e.g. EISDIR), 0 if not */
} ini_reader_t;

static char *read_line(char *str, int num, void *stream)
{
    ini_reader_t *r = stream;
    ini_file_t *f = &r->f;
    errno = 0;
    char *s = fgets(str, num, f->file);
    if (!s) {
        if (ferror(f->file))
            r->read_errno = errno ? errno : EIO;
        return NULL;
    }
    f->line++;
    /* inih would parse the rest of an over-long line as the next line: refuse it here. */
    if (!strchr(s, '\n') && !feof(f->file)) {
        ini_file_fail(f, "line longer than %d characters", num - 2);
        return NULL;
    }
    r->indented = s[0] == ' ' || s[0] == '\t';
    return s;
}

/* Remembers section/name; false when the key was already given (its first line in *first). */
static bool remember_key(ini_reader_t *r, const char *section, const char *name, int *first)
{
    size_t len = strlen(section) + strlen(name) + 2;
    for (size_t i = 0; i < r->seen_count; i++) {
        const char *k = r->seen[i];
        size_t sl = strlen(section);
        if (!strncmp(k, section, sl) && k[sl] == '\n' && !strcmp(k + sl + 1, name)) {
            *first = r->seen_line[i];
            return false;
        }
    }
    if (r->seen_count == r->seen_cap) {
        size_t cap = r->seen_cap ? 2 * r->seen_cap : 64;
        char **ns = realloc(r->seen, cap * sizeof *ns);
        if (ns)
            r->seen = ns;
        int *nl = realloc(r->seen_line, cap * sizeof *nl);
        if (nl)
            r->seen_line = nl;
        if (!ns || !nl)
            return true; /* out of memory: no duplicate check for the rest */
        r->seen_cap = cap;
    }
    char *k = malloc(len);
    if (!k)
        return true;
    snprintf(k, len, "%s\n%s", section, name);
    r->seen[r->seen_count] = k;
    r->seen_line[r->seen_count] = r->f.line;
    r->seen_count++;
    return true;
}

static int dispatch(void *user, const char *section, const char *name, const char *value)
{
    ini_reader_t *r = user;
    ini_file_t *f = &r->f;
    if (f->failed)
        return 0;
    if (r->indented)
        return ini_file_fail(f, "indented line (continuation lines are not supported: start '%s' "
                                "and every key in the first column)", name);
    int first = 0;
    if (!remember_key(r, section, name, &first))
        return ini_file_fail(f, "duplicate key '%s' in [%s] (first given on line %d)", name,
                             section, first);
    return f->on_key(f, section, name, value);
}

int ini_file_read(const char *path, ini_key_fn on_key, void *user, char *err, size_t err_len)
{
    ini_reader_t r = {.f = {.path = path, .user = user, .err = err, .err_len = err_len,
                            .on_key = on_key}};
    ini_file_t *f = &r.f;
    f->file = fopen(path, "r");
    if (!f->file) {
        snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    int rc = ini_parse_stream(read_line, &r, dispatch, &r);
    fclose(f->file);
    for (size_t i = 0; i < r.seen_count; i++)
        free(r.seen[i]);
    free(r.seen);
    free(r.seen_line);
    if (r.read_errno) {
        snprintf(err, err_len, "%s: cannot read: %s", path, strerror(r.read_errno));
        return -1;
    }
    /* inih goes on after a syntax error: report whichever problem comes first in the file. */
    if (rc > 0 && (!f->failed || rc < f->fail_line)) {
        snprintf(err, err_len, "%s:%d: not valid INI syntax (expected [section] or key = value)",
                 path, rc);
        return -1;
    }
    if (f->failed)
        return -1;
    if (rc != 0) {
        snprintf(err, err_len, "%s: cannot read the file", path);
        return -1;
    }
    return 0;
}

void ini_file_resolve(const char *path_or_name, const char *subdir, char *out, size_t len)
{
    if (strchr(path_or_name, '/') || strchr(path_or_name, '.') || access(path_or_name, R_OK) == 0)
        snprintf(out, len, "%s", path_or_name);
    else
        snprintf(out, len, "%s/%s/%s.ini", hevlab_data_dir(), subdir, path_or_name);
}

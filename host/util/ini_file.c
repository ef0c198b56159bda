/* Strict INI reading shared by the parameter-file loaders (inih with counted lines) and their typed
 * key tables. */
#include "host/util/ini_file.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "host/files/cycle_file.h"
#include "host/util/decimal.h"
#include "host/util/input_file.h"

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
    double d;
    const char *end = decimal_parse(s, &d);
    if (!end)
        return false;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end || !isfinite(d))
        return false;
    *out = d;
    return true;
}

/* What the reader keeps beyond ini_file_t (which is the first member, so the handlers' pointer
 * converts back): the keys seen so far, the indentation of the current line, the read error. */
typedef struct {
    ini_file_t f;
    char **seen; /* "section\nname" of every key so far, malloc'd */
    int *seen_line;
    size_t seen_count, seen_cap;
    bool indented;  /* the current line starts with a blank (inih: a continuation line) */
    int read_errno; /* fgets failed with this (e.g. EISDIR), 0 if not */
    size_t keys;    /* key = value lines given */
} ini_reader_t;

static char *read_line(char *str, int num, void *stream)
{
    ini_reader_t *r = stream;
    ini_file_t *f = &r->f;
    errno = 0;
    memset(str, 1, (size_t)num); /* no NUL: the last NUL after fgets is the one it wrote */
    char *s = fgets(str, num, f->file);
    if (!s) {
        if (ferror(f->file))
            r->read_errno = errno ? errno : EIO;
        return NULL;
    }
    f->line++;
    /* A NUL byte inside the line would end it early for everything below (it read as an
     * over-long line). */
    int end = num - 1;
    while (end > 0 && s[end] != '\0')
        end--;
    if ((size_t)end > strlen(s)) {
        ini_file_fail(f, "binary data (NUL byte) in the line");
        return NULL;
    }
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
        return ini_file_fail(f,
                             "indented line (continuation lines are not supported: start '%s' "
                             "and every key in the first column)",
                             name);
    int first = 0;
    r->keys++;
    if (!remember_key(r, section, name, &first))
        return ini_file_fail(f, "duplicate key '%s' in [%s] (first given on line %d)", name,
                             section, first);
    return f->on_key(f, section, name, value);
}

int ini_file_read(const char *path, ini_key_fn on_key, void *user, char *err, size_t err_len)
{
    ini_reader_t r = {
        .f = {.path = path, .user = user, .err = err, .err_len = err_len, .on_key = on_key}};
    ini_file_t *f = &r.f;
    char why[128];
    f->file = input_file_open(path, why, sizeof why);
    if (!f->file) {
        snprintf(err, err_len, "%s: cannot open: %s", path, why);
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
    if (r.keys == 0) {
        /* an empty file (or one of blanks and comments) is a mistake, not "all defaults" */
        snprintf(err, err_len, "%s: no key = value line in the file (empty?)", path);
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

/* ---- Typed key tables ---- */

typedef struct {
    const ini_table_t *t;
    char *base;
    unsigned marks;
    bool *given; /* per row */
} table_ctx_t;

static const ini_name_t bool_names[] = {{"true", 1}, {"false", 0}, {NULL, 0}};

static bool same(const ini_table_t *t, const char *a, const char *b)
{
    return t->nocase ? !strcasecmp(a, b) : !strcmp(a, b);
}

static int issue(ini_file_t *f, ini_problem_t problem, const char *section, const char *name,
                 const char *value, const ini_key_t *k)
{
    const table_ctx_t *c = f->user;
    ini_issue_t is = {problem, section, name, value, k};
    char msg[320];
    (c->t->message ? c->t->message : ini_table_message)(&is, msg, sizeof msg);
    return ini_file_fail(f, "%s", msg);
}

static const ini_name_t *names_of(const ini_key_t *k)
{
    return k->names ? k->names : k->type == INI_BOOL ? bool_names : NULL;
}

static int store_number(ini_file_t *f, const ini_key_t *k, void *dst, const char *section,
                        const char *name, const char *value)
{
    double x;
    if (!ini_parse_number(value, &x))
        return issue(f, INI_NOT_NUMBER, section, name, value, k);
    if (x < k->min || x > k->max)
        return issue(f, INI_OUT_OF_RANGE, section, name, value, k);
    bool whole = k->type == INI_INT || k->type == INI_LONG || k->type == INI_U32;
    if (whole && x != floor(x))
        return issue(f, INI_NOT_WHOLE, section, name, value, k);
    if (k->store) {
        k->store(dst, x);
        return 1;
    }
    switch (k->type) {
    case INI_FLOAT:
        *(float *)dst = (float)x;
        break;
    case INI_INT:
        *(int *)dst = (int)x;
        break;
    case INI_LONG:
        *(long *)dst = (long)x;
        break;
    case INI_U32:
        *(uint32_t *)dst = (uint32_t)x;
        break;
    default:
        *(double *)dst = x;
        break;
    }
    return 1;
}

static int store_value(ini_file_t *f, const ini_key_t *k, const char *section, const char *name,
                       const char *value)
{
    const table_ctx_t *c = f->user;
    void *dst = c->base + k->offset;
    switch (k->type) {
    case INI_CUSTOM:
        return k->parse(f, k, c->base, value);
    case INI_BOOL:
    case INI_ENUM:
        for (const ini_name_t *n = names_of(k); n && n->name; n++) {
            if (!same(c->t, n->name, value))
                continue;
            if (k->type == INI_BOOL)
                *(bool *)dst = n->value != 0;
            else
                *(int *)dst = n->value;
            return 1;
        }
        return issue(f, INI_BAD_NAME, section, name, value, k);
    case INI_STRING:
        if (strlen(value) + 1 > k->size)
            return issue(f, INI_TOO_LONG, section, name, value, k);
        memcpy(dst, value, strlen(value) + 1);
        return 1;
    default:
        return store_number(f, k, dst, section, name, value);
    }
}

static int table_on_key(ini_file_t *f, const char *section, const char *name, const char *value)
{
    table_ctx_t *c = f->user;
    const ini_table_t *t = c->t;
    for (const char *const *s = t->skip_sections; s && *s; s++)
        if (!strcasecmp(*s, section))
            return 1;
    if (!*section)
        return t->skip_unknown_sections ? 1 : issue(f, INI_NO_SECTION, section, name, value, NULL);
    bool section_known = false;
    for (size_t i = 0; i < t->count; i++) {
        const ini_key_t *k = &t->keys[i];
        if (!same(t, k->section, section))
            continue;
        section_known = true;
        if (!same(t, k->key, name))
            continue;
        int rc = store_value(f, k, section, name, value);
        if (rc) {
            c->marks |= k->mark;
            c->given[i] = true;
        }
        return rc;
    }
    if (!section_known)
        return t->skip_unknown_sections ? 1
                                        : issue(f, INI_UNKNOWN_SECTION, section, name, value, NULL);
    return issue(f, INI_UNKNOWN_KEY, section, name, value, NULL);
}

int ini_table_read(const char *path, const ini_table_t *t, void *base, unsigned *marks, char *err,
                   size_t err_len)
{
    table_ctx_t c = {.t = t, .base = base, .given = calloc(t->count + 1, sizeof(bool))};
    if (!c.given) {
        snprintf(err, err_len, "%s: out of memory", path);
        return -1;
    }
    int rc = ini_file_read(path, table_on_key, &c, err, err_len);
    for (size_t i = 0; rc == 0 && i < t->count; i++) {
        const ini_key_t *k = &t->keys[i];
        if ((k->flags & INI_REQUIRED) && !c.given[i]) {
            ini_issue_t is = {INI_MISSING, k->section, k->key, NULL, k};
            char msg[320];
            (t->message ? t->message : ini_table_message)(&is, msg, sizeof msg);
            /* cppcheck-suppress uninitvar ; the message function writes msg (through a pointer) */
            snprintf(err, err_len, "%s: %s", path, msg);
            rc = -1;
        }
    }
    free(c.given);
    if (marks)
        *marks |= c.marks;
    return rc;
}

void ini_table_names(const ini_key_t *k, char *out, size_t len)
{
    size_t n = 0, used = 0;
    const ini_name_t *names = names_of(k);
    while (names && names[n].name)
        n++;
    out[0] = '\0';
    for (size_t i = 0; i < n && used < len; i++) {
        const char *sep = i == 0 ? "" : i + 1 == n ? " or " : ", ";
        int w = snprintf(out + used, len - used, "%s%s", sep, names[i].name);
        if (w < 0)
            break;
        used += (size_t)w;
    }
}

void ini_table_message(const ini_issue_t *is, char *msg, size_t len)
{
    const ini_key_t *k = is->key;
    char names[160];
    switch (is->problem) {
    case INI_NO_SECTION:
        snprintf(msg, len, "key '%s' before any [section]", is->name);
        break;
    case INI_UNKNOWN_SECTION:
        snprintf(msg, len, "unknown section [%s]", is->section);
        break;
    case INI_UNKNOWN_KEY:
        snprintf(msg, len, "unknown key '%s' in [%s]", is->name, is->section);
        break;
    case INI_NOT_NUMBER:
        snprintf(msg, len, "%s = '%s' is not a number", is->name, is->value);
        break;
    case INI_OUT_OF_RANGE:
        snprintf(msg, len, "%s is outside its range %g .. %g", is->name, k->min, k->max);
        break;
    case INI_NOT_WHOLE:
        snprintf(msg, len, "%s must be a whole number (got %s)", is->name, is->value);
        break;
    case INI_BAD_NAME:
        ini_table_names(k, names, sizeof names);
        snprintf(msg, len, "%s.%s '%s' is not %s", is->section, is->name, is->value, names);
        break;
    case INI_TOO_LONG:
        snprintf(msg, len, "%s is longer than %zu characters", is->name, k->size - 1);
        break;
    case INI_MISSING:
        snprintf(msg, len, "missing key '%s' in [%s]", is->name, is->section);
        break;
    }
}

/* Strict INI reading shared by the parameter-file loaders (inih with counted lines). */
#include "ini_file.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cycle_file.h"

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

static char *read_line(char *str, int num, void *stream)
{
    ini_file_t *f = stream;
    char *r = fgets(str, num, f->file);
    if (r)
        f->line++;
    return r;
}

static int dispatch(void *user, const char *section, const char *name, const char *value)
{
    ini_file_t *f = user;
    if (f->failed)
        return 0;
    return f->on_key(f, section, name, value);
}

int ini_file_read(const char *path, ini_key_fn on_key, void *user, char *err, size_t err_len)
{
    ini_file_t f = {.path = path, .user = user, .err = err, .err_len = err_len, .on_key = on_key};
    f.file = fopen(path, "r");
    if (!f.file) {
        snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    int rc = ini_parse_stream(read_line, &f, dispatch, &f);
    fclose(f.file);
    /* inih goes on after a syntax error: report whichever problem comes first in the file. */
    if (rc > 0 && (!f.failed || rc < f.fail_line)) {
        snprintf(err, err_len, "%s:%d: not valid INI syntax (expected [section] or key = value)",
                 path, rc);
        return -1;
    }
    if (f.failed)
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

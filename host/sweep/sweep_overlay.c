/* INI text overlay: replace or add key lines per section, keep every other line as it is. */
#include "host/sweep/sweep_overlay.h"

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "host/sweep/sweep_file.h"

int sweep_overlay_read(const char *path, char **text, char *err, size_t err_len)
{
    *text = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    char *buf = malloc(SWEEP_OVERLAY_MAX_BYTES + 1);
    size_t n = buf ? fread(buf, 1, SWEEP_OVERLAY_MAX_BYTES + 1, f) : 0;
    bool bad = !buf || ferror(f);
    fclose(f);
    if (bad || n > SWEEP_OVERLAY_MAX_BYTES) {
        snprintf(err, err_len, "%s: %s", path,
                 !buf  ? "out of memory"
                 : bad ? "cannot read"
                       : "larger than 1 MiB");
        free(buf);
        return -1;
    }
    buf[n] = '\0';
    *text = buf;
    return 0;
}

typedef struct {
    char *s;
    size_t len, cap;
    bool oom;
} text_t;

static void put(text_t *t, const char *s, size_t n)
{
    if (t->oom)
        return;
    if (!t->s || t->len + n + 1 > t->cap) {
        size_t cap = (t->len + n + 1) * 2;
        char *ns = realloc(t->s, cap);
        if (!ns) {
            t->oom = true;
            return;
        }
        t->s = ns;
        t->cap = cap;
    }
    memcpy(t->s + t->len, s, n);
    t->len += n;
    t->s[t->len] = '\0';
}

static void puts_t(text_t *t, const char *s)
{
    put(t, s, strlen(s));
}

/* The section part of "section.key" equals sec (len bytes), without case. */
static bool in_section(const char *name, const char *sec, size_t len)
{
    const char *dot = strchr(name, '.');
    return dot && (size_t)(dot - name) == len && !strncasecmp(name, sec, len);
}

static void add_missing(text_t *t, const sweep_kv_t *kv, size_t n, bool *used, const char *sec,
                        size_t len)
{
    for (size_t i = 0; i < n; i++) {
        if (used[i] || !in_section(kv[i].name, sec, len))
            continue;
        puts_t(t, strchr(kv[i].name, '.') + 1);
        puts_t(t, " = ");
        puts_t(t, kv[i].value);
        puts_t(t, "\n");
        used[i] = true;
    }
}

char *sweep_overlay_apply(const char *base, const sweep_kv_t *kv, size_t n)
{
    text_t t = {0};
    bool used[SWEEP_MAX_PARAMS] = {false};
    if (n > SWEEP_MAX_PARAMS)
        return NULL;
    const char *sec = "";
    size_t sec_len = 0;
    bool have_sec = false;
    for (const char *line = base; *line;) {
        const char *eol = strchr(line, '\n');
        size_t ll = eol ? (size_t)(eol - line) + 1 : strlen(line);
        const char *p = line;
        while (p < line + ll && (*p == ' ' || *p == '\t'))
            p++;
        if (*p == '[') {
            if (have_sec)
                add_missing(&t, kv, n, used, sec, sec_len);
            const char *close = memchr(p, ']', ll - (size_t)(p - line));
            sec = p + 1;
            sec_len = close ? (size_t)(close - sec) : 0;
            have_sec = true;
            put(&t, line, ll);
            if (!eol)
                puts_t(&t, "\n");
            line += ll;
            continue;
        }
        const char *eq = memchr(p, '=', ll - (size_t)(p - line));
        bool replaced = false;
        if (have_sec && eq && *p != ';' && *p != '#') {
            const char *kend = eq;
            while (kend > p && (kend[-1] == ' ' || kend[-1] == '\t'))
                kend--;
            for (size_t i = 0; i < n && !replaced; i++) {
                const char *key = strchr(kv[i].name, '.');
                if (!key || !in_section(kv[i].name, sec, sec_len) ||
                    strlen(key + 1) != (size_t)(kend - p) ||
                    strncasecmp(key + 1, p, (size_t)(kend - p)))
                    continue;
                if (!used[i]) {
                    puts_t(&t, key + 1);
                    puts_t(&t, " = ");
                    puts_t(&t, kv[i].value);
                    puts_t(&t, "\n");
                }
                used[i] = true; /* a repeated line is the loader's to refuse: drop ours */
                replaced = true;
            }
        }
        if (!replaced) {
            put(&t, line, ll);
            if (!eol)
                puts_t(&t, "\n");
        }
        line += ll;
    }
    if (have_sec)
        add_missing(&t, kv, n, used, sec, sec_len);
    for (size_t i = 0; i < n; i++) {
        if (used[i])
            continue;
        const char *dot = strchr(kv[i].name, '.');
        if (!dot)
            continue;
        puts_t(&t, "\n[");
        put(&t, kv[i].name, (size_t)(dot - kv[i].name));
        puts_t(&t, "]\n");
        add_missing(&t, kv, n, used, kv[i].name, (size_t)(dot - kv[i].name));
    }
    if (!t.s && !t.oom)
        puts_t(&t, "");
    if (t.oom) {
        free(t.s);
        return NULL;
    }
    return t.s;
}

FILE *sweep_overlay_create(const char *path, char *tmp, size_t tmp_len, char *err, size_t err_len)
{
    snprintf(tmp, tmp_len, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f)
        snprintf(err, err_len, "%s: cannot write: %s", tmp, strerror(errno));
    return f;
}

int sweep_overlay_commit(FILE *f, const char *tmp, const char *path, char *err, size_t err_len)
{
    bool ok = !ferror(f);
    ok = fclose(f) == 0 && ok;
    if (!ok || rename(tmp, path) != 0) {
        snprintf(err, err_len, "%s: cannot write: %s", path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

int sweep_overlay_write(const char *path, const char *text, char *err, size_t err_len)
{
    char tmp[PATH_MAX + 8];
    FILE *f = sweep_overlay_create(path, tmp, sizeof tmp, err, err_len);
    if (!f)
        return -1;
    fputs(text, f);
    return sweep_overlay_commit(f, tmp, path, err, err_len);
}

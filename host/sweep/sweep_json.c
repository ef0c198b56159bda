/* A small recursive-descent JSON reader that flattens an object's number leaves into figures. */
#include "host/sweep/sweep_json.h"

#include <stdbool.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    const char *p;
    const char *const *skip;
    sweep_result_t *r;
    bool bad;
} jr_t;

static void ws(jr_t *j)
{
    while (*j->p == ' ' || *j->p == '\n' || *j->p == '\t' || *j->p == '\r')
        j->p++;
}

/* A string into out (escapes kept as their letter; names here are plain). */
static void string(jr_t *j, char *out, size_t len)
{
    size_t n = 0;
    if (*j->p != '"') {
        j->bad = true;
        return;
    }
    j->p++;
    while (*j->p && *j->p != '"') {
        if (*j->p == '\\' && j->p[1])
            j->p++;
        if (out && n + 1 < len)
            out[n++] = *j->p;
        j->p++;
    }
    if (out)
        out[n] = '\0';
    if (*j->p != '"')
        j->bad = true;
    else
        j->p++;
}

static bool skipped(const jr_t *j, const char *key)
{
    for (const char *const *s = j->skip; s && *s; s++)
        if (!strcmp(*s, key))
            return true;
    return false;
}

static void value(jr_t *j, const char *path, int depth);

static void object(jr_t *j, const char *path, int depth)
{
    j->p++; /* { */
    ws(j);
    if (*j->p == '}') {
        j->p++;
        return;
    }
    while (!j->bad) {
        ws(j);
        char key[SWEEP_FIGURE_NAME], name[SWEEP_FIGURE_NAME * 2];
        string(j, key, sizeof key);
        ws(j);
        if (j->bad || *j->p != ':') {
            j->bad = true;
            return;
        }
        j->p++;
        ws(j);
        snprintf(name, sizeof name, "%s%s%s", path, *path ? "." : "", key);
        value(j, skipped(j, key) ? NULL : name, depth + 1);
        ws(j);
        if (*j->p == ',') {
            j->p++;
            continue;
        }
        if (*j->p == '}') {
            j->p++;
            return;
        }
        j->bad = true;
    }
}

static void value(jr_t *j, const char *path, int depth)
{
    if (depth > 16) {
        j->bad = true;
        return;
    }
    ws(j);
    char c = *j->p;
    if (c == '{') {
        if (path)
            object(j, path, depth);
        else { /* skipped: walk it without figures */
            const char *const *keep = j->skip;
            sweep_result_t *r = j->r;
            j->r = NULL;
            object(j, "", depth);
            j->r = r;
            j->skip = keep;
        }
    } else if (c == '[') {
        j->p++;
        ws(j);
        if (*j->p == ']') {
            j->p++;
            return;
        }
        sweep_result_t *r = j->r;
        j->r = NULL;
        while (!j->bad) {
            value(j, NULL, depth + 1);
            ws(j);
            if (*j->p == ',') {
                j->p++;
                continue;
            }
            if (*j->p == ']')
                j->p++;
            else
                j->bad = true;
            break;
        }
        j->r = r;
    } else if (c == '"') {
        string(j, NULL, 0);
    } else if (!strncmp(j->p, "true", 4) || !strncmp(j->p, "false", 5)) {
        bool t = c == 't';
        j->p += t ? 4 : 5;
        if (path && j->r)
            sweep_result_text(j->r, path, t ? "1" : "0");
    } else if (!strncmp(j->p, "null", 4)) {
        j->p += 4;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
        const char *s = j->p;
        while (*j->p && strchr("+-0123456789.eE", *j->p))
            j->p++;
        char num[SWEEP_FIGURE_VALUE];
        size_t n = (size_t)(j->p - s) < sizeof num - 1 ? (size_t)(j->p - s) : sizeof num - 1;
        memcpy(num, s, n);
        num[n] = '\0';
        if (path && j->r)
            sweep_result_text(j->r, path, num);
    } else {
        j->bad = true;
    }
}

int sweep_json_figures(const char *text, const char *const *skip, sweep_result_t *r, char *msg,
                       size_t len)
{
    jr_t j = {.p = text, .skip = skip, .r = r};
    ws(&j);
    if (*j.p != '{') {
        snprintf(msg, len, "not a JSON object");
        return -1;
    }
    object(&j, "", 0);
    if (j.bad) {
        snprintf(msg, len, "not valid JSON near character %ld", (long)(j.p - text));
        return -1;
    }
    return 0;
}

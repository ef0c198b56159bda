/* Minimal streaming JSON writer (objects, arrays, numbers, strings) with correct escaping. */
#include "host/util/json_out.h"

#include <math.h>

static void sep(json_out_t *j)
{
    if (j->need_comma[j->depth])
        fputc(',', j->f);
    j->need_comma[j->depth] = true;
}

/* Length of the valid UTF-8 sequence at p (1-4), or 0 if it is not valid UTF-8. */
static int utf8_len(const unsigned char *p)
{
    int n = p[0] < 0x80                    ? 1
            : p[0] >= 0xC2 && p[0] <= 0xDF ? 2
            : p[0] >= 0xE0 && p[0] <= 0xEF ? 3
            : p[0] >= 0xF0 && p[0] <= 0xF4 ? 4
                                           : 0;
    for (int i = 1; i < n; i++)
        if ((p[i] & 0xC0) != 0x80)
            return 0;
    return n;
}

/* A JSON string: quotes, backslashes and control characters escaped; bytes that are not UTF-8
 * (a file name can hold anything) become U+FFFD, so the output always parses. */
static void put_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        int n = utf8_len(p);
        if (n == 0) {
            fputs("\\ufffd", f);
            p++;
        } else if (*p == '"' || *p == '\\') {
            fprintf(f, "\\%c", *p);
            p++;
        } else if (*p < 0x20) {
            fprintf(f, "\\u%04x", *p);
            p++;
        } else {
            fwrite(p, 1, (size_t)n, f);
            p += n;
        }
    }
    fputc('"', f);
}

static void key(json_out_t *j, const char *k)
{
    sep(j);
    if (k) {
        put_string(j->f, k);
        fputc(':', j->f);
    }
}

void json_begin(json_out_t *j, FILE *f)
{
    j->f = f;
    j->depth = 0;
    for (int i = 0; i < 16; i++)
        j->need_comma[i] = false;
    fputc('{', f);
}

void json_end(json_out_t *j)
{
    fputs("}\n", j->f);
}

static void open_nested(json_out_t *j, const char *k, char c)
{
    key(j, k);
    fputc(c, j->f);
    if (j->depth < 15)
        j->depth++;
    j->closer[j->depth] = c == '{' ? '}' : ']';
    j->need_comma[j->depth] = false;
}

void json_key_object(json_out_t *j, const char *k)
{
    open_nested(j, k, '{');
}

void json_key_array(json_out_t *j, const char *k)
{
    open_nested(j, k, '[');
}

void json_close(json_out_t *j)
{
    fputc(j->depth > 0 ? j->closer[j->depth] : '}', j->f);
    if (j->depth > 0)
        j->depth--;
}

void json_num(json_out_t *j, const char *k, double value)
{
    key(j, k);
    if (isfinite(value))
        fprintf(j->f, "%.9g", value);
    else
        fputs("null", j->f);
}

void json_int(json_out_t *j, const char *k, long long value)
{
    key(j, k);
    fprintf(j->f, "%lld", value);
}

void json_str(json_out_t *j, const char *k, const char *value)
{
    key(j, k);
    put_string(j->f, value ? value : "");
}

void json_bool(json_out_t *j, const char *k, bool value)
{
    key(j, k);
    fputs(value ? "true" : "false", j->f);
}

void json_array_num(json_out_t *j, double value)
{
    json_num(j, 0, value);
}

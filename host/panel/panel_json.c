/* Strict bounded JSON parser (recursive descent over a node array): the panel's command bodies. */
#include "host/panel/panel_json.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    panel_json_doc_t *d;
    const char *s;
    size_t len, pos;
    char *err;
    size_t err_len;
} parser_t;

static int fail(parser_t *p, const char *what)
{
    snprintf(p->err, p->err_len, "at byte %zu: %s", p->pos, what);
    return -1;
}

static void skip_ws(parser_t *p)
{
    while (p->pos < p->len) {
        char c = p->s[p->pos];
        if (c != ' ' && c != '\t' && c != '\n' && c != '\r')
            break;
        p->pos++;
    }
}

static int peek(const parser_t *p)
{
    return p->pos < p->len ? (unsigned char)p->s[p->pos] : -1;
}

static int put_utf8(char *out, size_t *n, uint32_t cp)
{
    unsigned char b[4];
    size_t k;
    if (cp < 0x80) {
        b[0] = (unsigned char)cp, k = 1;
    } else if (cp < 0x800) {
        b[0] = (unsigned char)(0xC0 | (cp >> 6)), b[1] = (unsigned char)(0x80 | (cp & 0x3F)), k = 2;
    } else if (cp < 0x10000) {
        b[0] = (unsigned char)(0xE0 | (cp >> 12)),
        b[1] = (unsigned char)(0x80 | ((cp >> 6) & 0x3F));
        b[2] = (unsigned char)(0x80 | (cp & 0x3F)), k = 3;
    } else {
        b[0] = (unsigned char)(0xF0 | (cp >> 18)),
        b[1] = (unsigned char)(0x80 | ((cp >> 12) & 0x3F));
        b[2] = (unsigned char)(0x80 | ((cp >> 6) & 0x3F)),
        b[3] = (unsigned char)(0x80 | (cp & 0x3F)), k = 4;
    }
    if (*n + k > PANEL_JSON_MAX_STRING)
        return -1;
    memcpy(out + *n, b, k);
    *n += k;
    return 0;
}

static int hex4(parser_t *p, uint32_t *out)
{
    if (p->len - p->pos < 4)
        return fail(p, "\\u needs four hex digits");
    uint32_t v = 0;
    for (int i = 0; i < 4; i++) {
        char c = p->s[p->pos + (size_t)i];
        int h = c >= '0' && c <= '9'   ? c - '0'
                : c >= 'a' && c <= 'f' ? c - 'a' + 10
                : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                       : -1;
        if (h < 0)
            return fail(p, "\\u needs four hex digits");
        v = v * 16u + (uint32_t)h;
    }
    p->pos += 4;
    *out = v;
    return 0;
}

/* Length of the valid UTF-8 sequence at s (1..4), or 0. */
static size_t utf8_len(const unsigned char *s, size_t avail)
{
    unsigned c = s[0];
    size_t k;
    uint32_t cp;
    if (c < 0xC2 || c > 0xF4)
        return 0;
    k = c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
    if (avail < k)
        return 0;
    cp = c & (0x7Fu >> k);
    for (size_t i = 1; i < k; i++) {
        if ((s[i] & 0xC0) != 0x80)
            return 0;
        cp = (cp << 6) | (s[i] & 0x3Fu);
    }
    if ((k == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
        (k == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
        return 0;
    return k;
}

static int parse_string(parser_t *p, char *out)
{
    size_t n = 0;
    p->pos++; /* the opening quote */
    for (;;) {
        if (p->pos >= p->len)
            return fail(p, "unterminated string");
        unsigned char c = (unsigned char)p->s[p->pos];
        if (c == '"') {
            p->pos++;
            out[n] = '\0';
            return 0;
        }
        if (c < 0x20)
            return fail(p, "control character in a string");
        if (c == '\\') {
            p->pos++;
            if (p->pos >= p->len)
                return fail(p, "unterminated string");
            char e = p->s[p->pos++];
            uint32_t cp;
            const char *simple = strchr("\"\\/bfnrt", e);
            if (e != '\0' && simple) {
                static const char map[] = "\"\\/\b\f\n\r\t";
                cp = (unsigned char)map[simple - "\"\\/bfnrt"];
            } else if (e == 'u') {
                if (hex4(p, &cp))
                    return -1;
                if (cp >= 0xD800 && cp <= 0xDBFF) {
                    uint32_t lo;
                    if (p->len - p->pos < 2 || p->s[p->pos] != '\\' || p->s[p->pos + 1] != 'u')
                        return fail(p, "unpaired surrogate in \\u escape");
                    p->pos += 2;
                    if (hex4(p, &lo))
                        return -1;
                    if (lo < 0xDC00 || lo > 0xDFFF)
                        return fail(p, "unpaired surrogate in \\u escape");
                    cp = 0x10000u + ((cp - 0xD800u) << 10) + (lo - 0xDC00u);
                } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
                    return fail(p, "unpaired surrogate in \\u escape");
                }
                if (cp == 0)
                    return fail(p, "\\u0000 is not allowed in a string");
            } else {
                return fail(p, "unknown escape in a string");
            }
            if (put_utf8(out, &n, cp))
                return fail(p, "string too long (limit 128 bytes)");
            continue;
        }
        size_t k = c < 0x80 ? 1 : utf8_len((const unsigned char *)p->s + p->pos, p->len - p->pos);
        if (k == 0)
            return fail(p, "invalid UTF-8 in a string");
        if (n + k > PANEL_JSON_MAX_STRING)
            return fail(p, "string too long (limit 128 bytes)");
        memcpy(out + n, p->s + p->pos, k);
        n += k;
        p->pos += k;
    }
}

static int parse_number(parser_t *p, double *out)
{
    size_t start = p->pos;
    if (peek(p) == '-')
        p->pos++;
    if (peek(p) == '0') {
        p->pos++;
    } else if (peek(p) >= '1' && peek(p) <= '9') {
        while (peek(p) >= '0' && peek(p) <= '9')
            p->pos++;
    } else {
        return fail(p, "invalid number");
    }
    if (peek(p) == '.') {
        p->pos++;
        if (!(peek(p) >= '0' && peek(p) <= '9'))
            return fail(p, "invalid number: digits must follow '.'");
        while (peek(p) >= '0' && peek(p) <= '9')
            p->pos++;
    }
    if (peek(p) == 'e' || peek(p) == 'E') {
        p->pos++;
        if (peek(p) == '+' || peek(p) == '-')
            p->pos++;
        if (!(peek(p) >= '0' && peek(p) <= '9'))
            return fail(p, "invalid number: digits must follow the exponent");
        while (peek(p) >= '0' && peek(p) <= '9')
            p->pos++;
    }
    char buf[64];
    size_t n = p->pos - start;
    if (n >= sizeof buf)
        return fail(p, "number too long");
    memcpy(buf, p->s + start, n);
    buf[n] = '\0';
    *out = strtod(buf, NULL);
    if (*out > 1e300 || *out < -1e300)
        return fail(p, "number out of range");
    return 0;
}

static int parse_value(parser_t *p, unsigned depth, unsigned *index);

static int new_node(parser_t *p, unsigned *index)
{
    if (p->d->count >= PANEL_JSON_MAX_NODES)
        return fail(p, "too many values (limit 64)");
    *index = p->d->count++;
    memset(&p->d->nodes[*index], 0, sizeof p->d->nodes[*index]);
    return 0;
}

static bool has_key(const panel_json_doc_t *d, const panel_json_node_t *obj, const char *key)
{
    for (unsigned c = obj->first; c; c = d->nodes[c].next)
        if (!strcmp(d->nodes[c].key, key))
            return true;
    return false;
}

static int parse_container(parser_t *p, unsigned depth, unsigned self, bool object)
{
    char close = object ? '}' : ']';
    if (depth >= PANEL_JSON_MAX_DEPTH)
        return fail(p, "nested too deeply (limit 8)");
    p->pos++; /* { or [ */
    skip_ws(p);
    unsigned last = 0;
    if (peek(p) == close) {
        p->pos++;
        return 0;
    }
    for (;;) {
        char key[PANEL_JSON_MAX_STRING + 1] = "";
        skip_ws(p);
        if (object) {
            if (peek(p) != '"')
                return fail(p, "expected a member name in quotes");
            if (parse_string(p, key))
                return -1;
            if (has_key(p->d, &p->d->nodes[self], key))
                return fail(p, "duplicate member name");
            skip_ws(p);
            if (peek(p) != ':')
                return fail(p, "expected ':' after a member name");
            p->pos++;
        }
        unsigned child;
        if (parse_value(p, depth + 1, &child))
            return -1;
        panel_json_node_t *n = &p->d->nodes[child];
        memcpy(n->key, key, sizeof n->key);
        if (last)
            p->d->nodes[last].next = child;
        else
            p->d->nodes[self].first = child;
        last = child;
        p->d->nodes[self].children++;
        skip_ws(p);
        if (peek(p) == ',') {
            p->pos++;
            continue;
        }
        if (peek(p) == close) {
            p->pos++;
            return 0;
        }
        return fail(p, object ? "expected ',' or '}'" : "expected ',' or ']'");
    }
}

static int parse_literal(parser_t *p, const char *word, panel_json_type_t t, unsigned self)
{
    size_t n = strlen(word);
    if (p->len - p->pos < n || memcmp(p->s + p->pos, word, n))
        return fail(p, "unexpected character");
    p->pos += n;
    p->d->nodes[self].type = t;
    return 0;
}

static int parse_value(parser_t *p, unsigned depth, unsigned *index)
{
    skip_ws(p);
    if (new_node(p, index))
        return -1;
    unsigned self = *index;
    int c = peek(p);
    switch (c) {
    case '{':
        p->d->nodes[self].type = PANEL_JSON_OBJECT;
        return parse_container(p, depth, self, true);
    case '[':
        p->d->nodes[self].type = PANEL_JSON_ARRAY;
        return parse_container(p, depth, self, false);
    case '"':
        p->d->nodes[self].type = PANEL_JSON_STRING;
        return parse_string(p, p->d->nodes[self].str);
    case 't':
        return parse_literal(p, "true", PANEL_JSON_TRUE, self);
    case 'f':
        return parse_literal(p, "false", PANEL_JSON_FALSE, self);
    case 'n':
        return parse_literal(p, "null", PANEL_JSON_NULL, self);
    case -1:
        return fail(p, "unexpected end of input");
    default:
        if (c == '-' || (c >= '0' && c <= '9')) {
            p->d->nodes[self].type = PANEL_JSON_NUMBER;
            return parse_number(p, &p->d->nodes[self].num);
        }
        return fail(p, "unexpected character");
    }
}

int panel_json_parse(panel_json_doc_t *d, const char *text, size_t len, char *err, size_t err_len)
{
    parser_t p = {.d = d, .s = text, .len = len, .err = err, .err_len = err_len};
    d->count = 0;
    if (len > PANEL_JSON_MAX_BYTES) {
        snprintf(err, err_len, "document too large (%zu bytes, limit %u)", len,
                 PANEL_JSON_MAX_BYTES);
        return -1;
    }
    unsigned root;
    if (parse_value(&p, 0, &root))
        return -1;
    skip_ws(&p);
    if (p.pos != len)
        return fail(&p, "text after the JSON value");
    return 0;
}

const panel_json_node_t *panel_json_member(const panel_json_doc_t *d, const panel_json_node_t *obj,
                                           const char *key)
{
    if (!obj || obj->type != PANEL_JSON_OBJECT)
        return NULL;
    for (unsigned c = obj->first; c; c = d->nodes[c].next)
        if (!strcmp(d->nodes[c].key, key))
            return &d->nodes[c];
    return NULL;
}

const panel_json_node_t *panel_json_child(const panel_json_doc_t *d, const panel_json_node_t *n,
                                          unsigned i)
{
    if (!n || (n->type != PANEL_JSON_ARRAY && n->type != PANEL_JSON_OBJECT))
        return NULL;
    unsigned c = n->first;
    while (c && i--)
        c = d->nodes[c].next;
    return c ? &d->nodes[c] : NULL;
}

const char *panel_json_type_name(panel_json_type_t t)
{
    static const char *const names[] = {"null",   "false", "true",  "number",
                                        "string", "array", "object"};
    return (unsigned)t < sizeof names / sizeof names[0] ? names[t] : "?";
}

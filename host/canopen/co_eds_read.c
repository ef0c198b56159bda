/* Reader of EDS and DCF files (CiA 306): objects, types, access, PDO mapping, values, node id. */
#include "host/canopen/co_eds_read.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "host/util/ini_file.h"

/* The three object lists: every index listed must have its section. */
#define LISTS 3
#define LISTED_MAX 1024u
#define DROPPED 0xFFu /* object_type of an ARRAY/RECORD's folded [IIII] line */

typedef struct {
    co_eds_t *e;
    uint16_t listed[LISTS][LISTED_MAX];
    int listed_line[LISTS][LISTED_MAX];
    unsigned listed_n[LISTS];
    long supported[LISTS]; /* SupportedObjects, -1 if not given */
    int supported_line[LISTS];
} reader_t;

static const char *const list_names[LISTS] = {"MandatoryObjects", "OptionalObjects",
                                              "ManufacturerObjects"};

unsigned co_eds_type_bits(uint16_t t)
{
    switch (t) {
    case 0x0001: /* BOOLEAN */
        return 1;
    case 0x0002: /* INTEGER8 */
    case 0x0005: /* UNSIGNED8 */
        return 8;
    case 0x0003: /* INTEGER16 */
    case 0x0006: /* UNSIGNED16 */
        return 16;
    case 0x0010: /* INTEGER24 */
    case 0x0016: /* UNSIGNED24 */
        return 24;
    case 0x0004: /* INTEGER32 */
    case 0x0007: /* UNSIGNED32 */
    case 0x0008: /* REAL32 */
        return 32;
    case 0x0012: /* INTEGER40 */
    case 0x0018: /* UNSIGNED40 */
        return 40;
    case 0x0013: /* INTEGER48 */
    case 0x0019: /* UNSIGNED48 */
        return 48;
    case 0x0014: /* INTEGER56 */
    case 0x001A: /* UNSIGNED56 */
        return 56;
    case 0x0011: /* REAL64 */
    case 0x0015: /* INTEGER64 */
    case 0x001B: /* UNSIGNED64 */
        return 64;
    default:
        return 0;
    }
}

bool co_eds_type_signed(uint16_t t)
{
    return t == 0x0002 || t == 0x0003 || t == 0x0004 || (t >= 0x0010 && t <= 0x0015 && t != 0x0011);
}

/* The data types of CiA 301 table 44 a file may use (numbers, strings, domain, time). */
static bool type_known(uint16_t t)
{
    return co_eds_type_bits(t) || t == 0x0009 || t == 0x000A || t == 0x000B || t == 0x000C ||
           t == 0x000D || t == 0x000F;
}

static bool type_is_text(uint16_t t)
{
    return t == 0x0009 || t == 0x000A || t == 0x000B || t == 0x000F; /* strings, domain */
}

bool co_eds_readable(co_eds_access_t a)
{
    return a != CO_EDS_WO;
}

bool co_eds_writable(co_eds_access_t a)
{
    return a == CO_EDS_WO || a == CO_EDS_RW || a == CO_EDS_RWR || a == CO_EDS_RWW;
}

static void trim_copy(char *dst, size_t cap, const char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
        n--;
    if (n >= cap)
        n = cap - 1;
    memcpy(dst, s, n);
    dst[n] = '\0';
}

/* One integer as CiA 306 writes it: decimal (signed), 0x hex, 0 octal. */
static bool parse_integer(const char *s, int64_t *out)
{
    while (*s == ' ' || *s == '\t')
        s++;
    bool neg = *s == '-';
    if (*s == '-' || *s == '+')
        s++;
    if (!isdigit((unsigned char)*s))
        return false;
    errno = 0;
    char *end;
    unsigned long long u = strtoull(s, &end, 0);
    if (errno || end == s)
        return false;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end)
        return false;
    if (neg ? u > 0x8000000000000000ull : u > 0xFFFFFFFFFFFFFFFFull)
        return false;
    *out = neg ? (int64_t)(0u - u) : (int64_t)u;
    return true;
}

/* A numeric value: N, $NODEID, $NODEID+N or N+$NODEID (any case, blanks allowed). */
static bool parse_value_number(const char *s, co_eds_value_t *v)
{
    char buf[96];
    trim_copy(buf, sizeof buf, s);
    char *p = NULL;
    for (char *q = buf; *q && !p; q++)
        if (!strncasecmp(q, "$NODEID", 7))
            p = q;
    v->plus_node_id = p != NULL;
    if (!p)
        return parse_integer(buf, &v->number);
    memmove(p, p + 7, strlen(p + 7) + 1); /* drop the token: what is left is "+N", "N+" or "" */
    char rest[96];
    trim_copy(rest, sizeof rest, buf);
    size_t n = strlen(rest);
    if (n == 0) {
        v->number = 0;
        return true;
    }
    if (rest[0] == '+' && n > 1)
        return parse_integer(rest + 1, &v->number) && v->number >= 0;
    if (rest[n - 1] == '+') {
        rest[n - 1] = '\0';
        return parse_integer(rest, &v->number) && v->number >= 0;
    }
    return false;
}

/* The range of a data type (signed or unsigned, 64 bits as far as int64_t goes). */
static bool fits(uint16_t t, int64_t x)
{
    unsigned bits = co_eds_type_bits(t);
    if (t == 0x0008 || t == 0x0011 || bits == 0u)
        return true; /* reals are written as their raw bits; no range to check */
    if (bits == 64u)
        return co_eds_type_signed(t) || x >= 0;
    if (co_eds_type_signed(t)) {
        int64_t lim = (int64_t)1 << (bits - 1u);
        return x >= -lim && x < lim;
    }
    return x >= 0 && x < ((int64_t)1 << bits);
}

/* Section name: "IIII" or "IIIIsubS" (hex). 1 an object, 0 not an object section, -1 bad. */
static int parse_object_section(const char *s, uint16_t *index, uint8_t *sub, bool *is_sub)
{
    size_t n = strlen(s);
    if (n < 4 || !isxdigit((unsigned char)s[0]) || !isxdigit((unsigned char)s[1]) ||
        !isxdigit((unsigned char)s[2]) || !isxdigit((unsigned char)s[3]))
        return 0;
    char hex[5] = {s[0], s[1], s[2], s[3], 0};
    *index = (uint16_t)strtoul(hex, NULL, 16);
    if (n == 4) {
        *sub = 0;
        *is_sub = false;
        return 1;
    }
    if (n >= 6 && n <= 8 && !strncasecmp(s + 4, "sub", 3)) {
        for (size_t i = 7; i < n; i++)
            if (!isxdigit((unsigned char)s[i]))
                return -1;
        *sub = (uint8_t)strtoul(s + 7, NULL, 16);
        *is_sub = true;
        return 1;
    }
    return -1;
}

static co_eds_obj_t *object(ini_file_t *f, co_eds_t *e, uint16_t index, uint8_t sub, bool is_sub)
{
    for (size_t i = e->count; i-- > 0;) /* the section being read is usually the last one */
        if (e->obj[i].index == index && e->obj[i].sub == sub && e->obj[i].sub_section == is_sub)
            return &e->obj[i];
    if (e->count == e->cap) {
        size_t cap = e->cap ? 2 * e->cap : 64;
        co_eds_obj_t *o = realloc(e->obj, cap * sizeof *o);
        if (!o) {
            ini_file_fail(f, "out of memory");
            return NULL;
        }
        e->obj = o;
        e->cap = cap;
    }
    co_eds_obj_t *o = &e->obj[e->count++];
    memset(o, 0, sizeof *o);
    o->index = index;
    o->sub = sub;
    o->sub_section = is_sub;
    o->object_type = 0x7;
    o->line = f->line;
    return o;
}

static bool parse_access(const char *v, co_eds_access_t *a)
{
    static const struct {
        const char *name;
        co_eds_access_t a;
    } names[] = {{"ro", CO_EDS_RO},   {"wo", CO_EDS_WO},   {"rw", CO_EDS_RW},
                 {"rwr", CO_EDS_RWR}, {"rww", CO_EDS_RWW}, {"const", CO_EDS_CONST}};
    char buf[16];
    trim_copy(buf, sizeof buf, v);
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (!strcasecmp(buf, names[i].name)) {
            *a = names[i].a;
            return true;
        }
    return false;
}

/* The text is kept; its number is parsed once the data type is known (check_value). */
static int value_key(const ini_file_t *f, const char *value, co_eds_value_t *v)
{
    memset(v, 0, sizeof *v);
    v->line = f->line;
    trim_copy(v->text, sizeof v->text, value);
    v->given = v->text[0] != '\0'; /* "DefaultValue=": none (a domain, an empty string) */
    return 1;
}

static int object_key(ini_file_t *f, co_eds_obj_t *o, const char *section, const char *name,
                      const char *value)
{
    int64_t x;
    if (!strcasecmp(name, "ParameterName")) {
        trim_copy(o->name, sizeof o->name, value);
        o->has_name = true;
        return 1;
    }
    if (!strcasecmp(name, "ObjectType")) {
        if (!parse_integer(value, &x) ||
            !(x == 0x0 || x == 0x2 || x == 0x5 || x == 0x6 || x == 0x7 || x == 0x8 || x == 0x9))
            return ini_file_fail(f,
                                 "[%s] ObjectType = '%s' is not 0x7 (VAR), 0x8 (ARRAY), "
                                 "0x9 (RECORD), 0x2 (DOMAIN), 0x5, 0x6 or 0x0",
                                 section, value);
        o->object_type = (uint8_t)x;
        o->has_object_type = true;
        return 1;
    }
    if (!strcasecmp(name, "DataType")) {
        if (!parse_integer(value, &x) || x < 0 || x > 0xFFFF || !type_known((uint16_t)x))
            return ini_file_fail(f, "[%s] DataType = '%s' is not a CiA 301 data type", section,
                                 value);
        o->data_type = (uint16_t)x;
        o->has_data_type = true;
        return 1;
    }
    if (!strcasecmp(name, "AccessType")) {
        if (!parse_access(value, &o->access))
            return ini_file_fail(f, "[%s] AccessType = '%s' is not ro, wo, rw, rwr, rww or const",
                                 section, value);
        o->has_access = true;
        return 1;
    }
    if (!strcasecmp(name, "PDOMapping")) {
        if (!parse_integer(value, &x) || (x != 0 && x != 1))
            return ini_file_fail(f, "[%s] PDOMapping = '%s' is not 0 or 1", section, value);
        o->pdo_mapping = x == 1;
        return 1;
    }
    if (!strcasecmp(name, "SubNumber")) {
        if (!parse_integer(value, &x) || x < 0 || x > 255)
            return ini_file_fail(f, "[%s] SubNumber = '%s' is not 0 to 255", section, value);
        o->sub_number = (unsigned)x;
        return 1;
    }
    if (!strcasecmp(name, "CompactSubObj")) {
        if (!parse_integer(value, &x) || x != 0)
            return ini_file_fail(f,
                                 "[%s] CompactSubObj is not supported: write the sub-objects "
                                 "out as [%.4ssubN] sections",
                                 section, section);
        return 1;
    }
    if (!strcasecmp(name, "DefaultValue"))
        return value_key(f, value, &o->def);
    if (!strcasecmp(name, "ParameterValue"))
        return value_key(f, value, &o->param);
    if (!strcasecmp(name, "LowLimit"))
        return value_key(f, value, &o->low);
    if (!strcasecmp(name, "HighLimit"))
        return value_key(f, value, &o->high);
    return 1; /* ObjFlags, Denotation, UploadFile, ... : not used here */
}

static int list_key(ini_file_t *f, reader_t *r, int l, const char *name, const char *value)
{
    int64_t x;
    if (!strcasecmp(name, "SupportedObjects")) {
        if (!parse_integer(value, &x) || x < 0 || x > (int64_t)LISTED_MAX)
            return ini_file_fail(f, "[%s] SupportedObjects = '%s' is not 0 to %u", list_names[l],
                                 value, LISTED_MAX);
        r->supported[l] = (long)x;
        r->supported_line[l] = f->line;
        return 1;
    }
    int64_t k;
    if (!parse_integer(name, &k) || k < 1)
        return ini_file_fail(f, "[%s] '%s' is not SupportedObjects or an entry number",
                             list_names[l], name);
    if (!parse_integer(value, &x) || x < 1 || x > 0xFFFF)
        return ini_file_fail(f, "[%s] %s = '%s' is not an object index", list_names[l], name,
                             value);
    if (r->listed_n[l] == LISTED_MAX)
        return ini_file_fail(f, "[%s] more than %u objects", list_names[l], LISTED_MAX);
    r->listed[l][r->listed_n[l]] = (uint16_t)x;
    r->listed_line[l][r->listed_n[l]++] = f->line;
    return 1;
}

static int commissioning_key(ini_file_t *f, co_eds_t *e, const char *name, const char *value)
{
    int64_t x;
    e->dcf = true;
    if (!strcasecmp(name, "NodeID")) {
        if (!parse_integer(value, &x) || x < 1 || x > 127)
            return ini_file_fail(f, "[DeviceComissioning] NodeID = '%s' is not 1 to 127", value);
        e->node_id = (uint8_t)x;
    } else if (!strcasecmp(name, "Baudrate")) {
        if (!parse_integer(value, &x) || !(x == 10 || x == 20 || x == 50 || x == 125 || x == 250 ||
                                           x == 500 || x == 800 || x == 1000))
            return ini_file_fail(f,
                                 "[DeviceComissioning] Baudrate = '%s' is not 10, 20, 50, 125, "
                                 "250, 500, 800 or 1000 (kbit/s)",
                                 value);
        e->baudrate_kbps = (uint32_t)x;
    }
    return 1; /* NodeName, NetNumber, LSS_SerialNumber, ... */
}

static int on_key(ini_file_t *f, const char *section, const char *name, const char *value)
{
    reader_t *r = f->user;
    co_eds_t *e = r->e;
    uint16_t index;
    uint8_t sub;
    bool is_sub;
    int kind = parse_object_section(section, &index, &sub, &is_sub);
    if (kind < 0)
        return ini_file_fail(f,
                             "[%s] is not an object section ([IIII] or [IIIIsubS], hex); "
                             "CompactSubObj's [IIIIName]/[IIIIValue] are not supported",
                             section);
    if (kind > 0) {
        if (index == 0)
            return ini_file_fail(f, "[%s]: object index 0 does not exist", section);
        co_eds_obj_t *o = object(f, e, index, sub, is_sub);
        if (!o)
            return 0;
        return object_key(f, o, section, name, value);
    }
    for (int l = 0; l < LISTS; l++)
        if (!strcasecmp(section, list_names[l]))
            return list_key(f, r, l, name, value);
    if (!strcasecmp(section, "DeviceComissioning") || !strcasecmp(section, "DeviceCommissioning"))
        return commissioning_key(f, e, name, value);
    if (!strcasecmp(section, "DeviceInfo")) {
        if (!strcasecmp(name, "ProductName"))
            trim_copy(e->product_name, sizeof e->product_name, value);
        else if (!strcasecmp(name, "VendorName"))
            trim_copy(e->vendor_name, sizeof e->vendor_name, value);
    }
    return 1; /* FileInfo, DummyUsage, Comments, Tools, vendor sections */
}

static int cmp_obj(const void *a, const void *b)
{
    const co_eds_obj_t *x = a, *y = b;
    if (x->index != y->index)
        return x->index < y->index ? -1 : 1;
    if (x->sub != y->sub)
        return x->sub < y->sub ? -1 : 1;
    return (int)x->sub_section - (int)y->sub_section; /* [IIII] before [IIIIsub0] */
}

__attribute__((format(printf, 5, 6))) static int
fail_at(char *err, size_t err_len, const char *path, int line, const char *fmt, ...)
{
    char msg[240];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(err, err_len, "%s:%d: %s", path, line, msg);
    return -1;
}

/* The number of one value, by the object's data type. */
static int check_value(const co_eds_t *e, co_eds_obj_t *o, co_eds_value_t *v, const char *key,
                       char *err, size_t err_len)
{
    if (!v->given || type_is_text(o->data_type) || o->data_type == 0)
        return 0;
    if (!parse_value_number(v->text, v))
        return fail_at(err, err_len, e->path, v->line,
                       "object 0x%04X sub %u: %s = '%s' is not a number (decimal, 0x hex, 0 "
                       "octal or $NODEID+N)",
                       o->index, o->sub, key, v->text);
    if (!v->plus_node_id && !fits(o->data_type, v->number))
        return fail_at(err, err_len, e->path, v->line,
                       "object 0x%04X sub %u: %s = %s is outside its data type 0x%04X", o->index,
                       o->sub, key, v->text, o->data_type);
    return 0;
}

static bool outside(const co_eds_obj_t *o, const co_eds_value_t *v)
{
    if (!v->given || v->plus_node_id || type_is_text(o->data_type) || o->data_type == 0)
        return false;
    return (o->low.given && !o->low.plus_node_id && v->number < o->low.number) ||
           (o->high.given && !o->high.plus_node_id && v->number > o->high.number);
}

/* An ARRAY/RECORD's [IIII] line: its sub-objects follow in the sorted list (i + 1 ...). */
static int fold_compound(co_eds_t *e, size_t i, char *err, size_t err_len)
{
    co_eds_obj_t *o = &e->obj[i];
    size_t n = 0;
    for (size_t j = i + 1; j < e->count && e->obj[j].index == o->index; j++)
        n++;
    if (n == 0 || e->obj[i + 1].sub != 0)
        return fail_at(err, err_len, e->path, o->line,
                       "object 0x%04X is an ARRAY/RECORD without its [%04Xsub0]", o->index,
                       o->index);
    if (n != o->sub_number)
        return fail_at(err, err_len, e->path, o->line,
                       "object 0x%04X: SubNumber = %u but the file has %zu sub-objects", o->index,
                       o->sub_number, n);
    co_eds_obj_t *s0 = &e->obj[i + 1];
    s0->sub_number = o->sub_number;
    if (!s0->has_name)
        memcpy(s0->name, o->name, sizeof o->name);
    o->object_type = DROPPED; /* once every object is checked */
    return 0;
}

static int check_var(co_eds_t *e, co_eds_obj_t *o, char *err, size_t err_len)
{
    if (!o->has_name)
        return fail_at(err, err_len, e->path, o->line, "object 0x%04X sub %u has no ParameterName",
                       o->index, o->sub);
    if (o->object_type == 0x7 && !o->has_data_type)
        return fail_at(err, err_len, e->path, o->line, "object 0x%04X sub %u has no DataType",
                       o->index, o->sub);
    if (o->object_type == 0x7 && !o->has_access)
        return fail_at(err, err_len, e->path, o->line, "object 0x%04X sub %u has no AccessType",
                       o->index, o->sub);
    if (check_value(e, o, &o->def, "DefaultValue", err, err_len) ||
        check_value(e, o, &o->param, "ParameterValue", err, err_len) ||
        check_value(e, o, &o->low, "LowLimit", err, err_len) ||
        check_value(e, o, &o->high, "HighLimit", err, err_len))
        return -1;
    if (o->low.given && o->high.given && !o->low.plus_node_id && !o->high.plus_node_id &&
        o->low.number > o->high.number)
        return fail_at(err, err_len, e->path, o->line,
                       "object 0x%04X sub %u: LowLimit is above HighLimit", o->index, o->sub);
    if (outside(o, &o->def) || outside(o, &o->param))
        return fail_at(err, err_len, e->path, o->line,
                       "object 0x%04X sub %u: %s = %s is outside LowLimit .. HighLimit", o->index,
                       o->sub, outside(o, &o->param) ? "ParameterValue" : "DefaultValue",
                       outside(o, &o->param) ? o->param.text : o->def.text);
    return 0;
}

static int check_objects(co_eds_t *e, const reader_t *r, char *err, size_t err_len)
{
    if (e->count) /* qsort's base must not be NULL, even for no element */
        qsort(e->obj, e->count, sizeof e->obj[0], cmp_obj);
    for (size_t i = 0; i < e->count; i++) {
        co_eds_obj_t *o = &e->obj[i];
        bool compound = !o->sub_section && (o->object_type == 0x8 || o->object_type == 0x9);
        bool has_subs = i + 1 < e->count && e->obj[i + 1].index == o->index;
        if (!o->sub_section && has_subs && !compound)
            return fail_at(err, err_len, e->path, o->line,
                           "object 0x%04X has sub-objects but its ObjectType is not 0x8 (ARRAY) "
                           "or 0x9 (RECORD)",
                           o->index);
        if (o->sub_section && (i == 0 || e->obj[i - 1].index != o->index))
            return fail_at(err, err_len, e->path, o->line,
                           "[%04Xsub%X] without its object's section [%04X]", o->index, o->sub,
                           o->index);
        if (compound) {
            if (!o->has_name)
                return fail_at(err, err_len, e->path, o->line, "object 0x%04X has no ParameterName",
                               o->index);
            if (fold_compound(e, i, err, err_len))
                return -1;
            continue;
        }
        if (check_var(e, o, err, err_len))
            return -1;
    }
    size_t w = 0;
    for (size_t i = 0; i < e->count; i++)
        if (e->obj[i].object_type != DROPPED)
            e->obj[w++] = e->obj[i];
    e->count = w;
    for (int l = 0; l < LISTS; l++) {
        for (unsigned k = 0; k < r->listed_n[l]; k++)
            if (!co_eds_find(e, r->listed[l][k], 0))
                return fail_at(err, err_len, e->path, r->listed_line[l][k],
                               "object 0x%04X is listed in [%s] but has no section [%04X]",
                               r->listed[l][k], list_names[l], r->listed[l][k]);
        if (r->supported[l] >= 0 && (unsigned long)r->supported[l] != r->listed_n[l])
            return fail_at(err, err_len, e->path, r->supported_line[l],
                           "[%s] SupportedObjects = %ld but %u objects are listed", list_names[l],
                           r->supported[l], r->listed_n[l]);
    }
    return 0;
}

int co_eds_read(const char *path, co_eds_t *out, char *err, size_t err_len)
{
    memset(out, 0, sizeof *out);
    snprintf(out->path, sizeof out->path, "%s", path);
    reader_t *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, err_len, "%s: out of memory", path);
        return -1;
    }
    r->e = out;
    for (int l = 0; l < LISTS; l++)
        r->supported[l] = -1;
    int rc = ini_file_read(path, on_key, r, err, err_len);
    if (rc == 0)
        rc = check_objects(out, r, err, err_len);
    if (rc == 0 && out->count == 0) {
        snprintf(err, err_len, "%s: no object sections ([1000], ...): not an EDS or DCF", path);
        rc = -1;
    }
    if (rc == 0 && !co_eds_find(out, 0x1000, 0)) {
        snprintf(err, err_len, "%s: no device type object [1000] (CiA 301: mandatory)", path);
        rc = -1;
    }
    free(r);
    if (rc)
        co_eds_free(out);
    return rc ? -1 : 0;
}

void co_eds_free(co_eds_t *e)
{
    free(e->obj);
    e->obj = NULL;
    e->count = e->cap = 0;
}

const co_eds_obj_t *co_eds_find(const co_eds_t *e, uint16_t index, uint8_t sub)
{
    size_t lo = 0, hi = e->count;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        const co_eds_obj_t *o = &e->obj[mid];
        if (o->index == index && o->sub == sub)
            return o;
        if (o->index < index || (o->index == index && o->sub < sub))
            lo = mid + 1;
        else
            hi = mid;
    }
    return NULL;
}

bool co_eds_value(const co_eds_obj_t *o, uint8_t node_id, int64_t *out)
{
    const co_eds_value_t *v = o->param.given ? &o->param : &o->def;
    if (!v->given || type_is_text(o->data_type))
        return false;
    *out = v->number + (v->plus_node_id ? node_id : 0);
    return true;
}

/* Fuzz target: the strict INI reader and its typed key tables (host/util/ini_file) with one key of
 * every type. */
#include <math.h>
#include <stdbool.h>

#include "host/util/ini_file.h"
#include "tests/fuzz/fuzz_util.h"

/* Promise: a refused file gives one "FILE[:LINE]: problem" line; an accepted one stores only
 * values inside each row's range (a whole number for whole-number types, a name's value for
 * names, a string that fits). The table is read as written (case-sensitive) and as the car
 * loader reads it (any case, unknown sections skipped). */
typedef struct {
    float f;
    double d;
    int i;
    long l;
    uint32_t u;
    bool b;
    int colour;
    char name[8];
    double req;
} cfg_t;

static int parse_custom(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    (void)k;
    (void)base;
    double v;
    if (!ini_parse_number(value, &v))
        return ini_file_fail(f, "custom wants a number, not '%s'", value);
    return 1;
}

static const ini_name_t colours[] = {{"red", 3}, {"green", 7}, {NULL, 0}};

#define O(field) offsetof(cfg_t, field)
static const ini_key_t keys[] = {
    {.section = "num", .key = "f_x", .type = INI_FLOAT, .offset = O(f), .min = -1e30, .max = 1e30},
    {.section = "num",
     .key = "d_x",
     .type = INI_DOUBLE,
     .offset = O(d),
     .min = -1e300,
     .max = 1e300},
    {.section = "num",
     .key = "i_x",
     .type = INI_INT,
     .offset = O(i),
     .min = -2147483648.0,
     .max = 2147483647.0},
    {.section = "num", .key = "l_x", .type = INI_LONG, .offset = O(l), .min = -1e15, .max = 1e15},
    {.section = "num",
     .key = "u_x",
     .type = INI_U32,
     .offset = O(u),
     .min = 0,
     .max = 4294967295.0},
    {.section = "word", .key = "b", .type = INI_BOOL, .offset = O(b)},
    {.section = "word", .key = "colour", .type = INI_ENUM, .offset = O(colour), .names = colours},
    {.section = "word",
     .key = "name",
     .type = INI_STRING,
     .offset = O(name),
     .size = sizeof(cfg_t){0}.name},
    {.section = "word", .key = "custom", .type = INI_CUSTOM, .parse = parse_custom},
    {.section = "must",
     .key = "req",
     .type = INI_DOUBLE,
     .offset = O(req),
     .min = 0,
     .max = 1,
     .flags = INI_REQUIRED,
     .mark = 1},
};
static const char *const skipped[] = {"other", NULL};

static void check(const char *path, const ini_table_t *t)
{
    cfg_t c = {.colour = 3};
    unsigned marks = 0;
    char err[512] = "";
    int rc = ini_table_read(path, t, &c, &marks, err, sizeof err);
    fuzz_require_one_line_error(rc, err, path);
    if (rc != 0)
        return;
    FUZZ_REQUIRE(marks == 1); /* the required key was given */
    FUZZ_REQUIRE(isfinite(c.f) && fabsf(c.f) <= 1e30f);
    FUZZ_REQUIRE(isfinite(c.d) && fabs(c.d) <= 1e300);
    FUZZ_REQUIRE(c.l >= -1000000000000000L && c.l <= 1000000000000000L);
    FUZZ_REQUIRE(c.colour == 3 || c.colour == 7);
    FUZZ_REQUIRE(memchr(c.name, '\0', sizeof c.name) != NULL);
    FUZZ_REQUIRE(c.req >= 0.0 && c.req <= 1.0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fuzz_scratch_file(data, size, "ini");
    const ini_table_t strict = {.keys = keys, .count = sizeof keys / sizeof keys[0]};
    const ini_table_t lenient = {.keys = keys,
                                 .count = sizeof keys / sizeof keys[0],
                                 .nocase = true,
                                 .skip_unknown_sections = true,
                                 .skip_sections = skipped};
    check(path, &strict);
    check(path, &lenient);
    return 0;
}

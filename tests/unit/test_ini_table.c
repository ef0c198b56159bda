/* The typed INI key table reader: every type, range and whole-number checks, unknown and missing
 * keys, messages. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/util/ini_file.h"

typedef enum { COLOUR_RED = 3, COLOUR_GREEN = 7 } colour_t;

typedef struct {
    float f;
    double d, rpm_as_radps;
    int i;
    long l;
    uint32_t u;
    bool b, model_rigid;
    int colour;
    char name[8];
    int custom_calls;
    double req;
} cfg_t;

static void store_double_x2(void *dst, double v)
{
    *(double *)dst = 2.0 * v;
}

static int parse_custom(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    (void)k;
    cfg_t *c = base;
    if (strcmp(value, "ok"))
        return ini_file_fail(f, "custom wants ok, not '%s'", value);
    c->custom_calls++;
    return 1;
}

static const ini_name_t colours[] = {{"red", COLOUR_RED}, {"green", COLOUR_GREEN}, {NULL, 0}};
static const ini_name_t models[] = {{"torsional", 0}, {"rigid", 1}, {NULL, 0}};

#define O(field) offsetof(cfg_t, field)
static const ini_key_t keys[] = {
    {.section = "num",
     .key = "f",
     .type = INI_FLOAT,
     .offset = O(f),
     .min = -1,
     .max = 1,
     .mark = 1},
    {.section = "num",
     .key = "d",
     .type = INI_DOUBLE,
     .offset = O(d),
     .min = 0,
     .max = 10,
     .mark = 2},
    {.section = "num",
     .key = "x2",
     .type = INI_DOUBLE,
     .offset = O(rpm_as_radps),
     .min = 0,
     .max = 100,
     .store = store_double_x2},
    {.section = "num", .key = "i", .type = INI_INT, .offset = O(i), .min = -5, .max = 5},
    {.section = "num", .key = "l", .type = INI_LONG, .offset = O(l), .min = 0, .max = 1e12},
    {.section = "num", .key = "u", .type = INI_U32, .offset = O(u), .min = 0, .max = 4294967295.0},
    {.section = "word", .key = "b", .type = INI_BOOL, .offset = O(b)},
    {.section = "word",
     .key = "model",
     .type = INI_BOOL,
     .offset = O(model_rigid),
     .names = models},
    {.section = "word", .key = "colour", .type = INI_ENUM, .offset = O(colour), .names = colours},
    {.section = "word",
     .key = "name",
     .type = INI_STRING,
     .offset = O(name),
     .size = sizeof(cfg_t){0}.name},
    {.section = "word", .key = "custom", .type = INI_CUSTOM, .parse = parse_custom},
};
static const ini_key_t required_keys[] = {
    {.section = "num", .key = "d", .type = INI_DOUBLE, .offset = O(d), .min = 0, .max = 10},
    {.section = "must",
     .key = "req",
     .type = INI_DOUBLE,
     .offset = O(req),
     .min = 0,
     .max = 1,
     .flags = INI_REQUIRED},
};

static const ini_table_t table = {.keys = keys, .count = sizeof keys / sizeof keys[0]};

static char path[64];
static char err[512];

static const char *write_tmp(const char *text)
{
    snprintf(path, sizeof path, "/tmp/hevlab_ini_table_%d.ini", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static int read_text(const ini_table_t *t, const char *text, cfg_t *c, unsigned *marks)
{
    memset(c, 0, sizeof *c);
    err[0] = '\0';
    int rc = ini_table_read(write_tmp(text), t, c, marks, err, sizeof err);
    unlink(path);
    return rc;
}

/* The message after "PATH:" (so the tests do not depend on the file name). */
static const char *after_path(void)
{
    size_t n = strlen(path);
    return strncmp(err, path, n) ? err : err + n;
}

static void expect(const ini_table_t *t, const char *text, const char *message)
{
    cfg_t c;
    int rc = read_text(t, text, &c, NULL);
    if (rc != -1 || strcmp(after_path(), message)) {
        print_error("file <<%s>>: rc %d, message '%s', wanted '%s'\n", text, rc, after_path(),
                    message);
        fail();
    }
}

static void test_every_type_is_stored(void **state)
{
    (void)state;
    cfg_t c;
    unsigned marks = 0;
    assert_int_equal(
        read_text(&table,
                  "[num]\nf = -0.25\nd = 7.5\nx2 = 21\ni = -5\nl = 1e12\nu = 4294967295\n"
                  "[word]\nb = true\nmodel = rigid\ncolour = green\nname = abcdefg\n"
                  "custom = ok\n",
                  &c, &marks),
        0);
    assert_true(c.f == -0.25f);
    assert_true(c.d == 7.5);
    assert_true(c.rpm_as_radps == 42.0); /* through the row's store function */
    assert_int_equal(c.i, -5);
    assert_true(c.l == 1000000000000L);
    assert_true(c.u == 4294967295u);
    assert_true(c.b);
    assert_true(c.model_rigid);
    assert_int_equal(c.colour, COLOUR_GREEN);
    assert_string_equal(c.name, "abcdefg");
    assert_int_equal(c.custom_calls, 1);
    assert_int_equal(marks, 3u); /* f and d were given */
    assert_int_equal(read_text(&table, "[word]\nb = false\n", &c, &marks), 0);
    assert_false(c.b);
}

static void test_type_errors(void **state)
{
    (void)state;
    expect(&table, "[num]\nd = seven\n", ":2: d = 'seven' is not a number");
    expect(&table, "[num]\nd = 1e999\n", ":2: d = '1e999' is not a number");
    expect(&table, "[num]\nd = nan\n", ":2: d = 'nan' is not a number");
    expect(&table, "[num]\nd = 3 m\n", ":2: d = '3 m' is not a number");
    expect(&table, "[num]\ni = 2.5\n", ":2: i must be a whole number (got 2.5)");
    expect(&table, "[num]\nu = 1.5\n", ":2: u must be a whole number (got 1.5)");
    expect(&table, "[word]\nb = yes\n", ":2: word.b 'yes' is not true or false");
    expect(&table, "[word]\ncolour = blue\n", ":2: word.colour 'blue' is not red or green");
    expect(&table, "[word]\ncolour = Red\n", ":2: word.colour 'Red' is not red or green");
    expect(&table, "[word]\nname = abcdefgh\n", ":2: name is longer than 7 characters");
    expect(&table, "[word]\ncustom = no\n", ":2: custom wants ok, not 'no'");
}

static void test_range_errors(void **state)
{
    (void)state;
    expect(&table, "[num]\nf = 1.5\n", ":2: f is outside its range -1 .. 1");
    expect(&table, "[num]\nf = -1.0000001\n", ":2: f is outside its range -1 .. 1");
    expect(&table, "[num]\ni = -6\n", ":2: i is outside its range -5 .. 5");
    expect(&table, "[num]\nu = 4294967296\n", ":2: u is outside its range 0 .. 4.29497e+09");
    expect(&table, "[num]\nd = -1e-300\n", ":2: d is outside its range 0 .. 10");
    cfg_t c;
    assert_int_equal(read_text(&table, "[num]\nf = 1\ni = 5\nd = 0\n", &c, NULL),
                     0); /* inclusive */
}

static void test_unknown_keys_and_sections(void **state)
{
    (void)state;
    expect(&table, "[num]\nd = 1\ne = 2\n", ":3: unknown key 'e' in [num]");
    expect(&table, "[nums]\nd = 1\n", ":2: unknown section [nums]");
    expect(&table, "d = 1\n[num]\n", ":1: key 'd' before any [section]");
    expect(&table, "[NUM]\nd = 1\n", ":2: unknown section [NUM]");
    expect(&table, "[num]\nD = 1\n", ":2: unknown key 'D' in [num]");
    /* the first problem in the file wins */
    expect(&table, "[num]\nd = 1\nx = 1\nd = 2\n", ":3: unknown key 'x' in [num]");

    ini_table_t nocase = table;
    nocase.nocase = true;
    cfg_t c;
    assert_int_equal(read_text(&nocase, "[NUM]\nD = 4\n[Word]\nColour = RED\n", &c, NULL), 0);
    assert_true(c.d == 4.0);
    assert_int_equal(c.colour, COLOUR_RED);

    ini_table_t skipping = table;
    skipping.skip_unknown_sections = true;
    assert_int_equal(
        read_text(&skipping, "x = 1\n[other]\nanything = at all\n[num]\nd = 2\n", &c, NULL), 0);
    assert_true(c.d == 2.0);
    expect(&skipping, "[num]\nzz = 1\n", ":2: unknown key 'zz' in [num]"); /* a known section */

    static const char *const others[] = {"other", NULL};
    ini_table_t listed = table;
    listed.skip_sections = others;
    assert_int_equal(read_text(&listed, "[Other]\nanything = 1\n[num]\nd = 3\n", &c, NULL), 0);
    expect(&listed, "[another]\nd = 1\n", ":2: unknown section [another]");
}

static void test_missing_required_key(void **state)
{
    (void)state;
    ini_table_t t = {.keys = required_keys, .count = 2};
    expect(&t, "[num]\nd = 1\n", ": missing key 'req' in [must]");
    cfg_t c;
    assert_int_equal(read_text(&t, "[must]\nreq = 0.5\n", &c, NULL), 0);
    assert_true(c.req == 0.5);
    /* a problem in the file is reported before the missing key */
    expect(&t, "[num]\nd = 11\n", ":2: d is outside its range 0 .. 10");
}

/* A loader's own wording replaces the default for the problems it words. */
static void own_message(const ini_issue_t *is, char *msg, size_t len)
{
    if (is->problem == INI_UNKNOWN_KEY)
        snprintf(msg, len, "unknown key '%s'", is->name);
    else if (is->problem == INI_BAD_NAME) {
        char names[64];
        ini_table_names(is->key, names, sizeof names);
        snprintf(msg, len, "[%s] %s must be %s, not '%s'", is->key->section, is->key->key, names,
                 is->value);
    } else
        ini_table_message(is, msg, len);
}

static void test_loader_wording(void **state)
{
    (void)state;
    ini_table_t t = table;
    t.message = own_message;
    expect(&t, "[num]\nzz = 1\n", ":2: unknown key 'zz'");
    expect(&t, "[word]\nmodel = floppy\n",
           ":2: [word] model must be torsional or rigid, not 'floppy'");
    expect(&t, "[num]\nd = x\n", ":2: d = 'x' is not a number"); /* the default */
}

static void test_file_problems(void **state)
{
    (void)state;
    cfg_t c;
    assert_int_equal(ini_table_read("/nonexistent/x.ini", &table, &c, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.ini: cannot open"));
    expect(&table, "[num]\nd = 1\nd = 2\n",
           ":3: duplicate key 'd' in [num] (first given on line 2)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_type_is_stored),
        cmocka_unit_test(test_type_errors),
        cmocka_unit_test(test_range_errors),
        cmocka_unit_test(test_unknown_keys_and_sections),
        cmocka_unit_test(test_missing_required_key),
        cmocka_unit_test(test_loader_wording),
        cmocka_unit_test(test_file_problems),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

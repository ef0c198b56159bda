/* Sweep files: [sweep] through a typed key table, [fixed] and [vary] entries with their lines. */
#include "host/sweep/sweep_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/sweep/sweep_options.h"
#include "host/util/ini_file.h"

_Static_assert(sizeof(sweep_command_t) == sizeof(int), "INI_ENUM stores an int");
_Static_assert(sizeof(sweep_combine_t) == sizeof(int), "INI_ENUM stores an int");

enum { M_SAMPLES = 1u << 0 };

static const ini_name_t command_names[] = {{"road", SWEEP_CMD_ROAD},
                                           {"bench sim", SWEEP_CMD_BENCH},
                                           {"hev sim", SWEEP_CMD_HEV},
                                           {NULL, 0}};
static const ini_name_t combine_names[] = {{"grid", SWEEP_GRID}, {"zip", SWEEP_ZIP}, {NULL, 0}};

/* Splits s into words at blanks and commas; "..." keeps blanks and commas in a word. Returns the
 * count, or -1 (more than max words, or one longer than len - 1, or an unclosed quote). */
static int split_words(const char *s, char (*out)[SWEEP_VALUE_MAX], int max)
{
    int n = 0;
    while (*s) {
        while (*s == ' ' || *s == '\t' || *s == ',')
            s++;
        if (!*s)
            break;
        if (n == max)
            return -1;
        size_t k = 0;
        bool quoted = *s == '"';
        if (quoted)
            s++;
        while (*s && (quoted ? *s != '"' : (*s != ' ' && *s != '\t' && *s != ','))) {
            if (k + 1 >= SWEEP_VALUE_MAX)
                return -1;
            out[n][k++] = *s++;
        }
        if (quoted && *s++ != '"')
            return -1;
        out[n++][k] = '\0';
    }
    return n;
}

static int parse_cycles(ini_file_t *f, const ini_key_t *k, void *base, const char *value)
{
    (void)k;
    sweep_file_t *sf = base;
    char words[SWEEP_MAX_CYCLES][SWEEP_VALUE_MAX];
    int n = split_words(value, words, SWEEP_MAX_CYCLES);
    if (n <= 0)
        return ini_file_fail(f, "cycles needs 1 to %d cycle names or files", SWEEP_MAX_CYCLES);
    for (int i = 0; i < n; i++)
        snprintf(sf->cycles[i], sizeof sf->cycles[i], "%s", words[i]);
    sf->cycle_count = (size_t)n;
    return 1;
}

static const ini_key_t sweep_keys[] = {
    {"sweep", "command", INI_ENUM, offsetof(sweep_file_t, command), .flags = INI_REQUIRED,
     .names = command_names},
    {"sweep", "base", INI_STRING, offsetof(sweep_file_t, base), .flags = INI_REQUIRED,
     .size = sizeof(((sweep_file_t *)0)->base)},
    {"sweep", "cycles", INI_CUSTOM, 0, .flags = INI_REQUIRED, .parse = parse_cycles},
    {"sweep", "combine", INI_ENUM, offsetof(sweep_file_t, combine), .names = combine_names},
    {"sweep", "samples", INI_LONG, offsetof(sweep_file_t, samples), 1, SWEEP_MAX_SAMPLES,
     .mark = M_SAMPLES},
    {"sweep", "seed", INI_U32, offsetof(sweep_file_t, seed), 0, 4294967295.0, .flags = 0},
    {"sweep", "keep_traces", INI_BOOL, offsetof(sweep_file_t, keep_traces), .flags = 0},
};

static const char *const entry_sections[] = {"fixed", "vary", NULL};

static const ini_table_t sweep_table = {
    .keys = sweep_keys,
    .count = sizeof sweep_keys / sizeof sweep_keys[0],
    .skip_sections = entry_sections, /* read by on_entry below, with their own grammar */
};

const char *sweep_command_name(sweep_command_t c)
{
    return c == SWEEP_CMD_ROAD ? "road" : c == SWEEP_CMD_BENCH ? "bench sim" : "hev sim";
}

void sweep_number_text(double x, char *out, size_t len)
{
    snprintf(out, len, "%.10g", x);
    if (!strcmp(out, "-0"))
        snprintf(out, len, "0");
}

/* Numbers canonicalised, words kept as written. */
static void canonical(const char *s, char *out, size_t len)
{
    double x;
    if (ini_parse_number(s, &x))
        sweep_number_text(x, out, len);
    else
        snprintf(out, len, "%s", s);
}

void sweep_param_value(const sweep_param_t *p, size_t i, char *out, size_t len)
{
    if (p->kind == SWEEP_LIST)
        snprintf(out, len, "%s", p->values[i]);
    else
        sweep_number_text(p->lo + (double)i * p->step, out, len);
}

static bool valid_name(const char *name)
{
    const char *dot = strchr(name, '.');
    if (!dot)
        return true; /* an option: checked against the command's */
    if (dot == name || !dot[1] || strchr(dot + 1, '.'))
        return false;
    for (const char *c = name; *c; c++)
        if (*c == ' ' || *c == '\t' || *c == '=' || *c == '[' || *c == ']')
            return false;
    return true;
}

/* An option value (every value of a list or range, the ends of a sample) acceptable? */
static int check_option(ini_file_t *f, const sweep_option_t *o, const sweep_param_t *p)
{
    char msg[240], v[SWEEP_VALUE_MAX];
    if ((p->kind == SWEEP_RANDOM || p->kind == SWEEP_LHS) && (o->words || o->whole))
        return ini_file_fail(f, "%s: random and lhs need a continuous number, %s is not one",
                             p->name, o->name);
    size_t n = p->kind == SWEEP_LIST || p->kind == SWEEP_RANGE ? p->count : 2;
    for (size_t i = 0; i < n; i++) {
        if (p->kind == SWEEP_LIST || p->kind == SWEEP_RANGE)
            sweep_param_value(p, i, v, sizeof v);
        else
            sweep_number_text(i == 0 ? p->lo : p->hi, v, sizeof v);
        if (!sweep_option_check(o, v, msg, sizeof msg))
            return ini_file_fail(f, "%s", msg);
    }
    return 1;
}

static bool number(const char *s, double *x)
{
    return ini_parse_number(s, x);
}

/* [vary] NAME = list V ... | range LO HI step S | random LO HI | lhs LO HI */
static int parse_vary(ini_file_t *f, sweep_param_t *p, const char *value)
{
    char w[SWEEP_MAX_LIST + 1][SWEEP_VALUE_MAX];
    int n = split_words(value, w, SWEEP_MAX_LIST + 1);
    static const char grammar[] = "list V1 V2 ..., range LO HI step S, random LO HI or lhs LO HI";
    if (n < 1)
        return ini_file_fail(f, "%s: expected %s", p->name, grammar);
    if (!strcmp(w[0], "list")) {
        if (n < 2)
            return ini_file_fail(f, "%s: list needs at least one value", p->name);
        if (n > SWEEP_MAX_LIST)
            return ini_file_fail(f, "%s: list has more than %d values (use range)", p->name,
                                 SWEEP_MAX_LIST - 1);
        p->kind = SWEEP_LIST;
        p->count = (size_t)n - 1;
        p->values = calloc(p->count, sizeof *p->values);
        if (!p->values)
            return ini_file_fail(f, "out of memory");
        for (size_t i = 0; i < p->count; i++)
            canonical(w[i + 1], p->values[i], SWEEP_VALUE_MAX);
        for (size_t i = 0; i < p->count; i++)
            for (size_t j = 0; j < i; j++)
                if (!strcmp(p->values[i], p->values[j]))
                    return ini_file_fail(f, "%s: list gives %s twice", p->name, p->values[i]);
        return 1;
    }
    if (!strcmp(w[0], "range")) {
        if (n != 5 || strcmp(w[3], "step") || !number(w[1], &p->lo) || !number(w[2], &p->hi) ||
            !number(w[4], &p->step))
            return ini_file_fail(f, "%s: expected range LO HI step S (numbers)", p->name);
        double span = (p->hi - p->lo) / p->step;
        if (p->step == 0.0 || span < -1e-9)
            return ini_file_fail(f, "%s: the step %g does not lead from %g to %g", p->name, p->step,
                                 p->lo, p->hi);
        if (span + 1.0 > SWEEP_MAX_RANGE)
            return ini_file_fail(f, "%s: range has more than %d values", p->name, SWEEP_MAX_RANGE);
        p->kind = SWEEP_RANGE;
        p->count = (size_t)floor(span + 1e-9) + 1;
        return 1;
    }
    if (!strcmp(w[0], "random") || !strcmp(w[0], "lhs")) {
        if (n != 3 || !number(w[1], &p->lo) || !number(w[2], &p->hi))
            return ini_file_fail(f, "%s: expected %s LO HI (numbers)", p->name, w[0]);
        if (!(p->lo < p->hi))
            return ini_file_fail(f, "%s: %s needs LO < HI (got %g, %g)", p->name, w[0], p->lo,
                                 p->hi);
        p->kind = w[0][0] == 'r' ? SWEEP_RANDOM : SWEEP_LHS;
        return 1;
    }
    return ini_file_fail(f, "%s: '%s' is not a way to vary; expected %s", p->name, w[0], grammar);
}

static int on_entry(ini_file_t *f, const char *section, const char *name, const char *value)
{
    sweep_file_t *sf = f->user;
    bool fixed = !strcmp(section, "fixed");
    if (!fixed && strcmp(section, "vary"))
        return 1; /* [sweep]: the table's */
    if (sf->count == SWEEP_MAX_PARAMS)
        return ini_file_fail(f, "more than %d parameters", SWEEP_MAX_PARAMS);
    if (strlen(name) >= SWEEP_NAME_MAX || !valid_name(name))
        return ini_file_fail(f,
                             "'%s' is not a parameter name (section.key of the base file, or "
                             "an option of %s)",
                             name, sweep_command_name(sf->command));
    for (size_t i = 0; i < sf->count; i++)
        if (!strcmp(sf->param[i].name, name))
            return ini_file_fail(f, "%s is given twice (first on line %d)", name,
                                 sf->param[i].line);
    sweep_param_t *p = &sf->param[sf->count++];
    if (fixed)
        sf->fixed_count++;
    snprintf(p->name, sizeof p->name, "%s", name);
    p->line = f->line;
    p->option = !strchr(name, '.');
    p->fixed = fixed;
    if (fixed) {
        p->kind = SWEEP_LIST;
        p->count = 1;
        p->values = calloc(1, sizeof *p->values);
        if (!p->values)
            return ini_file_fail(f, "out of memory");
        if (strlen(value) >= SWEEP_VALUE_MAX || !*value)
            return ini_file_fail(f, "%s: the value must be 1 to %d characters", name,
                                 SWEEP_VALUE_MAX - 1);
        canonical(value, p->values[0], SWEEP_VALUE_MAX);
    } else if (!parse_vary(f, p, value)) {
        return 0;
    }
    if (p->option) {
        const sweep_option_t *o = sweep_option_find(sf->command, name);
        if (!o) {
            char names[240];
            sweep_option_names(sf->command, names, sizeof names);
            return ini_file_fail(f,
                                 "'%s' is not an option of %s (%s; or section.key of the base "
                                 "file)",
                                 name, sweep_command_name(sf->command), names);
        }
        return check_option(f, o, p);
    }
    return 1;
}

int sweep_file_load(const char *path, sweep_file_t *sf, char *err, size_t err_len)
{
    memset(sf, 0, sizeof *sf);
    snprintf(sf->path, sizeof sf->path, "%s", path);
    sf->seed = 1;
    if (ini_table_read(path, &sweep_table, sf, NULL, err, err_len) != 0)
        return -1;
    if (ini_file_read(path, on_entry, sf, err, err_len) != 0) {
        sweep_file_free(sf); /* a refused file keeps nothing it allocated */
        return -1;
    }
    if (sf->command == SWEEP_CMD_HEV) {
        bool have = false;
        for (size_t i = 0; i < sf->count; i++)
            have = have || !strcmp(sf->param[i].name, "config");
        if (!have) {
            snprintf(err, err_len,
                     "%s: hev sim needs config (electric, series, parallel or split) "
                     "in [fixed] or [vary]",
                     path);
            sweep_file_free(sf);
            return -1;
        }
    }
    return 0;
}

void sweep_file_free(sweep_file_t *sf)
{
    for (size_t i = 0; i < sf->count; i++) {
        free(sf->param[i].values);
        sf->param[i].values = NULL;
    }
}

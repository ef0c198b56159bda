/* Strict INI reading shared by the parameter-file loaders: inih, line numbers, one error, typed key
 * tables. */
#ifndef INI_FILE_H
#define INI_FILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

typedef struct ini_file ini_file_t;

/* Called for every key = value; returns 1 to go on, or ini_file_fail(...) (which returns 0). */
typedef int (*ini_key_fn)(ini_file_t *f, const char *section, const char *name, const char *value);

struct ini_file {
    const char *path;
    void *user; /* the loader's own context */
    int line;   /* line being parsed (inih reads one line per reader call) */
    bool failed;
    int fail_line;
    char *err;
    size_t err_len;
    FILE *file;
    ini_key_fn on_key;
};

/* Records "PATH:LINE: message" (the first failure only) and returns 0 for inih. */
int ini_file_fail(ini_file_t *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The whole string is one finite number (surrounding blanks allowed). */
bool ini_parse_number(const char *s, double *out);

/* Parses path with on_key; 0, or -1 with one line in err: cannot open/read, the first syntax
 * error, or the first failure the handler reported (whichever comes first in the file). */
int ini_file_read(const char *path, ini_key_fn on_key, void *user, char *err, size_t err_len);

/* A bare name (no '/' or '.', not an existing file) means DATA/subdir/NAME.ini. */
void ini_file_resolve(const char *path_or_name, const char *subdir, char *out, size_t len);

/* ---- Typed key tables: a loader declares its keys, one reader walks them. ----
 * The reader finds the key's row (section and key; a section no row names is unknown), parses
 * the value by the row's type, checks the range and stores it at base + offset. Numbers are
 * checked as written in the file (a double) against [min, max], in the file's unit (the unit is
 * the key name's suffix: speed_max_rpm, mass_kg); whole-number types also refuse a fraction.
 * Messages are "PATH:LINE: problem" (PATH: problem for a missing key), worded by the table's
 * message function. */

typedef enum {
    INI_FLOAT,  /* float */
    INI_DOUBLE, /* double (sunrealtype) */
    INI_INT,    /* int, a whole number */
    INI_LONG,   /* long, a whole number */
    INI_U32,    /* uint32_t, a whole number */
    INI_BOOL,   /* bool: one of names (default true/false) */
    INI_ENUM,   /* int (a C enum): one of names */
    INI_STRING, /* char[size], copied */
    INI_CUSTOM, /* the row's parse function does it all */
} ini_type_t;

typedef struct {
    const char *name; /* NULL ends a list */
    int value;
} ini_name_t;

typedef struct ini_key ini_key_t;

/* INI_CUSTOM: parses value into base; 1, or ini_file_fail(...) (0). */
typedef int (*ini_parse_fn)(ini_file_t *f, const ini_key_t *k, void *base, const char *value);
/* Numbers: stores the checked value (file unit) at dst in place of the plain store, for a unit
 * or type conversion (rpm -> rad/s, fraction -> ppm). */
typedef void (*ini_store_fn)(void *dst, double value);

enum { INI_REQUIRED = 1u }; /* ini_key_t.flags: the file must give the key */

struct ini_key {
    const char *section, *key;
    ini_type_t type;
    size_t offset;           /* of the destination in the loader's struct */
    double min, max;         /* numbers: accepted range (inclusive) in the file's unit */
    unsigned flags;          /* INI_REQUIRED */
    unsigned mark;           /* the loader's bits, or'ed into *marks when the file gives the key */
    const ini_name_t *names; /* INI_ENUM, INI_BOOL: the accepted words, in message order */
    ini_store_fn store;      /* numbers: NULL = store by type */
    ini_parse_fn parse;      /* INI_CUSTOM */
    size_t size;             /* INI_STRING: destination size including the NUL */
};

typedef enum {
    INI_NO_SECTION,      /* a key before any [section] */
    INI_UNKNOWN_SECTION, /* no row names the section */
    INI_UNKNOWN_KEY,     /* the section is known, the key is not */
    INI_NOT_NUMBER,      /* not one finite number */
    INI_OUT_OF_RANGE,    /* outside [min, max] */
    INI_NOT_WHOLE,       /* a fraction for a whole-number type */
    INI_BAD_NAME,        /* not one of the names */
    INI_TOO_LONG,        /* a string longer than size - 1 */
    INI_MISSING,         /* an INI_REQUIRED key the file did not give */
} ini_problem_t;

typedef struct {
    ini_problem_t problem;
    const char *section, *name, *value; /* as in the file (value NULL for INI_MISSING) */
    const ini_key_t *key;               /* the row; NULL for the section problems and unknown key */
} ini_issue_t;

/* Words one problem into msg (the reader adds "PATH:LINE: "). */
typedef void (*ini_message_fn)(const ini_issue_t *is, char *msg, size_t len);

typedef struct {
    const ini_key_t *keys;
    size_t count;
    bool nocase;                      /* sections, keys and names match whatever their case */
    bool skip_unknown_sections;       /* sections no row names belong to another loader: skipped */
    const char *const *skip_sections; /* NULL-terminated sections another loader reads: skipped
                                       * (any case); or NULL */
    ini_message_fn message;           /* NULL: ini_table_message */
} ini_table_t;

/* Reads path with table t into base (defaults already there); ORs the mark of every key given
 * into *marks (if marks). 0, or -1 with one line in err (the first problem in the file, or the
 * first missing required key). */
int ini_table_read(const char *path, const ini_table_t *t, void *base, unsigned *marks, char *err,
                   size_t err_len);

/* The default wording:
 *   key 'K' before any [section] | unknown section [S] | unknown key 'K' in [S]
 *   K = 'V' is not a number | K is outside its range MIN .. MAX | K must be a whole number (got V)
 *   S.K 'V' is not A, B or C | K is longer than N characters | missing key 'K' in [S] */
void ini_table_message(const ini_issue_t *is, char *msg, size_t len);
/* "A, B or C" from a row's names (for a loader's own wording of INI_BAD_NAME). */
void ini_table_names(const ini_key_t *k, char *out, size_t len);

#endif

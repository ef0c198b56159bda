/* Strict INI reading shared by the parameter-file loaders: inih, line numbers, one error. */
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
    void *user;      /* the loader's own context */
    int line;        /* line being parsed (inih reads one line per reader call) */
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

#endif

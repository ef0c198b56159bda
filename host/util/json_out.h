/* Minimal streaming JSON writer for --json output and summary.json files. */
#ifndef JSON_OUT_H
#define JSON_OUT_H

#include <stdbool.h>
#include <stdio.h>

typedef struct {
    FILE *f;
    int depth;
    bool need_comma[16];
    char closer[16]; /* '}' or ']' for each open level */
} json_out_t;

void json_begin(json_out_t *j, FILE *f);              /* writes "{" */
void json_end(json_out_t *j);                         /* closes the top object, writes "\n" */
void json_key_object(json_out_t *j, const char *key); /* "key": { */
void json_key_array(json_out_t *j, const char *key);  /* "key": [ */
void json_close(json_out_t *j);                       /* } or ] of the innermost */
void json_num(json_out_t *j, const char *key, double value); /* NaN/inf written as null */
void json_int(json_out_t *j, const char *key, long long value);
void json_str(json_out_t *j, const char *key, const char *value);
void json_bool(json_out_t *j, const char *key, bool value);
void json_array_num(json_out_t *j, double value); /* an element of the innermost array */

#endif

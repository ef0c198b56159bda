/* A base INI file with some keys set to other values: the text its own loader then reads. */
#ifndef SWEEP_OVERLAY_H
#define SWEEP_OVERLAY_H

#include <stddef.h>
#include <stdio.h>

#define SWEEP_OVERLAY_MAX_BYTES (1u << 20) /* larger base files are refused */

typedef struct {
    const char *name; /* "section.key" */
    const char *value;
} sweep_kv_t;

/* Reads a whole text file (at most SWEEP_OVERLAY_MAX_BYTES) into a malloc'd NUL-terminated
 * buffer. 0, or -1 with "PATH: problem" in err. */
int sweep_overlay_read(const char *path, char **text, char *err, size_t err_len);

/* The base text with each name set to its value: a key line of that section is replaced
 * (names compare without case), a key the section lacks is added at the section's end, a
 * section the file lacks is appended. Comments and everything else are kept. Returns a
 * malloc'd text, or NULL (out of memory). The loader of the file decides what is valid. */
char *sweep_overlay_apply(const char *base, const sweep_kv_t *kv, size_t n);

/* Writes text to path through path.tmp and a rename. 0, or -1 with "PATH: problem" in err. */
int sweep_overlay_write(const char *path, const char *text, char *err, size_t err_len);
/* The same in two steps for a writer of its own: opens path.tmp (its name into tmp), or NULL
 * with err; then closes it and renames it to path (a write error removes it). 0 or -1. */
FILE *sweep_overlay_create(const char *path, char *tmp, size_t tmp_len, char *err, size_t err_len);
int sweep_overlay_commit(FILE *f, const char *tmp, const char *path, char *err, size_t err_len);

#endif

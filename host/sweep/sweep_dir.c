/* A sweep's output directory: sweep.ini, parts/, and which cases are still to do. */
#include "host/sweep/sweep_dir.h"

#include <errno.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "host/sweep/sweep_overlay.h"
#include "host/util/make_dirs.h"

int sweep_dir_prepare(const char *dir, const char *sweep_path, char *err, size_t err_len)
{
    char parts[PATH_MAX + 8], dst[PATH_MAX + 16], *text = NULL;
    snprintf(parts, sizeof parts, "%s/parts", dir);
    if (make_dirs(parts, NULL, 0) != 0) {
        snprintf(err, err_len, "%s: cannot create: %s", parts, strerror(errno));
        return -1;
    }
    snprintf(dst, sizeof dst, "%s/sweep.ini", dir);
    char src_real[PATH_MAX], dst_real[PATH_MAX];
    if (realpath(sweep_path, src_real) && realpath(dst, dst_real) && !strcmp(src_real, dst_real))
        return 0; /* run on the directory's own copy */
    if (sweep_overlay_read(sweep_path, &text, err, err_len) != 0)
        return -1;
    int rc = sweep_overlay_write(dst, text, err, err_len);
    free(text);
    return rc;
}

int sweep_dir_open(const char *dir, sweep_file_t *sf, sweep_plan_t *pl, char *err, size_t err_len)
{
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/sweep.ini", dir);
    memset(pl, 0, sizeof *pl);
    if (access(path, F_OK) != 0) {
        memset(sf, 0, sizeof *sf);
        snprintf(err, err_len, "%s: not a sweep directory (no sweep.ini)", dir);
        return -1;
    }
    if (sweep_file_load(path, sf, err, err_len) != 0 ||
        sweep_plan_make(pl, sf, err, err_len) != 0) {
        sweep_dir_close(sf, pl);
        return -1;
    }
    return 0;
}

void sweep_dir_close(sweep_file_t *sf, sweep_plan_t *pl)
{
    sweep_plan_free(pl);
    sweep_file_free(sf);
}

int sweep_dir_todo(const sweep_plan_t *pl, const sweep_records_t *rs, bool retry_failed,
                   size_t **todo, size_t *n)
{
    *todo = NULL;
    *n = 0;
    size_t *t = malloc((pl->count ? pl->count : 1) * sizeof *t);
    if (!t)
        return -1;
    sweep_case_t c;
    for (size_t i = 0; i < pl->count; i++) {
        sweep_case_get(pl, i, &c);
        const sweep_rec_t *r = sweep_records_find(rs, c.id);
        if (!r || r->state == SWEEP_REC_STARTED || (retry_failed && r->state == SWEEP_REC_FAILED))
            t[(*n)++] = i;
    }
    if (*n == 0) {
        free(t);
        return 0;
    }
    *todo = t;
    return 0;
}

void sweep_dir_fingerprint(const char *path, char out[17])
{
    char *text = NULL, err[300];
    out[0] = '\0';
    if (sweep_overlay_read(path, &text, err, sizeof err) != 0)
        return;
    uint64_t h = 0xcbf29ce484222325ull;
    for (const char *p = text; *p; p++)
        h = (h ^ (unsigned char)*p) * 0x100000001b3ull;
    snprintf(out, 17, "%016llx", (unsigned long long)h);
    free(text);
}

/* The base file of a sweep: overlay a case's keys, write the text to a scratch file, load it. */
#define _GNU_SOURCE /* memfd_create */
#include "host/sweep/sweep_base.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "host/files/cycle_file.h"
#include "host/files/hev_car_file.h"
#include "host/files/plant_file.h"
#include "host/files/vehicle_file.h"
#include "host/sweep/sweep_overlay.h"
#include "host/util/ini_file.h"

int sweep_base_open(sweep_base_t *b, const sweep_file_t *sf, char *err, size_t err_len)
{
    memset(b, 0, sizeof *b);
    b->fd = -1;
    b->sf = sf;
    ini_file_resolve(sf->base, sf->command == SWEEP_CMD_HEV ? "hev" : "vehicles", b->path,
                     sizeof b->path);
    char msg[600];
    if (sweep_overlay_read(b->path, &b->text, msg, sizeof msg) != 0) {
        snprintf(err, err_len, "%s: base = %s: %s", sf->path, sf->base, msg);
        return -1;
    }
    /* In memory: a file rewritten per vehicle on a disk file system is flushed at each close
     * (ext4 after a truncate), which made a road sweep wait on the disk. */
    b->fd = memfd_create("hevlab-sweep-base", MFD_CLOEXEC);
    if (b->fd >= 0) {
        snprintf(b->scratch, sizeof b->scratch, "/proc/self/fd/%d", b->fd);
        return 0;
    }
    const char *tmpdir = getenv("TMPDIR");
    snprintf(b->scratch, sizeof b->scratch, "%s/hevlab-sweep-XXXXXX",
             tmpdir && *tmpdir ? tmpdir : "/tmp");
    int fd = mkstemp(b->scratch);
    if (fd < 0) {
        snprintf(err, err_len, "%s: cannot make a scratch file", b->scratch);
        free(b->text);
        b->text = NULL;
        return -1;
    }
    close(fd);
    return 0;
}

void sweep_base_close(sweep_base_t *b)
{
    if (b->fd >= 0)
        close(b->fd);
    else if (b->scratch[0])
        unlink(b->scratch);
    b->fd = -1;
    free(b->text);
    b->text = NULL;
    b->scratch[0] = '\0';
}

char *sweep_base_apply(const sweep_base_t *b, const sweep_case_t *c)
{
    sweep_kv_t kv[SWEEP_MAX_PARAMS];
    size_t n = 0;
    for (size_t i = 0; i < c->count; i++)
        if (!c->param[i]->option)
            kv[n++] = (sweep_kv_t){c->param[i]->name, c->value[i]};
    return sweep_overlay_apply(b->text, kv, n);
}

/* "SCRATCH:LINE: problem" or "SCRATCH: problem" -> "problem"; true when a line was named. */
static bool strip_path(const char *scratch, const char *in, char *out, size_t len)
{
    bool line = false;
    size_t n = strlen(scratch);
    const char *p = in;
    if (!strncmp(in, scratch, n) && in[n] == ':') {
        p = in + n + 1;
        const char *q = p;
        while (*q >= '0' && *q <= '9')
            q++;
        if (q > p && *q == ':') {
            p = q + 1;
            line = true;
        }
        while (*p == ' ')
            p++;
    }
    snprintf(out, len, "%s", p);
    return line;
}

int sweep_base_load(sweep_base_t *b, const char *text, vehicle_params_t *v, char *msg, size_t len,
                    bool *of_a_line)
{
    bool line_dummy;
    if (!of_a_line)
        of_a_line = &line_dummy;
    *of_a_line = false;
    char err[600];
    size_t n = strlen(text);
    bool written;
    if (b->fd >= 0) {
        written = ftruncate(b->fd, 0) == 0 && pwrite(b->fd, text, n, 0) == (ssize_t)n;
    } else {
        FILE *f = fopen(b->scratch, "w");
        written = f && fputs(text, f) >= 0;
        written = f && fclose(f) == 0 && written;
    }
    if (!written) {
        snprintf(msg, len, "%s: cannot write the scratch file", b->scratch);
        return -1;
    }
    int rc;
    vehicle_params_t vv;
    if (b->sf->command == SWEEP_CMD_HEV) {
        hev_car_params_t car;
        vcu_params_t vcu;
        hev_car_defaults(&car);
        vcu_defaults(&vcu, VCU_CONFIG_SERIES);
        rc = hev_car_file_load(b->scratch, &car, &vcu, err, sizeof err);
    } else {
        rc = vehicle_load(b->scratch, &vv, err, sizeof err);
        if (rc == 0 && b->sf->command == SWEEP_CMD_BENCH) {
            bench_plant_params_t pp;
            rc = plant_file_load(b->scratch, &vv, &pp, err, sizeof err);
        }
        if (rc == 0 && v)
            *v = vv;
    }
    if (rc != 0)
        *of_a_line = strip_path(b->scratch, err, msg, len);
    return rc;
}

/* One parameter at one value over the base (with every [fixed] key). */
static int check_one(sweep_base_t *b, const sweep_plan_t *pl, const sweep_param_t *p,
                     const char *value, char *err, size_t err_len)
{
    static const sweep_param_t left_out = {.option = true}; /* not applied to the base */
    sweep_case_t c;
    sweep_case_get(pl, 0, &c);
    for (size_t i = 0; i < c.count; i++)
        if (c.param[i] == p)
            snprintf(c.value[i], SWEEP_VALUE_MAX, "%s", value);
        else if (!c.param[i]->fixed)
            c.param[i] = &left_out; /* the other varied keys stay as the base has them */
    char *text = sweep_base_apply(b, &c);
    if (!text) {
        snprintf(err, err_len, "%s: out of memory", b->sf->path);
        return -1;
    }
    char msg[600];
    bool of_a_line;
    int rc = sweep_base_load(b, text, NULL, msg, sizeof msg, &of_a_line);
    free(text);
    if (rc != 0 && !of_a_line)
        return 0; /* a set that does not fit together: the cases with it fail, recorded */
    if (rc != 0)
        snprintf(err, err_len, "%s:%d: %s = %s: refused by the %s file %s: %s", b->sf->path,
                 p->line, p->name, value, b->sf->command == SWEEP_CMD_HEV ? "car" : "vehicle",
                 b->sf->base, msg);
    return rc;
}

int sweep_base_validate(sweep_base_t *b, const sweep_plan_t *pl, char *err, size_t err_len)
{
    const sweep_file_t *sf = b->sf;
    for (size_t i = 0; i < sf->count; i++) {
        const sweep_param_t *p = &sf->param[i];
        if (p->option)
            continue;
        char v[SWEEP_VALUE_MAX];
        if (p->kind == SWEEP_RANDOM || p->kind == SWEEP_LHS) {
            for (int end = 0; end < 2; end++) {
                sweep_number_text(end ? p->hi : p->lo, v, sizeof v);
                if (check_one(b, pl, p, v, err, err_len))
                    return -1;
            }
            continue;
        }
        for (size_t k = 0; k < p->count; k++) {
            if (p->count > 100 && k != 0 && k != p->count - 1)
                continue;
            sweep_param_value(p, k, v, sizeof v);
            if (check_one(b, pl, p, v, err, err_len))
                return -1;
        }
    }
    for (size_t i = 0; i < sf->cycle_count; i++) {
        cycle_data_t d;
        char msg[600];
        if (cycle_load(sf->cycles[i], &d, msg, sizeof msg) != 0) {
            snprintf(err, err_len, "%s: cycles: %s", sf->path, msg);
            return -1;
        }
        cycle_free(&d);
    }
    return 0;
}

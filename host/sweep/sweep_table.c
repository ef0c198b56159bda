/* results.csv and summary.json of a sweep, assembled from the case records in case order. */
#include "host/sweep/sweep_table.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/sweep/sweep_overlay.h"
#include "host/util/json_out.h"
#include "host/util/ini_file.h"

#define MAX_COLUMNS 512

typedef struct {
    char name[SWEEP_FIGURE_NAME];
    double min, max, sum;
    size_t n;
    char min_id[17], max_id[17];
} column_t;

void sweep_table_count(const sweep_plan_t *pl, const sweep_records_t *rs, sweep_counts_t *n)
{
    memset(n, 0, sizeof *n);
    n->cases = pl->count;
    sweep_case_t c;
    for (size_t i = 0; i < pl->count; i++) {
        sweep_case_get(pl, i, &c);
        const sweep_rec_t *r = sweep_records_find(rs, c.id);
        if (!r)
            n->missing++;
        else if (r->state == SWEEP_REC_OK)
            n->ok++;
        else if (r->state == SWEEP_REC_FAILED)
            n->failed++;
        else
            n->started++, n->missing++;
    }
}

static void csv_field(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\" \n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static int find_column(column_t *cols, size_t *ncols, const char *name)
{
    for (size_t i = 0; i < *ncols; i++)
        if (!strcmp(cols[i].name, name))
            return (int)i;
    if (*ncols == MAX_COLUMNS)
        return -1;
    column_t *c = &cols[(*ncols)++];
    memset(c, 0, sizeof *c);
    snprintf(c->name, sizeof c->name, "%s", name);
    c->min = INFINITY;
    c->max = -INFINITY;
    return (int)(*ncols - 1);
}

static void write_summary(FILE *f, const sweep_plan_t *pl, const sweep_counts_t *n,
                          const column_t *cols, size_t ncols)
{
    json_out_t j;
    json_begin(&j, f);
    json_str(&j, "sweep", pl->sf->path);
    json_str(&j, "command", sweep_command_name(pl->sf->command));
    json_str(&j, "base", pl->sf->base);
    json_int(&j, "cases", (long long)n->cases);
    json_int(&j, "ok", (long long)n->ok);
    json_int(&j, "failed", (long long)n->failed);
    json_int(&j, "missing", (long long)n->missing);
    json_key_object(&j, "figures");
    for (size_t i = 0; i < ncols; i++) {
        if (!cols[i].n)
            continue;
        json_key_object(&j, cols[i].name);
        json_num(&j, "min", cols[i].min);
        json_str(&j, "min_case", cols[i].min_id);
        json_num(&j, "max", cols[i].max);
        json_str(&j, "max_case", cols[i].max_id);
        json_num(&j, "mean", cols[i].sum / (double)cols[i].n);
        json_close(&j);
    }
    json_close(&j);
    json_end(&j);
}

int sweep_table_write(const sweep_plan_t *pl, const sweep_records_t *rs, const char *dir,
                      sweep_counts_t *n, char *err, size_t err_len)
{
    const sweep_file_t *sf = pl->sf;
    column_t *cols = calloc(MAX_COLUMNS, sizeof *cols);
    sweep_result_t *res = malloc(sizeof *res);
    if (!cols || !res) {
        free(cols);
        free(res);
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    size_t ncols = 0;
    sweep_table_count(pl, rs, n);
    sweep_case_t c;
    for (size_t i = 0; i < pl->count; i++) { /* the figure columns and their statistics */
        sweep_case_get(pl, i, &c);
        const sweep_rec_t *r = sweep_records_find(rs, c.id);
        if (!r || r->state != SWEEP_REC_OK)
            continue;
        sweep_record_result(r, res);
        for (size_t k = 0; k < res->count; k++) {
            int ci = find_column(cols, &ncols, res->name[k]);
            if (ci < 0)
                continue;
            column_t *col = &cols[ci];
            double x;
            if (!ini_parse_number(res->value[k], &x))
                continue; /* a text figure has no range */
            if (x < col->min)
                col->min = x, snprintf(col->min_id, sizeof col->min_id, "%s", c.id);
            if (x > col->max)
                col->max = x, snprintf(col->max_id, sizeof col->max_id, "%s", c.id);
            col->sum += x;
            col->n++;
        }
    }
    char path[PATH_MAX], tmp[PATH_MAX + 8];
    snprintf(path, sizeof path, "%s/results.csv", dir);
    FILE *f = sweep_overlay_create(path, tmp, sizeof tmp, err, err_len);
    int rc = -1;
    if (!f)
        goto out;
    fputs("case,id,status,cycle", f);
    for (size_t k = 0; k < sf->count; k++)
        if (!sf->param[k].fixed)
            fprintf(f, ",%s", sf->param[k].name);
    for (size_t k = 0; k < ncols; k++)
        fprintf(f, ",%s", cols[k].name);
    fputs(",error\n", f);
    for (size_t i = 0; i < pl->count; i++) {
        sweep_case_get(pl, i, &c);
        const sweep_rec_t *r = sweep_records_find(rs, c.id);
        if (!r || r->state == SWEEP_REC_STARTED)
            continue;
        sweep_record_result(r, res);
        fprintf(f, "%zu,%s,%s,", i, c.id, res->ok ? "ok" : "failed");
        csv_field(f, c.cycle);
        for (size_t k = 0; k < c.count; k++)
            if (!c.param[k]->fixed) {
                fputc(',', f);
                csv_field(f, c.value[k]);
            }
        for (size_t k = 0; k < ncols; k++) {
            fputc(',', f);
            if (k < res->count && !strcmp(res->name[k], cols[k].name)) { /* the usual order */
                fputs(res->value[k], f);
                continue;
            }
            for (size_t m = 0; m < res->count; m++)
                if (!strcmp(res->name[m], cols[k].name)) {
                    fputs(res->value[m], f);
                    break;
                }
        }
        fputc(',', f);
        csv_field(f, res->error);
        fputc('\n', f);
    }
    if (sweep_overlay_commit(f, tmp, path, err, err_len) != 0)
        goto out;
    snprintf(path, sizeof path, "%s/summary.json", dir);
    f = sweep_overlay_create(path, tmp, sizeof tmp, err, err_len);
    if (!f)
        goto out;
    write_summary(f, pl, n, cols, ncols);
    rc = sweep_overlay_commit(f, tmp, path, err, err_len);
out:
    free(cols);
    free(res);
    return rc;
}

/* Sweep report: ok cases ranked by one figure; that figure against one parameter through gnuplot.
 */
#include "host/sweep/sweep_report.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/sink/plot.h"
#include "host/sweep/sweep_dir.h"
#include "host/util/host_error.h"
#include "host/util/ini_file.h"

typedef struct {
    size_t index;
    double y;
} ranked_t;

static int by_y(const void *a, const void *b)
{
    double d = ((const ranked_t *)a)->y - ((const ranked_t *)b)->y;
    return d < 0 ? -1 : d > 0 ? 1 : 0;
}

static const char *figure_of(const sweep_result_t *r, const char *name)
{
    for (size_t i = 0; i < r->count; i++)
        if (!strcmp(r->name[i], name))
            return r->value[i];
    return NULL;
}

static void safe_name(const char *s, char *out, size_t len)
{
    size_t n = 0;
    for (; *s && n + 1 < len; s++)
        out[n++] = (*s == '.' || *s == '/' || *s == ' ') ? '_' : *s;
    out[n] = '\0';
}

static int plot(const sweep_report_opts_t *o, const sweep_plan_t *pl, const ranked_t *rk, size_t n,
                const char *y)
{
    char xs[SWEEP_NAME_MAX], ys[SWEEP_FIGURE_NAME], dat[PATH_MAX], png[PATH_MAX], err[400];
    safe_name(o->x, xs, sizeof xs);
    safe_name(y, ys, sizeof ys);
    snprintf(dat, sizeof dat, "%s/%s_vs_%s.dat", o->dir, ys, xs);
    snprintf(png, sizeof png, "%s/%s_vs_%s.png", o->dir, ys, xs);
    FILE *f = fopen(dat, "w");
    if (!f) {
        fprintf(stderr, "hevlab: sweep report: %s: cannot write\n", dat);
        return EXIT_FAILURE_RUN;
    }
    sweep_case_t c;
    for (size_t i = 0; i < n; i++) {
        sweep_case_get(pl, rk[i].index, &c);
        fprintf(f, "%s %.9g\n", sweep_case_value(&c, o->x), rk[i].y);
    }
    fclose(f);
    size_t len = strlen(dat) + strlen(png) + 600;
    char *script = malloc(len);
    if (!script)
        return EXIT_FAILURE_RUN;
    snprintf(script, len,
             "%s\nset output '%s'\nset grid\nset xlabel '%s'\nset ylabel '%s'\nset key off\n"
             "set title 'sweep %s: %s against %s (%zu cases)'\nplot '%s' using 1:2 with points pt "
             "7 ps 0.6\n",
             plot_png_terminal(), png, o->x, y, o->dir, y, o->x, n, dat);
    int rc = plot_run(script, err, sizeof err);
    free(script);
    if (rc != 0) {
        fprintf(stderr, "hevlab: sweep report: %s\n", err);
        return EXIT_FAILURE_RUN;
    }
    printf("plot: %s\n", png);
    return EXIT_OK;
}

int sweep_report_run(const sweep_report_opts_t *o)
{
    char err[800];
    sweep_file_t *sf = malloc(sizeof *sf);
    sweep_plan_t pl;
    if (!sf || sweep_dir_open(o->dir, sf, &pl, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: sweep report: %s\n", sf ? err : "out of memory");
        free(sf);
        return EXIT_BAD_INPUT;
    }
    const char *y = o->y                             ? o->y
                    : sf->command == SWEEP_CMD_ROAD  ? "kwh_per_mi"
                    : sf->command == SWEEP_CMD_BENCH ? "energy_wh.net"
                                                     : "fuel_g";
    int rc = EXIT_OK;
    const sweep_param_t *xp = NULL;
    for (size_t i = 0; o->x && i < sf->count; i++)
        if (!strcmp(sf->param[i].name, o->x) && !sf->param[i].fixed)
            xp = &sf->param[i];
    sweep_records_t rs;
    ranked_t *rk = malloc((pl.count ? pl.count : 1) * sizeof *rk);
    sweep_result_t *res = malloc(sizeof *res);
    size_t n = 0;
    if (o->x && !xp) {
        fprintf(stderr, "hevlab: sweep report: --x %s is not a varied parameter of %s\n", o->x,
                sf->path);
        rc = EXIT_BAD_INPUT;
    } else if (!rk || !res || sweep_records_read(&rs, o->dir, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: sweep report: %s\n", rk && res ? err : "out of memory");
        rc = EXIT_FAILURE_RUN;
    } else {
        sweep_case_t c;
        for (size_t i = 0; i < pl.count; i++) {
            sweep_case_get(&pl, i, &c);
            const sweep_rec_t *r = sweep_records_find(&rs, c.id);
            if (!r || r->state != SWEEP_REC_OK)
                continue;
            sweep_record_result(r, res);
            const char *v = figure_of(res, y);
            double x;
            if (v && ini_parse_number(v, &x))
                rk[n++] = (ranked_t){i, x};
        }
        sweep_records_free(&rs);
        if (n == 0) {
            fprintf(stderr, "hevlab: sweep report: no ok case has the figure %s\n", y);
            rc = EXIT_BAD_INPUT;
        }
    }
    if (rc == EXIT_OK) {
        qsort(rk, n, sizeof *rk, by_y);
        printf("%s sweep %s: %zu ok cases, best by %s (%s first)\n",
               sweep_command_name(sf->command), o->dir, n, y, o->maximise ? "largest" : "smallest");
        size_t best = o->best ? o->best : 5;
        for (size_t k = 0; k < best && k < n; k++) {
            size_t i = o->maximise ? n - 1 - k : k;
            sweep_case_t c;
            sweep_case_get(&pl, rk[i].index, &c);
            printf("  %zu. case %zu (%s) %s = %.6g: cycle %s", k + 1, rk[i].index, c.id, y, rk[i].y,
                   c.cycle);
            for (size_t p = 0; p < c.count; p++)
                if (!c.param[p]->fixed)
                    printf(", %s = %s", c.param[p]->name, c.value[p]);
            printf("\n");
        }
        if (o->x)
            rc = plot(o, &pl, rk, n, y);
    }
    free(rk);
    free(res);
    sweep_dir_close(sf, &pl);
    free(sf);
    return rc;
}

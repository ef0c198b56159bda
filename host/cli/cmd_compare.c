/* hevlab compare: difference of one signal between two traces, fitted as (B - A) = m A + c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "host/util/trace_csv.h"

int cmd_compare(int argc, char **argv);

typedef struct {
    size_t n;
    double slope, offset, rms, max_abs, r2;
} compare_fit_t;

static void compare_help(FILE *f)
{
    fputs("usage: hevlab compare A.csv B.csv --signal NAME [--time NAME] [--json]\n\n"
          "Interpolates B's signal onto A's times (inside B's time span), forms d = B - A and\n"
          "fits d = m A + c by least squares (SPEC 5: slope and offset near zero = agreement).\n"
          "Prints slope m, offset c, RMS and max |d|.\n\n"
          "  --signal NAME   column to compare (e.g. dm_torque_nm)\n"
          "  --time NAME     time column (default: time_s, or t_s where there is no time_s:\n"
          "                  bench traces use time_s, hev sim / hev fil traces t_s)\n"
          "  --json          one JSON object on stdout\n"
          "Exit status: 0 ok, 2 bad input (missing file or column, one line on stderr).\n",
          f);
}

static compare_fit_t compare_fit(const csv_table_t *a, const csv_table_t *b, int ta, int sa, int tb,
                                 int sb)
{
    compare_fit_t r = {0};
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    double t_lo = csv_table_at(b, 0, tb), t_hi = csv_table_at(b, b->rows - 1, tb);
    size_t cursor = 0;
    for (size_t i = 0; i < a->rows; i++) {
        double t = csv_table_at(a, i, ta);
        if (t < t_lo || t > t_hi)
            continue;
        double x = csv_table_at(a, i, sa);
        double d = csv_table_interp(b, tb, sb, t, &cursor) - x;
        r.n++;
        sx += x;
        sy += d;
        sxx += x * x;
        sxy += x * d;
        syy += d * d;
        r.max_abs = fabs(d) > r.max_abs ? fabs(d) : r.max_abs;
    }
    if (!r.n)
        return r;
    double n = (double)r.n;
    double vx = sxx - sx * sx / n, cxy = sxy - sx * sy / n, vy = syy - sy * sy / n;
    r.slope = vx > 0.0 ? cxy / vx : 0.0;
    r.offset = (sy - r.slope * sx) / n;
    r.rms = sqrt(syy / n);
    r.r2 = (vx > 0.0 && vy > 0.0) ? cxy * cxy / (vx * vy) : 0.0;
    return r;
}

int cmd_compare(int argc, char **argv)
{
    if (cli_wants_help(argc, argv)) {
        compare_help(stdout);
        return EXIT_OK;
    }
    const char *files[2] = {0}, *signal = NULL, *tname_opt = NULL, *tname = "time_s";
    bool json = false;
    int nfiles = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json"))
            json = true;
        else if (!strcmp(argv[i], "--signal") || !strcmp(argv[i], "--time")) {
            if (i + 1 >= argc)
                return cli_usage_error("compare: %s needs a value", argv[i]);
            if (!strcmp(argv[i], "--signal"))
                signal = argv[++i];
            else
                tname_opt = argv[++i];
        } else if (!strncmp(argv[i], "--", 2))
            return cli_usage_error("compare: unknown option '%s' (see --help)", argv[i]);
        else if (nfiles < 2)
            files[nfiles++] = argv[i];
        else
            return cli_usage_error("compare: more than two files given ('%s')", argv[i]);
    }
    if (nfiles != 2 || !signal)
        return cli_usage_error("compare: need A.csv B.csv --signal NAME (see --help)");
    csv_table_t t[2];
    char err[512];
    int cols[2][2];
    for (int k = 0; k < 2; k++) {
        if (csv_table_read(files[k], &t[k], err, sizeof err)) {
            if (k)
                csv_table_free(&t[0]);
            return cli_usage_error("compare: %s", err);
        }
        if (csv_table_cut_note(&t[k], files[k], err, sizeof err))
            fprintf(stderr, "hevlab: compare: %s\n", err);
        tname = tname_opt ? tname_opt : csv_table_column(&t[k], "time_s") >= 0 ? "time_s" : "t_s";
        cols[k][0] = csv_table_column(&t[k], tname);
        cols[k][1] = csv_table_column(&t[k], signal);
        if (cols[k][0] < 0 || cols[k][1] < 0) {
            const char *missing = cols[k][0] < 0 ? tname : signal;
            for (int m = 0; m <= k; m++)
                csv_table_free(&t[m]);
            return cli_usage_error("compare: %s: no column '%s'", files[k], missing);
        }
        /* Interpolation needs time in order: a decreasing time would give a silent wrong fit. */
        for (size_t i = 1; i < t[k].rows; i++) {
            if (csv_table_at(&t[k], i, cols[k][0]) < csv_table_at(&t[k], i - 1, cols[k][0])) {
                for (int m = 0; m <= k; m++)
                    csv_table_free(&t[m]);
                return cli_usage_error("compare: %s: '%s' decreases at data row %zu", files[k],
                                       tname, i + 1);
            }
        }
    }
    compare_fit_t r = compare_fit(&t[0], &t[1], cols[0][0], cols[0][1], cols[1][0], cols[1][1]);
    csv_table_free(&t[0]);
    csv_table_free(&t[1]);
    if (r.n < 2)
        return cli_usage_error("compare: the two traces share fewer than 2 instants of '%s'",
                               tname);
    if (!isfinite(r.slope) || !isfinite(r.offset) || !isfinite(r.rms) || !isfinite(r.max_abs))
        return cli_usage_error("compare: '%s' values too large to fit (the sums overflow)", signal);
    if (json) {
        json_out_t j;
        json_begin(&j, stdout);
        json_str(&j, "a", files[0]);
        json_str(&j, "b", files[1]);
        json_str(&j, "signal", signal);
        json_int(&j, "points", (long long)r.n);
        json_num(&j, "slope", r.slope);
        json_num(&j, "offset", r.offset);
        json_num(&j, "rms_difference", r.rms);
        json_num(&j, "max_abs_difference", r.max_abs);
        json_num(&j, "r2", r.r2);
        json_end(&j);
    } else {
        printf("compare %s: B - A = m A + c over %zu points\n", signal, r.n);
        printf("  slope m %.6g  offset c %.6g  rms %.6g  max |B - A| %.6g  (r^2 %.3f)\n", r.slope,
               r.offset, r.rms, r.max_abs, r.r2);
    }
    return EXIT_OK;
}

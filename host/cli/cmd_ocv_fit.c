/* `hevlab ocv-fit`: least-squares OCV-vs-SOC polynomial from a user's measurements, with residuals.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/files/hev_ocv_csv.h"
#include "host/hev/hev_polyfit.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"

int cmd_ocv_fit(int argc, char **argv);

static const char ocv_fit_help[] =
    "usage: hevlab ocv-fit FILE.csv [--column NAME] [--cells N] [--degree K] [--json]\n\n"
    "Fits the per-cell open-circuit voltage v(soc) = sum_k c_k x^k, x = 2 soc - 1 (the form of\n"
    "common/hev/ocv.h) by least squares and prints the coefficients and the residual of every "
    "point.\n"
    "FILE: header 'soc_frac,<voltage column>[,...]' then one row of numbers per point (SOC 0..1,\n"
    "strictly increasing). A voltage column whose name ends in '_per_cell' holds cell voltages;\n"
    "any other holds the voltage of N cells in series and is divided by N.\n"
    "  --column NAME the voltage column to fit (needed when the file has several)\n"
    "  --cells N    cells in series of the measured pack (default 6)\n"
    "  --degree K   polynomial degree 1..9 (default 7; NiMH needs 6-7 for the steep top)\n"
    "  --json       one JSON object on stdout\n"
    "Bad files give one line FILE:LINE: problem on stderr and exit status 2.\n";

typedef struct {
    const char *path;
    const char *column;
    int cells;
    int degree;
    bool json;
} ocv_fit_opts_t;

static int parse_int_opt(const char *name, const char *val, int lo, int hi, int *out)
{
    double d;
    if (!val || !cli_parse_double(val, &d) || d != floor(d) || d < lo || d > hi)
        return cli_usage_error("ocv-fit: %s needs an integer %d..%d (got '%s')", name, lo, hi,
                               val ? val : "nothing");
    *out = (int)d;
    return 0;
}

static int parse_opts(int argc, char **argv, ocv_fit_opts_t *o)
{
    o->path = NULL;
    o->column = NULL;
    o->cells = 6;
    o->degree = 7;
    o->json = false;
    for (int i = 1; i < argc; i++) {
        int rc = 0;
        if (!strcmp(argv[i], "--json"))
            o->json = true;
        else if (!strcmp(argv[i], "--column")) {
            if (i + 1 >= argc)
                return cli_usage_error("ocv-fit: --column needs a column name");
            o->column = argv[++i];
        } else if (!strcmp(argv[i], "--cells"))
            rc = parse_int_opt("--cells", i + 1 < argc ? argv[++i] : NULL, 1, 200, &o->cells);
        else if (!strcmp(argv[i], "--degree"))
            rc = parse_int_opt("--degree", i + 1 < argc ? argv[++i] : NULL, 1,
                               HEV_POLYFIT_MAX_DEGREE, &o->degree);
        else if (argv[i][0] == '-')
            return cli_usage_error("ocv-fit: unknown option '%s'", argv[i]);
        else if (!o->path)
            o->path = argv[i];
        else
            return cli_usage_error("ocv-fit: one file at a time ('%s' is extra)", argv[i]);
        if (rc)
            return rc;
    }
    if (!o->path)
        return cli_usage_error("ocv-fit: name a CSV file (hevlab ocv-fit --help)");
    return 0;
}

/* Smallest slope dv/dsoc over [0,1] on a fine grid (a fit that is not monotone cannot be inverted).
 */
static double min_slope_v(const double *c, int degree)
{
    double m = INFINITY;
    for (int i = 0; i < 1000; i++) {
        double s0 = i / 1000.0, s1 = (i + 1) / 1000.0;
        double d =
            (hev_polyval(c, degree, 2 * s1 - 1) - hev_polyval(c, degree, 2 * s0 - 1)) / (s1 - s0);
        m = d < m ? d : m;
    }
    return m;
}

static void print_text(const ocv_fit_opts_t *o, const hev_ocv_points_t *pts, const double *cell_v,
                       const double *c, double rms_mv, double max_mv)
{
    printf("ocv-fit %s: %zu points, %d cells, degree %d, x = 2 soc - 1, volts per cell\n", o->path,
           pts->count, o->cells, o->degree);
    for (int k = 0; k <= o->degree; k++)
        printf("c%d = %.9g\n", k, c[k]);
    printf("C initializer (common/hev/ocv.h coef_v): {");
    for (int k = 0; k <= o->degree; k++)
        printf("%s%.9ef", k ? ", " : "", c[k]);
    printf("}\n%-10s %-12s %-12s %s\n", "soc_frac", "cell_v", "fit_v", "residual_mv");
    for (size_t i = 0; i < pts->count; i++) {
        double fit = hev_polyval(c, o->degree, 2 * pts->soc_frac[i] - 1);
        printf("%-10.4f %-12.6f %-12.6f %+.4f\n", pts->soc_frac[i], cell_v[i], fit,
               (fit - cell_v[i]) * 1e3);
    }
    printf("rms residual %.4f mV per cell, max %.4f mV per cell (%.4f mV per pack of %d)\n", rms_mv,
           max_mv, max_mv * o->cells, o->cells);
    double ms = min_slope_v(c, o->degree);
    printf("monotone on [0,1]: %s (min slope %.4f V per unit SOC)\n", ms > 0 ? "yes" : "NO", ms);
}

static void print_json(const ocv_fit_opts_t *o, const hev_ocv_points_t *pts, const double *cell_v,
                       const double *c, double rms_mv, double max_mv)
{
    json_out_t j;
    json_begin(&j, stdout);
    json_str(&j, "file", o->path);
    json_int(&j, "points", (long long)pts->count);
    json_int(&j, "cells", o->cells);
    json_int(&j, "degree", o->degree);
    json_str(&j, "variable", "x = 2 soc - 1");
    json_key_array(&j, "coef_v_per_cell");
    for (int k = 0; k <= o->degree; k++)
        json_array_num(&j, c[k]);
    json_close(&j);
    json_key_array(&j, "residual_mv_per_cell");
    for (size_t i = 0; i < pts->count; i++)
        json_array_num(&j, (hev_polyval(c, o->degree, 2 * pts->soc_frac[i] - 1) - cell_v[i]) * 1e3);
    json_close(&j);
    json_num(&j, "rms_residual_mv_per_cell", rms_mv);
    json_num(&j, "max_residual_mv_per_cell", max_mv);
    json_bool(&j, "monotone", min_slope_v(c, o->degree) > 0);
    json_end(&j);
}

static int fit_and_print(const ocv_fit_opts_t *op, hev_ocv_points_t *pts)
{
    ocv_fit_opts_t o = *op;
    char err[600];
    if (hev_ocv_csv_load(o.path, o.column, pts, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return EXIT_BAD_INPUT;
    }
    if (pts->count <= (size_t)o.degree)
        return cli_usage_error("%s: %zu points cannot determine a degree-%d polynomial (need %d)",
                               o.path, pts->count, o.degree, o.degree + 1);
    double x[HEV_OCV_CSV_MAX_POINTS], cell_v[HEV_OCV_CSV_MAX_POINTS], c[HEV_POLYFIT_MAX_DEGREE + 1];
    for (size_t i = 0; i < pts->count; i++) {
        x[i] = 2.0 * pts->soc_frac[i] - 1.0;
        cell_v[i] = pts->per_cell ? pts->voltage_v[i] : pts->voltage_v[i] / o.cells;
    }
    if (hev_polyfit(x, cell_v, pts->count, o.degree, c) != 0)
        return cli_usage_error("%s: the points do not determine the fit", o.path);
    double ss = 0.0, mx = 0.0;
    for (size_t i = 0; i < pts->count; i++) {
        double r = (hev_polyval(c, o.degree, x[i]) - cell_v[i]) * 1e3;
        ss += r * r;
        mx = fabs(r) > mx ? fabs(r) : mx;
    }
    double rms = sqrt(ss / (double)pts->count);
    if (o.json)
        print_json(&o, pts, cell_v, c, rms, mx);
    else
        print_text(&o, pts, cell_v, c, rms, mx);
    return EXIT_OK;
}

int cmd_ocv_fit(int argc, char **argv)
{
    if (cli_wants_help(argc, argv)) {
        fputs(ocv_fit_help, stdout);
        return EXIT_OK;
    }
    ocv_fit_opts_t o;
    int rc = parse_opts(argc, argv, &o);
    if (rc)
        return rc;
    hev_ocv_points_t *pts = malloc(sizeof *pts);
    if (!pts)
        return EXIT_FAILURE_RUN;
    rc = fit_and_print(&o, pts);
    free(pts);
    return rc;
}
/* `hevlab cycle`: statistics of a built-in drive cycle or a cycle file; list of built-ins. */
#include <stdio.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/files/cycle_file.h"
#include "common/vehicle/cycle_stats.h"
#include "host/util/host_error.h"
#include "host/util/json_out.h"
#include "common/base/units.h"

int cmd_cycle(int argc, char **argv);

static const char cycle_help[] =
    "usage: hevlab cycle info NAME|FILE [--json]\n"
    "       hevlab cycle list\n\n"
    "info: duration, distance, max and mean speed, max acceleration and deceleration and idle\n"
    "      fraction of a cycle. NAME is a built-in cycle (udds hwfet us06 sc03 nycc la92 ftp75\n"
    "      wltc3b nedc); FILE a CSV with a header time_s,speed_mps (or speed_mph / speed_kmh)\n"
    "      or an EPA two-column schedule text with its header.\n"
    "      --json   one JSON object on stdout\n"
    "list: the built-in cycles with their duration and distance.\n";

static void print_stats_text(const cycle_data_t *d, const cycle_stats_t *s)
{
    printf("cycle          %s (%s)\n", d->name, d->path);
    printf("samples        %u\n", s->samples);
    printf("duration       %.0f s\n", (double)s->duration_s);
    printf("distance       %.4f km (%.4f mi)\n", (double)s->distance_m / 1000.0,
           (double)s->distance_m / 1609.344);
    printf("max speed      %.2f km/h (%.1f mph)\n", (double)kmh_from_mps(s->max_speed_mps),
           (double)mph_from_mps(s->max_speed_mps));
    printf("mean speed     %.2f km/h (%.2f mph)\n", (double)kmh_from_mps(s->mean_speed_mps),
           (double)mph_from_mps(s->mean_speed_mps));
    printf("max accel      %.3f m/s^2\n", (double)s->max_accel_mps2);
    printf("max decel      %.3f m/s^2\n", (double)s->max_decel_mps2);
    printf("idle fraction  %.3f\n", (double)s->idle_fraction);
}

static void print_stats_json(const cycle_data_t *d, const cycle_stats_t *s)
{
    json_out_t j;
    json_begin(&j, stdout);
    json_str(&j, "cycle", d->name);
    json_str(&j, "path", d->path);
    json_int(&j, "samples", s->samples);
    json_num(&j, "duration_s", s->duration_s);
    json_num(&j, "distance_km", s->distance_m / 1000.0);
    json_num(&j, "max_speed_mps", s->max_speed_mps);
    json_num(&j, "max_speed_kmh", kmh_from_mps(s->max_speed_mps));
    json_num(&j, "mean_speed_mps", s->mean_speed_mps);
    json_num(&j, "mean_speed_kmh", kmh_from_mps(s->mean_speed_mps));
    json_num(&j, "max_accel_mps2", s->max_accel_mps2);
    json_num(&j, "max_decel_mps2", s->max_decel_mps2);
    json_num(&j, "idle_fraction", s->idle_fraction);
    json_end(&j);
}

static int cycle_info(int argc, char **argv)
{
    const char *which = NULL;
    bool json = false;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json"))
            json = true;
        else if (argv[i][0] == '-')
            return cli_usage_error("cycle info: unknown option '%s'", argv[i]);
        else if (!which)
            which = argv[i];
        else
            return cli_usage_error("cycle info: one cycle at a time ('%s' is extra)", argv[i]);
    }
    if (!which)
        return cli_usage_error("cycle info: name a cycle or a file (hevlab cycle --help)");
    cycle_data_t d;
    char err[512];
    if (cycle_load(which, &d, err, sizeof err) != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return EXIT_BAD_INPUT;
    }
    cycle_stats_t s = cycle_stats_compute(&d.cycle);
    if (json)
        print_stats_json(&d, &s);
    else
        print_stats_text(&d, &s);
    cycle_free(&d);
    return EXIT_OK;
}

static int cycle_list(void)
{
    for (const char *const *b = cycle_builtin_names; *b; b++) {
        cycle_data_t d;
        char err[512];
        if (cycle_load(*b, &d, err, sizeof err) != 0) {
            fprintf(stderr, "hevlab: %s\n", err);
            return EXIT_FAILURE_RUN;
        }
        cycle_stats_t s = cycle_stats_compute(&d.cycle);
        printf("%-8s %5.0f s %8.3f km\n", *b, (double)s.duration_s, (double)s.distance_m / 1000.0);
        cycle_free(&d);
    }
    return EXIT_OK;
}

int cmd_cycle(int argc, char **argv)
{
    if (cli_wants_help(argc, argv)) {
        fputs(cycle_help, stdout);
        return EXIT_OK;
    }
    if (argc >= 2 && !strcmp(argv[1], "info"))
        return cycle_info(argc - 1, argv + 1);
    if (argc >= 2 && !strcmp(argv[1], "list")) {
        if (argc > 2)
            return cli_usage_error("cycle list: takes no arguments ('%s' given)", argv[2]);
        return cycle_list();
    }
    if (argc < 2)
        return cli_usage_error("cycle: no subcommand given: info or list (hevlab cycle --help)");
    return cli_usage_error("cycle: unknown subcommand '%s': info or list (hevlab cycle --help)",
                           argv[1]);
}

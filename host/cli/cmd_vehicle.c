/* `hevlab vehicle import fastsim`: a hevlab vehicle file from a row of FASTSim's vehicle database.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/cli/cli.h"
#include "host/files/fastsim_vehicle.h"
#include "host/files/vehicle_file.h"
#include "host/util/host_error.h"

int cmd_vehicle(int argc, char **argv);

static const char vehicle_help[] =
    "usage: hevlab vehicle import fastsim FILE.csv (--select N | --name TEXT) [--out FILE.ini]\n\n"
    "Writes a hevlab vehicle file (docs/parameters.md) from one row of FASTSim's vehicle\n"
    "database (FASTSim_py_veh_db.csv: a header, one vehicle a row) that mirrors FASTSim's\n"
    "battery-electric model: its mass rule, the motor curve against output power (the row's\n"
    "or FASTSim's default by motor size), trans_eff as the physical drivetrain law, the\n"
    "logistic regen share, the battery round trip and aux_kw; provenance in comments.\n"
    "Engines, fuel cells and hybrids are refused (hevlab has no engine model for them).\n"
    "  --select N   the row whose `selection` is N\n"
    "  --name TEXT  the row whose `Scenario name` is TEXT (case-insensitive)\n"
    "  --out FILE   write there (refuses to overwrite; default: standard output); the file is\n"
    "               then loaded back to check it\n"
    "Exit status: 0 ok, 2 bad input or a row hevlab cannot represent, 1 write failed.\n";

int cmd_vehicle(int argc, char **argv)
{
    if (cli_wants_help(argc, argv) || argc < 2) {
        fputs(vehicle_help, argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_BAD_INPUT : EXIT_OK;
    }
    if (strcmp(argv[1], "import") != 0)
        return cli_usage_error("vehicle: unknown action '%s' (hevlab vehicle --help)", argv[1]);
    if (argc < 3 || strcmp(argv[2], "fastsim") != 0)
        return cli_usage_error("vehicle import: the format is 'fastsim' (the only one), not '%s'",
                               argc < 3 ? "" : argv[2]);
    const char *csv = NULL, *out_path = NULL;
    fastsim_pick_t pick = {0};
    bool have_pick = false;
    for (int i = 3; i < argc; i++) {
        const char *a = argv[i];
        bool has_val = i + 1 < argc;
        if ((!strcmp(a, "--select") || !strcmp(a, "--name") || !strcmp(a, "--out")) && !has_val)
            return cli_usage_error("vehicle import: option '%s' needs a value", a);
        if (!strcmp(a, "--select") || !strcmp(a, "--name")) {
            if (have_pick)
                return cli_usage_error("vehicle import: give one of --select and --name, once");
            have_pick = true;
            if (!strcmp(a, "--name")) {
                pick.by_name = true;
                pick.name = argv[++i];
            } else {
                double n;
                if (!cli_parse_double(argv[++i], &n) || n < 0 || n > 1e9 || n != (long)n)
                    return cli_usage_error(
                        "vehicle import: --select takes a whole number, not '%s'", argv[i]);
                pick.selection = (long)n;
            }
        } else if (!strcmp(a, "--out")) {
            out_path = argv[++i];
        } else if (a[0] == '-' || csv) {
            return cli_usage_error("vehicle import: unknown argument '%s' (hevlab vehicle --help)",
                                   a);
        } else {
            csv = a;
        }
    }
    if (!csv)
        return cli_usage_error("vehicle import fastsim: FILE.csv is required");
    if (!have_pick)
        return cli_usage_error("vehicle import fastsim: --select N or --name TEXT is required");
    FILE *out = stdout;
    if (out_path) {
        if (access(out_path, F_OK) == 0)
            return cli_usage_error("vehicle import: %s exists (not overwritten)", out_path);
        out = fopen(out_path, "w");
        if (!out) {
            fprintf(stderr, "hevlab: %s: cannot write: %s\n", out_path, strerror(errno));
            return EXIT_BAD_INPUT;
        }
    }
    char err[600];
    fastsim_import_info_t info;
    int rc = fastsim_vehicle_import(csv, &pick, out, &info, err, sizeof err);
    if (out_path) {
        bool close_failed = fclose(out) != 0;
        if (rc == 0 && close_failed) {
            snprintf(err, sizeof err, "%s: write failed", out_path);
            rc = -2;
        }
        if (rc != 0)
            remove(out_path);
    }
    if (rc != 0) {
        fprintf(stderr, "hevlab: %s\n", err);
        return rc == -2 ? EXIT_FAILURE_RUN : EXIT_BAD_INPUT;
    }
    if (out_path) {
        vehicle_params_t v;
        if (vehicle_load(out_path, &v, err, sizeof err) != 0) {
            fprintf(stderr, "hevlab: the written file does not load back: %s\n", err);
            remove(out_path);
            return EXIT_FAILURE_RUN;
        }
        fprintf(stderr, "hevlab: %s: selection %ld '%s' (line %d), %.1f kg\n", out_path,
                info.selection, info.name, info.line, info.mass_kg);
    }
    return EXIT_OK;
}

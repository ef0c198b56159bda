/* FASTSim vehicle database rows (FASTSim_py_veh_db.csv) to hevlab vehicle files mirroring FASTSim's
 * battery-electric model. */
#ifndef FASTSIM_VEHICLE_H
#define FASTSIM_VEHICLE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

/* Which row: by its `selection` number, or by its `Scenario name` (exact, case-insensitive). */
typedef struct {
    bool by_name;
    long selection;
    const char *name;
} fastsim_pick_t;

/* What was imported (for the command's one-line report). */
typedef struct {
    long selection;
    char name[128];
    double mass_kg;
    int line; /* of the row in the CSV */
} fastsim_import_info_t;

/* Reads the database at csv_path, picks one row and writes a hevlab vehicle file (INI) to out:
 * FASTSim's mass rule, drag, rolling, wheel inertia, trans_eff as the physical drivetrain law,
 * the motor curve against output power (the row's mc_eff_map, or FASTSim's default blend),
 * the logistic regen share, the battery round trip, aux_kw; provenance in comments. Refuses
 * (returns -1, "PATH:LINE:COLUMN: problem" in err): unreadable CSV, a header without a column
 * the mapping needs, no such row or two rows of that name, a field that is not a number, and
 * rows hevlab cannot represent (anything but BEV, or a BEV with an engine or fuel store),
 * naming what is missing. */
int fastsim_vehicle_import(const char *csv_path, const fastsim_pick_t *pick, FILE *out,
                           fastsim_import_info_t *info, char *err, size_t err_len);

#endif

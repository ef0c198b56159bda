/* Sweep files: bad ones give one clear "FILE:LINE: problem" (base-file keys refused by name by
 * their loader). */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/sweep/sweep_base.h"
#include "host/sweep/sweep_cases.h"

static char err[1000];
static char path[128];

static void write_tmp(const char *text)
{
    snprintf(path, sizeof path, "/tmp/sweep-ut-%d-file.ini", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* Loads, lays out and validates against the base file: 0 or -1 with err. */
static int load_all(const char *text)
{
    static sweep_file_t sf;
    sweep_plan_t pl = {0};
    sweep_base_t b = {0};
    write_tmp(text);
    int rc = sweep_file_load(path, &sf, err, sizeof err);
    if (rc == 0)
        rc = sweep_plan_make(&pl, &sf, err, sizeof err);
    if (rc == 0)
        rc = sweep_base_open(&b, &sf, err, sizeof err);
    if (rc == 0) {
        rc = sweep_base_validate(&b, &pl, err, sizeof err);
        sweep_base_close(&b);
    }
    sweep_plan_free(&pl);
    sweep_file_free(&sf);
    return rc;
}

/* The problem names the file and (when given) line, and holds the fragment. */
static void expect(const char *text, int line, const char *fragment)
{
    int rc = load_all(text);
    if (rc == 0)
        fail_msg("accepted: %s", text);
    char where[160];
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d: ", path, line);
    else
        snprintf(where, sizeof where, "%s: ", path);
    if (strncmp(err, where, strlen(where)) || !strstr(err, fragment))
        fail_msg("got '%s', want '%s...%s'", err, where, fragment);
}

#define HEAD "[sweep]\ncommand = road\nbase = bench_b\ncycles = udds\n"

static void good_files(void **state)
{
    (void)state;
    assert_int_equal(load_all(HEAD "[vary]\nvehicle.mass_kg = list 1000 2000\n"), 0);
    /* a key the base file lacks but its loader knows */
    assert_int_equal(load_all(HEAD "[vary]\nroad.headwind_mps = range -5 5 step 5\n"), 0);
    assert_int_equal(load_all(HEAD "[fixed]\nbrake.policy = all-regen\n"), 0);
    /* a combination that does not fit together is the cases' failure, not the file's */
    assert_int_equal(load_all(HEAD "[vary]\nbrake.cg_to_front_m = list 0.9 3\n"), 0);
    char shipped[600];
    static const char *const files[] = {"road_small", "road_lhs", "bench_regen", "hev_thermostat"};
    for (size_t i = 0; i < 4; i++) {
        snprintf(shipped, sizeof shipped, "data/sweeps/%s.ini", files[i]);
        FILE *f = fopen(shipped, "r");
        assert_non_null(f);
        static char text[8000];
        size_t n = fread(text, 1, sizeof text - 1, f);
        text[n] = '\0';
        fclose(f);
        if (load_all(text) != 0)
            fail_msg("%s: %s", shipped, err);
    }
}

static void bad_files(void **state)
{
    (void)state;
    expect(HEAD "[vary]\nbrake.no_such_key = list 1 2\n", 6,
           "brake.no_such_key = 1: refused by the "
           "vehicle file bench_b: unknown key 'no_such_key' in [brake]");
    expect(HEAD "[vary]\nnosection.mass_kg = list 1 2\n", 6, "unknown section [nosection]");
    expect(HEAD "[vary]\nvehicle.mass_kg = list 1000 -5\n", 6, "mass_kg is outside its range");
    expect(HEAD "[fixed]\nbrake.policy = sometimes\n", 6, "'sometimes' is not");
    expect(HEAD "[vary]\nvehicle.mass_kg = range 1000 900 step 10\n", 6,
           "does not lead from 1000 to 900");
    expect(HEAD "[vary]\nvehicle.mass_kg = range 1000 2000 step 0\n", 6, "does not lead");
    expect(HEAD "[vary]\nvehicle.mass_kg = range 1000 2000\n", 6, "expected range LO HI step S");
    expect(HEAD "[vary]\nvehicle.mass_kg = sweep 1 2\n", 6, "'sweep' is not a way to vary");
    expect(HEAD "[vary]\nvehicle.mass_kg = list\n", 6, "list needs at least one value");
    expect(HEAD "[vary]\nvehicle.mass_kg = list 1 2 1.0\n", 6, "list gives 1 twice");
    expect(HEAD "[vary]\nvehicle.mass_kg = lhs 2 1\n", 6, "needs LO < HI");
    expect(HEAD "[vary]\nvehicle.mass_kg = lhs 1000 2000\n", 6, "need [sweep] samples = N");
    expect(HEAD "samples = 10\n[vary]\nvehicle.mass_kg = list 1 2\n", 0,
           "no parameter is random or lhs");
    expect(HEAD
           "combine = zip\n[vary]\nvehicle.mass_kg = list 1 2 3\nvehicle.gear_ratio = list 1 2\n",
           8, "vehicle.gear_ratio has 2 values, vehicle.mass_kg (line 7) has 3");
    expect(HEAD "[vary]\nfrobnicate = list 1 2\n", 6, "'frobnicate' is not an option of road");
    expect(HEAD "[vary]\nbrake = list on maybe\n", 6, "brake 'maybe' is not on or off");
    expect(HEAD "[vary]\nrepeat = list 1 2.5\n", 6, "repeat must be a whole number");
    expect(HEAD "[vary]\nrepeat = random 1 3\n", 6, "random and lhs need a continuous number");
    expect(HEAD "[fixed]\nvehicle.mass_kg = 1000\n[vary]\nvehicle.mass_kg = list 1 2\n", 8,
           "vehicle.mass_kg is given twice (first on line 6)");
    expect(HEAD "[vary]\nvehicle.mass_kg = list 1 2\nvehicle.mass_kg = list 3\n", 7,
           "duplicate key");
    expect("[sweep]\ncommand = rood\nbase = bench_b\ncycles = udds\n", 2,
           "'rood' is not road, bench sim or hev sim");
    expect("[sweep]\ncommand = road\ncycles = udds\n", 0, "missing key 'base' in [sweep]");
    expect("[sweep]\ncommand = road\nbase = bench_b\n", 0, "missing key 'cycles' in [sweep]");
    expect(HEAD "[other]\nx = 1\n", 6, "unknown section [other]");
    expect(HEAD "seed = -1\n", 5, "seed is outside its range");
    expect(HEAD "samples = 2.5\n", 5, "samples must be a whole number");
    expect("[sweep]\ncommand = road\nbase = bench_b\ncycles = udds nocycle\n", 0,
           "nocycle: unknown cycle");
    expect("[sweep]\ncommand = road\nbase = no_such_vehicle\ncycles = udds\n", 0,
           "base = no_such_vehicle");
    expect("[sweep]\ncommand = hev sim\nbase = car\ncycles = udds\n", 0, "hev sim needs config");
    expect(
        "[sweep]\ncommand = hev sim\nbase = car\ncycles = udds\n[fixed]\nconfig = series\n[vary]\n"
        "thermostat.soc_lo = list 0.3 0.4\n",
        8, "refused by the car file car");
    expect("[sweep]\ncommand = bench sim\nbase = bench_a\ncycles = udds\n[vary]\npmsm.no_key = "
           "list 1 2\n",
           6, "pmsm.no_key = 1: refused by the vehicle file bench_a");
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(good_files), cmocka_unit_test(bad_files)};
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    unlink(path);
    return rc;
}

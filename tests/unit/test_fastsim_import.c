/* Unit tests of host/files/csv_reader and host/files/fastsim_vehicle: RFC 4180 fields, errors
 * naming file:line:column, the Leaf row imported (FASTSim's mass rule) and loaded back, rows
 * hevlab cannot represent refused. Run from the repository root (data/fastsim/). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "host/files/csv_reader.h"
#include "host/files/fastsim_vehicle.h"
#include "host/files/vehicle_file.h"

#define LEAF_CSV "data/fastsim/leaf24_veh_db_row.csv"

static const char *write_tmp(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "/tmp/hevlab-test-%d-%s", (int)getpid(), name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static void csv_fields_and_quotes(void **state)
{
    (void)state;
    const char *p = write_tmp("a.csv", "a,\"b, c\",\"say \"\"hi\"\"\"\r\n\n1,\"two\nlines\",3\n");
    csv_table_t t;
    char err[256];
    assert_int_equal(csv_read(p, &t, err, sizeof err), 0);
    assert_int_equal(t.count, 2);
    assert_int_equal(t.records[0].count, 3);
    assert_string_equal(t.records[0].fields[1].text, "b, c");
    assert_string_equal(t.records[0].fields[2].text, "say \"hi\"");
    assert_string_equal(t.records[1].fields[1].text, "two\nlines");
    assert_int_equal(t.records[1].line, 3);
    assert_int_equal(t.records[1].fields[2].line, 4);
    csv_free(&t);
    remove(p);
}

static void csv_errors_name_line_and_column(void **state)
{
    (void)state;
    struct {
        const char *text, *expect;
    } cases[] = {
        {"a,b\n1,\"open\n", ":2:3: quoted field is never closed"},
        {"a,b\n1,\"x\"y\n", ":2:6: text after the closing quote"},
        {"a,b\nx\"y,2\n", ":2:2: quote inside an unquoted field"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *p = write_tmp("bad.csv", cases[i].text);
        csv_table_t t;
        char err[256];
        assert_int_equal(csv_read(p, &t, err, sizeof err), -1);
        if (!strstr(err, cases[i].expect))
            fail_msg("'%s' lacks '%s'", err, cases[i].expect);
        remove(p);
    }
    csv_table_t t;
    char err[256];
    assert_int_equal(csv_read("/nonexistent/x.csv", &t, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
}

/* The Leaf: mass 819.961 + 136 + 1.4 (114 + 24 x 8 + 75 + 21.6 + 0.833 x 80) = 1612.8974 kg;
 * the written file loads back with the physical law, the logistic share and the output axis. */
static void leaf_imports_and_loads(void **state)
{
    (void)state;
    char path[256];
    snprintf(path, sizeof path, "/tmp/hevlab-test-%d-leaf.ini", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fastsim_pick_t pick = {.by_name = true, .name = "2016 leaf 24 kwh"};
    fastsim_import_info_t info;
    char err[512];
    int rc = fastsim_vehicle_import(LEAF_CSV, &pick, f, &info, err, sizeof err);
    fclose(f);
    if (rc)
        fail_msg("%s", err);
    assert_int_equal(info.selection, 19);
    assert_float_equal(info.mass_kg, 1612.8974, 1e-3);
    vehicle_params_t v;
    if (vehicle_load(path, &v, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_float_equal(v.mass_kg, 1612.8974, 1e-2);
    assert_int_equal(v.drivetrain_law, DRIVETRAIN_LAW_PHYSICAL);
    assert_int_equal(v.brake.policy, BRAKE_POLICY_REGEN_SHARE);
    assert_int_equal(v.brake.share.mode, REGEN_SHARE_LOGISTIC);
    assert_int_equal(v.eff_table_axis, VEHICLE_EFF_AXIS_OUTPUT);
    assert_int_equal(v.eff_table_count, 11);
    assert_float_equal(v.eff_table_eff[7], 0.95, 1e-6); /* the large curve raised to 0.95 */
    assert_float_equal(v.aux_power_w, 250.0, 1e-3);
    remove(path);
    pick = (fastsim_pick_t){.selection = 7};
    f = tmpfile();
    assert_int_equal(fastsim_vehicle_import(LEAF_CSV, &pick, f, &info, err, sizeof err), -1);
    fclose(f);
    assert_non_null(strstr(err, "no row with selection 7"));
}

/* A hybrid row (the Leaf's row edited to HEV with an engine) is refused naming the engine. */
static void hybrid_refused(void **state)
{
    (void)state;
    FILE *in = fopen(LEAF_CSV, "r");
    assert_non_null(in);
    char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, in);
    fclose(in);
    buf[n] = '\0';
    char *bev = strstr(buf, ",BEV,");
    assert_non_null(bev);
    memcpy(bev, ",HEV,", 5);
    const char *p = write_tmp("hev.csv", buf);
    fastsim_pick_t pick = {.selection = 19};
    fastsim_import_info_t info;
    char err[512];
    FILE *f = tmpfile();
    assert_int_equal(fastsim_vehicle_import(p, &pick, f, &info, err, sizeof err), -1);
    fclose(f);
    if (!strstr(err, ":2:") || !strstr(err, "HEV") || !strstr(err, "engine"))
        fail_msg("%s", err);
    remove(p);
}

/* Texts of the row go into messages and the written file's comments as one line each: a quoted
 * name holding line breaks cannot add a key to the file, a number holding one is refused in one
 * line (found by fuzz_fastsim_vehicle; both failed before csv_printable, now printable_text). */
static void row_texts_stay_on_one_line(void **state)
{
    (void)state;
    FILE *in = fopen(LEAF_CSV, "r");
    assert_non_null(in);
    char buf[8192], edited[8400];
    size_t n = fread(buf, 1, sizeof buf - 1, in);
    fclose(in);
    buf[n] = '\0';
    char *name = strstr(buf, "2016 Leaf 24 kWh");
    assert_non_null(name);
    snprintf(edited, sizeof edited, "%.*s\"2016 Leaf\n[vehicle]\nmass_kg = 1\"%s",
             (int)(name - buf), buf, name + strlen("2016 Leaf 24 kWh"));
    const char *p = write_tmp("names.csv", edited);
    char out[256], err[512];
    snprintf(out, sizeof out, "/tmp/hevlab-test-%d-names.ini", (int)getpid());
    FILE *f = fopen(out, "w");
    assert_non_null(f);
    fastsim_pick_t pick = {.selection = 19};
    fastsim_import_info_t info;
    int rc = fastsim_vehicle_import(p, &pick, f, &info, err, sizeof err);
    fclose(f);
    if (rc)
        fail_msg("%s", err);
    vehicle_params_t v;
    if (vehicle_load(out, &v, err, sizeof err) != 0)
        fail_msg("the imported file is refused: %s", err);
    assert_float_equal(v.mass_kg, 1612.8974, 1e-2); /* not the 1 kg of the name */
    remove(out);
    char *drag = strstr(edited, ",0.");
    assert_non_null(drag);
    memmove(drag + 2, drag, strlen(drag) + 1); /* ,"\n0.xx": a quoted line break before a number */
    drag[0] = ',';
    drag[1] = '"';
    drag[2] = '\n';
    char *end = strchr(drag + 3, ',');
    assert_non_null(end);
    memmove(end + 1, end, strlen(end) + 1);
    *end = '"';
    p = write_tmp("names.csv", edited);
    f = tmpfile();
    assert_int_equal(fastsim_vehicle_import(p, &pick, f, &info, err, sizeof err), -1);
    fclose(f);
    if (strchr(err, '\n') || !strstr(err, "is not a number"))
        fail_msg("%s", err);
    remove(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_fields_and_quotes),
        cmocka_unit_test(csv_errors_name_line_and_column),
        cmocka_unit_test(row_texts_stay_on_one_line),
        cmocka_unit_test(leaf_imports_and_loads),
        cmocka_unit_test(hybrid_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

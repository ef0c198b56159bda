/* Sweep case generation: counts of grid / zip / samples, Latin hypercube strata, stable ids,
 * overlay, records. */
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

#include "host/sweep/sweep_cases.h"
#include "host/sweep/sweep_overlay.h"
#include "host/sweep/sweep_record.h"
#include "host/sweep/sweep_sample.h"

static char err[800];

static const char *write_tmp(const char *name, const char *text)
{
    static char path[128];
    snprintf(path, sizeof path, "/tmp/sweep-ut-%d-%s.ini", (int)getpid(), name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

/* Loads text and lays out its cases; the caller frees. */
static void plan_of(const char *text, sweep_file_t *sf, sweep_plan_t *pl)
{
    const char *path = write_tmp("plan", text);
    int rc = sweep_file_load(path, sf, err, sizeof err);
    if (rc != 0)
        fail_msg("%s", err);
    rc = sweep_plan_make(pl, sf, err, sizeof err);
    if (rc != 0)
        fail_msg("%s", err);
}

static void done(sweep_file_t *sf, sweep_plan_t *pl)
{
    sweep_plan_free(pl);
    sweep_file_free(sf);
}

#define HEAD "[sweep]\ncommand = road\nbase = bench_b\n"

static void grid_counts(void **state)
{
    (void)state;
    static sweep_file_t sf;
    sweep_plan_t pl;
    plan_of(HEAD "cycles = udds hwfet us06\n[fixed]\nbrake = on\n[vary]\n"
                 "vehicle.mass_kg = list 1000 1500 2000\n"
                 "brake.regen_limit_nm = range -100 -10 step 10\n" /* 10 values */
                 "repeat = list 1 2\n",
            &sf, &pl);
    assert_int_equal(pl.count, 3 * 10 * 2 * 3);
    sweep_case_t c;
    sweep_case_get(&pl, 0, &c);
    assert_string_equal(c.cycle, "udds");
    assert_string_equal(sweep_case_value(&c, "brake.regen_limit_nm"), "-100");
    assert_string_equal(sweep_case_value(&c, "brake"), "on");
    sweep_case_get(&pl, 1, &c); /* the cycles move fastest */
    assert_string_equal(c.cycle, "hwfet");
    assert_string_equal(sweep_case_value(&c, "vehicle.mass_kg"), "1000");
    sweep_case_get(&pl, pl.count - 1, &c);
    assert_string_equal(c.cycle, "us06");
    assert_string_equal(sweep_case_value(&c, "vehicle.mass_kg"), "2000");
    assert_string_equal(sweep_case_value(&c, "brake.regen_limit_nm"), "-10");
    assert_string_equal(sweep_case_value(&c, "repeat"), "2");
    done(&sf, &pl);
}

static void range_steps_are_exact(void **state)
{
    (void)state;
    static sweep_file_t sf;
    sweep_plan_t pl;
    plan_of(HEAD "cycles = udds\n[vary]\nroad.rolling_coeff = range 0.1 0.5 step 0.1\n", &sf, &pl);
    assert_int_equal(pl.count, 5);
    static const char *const want[] = {"0.1", "0.2", "0.3", "0.4", "0.5"};
    sweep_case_t c;
    for (size_t i = 0; i < 5; i++) {
        sweep_case_get(&pl, i, &c);
        assert_string_equal(sweep_case_value(&c, "road.rolling_coeff"), want[i]);
    }
    done(&sf, &pl);
}

static void zip_counts(void **state)
{
    (void)state;
    static sweep_file_t sf;
    sweep_plan_t pl;
    plan_of(HEAD
            "cycles = udds hwfet\ncombine = zip\n[vary]\nvehicle.mass_kg = list 1000 1500 2000\n"
            "vehicle.gear_ratio = list 2 3 4\nroad.rolling_coeff = random 0.005 0.01\n",
            &sf, &pl);
    assert_int_equal(pl.count, 3 * 2);
    sweep_case_t c;
    sweep_case_get(&pl, 4, &c);
    assert_string_equal(sweep_case_value(&c, "vehicle.mass_kg"), "2000");
    assert_string_equal(sweep_case_value(&c, "vehicle.gear_ratio"), "4");
    assert_string_equal(c.cycle, "udds");
    double x = atof(sweep_case_value(&c, "road.rolling_coeff"));
    assert_true(x >= 0.005 && x < 0.01);
    done(&sf, &pl);
}

static void samples_times_grid(void **state)
{
    (void)state;
    static sweep_file_t sf;
    sweep_plan_t pl;
    plan_of(HEAD "cycles = udds\nsamples = 25\nseed = 3\n[vary]\nvehicle.mass_kg = lhs 1000 2000\n"
                 "vehicle.gear_ratio = random 2 4\nbrake = list on off\n",
            &sf, &pl);
    assert_int_equal(pl.count, 25 * 2);
    done(&sf, &pl);
}

/* Each of n equal strata of [lo, hi) holds exactly one sample, for every lhs parameter. */
static void lhs_stratified(void **state)
{
    (void)state;
    static sweep_file_t sf;
    sweep_plan_t pl;
    enum { N = 97 };
    plan_of(HEAD "cycles = udds\nsamples = 97\nseed = 11\n[vary]\nvehicle.mass_kg = lhs 1000 2000\n"
                 "road.rolling_coeff = lhs 0.005 0.015\n",
            &sf, &pl);
    assert_int_equal(pl.count, N);
    int hits_m[N] = {0}, hits_r[N] = {0};
    sweep_case_t c;
    for (size_t i = 0; i < N; i++) {
        sweep_case_get(&pl, i, &c);
        double m = atof(sweep_case_value(&c, "vehicle.mass_kg"));
        double r = atof(sweep_case_value(&c, "road.rolling_coeff"));
        int sm = (int)((m - 1000.0) / 1000.0 * N), sr = (int)((r - 0.005) / 0.01 * N);
        assert_true(sm >= 0 && sm < N && sr >= 0 && sr < N);
        hits_m[sm]++;
        hits_r[sr]++;
    }
    for (int s = 0; s < N; s++) {
        assert_int_equal(hits_m[s], 1);
        assert_int_equal(hits_r[s], 1);
    }
    /* the two permutations differ (the columns are not the same design) */
    uint32_t *a = sweep_sample_lhs_perm(11, "vehicle.mass_kg", N),
             *b = sweep_sample_lhs_perm(11, "road.rolling_coeff", N);
    assert_true(memcmp(a, b, N * sizeof *a) != 0);
    free(a);
    free(b);
    done(&sf, &pl);
}

static void random_is_seeded(void **state)
{
    (void)state;
    double a = sweep_sample_random(1, "x", 5, 0, 1), b = sweep_sample_random(1, "x", 5, 0, 1);
    double c = sweep_sample_random(2, "x", 5, 0, 1), d = sweep_sample_random(1, "y", 5, 0, 1);
    assert_true(a == b);
    assert_true(a != c && a != d);
    double sum = 0;
    for (size_t i = 0; i < 10000; i++) {
        double u = sweep_sample_u01(9, "z", i, 0);
        assert_true(u >= 0 && u < 1);
        sum += u;
    }
    assert_true(sum / 10000 > 0.48 && sum / 10000 < 0.52);
}

/* Ids depend on the case's parameters only: not on the order of declaration, nor on which
 * other values a list holds (so an extended sweep keeps its recorded cases). */
static void stable_ids(void **state)
{
    (void)state;
    static sweep_file_t s1, s2;
    sweep_plan_t p1, p2;
    plan_of(
        HEAD
        "cycles = udds\n[vary]\nvehicle.mass_kg = list 1000 1500\nvehicle.gear_ratio = list 2 3\n",
        &s1, &p1);
    plan_of(HEAD "cycles = hwfet udds\n[vary]\nvehicle.gear_ratio = list 3 2 5\n"
                 "vehicle.mass_kg = list 1500 1000.0 1.2e3\n",
            &s2, &p2);
    sweep_case_t a, b;
    size_t same = 0;
    for (size_t i = 0; i < p1.count; i++) {
        sweep_case_get(&p1, i, &a);
        assert_int_equal(strlen(a.id), 16);
        for (size_t j = 0; j < p2.count; j++) {
            sweep_case_get(&p2, j, &b);
            if (!strcmp(a.id, b.id)) {
                same++;
                assert_string_equal(a.cycle, b.cycle);
                assert_string_equal(sweep_case_value(&a, "vehicle.mass_kg"),
                                    sweep_case_value(&b, "vehicle.mass_kg"));
            }
        }
    }
    done(&s1, &p1);
    done(&s2, &p2);
    assert_int_equal(same, 4);
}

static void ids_differ(void **state)
{
    (void)state;
    static sweep_file_t sf;
    sweep_plan_t pl;
    plan_of(HEAD "cycles = udds hwfet\n[vary]\nbrake.regen_limit_nm = range -100 -1 step 1\n", &sf,
            &pl);
    sweep_case_t c;
    char(*ids)[17] = calloc(pl.count, sizeof *ids);
    for (size_t i = 0; i < pl.count; i++) {
        sweep_case_get(&pl, i, &c);
        memcpy(ids[i], c.id, 17);
        for (size_t j = 0; j < i; j++)
            assert_string_not_equal(ids[i], ids[j]);
    }
    char text[2000];
    sweep_case_get(&pl, 0, &c);
    sweep_case_canonical(&pl, &c, text, sizeof text);
    assert_string_equal(text,
                        "command=road\nbase=bench_b\ncycle=udds\nbrake.regen_limit_nm=-100\n");
    free(ids);
    done(&sf, &pl);
}

static void overlay_replaces_and_adds(void **state)
{
    (void)state;
    const char *base = "; comment\n[vehicle]\nmass_kg = 1500 ; inline\ngear_ratio = "
                       "2\n\n[brake]\npolicy = split\n";
    sweep_kv_t kv[] = {{"vehicle.mass_kg", "900"},
                       {"brake.regen_limit_nm", "-40"},
                       {"road.grade_pct", "2"},
                       {"Vehicle.Gear_Ratio", "3"}};
    char *t = sweep_overlay_apply(base, kv, 4);
    assert_non_null(t);
    assert_string_equal(
        t, "; comment\n[vehicle]\nmass_kg = 900\nGear_Ratio = 3\n\n[brake]\npolicy = split\n"
           "regen_limit_nm = -40\n\n[road]\ngrade_pct = 2\n");
    free(t);
}

static void records_round_trip(void **state)
{
    (void)state;
    char dir[] = "/tmp/sweep-ut-rec-XXXXXX";
    assert_non_null(mkdtemp(dir));
    int fd = sweep_record_open(dir, "w0", err, sizeof err);
    assert_true(fd >= 0);
    static sweep_result_t r;
    sweep_result_clear(&r);
    sweep_result_num(&r, "energy_wh.net", 1.5);
    sweep_result_text(&r, "steps", "1369");
    assert_int_equal(sweep_record_put(fd, "00000000000000aa", &r), 0);
    sweep_result_clear(&r);
    sweep_result_fail(&r, "bad\tthing\nhere");
    assert_int_equal(sweep_record_put(fd, "00000000000000bb", &r), 0);
    assert_int_equal(sweep_record_start(fd, "00000000000000cc"), 0);
    assert_int_equal(sweep_record_start(fd, "00000000000000aa"), 0); /* ok stays ok */
    assert_true(write(fd, "R\t00000000000000dd\tok\t0.1\t\tx=", 27) ==
                27); /* a killed writer's tail */
    close(fd);
    sweep_records_t rs;
    assert_int_equal(sweep_records_read(&rs, dir, err, sizeof err), 0);
    const sweep_rec_t *a = sweep_records_find(&rs, "00000000000000aa");
    assert_non_null(a);
    assert_int_equal(a->state, SWEEP_REC_OK);
    sweep_record_result(a, &r);
    assert_int_equal(r.count, 2);
    assert_string_equal(r.name[0], "energy_wh.net");
    assert_string_equal(r.value[0], "1.5");
    const sweep_rec_t *b = sweep_records_find(&rs, "00000000000000bb");
    assert_int_equal(b->state, SWEEP_REC_FAILED);
    sweep_record_result(b, &r);
    assert_string_equal(r.error, "bad thing here");
    assert_int_equal(sweep_records_find(&rs, "00000000000000cc")->state, SWEEP_REC_STARTED);
    assert_null(sweep_records_find(&rs, "00000000000000dd"));
    sweep_records_free(&rs);
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(grid_counts),
        cmocka_unit_test(range_steps_are_exact),
        cmocka_unit_test(zip_counts),
        cmocka_unit_test(samples_times_grid),
        cmocka_unit_test(lhs_stratified),
        cmocka_unit_test(random_is_seeded),
        cmocka_unit_test(stable_ids),
        cmocka_unit_test(ids_differ),
        cmocka_unit_test(overlay_replaces_and_adds),
        cmocka_unit_test(records_round_trip),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[100];
    snprintf(cmd, sizeof cmd, "rm -f /tmp/sweep-ut-%d-*.ini", (int)getpid());
    if (system(cmd) != 0)
        rc = 1;
    return rc;
}

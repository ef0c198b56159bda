/* Every shipped cycle's statistics against the published figures of shared/data/README.md. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#include "host/files/cycle_file.h"
#include "common/vehicle/cycle_stats.h"
#include "common/base/units.h"

typedef struct {
    const char *name;
    float duration_s, distance_km, max_kmh, mean_kmh, max_accel, max_decel;
} published_t;

/* data/README (docs/data.md) table: statistics computed from the files, checked against EPA,
 * GTR 15 and R83 figures there. */
static const published_t published[] = {
    {.name = "udds",
     .duration_s = 1369,
     .distance_km = 11.9902f,
     .max_kmh = 91.25f,
     .mean_kmh = 31.53f,
     .max_accel = 1.475f,
     .max_decel = -1.475f},
    {.name = "hwfet",
     .duration_s = 765,
     .distance_km = 16.5065f,
     .max_kmh = 96.40f,
     .mean_kmh = 77.68f,
     .max_accel = 1.431f,
     .max_decel = -1.475f},
    {.name = "us06",
     .duration_s = 600,
     .distance_km = 12.8876f,
     .max_kmh = 129.23f,
     .mean_kmh = 77.33f,
     .max_accel = 3.755f,
     .max_decel = -3.085f},
    {.name = "sc03",
     .duration_s = 600,
     .distance_km = 5.7606f,
     .max_kmh = 88.19f,
     .mean_kmh = 34.56f,
     .max_accel = 2.280f,
     .max_decel = -2.727f},
    {.name = "nycc",
     .duration_s = 598,
     .distance_km = 1.8984f,
     .max_kmh = 44.58f,
     .mean_kmh = 11.43f,
     .max_accel = 2.682f,
     .max_decel = -2.638f},
    {.name = "la92",
     .duration_s = 1435,
     .distance_km = 15.7974f,
     .max_kmh = 108.15f,
     .mean_kmh = 39.63f,
     .max_accel = 3.085f,
     .max_decel = -3.934f},
    {.name = "ftp75",
     .duration_s = 1874,
     .distance_km = 17.7694f,
     .max_kmh = 91.25f,
     .mean_kmh = 34.14f,
     .max_accel = 1.475f,
     .max_decel = -1.475f},
    {.name = "wltc3b",
     .duration_s = 1800,
     .distance_km = 23.2663f,
     .max_kmh = 131.30f,
     .mean_kmh = 46.53f,
     .max_accel = 1.667f,
     .max_decel = -1.500f},
    {.name = "nedc",
     .duration_s = 1180,
     .distance_km = 11.0132f,
     .max_kmh = 120.00f,
     .mean_kmh = 33.60f,
     .max_accel = 1.042f,
     .max_decel = -1.389f},
};

#define REL_TOL 1e-3 /* 0.1 % */

static void check_rel(const char *what, const char *name, double got, double want)
{
    double tol = REL_TOL * (want < 0 ? -want : want);
    if (got < want - tol || got > want + tol) {
        print_error("%s %s: %.6g, published %.6g (0.1 %% tolerance)\n", name, what, got, want);
        fail();
    }
}

static void shipped_cycles_match_published(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof published / sizeof published[0]; i++) {
        const published_t *p = &published[i];
        cycle_data_t d;
        char err[512];
        if (cycle_load(p->name, &d, err, sizeof err) != 0) {
            print_error("%s\n", err);
            fail();
        }
        cycle_stats_t s = cycle_stats_compute(&d.cycle);
        check_rel("duration", p->name, s.duration_s, p->duration_s);
        check_rel("distance", p->name, s.distance_m / 1000.0, p->distance_km);
        check_rel("max speed", p->name, kmh_from_mps(s.max_speed_mps), p->max_kmh);
        check_rel("mean speed", p->name, kmh_from_mps(s.mean_speed_mps), p->mean_kmh);
        check_rel("max accel", p->name, s.max_accel_mps2, p->max_accel);
        check_rel("max decel", p->name, s.max_decel_mps2, p->max_decel);
        cycle_free(&d);
    }
}

static void udds_scaled_to_10_mph(void **state)
{
    (void)state;
    cycle_data_t d;
    char err[512];
    assert_int_equal(cycle_load("udds", &d, err, sizeof err), 0);
    assert_int_equal(drive_cycle_scale_to_max(&d.cycle, mps_from_mph(10.0f)), CORE_OK);
    cycle_stats_t s = cycle_stats_compute(&d.cycle);
    assert_float_equal(s.max_speed_mps, 4.4704, 1e-4);
    assert_float_equal(s.distance_m, 11990.2 * 10.0 / 56.7, 2.0);
    cycle_free(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shipped_cycles_match_published),
        cmocka_unit_test(udds_scaled_to_10_mph),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

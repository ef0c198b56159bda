/* Unit tests of host/can/can_budget against closed forms and published frame times. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "host/can/can_budget.h"

static void test_frame_bits_closed_form(void **st)
{
    (void)st;
    /* 11-bit id, 8 bytes: 111 bits nominal (44 + 64 + 3 IFS), 135 with worst-case stuffing */
    can_frame_bits_t b = can_budget_frame_bits(false, 8);
    assert_int_equal(b.nominal_bits, 111);
    assert_int_equal(b.worst_bits, 135);
    /* SYNC: 0 bytes, 47..55 bits */
    b = can_budget_frame_bits(false, 0);
    assert_int_equal(b.nominal_bits, 47);
    assert_int_equal(b.worst_bits, 55);
    /* 29-bit id, 8 bytes: 131 nominal, 160 worst (Davis et al. 2007: 54 + 64 + 13 + 29) */
    b = can_budget_frame_bits(true, 8);
    assert_int_equal(b.nominal_bits, 131);
    assert_int_equal(b.worst_bits, 160);
    /* every length: nominal = g + 8n + 13, worst = nominal + floor((g + 8n - 1) / 4) */
    for (unsigned n = 0; n <= 8; n++) {
        b = can_budget_frame_bits(false, n);
        assert_int_equal(b.nominal_bits, 47 + 8 * n);
        assert_int_equal(b.worst_bits, 47 + 8 * n + (33 + 8 * n) / 4);
    }
}

static void test_sync_plus_four_pdos_at_500k(void **st)
{
    (void)st;
    can_budget_frame_t f[3];
    size_t n = can_budget_bench_frames(2, f);
    assert_int_equal(n, 3);
    can_budget_params_t p = {500000, 10000, 0.70};
    can_budget_t b;
    char err[128];
    assert_int_equal(can_budget_compute(f, n, &p, &b, err, sizeof err), 0);
    assert_int_equal(b.frames, 5);
    assert_int_equal(b.worst_bits, 55 + 4 * 135);
    assert_int_equal(b.nominal_bits, 47 + 4 * 111);
    assert_float_equal(b.worst_us, 1190.0, 1e-9);        /* performance-facts: 1.19 ms */
    assert_float_equal(b.worst_load_frac, 0.119, 1e-12); /* 12 % at the source's 100 Hz */
    assert_true(b.fits);
    p.period_us = 4000; /* 250 Hz: 30 % */
    can_budget_compute(f, n, &p, &b, err, sizeof err);
    assert_float_equal(b.worst_load_frac, 0.2975, 1e-12);
    assert_true(b.fits);
    p.period_us = 1000; /* 1 kHz: 119 %, refused */
    can_budget_compute(f, n, &p, &b, err, sizeof err);
    assert_float_equal(b.worst_load_frac, 1.19, 1e-12);
    assert_false(b.fits);
    p.bitrate_bps = 1000000; /* 1 Mbit/s: 59.5 %, under 70 % */
    can_budget_compute(f, n, &p, &b, err, sizeof err);
    assert_float_equal(b.worst_load_frac, 0.595, 1e-12);
    assert_true(b.fits);
    p.ceiling_frac = 0.5;
    can_budget_compute(f, n, &p, &b, err, sizeof err);
    assert_false(b.fits);
    p.ceiling_frac = 0.595; /* at the ceiling is still carried */
    can_budget_compute(f, n, &p, &b, err, sizeof err);
    assert_true(b.fits);
}

static void test_bad_parameters_named(void **st)
{
    (void)st;
    can_budget_frame_t f[3];
    size_t n = can_budget_bench_frames(2, f);
    can_budget_t b;
    char err[128];
    can_budget_params_t p = {2000000, 10000, 0.7};
    assert_int_equal(can_budget_compute(f, n, &p, &b, err, sizeof err), -1);
    assert_non_null(strstr(err, "bit rate 2000000"));
    p = (can_budget_params_t){500000, 0, 0.7};
    assert_int_equal(can_budget_compute(f, n, &p, &b, err, sizeof err), -1);
    assert_non_null(strstr(err, "period 0 us"));
    p = (can_budget_params_t){500000, 1000, 1.5};
    assert_int_equal(can_budget_compute(f, n, &p, &b, err, sizeof err), -1);
    assert_non_null(strstr(err, "ceiling 150"));
    f[1].dlc = 9;
    p.ceiling_frac = 0.7;
    assert_int_equal(can_budget_compute(f, n, &p, &b, err, sizeof err), -1);
    assert_non_null(strstr(err, "dlc 9"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frame_bits_closed_form),
        cmocka_unit_test(test_sync_plus_four_pdos_at_500k),
        cmocka_unit_test(test_bad_parameters_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

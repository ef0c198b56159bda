/* Unit tests of common/hev/ocv: fit against the data, monotone, inverse round trip, out-of-range
 * flags. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>

#include "common/hev/ocv.h"

/* data/battery/nimh_ocv.csv, per cell */
static const double data_v[11] = {1.20617, 1.23412, 1.25177, 1.26455, 1.27432, 1.28182,
                                  1.28823, 1.29443, 1.30130, 1.31905, 1.39408};

static void fit_matches_the_data(void **state)
{
    (void)state;
    ocv_params_t p;
    ocv_nimh_default(&p, 1);
    for (int i = 0; i <= 10; i++)
        assert_true(fabs(ocv_pack_v(&p, (float)i / 10.0f) - data_v[i]) < 0.2e-3); /* max 0.19 mV */
}

static void monotone_on_zero_one(void **state)
{
    (void)state;
    ocv_params_t p;
    ocv_nimh_default(&p, 6);
    float prev = ocv_pack_v(&p, 0.0f);
    for (int i = 1; i <= 1000; i++) {
        float v = ocv_pack_v(&p, (float)i / 1000.0f);
        assert_true(v > prev);
        prev = v;
    }
}

static void inverse_round_trip(void **state)
{
    (void)state;
    ocv_params_t p;
    ocv_nimh_default(&p, 6);
    for (int32_t soc = 0; soc <= 1000000; soc += 12500) {
        float v = ocv_pack_v(&p, (float)soc * 1e-6f);
        int32_t mv = (int32_t)lroundf(v * 1000.0f);
        uint8_t flags = 0xff;
        int32_t back = ocv_soc_ppm_from_mv(&p, mv, &flags);
        if (soc > 0 && soc < 1000000)
            assert_int_equal(flags, 0);
        /* 1 mV input resolution on a slope >= 0.355 V per unit SOC: <= 1,410 ppm */
        assert_true(labs((long)(back - soc)) <= 1410);
        assert_true(fabsf(ocv_pack_v(&p, (float)back * 1e-6f) - (float)mv * 1e-3f) < 0.6e-3f);
    }
}

static void out_of_range_is_clamped_and_flagged(void **state)
{
    (void)state;
    ocv_params_t p;
    ocv_nimh_default(&p, 6);
    uint8_t flags = 0;
    assert_int_equal(ocv_soc_ppm_from_mv(&p, 5000, &flags), 0);
    assert_int_equal(flags, OCV_FLAG_BELOW);
    assert_int_equal(ocv_soc_ppm_from_mv(&p, 9000, &flags), 1000000);
    assert_int_equal(flags, OCV_FLAG_ABOVE);
    assert_int_equal(ocv_soc_ppm_from_mv(&p, -3, NULL), 0);
}

/* The integer table (5 % steps, whole mV) inverted by linear interpolation against the
 * polynomial's inverse, for the shipped 6-cell fit at every 0.1 % of SOC: worst error printed;
 * bound 0.6 % of SOC (the chord of the curve between two points). Exact at the points, clamped
 * outside, and a non-increasing fit is refused. */
static void table_inverse_tracks_the_polynomial(void **state)
{
    (void)state;
    ocv_params_t p;
    ocv_nimh_default(&p, 6);
    ocv_table_t t;
    assert_int_equal(ocv_table_from_params(&p, &t), CORE_OK);
    double worst = 0.0;
    int worst_at = 0;
    for (int i = 0; i <= 1000; i++) {
        int32_t mv = (int32_t)lround(ocv_pack_v(&p, (float)i / 1000.0f) * 1000.0f);
        int32_t a = ocv_soc_ppm_from_mv(&p, mv, NULL), b = ocv_table_soc_ppm(&t, mv);
        double e = fabs((double)(a - b)) * 1e-6;
        if (e > worst) {
            worst = e;
            worst_at = i;
        }
        if (i % 50 == 0 && i > 0 && i < 1000)
            assert_true(abs(b - i * 1000) <= 1000); /* at a point: the rounding of its mV only */
    }
    print_message("OCV table inverse: worst %.4f of SOC at SOC %.3f\n", worst, worst_at / 1000.0);
    assert_true(worst < 0.006);
    assert_int_equal(ocv_table_soc_ppm(&t, t.pack_mv[0] - 100), 0);
    assert_int_equal(ocv_table_soc_ppm(&t, t.pack_mv[OCV_TABLE_POINTS - 1] + 100), 1000000);
    ocv_params_t flat = p;
    flat.degree = 1;
    flat.coef_v[1] = 0.0f; /* constant: not increasing */
    assert_int_equal(ocv_table_from_params(&flat, &t), CORE_ERR_PARAM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fit_matches_the_data),
        cmocka_unit_test(monotone_on_zero_one),
        cmocka_unit_test(inverse_round_trip),
        cmocka_unit_test(out_of_range_is_clamped_and_flagged),
        cmocka_unit_test(table_inverse_tracks_the_polynomial),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

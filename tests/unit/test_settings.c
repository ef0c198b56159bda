/* Unit tests of common/hev/settings: image round trip, every corruption falls back to defaults. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/hev/settings.h"
#include "common/hev/settings_vcu.h"

static void test_defaults_valid(void **st)
{
    (void)st;
    settings_t s;
    settings_defaults(&s);
    assert_int_equal(settings_validate(&s), CORE_OK);
    assert_int_equal(s.value[SET_SOC_LOW_PERMILLE], 400);
    assert_int_equal(s.value[SET_SOC_HIGH_PERMILLE], 600);
}

static void test_round_trip(void **st)
{
    (void)st;
    settings_t s, t;
    settings_defaults(&s);
    assert_int_equal(settings_set(&s, SET_CONFIG, 3), CORE_OK);
    assert_int_equal(settings_set(&s, SET_SOC_LOW_PERMILLE, 350), CORE_OK);
    assert_int_equal(settings_set(&s, SET_CONFIG, 4), CORE_ERR_PARAM);
    assert_int_equal(settings_set(&s, 200, 1), CORE_ERR_RANGE);
    uint8_t img[SETTINGS_IMAGE_BYTES];
    assert_int_equal(settings_encode(&s, img, sizeof img), SETTINGS_IMAGE_BYTES);
    assert_int_equal(settings_decode(&t, img, sizeof img), CORE_OK);
    assert_memory_equal(&s, &t, sizeof s);
}

static void test_corruption_gives_defaults(void **st)
{
    (void)st;
    settings_t s, t, d;
    settings_defaults(&d);
    s = d;
    settings_set(&s, SET_CONFIG, 0);
    uint8_t img[SETTINGS_IMAGE_BYTES];
    settings_encode(&s, img, sizeof img);
    for (size_t i = 0; i < sizeof img; i++)
        for (int bit = 0; bit < 8; bit++) {
            img[i] ^= (uint8_t)(1u << bit);
            assert_int_not_equal(settings_decode(&t, img, sizeof img), CORE_OK);
            assert_memory_equal(&t, &d, sizeof d);
            img[i] ^= (uint8_t)(1u << bit);
        }
    uint8_t erased[SETTINGS_IMAGE_BYTES];
    memset(erased, 0xFF, sizeof erased); /* a blank EEPROM */
    assert_int_not_equal(settings_decode(&t, erased, sizeof erased), CORE_OK);
    assert_int_not_equal(settings_decode(&t, img, sizeof img - 1), CORE_OK);
}

static void test_valid_crc_bad_values_rejected(void **st)
{
    (void)st;
    settings_t s, t;
    settings_defaults(&s);
    s.value[SET_SOC_LOW_PERMILLE] = 700; /* low above high: CRC right, content wrong */
    uint8_t img[SETTINGS_IMAGE_BYTES];
    settings_encode(&s, img, sizeof img);
    assert_int_equal(settings_decode(&t, img, sizeof img), CORE_ERR_RANGE);
    assert_int_equal(t.value[SET_SOC_LOW_PERMILLE], 400);
}

/* What settings_validate() accepts, the VCU takes (settings_apply_vcu_coef): the firmware checks a
 * PARAM_SET with the one and then applies it with the other, and a refusal after the validation
 * restored the settings over a coefficient image already overwritten, which re-initialised the
 * VCU (its SOC back at SOC_0) in every configuration but electric. base_speed_rpm = 0 was such
 * a value. Each setting at its minimum and maximum, the others at their defaults (the SOC
 * window's ends tried against the other's default). */
static void test_validated_settings_apply(void **st)
{
    (void)st;
    settings_t s;
    settings_defaults(&s);
    vcu_coef_t k;
    assert_int_equal(settings_to_vcu_coef(&s, &k), CORE_OK);
    for (uint8_t id = 0; id < SETTINGS_COUNT; id++) {
        settings_range_t r;
        assert_true(settings_range(id, &r));
        for (int end = 0; end < 2; end++) {
            settings_defaults(&s);
            s.value[id] = end ? r.max : r.min;
            if (settings_validate(&s) != CORE_OK)
                continue; /* e.g. the SOC window's low end above the high one's default */
            if (settings_to_vcu_coef(&s, &k) != CORE_OK)
                fail_msg("setting %u = %ld passes settings_validate() but the VCU refuses it",
                         (unsigned)id, (long)s.value[id]);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_corruption_gives_defaults),
        cmocka_unit_test(test_valid_crc_bad_values_rejected),
        cmocka_unit_test(test_validated_settings_apply),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

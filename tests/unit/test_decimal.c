/* host/util/decimal: the strict decimal syntax of input files and options, and the whole
 * numbers of hevlab's own files (run logs, sweep tasks, pid files). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "host/util/decimal.h"

static void test_decimal_syntax(void **state)
{
    (void)state;
    double x = 0.0;
    assert_non_null(decimal_parse(" -1.5e3 x", &x));
    assert_true(x == -1500.0);
    const char *bad[] = {"0x10", "0x1p3", "inf", "nan", "", "abc", "1e999", NULL};
    for (const char **b = bad; *b; b++)
        if (decimal_parse(*b, &x))
            fail_msg("'%s' was taken as a decimal number", *b);
}

static void test_whole_numbers(void **state)
{
    (void)state;
    unsigned long long v = 0;
    const char *end = decimal_parse_whole("123-45", 1000, &v);
    assert_non_null(end);
    assert_int_equal(v, 123);
    assert_string_equal(end, "-45");
    assert_non_null(decimal_parse_whole("1000", 1000, &v)); /* max itself */
    assert_int_equal(v, 1000);
    assert_null(decimal_parse_whole("1001", 1000, &v));
    assert_non_null(decimal_parse_whole("18446744073709551615", UINT64_MAX, &v));
    assert_true(v == UINT64_MAX);
    assert_null(decimal_parse_whole("18446744073709551616", UINT64_MAX, &v)); /* wraps */
    assert_null(decimal_parse_whole("5", 3, &v));
    const char *bad[] = {"", " 1", "+1", "-1", "x1", NULL};
    for (const char **b = bad; *b; b++)
        if (decimal_parse_whole(*b, 1000, &v))
            fail_msg("'%s' was taken as a whole number", *b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decimal_syntax),
        cmocka_unit_test(test_whole_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* The panel's command parser quotes names from the body on one line (found by
 * tests/fuzz/fuzz_panel_command). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "host/panel/panel_command.h"

static int parse(const char *body, char *err, size_t len)
{
    panel_command_t c;
    err[0] = '\0';
    return panel_command_parse(body, strlen(body), &c, err, len);
}

/* An unknown member named "\nnfig" was quoted as is: the error line broke in two. */
static void unknown_member_with_a_newline_stays_one_line(void **state)
{
    (void)state;
    char err[300];
    assert_int_equal(parse("{\"command\":\"configure\",\"\\nnfig\":\"series\"}", err, sizeof err),
                     -1);
    assert_null(strchr(err, '\n'));
    assert_string_equal(err, "unknown member '?nfig' for command 'configure'");
}

static void unknown_command_with_control_characters_stays_one_line(void **state)
{
    (void)state;
    char err[300];
    assert_int_equal(parse("{\"command\":\"st\\r\\nop\\u0007\"}", err, sizeof err), -1);
    assert_null(strchr(err, '\n'));
    assert_null(strchr(err, '\r'));
    assert_string_equal(err, "unknown command 'st??op?' (configure, start, stop, dial)");
}

static void a_long_name_is_cut_at_40_characters(void **state)
{
    (void)state;
    char err[300];
    assert_int_equal(
        parse("{\"command\":\"start\",\"aaaaaaaaaabbbbbbbbbbccccccccccddddddddddEEEE\":1}", err,
              sizeof err),
        -1);
    assert_string_equal(
        err, "unknown member 'aaaaaaaaaabbbbbbbbbbccccccccccdddddddddd' for command 'start'");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(unknown_member_with_a_newline_stays_one_line),
        cmocka_unit_test(unknown_command_with_control_characters_stays_one_line),
        cmocka_unit_test(a_long_name_is_cut_at_40_characters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* Unit tests of common/link/cia402: statusword states (CiA 402-2 table 30), controlword commands
 * (table 5), and the PDO scaling of torque (per mille of rated) and velocity. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "common/link/cia402.h"

static void test_statusword_states(void **st)
{
    (void)st;
    /* typical statuswords of real drives (with remote, warning, target-reached bits) */
    assert_int_equal(cia402_state_from_statusword(0x0000), CIA402_NOT_READY);
    assert_int_equal(cia402_state_from_statusword(0x0250), CIA402_SWITCH_ON_DISABLED);
    assert_int_equal(cia402_state_from_statusword(0x0231), CIA402_READY);
    assert_int_equal(cia402_state_from_statusword(0x0233), CIA402_SWITCHED_ON);
    assert_int_equal(cia402_state_from_statusword(0x0637), CIA402_OPERATION_ENABLED);
    assert_int_equal(cia402_state_from_statusword(0x0217), CIA402_QUICK_STOP_ACTIVE);
    assert_int_equal(cia402_state_from_statusword(0x021F), CIA402_FAULT_REACTION);
    assert_int_equal(cia402_state_from_statusword(0x0218), CIA402_FAULT);
    assert_int_equal(cia402_state_from_statusword(0x0288), CIA402_FAULT); /* with warning */
    assert_int_equal(cia402_state_from_statusword(0x0001), CIA402_STATE_INVALID);
    for (int s = CIA402_NOT_READY; s <= CIA402_FAULT; s++)
        assert_int_equal(cia402_state_from_statusword(cia402_statusword_of((cia402_state_t)s)), s);
}

static void test_controlword_commands(void **st)
{
    (void)st;
    assert_int_equal(cia402_command_from_controlword(0x0006, 0), CIA402_CMD_SHUTDOWN);
    assert_int_equal(cia402_command_from_controlword(0x0007, 0), CIA402_CMD_SWITCH_ON);
    assert_int_equal(cia402_command_from_controlword(0x000F, 0), CIA402_CMD_ENABLE_OPERATION);
    assert_int_equal(cia402_command_from_controlword(0x001F, 0), CIA402_CMD_ENABLE_OPERATION);
    assert_int_equal(cia402_command_from_controlword(0x0002, 0), CIA402_CMD_QUICK_STOP);
    assert_int_equal(cia402_command_from_controlword(0x000B, 0), CIA402_CMD_QUICK_STOP);
    assert_int_equal(cia402_command_from_controlword(0x0000, 0), CIA402_CMD_DISABLE_VOLTAGE);
    assert_int_equal(cia402_command_from_controlword(0x000D, 0), CIA402_CMD_DISABLE_VOLTAGE);
    assert_int_equal(cia402_command_from_controlword(0x0080, 0x0000), CIA402_CMD_FAULT_RESET);
    /* bit 7 held: no new reset, the low bits decide */
    assert_int_equal(cia402_command_from_controlword(0x0080, 0x0080), CIA402_CMD_DISABLE_VOLTAGE);
    for (int c = CIA402_CMD_DISABLE_VOLTAGE; c <= CIA402_CMD_FAULT_RESET; c++)
        assert_int_equal(
            cia402_command_from_controlword(cia402_controlword_of((cia402_command_t)c), 0), c);
    assert_int_equal(cia402_controlword_of(CIA402_CMD_ENABLE_OPERATION), 0x000F);
    assert_int_equal(cia402_controlword_of(CIA402_CMD_SHUTDOWN), 0x0006);
}

static void test_scaling(void **st)
{
    (void)st;
    cia402_scale_t s = {.rated_torque_nm = 60.0f,
                        .velocity_unit_radps = 0.0104719755f,
                        .increments_per_rev = 4096.0f};
    assert_int_equal(cia402_permille_from_nm(&s, 60.0f), 1000);
    assert_int_equal(cia402_permille_from_nm(&s, -30.0f), -500);
    assert_int_equal(cia402_permille_from_nm(&s, 0.029f), 0); /* half a step rounds down */
    assert_int_equal(cia402_permille_from_nm(&s, 0.031f), 1);
    assert_int_equal(cia402_permille_from_nm(&s, 1e6f), 32767); /* saturates */
    assert_int_equal(cia402_permille_from_nm(&s, -1e6f), -32768);
    assert_float_equal(cia402_nm_from_permille(&s, -500), -30.0f, 1e-5f);
    assert_int_equal(cia402_limit_permille_from_nm(&s, -5.0f), 0);
    assert_int_equal(cia402_limit_permille_from_nm(&s, 120.0f), 2000);
    /* 0.1 rpm units: 1000 rpm = 104.72 rad/s = 10000 units */
    assert_int_equal(cia402_velocity_from_radps(&s, 104.719755f), 10000);
    assert_float_equal(cia402_radps_from_velocity(&s, -10000), -104.719755f, 1e-3f);
    assert_string_equal(cia402_state_name(CIA402_QUICK_STOP_ACTIVE), "quick stop active");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_statusword_states),
        cmocka_unit_test(test_controlword_commands),
        cmocka_unit_test(test_scaling),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

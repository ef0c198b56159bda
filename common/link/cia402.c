/* CiA 402 drive profile: controlword 0x6040 / statusword 0x6041 state coding and PDO scaling. */
#include "common/link/cia402.h"

cia402_state_t cia402_state_from_statusword(uint16_t sw)
{
    unsigned a = sw & 0x4Fu, b = sw & 0x6Fu;
    if (a == 0x00u)
        return CIA402_NOT_READY;
    if (a == 0x40u)
        return CIA402_SWITCH_ON_DISABLED;
    if (b == 0x21u)
        return CIA402_READY;
    if (b == 0x23u)
        return CIA402_SWITCHED_ON;
    if (b == 0x27u)
        return CIA402_OPERATION_ENABLED;
    if (b == 0x07u)
        return CIA402_QUICK_STOP_ACTIVE;
    if (a == 0x0Fu)
        return CIA402_FAULT_REACTION;
    if (a == 0x08u)
        return CIA402_FAULT;
    return CIA402_STATE_INVALID;
}

uint16_t cia402_statusword_of(cia402_state_t s)
{
    switch (s) {
    case CIA402_NOT_READY:
        return 0x0000u;
    case CIA402_SWITCH_ON_DISABLED:
        return 0x0240u;
    case CIA402_READY:
        return 0x0231u;
    case CIA402_SWITCHED_ON:
        return 0x0233u;
    case CIA402_OPERATION_ENABLED:
        return 0x0237u;
    case CIA402_QUICK_STOP_ACTIVE:
        return 0x0217u;
    case CIA402_FAULT_REACTION:
        return 0x021Fu;
    case CIA402_FAULT:
        return 0x0208u;
    case CIA402_STATE_INVALID:
        break;
    }
    return 0x0000u;
}

cia402_command_t cia402_command_from_controlword(uint16_t cw, uint16_t prev)
{
    if ((cw & 0x80u) && !(prev & 0x80u))
        return CIA402_CMD_FAULT_RESET;
    if ((cw & 0x02u) == 0u)
        return CIA402_CMD_DISABLE_VOLTAGE; /* x x x x x x 0 x */
    if ((cw & 0x06u) == 0x02u)
        return CIA402_CMD_QUICK_STOP; /* x x x x x 0 1 x */
    if ((cw & 0x07u) == 0x06u)
        return CIA402_CMD_SHUTDOWN; /* x x x x x 1 1 0 */
    if ((cw & 0x0Fu) == 0x07u)
        return CIA402_CMD_SWITCH_ON;    /* x x x x 0 1 1 1 (or disable operation) */
    return CIA402_CMD_ENABLE_OPERATION; /* x x x x 1 1 1 1 */
}

uint16_t cia402_controlword_of(cia402_command_t c)
{
    switch (c) {
    case CIA402_CMD_DISABLE_VOLTAGE:
        return CIA402_CW_DISABLE_VOLTAGE;
    case CIA402_CMD_SHUTDOWN:
        return CIA402_CW_SHUTDOWN;
    case CIA402_CMD_SWITCH_ON:
        return CIA402_CW_SWITCH_ON;
    case CIA402_CMD_ENABLE_OPERATION:
        return CIA402_CW_ENABLE_OPERATION;
    case CIA402_CMD_QUICK_STOP:
        return CIA402_CW_QUICK_STOP;
    case CIA402_CMD_FAULT_RESET:
        return CIA402_CW_FAULT_RESET;
    }
    return CIA402_CW_DISABLE_VOLTAGE;
}

static float round_sat(float x, float lo, float hi)
{
    if (!(x == x))
        return 0.0f; /* NaN: nothing sensible to send */
    if (x < lo)
        return lo;
    if (x > hi)
        return hi;
    return x >= 0.0f ? (float)(int32_t)(x + 0.5f) : -(float)(int32_t)(-x + 0.5f);
}

int16_t cia402_permille_from_nm(const cia402_scale_t *s, float torque_nm)
{
    return (int16_t)round_sat(torque_nm * 1000.0f / s->rated_torque_nm, -32768.0f, 32767.0f);
}

float cia402_nm_from_permille(const cia402_scale_t *s, int16_t permille)
{
    return (float)permille * s->rated_torque_nm / 1000.0f;
}

uint16_t cia402_limit_permille_from_nm(const cia402_scale_t *s, float torque_nm)
{
    return (uint16_t)round_sat(torque_nm * 1000.0f / s->rated_torque_nm, 0.0f, 65535.0f);
}

int32_t cia402_velocity_from_radps(const cia402_scale_t *s, float omega_radps)
{
    /* 2^31 - 128: the largest float below INT32_MAX */
    return (int32_t)round_sat(omega_radps / s->velocity_unit_radps, -2147483648.0f, 2147483520.0f);
}

float cia402_radps_from_velocity(const cia402_scale_t *s, int32_t v)
{
    return (float)v * s->velocity_unit_radps;
}

const char *cia402_state_name(cia402_state_t s)
{
    static const char *const names[] = {
        "not ready to switch on", "switch on disabled", "ready to switch on",    "switched on",
        "operation enabled",      "quick stop active",  "fault reaction active", "fault",
        "invalid statusword"};
    return (unsigned)s <= CIA402_STATE_INVALID ? names[s] : "invalid statusword";
}

/* CiA 402 drive profile: object numbers, controlword 0x6040 / statusword 0x6041, modes, scaling. */
#ifndef CIA402_H
#define CIA402_H

#include <stdbool.h>
#include <stdint.h>

/* Object numbers (CiA 402-2 / CiA 301; the standards are the source of every number here). */
#define CIA402_OBJ_ERROR_CODE 0x603Fu        /* u16: last error (EMCY code) */
#define CIA402_OBJ_CONTROLWORD 0x6040u       /* u16 */
#define CIA402_OBJ_STATUSWORD 0x6041u        /* u16 */
#define CIA402_OBJ_ABORT_CONNECTION 0x6007u  /* i16: reaction to a heartbeat/bus loss */
#define CIA402_OBJ_QUICK_STOP_OPTION 0x605Au /* i16 */
#define CIA402_OBJ_MODES 0x6060u             /* i8: modes of operation */
#define CIA402_OBJ_MODES_DISPLAY 0x6061u     /* i8 */
#define CIA402_OBJ_POSITION_ACTUAL 0x6064u   /* i32, increments */
#define CIA402_OBJ_VELOCITY_ACTUAL 0x606Cu   /* i32, velocity units */
#define CIA402_OBJ_TARGET_TORQUE 0x6071u     /* i16, per mille of rated torque */
#define CIA402_OBJ_RATED_TORQUE 0x6076u      /* u32, mN m */
#define CIA402_OBJ_TORQUE_ACTUAL 0x6077u     /* i16, per mille of rated torque */
#define CIA402_OBJ_TORQUE_OFFSET 0x60B2u     /* i16, per mille of rated torque */
#define CIA402_OBJ_POS_TORQUE_LIMIT 0x60E0u  /* u16, per mille of rated torque */
#define CIA402_OBJ_NEG_TORQUE_LIMIT 0x60E1u  /* u16, per mille of rated torque */
#define CIA402_OBJ_TARGET_VELOCITY 0x60FFu   /* i32, velocity units */
#define CIA402_OBJ_SUPPORTED_MODES 0x6502u   /* u32 bit field */

/* Modes of operation 0x6060 (CiA 402-2 table 27). */
#define CIA402_MODE_PROFILE_VELOCITY 3
#define CIA402_MODE_PROFILE_TORQUE 4
#define CIA402_MODE_CSV 9  /* cyclic synchronous velocity */
#define CIA402_MODE_CST 10 /* cyclic synchronous torque */

/* Abort connection option code 0x6007 (CiA 402-2): what the drive does on a heartbeat or
 * RPDO loss of the master. */
#define CIA402_ABORT_NO_ACTION 0
#define CIA402_ABORT_FAULT 1
#define CIA402_ABORT_DISABLE_VOLTAGE 2
#define CIA402_ABORT_QUICK_STOP 3

/* Quick stop option code 0x605A: 2 = slow down on the quick-stop ramp and go to switch on
 * disabled (the default of most drives; hevlab's simulated drives coast at 0 N m). */
#define CIA402_QUICK_STOP_DISABLE_DRIVE 0
#define CIA402_QUICK_STOP_RAMP_DISABLE 2

/* Controlword commands (CiA 402-2 table 5, bits 0-3 and 7). */
#define CIA402_CW_DISABLE_VOLTAGE 0x0000u
#define CIA402_CW_QUICK_STOP 0x0002u
#define CIA402_CW_SHUTDOWN 0x0006u
#define CIA402_CW_SWITCH_ON 0x0007u /* also disable operation */
#define CIA402_CW_ENABLE_OPERATION 0x000Fu
#define CIA402_CW_FAULT_RESET 0x0080u /* acted on at the rising edge of bit 7 */

/* The states of the power drive system (CiA 402-2 figure 5). Same order as drive_state_t. */
typedef enum {
    CIA402_NOT_READY = 0,
    CIA402_SWITCH_ON_DISABLED = 1,
    CIA402_READY = 2,
    CIA402_SWITCHED_ON = 3,
    CIA402_OPERATION_ENABLED = 4,
    CIA402_QUICK_STOP_ACTIVE = 5,
    CIA402_FAULT_REACTION = 6,
    CIA402_FAULT = 7,
    CIA402_STATE_INVALID = 8, /* a statusword no state matches */
} cia402_state_t;

/* Statusword bits. */
#define CIA402_SW_READY 0x0001u
#define CIA402_SW_SWITCHED_ON 0x0002u
#define CIA402_SW_OPERATION_ENABLED 0x0004u
#define CIA402_SW_FAULT 0x0008u
#define CIA402_SW_VOLTAGE_ENABLED 0x0010u
#define CIA402_SW_QUICK_STOP 0x0020u /* 0 = quick stop active */
#define CIA402_SW_SWITCH_ON_DISABLED 0x0040u
#define CIA402_SW_WARNING 0x0080u
#define CIA402_SW_REMOTE 0x0200u
#define CIA402_SW_TARGET_REACHED 0x0400u
#define CIA402_SW_INTERNAL_LIMIT 0x0800u

/* The state a statusword shows (masks 0x4F / 0x6F of CiA 402-2 table 30). */
cia402_state_t cia402_state_from_statusword(uint16_t sw);
/* The statusword bits of a state (bits 0-6; voltage enabled in the powered states; remote set). */
uint16_t cia402_statusword_of(cia402_state_t s);

/* What a controlword asks (the device side's decoding, CiA 402-2 table 5). */
typedef enum {
    CIA402_CMD_DISABLE_VOLTAGE = 0,
    CIA402_CMD_SHUTDOWN = 1,
    CIA402_CMD_SWITCH_ON = 2,
    CIA402_CMD_ENABLE_OPERATION = 3,
    CIA402_CMD_QUICK_STOP = 4,
    CIA402_CMD_FAULT_RESET = 5,
} cia402_command_t;

/* Decodes a controlword; prev is the last one received (bit 7 acts on its rising edge: a held
 * bit 7 decodes as the command of bits 0-3). */
cia402_command_t cia402_command_from_controlword(uint16_t cw, uint16_t prev);
uint16_t cia402_controlword_of(cia402_command_t c);

/* Scaling of a drive's PDO values. Torques: per mille of the rated torque 0x6076 (i16).
 * Velocity: integer velocity units, velocity_unit_radps rad/s each (i32). Position: increments,
 * increments_per_rev per revolution (i32, wraps). */
typedef struct {
    float rated_torque_nm;
    float velocity_unit_radps;
    float increments_per_rev;
} cia402_scale_t;

/* Round to nearest, saturating to the type's range. */
int16_t cia402_permille_from_nm(const cia402_scale_t *s, float torque_nm);
float cia402_nm_from_permille(const cia402_scale_t *s, int16_t permille);
uint16_t cia402_limit_permille_from_nm(const cia402_scale_t *s, float torque_nm); /* >= 0 */
int32_t cia402_velocity_from_radps(const cia402_scale_t *s, float omega_radps);
float cia402_radps_from_velocity(const cia402_scale_t *s, int32_t v);

/* The state's name ("operation enabled", ...). */
const char *cia402_state_name(cia402_state_t s);

#endif

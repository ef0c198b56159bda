/* PC <-> VCU serial messages v1: ids, payload layouts with their scales, pack/unpack;
 * docs/protocol-serial.md. */
#ifndef MSG_SERIAL_H
#define MSG_SERIAL_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/frame.h"

/* Message id byte: bit 7 direction (0 = PC->VCU, 1 = VCU->PC), bits 6..5 protocol version (1),
 * bits 4..0 message number. A receiver drops (and counts) ids of a version it does not know. */
#define MSG_PROTOCOL_VERSION 1u
#define MSG_ID(dir, num) ((uint8_t)(((dir) << 7) | (MSG_PROTOCOL_VERSION << 5) | ((num)&0x1Fu)))
#define MSG_ID_VERSION(id) ((uint8_t)(((id) >> 5) & 3u))

/* PC -> VCU */
#define MSG_HEARTBEAT MSG_ID(0, 1)      /* empty: keeps the dead-man timer alive */
#define MSG_START MSG_ID(0, 2)          /* empty: start the run in the current mode */
#define MSG_STOP MSG_ID(0, 3)           /* empty: stop (motor to zero, engine killed) */
#define MSG_SET_MODE MSG_ID(0, 4)       /* msg_u8_t: msg_mode_t */
#define MSG_SET_CONFIG MSG_ID(0, 5)     /* msg_u8_t: msg_config_t */
#define MSG_SET_SOC_WINDOW MSG_ID(0, 6) /* msg_soc_window_t */
#define MSG_DRIVER_SPEED MSG_ID(0, 7)   /* msg_driver_speed_t (driver mode with the PC as driver) */
#define MSG_SET_CYCLE MSG_ID(0, 8)      /* msg_u8_t: cycle id (0 = UDDS scaled to 10 mph) */
#define MSG_TELEM_RATE MSG_ID(0, 9)     /* msg_telem_rate_t */
#define MSG_PARAM_GET MSG_ID(0, 10)     /* msg_param_t (value ignored) */
#define MSG_PARAM_SET MSG_ID(0, 11)     /* msg_param_t: sets the RAM copy */
#define MSG_PARAM_SAVE MSG_ID(0, 12)    /* empty: writes the settings to EEPROM */
#define MSG_PARAM_DEFAULTS MSG_ID(0, 13) /* empty: restores defaults (RAM) */
#define MSG_IO_SETPOINT MSG_ID(0, 14)    /* msg_io_setpoint_t (I/O mode only) */
#define MSG_HELLO MSG_ID(0, 15)          /* empty: asks for MSG_INFO */
#define MSG_CYCLE_WRITE MSG_ID(0, 16)    /* msg_cycle_write_t: bytes of the drive-cycle image */
#define MSG_TEST_HANG MSG_ID(0, 30) /* msg_u8_t key 0xA5: the main loop stops (watchdog test) */

/* VCU -> PC */
#define MSG_TELEMETRY MSG_ID(1, 1)   /* msg_telemetry_t */
#define MSG_ACK MSG_ID(1, 2)         /* msg_ack_t: one per command */
#define MSG_PARAM_VALUE MSG_ID(1, 3) /* msg_param_t */
#define MSG_INFO MSG_ID(1, 4)        /* msg_info_t */

typedef enum {
    MSG_MODE_CYCLE = 0,
    MSG_MODE_DRIVER = 1,
    MSG_MODE_IO = 2,
    MSG_MODE_COUNT
} msg_mode_t;
typedef enum {
    MSG_CONFIG_EV = 0,
    MSG_CONFIG_SERIES = 1,
    MSG_CONFIG_PARALLEL = 2,
    MSG_CONFIG_SPLIT = 3,
    MSG_CONFIG_COUNT
} msg_config_t;
typedef enum {
    MSG_RUN_IDLE = 0,
    MSG_RUN_RUNNING = 1,
    MSG_RUN_FAULT = 2,
    MSG_RUN_DONE = 3
} msg_run_t;

/* ACK status codes (text on the host, docs/protocol-serial.md) */
typedef enum {
    MSG_ACK_OK = 0,
    MSG_ACK_BAD_LENGTH = -1,
    MSG_ACK_BAD_VALUE = -2,
    MSG_ACK_BAD_STATE = -3, /* not allowed now (e.g. change of mode while running) */
    MSG_ACK_UNKNOWN = -4,
    MSG_ACK_NV_ERROR = -5,
    MSG_ACK_FAULT = -6 /* a latched fault prevents the start (see fault flags) */
} msg_ack_status_t;

/* Fault flags (telemetry fault_flags, latched until STOP clears the clearable ones). */
#define MSG_FAULT_DEADMAN 0x0001u  /* no valid frame from the PC within deadman_ms while running */
#define MSG_FAULT_WATCHDOG 0x0002u /* the last reset was a watchdog reset */
#define MSG_FAULT_SPEED_LINK 0x0004u   /* speed board not answering / bad block CRC */
#define MSG_FAULT_CONFIG 0x0008u       /* gear-lock jumpers do not match the configuration */
#define MSG_FAULT_OVERSPEED 0x0010u    /* a machine above its limit */
#define MSG_FAULT_PACK_VOLTAGE 0x0020u /* pack voltage outside its window */
#define MSG_FAULT_OVERRUN 0x0040u      /* control step missed its 10 ms tick */
#define MSG_FAULT_SETTINGS 0x0080u     /* EEPROM settings invalid at boot: defaults in use */
#define MSG_FAULT_NO_CYCLE 0x0100u     /* drive-cycle mode started with no valid cycle in EEPROM */

typedef struct {
    uint8_t value;
} msg_u8_t;
#define MSG_U8_LEN 1u

typedef struct {
    uint16_t soc_low_permille;  /* 0.1 % */
    uint16_t soc_high_permille; /* 0.1 % */
} msg_soc_window_t;
#define MSG_SOC_WINDOW_LEN 4u

typedef struct {
    uint16_t speed_mmps; /* vehicle speed command, mm/s */
} msg_driver_speed_t;
#define MSG_DRIVER_SPEED_LEN 2u

typedef struct {
    uint16_t period_ms; /* 0 = telemetry off; else >= 10 and a multiple of 10 */
} msg_telem_rate_t;
#define MSG_TELEM_RATE_LEN 2u

typedef struct {
    uint8_t param_id;
    int32_t value; /* scaled integer, scale per parameter (common/hev/settings.h) */
} msg_param_t;
#define MSG_PARAM_LEN 5u

/* Up to MSG_CYCLE_CHUNK_MAX bytes of the drive-cycle image (common/vehicle/cycle_image.h) at
 * offset into the VCU's cycle area; idle only. The ACK of a write that covers the header's first
 * byte (offset 0) is MSG_ACK_OK only when the stored image is then whole (header and CRC), else
 * MSG_ACK_BAD_VALUE; a PC writes the code first and the header last. 16 bytes: a whole frame fits
 * the VCU's 32-byte receive ring. */
#define MSG_CYCLE_CHUNK_MAX 16u
#define MSG_CYCLE_AREA_BYTES 896u /* the VCU's cycle area: the largest image, offsets 0..895 */
typedef struct {
    uint16_t offset; /* byte of the cycle area */
    uint8_t n;       /* 1 .. MSG_CYCLE_CHUNK_MAX */
    uint8_t data[MSG_CYCLE_CHUNK_MAX];
} msg_cycle_write_t;
#define MSG_CYCLE_WRITE_MIN_LEN 3u /* offset and one byte */

#define MSG_IO_STARTER 0x01u /* starter motor on */
#define MSG_IO_RUN 0x02u     /* ignition enabled (0 = engine kill) */
#define MSG_IO_DRIVE 0x04u   /* motor drive enabled */
typedef struct {
    uint16_t motor_speed_cmd_rpm; /* motor drive speed set-point, 0..18,000 rpm */
    uint16_t throttle_permille;   /* throttle servo 0 (idle) .. 1000 (full) */
    uint16_t gen_duty_permille;   /* generator DC/DC duty 0..1000 */
    uint8_t flags;                /* MSG_IO_* */
} msg_io_setpoint_t;
#define MSG_IO_SETPOINT_LEN 7u

typedef struct {
    uint8_t acked_id;
    int8_t status; /* msg_ack_status_t */
} msg_ack_t;
#define MSG_ACK_LEN 2u

typedef struct {
    uint8_t protocol_version;
    uint8_t board_role;  /* 1 = VCU */
    uint8_t reset_cause; /* MCUSR bits at boot: 1 power-on, 2 external, 4 brown-out, 8 watchdog */
    uint8_t settings_status; /* 0 = loaded from EEPROM, 1 = defaults (EEPROM invalid) */
    uint16_t fw_version;
} msg_info_t;
#define MSG_INFO_LEN 6u

#define MSG_OUT_STARTER 0x01u
#define MSG_OUT_IGNITION 0x02u
#define MSG_OUT_ENGINE_ON 0x04u    /* the controller believes the engine is running */
#define MSG_OUT_DRIVE_ENABLE 0x08u /* motor drive enabled */
typedef struct {
    uint32_t time_ms;        /* since boot */
    uint32_t run_time_ms;    /* since START (cycle time) */
    uint8_t mode;            /* msg_mode_t */
    uint8_t run_state;       /* msg_run_t */
    uint8_t config;          /* msg_config_t */
    uint8_t outputs;         /* MSG_OUT_* */
    uint16_t fault_flags;    /* MSG_FAULT_* */
    uint16_t ref_speed_mmps; /* speed reference, mm/s */
    uint16_t speed_mmps;     /* vehicle speed from the motor speed, mm/s */
    uint16_t motor_rpm;
    uint16_t engine_rpm;
    uint16_t generator_rpm;
    uint16_t pack_mv;             /* pack voltage, mV */
    int16_t pack_current_ma;      /* pack current sensor, mA, > 0 charging (vcu_inputs_t sign) */
    uint32_t soc_ppm;             /* state of charge, 1e-6 */
    uint16_t motor_speed_cmd_rpm; /* applied set-points */
    uint16_t throttle_permille;
    uint16_t gen_duty_permille;
    uint16_t step_cycles;     /* CPU cycles of the last control step */
    uint16_t step_cycles_max; /* worst since boot */
    uint16_t rx_bad_frames;   /* CRC + length errors + unknown ids seen by the VCU */
    uint16_t i2c_errors;      /* failed speed-board transactions */
} msg_telemetry_t;
#define MSG_TELEMETRY_LEN 46u
/* Wire offsets of the telemetry fields (msg_pack_telemetry(); the VCU firmware packs its frame
 * from them directly, firmware/vcu/comms.c). */
#define MSG_TELEM_AT_TIME_MS 0u
#define MSG_TELEM_AT_RUN_TIME_MS 4u
#define MSG_TELEM_AT_MODE 8u
#define MSG_TELEM_AT_RUN_STATE 9u
#define MSG_TELEM_AT_CONFIG 10u
#define MSG_TELEM_AT_OUTPUTS 11u
#define MSG_TELEM_AT_FAULT_FLAGS 12u
#define MSG_TELEM_AT_REF_SPEED 14u
#define MSG_TELEM_AT_SPEED 16u
#define MSG_TELEM_AT_MOTOR_RPM 18u
#define MSG_TELEM_AT_ENGINE_RPM 20u
#define MSG_TELEM_AT_GENERATOR_RPM 22u
#define MSG_TELEM_AT_PACK_MV 24u
#define MSG_TELEM_AT_PACK_CURRENT 26u
#define MSG_TELEM_AT_SOC_PPM 28u
#define MSG_TELEM_AT_MOTOR_CMD 32u
#define MSG_TELEM_AT_THROTTLE 34u
#define MSG_TELEM_AT_GEN_DUTY 36u
#define MSG_TELEM_AT_STEP_CYCLES 38u
#define MSG_TELEM_AT_STEP_CYCLES_MAX 40u
#define MSG_TELEM_AT_RX_BAD 42u
#define MSG_TELEM_AT_I2C_ERRORS 44u

/* Pack returns the payload length; unpack returns false (and leaves *m unspecified) when len is
 * not the message's length or a field is out of its range. */
uint8_t msg_pack_telemetry(uint8_t *p, const msg_telemetry_t *m);
bool msg_unpack_telemetry(const uint8_t *p, uint8_t len, msg_telemetry_t *m);
uint8_t msg_pack_soc_window(uint8_t *p, const msg_soc_window_t *m);
bool msg_unpack_soc_window(const uint8_t *p, uint8_t len, msg_soc_window_t *m);
uint8_t msg_pack_driver_speed(uint8_t *p, const msg_driver_speed_t *m);
bool msg_unpack_driver_speed(const uint8_t *p, uint8_t len, msg_driver_speed_t *m);
uint8_t msg_pack_telem_rate(uint8_t *p, const msg_telem_rate_t *m);
bool msg_unpack_telem_rate(const uint8_t *p, uint8_t len, msg_telem_rate_t *m);
uint8_t msg_pack_param(uint8_t *p, const msg_param_t *m);
bool msg_unpack_param(const uint8_t *p, uint8_t len, msg_param_t *m);
uint8_t msg_pack_cycle_write(uint8_t *p, const msg_cycle_write_t *m);
bool msg_unpack_cycle_write(const uint8_t *p, uint8_t len, msg_cycle_write_t *m);
uint8_t msg_pack_io_setpoint(uint8_t *p, const msg_io_setpoint_t *m);
bool msg_unpack_io_setpoint(const uint8_t *p, uint8_t len, msg_io_setpoint_t *m);
uint8_t msg_pack_ack(uint8_t *p, const msg_ack_t *m);
bool msg_unpack_ack(const uint8_t *p, uint8_t len, msg_ack_t *m);
uint8_t msg_pack_info(uint8_t *p, const msg_info_t *m);
bool msg_unpack_info(const uint8_t *p, uint8_t len, msg_info_t *m);
bool msg_unpack_u8(const uint8_t *p, uint8_t len, msg_u8_t *m);

#endif

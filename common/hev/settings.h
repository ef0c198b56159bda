/* VCU settings: parameter table (id, range, default), EEPROM image with version, length and CRC-16.
 */
#ifndef SETTINGS_H
#define SETTINGS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/base/core_error.h"

/* Parameter ids (MSG_PARAM_GET/SET); values are scaled integers, the scale is in the name. */
typedef enum {
    SET_CONFIG = 0,            /* msg_config_t */
    SET_MODE = 1,              /* msg_mode_t at boot */
    SET_SOC_LOW_PERMILLE = 2,  /* SOC window low limit, 0.1 % */
    SET_SOC_HIGH_PERMILLE = 3, /* SOC window high limit, 0.1 % */
    SET_TELEM_PERIOD_MS = 4,   /* telemetry period, 0 = off */
    SET_DEADMAN_MS = 5,        /* no valid PC frame for this long while running => safe stop */
    SET_CYCLE_ID = 6,          /* 0 = UDDS scaled to 10 mph */
    SET_MOTOR_EPR = 7, /* Hall edges per revolution (speed board counts both edges: 2 x pulses) */
    SET_ENGINE_EPR = 8,
    SET_GEN_EPR = 9,
    SET_SPEED_KP_X1000 = 10,  /* vehicle speed PI kp x1000 (m/s trim per m/s error) */
    SET_SPEED_KI_X1000 = 11,  /* vehicle speed PI ki x1000 (per s) */
    SET_CS_SOC_PERMILLE = 12, /* series-parallel charge-sustaining SOC level, 0.1 % */
    SET_BASE_SPEED_RPM = 13,  /* parallel: base motor speed of the power follower */
    SET_IO_DEADMAN_MS = 14,   /* I/O mode: set-point dead-man timeout */
    SET_SOC_INIT_PERMILLE =
        15, /* SOC_0 at boot / when set; -1 = from the rested pack voltage (OCV) */
    SETTINGS_COUNT = 16
} settings_id_t;

typedef struct {
    int32_t value[SETTINGS_COUNT];
} settings_t;

typedef struct {
    int16_t min, max, def; /* inclusive range and default (int16: 96 B of AVR RAM, not 192) */
} settings_range_t;

/* EEPROM image: magic 'H' 'V', version, payload length, payload (int32 LE each), CRC-16 of all
 * preceding bytes. */
#define SETTINGS_MAGIC0 0x48u
#define SETTINGS_MAGIC1 0x56u
#define SETTINGS_VERSION 1u
#define SETTINGS_IMAGE_BYTES (4u + 4u * SETTINGS_COUNT + 2u)

/* The range and default of parameter id into *r (r may be NULL: a check of the id only); false if
 * id is unknown. (The table is in the AVR's flash: common/base/rom.h.) */
bool settings_range(uint8_t id, settings_range_t *r);
void settings_defaults(settings_t *s);
/* CORE_OK, CORE_ERR_PARAM (out of range) or CORE_ERR_RANGE (unknown id). */
core_err_t settings_set(settings_t *s, uint8_t id, int32_t value);
/* Cross-parameter checks (SOC low < high). */
core_err_t settings_validate(const settings_t *s);
/* Writes the image (SETTINGS_IMAGE_BYTES) into out. */
size_t settings_encode(const settings_t *s, uint8_t *out, size_t out_size);
/* Decodes an image. On a wrong magic, version, length, CRC or any value out of range it returns
 * an error and fills *s with the defaults. */
core_err_t settings_decode(settings_t *s, const uint8_t *in, size_t len);

#endif

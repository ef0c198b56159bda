/* VCU <-> speed-board I2C register map v1 (speed board = slave 0x10); docs/protocol-i2c.md. */
#ifndef I2C_REGMAP_H
#define I2C_REGMAP_H

#include <stdbool.h>
#include <stdint.h>

#define I2C_SPEED_ADDR 0x10u /* 7-bit slave address of the speed board */
#define I2C_SPEED_WHO_AM_I 0x5Au
#define I2C_SPEED_VERSION 1u

/* Registers. A write of the register pointer 0x00 latches a consistent snapshot of 0x00..0x0F;
 * reads auto-increment. Multi-byte values are little-endian. */
#define I2C_REG_WHO_AM_I 0x00u   /* r: 0x5A */
#define I2C_REG_VERSION 0x01u    /* r: 1 */
#define I2C_REG_STATUS 0x02u     /* r: I2C_STATUS_* */
#define I2C_REG_SEQ 0x03u        /* r: increments at every 10 ms speed update (wraps) */
#define I2C_REG_MOTOR_RPM 0x04u  /* r: uint16 motor speed, rpm */
#define I2C_REG_ENGINE_RPM 0x06u /* r: uint16 engine speed, rpm */
#define I2C_REG_GEN_RPM 0x08u    /* r: uint16 generator speed, rpm */
#define I2C_REG_AGE_MS 0x0Au     /* r: uint8 ms since the snapshot's speed update (saturates) */
#define I2C_REG_ERRORS 0x0Bu     /* r: uint8 bus errors seen by the slave (wraps) */
#define I2C_REG_RESETS 0x0Cu     /* r: uint8 reset cause (MCUSR bits at boot) */
#define I2C_REG_RESERVED 0x0Du
#define I2C_REG_CRC8 0x0Fu             /* r: CRC-8/SMBus over 0x00..0x0E of the snapshot */
#define I2C_BLOCK_LEN 16               /* the VCU reads 0x00..0x0F in one transaction */
#define I2C_REG_CFG_MOTOR_EPR 0x10u    /* rw: Hall edges per revolution, motor (1..48) */
#define I2C_REG_CFG_ENGINE_EPR 0x11u   /* rw: edges per revolution, engine */
#define I2C_REG_CFG_GEN_EPR 0x12u      /* rw: edges per revolution, generator */
#define I2C_REG_CFG_TIMEOUT_10MS 0x13u /* rw: speed-to-zero timeout, 10 ms units (1..250) */
#define I2C_REG_COUNT 0x14u

#define I2C_STATUS_RUNNING 0x01u     /* speeds are being measured */
#define I2C_STATUS_WDT_RESET 0x02u   /* the last reset was a watchdog reset */
#define I2C_STATUS_MASTER_LOST 0x04u /* no master read for > 500 ms (LED fault pattern) */
#define I2C_STATUS_CFG_DEFAULT 0x08u /* edge-per-revolution configuration at defaults */

typedef struct {
    uint8_t status;
    uint8_t seq;
    uint16_t motor_rpm;
    uint16_t engine_rpm;
    uint16_t generator_rpm;
    uint8_t age_ms;
    uint8_t errors;
    uint8_t reset_cause;
} i2c_speed_report_t;

/* Slave side: a register file with the pointer and the latched snapshot. */
typedef struct {
    uint8_t live[I2C_REG_COUNT];     /* updated by the application */
    uint8_t snapshot[I2C_BLOCK_LEN]; /* what reads of 0x00..0x0F return */
    uint8_t pointer;
    bool first_byte; /* the next written byte is the register pointer */
} i2c_regmap_t;

void i2c_regmap_init(i2c_regmap_t *r);
/* Application: writes the live measurement block (0x00..0x0E and its CRC in 0x0F); the next
 * pointer write of 0x00 copies it into the snapshot. Until the first report (after init) the
 * block reads as a valid one with speeds 0 and status 0 (not running). */
void i2c_regmap_set_report(i2c_regmap_t *r, const i2c_speed_report_t *rep);
/* Bus events (called from the TWI ISR: integer work only). */
void i2c_regmap_on_start(i2c_regmap_t *r); /* addressed for write */
void i2c_regmap_on_write(i2c_regmap_t *r, uint8_t byte);
uint8_t i2c_regmap_on_read(i2c_regmap_t *r); /* next byte for the master */

/* Master side: decodes a 16-byte block. Returns false on a bad CRC, WHO_AM_I or version. */
bool i2c_speed_decode_block(const uint8_t *block, i2c_speed_report_t *rep);
/* Builds a block (used by the slave snapshot and by tests). */
void i2c_speed_encode_block(uint8_t *block, const i2c_speed_report_t *rep);

#endif

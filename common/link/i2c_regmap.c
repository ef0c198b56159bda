/* VCU <-> speed-board I2C register map: slave register file with snapshot, master block decoder. */
#include "common/link/i2c_regmap.h"

#include <string.h>

#include "common/base/crc.h"
#include "common/link/msg_wire.h"

void i2c_regmap_init(i2c_regmap_t *r)
{
    memset(r, 0, sizeof *r);
    /* A block read before the first report is a valid one (speeds 0, not running), CRC and all. */
    const i2c_speed_report_t none = {0};
    i2c_speed_encode_block(r->live, &none);
    r->live[I2C_REG_CFG_MOTOR_EPR] = 1;
    r->live[I2C_REG_CFG_ENGINE_EPR] = 1;
    r->live[I2C_REG_CFG_GEN_EPR] = 1;
    r->live[I2C_REG_CFG_TIMEOUT_10MS] = 50;
    memcpy(r->snapshot, r->live, I2C_BLOCK_LEN);
}

void i2c_speed_encode_block(uint8_t *b, const i2c_speed_report_t *rep)
{
    b[I2C_REG_WHO_AM_I] = I2C_SPEED_WHO_AM_I;
    b[I2C_REG_VERSION] = I2C_SPEED_VERSION;
    b[I2C_REG_STATUS] = rep->status;
    b[I2C_REG_SEQ] = rep->seq;
    wire_put_u16(b + I2C_REG_MOTOR_RPM, rep->motor_rpm);
    wire_put_u16(b + I2C_REG_ENGINE_RPM, rep->engine_rpm);
    wire_put_u16(b + I2C_REG_GEN_RPM, rep->generator_rpm);
    b[I2C_REG_AGE_MS] = rep->age_ms;
    b[I2C_REG_ERRORS] = rep->errors;
    b[I2C_REG_RESETS] = rep->reset_cause;
    b[I2C_REG_RESERVED] = 0;
    b[0x0E] = 0;
    b[I2C_REG_CRC8] = crc8(b, I2C_BLOCK_LEN - 1);
}

void i2c_regmap_set_report(i2c_regmap_t *r, const i2c_speed_report_t *rep)
{
    i2c_speed_encode_block(r->live, rep);
}

void i2c_regmap_on_start(i2c_regmap_t *r)
{
    r->first_byte = true;
}

void i2c_regmap_on_write(i2c_regmap_t *r, uint8_t byte)
{
    if (r->first_byte) {
        r->first_byte = false;
        r->pointer = byte;
        if (byte == 0) /* the live block already carries its CRC (set_report): a copy only */
            memcpy(r->snapshot, r->live, I2C_BLOCK_LEN);
        return;
    }
    /* configuration registers only; everything else is read-only */
    uint8_t p = r->pointer;
    if (p >= I2C_REG_CFG_MOTOR_EPR && p <= I2C_REG_CFG_GEN_EPR) {
        if (byte >= 1 && byte <= 48)
            r->live[p] = byte;
    } else if (p == I2C_REG_CFG_TIMEOUT_10MS) {
        if (byte >= 1 && byte <= 250)
            r->live[p] = byte;
    }
    if (r->pointer < 0xFFu)
        r->pointer++;
}

uint8_t i2c_regmap_on_read(i2c_regmap_t *r)
{
    uint8_t p = r->pointer;
    uint8_t v = 0xFF;
    if (p < I2C_BLOCK_LEN)
        v = r->snapshot[p];
    else if (p < I2C_REG_COUNT)
        v = r->live[p];
    if (r->pointer < 0xFFu)
        r->pointer++;
    return v;
}

bool i2c_speed_decode_block(const uint8_t *b, i2c_speed_report_t *rep)
{
    if (crc8(b, I2C_BLOCK_LEN - 1) != b[I2C_REG_CRC8])
        return false;
    if (b[I2C_REG_WHO_AM_I] != I2C_SPEED_WHO_AM_I || b[I2C_REG_VERSION] != I2C_SPEED_VERSION)
        return false;
    rep->status = b[I2C_REG_STATUS];
    rep->seq = b[I2C_REG_SEQ];
    rep->motor_rpm = wire_get_u16(b + I2C_REG_MOTOR_RPM);
    rep->engine_rpm = wire_get_u16(b + I2C_REG_ENGINE_RPM);
    rep->generator_rpm = wire_get_u16(b + I2C_REG_GEN_RPM);
    rep->age_ms = b[I2C_REG_AGE_MS];
    rep->errors = b[I2C_REG_ERRORS];
    rep->reset_cause = b[I2C_REG_RESETS];
    return true;
}

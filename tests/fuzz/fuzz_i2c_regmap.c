/* Fuzz target: the I2C register protocol (common/link/i2c_regmap): bus events against the slave's
 * register file, and the master's block decoder. */
#include "common/link/i2c_regmap.h"
#include "tests/fuzz/fuzz_util.h"

/* Input: a sequence of bus events, one opcode byte each (low 2 bits): 0 START (addressed for
 * write), 1 WRITE next byte, 2 READ, 3 REPORT (the application sets a report from the next 11
 * bytes). Promises: reads and writes stay inside the register file whatever the pointer; only
 * the configuration registers change, and only to values in their ranges; a 16-byte block read
 * from register 0 decodes to exactly the last report, speeds 0 before the first (no misread
 * speed); a block the master decodes is one the slave could have encoded (re-encoding the
 * decoded report gives the same bytes, except the two reserved bytes covered by the CRC). */
static void check_config(const i2c_regmap_t *r)
{
    for (unsigned reg = I2C_REG_CFG_MOTOR_EPR; reg <= I2C_REG_CFG_GEN_EPR; reg++)
        FUZZ_REQUIRE(r->live[reg] >= 1 && r->live[reg] <= 48);
    FUZZ_REQUIRE(r->live[I2C_REG_CFG_TIMEOUT_10MS] >= 1 &&
                 r->live[I2C_REG_CFG_TIMEOUT_10MS] <= 250);
}

static int same_report(const i2c_speed_report_t *a, const i2c_speed_report_t *b)
{
    return a->status == b->status && a->seq == b->seq && a->motor_rpm == b->motor_rpm &&
           a->engine_rpm == b->engine_rpm && a->generator_rpm == b->generator_rpm &&
           a->age_ms == b->age_ms && a->errors == b->errors && a->reset_cause == b->reset_cause;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    i2c_regmap_t r;
    i2c_regmap_init(&r);
    i2c_speed_report_t last = {
        0};              /* init's block: a valid one with speeds 0 (defect 9 of issue 15) */
    int block_from = -1; /* reads so far of a block started at register 0, or -1 */
    uint8_t block[I2C_BLOCK_LEN];
    i2c_speed_report_t latched = {0};
    size_t i = 0;
    while (i < size) {
        uint8_t op = data[i++] & 3u;
        if (op == 0) {
            i2c_regmap_on_start(&r);
            block_from = -1;
        } else if (op == 1 && i < size) {
            int pointer_write = r.first_byte;
            i2c_regmap_on_write(&r, data[i]);
            if (pointer_write && data[i] == 0) {
                block_from = 0;
                latched = last;
            } else {
                block_from = -1;
            }
            i++;
        } else if (op == 2) {
            uint8_t v = i2c_regmap_on_read(&r);
            if (block_from >= 0 && block_from < I2C_BLOCK_LEN) {
                block[block_from++] = v;
                if (block_from == I2C_BLOCK_LEN) {
                    i2c_speed_report_t got;
                    FUZZ_REQUIRE(i2c_speed_decode_block(block, &got));
                    FUZZ_REQUIRE(same_report(&got, &latched));
                }
            }
        } else if (op == 3 && i + 11 <= size) {
            const uint8_t *b = data + i;
            last = (i2c_speed_report_t){.status = b[0],
                                        .seq = b[1],
                                        .motor_rpm = (uint16_t)(b[2] | b[3] << 8),
                                        .engine_rpm = (uint16_t)(b[4] | b[5] << 8),
                                        .generator_rpm = (uint16_t)(b[6] | b[7] << 8),
                                        .age_ms = b[8],
                                        .errors = b[9],
                                        .reset_cause = b[10]};
            i2c_regmap_set_report(&r, &last);
            i += 11;
        }
        check_config(&r);
        FUZZ_REQUIRE(r.live[I2C_REG_WHO_AM_I] == I2C_SPEED_WHO_AM_I);
    }
    /* the master side on the raw input */
    if (size >= I2C_BLOCK_LEN) {
        i2c_speed_report_t rep;
        if (i2c_speed_decode_block(data, &rep)) {
            uint8_t again[I2C_BLOCK_LEN];
            i2c_speed_encode_block(again, &rep);
            FUZZ_REQUIRE(!memcmp(again, data, I2C_REG_RESERVED));
            FUZZ_REQUIRE(again[I2C_REG_CRC8] == data[I2C_REG_CRC8] || data[0x0D] || data[0x0E]);
            i2c_speed_report_t back;
            FUZZ_REQUIRE(i2c_speed_decode_block(again, &back) && same_report(&back, &rep));
        }
    }
    return 0;
}

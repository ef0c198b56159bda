/* CRC-16/CCITT-FALSE (serial frames, EEPROM settings) and CRC-8/SMBus (I2C register block). */
#ifndef CRC_H
#define CRC_H

#include <stddef.h>
#include <stdint.h>

#define CRC16_INIT                                                                                 \
    0xFFFFu             /* CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no xorout */
#define CRC8_INIT 0x00u /* CRC-8/SMBus: poly 0x07, init 0x00 */

/* Check values ("123456789"): crc16 = 0x29B1, crc8 = 0xF4 (tests/unit/test_crc.c). */
uint16_t crc16_update(uint16_t crc, uint8_t byte);
uint16_t crc16(const uint8_t *data, size_t len);
uint8_t crc8_update(uint8_t crc, uint8_t byte);
uint8_t crc8(const uint8_t *data, size_t len);

#endif

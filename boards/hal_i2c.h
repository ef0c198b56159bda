/* HAL seam: interrupt-driven I2C master (non-blocking transactions) and slave (byte callbacks). */
#ifndef HAL_I2C_H
#define HAL_I2C_H

#include <stdbool.h>
#include <stdint.h>

typedef enum {
    HAL_I2C_IDLE = 0,
    HAL_I2C_BUSY = 1,
    HAL_I2C_DONE = 2,
    HAL_I2C_ERROR = 3
} hal_i2c_status_t;

void hal_i2c_master_init(uint32_t bus_hz);
/* Starts "write wn bytes, stop, then read rn bytes, stop" to addr7 (either count may be 0).
 * Buffers must stay valid until the status is not BUSY. False if a transaction is running. */
bool hal_i2c_master_start(uint8_t addr7, const uint8_t *wbuf, uint8_t wn, uint8_t *rbuf,
                          uint8_t rn);
hal_i2c_status_t hal_i2c_master_status(void);
/* Aborts a transaction that did not finish (bus timeout), releases the bus. */
void hal_i2c_master_abort(void);

/* Slave: the callbacks run in the TWI interrupt and must only move integers. */
typedef struct {
    void (*on_start)(void *ctx);            /* addressed for write */
    void (*on_write)(void *ctx, uint8_t b); /* a byte from the master */
    uint8_t (*on_read)(void *ctx);          /* the next byte for the master */
    void (*on_stop)(void *ctx);             /* stop or repeated start seen */
    void *ctx;
} hal_i2c_slave_ops_t;
void hal_i2c_slave_init(uint8_t addr7, const hal_i2c_slave_ops_t *ops);
/* Transactions completed as slave (wraps); the firmware's master-lost detector watches it. */
uint16_t hal_i2c_slave_transactions(void);
uint8_t hal_i2c_slave_errors(void);

#endif

/* Uno TWI master, interrupt-driven (simavr 1.6 needs it: TWINT is sticky there, polling reads stale
 * TWSR). */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "boards/uno/board.h"
#include "boards/hal_i2c.h"

#define TW_EN ((1 << TWEN) | (1 << TWIE) | (1 << TWINT))

static volatile uint8_t m_addr, m_wn, m_rn, m_widx, m_ridx, m_reading;
static const uint8_t *volatile m_wbuf;
static uint8_t *volatile m_rbuf;
static volatile uint8_t m_status = HAL_I2C_IDLE;

void hal_i2c_master_init(uint32_t bus_hz)
{
    TWSR = 0; /* prescaler 1 */
    TWBR = (uint8_t)((BOARD_F_CPU_HZ / bus_hz - 16u) / 2u);
    TWCR = (1 << TWEN);
    m_status = HAL_I2C_IDLE;
}

bool hal_i2c_master_start(uint8_t addr7, const uint8_t *wbuf, uint8_t wn, uint8_t *rbuf, uint8_t rn)
{
    if (m_status == HAL_I2C_BUSY || (wn == 0 && rn == 0))
        return false;
    m_addr = addr7;
    m_wbuf = wbuf;
    m_wn = wn;
    m_rbuf = rbuf;
    m_rn = rn;
    m_widx = 0;
    m_ridx = 0;
    m_reading = (wn == 0);
    m_status = HAL_I2C_BUSY;
    TWCR = TW_EN | (1 << TWSTA);
    return true;
}

hal_i2c_status_t hal_i2c_master_status(void)
{
    return (hal_i2c_status_t)m_status;
}

void hal_i2c_master_abort(void)
{
    TWCR = (1 << TWEN) | (1 << TWINT) | (1 << TWSTO);
    m_status = HAL_I2C_ERROR;
}

static void finish(uint8_t status)
{
    TWCR = (1 << TWEN) | (1 << TWINT) | (1 << TWSTO);
    m_status = status;
}

/* TWI master state machine (one bus event each). Measured worst case in simavr: 90 cycles. */
ISR(TWI_vect)
{
    switch (TWSR & 0xF8u) {
    case 0x08: /* START */
    case 0x10: /* repeated START */
        TWDR = (uint8_t)((m_addr << 1) | (m_reading ? 1u : 0u));
        TWCR = TW_EN;
        break;
    case 0x18: /* SLA+W ACK (simavr 1.6 reports 0x28 here: same handling) */
    case 0x28: /* data ACK */
        if (m_widx < m_wn) {
            TWDR = m_wbuf[m_widx++];
            TWCR = TW_EN;
        } else if (m_rn > 0) {
            m_reading = 1;
            TWCR = TW_EN | (1 << TWSTA); /* repeated start for the read */
        } else {
            finish(HAL_I2C_DONE);
        }
        break;
    case 0x40: /* SLA+R ACK */
        TWCR = (uint8_t)(TW_EN | (m_rn > 1 ? (1 << TWEA) : 0));
        break;
    case 0x50: /* data received, ACK sent */
        m_rbuf[m_ridx++] = TWDR;
        TWCR = (uint8_t)(TW_EN | (m_ridx + 1u < m_rn ? (1 << TWEA) : 0));
        break;
    case 0x58: /* data received, NACK sent: last byte */
        m_rbuf[m_ridx++] = TWDR;
        finish(m_ridx == m_rn ? HAL_I2C_DONE : HAL_I2C_ERROR);
        break;
    default: /* 0x20/0x30/0x48 NACK, 0x38 arbitration lost, 0x00 bus error */
        finish(HAL_I2C_ERROR);
        break;
    }
}

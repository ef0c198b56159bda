/* TWI bridge between two simulated AVR cores (master core <-> slave core) for simavr 1.6 (notes
 * §5.4). */
#ifndef FIL_TWI_BRIDGE_H
#define FIL_TWI_BRIDGE_H

#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include <avr_twi.h>
#include <sim_avr.h>

#define FIL_TWI_QUEUE 64u
#define FIL_TWI_SLAVE_EVENT_CYCLES 1440u     /* 9 bits at 100 kHz, 16 MHz */
#define FIL_TWI_STALL_TIMEOUT_CYCLES 160000u /* 10 ms of slave time: master reads 0xFF, counted */

/* The master core's TWI module talks in IRQ messages and expects the slave to answer inside the
 * same call; the slave core's module (1.6) cannot be driven through its input IRQ correctly.
 * So: the master's messages are answered at once (ACK / cached read byte) and turned into queued
 * slave events; each event is delivered to the slave core by setting its TWSR/TWDR and raising
 * its TWI interrupt, one at a time, the next only after the slave firmware has written TWCR
 * (seen as a message on the slave's output IRQ). A master read that finds no cached byte stalls
 * the master core (the scheduler stops stepping it) until the slave has loaded TWDR: clock
 * stretching without time distortion. One slave address, no arbitration, the slave always ACKs. */
typedef struct {
    avr_t *master, *slave;
    avr_twi_t *mtwi, *stwi;
    avr_irq_t *m_in;
    uint8_t q_type[FIL_TWI_QUEUE], q_data[FIL_TWI_QUEUE];
    uint8_t q_head, q_tail;
    uint8_t cache[FIL_TWI_QUEUE];
    uint8_t c_head, c_tail;
    bool slave_busy;  /* an event was delivered; waiting for the slave's TWCR write */
    bool expect_byte; /* ... and the slave must load TWDR for the master */
    bool timer_armed;
    bool slave_open;    /* the slave is addressed (0x60/0xA8 delivered, no 0xA0 yet) */
    bool master_active; /* the master addressed our slave */
    bool master_stalled;
    avr_cycle_count_t stall_slave_cycle;
    /* statistics */
    uint32_t transactions, events, stalls, timeouts, nacks;
} fil_twi_bridge_t;

/* Connects master's TWI to slave's. Returns 0 or -1 (err filled). */
int fil_twi_bridge_init(fil_twi_bridge_t *b, avr_t *master, avr_t *slave, char *err,
                        size_t err_len);
/* Scheduler hook: true while the master core must not be stepped. Handles the stall timeout. */
bool fil_twi_bridge_master_stalled(fil_twi_bridge_t *b);
/* Forget everything in flight (a stall timeout). */
void fil_twi_bridge_flush(fil_twi_bridge_t *b);
/* After a reset of the slave core: flush, and its delivery timer is gone. */
void fil_twi_bridge_slave_reset(fil_twi_bridge_t *b);

#endif

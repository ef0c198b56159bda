/* TWI bridge between two simulated AVR cores (see fil_twi_bridge.h); written for simavr 1.6. */
#include "sim/avr/fil_twi_bridge.h"

#include <stdio.h>
#include <string.h>

#include <sim_cycle_timers.h>
#include <sim_interrupts.h>
#include <sim_io.h>
#include <sim_regbit.h>

enum { EV_SLA_W = 1, EV_SLA_R, EV_DATA, EV_RD_ACK, EV_RD_NACK, EV_STOP };

static avr_twi_t *find_twi(avr_t *avr)
{
    for (avr_io_t *io = avr->io_port; io; io = io->next)
        if (io->kind && strcmp(io->kind, "twi") == 0)
            return (avr_twi_t *)io;
    return NULL;
}

static bool slave_listening(const fil_twi_bridge_t *b, uint8_t addr7)
{
    avr_t *s = b->slave;
    return avr_regbit_get(s, b->stwi->twen) && avr_regbit_get(s, b->stwi->twea) &&
           (s->data[b->stwi->r_twar] >> 1) == addr7 && addr7 != 0;
}

static avr_cycle_count_t deliver(avr_t *avr, avr_cycle_count_t when, void *param);

static void arm(fil_twi_bridge_t *b)
{
    if (!b->timer_armed && !b->slave_busy && b->q_head != b->q_tail) {
        b->timer_armed = true;
        avr_cycle_timer_register(b->slave, FIL_TWI_SLAVE_EVENT_CYCLES, deliver, b);
    }
}

static void push(fil_twi_bridge_t *b, uint8_t type, uint8_t data)
{
    uint8_t next = (uint8_t)((b->q_head + 1u) % FIL_TWI_QUEUE);
    if (next == b->q_tail)
        return; /* cannot happen with one 16-byte transaction per 10 ms */
    b->q_type[b->q_head] = type;
    b->q_data[b->q_head] = data;
    b->q_head = next;
    arm(b);
}

/* Slave-core timer: present the next bus event to the slave firmware. */
static avr_cycle_count_t deliver(avr_t *avr, avr_cycle_count_t when, void *param)
{
    (void)when;
    fil_twi_bridge_t *b = param;
    b->timer_armed = false;
    if (b->q_head == b->q_tail || b->slave_busy)
        return 0;
    uint8_t type = b->q_type[b->q_tail], data = b->q_data[b->q_tail];
    b->q_tail = (uint8_t)((b->q_tail + 1u) % FIL_TWI_QUEUE);
    if (!avr_regbit_get(avr, b->stwi->twen)) {
        fil_twi_bridge_flush(b); /* slave disabled (reset): the bus is dead */
        return 0;
    }
    uint8_t status = 0;
    b->expect_byte = false;
    switch (type) {
    case EV_SLA_W:
        status = 0x60;
        b->slave_open = true;
        break;
    case EV_DATA:
        avr->data[b->stwi->r_twdr] = data;
        status = 0x80;
        break;
    case EV_SLA_R:
        status = 0xA8;
        b->slave_open = true;
        b->expect_byte = true;
        break;
    case EV_RD_ACK:
        status = 0xB8;
        b->expect_byte = true;
        break;
    case EV_RD_NACK:
        status = 0xC0;
        break;
    default:
        status = 0xA0;
        b->slave_open = false;
        b->transactions++;
        break;
    }
    avr_regbit_setto_raw(avr, b->stwi->twsr, status);
    b->slave_busy = true;
    b->events++;
    avr_raise_interrupt(avr, &b->stwi->twi);
    return 0;
}

/* Slave firmware wrote TWCR after an event (its TWI module emits a message). */
static void on_slave_output(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    fil_twi_bridge_t *b = param;
    if (!b->slave_busy)
        return;
    b->slave_busy = false;
    if (b->expect_byte) {
        b->expect_byte = false;
        uint8_t byte = b->slave->data[b->stwi->r_twdr];
        if (b->master_stalled) {
            b->master->data[b->mtwi->r_twdr] = byte; /* lands before the master's status timer */
            b->master_stalled = false;
        } else {
            b->cache[b->c_head] = byte;
            b->c_head = (uint8_t)((b->c_head + 1u) % FIL_TWI_QUEUE);
        }
    }
    arm(b);
}

static void ack_master(fil_twi_bridge_t *b, uint8_t addr)
{
    avr_raise_irq(b->m_in, avr_twi_irq_msg(TWI_COND_ACK, addr, 1));
}

/* Master core's TWI module output: answer synchronously, queue the slave events. */
static void on_master_output(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    fil_twi_bridge_t *b = param;
    avr_twi_msg_irq_t m;
    m.u.v = value;
    uint8_t msg = m.u.twi.msg, addr = m.u.twi.addr, data = m.u.twi.data;
    if (msg & TWI_COND_START) {
        b->master_active = false;
        if (slave_listening(b, (uint8_t)(addr >> 1))) {
            if (b->slave_open)
                push(b, EV_STOP, 0); /* repeated start: the slave sees 0xA0 first */
            b->c_head = b->c_tail = 0;
            push(b, (addr & 1u) ? EV_SLA_R : EV_SLA_W, 0);
            b->master_active = true;
            ack_master(b, addr);
        } else {
            b->nacks++;
        }
        return;
    }
    if (!b->master_active)
        return;
    if (msg & TWI_COND_WRITE) {
        push(b, EV_DATA, data);
        ack_master(b, addr);
    } else if (msg & TWI_COND_READ) {
        if (b->c_head != b->c_tail) {
            uint8_t byte = b->cache[b->c_tail];
            b->c_tail = (uint8_t)((b->c_tail + 1u) % FIL_TWI_QUEUE);
            avr_raise_irq(b->m_in, avr_twi_irq_msg(TWI_COND_READ, addr, byte));
        } else {
            b->master_stalled = true;
            b->stall_slave_cycle = b->slave->cycle;
            b->stalls++;
        }
        push(b, (msg & TWI_COND_ACK) ? EV_RD_ACK : EV_RD_NACK, 0);
    } else if (msg & TWI_COND_STOP) {
        push(b, EV_STOP, 0);
        b->master_active = false;
    }
}

int fil_twi_bridge_init(fil_twi_bridge_t *b, avr_t *master, avr_t *slave, char *err, size_t err_len)
{
    memset(b, 0, sizeof *b);
    b->master = master;
    b->slave = slave;
    b->mtwi = find_twi(master);
    b->stwi = find_twi(slave);
    b->m_in = avr_io_getirq(master, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT); /* P7: 0, not '0' */
    avr_irq_t *m_out = avr_io_getirq(master, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT);
    avr_irq_t *s_out = avr_io_getirq(slave, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT);
    if (!b->mtwi || !b->stwi || !b->m_in || !m_out || !s_out) {
        snprintf(err, (size_t)err_len, "twi bridge: TWI module or IRQ not found");
        return -1;
    }
    avr_irq_register_notify(m_out, on_master_output, b);
    avr_irq_register_notify(s_out, on_slave_output, b);
    return 0;
}

void fil_twi_bridge_flush(fil_twi_bridge_t *b)
{
    b->q_head = b->q_tail = 0;
    b->c_head = b->c_tail = 0;
    b->slave_busy = b->expect_byte = b->slave_open = b->master_active = false;
    if (b->master_stalled) {
        b->master->data[b->mtwi->r_twdr] = 0xFF; /* released bus reads all ones */
        b->master_stalled = false;
    }
}

void fil_twi_bridge_slave_reset(fil_twi_bridge_t *b)
{
    fil_twi_bridge_flush(b);
    b->timer_armed = false; /* simavr's reset of the slave core cancelled the delivery timer */
}

bool fil_twi_bridge_master_stalled(fil_twi_bridge_t *b)
{
    if (b->master_stalled &&
        b->slave->cycle - b->stall_slave_cycle > FIL_TWI_STALL_TIMEOUT_CYCLES) {
        b->timeouts++;
        fil_twi_bridge_flush(b);
    }
    return b->master_stalled;
}

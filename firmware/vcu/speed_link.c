/* VCU firmware: I2C master side of the speed-board link (one 16-byte block read per 10 ms tick). */
#include "firmware/vcu/app.h"
#include "boards/hal_i2c.h"

void speed_link_init(speed_link_t *l)
{
    /* once, at boot, on static storage the start-up code zeroed: no report, no configuration in
     * flight, no failures or errors yet without a store each; the configuration is to be sent */
    l->config_pending = true;
    hal_i2c_master_init(100000u);
}

static void link_failed(vcu_app_t *a)
{
    speed_link_t *l = &a->link;
    l->errors++;
    if (l->fails < 255u)
        l->fails++;
    if (l->fails >= FW_SPEED_LINK_MAX_FAILS)
        a->faults |= MSG_FAULT_SPEED_LINK;
}

void speed_link_collect(vcu_app_t *a)
{
    speed_link_t *l = &a->link;
    hal_i2c_status_t st = hal_i2c_master_status();
    if (st == HAL_I2C_IDLE)
        return; /* nothing started yet */
    if (st == HAL_I2C_BUSY) {
        hal_i2c_master_abort();
        link_failed(a);
        return;
    }
    if (l->config_in_flight) {
        l->config_in_flight = false;
        if (st != HAL_I2C_DONE) {
            l->config_pending = true;
            link_failed(a);
        }
        return;
    }
    i2c_speed_report_t r;
    if (st != HAL_I2C_DONE || !i2c_speed_decode_block(l->block, &r)) {
        link_failed(a); /* no answer or a bad CRC */
        return;
    }
    /* The two boards' 10 ms ticks are not synchronised: the same block can be read twice.
     * Three reads (30 ms) without a new sequence number = the speed board stopped updating. */
    if (l->have_report && r.seq == l->report.seq) {
        if (++l->stale >= 3) {
            l->stale = 0;
            link_failed(a);
        }
        return;
    }
    l->stale = 0;
    l->report = r;
    l->have_report = true;
    l->fails = 0;
    if ((r.status & I2C_STATUS_CFG_DEFAULT) &&
        !(a->settings.value[SET_MOTOR_EPR] == 1 && a->settings.value[SET_ENGINE_EPR] == 1 &&
          a->settings.value[SET_GEN_EPR] == 1))
        l->config_pending = true; /* the speed board restarted: send the configuration again */
}

void speed_link_start(vcu_app_t *a)
{
    speed_link_t *l = &a->link;
    if (l->config_pending) {
        l->tx[0] = I2C_REG_CFG_MOTOR_EPR;
        l->tx[1] = (uint8_t)a->settings.value[SET_MOTOR_EPR];
        l->tx[2] = (uint8_t)a->settings.value[SET_ENGINE_EPR];
        l->tx[3] = (uint8_t)a->settings.value[SET_GEN_EPR];
        l->tx[4] = 50; /* 500 ms to zero */
        if (hal_i2c_master_start(I2C_SPEED_ADDR, l->tx, 5, 0, 0)) {
            l->config_pending = false;
            l->config_in_flight = true;
        }
        return;
    }
    /* the block's first register from tx[0] (the transfer before is over: collected or
     * aborted), not from a constant of its own in RAM: the image then has no .data at all */
    l->tx[0] = I2C_REG_WHO_AM_I;
    hal_i2c_master_start(I2C_SPEED_ADDR, l->tx, 1, l->block, I2C_BLOCK_LEN);
}

/* Speed-board firmware: motor, engine and generator speeds from Hall edges, served as I2C slave
 * 0x10. */
#include <stdbool.h>
#include <stdint.h>

#include "boards/uno/board.h"
#include "boards/hal_gpio.h"
#include "boards/hal_hall.h"
#include "boards/hal_i2c.h"
#include "boards/hal_irq.h"
#include "boards/hal_time.h"
#include "boards/hal_wdt.h"
#include "common/hev/hall_speed.h"
#include "common/link/i2c_regmap.h"

#define MASTER_LOST_TICKS 50u /* 500 ms without a completed I2C transaction */

/* Shared with the TWI ISR through the callbacks below (all integer work). */
static i2c_regmap_t regmap;

static void on_start(void *ctx)
{
    i2c_regmap_on_start((i2c_regmap_t *)ctx);
}
static void on_write(void *ctx, uint8_t b)
{
    i2c_regmap_on_write((i2c_regmap_t *)ctx, b);
}
static uint8_t on_read(void *ctx)
{
    return i2c_regmap_on_read((i2c_regmap_t *)ctx);
}
static void on_stop(void *ctx)
{
    (void)ctx;
}
static const hal_i2c_slave_ops_t slave_ops = {on_start, on_write, on_read, on_stop, &regmap};

typedef struct {
    hall_speed_state_t hall[HAL_HALL_CHANNELS];
    hall_speed_params_t params[HAL_HALL_CHANNELS];
    i2c_speed_report_t report;
    uint16_t last_transactions;
    uint8_t idle_ticks;
    uint8_t led_div;
} speed_app_t;

static uint16_t rpm_u16(float rpm)
{
    if (rpm > 65535.0f)
        return 65535u;
    return (uint16_t)(rpm + 0.5f);
}

/* One 10 ms update: Hall snapshots -> speeds -> register map. Measured in simavr (test point
 * D12, `hevlab hev fil`): at most 7,188 cycles (0.45 ms) with three channels turning
 * (docs/firmware.md). */
static void speed_update(speed_app_t *a)
{
    uint8_t cfg[4];
    hal_irq_disable();
    cfg[0] = regmap.live[I2C_REG_CFG_MOTOR_EPR];
    cfg[1] = regmap.live[I2C_REG_CFG_ENGINE_EPR];
    cfg[2] = regmap.live[I2C_REG_CFG_GEN_EPR];
    cfg[3] = regmap.live[I2C_REG_CFG_TIMEOUT_10MS];
    hal_irq_enable();
    float rpm[HAL_HALL_CHANNELS];
    bool defaults = true;
    for (uint8_t ch = 0; ch < HAL_HALL_CHANNELS; ch++) {
        a->params[ch].edges_per_rev = cfg[ch];
        a->params[ch].timeout_ticks = (uint32_t)cfg[3] * (HAL_TIMER_HZ / 100u);
        if (cfg[ch] != 1)
            defaults = false;
        uint16_t count;
        uint32_t last, now;
        hal_hall_snapshot(ch, &count, &last, &now);
        rpm[ch] = hall_speed_update(&a->hall[ch], &a->params[ch], count, last, now);
    }
    uint16_t tr = hal_i2c_slave_transactions();
    if (tr != a->last_transactions) {
        a->last_transactions = tr;
        a->idle_ticks = 0;
    } else if (a->idle_ticks < 255u) {
        a->idle_ticks++;
    }
    i2c_speed_report_t *r = &a->report;
    r->seq++;
    r->motor_rpm = rpm_u16(rpm[0]);
    r->engine_rpm = rpm_u16(rpm[1]);
    r->generator_rpm = rpm_u16(rpm[2]);
    r->status = I2C_STATUS_RUNNING;
    if (hal_reset_cause() & HAL_RESET_WATCHDOG)
        r->status |= I2C_STATUS_WDT_RESET;
    if (a->idle_ticks >= MASTER_LOST_TICKS)
        r->status |= I2C_STATUS_MASTER_LOST;
    if (defaults)
        r->status |= I2C_STATUS_CFG_DEFAULT;
    r->errors = hal_i2c_slave_errors();
    r->reset_cause = hal_reset_cause();
    r->age_ms = (uint8_t)(hal_tick_phase_counts() / (uint16_t)(HAL_TIMER_HZ / 1000u));
    hal_irq_disable();
    i2c_regmap_set_report(&regmap, r);
    hal_irq_enable();
}

/* LED: 1 Hz blink when healthy, 5 Hz when the master is lost or after a watchdog reset. */
static void led_update(speed_app_t *a)
{
    bool fault = (a->report.status & (I2C_STATUS_MASTER_LOST | I2C_STATUS_WDT_RESET)) != 0;
    uint8_t half_period = fault ? 10u : 50u;
    if (++a->led_div >= half_period) {
        a->led_div = 0;
        hal_out_toggle(HAL_OUT_LED);
    }
}

int main(void)
{
    static speed_app_t app;
    hal_gpio_init();
    hal_time_init(HAL_TIME_FREE_RUNNING);
    hal_hall_init();
    for (uint8_t ch = 0; ch < HAL_HALL_CHANNELS; ch++) {
        hall_speed_init(&app.hall[ch]);
        app.params[ch].tick_hz = HAL_TIMER_HZ;
    }
    i2c_regmap_init(&regmap);
    hal_i2c_slave_init(I2C_SPEED_ADDR, &slave_ops);
    hal_irq_enable();
    hal_wdt_start();
    for (;;) {
        if (hal_tick_take(0)) {
            BOARD_TEST_POINT_SET(true);
            speed_update(&app);
            BOARD_TEST_POINT_SET(false);
            led_update(&app);
            hal_wdt_kick();
        }
        hal_idle();
    }
}

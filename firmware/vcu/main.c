/* VCU firmware: 100 Hz vehicle control unit (stand-alone) or I/O board (PC strategy), I2C master,
 * USB serial. */
#include <stddef.h>
#include <string.h>

#include "firmware/vcu/app.h"
#include "common/base/crc.h"
#include "boards/uno/board.h"
#include "firmware/vcu/cycle_nv.h"
#include "boards/hal_adc.h"
#include "boards/hal_flash.h"
#include "boards/hal_gpio.h"
#include "boards/hal_irq.h"
#include "boards/hal_nv.h"
#include "boards/hal_pwm.h"
#include "boards/hal_time.h"
#include "boards/hal_uart.h"
#include "boards/hal_wdt.h"
#include "common/hev/settings_vcu.h"

static vcu_app_t app;
uint8_t fw_reset_cause;
/* The last step's record (common/link/msg_trace.h): the FIL harness reads it from SRAM for the
 * cross-target conformance check. 67 bytes of RAM, about 300 cycles after the step. */
uint8_t fw_trace[MSG_TRACE_BYTES];

core_err_t app_apply_settings(vcu_app_t *a)
{
    /* the compiled defaults from flash (firmware/tools/vcu_coef_image.c), the settings over them in
     * integers; on an error the caller restores the previous settings and applies them again */
    uint8_t old_config = a->coef.config;
    bool first = !a->coef.ref_table; /* set below on every call, NULL before the first */
    hal_flash_copy(&a->coef, &fw_vcu_coef_image, sizeof a->coef);
    core_err_t err = settings_apply_vcu_coef(&a->settings, &a->coef);
    a->coef.cycle = 0; /* the reference is the integer table */
    a->coef.ref_table = &a->ref_table;
    if (err != CORE_OK)
        return err;
    a->mode = (uint8_t)a->settings.value[SET_MODE];
    if (first || a->coef.config != old_config ||
        a->settings.value[SET_SOC_INIT_PERMILLE] != a->soc_init_permille) {
        int32_t permille = a->settings.value[SET_SOC_INIT_PERMILLE]; /* validated: -1..1000 */
        a->soc_init_permille = (int16_t)permille;
        /* the 32-bit value x 1000 (the same product; the image's other products by a constant
         * take libgcc's __muluhisi3 too, the int16 one took __usmulhisi3 for this one) */
        return vcu_init(&a->vcu, &a->coef, permille * 1000, a->in.pack_voltage_mv);
    }
    return CORE_OK;
}

FW_ASSERT(nv_layout, SETTINGS_IMAGE_BYTES <= FW_NV_CYCLE_ADDR &&
                         FW_NV_CYCLE_ADDR + FW_NV_CYCLE_BYTES <= FW_NV_BYTES);

bool app_load_cycle(vcu_app_t *a)
{
    a->cycle_ok =
        cycle_nv_table(&a->ref_table, &a->cycle_cursor, VCU_SCALED_UDDS_MAX_MMPS) == CORE_OK;
    vcu_reference_changed(&a->vcu); /* the cached segments were the old cycle's */
    return a->cycle_ok;
}

/* The watchdog (120 ms) kicked between pieces of FW_NV_WRITE_PIECE bytes: 16 x 3.4 ms = 54 ms
 * when every byte changes (the whole settings image, 70 B, took 238 ms in one write: the first
 * PARAM_SAVE of a board would have been cut by a watchdog reset) */
#define FW_NV_WRITE_PIECE 16u
void app_nv_write(uint16_t addr, const uint8_t *buf, uint8_t n)
{
    /* the last piece is followed by at most the cycle image's check (6 ms) and the next tick's
     * kick (10 ms) */
    do {
        uint8_t k = n < FW_NV_WRITE_PIECE ? n : FW_NV_WRITE_PIECE;
        hal_wdt_kick();
        hal_nv_write(addr, buf, k);
        addr += k;
        buf += k;
        n = (uint8_t)(n - k);
    } while (n);
}

void app_save_settings(vcu_app_t *a)
{
    uint8_t img[SETTINGS_IMAGE_BYTES];
    settings_encode(&a->settings, img, sizeof img);
    app_nv_write(FW_NV_SETTINGS_ADDR, img, sizeof img); /* idle only: up to 240 ms */
}

/* The gear-lock jumpers must match the configuration (SPEC 4.2). */
static bool jumpers_match(uint8_t config)
{
#if BOARD_HAS_GEAR_JUMPERS
    /* bit0 coupled, 1 ring, 2 sun; in flash (in RAM it was the image's .data with its copy loop) */
    static const uint8_t expect[MSG_CONFIG_COUNT] HAL_FLASH_CONST = {0x0, 0x2, 0x5, 0x1};
    uint8_t got = (uint8_t)((hal_in_get(HAL_IN_RING_COUPLED) ? 1u : 0u) |
                            (hal_in_get(HAL_IN_RING_LOCKED) ? 2u : 0u) |
                            (hal_in_get(HAL_IN_SUN_LOCKED) ? 4u : 0u));
    return got == hal_flash_read_u8(&expect[config]);
#else
    (void)config;
    return true;
#endif
}

bool app_start(vcu_app_t *a, int8_t *status)
{
    if (a->run_state == MSG_RUN_RUNNING) {
        *status = MSG_ACK_BAD_STATE;
        return false;
    }
    if (!jumpers_match((uint8_t)a->settings.value[SET_CONFIG]))
        a->faults |= MSG_FAULT_CONFIG;
    if (a->mode == MSG_MODE_CYCLE && !a->cycle_ok)
        a->faults |= MSG_FAULT_NO_CYCLE;
    if (a->faults & (MSG_FAULT_CONFIG | MSG_FAULT_SPEED_LINK | MSG_FAULT_NO_CYCLE)) {
        *status = MSG_ACK_FAULT;
        return false;
    }
    /* the VCU's drive-cycle clock restarts by itself (it is held at 0 while stopped); SOC and
     * calibration carry on; last_rx_ms is now_ms already (handle() stamps it for every command,
     * and now_ms changes in control_tick() only) */
    app_stamp(a, &a->last_io_ms);
    memset(&a->io, 0, sizeof a->io); /* no I/O set-point yet: 0 rpm, idle, off */
    a->run_state = MSG_RUN_RUNNING;
    *status = MSG_ACK_OK;
    return true;
}

__attribute__((noinline)) void app_stamp(vcu_app_t *a, uint32_t *t)
{
    *t = a->now_ms;
}

void app_stop(vcu_app_t *a)
{
    a->run_state = MSG_RUN_IDLE;
    a->faults = 0; /* STOP acknowledges every latched fault; active ones latch again */
}

__attribute__((noinline)) static void fault_stop(vcu_app_t *a, uint16_t fault)
{
    a->faults |= fault;
    if (a->run_state == MSG_RUN_RUNNING)
        a->run_state = MSG_RUN_FAULT;
}

FW_ASSERT(in_speeds, offsetof(vcu_inputs_t, engine_speed_rpm) ==
                             offsetof(vcu_inputs_t, motor_speed_rpm) + 2u &&
                         offsetof(vcu_inputs_t, generator_speed_rpm) ==
                             offsetof(vcu_inputs_t, motor_speed_rpm) + 4u);
FW_ASSERT(report_speeds, offsetof(i2c_speed_report_t, engine_rpm) ==
                                 offsetof(i2c_speed_report_t, motor_rpm) + 2u &&
                             offsetof(i2c_speed_report_t, generator_rpm) ==
                                 offsetof(i2c_speed_report_t, motor_rpm) + 4u);

/* The dead-man checks: more than the setting's time since *since_ms (wrap-safe); one copy of the
 * 32-bit arithmetic for both (the run's and I/O mode's set-points). */
__attribute__((noinline)) static bool expired(const vcu_app_t *a, const uint32_t *since_ms,
                                              uint8_t limit_id)
{
    return (uint32_t)(a->now_ms - *since_ms) > (uint32_t)a->settings.value[limit_id];
}

static void read_sensors(vcu_app_t *a)
{
    int32_t pack_pin_mv = hal_adc_take_mv(BOARD_ADC_PACK_VOLTAGE);
    int32_t cur_pin_mv = hal_adc_take_mv(BOARD_ADC_PACK_CURRENT);
    uint16_t dial_mv = hal_adc_take_mv(BOARD_ADC_DIAL);
    a->in.pack_voltage_mv = pack_pin_mv * BOARD_PACK_DIVIDER_NUM / BOARD_PACK_DIVIDER_DEN;
    a->in.pack_current_ma = (cur_pin_mv - BOARD_CURRENT_ZERO_MV) * 1000 / BOARD_CURRENT_UV_PER_MA;
    uint32_t dial;
    if (a->mode == MSG_MODE_DRIVER && a->pc_driver) /* the PC's speed as a share of the full dial */
        dial = (uint32_t)a->driver_speed_mmps * 1000u / (uint32_t)a->coef.dial_max_speed_mmps;
    else
        dial = (uint32_t)dial_mv * 1000u / HAL_ADC_VREF_MV;
    a->in.dial_permille = (uint16_t)(dial < 1000u ? dial : 1000u);
    /* motor, engine, generator rpm: the same three u16 in a row on both sides */
    memcpy(&a->in.motor_speed_rpm, &a->link.report.motor_rpm, 3 * sizeof(uint16_t));
    /* in.ref_speed_mmps stays 0 (static storage, never written): the reference is the table */
}

FW_ASSERT(io_out_bits, MSG_IO_STARTER == MSG_OUT_STARTER && MSG_IO_RUN == MSG_OUT_IGNITION &&
                           MSG_IO_DRIVE << 1 == MSG_OUT_DRIVE_ENABLE);

/* Actuators: motor drive speed command and throttle as servo pulses (1-2 ms), converter PWM,
 * starter and ignition. Safe state: 0 rpm, throttle idle, converter off, starter off, ignition off.
 */
static void apply_outputs(vcu_app_t *a, bool safe)
{
    uint8_t flags = 0;
    uint16_t motor = 0, throttle = 0, duty = 0;
    if (safe) {
        /* the safe state: 0 rpm, throttle idle, converter off, every output off */
    } else if (a->mode == MSG_MODE_IO) {
        motor = a->io.motor_speed_cmd_rpm;
        throttle = a->io.throttle_permille;
        duty = a->io.gen_duty_permille;
        /* starter and ignition are the same bits on both sides, drive one bit higher */
        flags = (uint8_t)((a->io.flags & (MSG_IO_STARTER | MSG_IO_RUN)) |
                          ((a->io.flags & MSG_IO_DRIVE) << 1));
    } else {
        motor = a->out.motor_speed_cmd_rpm > BOARD_MOTOR_CMD_MAX_RPM ? BOARD_MOTOR_CMD_MAX_RPM
                                                                     : a->out.motor_speed_cmd_rpm;
        throttle = a->out.throttle_permille;
        duty = a->out.generator_duty_permille;
        if (a->out.starter_on)
            flags |= MSG_OUT_STARTER;
        if (a->out.engine_ignition)
            flags |= MSG_OUT_IGNITION;
        if (a->out.motor_enable)
            flags |= MSG_OUT_DRIVE_ENABLE;
        if (a->out.engine_state == VCU_ENGINE_RUNNING)
            flags |= MSG_OUT_ENGINE_ON;
    }
    a->motor_cmd_rpm = motor;
    a->throttle_permille = throttle;
    a->gen_duty_permille = duty;
    a->outputs = flags;
    /* 0..18,000 rpm -> 1000..2000 us: 18 rpm per us (rounded); throttle 1 us per permille */
    hal_servo_set_us(
        BOARD_SERVO_MOTOR,
        (uint16_t)(BOARD_MOTOR_CMD_ZERO_US + (a->motor_cmd_rpm + BOARD_MOTOR_CMD_RPM_PER_US / 2u) /
                                                 BOARD_MOTOR_CMD_RPM_PER_US));
    hal_servo_set_us(
        BOARD_SERVO_THROTTLE,
        (uint16_t)(BOARD_THROTTLE_IDLE_US + a->throttle_permille * BOARD_THROTTLE_US_PER_PERMILLE));
    hal_fast_pwm_set_permille(a->gen_duty_permille);
    hal_out_set(HAL_OUT_STARTER, (flags & MSG_OUT_STARTER) != 0);
    hal_out_set(HAL_OUT_IGNITION, (flags & MSG_OUT_IGNITION) != 0);
    hal_out_set(HAL_OUT_DRIVE_ENABLE, (flags & MSG_OUT_DRIVE_ENABLE) != 0);
}

/* LED: slow blink idle, steady on running, fast blink on a fault. */
static void led_update(vcu_app_t *a)
{
    uint8_t phase = (uint8_t)(a->steps % 100u);
    bool on;
    if (a->faults) { /* on in the first half of every 200 ms: phase % 20 < 10, by subtraction
                      * (the image's only 8-bit division otherwise: libgcc's __udivmodqi4) */
        uint8_t p = phase;
        while (p >= 20u)
            p = (uint8_t)(p - 20u);
        on = p < 10u;
    } else if (a->run_state == MSG_RUN_RUNNING)
        on = true;
    else
        on = phase < 50u;
    hal_out_set(HAL_OUT_LED, on);
}

/* The coulomb counter kept across a watchdog reset: .noinit is not cleared at boot, and what a
 * power-on leaves there fails the magic or the CRC. Saved after every step (17 bytes). The offset
 * is kept whole: the calibration can take up to the sensor's full scale (-37.9 A at 0 V on A1, a
 * sensor not connected), which an int16 clamped and the counter then drifted after the reset. */
typedef struct {
    uint16_t magic;
    int32_t soc_ppm;
    int32_t rem_nc;
    int32_t offset_ma;
    uint8_t flags;
    uint16_t crc; /* CRC-16 of the bytes before it */
} fw_soc_keep_t;

FW_ASSERT(keep_pair,
          offsetof(fw_soc_keep_t, rem_nc) == offsetof(fw_soc_keep_t, soc_ppm) + 4u &&
              offsetof(soc_counter_state_t, rem_nc) == offsetof(soc_counter_state_t, soc_ppm) + 4u);

#define FW_SOC_KEEP_MAGIC 0x50C5u
static fw_soc_keep_t soc_keep __attribute__((section(".noinit")));

static void soc_keep_save(const soc_counter_state_t *s)
{
    soc_keep.magic = FW_SOC_KEEP_MAGIC;
    memcpy(&soc_keep.soc_ppm, &s->soc_ppm, 2 * sizeof(int32_t)); /* soc_ppm, rem_nc */
    soc_keep.offset_ma = s->offset_ma;
    soc_keep.flags = s->flags;
    soc_keep.crc = crc16((const uint8_t *)&soc_keep, offsetof(fw_soc_keep_t, crc));
}

/* After a watchdog reset: the counter as it was (SOC, remainder, sensor offset, calibrated). */
static bool soc_keep_restore(soc_counter_state_t *s)
{
    if (soc_keep.magic != FW_SOC_KEEP_MAGIC ||
        soc_keep.crc != crc16((const uint8_t *)&soc_keep, offsetof(fw_soc_keep_t, crc)) ||
        soc_keep.soc_ppm < 0 || soc_keep.soc_ppm > SOC_PPM_FULL)
        return false; /* any remainder is one the counter can hold (int32: carried on overflow) */
    memcpy(&s->soc_ppm, &soc_keep.soc_ppm, 2 * sizeof(int32_t)); /* soc_ppm, rem_nc */
    s->offset_ma = soc_keep.offset_ma;
    s->flags = soc_keep.flags;
    soc_counter_normalize(s);
    return true;
}

/* The 10 ms tick: sensors, safety, control step, actuators, next I2C read, telemetry. The
 * control step's cycles (test point D12, cycle-exact in simavr) are in docs/firmware.md and in
 * telemetry. */
__attribute__((noinline)) static void control_tick(vcu_app_t *a, uint8_t missed)
{
    a->now_ms = hal_time_ms();
    speed_link_collect(a);
    read_sensors(a);
    if (a->soc_ocv_pending) {
        vcu_init(&a->vcu, &a->coef, -1, a->in.pack_voltage_mv);
        a->soc_ocv_pending = false;
    }
    if (missed && a->run_state == MSG_RUN_RUNNING)
        a->faults |= MSG_FAULT_OVERRUN;
    bool running = a->run_state == MSG_RUN_RUNNING;
    if (running && expired(a, &a->last_rx_ms, SET_DEADMAN_MS))
        fault_stop(a, MSG_FAULT_DEADMAN);
    if (a->faults & MSG_FAULT_SPEED_LINK)
        fault_stop(a, MSG_FAULT_SPEED_LINK);
    running = a->run_state == MSG_RUN_RUNNING;
    bool safe = !running;
    if (a->mode == MSG_MODE_IO) {
        if (running && expired(a, &a->last_io_ms, SET_IO_DEADMAN_MS)) {
            fault_stop(a, MSG_FAULT_DEADMAN);
            safe = true;
        }
        a->in.run = false;
        a->out.ref_speed_mmps = 0;
    } else {
        a->in.run = running;
        uint16_t t0 = hal_tick_phase_counts();
        BOARD_TEST_POINT_SET(true);
        vcu_step(&a->vcu, &a->coef, &a->in, HAL_TICK_PERIOD_US, &a->out);
        BOARD_TEST_POINT_SET(false);
        uint16_t t1 = hal_tick_phase_counts();
        a->step_cycles = (uint16_t)((t1 - t0) * (uint16_t)(BOARD_F_CPU_HZ / HAL_TIMER_HZ));
        if (a->step_cycles > a->step_cycles_max)
            a->step_cycles_max = a->step_cycles;
        if (running && a->mode == MSG_MODE_CYCLE &&
            a->vcu.time_ms >= (a->ref_table.count - 1u) * 1000u) /* the cycle's end (1 Hz) */
            a->run_state = MSG_RUN_DONE;
    }
    apply_outputs(a, safe);
    soc_keep_save(&a->vcu.soc);
    a->steps++;
    msg_trace_pack(fw_trace, a->steps, HAL_TICK_PERIOD_US, &a->in, &a->out);
    speed_link_start(a);
    uint16_t period = (uint16_t)a->settings.value[SET_TELEM_PERIOD_MS];
    if (period > 0 && ++a->telem_div >= period / 10u) {
        a->telem_div = 0;
        comms_send_telemetry(a);
    }
    led_update(a);
}

/* Boot: outputs safe, peripherals, settings from the EEPROM, the VCU, the coulomb counter kept
 * over a watchdog reset, interrupts and watchdog on, INFO. Out of line, so its frame (the 70 B
 * settings image) is gone before the main loop, where the peak stack is (the control step). */
__attribute__((noinline)) static void app_boot(vcu_app_t *a)
{
    fw_reset_cause = hal_reset_cause();
    hal_gpio_init();
    hal_out_set(HAL_OUT_IGNITION, false); /* engine kill and starter off before anything else */
    hal_out_set(HAL_OUT_STARTER, false);
    hal_out_set(HAL_OUT_DRIVE_ENABLE, false);
    hal_time_init(HAL_TIME_SERVO_FRAME);
    hal_servo_set_us(BOARD_SERVO_THROTTLE, BOARD_THROTTLE_IDLE_US);
    hal_servo_set_us(BOARD_SERVO_MOTOR, BOARD_MOTOR_CMD_ZERO_US);
    hal_fast_pwm_init();
    hal_adc_init((1u << BOARD_ADC_PACK_VOLTAGE) | (1u << BOARD_ADC_PACK_CURRENT) |
                 (1u << BOARD_ADC_DIAL));
    hal_uart_init(HAL_UART_BAUD);
    /* a->rx needs no frame_decoder_init() (a memset to 0): static storage, zero from the start-up
     * code on every reset, and nothing runs on it before this */
    speed_link_init(&a->link);

    uint8_t img[SETTINGS_IMAGE_BYTES];
    hal_nv_read(FW_NV_SETTINGS_ADDR, img, sizeof img);
    a->settings_status = settings_decode(&a->settings, img, sizeof img) == CORE_OK ? 0u : 1u;
    app_load_cycle(a);
    a->in.pack_voltage_mv = 7200;
    if (app_apply_settings(a) != CORE_OK) {
        settings_defaults(&a->settings);
        a->settings_status = 1;
        app_apply_settings(a);
    }
    /* the faults latched by fault_stop(): not running yet (run_state 0, MSG_RUN_IDLE, from
     * static storage), so it only ors them in, as a->faults |= would (a call, not the 16-bit
     * read, or and write inline) */
    if (a->settings_status)
        fault_stop(a, MSG_FAULT_SETTINGS);
    /* SOC_0 from the rested voltage: the first tick's measured pack voltage, not the placeholder
     * above (the calibration's mean refines it) */
    a->soc_ocv_pending = a->soc_init_permille < 0;
    if (fw_reset_cause & HAL_RESET_WATCHDOG) {
        fault_stop(a, MSG_FAULT_WATCHDOG);
        if (soc_keep_restore(&a->vcu.soc)) {
            a->vcu.soc_from_ocv = false; /* not re-taken from the rested voltage */
            a->soc_ocv_pending = false;
        }
    }
    a->run_state = MSG_RUN_IDLE; /* every restart comes up stopped, outputs safe */
    hal_irq_enable();
    hal_wdt_start();
    comms_send_info(a);
}

int main(void)
{
    vcu_app_t *a = &app;
    app_boot(a);
    for (;;) {
        uint8_t missed;
        if (hal_tick_take(&missed)) {
            control_tick(a, missed);
            if (!a->hang)
                hal_wdt_kick();
            /* the drive cycle's next sample decoded now, outside the step (once a second) */
            cycle_code_ahead(&a->cycle_cursor);
        }
        comms_poll(a);
        if (a->hang)
            for (;;) {
            } /* MSG_TEST_HANG: the watchdog must reset the board */
        hal_idle();
    }
}

/* VCU firmware: the application state shared by its modules (main loop only; no ISR touches it). */
#ifndef FW_VCU_APP_H
#define FW_VCU_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/frame.h"
#include "common/link/i2c_regmap.h"
#include "common/link/msg_serial.h"
#include "common/link/msg_trace.h"
#include "common/hev/settings.h"
#include "common/hev/vcu.h"
#include "common/vehicle/cycle_code.h"
#include "firmware/vcu/nv_layout.h"

/* C99's static assertion (file scope): a negative array size when cond is false */
#define FW_ASSERT(name, cond) typedef char fw_assert_##name[(cond) ? 1 : -1]

#define FW_VERSION 0x0100u
#define FW_ROLE_VCU 1u
#define FW_SPEED_LINK_MAX_FAILS 5u /* 50 ms without a good speed block => fault */

typedef struct {
    /* speed board link */
    uint8_t block[I2C_BLOCK_LEN];
    uint8_t tx[5];
    i2c_speed_report_t report;
    bool have_report;
    bool config_pending; /* next transaction writes the edges-per-revolution configuration */
    bool config_in_flight;
    uint8_t fails;   /* consecutive failed transactions */
    uint8_t stale;   /* consecutive reads with an unchanged sequence number */
    uint16_t errors; /* failed transactions since boot (wraps) */
} speed_link_t;

typedef struct {
    settings_t settings;
    uint8_t settings_status; /* 0 loaded, 1 defaults */
    vcu_coef_t coef;         /* compiled VCU: flash image + settings */
    vcu_state_t vcu;
    vcu_inputs_t in;
    vcu_outputs_t out;
    vcu_ref_table_t ref_table; /* the drive cycle in EEPROM: the step's reference */
    cycle_code_t cycle_cursor; /* its decoding cursor */
    bool cycle_ok;             /* the EEPROM holds a whole cycle image */
    frame_decoder_t rx;
    speed_link_t link;
    uint8_t tx_seq;
    uint8_t mode;      /* msg_mode_t */
    uint8_t run_state; /* msg_run_t */
    uint16_t faults;   /* MSG_FAULT_* latched */
    uint32_t now_ms;
    uint32_t last_rx_ms; /* last valid frame from the PC */
    uint32_t last_io_ms; /* last I/O set-point */
    msg_io_setpoint_t io;
    bool pc_driver; /* driver mode: speed from MSG_DRIVER_SPEED instead of the dial */
    uint16_t driver_speed_mmps;
    uint16_t telem_div;
    uint16_t unknown_ids;
    uint32_t steps;
    uint16_t step_cycles, step_cycles_max;
    /* applied set-points (what the actuators get) */
    uint16_t motor_cmd_rpm, throttle_permille, gen_duty_permille;
    uint8_t outputs;           /* MSG_OUT_* */
    bool hang;                 /* MSG_TEST_HANG received: stop kicking the watchdog */
    int16_t soc_init_permille; /* SOC_0 the VCU state was initialised with (-1..1000) */
    bool soc_ocv_pending; /* SOC_0 from the rested voltage: taken at the first tick (measured) */
} vcu_app_t;

/* build/avr/fw/gen/vcu_coef_image.c: vcu_defaults() compiled on the host at build time */
extern const vcu_coef_t fw_vcu_coef_image;

/* comms.c */
void comms_poll(vcu_app_t *a);
void comms_send_telemetry(vcu_app_t *a);
void comms_send_info(vcu_app_t *a);
/* speed_link.c */
void speed_link_init(speed_link_t *l); /* once at boot: *l zero (static storage) */
void speed_link_collect(vcu_app_t *a); /* result of the transaction started last tick */
void speed_link_start(vcu_app_t *a);
/* main.c */
core_err_t app_apply_settings(vcu_app_t *a);
bool app_start(vcu_app_t *a, int8_t *status); /* from handle(), last_rx_ms stamped already */
void app_stop(vcu_app_t *a);
/* *t = a->now_ms (the dead-man time stamps: one out-of-line copy for the three places) */
void app_stamp(vcu_app_t *a, uint32_t *t);
void app_save_settings(vcu_app_t *a);
/* hal_nv_write() in pieces with the watchdog kicked between them (idle only: 3.4 ms a byte). */
void app_nv_write(uint16_t addr, const uint8_t *buf, uint8_t n);
/* The cycle in EEPROM as the reference (a->cycle_ok: whole); the cached segments dropped. */
bool app_load_cycle(vcu_app_t *a);

#endif

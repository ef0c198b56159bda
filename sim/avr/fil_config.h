/* Firmware-in-the-loop run configuration and results, shared by the harness (fil_harness) and its
 * parts. */
#ifndef FIL_CONFIG_H
#define FIL_CONFIG_H

#include <signal.h>
#include <stdbool.h>
#include <stdint.h>

#include "sim/hev/hev_car.h"
#include "sim/hev/hev_record.h"
#include "common/hev/settings.h"
#include "common/hev/vcu.h"

typedef enum { FIL_MODE_CYCLE = 0, FIL_MODE_DRIVER = 1, FIL_MODE_IO = 2 } fil_mode_t;

typedef struct {
    const char *vcu_elf, *speed_elf;
    /* the drive cycle written into the VCU's EEPROM before the run (common/vehicle/cycle_image.h
     * bytes); NULL: the one in vcu.elf (the UDDS) */
    const uint8_t *cycle_image;
    size_t cycle_image_bytes;
    vcu_config_t config;
    fil_mode_t mode;
    double seconds;    /* run length after START (<= 0: the whole scaled cycle) */
    double rest_s;     /* boot and current-offset calibration before START (>= 1) */
    double soc0_frac;  /* plant and VCU initial SOC */
    bool vcu_soc0_ocv; /* the VCU finds SOC_0 from the rested pack voltage instead */
    settings_t
        settings; /* pre-programmed into the VCU's EEPROM (config, mode, soc0 set from the above) */
    hev_car_params_t car;
    bool pty;         /* expose the VCU serial port as a pseudo-terminal, paced to real time */
    bool conformance; /* replay every VCU step on the host and compare */
    /* scenarios (times in s after START; < 0 = never) */
    double heartbeat_stop_s; /* the PC stops talking: dead-man */
    double io_stop_s;        /* I/O mode: set-points stop (heartbeats continue) */
    double hang_at_s;        /* MSG_TEST_HANG: watchdog reset of the VCU */
    double restart_at_s;     /* STOP + START again (after a watchdog reset) */
    double speed_reset_at_s; /* the speed board resets (its reset line), or loses power for */
    double speed_off_s;      /* this long first (0: a reset only) */
    double garbage_at_s;     /* hostile serial input: random bytes, false syncs, bad CRCs */
    uint32_t garbage_bytes;
    const char *vcd_path; /* optional waveform file of the key pins */
    /* profiling (sim/avr/fil_profiler; hev fil --steps, --isr-timing, --profile, --profile-min) */
    const char *steps_path; /* one line per control step: step, cycles, interrupt cycles, engine
                               state, phase */
    bool isr_timing; /* worst-case cycles of each interrupt vector, both cores, printed to stderr */
    const char *profile_path;   /* AVR cycles per flash address inside the control step's window */
    int32_t profile_min_cycles; /* with profile_path: only the steps of this many cycles or more (<
                                   0: every step) */
    /* set (by a SIGINT/SIGTERM handler) to end the run: fil_run returns 0 after the instruction
     * in which it was seen, also before START (NULL: no such stop) */
    const volatile sig_atomic_t *stop;
} fil_config_t;

typedef struct {
    hev_run_summary_t run; /* the same summary as `hev sim` */
    /* serial link as the PC saw it */
    uint32_t frames, telemetry, acks, acks_error, infos, seq_gaps;
    uint32_t crc_errors, length_errors, bytes_dropped;
    uint16_t vcu_bad_frames; /* from the last telemetry: what the VCU dropped */
    uint16_t vcu_i2c_errors;
    uint16_t faults_seen; /* OR of telemetry fault flags */
    uint8_t last_run_state;
    uint32_t garbage_sent;
    /* safety scenarios */
    double deadman_fault_s; /* time (after START) the VCU reported the dead-man fault, -1 none */
    double motor_zero_s;    /* first time after the scenario the motor command was 0 */
    uint32_t vcu_resets, watchdog_resets; /* MSG_INFO frames after boot / with the watchdog cause */
    uint32_t speed_resets;                /* resets of the speed core (speed_reset_at_s) */
    double speed_link_fault_s; /* first telemetry with the speed-link fault (s after START; -1) */
    uint16_t i2c_errors_at_restart; /* the VCU's I2C error count at the first telemetry after the
                                       restart */
    double watchdog_info_s;
    uint8_t run_state_after_reset;
    int32_t soc_before_reset_ppm; /* telemetry SOC: the last frame before a watchdog reset ... */
    int32_t soc_after_reset_ppm;  /* ... and the first after it (-1: none) */
    /* timing */
    uint32_t steps;
    uint32_t step_cycles_min,
        step_cycles_max; /* vcu_step() alone: interrupts taken inside excluded */
    double step_cycles_mean;
    uint32_t step_isr_cycles_max;    /* most interrupt cycles inside one step's window */
    uint32_t step_window_cycles_max; /* the step's window with its interrupts (test point high) */
    uint32_t speed_cycles_max;       /* speed board update (test point) */
    uint32_t vcu_stack_bytes, speed_stack_bytes; /* peak stack (painted SRAM) */
    uint32_t vcu_static_ram, speed_static_ram;   /* .data + .bss */
    /* bridge */
    uint32_t twi_transactions, twi_stalls, twi_timeouts, twi_nacks;
    /* conformance (host replay of every AVR step) */
    uint32_t conf_steps, conf_bitexact, conf_discrete_mismatch, conf_gaps;
    double conf_max_motor_rpm, conf_max_throttle, conf_max_duty, conf_max_ref_mps;
    int32_t conf_max_soc_ppm;
    /* speed */
    double sim_s, wall_s, realtime_ratio;
    long long vcu_cycles, speed_cycles;
} fil_summary_t;

#endif

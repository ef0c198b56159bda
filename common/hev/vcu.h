/* Vehicle control unit of the small-scale HEV: one step combines configuration, mode, SOC, speed PI
 * and strategy. */
#ifndef VCU_H
#define VCU_H

#include <stdbool.h>
#include <stdint.h>

#include "common/base/core_error.h"
#include "common/vehicle/drive_cycle.h"
#include "common/hev/hev_drivetrain.h"
#include "common/hev/hev_strategy.h"
#include "common/hev/ocv.h"
#include "common/base/pi_ctrl.h"
#include "common/base/pi_fix.h"
#include "common/hev/soc_counter.h"
#include "common/hev/strategy_follower.h"
#include "common/hev/strategy_split.h"
#include "common/hev/strategy_thermostat.h"

/* Powertrain configuration (SPEC 4.2): the mechanical locks the plant must be set to. */
typedef enum {
    VCU_CONFIG_ELECTRIC = 0, /* ring coupling removed; engine and generator off */
    VCU_CONFIG_SERIES = 1,   /* ring coupling removed, ring locked; thermostat */
    VCU_CONFIG_PARALLEL = 2, /* sun locked; power follower */
    VCU_CONFIG_SPLIT = 3,    /* nothing locked; charge depleting then sustaining */
    VCU_CONFIG_COUNT
} vcu_config_t;

typedef enum {
    VCU_MODE_DRIVE_CYCLE =
        0, /* reference from the cycle at the VCU's own clock, or inputs.ref_speed_mmps */
    VCU_MODE_DRIVER = 1, /* reference = inputs.dial_permille / 1000 x dial_max_speed_mps */
} vcu_mode_t;

typedef enum {
    VCU_ENGINE_OFF = 0,
    VCU_ENGINE_CRANKING = 1, /* starter on, ignition on */
    VCU_ENGINE_RUNNING = 2,
    VCU_ENGINE_FAULT = 3, /* did not start within crank_timeout_ms; retried after min off time */
} vcu_engine_state_t;

/* Output flags (bit set = condition present this step). */
enum {
    VCU_FLAG_SPEED_LIMITED =
        1u << 0, /* reference beyond the motor's top speed: command saturated */
    VCU_FLAG_BATTERY_EMPTY =
        1u << 1,                    /* SOC <= soc_empty_ppm or pack below cutoff: motor held at 0 */
    VCU_FLAG_SOC_CLAMPED = 1u << 2, /* the coulomb counter clamped SOC at 0 or 1 */
    VCU_FLAG_ENGINE_FAULT = 1u << 3,   /* start failed or engine stalled */
    VCU_FLAG_GEN_SATURATED = 1u << 4,  /* generator converter at a duty limit */
    VCU_FLAG_SPEED_PI_SAT = 1u << 5,   /* vehicle speed PI trim at its limit */
    VCU_FLAG_NOT_CALIBRATED = 1u << 6, /* current-sensor offset not yet measured */
    VCU_FLAG_STOPPED = 1u << 7,        /* run input false: everything commanded off */
    VCU_FLAG_PERIOD = 1u << 8, /* dt differs from the period_us the gains were derived for */
};

typedef struct {
    vcu_config_t config;
    vcu_mode_t mode;
    hev_drivetrain_t drivetrain;
    const drive_cycle_t *cycle; /* drive-cycle mode reference; NULL = use inputs.ref_speed_mmps */
    float dial_max_speed_mps;   /* driver mode: full dial (default 10 mph) */
    pi_params_t speed_pi;       /* vehicle speed PI: error m/s -> speed trim m/s */
    pi_params_t gen_pi;         /* engine speed PI: error rpm -> generator current trim A */
    soc_counter_params_t soc;
    ocv_params_t ocv;
    int32_t soc_empty_ppm; /* below: battery empty (default 20,000 = 2 %) */
    int32_t
        pack_cutoff_mv; /* below for low_voltage_ms: battery empty (default 6,000 = 1.0 V/cell) */
    uint16_t low_voltage_ms;   /* debounce of the cutoff (default 1,000 ms) */
    float engine_running_rpm;  /* cranking ends above this speed (default 6,000) */
    float engine_stall_rpm;    /* running below this = stalled (default 3,000) */
    uint32_t crank_timeout_ms; /* default 3,000 */
    float crank_throttle_frac; /* throttle while cranking */
    float
        throttle_rate_per_s; /* throttle slew limit (default 0.5 per s): smooth clutch engagement */
    float generator_duty_max; /* converter duty limit (< 1) */
    strategy_thermostat_params_t thermostat;
    strategy_follower_params_t follower;
    strategy_split_params_t split;
    uint32_t period_us; /* control period the PI gains and the throttle slew are derived
                         * for (default 10,000 us) */
} vcu_params_t;

/* A drive cycle for the VCU's reference in integers (the firmware's UDDS in flash): one raw sample
 * per second, raw x mmps_per_raw = mm/s. When coef.ref_table is set it replaces coef.cycle, and
 * the drive-cycle reference costs no float operation even when a new 1 s segment starts. The
 * reader may keep state in ctx (a decoding cursor: common/vehicle/cycle_code.h); the step reads
 * forward, one sample a second. */
typedef struct {
    uint16_t (*read_raw)(void *ctx, uint32_t index);
    void *ctx;
    uint32_t count; /* samples (>= 2) */
    fix_q16_t mmps_per_raw;
} vcu_ref_table_t;

/* The compiled form of vcu_params_t that the control step runs on: integers and Q16 gains only
 * (mm/s, rpm, mA, mV, per mille), produced by vcu_compile() on the host and, for the firmware, at
 * build time (its image lives in flash; the settings are applied over it). */
typedef struct {
    uint8_t config;                   /* vcu_config_t */
    uint8_t mode;                     /* vcu_mode_t */
    const drive_cycle_t *cycle;       /* as vcu_params_t.cycle */
    const vcu_ref_table_t *ref_table; /* set by the caller: the reference from this table instead */
    soc_counter_params_t soc;
    ocv_table_t ocv; /* SOC_0 from the rested voltage (init and calibration only) */
    int32_t soc_empty_ppm;
    int32_t pack_cutoff_mv;
    uint16_t low_voltage_ms;
    uint32_t crank_timeout_ms;
    uint32_t period_us;
    fix_q16_t dial_mmps_per_permille;
    uint16_t dial_max_speed_mmps;
    pi_fix_params_t speed_pi;  /* on motor speed: error rpm -> trim rpm */
    pi_fix_params_t gen_pi;    /* error rpm -> generator current mA */
    int32_t at_rest_motor_rpm; /* reference 0 and slower than this (0.05 m/s): hold zero */
    int32_t engine_running_rpm;
    int32_t engine_stall_rpm;
    int32_t crank_throttle_q8; /* per mille x 256 */
    int32_t throttle_step_q8;  /* slew per period, per mille x 256 */
    uint16_t generator_duty_max_permille;
    hev_drivetrain_fix_t drivetrain;
    strategy_thermostat_fix_t thermostat;
    strategy_follower_fix_t follower;
    strategy_split_fix_t split;
} vcu_coef_t;

/* Inputs and outputs are scaled integers (the step runs on the ATmega328P within 2,000 cycles). */
typedef struct {
    int32_t ref_speed_mmps;       /* drive-cycle reference when coef.cycle == NULL */
    uint16_t dial_permille;       /* driver dial 0..1000 */
    uint16_t motor_speed_rpm;     /* measured (Hall) */
    uint16_t engine_speed_rpm;    /* measured */
    uint16_t generator_speed_rpm; /* measured */
    int32_t pack_voltage_mv;      /* measured */
    int32_t pack_current_ma; /* raw sensor: > 0 charging, < 0 discharging (offset not removed) */
    bool run; /* start/stop from the panel; false = stopped (current calibration runs) */
} vcu_inputs_t;

typedef struct {
    uint16_t motor_speed_cmd_rpm; /* motor drive speed set-point */
    bool motor_enable;    /* drive enabled (false while stopped: no torque, no standby draw) */
    bool engine_ignition; /* engine allowed to fire (false = stop) */
    bool starter_on;      /* on-board starter */
    uint16_t throttle_permille; /* servo 0..1000 */
    uint16_t
        generator_duty_permille; /* DC/DC converter duty 0..duty_max (0 = no generator current) */
    int32_t generator_current_cmd_ma; /* the current that duty aims at (for logs) */
    int32_t ref_speed_mmps;           /* the reference used this step */
    int32_t soc_ppm;                  /* coulomb-counter SOC */
    uint8_t engine_state;             /* vcu_engine_state_t */
    uint8_t strategy_phase;           /* hev_strategy_out_t.phase */
    uint16_t flags;                   /* VCU_FLAG_* */
} vcu_outputs_t;

/* The step's state. vcu_init() zeroes every field before soc in one memset: a new field there
 * starts at 0 / false; one that needs another start value is set in vcu_init() after it. */
typedef struct {
    uint32_t time_ms;      /* drive-cycle clock: advances while run, restarts at 0 when stopped */
    uint16_t time_frac_us; /* sub-millisecond remainder */
    uint32_t engine_since_ms; /* the clock when the engine state was entered */
    uint8_t engine_state;
    int32_t throttle_q8;     /* last throttle command (slew-limited), per mille x 256 */
    bool battery_empty;      /* latched (see vcu_battery_check), released 2 % above the empty SOC */
    uint16_t low_voltage_ms; /* time the pack has been below pack_cutoff_mv (debounce) */
    bool soc_from_ocv; /* SOC_0 is re-taken from the mean rested voltage when calibration ends */
    int32_t cal_voltage_sum_mv; /* sum of the pack voltage over the calibration samples */
    bool ref_seg_valid; /* the 1 s drive-cycle segment cached for the reference (vcu_init clears it;
                         * after changing coef.cycle or the table's samples: vcu_init, or while
                         * stopped vcu_reference_changed): */
    uint32_t ref_seg_t0_ms; /* v = v0 + slope (t - t0) for t in [t0, t0 + 1000) of the clock */
    uint32_t ref_seg_index; /* sample index of t0 */
    int32_t ref_seg_v0_mmps;
    int32_t ref_seg_v1_mmps; /* the sample at t0 + 1 s (the next segment's start) */
    int32_t ref_seg_q16;     /* slope, mm/s per ms x 65536 */
    bool ref_next_valid;     /* the next segment's end speed and slope are prefetched: */
    int32_t ref_next_v1_mmps;
    int32_t ref_next_q16;
    uint32_t dt_us;     /* the step period the next three were derived for (0 = none yet; vcu_init
                         * clears it: call vcu_init again after changing coef.period_us) */
    uint32_t dt_ms;     /* dt_us / 1000 (whole ms) */
    uint16_t dt_rem_us; /* dt_us % 1000 */
    bool dt_off_period; /* dt_us != coef.period_us: VCU_FLAG_PERIOD in every step */
    pi_fix_state_t speed_pi;
    pi_fix_state_t gen_pi;
    uint8_t tick;                /* rate-group slot of the next step, 0..VCU_TICKS - 1 (vcu_step) */
    bool soc_turn;               /* the last VCU_TICK_SOC step read the SOC (else it prefetched) */
    uint32_t strategy_at_ms;     /* the clock at the strategy's previous decision (or the start) */
    int32_t soc_ppm;             /* the SOC as last read (5 Hz; every step while stopped) */
    uint16_t battery_check_ms;   /* the clock (low 16 bits) at the last battery-empty check */
    hev_strategy_out_t so;       /* the strategy's last decision (10 Hz) */
    int32_t op_torque_unm;       /* its engine operating point, solved one stage per even slot */
    hev_engine_curve_t op_curve; /* the engine curve at its speed */
    uint16_t op_throttle_permille;
    int32_t op_current_ma;
    int32_t gen_current_ma; /* the generator loop's outputs (50 Hz), held between its steps */
    uint16_t gen_duty_permille;
    bool gen_saturated;
    soc_counter_state_t soc;
    strategy_thermostat_state_t thermostat;
    strategy_follower_state_t follower;
    strategy_split_state_t split;
} vcu_state_t;

/* t from a raw reader, scaled so that its largest sample is max_mmps (integers only: the firmware
 * and the host derive the same table; the scale's resolution is 2^-15 mm/s per raw unit). */
core_err_t vcu_ref_table_init(vcu_ref_table_t *t, uint16_t (*read_raw)(void *ctx, uint32_t index),
                              void *ctx, uint32_t count, uint16_t max_mmps);
/* The same with the samples' largest raw value given (max_raw, > 0; what vcu_ref_table_init()
 * finds by reading every sample): no sample is read. The firmware's table comes with its maximum
 * (firmware/tools/cycle_pack.c). */
core_err_t vcu_ref_table_init_max(vcu_ref_table_t *t,
                                  uint16_t (*read_raw)(void *ctx, uint32_t index), void *ctx,
                                  uint32_t count, uint16_t max_raw, uint16_t max_mmps);
/* The small car's UDDS scaled to 10 mph (the source), 4,470.4 mm/s: the firmware's flash cycle. */
#define VCU_SCALED_UDDS_MAX_MMPS 4470u
/* Rate groups of vcu_step(): every step the coulomb counter's sample, reference, vehicle speed
 * PI, engine sequencer and throttle slew; odd steps the generator loop (engine-speed PI and
 * converter duty, 50 Hz; gen_pi is derived for twice the period); even steps, each at 10 Hz, in
 * turns at 5 Hz the SOC read and the prefetch of the drive-cycle sample that ends the next 1 s
 * segment (slot 0: with a 10 ms period the segment starts fall there, on prefetch turns), the
 * strategy's decision, and the three stages of the engine operating point (torque; engine curve
 * and generator current, with the battery-empty check; throttle). So no step carries more than one
 * of the costly parts (docs/firmware.md has the cycle counts on the ATmega328P). */
#define VCU_TICKS 10u
#define VCU_TICK_SOC 0u      /* the SOC read (the charge is integrated every step) and, in */
#define VCU_TICK_PREFETCH 0u /* turns with it, the sample that ends the next 1 s segment */
#define VCU_TICK_STRATEGY 2u
#define VCU_TICK_OP_TORQUE 4u
#define VCU_TICK_OP_CURRENT 6u /* with the engine curve at the operating speed */
#define VCU_TICK_BATTERY 6u    /* with it: the battery-empty check (10 Hz) */
#define VCU_TICK_OP_THROTTLE 8u

/* Fills p with the project defaults for config (the car of data/hev/car.ini). */
void vcu_defaults(vcu_params_t *p, vcu_config_t config);
/* Validates p (derives the engine map in p->drivetrain). */
core_err_t vcu_validate(vcu_params_t *p);
/* Validates p and compiles it into k. */
core_err_t vcu_compile(vcu_params_t *p, vcu_coef_t *k);
/* soc0_ppm >= 0: start from it; soc0_ppm < 0: SOC_0 from rested_pack_mv through the OCV inverse,
 * refined with the mean pack voltage over the current-offset calibration samples (run = false at
 * start). */
core_err_t vcu_init(vcu_state_t *s, const vcu_coef_t *p, int32_t soc0_ppm, int32_t rested_pack_mv);
/* The reference's samples changed while stopped (another cycle loaded into the table: the VCU
 * firmware's EEPROM): the cached segments dropped, so the next stopped step enters the new first
 * one. SOC, calibration and the rest of the state are kept. */
void vcu_reference_changed(vcu_state_t *s);
/* One control step; dt_us since the previous call (<= SOC_COUNTER_MAX_DT_US for exact counting). */
void vcu_step(vcu_state_t *s, const vcu_coef_t *p, const vcu_inputs_t *in, uint32_t dt_us,
              vcu_outputs_t *out);

#endif

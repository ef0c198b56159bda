/* Small-scale HEV parameter file: a typed key table (host/util/ini_file) over the plant and VCU
 * structs. */
#include "host/files/hev_car_file.h"

#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "host/util/ini_file.h"

/* The table fills one struct: the plant parameters and the VCU calibration side by side. */
typedef struct {
    hev_car_params_t car;
    vcu_params_t vcu;
} hev_load_ctx_t;

/* fractions of the file -> ppm of the VCU; milliseconds rounded to whole ones */
static void store_ppm(void *dst, double frac)
{
    *(int32_t *)dst = (int32_t)lround(frac * 1e6);
}

static void store_ms(void *dst, double ms)
{
    *(uint32_t *)dst = (uint32_t)lround(ms);
}

/* K(section, key, type and destination, min, max); destinations: a plant double, a VCU float, a VCU
 * fraction stored in ppm, VCU milliseconds, whole numbers of the plant */
#define C(f) .type = INI_DOUBLE, .offset = offsetof(hev_load_ctx_t, car.f)
#define V_F(f) .type = INI_FLOAT, .offset = offsetof(hev_load_ctx_t, vcu.f)
#define V_PPM(f) .type = INI_DOUBLE, .store = store_ppm, .offset = offsetof(hev_load_ctx_t, vcu.f)
#define V_MS(f) .type = INI_DOUBLE, .store = store_ms, .offset = offsetof(hev_load_ctx_t, vcu.f)
#define C_INT(f) .type = INI_INT, .offset = offsetof(hev_load_ctx_t, car.f)
#define C_U32(f) .type = INI_U32, .offset = offsetof(hev_load_ctx_t, car.f)
#define K(sec, k, dest, lo, hi)                                                                    \
    {                                                                                              \
        .section = (sec), .key = (k), dest, .min = (lo), .max = (hi)                               \
    }

static const ini_key_t hev_keys[] = {
    K("vehicle", "wheel_radius_m", C(wheel_radius_m), 0.005, 1.0),
    K("vehicle", "motor_per_wheel", C(motor_per_wheel), 0.1, 100.0),
    K("vehicle", "wheel_inertia_kgm2", C(wheel_inertia_kgm2), 0.0, 1.0),
    K("dyno", "roller_radius_m", C(roller_radius_m), 0.005, 1.0),
    K("dyno", "roller_inertia_kgm2", C(roller_inertia_kgm2), 0.0, 10.0),
    K("dyno", "rolling_force_n", C(rolling_force_n), 0.0, 100.0),
    K("dyno", "rolling_band_mps", C(rolling_band_mps), 1e-4, 1.0),
    K("dyno", "k_vs_per_rad", C(dyno_k_vs_per_rad), 0.0, 10.0),
    K("dyno", "armature_ohm", C(dyno_armature_ohm), 1e-3, 1e3),
    K("dyno", "load_ohm", C(dyno_load_ohm), 0.0, 1e6),
    K("motor", "kt_nm_per_a", C(motor_kt_nm_per_a), 1e-4, 1.0),
    K("motor", "resistance_ohm", C(motor_resistance_ohm), 1e-4, 10.0),
    K("motor", "inertia_kgm2", C(motor_inertia_kgm2), 1e-8, 1.0),
    K("motor", "viscous_nms_per_rad", C(motor_viscous_nms_per_rad), 0.0, 1.0),
    K("motor", "max_current_a", C(motor_max_current_a), 0.1, 500.0),
    K("motor", "max_power_w", C(motor_max_power_w), 1.0, 1e5),
    K("motor", "hall_ppr", C(motor_hall_ppr), 1.0, 64.0),
    K("drive", "kp_nms_per_rad", C(drive_kp_nms_per_rad), 0.0, 10.0),
    K("drive", "ki_nm_per_rad", C(drive_ki_nm_per_rad), 0.0, 100.0),
    K("drive", "standby_w", C(drive_standby_w), 0.0, 100.0),
    K("drive", "loss_frac", C(drive_loss_frac), 0.0, 0.5),
    K("engine", "peak_torque_nm", C(engine_peak_torque_nm), 1e-3, 10.0),
    K("engine", "friction_nm", C(engine_friction_nm), 0.0, 1.0),
    K("engine", "friction_nms_per_rad", C(engine_friction_nms_per_rad), 0.0, 1e-2),
    K("engine", "idle_rpm", C(engine_idle_rpm), 500.0, 50000.0),
    K("engine", "top_rpm", C(engine_top_rpm), 1000.0, 60000.0),
    K("engine", "inertia_kgm2", C(engine_inertia_kgm2), 1e-7, 1.0),
    K("engine", "fire_rpm", C(engine_fire_rpm), 100.0, 20000.0),
    K("engine", "fire_band_rpm", C(engine_fire_band_rpm), 1.0, 10000.0),
    K("engine", "fuel_g_per_rad", C(fuel_g_per_rad), 0.0, 1.0),
    K("engine", "hall_ppr", C(engine_hall_ppr), 1.0, 64.0),
    K("starter", "torque_nm", C(starter_torque_nm), 0.0, 10.0),
    K("starter", "free_rpm", C(starter_free_rpm), 1.0, 50000.0),
    K("starter", "current_a", C(starter_current_a), 0.0, 200.0),
    K("clutch", "engage_rpm", C(clutch_engage_rpm), 0.0, 50000.0),
    K("clutch", "k_nms2_per_rad2", C(clutch_k_nms2_per_rad2), 0.0, 1.0),
    K("clutch", "max_nm", C(clutch_max_nm), 1e-4, 100.0),
    K("clutch", "slip_radps", C(clutch_slip_radps), 0.01, 1000.0),
    K("gear", "sun_teeth", C(sun_teeth), 4.0, 200.0),
    K("gear", "ring_teeth", C(ring_teeth), 8.0, 400.0),
    K("gear", "engine_per_carrier", C(engine_per_carrier), 0.1, 50.0),
    K("gear", "sun_inertia_kgm2", C(sun_inertia_kgm2), 1e-8, 1.0),
    K("gear", "carrier_inertia_kgm2", C(carrier_inertia_kgm2), 1e-8, 1.0),
    K("gear", "ring_inertia_kgm2", C(ring_inertia_kgm2), 1e-8, 1.0),
    K("generator", "k_vs_per_rad", C(gen_k_vs_per_rad), 1e-4, 1.0),
    K("generator", "resistance_ohm", C(gen_resistance_ohm), 1e-3, 100.0),
    K("generator", "viscous_nms_per_rad", C(gen_viscous_nms_per_rad), 0.0, 1.0),
    K("generator", "converter_eff", C(converter_eff), 0.1, 1.0),
    K("generator", "converter_pwm_hz", C(converter_pwm_hz), 100.0, 1e6),
    K("generator", "hall_ppr", C(gen_hall_ppr), 1.0, 64.0),
    K("battery", "cells", C_INT(battery.cells), 1.0, 100.0),
    K("battery", "capacity_mah", C(battery.capacity_mah), 10.0, 1e6),
    K("battery", "charge_eff", C(battery.charge_eff), 0.1, 1.0),
    K("battery", "resistance_scale", C(battery.resistance_scale), 0.01, 100.0),
    K("battery", "aux_current_a", C(aux_current_a), 0.0, 100.0),
    K("sensors", "current_offset_ma", C(sensors.current_offset_ma), -5000.0, 5000.0),
    K("sensors", "current_noise_ma", C(sensors.current_noise_ma), 0.0, 5000.0),
    K("sensors", "current_lsb_ma", C(sensors.current_lsb_ma), 0.0, 1000.0),
    K("sensors", "voltage_noise_mv", C(sensors.voltage_noise_mv), 0.0, 1000.0),
    K("sensors", "voltage_lsb_mv", C(sensors.voltage_lsb_mv), 0.0, 1000.0),
    K("sensors", "seed", C_U32(sensors.seed), 0.0, 4294967295.0),
    K("solver", "rtol", C(rtol), 1e-9, 0.1),
    K("solver", "atol_radps", C(atol_radps), 1e-9, 10.0),
    K("vcu", "dial_max_speed_mps", V_F(dial_max_speed_mps), 0.1, 50.0),
    K("vcu", "soc_empty", V_PPM(soc_empty_ppm), 0.0, 0.5),
    K("vcu", "crank_timeout_ms", V_MS(crank_timeout_ms), 100.0, 60000.0),
    K("vcu", "engine_running_rpm", V_F(engine_running_rpm), 100.0, 50000.0),
    K("vcu", "engine_stall_rpm", V_F(engine_stall_rpm), 10.0, 50000.0),
    K("thermostat", "soc_low", V_PPM(thermostat.soc_low_ppm), 0.0, 1.0),
    K("thermostat", "soc_high", V_PPM(thermostat.soc_high_ppm), 0.0, 1.0),
    K("thermostat", "min_on_ms", V_MS(thermostat.min_on_ms), 0.0, 3.6e6),
    K("thermostat", "min_off_ms", V_MS(thermostat.min_off_ms), 0.0, 3.6e6),
    K("thermostat", "engine_speed_rpm", V_F(thermostat.engine_speed_rpm), 1000.0, 50000.0),
    K("thermostat", "charge_current_a", V_F(thermostat.charge_current_a), 0.01, 100.0),
    K("follower", "base_motor_speed_rpm", V_F(follower.base_motor_speed_rpm), 1.0, 50000.0),
    K("follower", "engine_power_w_per_mps", V_F(follower.engine_power_w_per_mps), 0.0, 1e4),
    K("follower", "engine_power_max_w", V_F(follower.engine_power_max_w), 0.1, 1e5),
    K("follower", "soc_min", V_PPM(follower.soc_min_ppm), 0.0, 1.0),
    K("follower", "soc_charge_stop", V_PPM(follower.soc_charge_stop_ppm), 0.0, 1.0),
    K("follower", "charge_power_w", V_F(follower.charge_power_w), 0.0, 1e5),
    K("split", "cs_soc", V_PPM(split.cs_soc_ppm), 0.01, 0.99),
    K("split", "engine_speed_min_rpm", V_F(split.engine_speed_min_rpm), 1000.0, 50000.0),
    K("split", "engine_speed_max_rpm", V_F(split.engine_speed_max_rpm), 1000.0, 60000.0),
    K("split", "engine_speed_per_soc_rpm", V_F(split.engine_speed_per_soc_rpm), 0.0, 1e6),
    K("split", "generator_speed_rpm", V_F(split.generator_speed_rpm), 0.0, 60000.0),
    K("split", "engine_power_base_w", V_F(split.engine_power_base_w), 0.0, 1e5),
    K("split", "engine_power_per_soc_w", V_F(split.engine_power_per_soc_w), 0.0, 1e7),
    K("split", "engine_power_max_w", V_F(split.engine_power_max_w), 0.1, 1e5),
    K("split", "engine_on_speed_mps", V_F(split.engine_on_speed_mps), 0.0, 50.0),
    K("split", "min_on_ms", V_MS(split.min_on_ms), 0.0, 3.6e6),
    K("split", "min_off_ms", V_MS(split.min_off_ms), 0.0, 3.6e6),
};

/* This loader's wording (tests check parts of it); the rest is the default. */
static void hev_message(const ini_issue_t *is, char *msg, size_t len)
{
    const ini_key_t *k = is->key;
    switch (is->problem) {
    case INI_NOT_NUMBER:
        snprintf(msg, len, "not a number: %s = '%s'", is->name, is->value);
        break;
    case INI_OUT_OF_RANGE:
        snprintf(msg, len, "value of '%s' is outside its range %g .. %g", is->name, k->min, k->max);
        break;
    case INI_UNKNOWN_SECTION:
        snprintf(msg, len, "unknown section '%s'", is->section);
        break;
    case INI_UNKNOWN_KEY:
        snprintf(msg, len, "unknown key '%s'", is->name);
        break;
    default:
        ini_table_message(is, msg, len);
        break;
    }
}

static const ini_table_t hev_table = {
    .keys = hev_keys,
    .count = sizeof hev_keys / sizeof hev_keys[0],
    .message = hev_message,
};

int hev_car_file_load(const char *path_or_name, hev_car_params_t *car, vcu_params_t *vcu, char *err,
                      size_t err_len)
{
    char path[PATH_MAX];
    ini_file_resolve(path_or_name, "hev", path, sizeof path);
    hev_load_ctx_t c = {.car = *car, .vcu = *vcu};
    int rc = ini_table_read(path, &hev_table, &c, NULL, err, err_len);
    *car = c.car;
    *vcu = c.vcu;
    return rc;
}

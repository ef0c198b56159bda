/* Small-scale HEV parameter file: a key table (section, key, unit range) over the plant and VCU structs. */
#include "host/files/hev_car_file.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/util/ini_file.h"

typedef enum { T_CAR, T_CAR_INT, T_CAR_U32, T_VCU_F, T_VCU_PPM, T_VCU_MS } target_t;

typedef struct {
    const char *section;
    const char *key;
    target_t target;
    size_t offset;
    double min, max;
} hev_key_t;

#define C(f) T_CAR, offsetof(hev_car_params_t, f)
#define V(t, f) t, offsetof(vcu_params_t, f)

static const hev_key_t hev_keys[] = {
    {"vehicle", "wheel_radius_m", C(wheel_radius_m), 0.005, 1.0},
    {"vehicle", "motor_per_wheel", C(motor_per_wheel), 0.1, 100.0},
    {"vehicle", "wheel_inertia_kgm2", C(wheel_inertia_kgm2), 0.0, 1.0},
    {"dyno", "roller_radius_m", C(roller_radius_m), 0.005, 1.0},
    {"dyno", "roller_inertia_kgm2", C(roller_inertia_kgm2), 0.0, 10.0},
    {"dyno", "rolling_force_n", C(rolling_force_n), 0.0, 100.0},
    {"dyno", "rolling_band_mps", C(rolling_band_mps), 1e-4, 1.0},
    {"dyno", "k_vs_per_rad", C(dyno_k_vs_per_rad), 0.0, 10.0},
    {"dyno", "armature_ohm", C(dyno_armature_ohm), 1e-3, 1e3},
    {"dyno", "load_ohm", C(dyno_load_ohm), 0.0, 1e6},
    {"motor", "kt_nm_per_a", C(motor_kt_nm_per_a), 1e-4, 1.0},
    {"motor", "resistance_ohm", C(motor_resistance_ohm), 1e-4, 10.0},
    {"motor", "inertia_kgm2", C(motor_inertia_kgm2), 1e-8, 1.0},
    {"motor", "viscous_nms_per_rad", C(motor_viscous_nms_per_rad), 0.0, 1.0},
    {"motor", "max_current_a", C(motor_max_current_a), 0.1, 500.0},
    {"motor", "max_power_w", C(motor_max_power_w), 1.0, 1e5},
    {"motor", "hall_ppr", C(motor_hall_ppr), 1.0, 64.0},
    {"drive", "kp_nms_per_rad", C(drive_kp_nms_per_rad), 0.0, 10.0},
    {"drive", "ki_nm_per_rad", C(drive_ki_nm_per_rad), 0.0, 100.0},
    {"drive", "standby_w", C(drive_standby_w), 0.0, 100.0},
    {"drive", "loss_frac", C(drive_loss_frac), 0.0, 0.5},
    {"engine", "peak_torque_nm", C(engine_peak_torque_nm), 1e-3, 10.0},
    {"engine", "friction_nm", C(engine_friction_nm), 0.0, 1.0},
    {"engine", "friction_nms_per_rad", C(engine_friction_nms_per_rad), 0.0, 1e-2},
    {"engine", "idle_rpm", C(engine_idle_rpm), 500.0, 50000.0},
    {"engine", "top_rpm", C(engine_top_rpm), 1000.0, 60000.0},
    {"engine", "inertia_kgm2", C(engine_inertia_kgm2), 1e-7, 1.0},
    {"engine", "fire_rpm", C(engine_fire_rpm), 100.0, 20000.0},
    {"engine", "fire_band_rpm", C(engine_fire_band_rpm), 1.0, 10000.0},
    {"engine", "fuel_g_per_rad", C(fuel_g_per_rad), 0.0, 1.0},
    {"engine", "hall_ppr", C(engine_hall_ppr), 1.0, 64.0},
    {"starter", "torque_nm", C(starter_torque_nm), 0.0, 10.0},
    {"starter", "free_rpm", C(starter_free_rpm), 1.0, 50000.0},
    {"starter", "current_a", C(starter_current_a), 0.0, 200.0},
    {"clutch", "engage_rpm", C(clutch_engage_rpm), 0.0, 50000.0},
    {"clutch", "k_nms2_per_rad2", C(clutch_k_nms2_per_rad2), 0.0, 1.0},
    {"clutch", "max_nm", C(clutch_max_nm), 1e-4, 100.0},
    {"clutch", "slip_radps", C(clutch_slip_radps), 0.01, 1000.0},
    {"gear", "sun_teeth", C(sun_teeth), 4.0, 200.0},
    {"gear", "ring_teeth", C(ring_teeth), 8.0, 400.0},
    {"gear", "engine_per_carrier", C(engine_per_carrier), 0.1, 50.0},
    {"gear", "sun_inertia_kgm2", C(sun_inertia_kgm2), 1e-8, 1.0},
    {"gear", "carrier_inertia_kgm2", C(carrier_inertia_kgm2), 1e-8, 1.0},
    {"gear", "ring_inertia_kgm2", C(ring_inertia_kgm2), 1e-8, 1.0},
    {"generator", "k_vs_per_rad", C(gen_k_vs_per_rad), 1e-4, 1.0},
    {"generator", "resistance_ohm", C(gen_resistance_ohm), 1e-3, 100.0},
    {"generator", "viscous_nms_per_rad", C(gen_viscous_nms_per_rad), 0.0, 1.0},
    {"generator", "converter_eff", C(converter_eff), 0.1, 1.0},
    {"generator", "converter_pwm_hz", C(converter_pwm_hz), 100.0, 1e6},
    {"generator", "hall_ppr", C(gen_hall_ppr), 1.0, 64.0},
    {"battery", "cells", T_CAR_INT, offsetof(hev_car_params_t, battery.cells), 1.0, 100.0},
    {"battery", "capacity_mah", C(battery.capacity_mah), 10.0, 1e6},
    {"battery", "charge_eff", C(battery.charge_eff), 0.1, 1.0},
    {"battery", "resistance_scale", C(battery.resistance_scale), 0.01, 100.0},
    {"battery", "aux_current_a", C(aux_current_a), 0.0, 100.0},
    {"sensors", "current_offset_ma", C(sensors.current_offset_ma), -5000.0, 5000.0},
    {"sensors", "current_noise_ma", C(sensors.current_noise_ma), 0.0, 5000.0},
    {"sensors", "current_lsb_ma", C(sensors.current_lsb_ma), 0.0, 1000.0},
    {"sensors", "voltage_noise_mv", C(sensors.voltage_noise_mv), 0.0, 1000.0},
    {"sensors", "voltage_lsb_mv", C(sensors.voltage_lsb_mv), 0.0, 1000.0},
    {"sensors", "seed", T_CAR_U32, offsetof(hev_car_params_t, sensors.seed), 0.0, 4294967295.0},
    {"solver", "rtol", C(rtol), 1e-9, 0.1},
    {"solver", "atol_radps", C(atol_radps), 1e-9, 10.0},
    {"vcu", "dial_max_speed_mps", V(T_VCU_F, dial_max_speed_mps), 0.1, 50.0},
    {"vcu", "soc_empty", V(T_VCU_PPM, soc_empty_ppm), 0.0, 0.5},
    {"vcu", "crank_timeout_ms", V(T_VCU_MS, crank_timeout_ms), 100.0, 60000.0},
    {"vcu", "engine_running_rpm", V(T_VCU_F, engine_running_rpm), 100.0, 50000.0},
    {"vcu", "engine_stall_rpm", V(T_VCU_F, engine_stall_rpm), 10.0, 50000.0},
    {"thermostat", "soc_low", V(T_VCU_PPM, thermostat.soc_low_ppm), 0.0, 1.0},
    {"thermostat", "soc_high", V(T_VCU_PPM, thermostat.soc_high_ppm), 0.0, 1.0},
    {"thermostat", "min_on_ms", V(T_VCU_MS, thermostat.min_on_ms), 0.0, 3.6e6},
    {"thermostat", "min_off_ms", V(T_VCU_MS, thermostat.min_off_ms), 0.0, 3.6e6},
    {"thermostat", "engine_speed_rpm", V(T_VCU_F, thermostat.engine_speed_rpm), 1000.0, 50000.0},
    {"thermostat", "charge_current_a", V(T_VCU_F, thermostat.charge_current_a), 0.01, 100.0},
    {"follower", "base_motor_speed_rpm", V(T_VCU_F, follower.base_motor_speed_rpm), 1.0, 50000.0},
    {"follower", "engine_power_w_per_mps", V(T_VCU_F, follower.engine_power_w_per_mps), 0.0, 1e4},
    {"follower", "engine_power_max_w", V(T_VCU_F, follower.engine_power_max_w), 0.1, 1e5},
    {"follower", "soc_min", V(T_VCU_PPM, follower.soc_min_ppm), 0.0, 1.0},
    {"follower", "soc_charge_stop", V(T_VCU_PPM, follower.soc_charge_stop_ppm), 0.0, 1.0},
    {"follower", "charge_power_w", V(T_VCU_F, follower.charge_power_w), 0.0, 1e5},
    {"split", "cs_soc", V(T_VCU_PPM, split.cs_soc_ppm), 0.01, 0.99},
    {"split", "engine_speed_min_rpm", V(T_VCU_F, split.engine_speed_min_rpm), 1000.0, 50000.0},
    {"split", "engine_speed_max_rpm", V(T_VCU_F, split.engine_speed_max_rpm), 1000.0, 60000.0},
    {"split", "engine_speed_per_soc_rpm", V(T_VCU_F, split.engine_speed_per_soc_rpm), 0.0, 1e6},
    {"split", "generator_speed_rpm", V(T_VCU_F, split.generator_speed_rpm), 0.0, 60000.0},
    {"split", "engine_power_base_w", V(T_VCU_F, split.engine_power_base_w), 0.0, 1e5},
    {"split", "engine_power_per_soc_w", V(T_VCU_F, split.engine_power_per_soc_w), 0.0, 1e7},
    {"split", "engine_power_max_w", V(T_VCU_F, split.engine_power_max_w), 0.1, 1e5},
    {"split", "engine_on_speed_mps", V(T_VCU_F, split.engine_on_speed_mps), 0.0, 50.0},
    {"split", "min_on_ms", V(T_VCU_MS, split.min_on_ms), 0.0, 3.6e6},
    {"split", "min_off_ms", V(T_VCU_MS, split.min_off_ms), 0.0, 3.6e6},
};

typedef struct {
    hev_car_params_t *car;
    vcu_params_t *vcu;
} hev_load_ctx_t;

static int load_fail(ini_file_t *f, const char *what, const char *name, const char *extra)
{
    return ini_file_fail(f, "%s '%s'%s", what, name, extra);
}

static void store(hev_load_ctx_t *c, const hev_key_t *k, double x)
{
    char *car = (char *)c->car, *vcu = (char *)c->vcu;
    switch (k->target) {
    case T_CAR: *(sunrealtype *)(car + k->offset) = x; break;
    case T_CAR_INT: *(int *)(car + k->offset) = (int)x; break;
    case T_CAR_U32: *(uint32_t *)(car + k->offset) = (uint32_t)x; break;
    case T_VCU_F: *(float *)(vcu + k->offset) = (float)x; break;
    case T_VCU_PPM: *(int32_t *)(vcu + k->offset) = (int32_t)lround(x * 1e6); break;
    case T_VCU_MS: *(uint32_t *)(vcu + k->offset) = (uint32_t)lround(x); break;
    }
}

static int on_key(ini_file_t *f, const char *section, const char *name, const char *value)
{
    hev_load_ctx_t *c = f->user;
    if (!*section)
        return ini_file_fail(f, "key '%s' before any [section]", name);
    bool section_known = false;
    for (size_t i = 0; i < sizeof hev_keys / sizeof hev_keys[0]; i++) {
        const hev_key_t *k = &hev_keys[i];
        if (strcmp(k->section, section))
            continue;
        section_known = true;
        if (strcmp(k->key, name))
            continue;
        double x;
        if (!ini_parse_number(value, &x))
            return ini_file_fail(f, "not a number: %s = '%s'", name, value);
        if (x < k->min || x > k->max) {
            char range[96];
            snprintf(range, sizeof range, " is outside its range %g .. %g", k->min, k->max);
            return load_fail(f, "value of", name, range);
        }
        if ((k->target == T_CAR_INT || k->target == T_CAR_U32) && x != floor(x))
            return ini_file_fail(f, "%s must be a whole number (got %s)", name, value);
        store(c, k, x);
        return 1;
    }
    if (!section_known)
        return load_fail(f, "unknown section", section, "");
    return load_fail(f, "unknown key", name, "");
}

int hev_car_file_load(const char *path_or_name, hev_car_params_t *car, vcu_params_t *vcu, char *err,
                      size_t err_len)
{
    char path[PATH_MAX];
    ini_file_resolve(path_or_name, "hev", path, sizeof path);
    hev_load_ctx_t c = {.car = car, .vcu = vcu};
    return ini_file_read(path, on_key, &c, err, err_len);
}

/* Signal tables of the two kinds of sample (small car, full-scale bench) and their CSV/JSON rows.
 */
#include "host/panel/panel_signals.h"

#include <math.h>
#include <stdio.h>

#define HEV_GET(field)                                                                             \
    static double hev_##field(const sample_t *s)                                                   \
    {                                                                                              \
        return (double)s->u.hev.field;                                                             \
    }
HEV_GET(t_s)
HEV_GET(cycle_mps)
HEV_GET(ref_mps)
HEV_GET(speed_mps)
HEV_GET(motor_rpm)
HEV_GET(engine_rpm)
HEV_GET(generator_rpm)
HEV_GET(motor_a)
HEV_GET(generator_a)
HEV_GET(battery_a)
HEV_GET(pack_v)
HEV_GET(soc_vcu)
HEV_GET(soc_true)
HEV_GET(throttle)
HEV_GET(generator_duty)
HEV_GET(fuel_g)
HEV_GET(engine_state)
HEV_GET(phase)
HEV_GET(flags)
HEV_GET(motor_w)
HEV_GET(engine_w)
HEV_GET(generator_w)

static double hev_battery_w(const sample_t *s)
{
    return s->u.hev.pack_v * s->u.hev.battery_a;
}

static double hev_wheels_w(const sample_t *s)
{
    return s->u.hev.motor_w + s->u.hev.engine_w + s->u.hev.generator_w;
}

static const panel_signal_t hev_signals[] = {
    {"t_s", hev_t_s, 2},
    {"cycle_mps", hev_cycle_mps, 3},
    {"ref_mps", hev_ref_mps, 3},
    {"speed_mps", hev_speed_mps, 3},
    {"motor_rpm", hev_motor_rpm, 0},
    {"engine_rpm", hev_engine_rpm, 0},
    {"generator_rpm", hev_generator_rpm, 0},
    {"motor_a", hev_motor_a, 3},
    {"generator_a", hev_generator_a, 3},
    {"battery_a", hev_battery_a, 3},
    {"pack_v", hev_pack_v, 3},
    {"soc_vcu_frac", hev_soc_vcu, 4},
    {"soc_true_frac", hev_soc_true, 4},
    {"throttle_frac", hev_throttle, 3},
    {"generator_duty_frac", hev_generator_duty, 3},
    {"fuel_g", hev_fuel_g, 3},
    {"engine_state", hev_engine_state, 0},
    {"strategy_phase", hev_phase, 0},
    {"vcu_flags", hev_flags, 0},
    {"battery_w", hev_battery_w, 2},
    {"motor_w", hev_motor_w, 2},
    {"engine_w", hev_engine_w, 2},
    {"generator_w", hev_generator_w, 2},
    {"wheels_w", hev_wheels_w, 2},
};

#define SUP_GET(name, expr)                                                                        \
    static double bench_##name(const sample_t *s)                                                  \
    {                                                                                              \
        const bench_sample_t *b = &s->u.bench;                                                     \
        (void)b;                                                                                   \
        return (double)(expr);                                                                     \
    }
SUP_GET(t_s, b->sup.t_s)
SUP_GET(speed_ref_mps, b->sup.speed_ref_mps)
SUP_GET(speed_mps, b->speed_mps)
SUP_GET(vehicle_speed_mps, b->sup.vehicle_speed_mps)
SUP_GET(demand_nm, b->sup.demand_nm)
SUP_GET(dm_torque_ref_nm, b->sup.dm_torque_ref_nm)
SUP_GET(dm_torque_nm, b->sup.dm_torque_nm)
SUP_GET(dyno_torque_ref_nm, b->sup.dyno_torque_ref_nm)
SUP_GET(dyno_torque_nm, b->sup.dyno_torque_nm)
SUP_GET(regen_torque_nm, b->sup.regen_torque_nm)
SUP_GET(friction_motor_nm, b->sup.friction_motor_nm)
SUP_GET(dm_rpm, b->sup.omega_dm_radps * 30.0 / 3.14159265358979323846)
SUP_GET(dyno_rpm, b->sup.omega_dyno_radps * 30.0 / 3.14159265358979323846)
SUP_GET(dc_voltage_v, b->has_meter ? b->meter.dc_voltage_v : NAN)
SUP_GET(dc_current_a, b->has_meter ? b->meter.dc_current_a : NAN)
SUP_GET(battery_w, b->has_meter ? -b->meter.dc_power_w : NAN) /* + into the source (recovered) */
SUP_GET(dm_w, b->sup.dm_torque_nm * b->sup.omega_dm_radps)
SUP_GET(dyno_w, -b->sup.dyno_torque_nm * b->sup.omega_dyno_radps)
SUP_GET(friction_w, b->sup.friction_motor_nm * b->sup.omega_dm_radps)
SUP_GET(consumed_wh, b->has_meter ? b->meter.dc_positive_j / 3600.0 : NAN)
SUP_GET(recovered_wh, b->has_meter ? b->meter.dc_negative_j / 3600.0 : NAN)
SUP_GET(friction_wh, b->friction_j / 3600.0)
SUP_GET(dm_state, b->sup.dm.state)
SUP_GET(dyno_state, b->sup.dyno.state)
SUP_GET(dm_error_code, b->sup.dm.fault_code)
SUP_GET(dyno_error_code, b->sup.dyno.fault_code)

static const panel_signal_t bench_signals[] = {
    {"t_s", bench_t_s, 3},
    {"speed_ref_mps", bench_speed_ref_mps, 3},
    {"speed_mps", bench_speed_mps, 3},
    {"vehicle_speed_mps", bench_vehicle_speed_mps, 3},
    {"demand_nm", bench_demand_nm, 2},
    {"dm_torque_ref_nm", bench_dm_torque_ref_nm, 2},
    {"dm_torque_nm", bench_dm_torque_nm, 2},
    {"dyno_torque_ref_nm", bench_dyno_torque_ref_nm, 2},
    {"dyno_torque_nm", bench_dyno_torque_nm, 2},
    {"regen_torque_nm", bench_regen_torque_nm, 2},
    {"friction_torque_nm", bench_friction_motor_nm, 2},
    {"dm_rpm", bench_dm_rpm, 1},
    {"dyno_rpm", bench_dyno_rpm, 1},
    {"dc_voltage_v", bench_dc_voltage_v, 2},
    {"dc_current_a", bench_dc_current_a, 2},
    {"battery_w", bench_battery_w, 1},
    {"dm_w", bench_dm_w, 1},
    {"dyno_w", bench_dyno_w, 1},
    {"friction_w", bench_friction_w, 1},
    {"consumed_wh", bench_consumed_wh, 3},
    {"recovered_wh", bench_recovered_wh, 3},
    {"friction_wh", bench_friction_wh, 3},
    {"dm_state", bench_dm_state, 0},
    {"dyno_state", bench_dyno_state, 0},
    {"dm_fault_code", bench_dm_error_code, 0},
    {"dyno_fault_code", bench_dyno_error_code, 0},
};

const panel_signal_t *panel_signals(sample_kind_t kind, size_t *count)
{
    if (kind == SAMPLE_HEV) {
        *count = sizeof hev_signals / sizeof hev_signals[0];
        return hev_signals;
    }
    if (kind == SAMPLE_BENCH) {
        *count = sizeof bench_signals / sizeof bench_signals[0];
        return bench_signals;
    }
    *count = 0;
    return NULL;
}

/* Appends with snprintf semantics; false once buf is full. */
static bool add(char *buf, size_t len, size_t *n, const char *fmt, int prec, const char *str,
                double v)
{
    /* fmt is a %s format when str is given, else a %.*f one (cppcheck pairs it with both) */
    int k;
    if (str)
        // cppcheck-suppress [invalidPrintfArgType_s,wrongPrintfScanfArgNum]
        k = snprintf(buf + *n, len - *n, fmt, str);
    else
        // cppcheck-suppress [invalidPrintfArgType_s,wrongPrintfScanfArgNum]
        k = snprintf(buf + *n, len - *n, fmt, prec, v);
    if (k < 0 || (size_t)k >= len - *n)
        return false;
    *n += (size_t)k;
    return true;
}

size_t panel_signals_header(sample_kind_t kind, char *buf, size_t len)
{
    size_t count, n = 0;
    const panel_signal_t *t = panel_signals(kind, &count);
    for (size_t i = 0; i < count; i++)
        if (!add(buf, len, &n, i + 1 < count ? "%s," : "%s\n", 0, t[i].name, 0.0))
            return 0;
    return n;
}

size_t panel_signals_row(const sample_t *s, char *buf, size_t len)
{
    size_t count, n = 0;
    const panel_signal_t *t = panel_signals(s->kind, &count);
    for (size_t i = 0; i < count; i++) {
        double v = t[i].get(s);
        bool ok = isfinite(v) ? add(buf, len, &n, "%.*f", t[i].decimals, NULL, v)
                              : add(buf, len, &n, "%s", 0, "", 0.0);
        if (!ok || !add(buf, len, &n, "%s", 0, i + 1 < count ? "," : "\n", 0.0))
            return 0;
    }
    return n;
}

size_t panel_signals_json(const sample_t *s, char *buf, size_t len)
{
    size_t count, n = 0;
    const panel_signal_t *t = panel_signals(s->kind, &count);
    if (!add(buf, len, &n, "%s", 0, "{", 0.0))
        return 0;
    for (size_t i = 0; i < count; i++) {
        double v = t[i].get(s);
        if (!add(buf, len, &n, "\"%s\":", 0, t[i].name, 0.0))
            return 0;
        bool ok = isfinite(v) ? add(buf, len, &n, "%.*f", t[i].decimals, NULL, v)
                              : add(buf, len, &n, "%s", 0, "null", 0.0);
        if (!ok || !add(buf, len, &n, "%s", 0, i + 1 < count ? "," : "}", 0.0))
            return 0;
    }
    return n;
}

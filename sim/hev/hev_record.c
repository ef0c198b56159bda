/* What a run of the small car records: samples and the summary (host loop and FIL alike). */
#include "sim/hev/hev_record.h"

#include <math.h>

hev_car_locks_t hev_run_locks(vcu_config_t config)
{
    hev_car_locks_t l = {false, false, false};
    if (config == VCU_CONFIG_SERIES)
        l.ring_locked = true;
    else if (config == VCU_CONFIG_PARALLEL)
        l.ring_coupled = l.sun_locked = true;
    else if (config == VCU_CONFIG_SPLIT)
        l.ring_coupled = true;
    return l;
}

void hev_record_fill(hev_run_sample_t *x, double t_s, const vcu_outputs_t *vo,
                     const hev_car_outputs_t *o)
{
    x->t_s = t_s;
    x->ref_mps = vo->ref_speed_mmps * 1e-3;
    x->cycle_mps = x->ref_mps;
    x->speed_mps = o->vehicle_speed_mps;
    x->motor_rpm = o->motor_speed_rpm;
    x->engine_rpm = o->engine_speed_rpm;
    x->generator_rpm = o->generator_speed_rpm;
    x->motor_a = o->motor_current_a;
    x->generator_a = o->generator_current_a;
    x->battery_a = o->battery_current_a;
    x->soc_vcu = vo->soc_ppm * 1e-6;
    x->soc_true = o->soc_frac;
    x->pack_v = o->pack_voltage_v;
    x->throttle = vo->throttle_permille * 1e-3;
    x->generator_duty = vo->generator_duty_permille * 1e-3;
    x->fuel_g = o->fuel_g;
    x->engine_state = vo->engine_state;
    x->engine_firing = o->engine_firing;
    x->phase = vo->strategy_phase;
    x->flags = vo->flags;
    const double radps_per_rpm = 3.14159265358979323846 / 30.0;
    x->motor_w = o->motor_torque_nm * o->motor_speed_rpm * radps_per_rpm;
    x->engine_w = o->engine_torque_nm * o->engine_speed_rpm * radps_per_rpm;
    x->generator_w = -o->generator_torque_nm * o->generator_speed_rpm * radps_per_rpm;
}

void hev_record_add(hev_run_summary_t *s, const hev_run_sample_t *x, bool first, double dt_s)
{
    if (first) {
        s->soc_start = s->soc_min = s->soc_max = x->soc_vcu;
        s->true_soc_start = s->true_soc_min = s->true_soc_max = x->soc_true;
    }
    s->soc_min = fmin(s->soc_min, x->soc_vcu);
    s->soc_max = fmax(s->soc_max, x->soc_vcu);
    s->true_soc_min = fmin(s->true_soc_min, x->soc_true);
    s->true_soc_max = fmax(s->true_soc_max, x->soc_true);
    s->soc_end = x->soc_vcu;
    s->true_soc_end = x->soc_true;
    double e = x->ref_mps - x->speed_mps;
    s->speed_error_rms_mps += e * e * dt_s;
    s->speed_error_max_mps = fmax(s->speed_error_max_mps, fabs(e));
    double ec = x->cycle_mps - x->speed_mps;
    s->speed_error_cycle_rms_mps += ec * ec * dt_s;
    s->speed_error_cycle_max_mps = fmax(s->speed_error_cycle_max_mps, fabs(ec));
    s->engine_on_s += x->engine_firing ? dt_s : 0.0;
    s->distance_m += x->speed_mps * dt_s;
    s->flags_seen |= x->flags;
    s->duration_s += dt_s;
}

void hev_record_finish(hev_run_summary_t *s)
{
    s->speed_error_rms_mps = s->duration_s > 0 ? sqrt(s->speed_error_rms_mps / s->duration_s) : 0.0;
    s->speed_error_cycle_rms_mps =
        s->duration_s > 0 ? sqrt(s->speed_error_cycle_rms_mps / s->duration_s) : 0.0;
}

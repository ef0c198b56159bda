/* Default parameters of the small-scale HEV plant; identical to data/hev/car.ini (docs/hev-sim.md).
 */
#include "sim/hev/hev_car.h"

static void vehicle_defaults(hev_car_params_t *p)
{
    p->wheel_radius_m = 0.05;
    p->motor_per_wheel = 10.0;
    p->wheel_inertia_kgm2 = 5e-4;
    p->roller_radius_m = 0.04;
    p->roller_inertia_kgm2 = 0.0096; /* 6 kg x (0.04 m)^2: the car's mass on the roller surface */
    p->rolling_force_n = 0.6;
    p->rolling_band_mps = 0.05;
    p->dyno_k_vs_per_rad = 0.0508; /* calibrated: 48 points of SOC per all-electric scaled UDDS */
    p->dyno_armature_ohm = 0.3;
    p->dyno_load_ohm = 0.5;
}

static void motor_defaults(hev_car_params_t *p)
{
    p->motor_kt_nm_per_a = 0.0045;
    p->motor_resistance_ohm = 0.06;
    p->motor_inertia_kgm2 = 1.5e-5;
    p->motor_viscous_nms_per_rad = 2e-6;
    p->motor_max_current_a = 25.0;
    p->motor_max_power_w = 131.0;
    p->drive_kp_nms_per_rad = 0.008;
    p->drive_ki_nm_per_rad = 0.08;
    p->drive_standby_w = 0.3;
    p->drive_loss_frac = 0.05;
    p->motor_hall_ppr = 2.0;
}

static void engine_defaults(hev_car_params_t *p)
{
    p->engine_peak_torque_nm = 0.2;
    p->engine_friction_nm = 0.006;
    p->engine_friction_nms_per_rad = 6e-6;
    p->engine_idle_rpm = 8000.0;
    p->engine_top_rpm = 30000.0;
    p->engine_inertia_kgm2 = 2e-5;
    p->engine_fire_rpm = 2000.0;
    p->engine_fire_band_rpm = 500.0;
    p->fuel_g_per_rad = 6e-5;
    p->starter_torque_nm = 0.05;
    p->starter_free_rpm = 4000.0;
    p->starter_current_a = 8.0;
    p->engine_hall_ppr = 1.0;
    p->clutch_engage_rpm = 9500.0;
    p->clutch_k_nms2_per_rad2 = 3e-5;
    p->clutch_max_nm = 0.25;
    p->clutch_slip_radps = 5.0;
}

static void gear_generator_defaults(hev_car_params_t *p)
{
    p->sun_teeth = 14;
    p->ring_teeth = 46;
    p->engine_per_carrier = 2.5;
    p->sun_inertia_kgm2 = 1e-5;
    p->carrier_inertia_kgm2 = 1e-5;
    p->ring_inertia_kgm2 = 2e-5;
    p->gen_k_vs_per_rad = 0.005;
    p->gen_resistance_ohm = 0.6;
    p->gen_viscous_nms_per_rad = 2e-7;
    p->converter_eff = 0.92;
    p->converter_pwm_hz = 32000.0;
    p->gen_hall_ppr = 1.0;
}

void hev_car_defaults(hev_car_params_t *p)
{
    vehicle_defaults(p);
    motor_defaults(p);
    engine_defaults(p);
    gear_generator_defaults(p);
    p->battery.cells = 6;
    p->battery.capacity_mah = 1200.0;
    p->battery.charge_eff = 0.905;
    p->battery.resistance_scale = 6.5 / 1.2;
    p->aux_current_a = 0.0;
    p->sensors.current_offset_ma = 120.0;
    p->sensors.current_noise_ma = 40.0;
    p->sensors.current_lsb_ma = 26.4;
    p->sensors.voltage_noise_mv = 10.0;
    p->sensors.voltage_lsb_mv = 9.8;
    p->sensors.seed = 12345u;
    p->rtol = 1e-3;
    p->atol_radps = 1e-2;
}

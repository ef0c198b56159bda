/* Simulated small-scale HEV on its chassis dynamometer (SUNDIALS CVODE): a "part" with params,
 * inputs, outputs, advance. */
#ifndef HEV_CAR_H
#define HEV_CAR_H

#include <stddef.h>
#include <stdbool.h>
#include <stdint.h>

#include <sundials/sundials_types.h>

#include "sim/hev/hev_battery.h"
#include "sim/hev/hev_sensors.h"

/* Every key of data/hev/car.ini, with units (docs/hev-sim.md explains the values). */
typedef struct {
    /* vehicle on the rollers */
    sunrealtype wheel_radius_m, motor_per_wheel, wheel_inertia_kgm2;
    sunrealtype roller_radius_m, roller_inertia_kgm2; /* rollers sized to the vehicle's mass */
    sunrealtype rolling_force_n, rolling_band_mps;    /* tyre/bearing friction, zero-speed band */
    sunrealtype dyno_k_vs_per_rad, dyno_armature_ohm,
        dyno_load_ohm; /* DC machine on a fixed resistor */
    /* 131 W brushless motor and its speed-controlled drive */
    sunrealtype motor_kt_nm_per_a, motor_resistance_ohm, motor_inertia_kgm2,
        motor_viscous_nms_per_rad;
    sunrealtype motor_max_current_a, motor_max_power_w;
    sunrealtype drive_kp_nms_per_rad, drive_ki_nm_per_rad, drive_standby_w, drive_loss_frac;
    sunrealtype motor_hall_ppr; /* pulses per revolution of the speed Hall */
    /* nitro engine */
    sunrealtype engine_peak_torque_nm, engine_friction_nm, engine_friction_nms_per_rad;
    sunrealtype engine_idle_rpm, engine_top_rpm, engine_inertia_kgm2;
    sunrealtype engine_fire_rpm, engine_fire_band_rpm; /* combustion possible above fire speed */
    sunrealtype fuel_g_per_rad;                        /* fuel per crank radian at full air flow */
    sunrealtype starter_torque_nm, starter_free_rpm, starter_current_a;
    sunrealtype engine_hall_ppr;
    /* centrifugal clutch (engine crank -> clutch bell pinion) */
    sunrealtype clutch_engage_rpm, clutch_k_nms2_per_rad2, clutch_max_nm, clutch_slip_radps;
    /* planetary gear: generator on the sun, engine on the carrier, motor on the ring */
    sunrealtype sun_teeth, ring_teeth, engine_per_carrier;
    sunrealtype sun_inertia_kgm2, carrier_inertia_kgm2, ring_inertia_kgm2;
    /* brushed DC generator and averaged buck-boost converter */
    sunrealtype gen_k_vs_per_rad, gen_resistance_ohm, gen_viscous_nms_per_rad, converter_eff;
    sunrealtype converter_pwm_hz; /* 32 kHz: averaged, documented only */
    sunrealtype gen_hall_ppr;
    /* battery, auxiliaries, sensors, solver */
    hev_battery_params_t battery;
    sunrealtype aux_current_a; /* pack load besides the machines (boards are USB-powered: 0) */
    hev_sensors_params_t sensors;
    sunrealtype rtol, atol_radps;
} hev_car_params_t;

/* Mechanical arrangement (SPEC 4.2); set at init, may be changed between steps (instantaneous). */
typedef struct {
    bool ring_coupled; /* ring gear on the motor / drive shaft (parallel, split) */
    bool ring_locked;  /* series */
    bool sun_locked;   /* parallel */
} hev_car_locks_t;

/* Inputs, held constant over one advance(). */
typedef struct {
    bool drive_enable;               /* motor drive enabled (off: no torque, no standby power) */
    sunrealtype motor_speed_cmd_rpm; /* the motor drive's speed set-point */
    sunrealtype throttle_frac;       /* 0..1 */
    bool ignition;                   /* engine allowed to fire */
    bool starter;                    /* starter engaged */
    sunrealtype generator_duty;      /* buck-boost duty 0..<1; 0 = converter off */
    hev_car_locks_t locks;
} hev_car_inputs_t;

/* Outputs sampled at the end of advance(). Current signs: + = consuming, - = generating;
 * battery + = charging, - = discharging. */
typedef struct {
    sunrealtype time_s;
    sunrealtype vehicle_speed_mps;
    sunrealtype motor_speed_rpm, engine_speed_rpm, generator_speed_rpm, carrier_speed_rpm,
        ring_speed_rpm;
    sunrealtype motor_torque_nm, engine_torque_nm, generator_torque_nm, clutch_torque_nm,
        dyno_force_n;
    sunrealtype motor_current_a;     /* drive DC input */
    sunrealtype generator_current_a; /* converter output into the bus, negative when generating */
    sunrealtype starter_current_a;
    sunrealtype battery_current_a; /* + charging */
    sunrealtype pack_voltage_v, pack_ocv_v, soc_frac;
    bool engine_firing;
    bool motor_saturated; /* drive at its current/power/voltage limit */
    sunrealtype fuel_g;
    /* energies since init (J): battery terminal (+ = into the pack), motor drive input, generator
     * to the bus, engine shaft work, dynamometer load resistor, rolling friction, starter */
    sunrealtype battery_energy_j, motor_energy_j, generator_energy_j, engine_energy_j,
        dyno_energy_j, rolling_energy_j, starter_energy_j;
    /* what the boards see */
    sunrealtype motor_hall_hz, engine_hall_hz, generator_hall_hz;
    uint64_t motor_hall_count, engine_hall_count; /* pulses since init */
    int32_t current_sensor_ma, pack_voltage_sensor_mv;
} hev_car_outputs_t;

typedef struct hev_car hev_car_t; /* opaque: owns the CVODE memory */

/* Defaults = data/hev/car.ini. */
void hev_car_defaults(hev_car_params_t *p);
/* Returns NULL with a reason in err on a bad parameter or solver set-up failure. */
hev_car_t *hev_car_create(const hev_car_params_t *p, const hev_car_locks_t *locks,
                          sunrealtype soc0_frac, char *err, size_t err_len);
void hev_car_destroy(hev_car_t *car);
/* Integrates dt_s with inputs held; returns 0, or a negative CVODE flag (err filled). */
int hev_car_advance(hev_car_t *car, const hev_car_inputs_t *in, sunrealtype dt_s, char *err,
                    size_t err_len);
const hev_car_outputs_t *hev_car_outputs(const hev_car_t *car);
/* Solver statistics since create. */
void hev_car_stats(const hev_car_t *car, long *steps, long *rhs_evals, long *reinits);

#endif

/* Right-hand side of the small-scale HEV plant: shaft, planetary, engine, clutch, machines,
 * battery. */
#ifndef HEV_CAR_MODEL_H
#define HEV_CAR_MODEL_H

#include <stddef.h>
#include "sim/hev/hev_car.h"

enum {
    HEV_Y_MOTOR = 0,  /* motor shaft speed (rad/s), decoupled configurations */
    HEV_Y_RING = 1,   /* ring speed (rad/s); = motor when the ring is coupled */
    HEV_Y_SUN = 2,    /* sun = generator speed (rad/s) */
    HEV_Y_ENGINE = 3, /* engine crank speed (rad/s) */
    HEV_Y_DRIVE = 4,  /* motor drive speed-loop integrator (N m) */
    HEV_Y_CHARGE = 5, /* charge put into the pack since start (C, efficiency applied) */
    HEV_Y_COUNT = 6
};

/* Quantities derived once from the parameters. */
typedef struct {
    sunrealtype vehicle_inertia_at_motor_kgm2; /* wheels + rollers + motor rotor */
    sunrealtype engine_top_omega_radps, engine_idle_frac;
    sunrealtype a_sun, b_ring; /* Z_s/(Z_s+Z_r), Z_r/(Z_s+Z_r) */
    sunrealtype capacity_c;
    sunrealtype soc0_frac;
} hev_car_derived_t;

/* Instantaneous algebraic quantities at a state (outputs and energy flows). */
typedef struct {
    sunrealtype motor_radps, vehicle_mps, carrier_radps;
    sunrealtype motor_torque_nm, engine_torque_nm, gen_torque_nm, clutch_torque_nm;
    sunrealtype dyno_force_n, rolling_force_n, dyno_load_power_w, rolling_power_w;
    sunrealtype motor_power_w, gen_bus_power_w, starter_power_w, engine_power_w;
    sunrealtype motor_current_a, gen_bus_current_a, starter_current_a, battery_current_a;
    sunrealtype pack_v, ocv_v, soc_frac, fuel_gps;
    int firing, motor_saturated;
} hev_car_aux_t;

int hev_car_derive(const hev_car_params_t *p, sunrealtype soc0, hev_car_derived_t *d, char *err,
                   size_t err_len);
void hev_car_rhs(const hev_car_params_t *p, const hev_car_derived_t *d, const hev_car_inputs_t *u,
                 const sunrealtype *y, sunrealtype *dy, hev_car_aux_t *aux);

#endif

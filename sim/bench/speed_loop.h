/* A drive's torque command in continuous time: torque mode or its own speed PI, with limits. */
#ifndef SPEED_LOOP_H
#define SPEED_LOOP_H

#include <stdbool.h>

#include <sundials/sundials_types.h>

typedef enum {
    PLANT_MODE_TORQUE = 0, /* reference in N m (motoring positive) */
    PLANT_MODE_SPEED = 1,  /* reference in rad/s, the drive's own speed PI makes the torque */
} plant_mode_t;

/* What a drive is told (held over a control step, with a first-order hold of the reference). */
typedef struct {
    plant_mode_t mode;
    sunrealtype reference;      /* N m or rad/s at time t0_s */
    sunrealtype reference_rate; /* N m/s or rad/s^2: ref(t) = reference + rate (t - t0) */
    sunrealtype t0_s;           /* when the command was given */
    sunrealtype torque_ff_nm;   /* speed mode: torque feed-forward added to the PI (CiA 402
                                   torque offset 0x60B2); 0 = none */
    sunrealtype torque_min_nm;  /* user torque window inside the machine limits */
    sunrealtype torque_max_nm;
} plant_drive_cmd_t;

/* The drive's mechanical limits and speed-loop gains. */
typedef struct {
    sunrealtype torque_max_nm; /* |T| limit (peak torque) */
    sunrealtype power_max_w;   /* |T w| limit (peak power) */
    sunrealtype
        speed_max_radps; /* |w| limit: speed references are clamped; torque mode folds back */
    sunrealtype speed_kp_nmspr;  /* speed PI: N m per rad/s */
    sunrealtype speed_ki_nmpr;   /* speed PI: N m per rad (integral gain, per s^2 of error) */
    sunrealtype inertia_ff_kgm2; /* acceleration feed-forward: + J_ff x reference rate (0 = off) */
    sunrealtype bandwidth_hz;    /* the speed-loop bandwidth the gains were tuned for */
} speed_loop_params_t;

/* The torque command and what the Jacobian needs of it. */
typedef struct {
    sunrealtype torque_nm;      /* command after limits */
    sunrealtype dtorque_domega; /* d torque / d omega (0 when limited) */
    sunrealtype dtorque_dx;     /* d torque / d integrator (0 when limited) */
    sunrealtype dx_dt;          /* speed-PI integrator derivative (N m / s) */
    sunrealtype dxdot_domega;   /* its derivative w.r.t. omega */
    bool limited;
} torque_cmd_t;

/* The first invalid field (named as in the parameter file), or NULL when the limits and gains
 * are usable: limits > 0, kp > 0, ki >= 0. */
const char *speed_loop_invalid_field(const speed_loop_params_t *p);

/* Gains from a speed-loop bandwidth: kp = J w_c, ki = kp w_c / 4 (PI zero at w_c/4), J_ff = J. */
void speed_loop_tune(speed_loop_params_t *p, sunrealtype inertia_kgm2, sunrealtype bandwidth_hz);

/* Reference at time t (first-order hold, speed references clamped to the speed limit). */
sunrealtype speed_loop_reference(const speed_loop_params_t *p, const plant_drive_cmd_t *c,
                                 sunrealtype t_s);

/* The torque command at time t for rotor speed omega and speed-PI integrator x (N m). */
torque_cmd_t speed_loop_torque(const speed_loop_params_t *p, const plant_drive_cmd_t *c,
                               sunrealtype t_s, sunrealtype omega_radps, sunrealtype x_nm);

#endif

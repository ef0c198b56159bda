/* PMSM in the d-q frame with its field-oriented current control (SPEC 3.5). */
#ifndef PMSM_H
#define PMSM_H

#include <stdbool.h>

#include <sundials/sundials_types.h>

#include "sim/bench/speed_loop.h"

typedef struct {
    int pole_pairs;            /* p: electrical speed = p x mechanical */
    sunrealtype rs_ohm;        /* stator resistance per phase */
    sunrealtype ld_h, lq_h;    /* d and q inductances */
    sunrealtype flux_wb;       /* permanent-magnet flux linkage lambda */
    sunrealtype current_max_a; /* |i_dq| limit (peak phase amplitude) */
    sunrealtype current_bw_hz; /* closed current-loop bandwidth (PI tuned kp = L w_c, ki = R w_c) */
    sunrealtype modulation_max; /* |v_dq| <= modulation_max x V_dc / sqrt(3) (SVPWM linear range) */
    speed_loop_params_t loop;   /* torque/power/speed limits and the drive's speed PI */
} pmsm_params_t;

/* One evaluation of the electrical part at the state (i_d, i_q) and rotor speed. */
typedef struct {
    sunrealtype id_ref_a, iq_ref_a; /* current references after field weakening and the limit */
    sunrealtype vd_v, vq_v;         /* applied (inverter output) voltages */
    sunrealtype did_dt, diq_dt;     /* A/s */
    sunrealtype torque_nm;          /* 1.5 p (lambda i_q + (L_d - L_q) i_d i_q) */
    sunrealtype ac_power_w;         /* 1.5 (v_d i_d + v_q i_q): power the inverter delivers */
    sunrealtype copper_loss_w;      /* 1.5 R_s (i_d^2 + i_q^2) */
    sunrealtype magnetic_energy_j;  /* 0.75 (L_d i_d^2 + L_q i_q^2) */
    sunrealtype diq_dtorque;        /* d(di_q/dt)/d(torque command), for the Jacobian */
    bool voltage_limited;
    bool current_limited;
} pmsm_eval_t;

/* 0 if the parameters are physical, else -1 with the offending name in *what. */
int pmsm_validate(const pmsm_params_t *p, const char **what);
sunrealtype pmsm_torque_constant_nmpa(const pmsm_params_t *p); /* 1.5 p lambda */
sunrealtype pmsm_current_bw_radps(const pmsm_params_t *p);

/* Electrical derivatives for torque command torque_ref_nm at DC-bus voltage v_dc_v.
 * Current loop treated analytically: with pole-zero-cancelling PI gains and decoupling
 * feed-forward the closed loop is di/dt = w_c (i* - i) while the demanded voltage is inside the
 * bus limit; beyond it the applied voltage is the demanded vector scaled to the limit (ideal
 * anti-windup) and di/dt follows the machine equations with that voltage. */
void pmsm_eval(const pmsm_params_t *p, sunrealtype id_a, sunrealtype iq_a, sunrealtype omega_radps,
               sunrealtype v_dc_v, sunrealtype torque_ref_nm, pmsm_eval_t *out);

#endif

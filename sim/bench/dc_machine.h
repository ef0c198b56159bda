/* Separately excited DC machine with an averaged 4-quadrant chopper and current loop (dyno). */
#ifndef DC_MACHINE_H
#define DC_MACHINE_H

#include <stdbool.h>

#include <sundials/sundials_types.h>

#include "sim/bench/speed_loop.h"

typedef struct {
    sunrealtype k_vspr;         /* K: back-EMF constant = torque constant (V s/rad = N m/A) */
    sunrealtype ra_ohm;         /* armature resistance */
    sunrealtype la_h;           /* armature inductance */
    sunrealtype current_max_a;  /* |i_a| limit */
    sunrealtype current_bw_hz;  /* closed armature-current-loop bandwidth */
    sunrealtype link_voltage_v; /* chopper DC link: |v_a| <= V_link (duty in [-1, 1]) */
    speed_loop_params_t loop;
} dc_machine_params_t;

typedef struct {
    sunrealtype ia_ref_a;
    sunrealtype va_v; /* averaged chopper output = duty x V_link */
    sunrealtype duty; /* in [-1, 1] */
    sunrealtype dia_dt;
    sunrealtype torque_nm; /* K i_a */
    sunrealtype copper_loss_w;
    sunrealtype dia_dtorque; /* for the Jacobian */
    bool voltage_limited;
} dc_machine_eval_t;

int dc_machine_validate(const dc_machine_params_t *p, const char **what);
sunrealtype dc_machine_current_bw_radps(const dc_machine_params_t *p);

/* Armature derivative for torque command torque_ref_nm. Same analytic current-loop treatment as
 * the PMSM: di/dt = w_c (i* - i) inside the chopper's voltage range, machine equation at the
 * clipped voltage outside it. */
void dc_machine_eval(const dc_machine_params_t *p, sunrealtype ia_a, sunrealtype omega_radps,
                     sunrealtype torque_ref_nm, dc_machine_eval_t *out);

#endif

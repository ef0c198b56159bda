/* Bench shaft: two rotors coupled by torsional stiffness and damping, or one rigid rotor. */
#ifndef SHAFT_H
#define SHAFT_H

#include <stdbool.h>

#include <sundials/sundials_types.h>

typedef struct {
    bool rigid;                    /* true: one rotor with the summed inertia, no twist */
    sunrealtype inertia_dm_kgm2;   /* rotor 1: DM + half the coupling */
    sunrealtype inertia_dyno_kgm2; /* rotor 2: dyno + half the coupling */
    sunrealtype viscous_dm_nmspr;  /* B_DM, N m per rad/s */
    sunrealtype viscous_dyno_nmspr;
    sunrealtype stiffness_nmpr; /* k, N m/rad */
    sunrealtype damping_nmspr;  /* c, N m s/rad */
} shaft_params_t;

typedef struct {
    sunrealtype dw_dm_dt, dw_dyno_dt, dtwist_dt;
    sunrealtype shaft_torque_nm; /* k theta + c (w1 - w2): transmitted from DM to dyno */
    sunrealtype viscous_loss_w;  /* B1 w1^2 + B2 w2^2 */
    sunrealtype damping_loss_w;  /* c (w1 - w2)^2 */
    sunrealtype stored_j;        /* rotor kinetic + spring potential energy */
} shaft_eval_t;

int shaft_validate(const shaft_params_t *p, const char **what);
sunrealtype shaft_total_inertia_kgm2(const shaft_params_t *p);

/* Torques: DM and dyno electromagnetic torques, each positive in the direction of rotation
 * (motoring). In the rigid case omega_dyno is ignored (= omega_dm) and twist stays 0. */
void shaft_eval(const shaft_params_t *p, sunrealtype torque_dm_nm, sunrealtype torque_dyno_nm,
                sunrealtype omega_dm_radps, sunrealtype omega_dyno_radps, sunrealtype twist_rad,
                shaft_eval_t *out);

#endif

/* Brake controller (SPEC 3.3): I-curve front/rear split, regen limit, low-speed fade, friction. */
#ifndef BRAKE_SPLIT_H
#define BRAKE_SPLIT_H

#include <stdbool.h>

#include "common/base/core_error.h"

typedef enum {
    BRAKE_POLICY_SPLIT = 0,       /* the brake controller: I curve, regen limit, fade */
    BRAKE_POLICY_ALL_REGEN = 1,   /* the DM does all braking (the "without braking model" runs) */
    BRAKE_POLICY_NONE = 2,        /* no regeneration: all braking by friction */
    BRAKE_POLICY_REGEN_SHARE = 3, /* FASTSim's model: no axle split, the share (and the regen
                                   * limit and fade) of the whole demand regenerates */
} brake_policy_t;

/* How the drivetrain efficiency eta relates motor and wheel power (docs/physics.md). */
typedef enum {
    DRIVETRAIN_LAW_SOURCE = 0, /* the source's: T_w = eta G T_DM both ways (regen creates energy) */
    DRIVETRAIN_LAW_PHYSICAL = 1, /* motoring P_w = eta P_m, regenerating P_m = eta P_w */
} drivetrain_law_t;

/* Optional limit on the share of the braking demand that may be regenerated, by vehicle speed. */
typedef enum {
    REGEN_SHARE_NONE = 0,     /* no limit (share 1) */
    REGEN_SHARE_TABLE = 1,    /* share against vehicle speed, linear, held beyond the ends */
    REGEN_SHARE_LOGISTIC = 2, /* FASTSim: max_regen / (1 + a exp(-b (mph + 1))) */
} regen_share_mode_t;

#define BRAKE_SHARE_TABLE_MAX 8

typedef struct {
    regen_share_mode_t mode;
    unsigned char count;                    /* table points */
    float speed_mps[BRAKE_SHARE_TABLE_MAX]; /* increasing */
    float share[BRAKE_SHARE_TABLE_MAX];     /* 0 .. 1 */
    float max_regen;                        /* logistic: top share (0 .. 1) */
    float regen_a;                          /* logistic: a (> 0; FASTSim 500) */
    float regen_b_per_mph;                  /* logistic: b (1/mph; FASTSim 0.99) */
} regen_share_t;

typedef struct {
    brake_policy_t policy;
    drivetrain_law_t law; /* how eta refers braking torques between wheels and motor */
    regen_share_t share;  /* limit on the regenerated share of the braking demand */
    float mass_kg;
    float gravity_mps2;
    float wheelbase_m;   /* L */
    float cg_height_m;   /* h_g */
    float cg_to_front_m; /* L_a (L_b = L - L_a) */
    float wheel_radius_m;
    float gear_ratio;
    float drivetrain_eff;
    float regen_limit_nm;        /* most negative DM torque allowed for regen (< 0), at the motor */
    float regen_cutoff_radps;    /* below this motor speed no regeneration at all */
    float regen_fade_band_radps; /* regen ramps from 0 at the cutoff to full at cutoff + band */
} brake_params_t;

typedef struct {
    bool active;                   /* the needed DM torque is negative: the controller acts */
    float decel_g;                 /* j: braking deceleration in g from the needed torque */
    float front_force_n;           /* I-curve front share F_bf */
    float rear_force_n;            /* I-curve rear share F_br */
    float regen_torque_nm;         /* DM (motor-shaft) torque the regen share asks for (<= 0) */
    float friction_front_wheel_nm; /* front friction torque at the wheels (>= 0, resisting) */
    float friction_rear_wheel_nm;  /* rear friction torque at the wheels (>= 0) */
    float friction_motor_nm;       /* total friction referred to the motor shaft: /(eta G) */
} brake_split_t;

core_err_t brake_validate(const brake_params_t *p);

/* Ideal (I-curve) split of a total braking force j W: F_bf = j W (L_b + h_g j)/L,
 * F_br = j W (L_a - h_g j)/L. decel_g >= 0. */
void brake_ideal_split(const brake_params_t *p, float decel_g, float *front_force_n,
                       float *rear_force_n);

/* Regen availability factor in [0, 1] at motor speed |omega| (0 at or below the cutoff). */
float brake_regen_fade(const brake_params_t *p, float omega_motor_radps);

/* Wheel torque per motor torque while braking: eta G (source law) or G / eta (physical). */
float brake_wheel_per_motor(const brake_params_t *p);

/* Share of the braking demand that may be regenerated at vehicle speed |v| (1 without a limit). */
float brake_regen_share(const brake_params_t *p, float speed_mps);

/* Splits the DM torque the speed trace needs (SPEC 3.1 T_DM_expected, or its physical-law form).
 * When it is >= 0 nothing is active and all outputs are zero except regen_torque_nm = 0.
 * Policies split and regen-share also cap regen at the speed-dependent share of the demand. */
brake_split_t brake_split(const brake_params_t *p, float dm_torque_needed_nm,
                          float omega_motor_radps);

#endif

/* Motor (+ inverter) efficiency map over speed and torque: a grid, bilinear, held at the edges. */
#ifndef MOTOR_MAP_H
#define MOTOR_MAP_H

#include "common/base/core_error.h"

#define MOTOR_MAP_MAX_SPEEDS 24
#define MOTOR_MAP_MAX_TORQUES 24

/* eff[i][j] at speed_radps[i] and torque_nm[j], both axes strictly increasing, speeds >= 0.
 * A torque axis that starts at >= 0 holds one quadrant: it is looked up with |T| for both
 * motoring and generating; an axis with negative torques is looked up with the signed torque. */
typedef struct {
    unsigned char speed_count; /* 0 = no map */
    unsigned char torque_count;
    float speed_radps[MOTOR_MAP_MAX_SPEEDS];
    float torque_nm[MOTOR_MAP_MAX_TORQUES];
    float eff[MOTOR_MAP_MAX_SPEEDS][MOTOR_MAP_MAX_TORQUES]; /* (0, 1] */
} motor_map_t;

/* CORE_OK; CORE_ERR_PARAM for counts below 2 or above the maxima, an efficiency outside (0, 1]
 * or a negative speed; CORE_ERR_ORDER for an axis that does not strictly increase. */
core_err_t motor_map_validate(const motor_map_t *m);

/* Efficiency at motor speed |omega| and torque T: bilinear inside the grid, held at its edges. */
float motor_map_eff(const motor_map_t *m, float omega_radps, float torque_nm);

#endif

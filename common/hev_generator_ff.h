/* Generator current that holds an engine torque through the drivetrain (ring locked or free). */
#ifndef HEV_GENERATOR_FF_H
#define HEV_GENERATOR_FF_H

#include "hev_drivetrain.h"

/* Engine crank torque (N m) -> carrier torque -> ideal sun reaction -> generator current (A, >= 0). */
float hev_generator_current_for_engine_torque(const hev_drivetrain_t *d, float engine_torque_nm);
/* Inverse: engine crank torque that a generator current reacts. */
float hev_engine_torque_for_generator_current(const hev_drivetrain_t *d, float current_a);

#endif

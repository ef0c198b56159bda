/* Generator current that holds an engine torque through the drivetrain (ring locked or free). */
#ifndef HEV_GENERATOR_FF_H
#define HEV_GENERATOR_FF_H

#include "common/hev/hev_drivetrain.h"

/* Engine crank torque (uN m) -> carrier torque -> ideal sun reaction -> generator current (mA, >=
 * 0, clipped at the generator's maximum). */
int32_t hev_generator_current_ma_for_engine_torque(const hev_drivetrain_fix_t *k,
                                                   int32_t engine_torque_unm);
/* Inverse: engine crank torque that a generator current reacts. */
float hev_engine_torque_for_generator_current(const hev_drivetrain_t *d, float current_a);

#endif

/* All-electric strategy: motor speed set-point from the reference, engine and generator off. */
#include "common/hev/strategy_electric.h"

void strategy_electric_step(const hev_strategy_in_t *in, hev_strategy_out_t *out)
{
    out->motor_speed_cmd_rpm = in->ref_motor_rpm;
    out->engine_on = false;
    out->engine_speed_cmd_rpm = 0;
    out->engine_power_mw = HEV_ENGINE_IDLE;
    out->engine_op_speed_rpm = 0;
    out->generator_reacts = false;
    out->phase = 0;
}

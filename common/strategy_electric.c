/* All-electric strategy: motor speed set-point from the reference, engine and generator off. */
#include "strategy_electric.h"

void strategy_electric_step(const hev_drivetrain_t *d, const hev_strategy_in_t *in,
                            hev_strategy_out_t *out)
{
    out->motor_speed_cmd_rpm = hev_motor_rpm_from_mps(d, in->ref_speed_mps);
    out->engine_on = false;
    out->engine_speed_cmd_rpm = 0.0f;
    out->throttle_frac = 0.0f;
    out->generator_current_cmd_a = 0.0f;
    out->phase = 0;
}

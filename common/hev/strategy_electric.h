/* All-electric strategy: the motor alone follows the reference; engine and generator stay off. */
#ifndef STRATEGY_ELECTRIC_H
#define STRATEGY_ELECTRIC_H

#include "common/hev/hev_drivetrain.h"
#include "common/hev/hev_strategy.h"

void strategy_electric_step(const hev_strategy_in_t *in, hev_strategy_out_t *out);

#endif

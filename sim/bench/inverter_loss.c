/* Inverter / converter loss model (docs/bench-sim.md). */
#include "sim/bench/inverter_loss.h"

#include <math.h>

int inverter_loss_validate(const inverter_loss_params_t *p, const char **what)
{
    const char *bad = NULL;
    if (!(p->const_w >= 0.0))
        bad = "const_w";
    else if (!(p->linear_w_per_a >= 0.0))
        bad = "linear_w_per_a";
    else if (!(p->square_ohm >= 0.0))
        bad = "square_ohm";
    else if (!(p->standby_w >= 0.0))
        bad = "standby_w";
    if (what)
        *what = bad;
    return bad ? -1 : 0;
}

sunrealtype inverter_loss_w(const inverter_loss_params_t *p, sunrealtype current_a)
{
    sunrealtype i = fabs(current_a);
    return p->const_w + p->linear_w_per_a * i + p->square_ohm * i * i + p->standby_w;
}

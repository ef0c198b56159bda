/* Inverter / converter loss model: constant + current-proportional + current-squared, and standby.
 */
#ifndef INVERTER_LOSS_H
#define INVERTER_LOSS_H

#include <sundials/sundials_types.h>

typedef struct {
    sunrealtype const_w; /* P0: gate drive, fans, switching at zero current (while enabled) */
    sunrealtype linear_w_per_a; /* P1: device threshold voltages x current (V = W/A) */
    sunrealtype square_ohm;     /* P2: on-state resistances x current^2 */
    sunrealtype standby_w;      /* control electronics, drawn always */
} inverter_loss_params_t;

int inverter_loss_validate(const inverter_loss_params_t *p, const char **what);

/* Loss at current amplitude |i| (A): P0 + P1 |i| + P2 i^2 + standby. */
sunrealtype inverter_loss_w(const inverter_loss_params_t *p, sunrealtype current_a);

#endif

/* DC source of the DM drive (battery emulator): programmable voltage, bidirectional, metered. */
#ifndef DC_SOURCE_H
#define DC_SOURCE_H

#include <sundials/sundials_types.h>

typedef struct {
    sunrealtype voltage_v; /* programmed output voltage (regulated: zero output impedance) */
    sunrealtype
        voltage_max_v; /* range of the emulator; a programmed voltage beyond it is refused */
} dc_source_params_t;

typedef struct {
    sunrealtype voltage_v; /* measured terminal voltage */
    sunrealtype current_a; /* measured current, positive out of the source (discharge) */
    sunrealtype power_w;   /* positive = source delivers, negative = it absorbs (regen) */
} dc_source_meter_t;

int dc_source_validate(const dc_source_params_t *p, const char **what);
/* Meter reading when the drive draws power_w from the source at the programmed voltage. */
dc_source_meter_t dc_source_meter(const dc_source_params_t *p, sunrealtype power_w);

#endif

/* Plant model of the 6-cell NiMH pack: tabulated OCV and resistance (ADVISOR ESS_NIMH6), terminal
 * voltage. */
#ifndef HEV_BATTERY_H
#define HEV_BATTERY_H

#include <sundials/sundials_types.h>

typedef struct {
    int cells;                /* 6 */
    sunrealtype capacity_mah; /* 1200 */
    sunrealtype charge_eff;   /* coulombic efficiency on charge, 0.905 (ADVISOR) */
    sunrealtype
        resistance_scale; /* x the ADVISOR 6.5 Ah module table per 6 cells (6.5/1.2 for 1.2 Ah) */
} hev_battery_params_t;

/* Open-circuit voltage of the pack at soc (linear interpolation of the measured table; clamped). */
sunrealtype hev_battery_ocv_v(const hev_battery_params_t *p, sunrealtype soc_frac);
/* Internal resistance (ohm) for discharge (charging = 0) or charge (charging = 1). */
sunrealtype hev_battery_resistance_ohm(const hev_battery_params_t *p, sunrealtype soc_frac,
                                       int charging);

#endif

/* Nitro engine calibration the controller uses: full-throttle torque curve, friction, throttle for
 * a torque. */
#ifndef HEV_ENGINE_MAP_H
#define HEV_ENGINE_MAP_H

#include <stdint.h>

#include "common/base/core_error.h"
#include "common/base/fix_math.h"

/* Indicated torque T_ind = thr_eff * peak_torque_nm * (1 - (w / top_omega)^2),
 * thr_eff = idle_frac + (1 - idle_frac) * throttle; friction T_f = c0 + c1 * w.
 * top_omega and idle_frac are derived by hev_engine_map_init() so that the unloaded engine settles
 * at idle_speed_rpm with throttle 0 and at top_speed_rpm with throttle 1. */
typedef struct {
    float peak_torque_nm;       /* scale of the indicated torque curve */
    float friction_nm;          /* c0 */
    float friction_nms_per_rad; /* c1 */
    float idle_speed_rpm;       /* unloaded, throttle 0 (source: about 8,000 rpm) */
    float top_speed_rpm;        /* unloaded, throttle 1 (source: about 30,000 rpm) */
    /* derived */
    float top_omega_radps;
    float idle_frac;
    float inv_top_omega_s;   /* 1 / top_omega_radps */
    float inv_throttle_span; /* 1 / (1 - idle_frac) */
} hev_engine_map_t;

/* The map in fixed point for the control step (torque in uN m, speed in rpm, throttle per mille).
 */
typedef struct {
    int32_t peak_unm;
    int32_t friction_unm;
    fix_q16_t friction_unm_per_rpm;
    fix_q16_t top_q15_per_rpm;  /* 32768 / top speed in rpm: n / N_top in Q15 */
    fix_q16_t peak_unm_per_q15; /* peak_unm / 32768 */
    fix_q16_t span_permille;    /* 1000 / (1 - idle_frac) */
    int32_t idle_span_permille; /* 1000 idle_frac / (1 - idle_frac) */
} hev_engine_map_fix_t;

/* hev_engine_torque_unm_from_power() clips the power here */
#define HEV_ENGINE_POWER_MAX_MW 200000

core_err_t hev_engine_map_init(hev_engine_map_t *m);
/* The fixed-point form of an initialised map; CORE_ERR_PARAM when its products would leave int32.
 */
core_err_t hev_engine_map_fix(const hev_engine_map_t *m, hev_engine_map_fix_t *k);
/* Throttle 0..1 that gives net shaft torque torque_nm at omega (clamped): the float reference of
 * the fixed-point map below (tests). */
float hev_engine_map_throttle(const hev_engine_map_t *m, float torque_nm, float omega_radps);
/* The same in fixed point for the control step: throttle 0..1000 per mille for a net torque
 * (uN m) at a speed (rpm); within 2 per mille of the float version (worst measured 1.04, near the
 * top speed where the curve is small; tests/unit/test_fix_math.c). */
uint16_t hev_engine_map_throttle_permille(const hev_engine_map_fix_t *k, int32_t torque_unm,
                                          int32_t speed_rpm);

/* The speed-dependent half of it (the control step solves the two halves in different steps):
 * the full-throttle curve and the friction at one speed. */
typedef struct {
    int32_t full_unm; /* peak (1 - (n / N_top)^2) */
    int32_t loss_unm; /* friction + viscous friction x n */
} hev_engine_curve_t;
hev_engine_curve_t hev_engine_map_curve(const hev_engine_map_fix_t *k, int32_t speed_rpm);
/* The throttle for a net torque on that curve: hev_engine_map_throttle_permille(k, t, n) =
 * hev_engine_map_throttle_at(k, hev_engine_map_curve(k, n), t). */
uint16_t hev_engine_map_throttle_at(const hev_engine_map_fix_t *k, hev_engine_curve_t c,
                                    int32_t torque_unm);
/* Torque (uN m) that delivers power_mw (0..HEV_ENGINE_POWER_MAX_MW) at speed_rpm (>= 1). */
int32_t hev_engine_torque_unm_from_power(int32_t power_mw, int32_t speed_rpm);

#endif

/* Nitro engine calibration the controller uses: full-throttle torque curve, friction, throttle for a torque. */
#ifndef HEV_ENGINE_MAP_H
#define HEV_ENGINE_MAP_H

#include "core_error.h"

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
    float inv_top_omega_s;      /* 1 / top_omega_radps */
    float inv_throttle_span;    /* 1 / (1 - idle_frac) */
} hev_engine_map_t;

core_err_t hev_engine_map_init(hev_engine_map_t *m);
/* Net shaft torque at omega with throttle 0..1 (engine running). */
float hev_engine_map_torque_nm(const hev_engine_map_t *m, float throttle_frac, float omega_radps);
/* Throttle 0..1 that gives net shaft torque torque_nm at omega (clamped). */
float hev_engine_map_throttle(const hev_engine_map_t *m, float torque_nm, float omega_radps);

#endif

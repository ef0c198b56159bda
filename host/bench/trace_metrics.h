/* Run metrics from a trace: torque extremes, speed error, EPA tolerance, SAE J2951 drive quality. */
#ifndef TRACE_METRICS_H
#define TRACE_METRICS_H

#include <stddef.h>
#include <stdint.h>

#include "common/vehicle/vehicle.h"

#define TRACE_EPA_BAND_MPS 0.89408 /* 2 mph */
#define TRACE_EPA_WINDOW_S 1.0

/* SAE J2951 (2011) drive-quality ratings, driven (D) against target (T), in percent except
 * RMSSE. Cycle energy CE = integral of positive tractive power (road load + m_e a) v, with
 * m_e = J_ew / r^2 (the equivalent mass of SPEC 2.2); IW the positive inertial work. */
typedef struct {
    double er_pct;    /* energy rating (CE_D - CE_T) / CE_T */
    double dr_pct;    /* distance rating */
    double eer_pct;   /* energy economy rating 1 - (D_D/CE_D)/(D_T/CE_T) */
    double ascr_pct;  /* absolute speed change rating: integral of |a| */
    double iwr_pct;   /* inertial work rating */
    double rmsse_kmh; /* root-mean-square speed error */
} j2951_t;

typedef struct {
    double speed_error_rms_mps, speed_error_max_mps;
    uint32_t epa_excursions;  /* runs of samples outside the +-2 mph / +-1 s envelope */
    double epa_excursion_s;   /* their total duration */
    j2951_t j2951;
} speed_metrics_t;

/* t, target and driven speeds at n >= 3 non-uniform or uniform instants. */
void speed_metrics_compute(const vehicle_params_t *v, const double *t_s, const double *target_mps,
                           const double *driven_mps, size_t n, speed_metrics_t *out);

/* Pieces, exposed for tests: the EPA envelope test and J2951's cycle energy and distance. */
uint32_t epa_excursions(const double *t_s, const double *target_mps, const double *driven_mps,
                        size_t n, double *excursion_s);
void j2951_compute(const vehicle_params_t *v, const double *t_s, const double *target_mps,
                   const double *driven_mps, size_t n, j2951_t *out);

#endif

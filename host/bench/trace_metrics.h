/* Run metrics from a trace: torque extremes, speed error, EPA tolerance, SAE J2951 drive quality.
 */
#ifndef TRACE_METRICS_H
#define TRACE_METRICS_H

#include <stdbool.h>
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
    uint32_t epa_excursions; /* runs of samples outside the +-2 mph / +-1 s envelope */
    double epa_excursion_s;  /* their total duration */
    j2951_t j2951;
} speed_metrics_t;

/* t, target and driven speeds at n >= 3 non-uniform or uniform instants. */
void speed_metrics_compute(const vehicle_params_t *v, const double *t_s, const double *target_mps,
                           const double *driven_mps, size_t n, speed_metrics_t *out);

/* The same metrics sample by sample, in memory bounded independent of the run's length: only
 * the samples within the EPA window (+-1 s) of the sample being judged are kept (a few hundred
 * at 10 ms), the J2951 and error sums run on. Identical, bit for bit, to speed_metrics_compute
 * over the whole arrays: the same sums in the same order (tests/unit/test_speed_stream.c). */
typedef struct {
    double t_s, target_mps, driven_mps;
} speed_point_t;

typedef struct {
    double ce_j, iw_j, distance_m, asc_mps;
} j2951_sums_t;

typedef struct {
    const vehicle_params_t *vehicle;
    size_t n;        /* samples added */
    double e2, emax; /* sum of squared speed errors, largest |error| */
    j2951_sums_t target, driven;
    speed_point_t prev;
    /* EPA window: samples base .. base + len - 1 (absolute indices) in buf */
    speed_point_t *buf;
    size_t cap, base, len;
    size_t next, lo, hi; /* the next sample to judge; its window's first and last sample */
    uint32_t runs;
    bool outside_prev, oom;
    double excursion_s;
} speed_stream_t;

void speed_stream_init(speed_stream_t *s, const vehicle_params_t *v);
/* One sample, in time order. 0, or -1 when out of memory (the stream then ignores the rest). */
int speed_stream_add(speed_stream_t *s, double t_s, double target_mps, double driven_mps);
/* The metrics of everything added (all zero below 3 samples, as speed_metrics_compute). */
void speed_stream_finish(speed_stream_t *s, speed_metrics_t *out);
void speed_stream_free(speed_stream_t *s);

/* Pieces, exposed for tests: the EPA envelope test and J2951's cycle energy and distance. */
uint32_t epa_excursions(const double *t_s, const double *target_mps, const double *driven_mps,
                        size_t n, double *excursion_s);
void j2951_compute(const vehicle_params_t *v, const double *t_s, const double *target_mps,
                   const double *driven_mps, size_t n, j2951_t *out);

#endif

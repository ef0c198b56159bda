/* Run statistics of a bench run, gathered as a sink: torque extremes, speed metrics, energies. */
#ifndef BENCH_STATS_H
#define BENCH_STATS_H

#include <stdbool.h>
#include <stddef.h>

#include "host/bench/trace_metrics.h"
#include "host/sink/sample_sink.h"

typedef struct {
    double consumed_wh, recovered_wh, net_wh, friction_wh;
    double max_dm, min_dm, max_dyno, min_dyno;
    double min_speed_mps;  /* lowest bench speed: negative = the bench ran backwards */
    double dm_saturated_s; /* time the DM sat at its peak torque (the cycle needs more) */
    speed_metrics_t speed;
    double dyno_wh, pmsm_cu_wh, inverter_wh, viscous_wh, damping_wh, stored_wh, residual_wh,
        residual_pct;
} bench_results_t;

/* The speed metrics run as a stream (trace_metrics.h): memory bounded by the samples of the
 * EPA window, whatever the run's length. */
typedef struct {
    const vehicle_params_t *vehicle;
    double dm_peak_nm;
    bench_results_t r;
    speed_stream_t speed;
    bool have_prev, prev_saturated, oom;
    float prev_t_s; /* float, as the samples carry it */
    bench_sample_t last;
} bench_stats_t;

void bench_stats_init(bench_stats_t *b, const vehicle_params_t *v, double dm_peak_nm);
sample_sink_t bench_stats_bind(bench_stats_t *b);
/* Completes the results from the samples (speed metrics, ledger closure from the last sample's
 * meter). 0, or -1 (out of memory while collecting). */
int bench_stats_finish(bench_stats_t *b);
void bench_stats_free(bench_stats_t *b);

#endif

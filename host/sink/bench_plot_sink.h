/* The PNG plots of a bench run as a sink: a decimated series kept in memory, gnuplot at close. */
#ifndef BENCH_PLOT_SINK_H
#define BENCH_PLOT_SINK_H

#include <stdbool.h>
#include <stddef.h>

#include "host/sink/sample_sink.h"

/* Points per plotted line: two per pixel column of the 1000-pixel-wide figures. */
#define BENCH_PLOT_POINTS 2000

typedef struct {
    float t_s, speed_ref_mps, speed_mps, dm_nm, dyno_nm, regen_nm, front_nm, rear_nm;
} bench_plot_point_t;

typedef struct {
    char dir[4096], title[256];
    unsigned long every; /* keep every N-th sample */
    unsigned long seen;
    bench_plot_point_t *pts;
    size_t n, cap;
    bench_sample_t last; /* the energy bars come from the last sample */
    bool have_last;
} bench_plot_sink_t;

/* expected_samples: how many samples the run will hand out (sets the decimation). 0 or -1. */
int bench_plot_sink_open(bench_plot_sink_t *p, const char *dir, const char *title,
                         size_t expected_samples);
/* close() draws speed.png, torque.png, braking.png and energy.png into dir; a plot that fails
 * is reported on stderr and skipped (gnuplot missing is not a run failure). */
sample_sink_t bench_plot_sink_bind(bench_plot_sink_t *p);

#endif

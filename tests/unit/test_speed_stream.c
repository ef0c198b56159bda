/* The streamed speed metrics equal the whole-array ones bit for bit, in memory bounded by the EPA
 * window. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "host/bench/trace_metrics.h"
#include "host/files/vehicle_file.h"

static vehicle_params_t vehicle;

static int setup(void **state)
{
    (void)state;
    char err[256];
    return vehicle_load("data/vehicles/bench_a.ini", &vehicle, err, sizeof err);
}

static uint32_t rng = 12345;
static double urand(void) /* 0..1, deterministic */
{
    rng = rng * 1103515245u + 12345u;
    return (double)((rng >> 8) & 0xFFFFFF) / (double)0x1000000;
}

/* n samples: times in steps of step_s (jittered when jitter), a target with bursts of
 * acceleration, a driven speed that leaves the +-2 mph band now and then. */
static void make_run(size_t n, double step_s, bool jitter, double *t, double *ref, double *drv)
{
    double time = 0.0, v = 0.0, lag = 0.0;
    for (size_t i = 0; i < n; i++) {
        t[i] = (double)(float)time; /* the samples carry float times */
        double a = sin(0.05 * time) * 2.0 + (urand() - 0.5);
        v = fmax(0.0, v + a * step_s);
        ref[i] = (double)(float)v;
        lag += (v - lag) * 0.3;
        drv[i] = lag + (urand() < 0.02 ? (urand() - 0.5) * 6.0 : 0.0);
        double dt = step_s;
        if (jitter)
            dt *= urand() < 0.01 ? 150.0 : 0.5 + urand(); /* gaps beyond the 1 s window too */
        time += dt;
    }
}

static void assert_same(const speed_metrics_t *a, const speed_metrics_t *b, size_t n)
{
    if (a->speed_error_rms_mps != b->speed_error_rms_mps ||
        a->speed_error_max_mps != b->speed_error_max_mps ||
        a->epa_excursions != b->epa_excursions || a->epa_excursion_s != b->epa_excursion_s ||
        a->j2951.er_pct != b->j2951.er_pct || a->j2951.dr_pct != b->j2951.dr_pct ||
        a->j2951.eer_pct != b->j2951.eer_pct || a->j2951.ascr_pct != b->j2951.ascr_pct ||
        a->j2951.iwr_pct != b->j2951.iwr_pct || a->j2951.rmsse_kmh != b->j2951.rmsse_kmh)
        fail_msg("n = %zu: stream differs: rms %.17g/%.17g exc %u/%u %.17g/%.17g ER %.17g/%.17g "
                 "RMSSE %.17g/%.17g",
                 n, a->speed_error_rms_mps, b->speed_error_rms_mps, a->epa_excursions,
                 b->epa_excursions, a->epa_excursion_s, b->epa_excursion_s, a->j2951.er_pct,
                 b->j2951.er_pct, a->j2951.rmsse_kmh, b->j2951.rmsse_kmh);
}

static void check(size_t n, double step_s, bool jitter, size_t *cap_out, uint32_t *exc_out)
{
    double *t = malloc((n + 1) * sizeof *t), *ref = malloc((n + 1) * sizeof *ref),
           *drv = malloc((n + 1) * sizeof *drv);
    assert_non_null(t);
    make_run(n, step_s, jitter, t, ref, drv);
    speed_metrics_t whole, streamed;
    speed_metrics_compute(&vehicle, t, ref, drv, n, &whole);
    speed_stream_t s;
    speed_stream_init(&s, &vehicle);
    for (size_t i = 0; i < n; i++)
        assert_int_equal(speed_stream_add(&s, t[i], ref[i], drv[i]), 0);
    speed_stream_finish(&s, &streamed);
    assert_same(&streamed, &whole, n);
    if (cap_out)
        *cap_out = s.cap;
    if (exc_out)
        *exc_out = whole.epa_excursions;
    speed_stream_free(&s);
    free(t);
    free(ref);
    free(drv);
}

static void stream_equals_whole_arrays(void **state)
{
    (void)state;
    for (size_t n = 0; n < 12; n++)
        check(n, 0.01, false, NULL, NULL);
    uint32_t exc = 0, total = 0;
    check(20000, 0.01, false, NULL, &exc);
    total += exc;
    check(20000, 0.1, true, NULL, &exc);
    total += exc;
    check(5000, 0.0025, true, NULL, &exc);
    total += exc;
    check(3000, 1.5, false, NULL, &exc); /* samples further apart than the window */
    total += exc;
    assert_true(total > 10); /* the runs do leave the band: the envelope code is exercised */
}

/* Memory: the window's samples only. 10 h at 10 ms (3.6 million samples) keeps at most a
 * few hundred. */
static void stream_memory_is_bounded(void **state)
{
    (void)state;
    speed_stream_t s;
    speed_stream_init(&s, &vehicle);
    size_t n = 3600000;
    for (size_t i = 0; i < n; i++) {
        double t = (double)(float)(0.01 * (double)i);
        double v = 10.0 + 5.0 * sin(0.01 * t);
        assert_int_equal(speed_stream_add(&s, t, v, v + 0.1), 0);
    }
    speed_metrics_t m;
    speed_stream_finish(&s, &m);
    assert_true(s.cap <= 1024);
    assert_int_equal(m.epa_excursions, 0);
    assert_true(fabs(m.speed_error_rms_mps - 0.1) < 1e-9);
    speed_stream_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(stream_equals_whole_arrays),
        cmocka_unit_test(stream_memory_is_bounded),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}

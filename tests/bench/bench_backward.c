/* Benchmark: backward (quasi-static) calculation throughput in whole UDDS cycles per second. */
#include <stdio.h>
#include <time.h>

#include "common/vehicle/backward_run.h"
#include "host/files/cycle_file.h"
#include "host/files/vehicle_file.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run(const char *vehicle_name, const char *cycle_name)
{
    char err[512];
    vehicle_params_t v;
    cycle_data_t d;
    if (vehicle_load(vehicle_name, &v, err, sizeof err) ||
        cycle_load(cycle_name, &d, err, sizeof err)) {
        fprintf(stderr, "bench_backward: %s\n", err);
        return 1;
    }
    backward_summary_t s;
    double sink = 0.0;
    long runs = 0;
    /* Best of 5 rounds of >= 0.3 s each: the least disturbed figure on a shared machine. */
    double best = 0.0;
    for (int round = 0; round < 5; round++) {
        long n = 0;
        double t0 = now_s(), t1;
        do {
            for (int k = 0; k < 100; k++) {
                backward_run(&v, &d.cycle, NULL, NULL, &s);
                sink += (double)s.ledger.consumed_j.sum;
            }
            n += 100;
            t1 = now_s();
        } while (t1 - t0 < 0.3);
        double rate = (double)n / (t1 - t0);
        if (rate > best)
            best = rate;
        runs += n;
    }
    printf("backward %-9s %-6s %u steps/cycle: %.0f cycles/s (%.1f us per cycle, %.1f ns per step; "
           "best of 5 rounds, %ld runs, checksum %.3g)\n",
           vehicle_name, cycle_name, s.steps, best, 1e6 / best, 1e9 / best / s.steps, runs, sink);
    cycle_free(&d);
    return 0;
}

int main(void)
{
    int rc = run("bench_a", "udds");
    rc |= run("bench_b", "udds");
    rc |= run("ev_compact", "udds");
    printf("target: >= 20000 UDDS/s on one core (NREL FASTSim-2 publishes ~1.4 ms per UDDS)\n");
    return rc;
}

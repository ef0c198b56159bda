/* Benchmark of the small-scale HEV: plant + VCU over UDDS scaled to 10 mph (x real time), VCU step
 * cost. */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "host/files/cycle_file.h"
#include "host/hev/hev_run.h"
#include "common/base/units.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_config(vcu_config_t config, const char *name, const drive_cycle_t *cycle)
{
    hev_run_config_t c;
    hev_run_defaults(&c, config);
    hev_run_sync_drivetrain(&c);
    c.cycle = cycle;
    c.soc0_frac = config == VCU_CONFIG_SPLIT ? 0.52 : (config == VCU_CONFIG_SERIES ? 0.45 : 0.7);
    hev_run_summary_t s;
    char err[512];
    double best = 0.0, wall = 0.0;
    for (int rep = 0; rep < 3; rep++) { /* best of three: the VM is shared */
        if (hev_run(&c, NULL, NULL, &s, err, sizeof err) != 0) {
            fprintf(stderr, "bench_hev_sim: %s: %s\n", name, err);
            return 1;
        }
        if (s.realtime_ratio > best) {
            best = s.realtime_ratio;
            wall = s.wall_s;
        }
    }
    printf("hev sim %-8s UDDS@10mph %6.0f s simulated in %.3f s wall: %6.0fx real time "
           "(%ld CVODE steps, %.2f per 10 ms control step, %ld re-inits)\n",
           name, s.duration_s + c.rest_s, wall, best, s.solver_steps,
           (double)s.solver_steps / ((s.duration_s + c.rest_s) / c.dt_s), s.solver_reinits);
    return 0;
}

/* Realistic, varying split-configuration inputs for step j. */
static void vcu_bench_inputs(const vcu_coef_t *k, long j, vcu_inputs_t *in)
{
    in->ref_speed_mmps = 2000 + 1500 * (int32_t)((j >> 10) & 3);
    in->motor_speed_rpm =
        (uint16_t)hev_motor_rpm_from_mmps(&k->drivetrain, in->ref_speed_mmps * 99 / 100);
    in->engine_speed_rpm = (uint16_t)(12000 + (j & 255));
    in->generator_speed_rpm = 9000;
    in->pack_current_ma = -800 + (int32_t)(j & 1023);
}

/* VCU step cost on the host: a split-configuration step with realistic, varying inputs. Then the
 * mean per rate-group slot (vcu.h VCU_TICK_*), each call timed on its own with the cost of an
 * empty timing pair subtracted: the slots, not the mean, bound the step on the ATmega328P. */
static int bench_vcu_step(void)
{
    vcu_params_t p;
    vcu_defaults(&p, VCU_CONFIG_SPLIT);
    vcu_coef_t k;
    if (vcu_compile(&p, &k) != CORE_OK) {
        fprintf(stderr, "bench_hev_sim: vcu_compile failed\n");
        return 1;
    }
    vcu_state_t s;
    vcu_init(&s, &k, 520000, 0);
    vcu_inputs_t in = {0};
    in.run = true;
    in.pack_voltage_mv = 7600;
    vcu_outputs_t out;
    const long n = 5000000;
    double sink = 0.0;
    double t0 = now_s();
    for (long j = 0; j < n; j++) {
        vcu_bench_inputs(&k, j, &in);
        vcu_step(&s, &k, &in, 10000, &out);
        sink += (double)out.motor_speed_cmd_rpm + (double)out.generator_duty_permille;
    }
    double dt = now_s() - t0;
    printf("vcu_step (split, host, -O3): %.1f ns per call over %ld calls (checksum %.3g)\n",
           dt / n * 1e9, n, sink);
    double timer_s = 0.0;
    for (long j = 0; j < n / 10; j++) {
        double a = now_s();
        timer_s += now_s() - a;
    }
    timer_s /= (double)(n / 10);
    double slot_s[VCU_TICKS] = {0};
    for (long j = 0; j < n; j++) {
        vcu_bench_inputs(&k, j, &in);
        unsigned tick = s.tick;
        double a = now_s();
        vcu_step(&s, &k, &in, 10000, &out);
        slot_s[tick] += now_s() - a - timer_s;
    }
    printf("vcu_step per rate-group slot (ns, timer %.0f ns subtracted):", timer_s * 1e9);
    for (unsigned t = 0; t < VCU_TICKS; t++)
        printf(" %u:%.0f", t, slot_s[t] / (double)(n / (long)VCU_TICKS) * 1e9);
    printf("\n");
    return 0;
}

int main(void)
{
    cycle_data_t d;
    char err[512];
    if (cycle_load("udds", &d, err, sizeof err) != 0) {
        fprintf(stderr, "bench_hev_sim: %s\n", err);
        return 1;
    }
    drive_cycle_scale_to_max(&d.cycle, mps_from_mph(10.0f));
    static const char *const names[VCU_CONFIG_COUNT] = {"electric", "series", "parallel", "split"};
    int rc = 0;
    for (int i = 0; i < VCU_CONFIG_COUNT && rc == 0; i++)
        rc = bench_config((vcu_config_t)i, names[i], &d.cycle);
    if (rc == 0)
        rc = bench_vcu_step();
    cycle_free(&d);
    return rc;
}

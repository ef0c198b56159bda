/* Benchmark of sweeps: road cases per second per core (runner and local engine) against the plain
 * backward loop; bench sim / hev sim sweeps on 2 workers; Slurm's cost per array task. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "common/vehicle/backward_run.h"
#include "host/files/cycle_file.h"
#include "host/files/vehicle_file.h"
#include "host/sweep/sweep_dir.h"
#include "host/sweep/sweep_local.h"
#include "host/sweep/sweep_runner.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU seconds of this process and its waited-for children. */
static double cpu_s(void)
{
    struct rusage a, b;
    getrusage(RUSAGE_SELF, &a);
    getrusage(RUSAGE_CHILDREN, &b);
    return (double)(a.ru_utime.tv_sec + a.ru_stime.tv_sec + b.ru_utime.tv_sec + b.ru_stime.tv_sec) +
           1e-6 * (double)(a.ru_utime.tv_usec + a.ru_stime.tv_usec + b.ru_utime.tv_usec +
                           b.ru_stime.tv_usec);
}

static char dir[64];

static int write_sweep(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fputs(text, f);
    return fclose(f);
}

/* The plain loop: bench B on UDDS, best of 3 rounds of >= 0.3 s. */
static double loop_rate(void)
{
    char err[512];
    vehicle_params_t v;
    cycle_data_t d;
    if (vehicle_load("bench_b", &v, err, sizeof err) || cycle_load("udds", &d, err, sizeof err))
        return fprintf(stderr, "bench_sweep: %s\n", err), 0.0;
    backward_summary_t s;
    double best = 0;
    for (int r = 0; r < 3; r++) {
        long n = 0;
        double t0 = cpu_s(), t1;
        do {
            for (int k = 0; k < 50; k++)
                backward_run(&v, &d.cycle, NULL, NULL, &s);
            n += 50;
            t1 = cpu_s();
        } while (t1 - t0 < 0.3);
        if (n / (t1 - t0) > best)
            best = n / (t1 - t0);
    }
    cycle_free(&d);
    return best;
}

/* The road runner in this process over every case of a sweep file: cases per CPU second. */
static double runner_rate(const char *text, size_t *cases)
{
    char path[128], err[800];
    snprintf(path, sizeof path, "%s/runner.ini", dir);
    static sweep_file_t sf;
    sweep_plan_t pl;
    if (write_sweep(path, text) || sweep_file_load(path, &sf, err, sizeof err) ||
        sweep_plan_make(&pl, &sf, err, sizeof err))
        return fprintf(stderr, "bench_sweep: %s\n", err), 0.0;
    sweep_runner_t *r = sweep_runner_open(&pl, dir, err, sizeof err);
    if (!r)
        return fprintf(stderr, "bench_sweep: %s\n", err), 0.0;
    static sweep_result_t res;
    sweep_case_t c;
    double t0 = cpu_s();
    for (size_t i = 0; i < pl.count; i++) {
        sweep_case_get(&pl, i, &c);
        r->run(r, &c, &res);
        if (!res.ok)
            return fprintf(stderr, "bench_sweep: %s\n", res.error), 0.0;
    }
    double t = cpu_s() - t0;
    r->close(r);
    *cases = pl.count;
    sweep_plan_free(&pl);
    sweep_file_free(&sf);
    return (double)*cases / t;
}

/* The local engine (2 workers, records written) over a sweep file: cases per wall and CPU second.
 */
static void engine_rate(const char *text, const char *name)
{
    char path[128], out[160], err[800];
    snprintf(path, sizeof path, "%s/%s.ini", dir, name);
    snprintf(out, sizeof out, "%s/%s", dir, name);
    static sweep_file_t sf;
    sweep_plan_t pl;
    if (write_sweep(path, text) || sweep_file_load(path, &sf, err, sizeof err) ||
        sweep_plan_make(&pl, &sf, err, sizeof err) ||
        sweep_dir_prepare(out, path, err, sizeof err)) {
        fprintf(stderr, "bench_sweep: %s\n", err);
        return;
    }
    size_t *todo = malloc(pl.count * sizeof *todo);
    for (size_t i = 0; i < pl.count; i++)
        todo[i] = i;
    sweep_local_opts_t o = {
        .pl = &pl, .dir = out, .todo = todo, .todo_count = pl.count, .jobs = 2, .writer = "bench"};
    sweep_local_result_t res;
    double w0 = now_s(), c0 = cpu_s();
    int rc = sweep_local_run(&o, &res, err, sizeof err);
    double wall = now_s() - w0, cpu = cpu_s() - c0;
    if (rc != 0 || res.failed) {
        fprintf(stderr, "bench_sweep: %s\n", rc ? err : "a case failed");
        return;
    }
    printf("  local engine, 2 workers, %-28s %7zu cases: %8.0f cases/s wall, %8.0f cases per CPU s "
           "(%.1f us CPU per case; wall %.2f s, CPU %.2f s)\n",
           name, pl.count, (double)pl.count / wall, (double)pl.count / cpu,
           1e6 * cpu / (double)pl.count, wall, cpu);
    free(todo);
    sweep_plan_free(&pl);
    sweep_file_free(&sf);
}

/* A command through the shell, its wall time (or -1). */
static double timed(const char *cmd)
{
    double t0 = now_s();
    int rc = system(cmd);
    return rc == 0 ? now_s() - t0 : -1.0;
}

int main(int argc, char **argv)
{
    (void)argc;
    snprintf(dir, sizeof dir, "/tmp/sweep-bench-XXXXXX");
    if (!mkdtemp(dir))
        return 1;
    char hevlab[600], cmd[2400];
    snprintf(hevlab, sizeof hevlab, "%s", argv[0]);
    char *slash = strrchr(hevlab, '/');
    snprintf(slash ? slash : hevlab, sizeof hevlab - (size_t)(slash ? slash - hevlab : 0),
             "/../hevlab");

    printf("sweeps (docs/performance.md \"Sweeps\"); CPU-time rates: the 2 cores are shared\n");
    double loop = loop_rate();
    printf("  plain backward loop, bench B, UDDS, one core:          %8.0f UDDS per CPU s\n", loop);
    size_t n = 0;
    double same = runner_rate("[sweep]\ncommand = road\nbase = bench_b\ncycles = udds\n[vary]\n"
                              "scale_max_mph = range 50 69.99 step 0.01\n",
                              &n);
    printf("  road runner, one vehicle (UDDS scaled), in-process:    %8.0f cases per CPU s (%zu "
           "cases, "
           "%.0f %% of the loop)\n",
           same, n, 100.0 * same / loop);
    double fresh = runner_rate("[sweep]\ncommand = road\nbase = bench_b\ncycles = udds\n[vary]\n"
                               "vehicle.mass_kg = range 1000 2999 step 1\n",
                               &n);
    printf("  road runner, a new vehicle every case, in-process:     %8.0f cases per CPU s (%zu "
           "cases, "
           "%.0f %% of the loop; the vehicle file loaded each time)\n",
           fresh, n, 100.0 * fresh / loop);
    double cyc = runner_rate("[sweep]\ncommand = road\nbase = bench_b\n"
                             "cycles = udds hwfet us06 nycc la92 ftp75 sc03 nedc\n[vary]\n"
                             "vehicle.mass_kg = range 1000 1499 step 1\n",
                             &n);
    printf("  road runner, 8 cycles per vehicle, in-process:         %8.0f cases per CPU s (%zu "
           "cases)\n",
           cyc, n);
    engine_rate("[sweep]\ncommand = road\nbase = bench_b\ncycles = udds\n[vary]\n"
                "brake = list on off\nscale_max_mph = range 50 59.999 step 0.001\n",
                "road_one_vehicle_20000");
    engine_rate(
        "[sweep]\ncommand = road\nbase = bench_b\ncycles = udds\n[fixed]\nbrake = on\n[vary]\n"
        "brake.regen_cutoff_rpm = range 0 999 step 1\nbrake.regen_limit_nm = range -100 -1 step "
        "5\n",
        "road_new_vehicle_20000");
    engine_rate("[sweep]\ncommand = road\nbase = bench_b\ncycles = udds hwfet\n[vary]\n"
                "vehicle.mass_kg = range 1000 50999 step 1\n",
                "road_2_cycles_100000");

    snprintf(cmd, sizeof cmd,
             "%s sweep run data/sweeps/hev_thermostat.ini --out %s/hev --jobs 2 >/dev/null", hevlab,
             dir);
    double t = timed(cmd);
    printf("  hev sim sweep (hev_thermostat.ini, 6 UDDS at 10 mph), 2 workers: %.2f s wall, %.2f "
           "cases/s\n",
           t, 6 / t);
    snprintf(cmd, sizeof cmd,
             "%s sweep run data/sweeps/bench_regen.ini --out %s/bench --jobs 2 >/dev/null", hevlab,
             dir);
    t = timed(cmd);
    printf("  bench sim sweep (bench_regen.ini, 4 x 300 s of UDDS), 2 workers: %.2f s wall, %.2f "
           "cases/s\n",
           t, 4 / t);

    /* Slurm: the same 48 road cases as 1 task and as 12 tasks on a private cluster. */
    snprintf(cmd, sizeof cmd, "sh tests/sweep/slurm_cluster.sh start %s/cl > %s/cl.env 2>%s/cl.err",
             dir, dir, dir);
    if (system(cmd) == 0) {
        double t1 = 0, t12 = 0;
        for (int k = 0; k < 2; k++) {
            snprintf(cmd, sizeof cmd,
                     ". %s/cl.env && %s sweep run data/sweeps/road_small.ini --out %s/sl%d "
                     "--engine slurm "
                     "--chunk %d --wait >/dev/null",
                     dir, hevlab, dir, k, k ? 4 : 48);
            double tk = timed(cmd);
            if (k)
                t12 = tk;
            else
                t1 = tk;
        }
        printf("  slurm (single node, 2 CPUs): 48 road cases as 1 task %.2f s, as 12 tasks %.2f s: "
               "%.2f s "
               "of wall per extra task (two run at a time)\n",
               t1, t12, (t12 - t1) / 11.0);
        snprintf(cmd, sizeof cmd, "sh tests/sweep/slurm_cluster.sh stop %s/cl", dir);
        if (system(cmd) != 0)
            fprintf(stderr, "bench_sweep: could not stop the cluster\n");
    } else {
        snprintf(cmd, sizeof cmd, "cat %s/cl.err", dir);
        printf("  slurm: no cluster: ");
        fflush(stdout);
        if (system(cmd) != 0)
            printf("\n");
    }
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : 1;
}

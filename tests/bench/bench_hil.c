/* Benchmark of the HIL host's CANopen path (make bench): `bench run --bus mem: --drives sim` in
 * lockstep over 300 s of UDDS on bench A, as the master sees it: compute per tick (decode of the
 * TPDOs + supervisor + encode of the RPDOs and the SYNC; the in-process simulated drives are not
 * counted), frames and bits per cycle and so the fastest period the bus carries; this machine's
 * wake-up lateness at 1 ms (clock_nanosleep TIMER_ABSTIME, SCHED_FIFO when permitted) and so the
 * fastest period it carries; and, when valgrind is installed, the instructions per tick by
 * callgrind (the same run, 30 s: instructions collected inside the loop with collection toggled
 * off in the simulated drives' pumps, per tick). Wall-clock figures are reported, never gated
 * (docs/performance.md); it exits 1 only if a run fails, a frame is lost, or the instructions per
 * tick exceed 20,000 (three times today's). */
#include <errno.h>
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/bench/bench_loop.h"
#include "host/files/cycle_file.h"
#include "host/files/plant_file.h"
#include "host/files/vehicle_file.h"
#include "host/hil/hil_rig.h"

#define BENCH_HIL_S 300.0            /* of UDDS, lockstep */
#define BENCH_HIL_CALLGRIND_S 30.0   /* of UDDS under callgrind */
#define BENCH_HIL_INSN_MAX 20000.0   /* per tick: the regression gate (deterministic) */
#define BENCH_HIL_JITTER_TICKS 3000u /* 3 s at 1 ms */

typedef struct {
    double compute_p50_us, compute_p99_us, compute_p999_us, compute_max_us;
    double frames_per_sync, bits_per_sync;
    unsigned long long syncs, ticks, lost;
} hil_figures_t;

/* The loop alone, never inlined: callgrind collects inside it (--toggle-collect), and toggles off
 * inside the simulated drives' pumps (bench_hil_pump). */
__attribute__((noinline, noipa)) int
bench_hil_loop(const bench_loop_config_t *lc, bench_loop_result_t *r, char *err, size_t err_len);
__attribute__((noinline, noipa)) int
bench_hil_loop(const bench_loop_config_t *lc, bench_loop_result_t *r, char *err, size_t err_len)
{
    return bench_loop_run(lc, r, err, err_len);
}

/* The simulated drives' pump, never inlined, called through the master's hook: callgrind's
 * collection is toggled off inside it (--toggle-collect=bench_hil_pump). */
__attribute__((noinline, noipa)) void bench_hil_pump(void *ctx);
__attribute__((noinline, noipa)) void bench_hil_pump(void *ctx)
{
    co_sim_drives_pump(ctx);
}

/* One lockstep run of `seconds` of UDDS; 0, or 1 with a message. */
static int run_lockstep(double seconds, hil_figures_t *out)
{
    char err[512];
    static vehicle_params_t v;
    static bench_plant_params_t pp;
    static cycle_data_t c;
    if (vehicle_load("bench_a", &v, err, sizeof err) ||
        plant_file_load("bench_a", &v, &pp, err, sizeof err) ||
        cycle_load("udds", &c, err, sizeof err)) {
        fprintf(stderr, "bench_hil: %s\n", err);
        return 1;
    }
    hil_opts_t o = hil_opts_default();
    o.bus_uri = "mem:bench_hil";
    o.sim_drives = true;
    o.realtime = false;
    static hil_rig_t rig;
    bench_rig_t rb = hil_rig_bind(&rig, &o);
    const uint32_t period_us = 10000;
    uint64_t duration_us = (uint64_t)llround(seconds * 1e6);
    bench_rig_parts_t parts;
    int rc = 1;
    if (rb.open(rb.ctx, &v, &pp, period_us, duration_us / period_us + 1, &parts, err, sizeof err)) {
        fprintf(stderr, "bench_hil: %s\n", err);
        goto done;
    }
    rig.m.pump = bench_hil_pump; /* the same pump, under a name callgrind can exclude */
    supervisor_params_t sp = {.mode = SUP_MODE_DRIVE_CYCLE,
                              .period_us = period_us,
                              .period_s = 0.01f,
                              .vehicle = &v,
                              .cycle = &c.cycle,
                              .dm_torque_max_nm = v.motor_peak_torque_nm,
                              .torque_feedforward = true};
    bench_loop_config_t lc = {.sup = &sp,
                              .dm = parts.dm,
                              .dyno = parts.dyno,
                              .clock = parts.clock,
                              .meter = parts.meter,
                              .duration_us = duration_us,
                              .record_every = 1};
    bench_loop_result_t r;
    if (bench_hil_loop(&lc, &r, err, sizeof err) || r.end != BENCH_END_DONE) {
        fprintf(stderr, "bench_hil: the run failed: %s %s\n", err,
                rig.m.tripped ? rig.m.trip_cause : "");
        goto done;
    }
    const co_sync_t *s = &rig.sync;
    *out = (hil_figures_t){
        .compute_p50_us = co_sync_compute_percentile_ns(s, 50.0) / 1e3,
        .compute_p99_us = co_sync_compute_percentile_ns(s, 99.0) / 1e3,
        .compute_p999_us = co_sync_compute_percentile_ns(s, 99.9) / 1e3,
        .compute_max_us = co_sync_compute_percentile_ns(s, 100.0) / 1e3,
        .frames_per_sync = (double)(rig.m.frames_in + rig.m.frames_out) / (double)s->syncs,
        .bits_per_sync = (double)rig.m.bits / (double)s->syncs,
        .syncs = s->syncs,
        .ticks = r.ticks,
        .lost = rig.dm.tpdo_missed + rig.dyno.tpdo_missed + rig.src.missed + rig.m.malformed};
    rc = 0;
done:
    rb.close(rb.ctx);
    cycle_free(&c);
    return rc;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* This machine's wake-up lateness at a 1 ms absolute period (us): p50, p99, p99.9, max. */
static void jitter(double q[4], bool *fifo)
{
    struct sched_param sp = {.sched_priority = 80};
    *fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    static double late[BENCH_HIL_JITTER_TICKS];
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    for (unsigned i = 0; i < BENCH_HIL_JITTER_TICKS; i++) {
        t.tv_nsec += 1000000;
        if (t.tv_nsec >= 1000000000) {
            t.tv_nsec -= 1000000000;
            t.tv_sec++;
        }
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, NULL) == EINTR)
            ;
        struct timespec n;
        clock_gettime(CLOCK_MONOTONIC, &n);
        late[i] = (double)(n.tv_sec - t.tv_sec) * 1e6 + (double)(n.tv_nsec - t.tv_nsec) / 1e3;
    }
    struct sched_param back = {.sched_priority = 0};
    sched_setscheduler(0, SCHED_OTHER, &back);
    qsort(late, BENCH_HIL_JITTER_TICKS, sizeof late[0], cmp_d);
    const double p[4] = {50.0, 99.0, 99.9, 100.0};
    for (int k = 0; k < 4; k++)
        q[k] = late[(size_t)(p[k] / 100.0 * (BENCH_HIL_JITTER_TICKS - 1) + 0.5)];
}

/* The collected total of a callgrind_annotate listing ("N (100.0%)  PROGRAM TOTALS"), and
 * whether a CVODE function (the simulated plant: it must not be collected) appears; -1 when
 * absent. */
static double collected(const char *listing, bool *plant_seen)
{
    FILE *f = fopen(listing, "r");
    if (!f)
        return -1.0;
    char line[1024];
    double v = -1.0;
    *plant_seen = false;
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "PROGRAM TOTALS")) {
            char digits[64];
            size_t k = 0;
            for (const char *p = line; *p && *p != '(' && k + 1 < sizeof digits; p++)
                if (*p >= '0' && *p <= '9')
                    digits[k++] = *p;
            digits[k] = '\0';
            if (k)
                v = atof(digits);
        }
        if (strstr(line, ":CVode"))
            *plant_seen = true;
    }
    fclose(f);
    return v;
}

/* The instructions per tick by callgrind (this program re-run under it with --plain-run);
 * -1 when valgrind is not installed. */
static double instructions_per_tick(const char *self, unsigned long long *ticks)
{
    if (system("command -v valgrind >/dev/null 2>&1 && command -v callgrind_annotate "
               ">/dev/null 2>&1"))
        return -1.0;
    char out[64], listing[80], cmd[1024];
    snprintf(out, sizeof out, "/tmp/bench_hil.%d.callgrind", (int)getpid());
    snprintf(listing, sizeof listing, "%s.txt", out);
    snprintf(cmd, sizeof cmd,
             "valgrind --tool=callgrind --collect-atstart=no --toggle-collect='bench_hil_loop*' "
             "--toggle-collect='bench_hil_pump*' --callgrind-out-file=%s %s --plain-run %.0f "
             ">%s.ticks 2>/dev/null && callgrind_annotate --inclusive=yes --threshold=100 %s "
             ">%s 2>/dev/null",
             out, self, BENCH_HIL_CALLGRIND_S, out, out, listing);
    double r = -2.0;
    if (system(cmd) == 0) {
        char tpath[80];
        snprintf(tpath, sizeof tpath, "%s.ticks", out);
        FILE *t = fopen(tpath, "r");
        if (t && fscanf(t, "%llu", ticks) == 1) {
            bool plant = true;
            double total = collected(listing, &plant);
            if (total > 0 && !plant && *ticks > 0)
                r = total / (double)*ticks;
        }
        if (t)
            fclose(t);
        remove(tpath);
    }
    remove(out);
    remove(listing);
    return r;
}

int main(int argc, char **argv)
{
    hil_figures_t h;
    if (argc == 3 && !strcmp(argv[1], "--plain-run")) {
        if (run_lockstep(atof(argv[2]), &h))
            return 1;
        printf("%llu\n", h.ticks);
        return 0;
    }
    if (run_lockstep(BENCH_HIL_S, &h))
        return 1;
    printf("HIL CANopen path, lockstep on mem:, bench A, %.0f s of UDDS at 10 ms (%llu SYNCs):\n",
           BENCH_HIL_S, h.syncs);
    printf("  compute per tick (decode + supervisor + encode; mem: bus included): p50 %.1f us, "
           "p99 %.1f us, p99.9 %.1f us, max %.1f us (wall clock, this machine now)\n",
           h.compute_p50_us, h.compute_p99_us, h.compute_p999_us, h.compute_max_us);
    /* the bus: every frame of a cycle at its worst-case stuffing (135 bits for 8 data bytes per
     * 111 nominal), at most 90 % load, as bench run's own check */
    double worst_bits = h.bits_per_sync * 135.0 / 111.0;
    printf("  bus: %.2f frames (in + out) and %.0f nominal bits per SYNC (%.0f worst-case "
           "stuffed): fastest period at 90 %% load %.2f ms at 500 kbit/s, %.2f ms at 1 Mbit/s\n",
           h.frames_per_sync, h.bits_per_sync, worst_bits, worst_bits / 500e3 / 0.9 * 1e3,
           worst_bits / 1e6 / 0.9 * 1e3);
    double q[4];
    bool fifo;
    jitter(q, &fifo);
    printf("  wake-up lateness at 1 ms (%s, %u ticks): p50 %.0f us, p99 %.0f us, p99.9 %.0f us, "
           "max %.0f us\n",
           fifo ? "SCHED_FIFO 80" : "SCHED_OTHER: not permitted", BENCH_HIL_JITTER_TICKS, q[0],
           q[1], q[2], q[3]);
    /* the loop must wake, compute and leave the drives half the period (the SYNC window) */
    double machine_ms = 2.0 * (q[2] + h.compute_p999_us) / 1e3;
    printf("  fastest period this machine carries at p99.9 (2 x (lateness + compute)): %.2f ms; "
           "with its worst wake-up: %.2f ms\n",
           machine_ms, 2.0 * (q[3] + h.compute_max_us) / 1e3);
    int rc = 0;
    if (h.lost) {
        printf("  FAIL: %llu TPDOs missed or frames malformed in lockstep\n", h.lost);
        rc = 1;
    }
    unsigned long long cg_ticks = 0;
    double insn = instructions_per_tick(argv[0], &cg_ticks);
    if (insn == -1.0) {
        printf("  instructions per tick: valgrind not installed (make deps)\n");
    } else if (insn < 0.0) {
        printf("  FAIL: the callgrind run or its listing failed\n");
        rc = 1;
    } else {
        printf("  instructions per tick (callgrind, %.0f s, %llu ticks: the loop without the "
               "simulated drives' pumps): %.0f\n",
               BENCH_HIL_CALLGRIND_S, cg_ticks, insn);
        if (insn > BENCH_HIL_INSN_MAX) {
            printf("  FAIL: more than %.0f instructions per tick\n", BENCH_HIL_INSN_MAX);
            rc = 1;
        }
    }
    return rc;
}

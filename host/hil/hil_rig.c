/* The CANopen bench of `hevlab bench run`: set-up (boot, SDO configuration, NMT start, real-time
 * scheduling), the figures for summary.json and the report, teardown. */
#include "host/hil/hil_rig.h"

#include <errno.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>

#include "host/canopen/co_config.h"
#include "host/canopen/co_emcy.h"

hil_opts_t hil_opts_default(void)
{
    return (hil_opts_t){.boot_timeout_ms = 3000,
                        .master_heartbeat_ms = 20,
                        .master_timeout_ms = 100,
                        .node_heartbeat_ms = 50,
                        .realtime = true,
                        .limits = hil_limits_defaults()};
}

static const char *signal_words(int sig)
{
    switch (sig) {
    case SIGINT:
        return "SIGINT (Ctrl-C)";
    case SIGTERM:
        return "SIGTERM";
    case SIGHUP:
        return "SIGHUP (the terminal closed)";
    default:
        return "a signal";
    }
}

/* The loop's clock: co_sync's, then the E-stops: a signal or the live input's latch trips the
 * master at this tick, so the supervisor sees both drives in fault and brings them to quick stop
 * at 0 N m in this same tick. */
static int rig_wait_until(void *ctx, uint64_t t_us, char *err, size_t err_len)
{
    hil_rig_t *r = ctx;
    if (r->sync_clock.wait_until(r->sync_clock.ctx, t_us, err, err_len))
        return -1;
    if (r->m.tripped)
        return 0;
    int sig = r->o.signal ? *r->o.signal : 0;
    const char *cause = r->o.estop ? bench_estop_cause(r->o.estop) : NULL;
    if (sig) {
        r->estopped = true;
        co_master_trip(&r->m, t_us, HIL_ESTOP_CODE, "E-stop: %s", signal_words(sig));
    } else if (cause) {
        r->estopped = true;
        co_master_trip(&r->m, t_us, HIL_ESTOP_CODE, "E-stop: %s", cause);
    }
    return 0;
}

static int rig_idle(void *ctx, char *err, size_t err_len)
{
    hil_rig_t *r = ctx;
    return r->sync_clock.idle(r->sync_clock.ctx, err, err_len);
}

static void pump(void *ctx)
{
    co_sim_drives_pump(ctx);
}

/* SCHED_FIFO and mlockall when permitted; one clear warning when not. */
static void realtime_setup(hil_rig_t *r)
{
    struct sched_param sp = {.sched_priority = 80};
    r->sched_fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    int e1 = errno;
    r->mlocked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    int e2 = errno;
    if (!r->sched_fifo || !r->mlocked)
        fprintf(stderr,
                "hevlab: bench run: warning: running without %s%s%s (%s): expect "
                "millisecond wake-up outliers; give the process CAP_SYS_NICE and "
                "CAP_IPC_LOCK (or run as root) for a real bench\n",
                r->sched_fifo ? "" : "SCHED_FIFO", !r->sched_fifo && !r->mlocked ? " and " : "",
                r->mlocked ? "" : "mlockall", strerror(r->sched_fifo ? e2 : e1));
}

static int rig_open(void *ctx, const vehicle_params_t *v, const bench_plant_params_t *pp,
                    uint32_t period_us, uint64_t ticks, bench_rig_parts_t *out, char *err,
                    size_t err_len)
{
    hil_rig_t *r = ctx;
    (void)v;
    r->period_us = period_us;
    if (!r->o.realtime && !r->o.sim_drives) {
        snprintf(err, err_len,
                 "lockstep needs the simulated drives in this process (--drives sim)");
        return -1;
    }
    if (r->o.sim_drives && strncmp(r->o.bus_uri, "mem:", 4)) {
        snprintf(err, err_len,
                 "--drives sim runs the drives in this process: it needs a mem: bus, "
                 "not %s (run `hevlab drives sim` beside it for other buses)",
                 r->o.bus_uri);
        return -1;
    }
    /* bus budget: SYNC + up to 7 RPDOs + 6 TPDOs, worst-case stuffing (docs/hil.md) */
    double bus_us = (55.0 + 13.0 * 135.0) * 2.0; /* bits at 500 kbit/s = 2 us per bit */
    if (bus_us > 0.9 * period_us) {
        snprintf(err, err_len,
                 "a %.1f ms period is shorter than the bus needs per cycle at "
                 "500 kbit/s (%.2f ms worst case, 90 %% load at most)",
                 period_us / 1000.0, bus_us / 1000.0);
        return -1;
    }
    can_bus_options_t bo = can_bus_options_default();
    bo.mem_queue_frames = 4096;
    if (can_bus_open(&r->bus, r->o.bus_uri, &bo, err, err_len))
        return -1;
    /* lockstep: frames dated by the bench time (the master's now_us) from the capture's start */
    if (r->o.capture) {
        if (hil_capture_open(&r->cap, r->o.capture, r->bus, r->o.realtime ? NULL : &r->m.now_us,
                             err, err_len))
            return -1;
        r->have_cap = true;
    }
    if (r->o.net)
        r->net = *r->o.net;
    else
        co_net_defaults(&r->net);
    const co_net_node_t *nd = r->net.node;
    r->o.sim.net = &r->net;
    co_master_init(&r->m, r->bus, r->net.master_id);
    r->m.heartbeat_period_ms = r->o.master_heartbeat_ms;
    if (r->o.sim_drives) {
        if (can_bus_open(&r->sim_bus, r->o.bus_uri, &bo, err, err_len) ||
            co_sim_drives_create(&r->sim, pp, period_us, r->sim_bus, &r->o.sim, err, err_len))
            return -1;
        r->have_sim = true;
        r->m.pump = pump;
        r->m.pump_ctx = &r->sim;
        r->m.sdo.pump = pump;
        r->m.sdo.pump_ctx = &r->sim;
        co_sim_drives_boot(&r->sim);
    }
    cia402_scale_t unset = {
        .rated_torque_nm = 1.0f, .velocity_unit_radps = 1.0f, .increments_per_rev = 1.0f};
    cia402_drive_init(&r->dm, &r->m, nd[CO_NET_DM].id, "DM drive", &unset);
    cia402_drive_init(&r->dyno, &r->m, nd[CO_NET_DYNO].id, "dyno drive", &unset);
    if (cia402_drive_bind(&r->dm, &nd[CO_NET_DM], &r->dm_if) ||
        cia402_drive_bind(&r->dyno, &nd[CO_NET_DYNO], &r->dyno_if) ||
        co_source_bind(&r->src, &r->m, 0, &nd[CO_NET_SOURCE], &r->meter)) {
        snprintf(err, err_len, "too many nodes");
        return -1;
    }
    if (co_master_boot(&r->m, r->o.boot_timeout_ms, err, err_len))
        return -1;
    co_config_comm_t comm = {.period_us = period_us,
                             .heartbeat_ms = r->o.node_heartbeat_ms,
                             .master_id = r->net.master_id,
                             .master_timeout_ms = r->o.master_timeout_ms};
    if (co_config_drive(&r->m.sdo, &nd[CO_NET_DM], &comm, &r->dm.scale, r->names[0],
                        sizeof r->names[0], err, err_len) ||
        co_config_drive(&r->m.sdo, &nd[CO_NET_DYNO], &comm, &r->dyno.scale, r->names[1],
                        sizeof r->names[1], err, err_len) ||
        co_config_source(&r->m.sdo, &nd[CO_NET_SOURCE], &comm, err, err_len))
        return -1;
    for (unsigned i = 0; i < r->m.nodes; i++)
        r->m.node[i].heartbeat_timeout_ms = 3u * r->o.node_heartbeat_ms;
    if (co_sync_bind(&r->sync, &r->m, &r->dm, &r->dyno, &r->src, r->have_sim ? &r->sim : NULL,
                     period_us, r->o.realtime, (size_t)ticks + 1, &r->sync_clock)) {
        snprintf(err, err_len, "out of memory for %llu ticks of measurements",
                 (unsigned long long)ticks);
        return -1;
    }
    r->have_sync = true;
    /* torque, torque-rate and speed limits, TPDO timeout, SYNC window, trace misses */
    co_sync_set_limits(&r->sync, &r->o.limits, pp);
    r->clock = (bench_clock_t){
        .ctx = r, .name = r->sync_clock.name, .wait_until = rig_wait_until, .idle = rig_idle};
    /* SCHED_FIFO and mlockall before NMT start: locking every page can take longer than the
     * drives' 100 ms RPDO and heartbeat timeouts on a loaded machine (both drives then faulted
     * before the first tick) */
    if (r->o.realtime)
        realtime_setup(r);
    co_master_start(&r->m, 0);
    if (r->have_sim)
        co_sim_drives_pump(&r->sim);
    *out = (bench_rig_parts_t){.dm = &r->dm_if,
                               .dyno = &r->dyno_if,
                               .clock = &r->clock,
                               .meter = &r->meter,
                               .plant = r->have_sim ? &r->sim.sb.plant : NULL,
                               .ring = r->o.realtime,
                               .trace_dropped = &r->sync.trace_dropped};
    return 0;
}

static double bus_load(const hil_rig_t *r)
{
    double t_s = (double)r->sync.n * r->period_us / 1e6;
    /* the master sees every frame of the bus: its own and the others' */
    return t_s > 0.0 ? (double)r->m.bits / (t_s * 500000.0) : 0.0;
}

static void rig_summary(void *ctx, json_out_t *j)
{
    hil_rig_t *r = ctx;
    const co_sync_t *s = &r->sync;
    json_key_object(j, "hil");
    json_str(j, "bus", can_bus_uri(r->bus));
    json_str(j, "clock", r->o.realtime ? "realtime" : "lockstep");
    json_bool(j, "sched_fifo", r->sched_fifo);
    json_bool(j, "mlockall", r->mlocked);
    json_int(j, "syncs", (long long)s->syncs);
    json_int(j, "frames_in", (long long)r->m.frames_in);
    json_int(j, "frames_out", (long long)r->m.frames_out);
    can_stats_t bs;
    can_bus_stats(r->bus, &bs);
    /* every frame of the master's bus handle, SDO transfers included: what --capture holds */
    json_int(j, "bus_frames_in", (long long)bs.frames_in);
    json_int(j, "bus_frames_out", (long long)bs.frames_out);
    json_int(j, "tpdo_missed_dm", (long long)r->dm.tpdo_missed);
    json_int(j, "tpdo_missed_dyno", (long long)r->dyno.tpdo_missed);
    json_int(j, "tpdo_missed_source", (long long)r->src.missed);
    json_int(j, "tpdo_late", (long long)s->tpdo_late);
    json_int(j, "malformed", (long long)r->m.malformed);
    json_int(j, "error_frames", (long long)r->m.error_frames);
    json_int(j, "send_failures", (long long)r->m.send_failures);
    json_int(j, "sdo_transfers", (long long)r->m.sdo.transfers);
    json_num(j, "bus_load_500k", bus_load(r));
    json_int(j, "overruns", (long long)s->overruns);
    json_int(j, "overruns_in_row_max", (long long)s->overruns_in_row_max);
    json_key_object(j, "late_us");
    json_num(j, "p50", co_sync_late_percentile_us(s, 50.0));
    json_num(j, "p99", co_sync_late_percentile_us(s, 99.0));
    json_num(j, "p99_9", co_sync_late_percentile_us(s, 99.9));
    json_num(j, "max", co_sync_late_percentile_us(s, 100.0));
    json_close(j);
    json_key_object(j, "compute_us");
    json_num(j, "p50", co_sync_compute_percentile_ns(s, 50.0) / 1e3);
    json_num(j, "p99", co_sync_compute_percentile_ns(s, 99.0) / 1e3);
    json_num(j, "max", co_sync_compute_percentile_ns(s, 100.0) / 1e3);
    json_close(j);
    if (r->o.capture) {
        json_key_object(j, "capture");
        json_str(j, "file", r->o.capture);
        json_int(j, "frames", (long long)hil_capture_written(&r->cap));
        json_int(j, "dropped", (long long)r->cap.dropped);
        json_close(j);
    }
    co_sync_summary(s, j);
    json_bool(j, "tripped", r->m.tripped);
    json_bool(j, "estop", r->estopped);
    json_str(j, "trip_cause", r->m.tripped ? r->m.trip_cause : "");
    json_num(j, "trip_t_s", r->m.tripped ? (double)r->m.trip_us / 1e6 : 0.0);
    json_close(j);
}

static void rig_report(void *ctx, FILE *f)
{
    hil_rig_t *r = ctx;
    const co_sync_t *s = &r->sync;
    if (r->m.tripped)
        fprintf(f, "  trip at t = %.3f s: %s (error code 0x%04X); both drives quick stop, 0 N m\n",
                (double)r->m.trip_us / 1e6, r->m.trip_cause, r->m.trip_code);
    if (f == stderr)
        return;
    fprintf(f,
            "  CANopen %s (%s): %llu SYNCs, %llu frames in, %llu out; TPDOs missed DM %llu, "
            "dyno %llu, source %llu; bus load %.1f %% of 500 kbit/s\n",
            can_bus_uri(r->bus), r->o.realtime ? "real time" : "lockstep",
            (unsigned long long)s->syncs, (unsigned long long)r->m.frames_in,
            (unsigned long long)r->m.frames_out, (unsigned long long)r->dm.tpdo_missed,
            (unsigned long long)r->dyno.tpdo_missed, (unsigned long long)r->src.missed,
            100.0 * bus_load(r));
    if (r->o.capture)
        fprintf(f, "  capture %s: %lu frames%s\n", r->o.capture, hil_capture_written(&r->cap),
                r->cap.dropped ? " (some dropped: see summary.json)" : "");
    fprintf(f, "  compute per tick p50 %.1f us, p99 %.1f us, max %.1f us",
            co_sync_compute_percentile_ns(s, 50.0) / 1e3,
            co_sync_compute_percentile_ns(s, 99.0) / 1e3,
            co_sync_compute_percentile_ns(s, 100.0) / 1e3);
    if (r->o.realtime)
        fprintf(f,
                "; wake-up late p50 %.0f us, p99 %.0f us, p99.9 %.0f us, max %.0f us; "
                "%llu overruns",
                co_sync_late_percentile_us(s, 50.0), co_sync_late_percentile_us(s, 99.0),
                co_sync_late_percentile_us(s, 99.9), co_sync_late_percentile_us(s, 100.0),
                (unsigned long long)s->overruns);
    fputc('\n', f);
}

/* After the loop (the drives disabled): leave operational, then close the capture, so that
 * the file and summary.json's counts hold the same frames. */
static int rig_finish(void *ctx, char *err, size_t err_len)
{
    hil_rig_t *r = ctx;
    if (r->finished)
        return 0;
    r->finished = true;
    if (r->bus) {
        /* the drives are disabled by now: leave operational (their 0x6007 reaction is moot) */
        co_master_nmt(&r->m, CANOPEN_NMT_PRE_OPERATIONAL, 0);
        if (r->have_sim)
            co_sim_drives_pump(&r->sim);
    }
    if (!r->have_cap)
        return 0;
    r->have_cap = false;
    return hil_capture_close(&r->cap, err, err_len);
}

static void rig_close(void *ctx)
{
    hil_rig_t *r = ctx;
    char err[300];
    rig_finish(r, err, sizeof err); /* when the run ended before the loop (open failed) */
    if (r->have_sync)
        co_sync_free(&r->sync);
    if (r->have_sim)
        co_sim_drives_destroy(&r->sim);
    can_bus_close(r->sim_bus);
    can_bus_close(r->bus);
    r->bus = r->sim_bus = NULL;
    r->have_sim = r->have_sync = false;
}

bench_rig_t hil_rig_bind(hil_rig_t *r, const hil_opts_t *o)
{
    memset(r, 0, sizeof *r);
    r->o = *o;
    return (bench_rig_t){.ctx = r,
                         .name = "bench run",
                         .open = rig_open,
                         .summary = rig_summary,
                         .report = rig_report,
                         .finish = rig_finish,
                         .close = rig_close};
}

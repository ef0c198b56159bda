/* The simulated bench on the bus: two CiA 402 drive nodes and the DC source over one plant. */
#include "host/canopen/co_sim_drives.h"

#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "host/canopen/co_frame.h"
#include "host/canopen/co_pdo_layout.h"

int co_sim_drives_create(co_sim_drives_t *h, const bench_plant_params_t *pp, uint32_t period_us,
                         can_bus_t *bus, const co_sim_drives_opts_t *opt, char *err, size_t err_len)
{
    memset(h, 0, sizeof *h);
    h->bus = bus;
    h->period_us = period_us;
    h->rng = 12345u;
    if (opt)
        h->opt = *opt;
    if (sim_bench_create(&h->sb, pp, period_us, err, err_len))
        return -1;
    co_net_t defaults;
    co_net_defaults(&defaults);
    const co_net_t *net = h->opt.net ? h->opt.net : &defaults;
    /* the scaling the bench file sets; else the peak torque as rated torque, 0.1 rpm, 4096 */
    cia402_scale_t sc[2];
    const double peak[2] = {pp->pmsm.loop.torque_max_nm, pp->dcm.loop.torque_max_nm};
    for (int r = 0; r < 2; r++) {
        const co_net_node_t *n = &net->node[r];
        sc[r] = (cia402_scale_t){
            .rated_torque_nm = (float)(n->rated_torque_nm > 0 ? n->rated_torque_nm : peak[r]),
            .velocity_unit_radps = n->velocity_unit_radps > 0 ? (float)n->velocity_unit_radps
                                                              : CO_SIM_VELOCITY_UNIT_RADPS,
            .increments_per_rev = n->increments_per_rev > 0 ? (float)n->increments_per_rev
                                                            : CO_SIM_INCREMENTS_PER_REV};
    }
    if (co_sim_cia402_init(&h->dm, bus, net->node[CO_NET_DM].id, "hevlab PMSM drive", &h->sb.dm,
                           &sc[0], err, err_len) ||
        co_sim_cia402_init(&h->dyno, bus, net->node[CO_NET_DYNO].id, "hevlab DC dyno drive",
                           &h->sb.dyno, &sc[1], err, err_len) ||
        co_sim_source_init(&h->src, bus, net->node[CO_NET_SOURCE].id, &h->sb.meter, err, err_len)) {
        sim_bench_destroy(&h->sb);
        return -1;
    }
    /* the bench file's maps as the nodes' defaults (the master configures the same by SDO) */
    co_slave_t *drive[2] = {&h->dm.node, &h->dyno.node};
    for (int r = 0; r < 2; r++)
        for (uint8_t k = 1; k <= CO_NET_PDOS; k++) {
            co_slave_default_pdo(drive[r], false, k, CANOPEN_PDO_TT_EVENT,
                                 &net->node[r].rpdo[k - 1]);
            co_slave_default_pdo(drive[r], true, k,
                                 k == CO_PDO_EVENT_TPDO ? CANOPEN_PDO_TT_EVENT
                                                        : CANOPEN_PDO_TT_SYNC,
                                 &net->node[r].tpdo[k - 1]);
        }
    for (uint8_t k = 1; k <= CO_PDO_SOURCE_TPDOS; k++)
        co_slave_default_pdo(&h->src.node, true, k, CANOPEN_PDO_TT_SYNC,
                             &net->node[CO_NET_SOURCE].tpdo[k - 1]);
    h->dm.inject_fault_us = h->opt.fault_at_us;
    h->stamped = !strncmp(can_bus_uri(bus), "mem:", 4);
    if (co_delay_init(&h->delay, h->opt.delay_us, h->opt.jitter_us, 777u)) {
        snprintf(err, err_len, "out of memory for the delay line");
        sim_bench_destroy(&h->sb);
        return -1;
    }
    return 0;
}

void co_sim_drives_destroy(co_sim_drives_t *h)
{
    co_delay_free(&h->delay);
    sim_bench_destroy(&h->sb);
}

static void stamp(co_sim_drives_t *h)
{
    int64_t ns = (int64_t)h->t_us * 1000;
    h->dm.node.stamp_ns = h->dyno.node.stamp_ns = h->src.node.stamp_ns = ns;
}

void co_sim_drives_boot(co_sim_drives_t *h)
{
    stamp(h);
    co_slave_boot(&h->dm.node, h->t_us);
    co_slave_boot(&h->dyno.node, h->t_us);
    co_slave_boot(&h->src.node, h->t_us);
}

/* To t_us, or one period on (t_us = 0): the SYNC's time, or the wall clock's when the SYNCs
 * stopped. */
static void advance(co_sim_drives_t *h, uint64_t t_us)
{
    if (h->failed)
        return;
    uint64_t t = t_us > h->t_us ? t_us : h->t_us + h->period_us;
    if (h->sb.clock.wait_until(h->sb.clock.ctx, t, h->err, sizeof h->err)) {
        h->failed = true;
        return;
    }
    h->t_us = t;
    stamp(h);
}

static bool drop(co_sim_drives_t *h)
{
    if (h->opt.drop_fraction <= 0.0)
        return false;
    h->rng = h->rng * 1664525u + 1013904223u; /* LCG (Numerical Recipes): reproducible drops */
    return (double)(h->rng >> 8) / 16777216.0 < h->opt.drop_fraction;
}

static void handle(co_sim_drives_t *h, const can_frame_t *f)
{
    canopen_msg_t m;
    h->frames_in++;
    if (co_msg_from_frame(f, &m)) {
        h->frames_ignored++;
        return;
    }
    if (h->dm.node.nmt == CANOPEN_NMT_STATE_OPERATIONAL && drop(h)) {
        h->frames_dropped++;
        return;
    }
    if (m.cob_id == CANOPEN_COB_SYNC) {
        /* SYNC k is bench time k x period: the first one samples the plant at rest */
        /* mem: (lockstep) stamps every frame with the bench time: a SYNC lost on its way in then
         * does not hold the plant back a period */
        if (h->syncs++ > 0)
            advance(h, h->stamped ? (uint64_t)(f->timestamp_ns / 1000) : 0u);
    }
    co_slave_handle(&h->dm.node, &m, h->t_us);
    co_slave_handle(&h->dyno.node, &m, h->t_us);
    co_slave_handle(&h->src.node, &m, h->t_us);
}

static void tick(co_sim_drives_t *h)
{
    co_slave_tick(&h->dm.node, h->t_us);
    co_slave_tick(&h->dyno.node, h->t_us);
    co_slave_tick(&h->src.node, h->t_us);
}

static int64_t mono_us(void);

void co_sim_drives_pump(co_sim_drives_t *h)
{
    can_frame_t f;
    bool delayed = co_delay_on(&h->delay);
    int64_t now = delayed ? mono_us() : 0;
    while (can_bus_recv(h->bus, &f) == CAN_BUS_OK) {
        if (delayed)
            co_delay_push(&h->delay, &f, now); /* handled when due (a full line loses it) */
        else
            handle(h, &f);
    }
    while (delayed && co_delay_pop(&h->delay, now, &f))
        handle(h, &f);
    tick(h);
}

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

int co_sim_drives_serve(co_sim_drives_t *h, volatile sig_atomic_t *stop, bool verbose, char *err,
                        size_t err_len)
{
    co_sim_drives_boot(h);
    int64_t last_step = mono_us();
    uint64_t syncs_seen = h->syncs;
    while (!(stop && *stop)) {
        struct pollfd p = {.fd = can_bus_fd(h->bus), .events = POLLIN};
        int64_t wait_us = h->period_us, due_us = co_delay_next_us(&h->delay, mono_us());
        if (due_us >= 0 && due_us < wait_us)
            wait_us = due_us;                       /* a held frame falls due first */
        poll(&p, 1, (int)((wait_us + 999) / 1000)); /* a held frame: up to 1 ms late */
        co_sim_drives_pump(h);
        int64_t now = mono_us();
        if (h->syncs != syncs_seen) {
            syncs_seen = h->syncs;
            last_step = now;
        } else if (now - last_step >= 2 * (int64_t)h->period_us) {
            /* no SYNC for two periods: the plant runs on the wall clock, the drives' timers
             * (dead-man, heartbeat consumer) see the time pass */
            while (now - last_step >= (int64_t)h->period_us) {
                advance(h, 0);
                last_step += h->period_us;
            }
            tick(h);
        }
        if (h->failed) {
            snprintf(err, err_len, "simulated bench at t = %.3f s: %s", (double)h->t_us / 1e6,
                     h->err);
            return -1;
        }
        if (verbose && h->syncs && h->syncs % 1000u == 0u && h->syncs != syncs_seen - 1u)
            fprintf(stderr, "drives sim: t = %.1f s, %llu SYNCs\n", (double)h->t_us / 1e6,
                    (unsigned long long)h->syncs);
    }
    return 0;
}

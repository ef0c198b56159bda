/* Unit tests of host/canopen's master side on an in-process bus (mem:): a CiA 402 drive of the
 * seam decodes its TPDOs (statusword state, torque per mille, velocity, unwrapped position),
 * sends RPDO1 last with the fault-reset edge, reports TPDO timeout, EMCY and overspeed trips as
 * fault and then commands quick stop; the SDO client against a simulated node's server
 * (expedited, segmented, abort words, timeout); the torque and torque-rate limits, the
 * excess-torque trip, the SYNC window, the TPDO timeout in SYNCs, the trace-miss guard; the NMT
 * start's window for pre-operational heartbeats still in flight. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "common/link/canopen_pdo.h"
#include "common/link/canopen_sdo.h"
#include "common/link/cia402.h"
#include "host/can/can_bus.h"
#include "host/canopen/cia402_drive.h"
#include "host/canopen/co_frame.h"
#include "host/canopen/co_master.h"
#include "host/canopen/co_pdo_layout.h"
#include "host/canopen/co_sdo_client.h"
#include "host/canopen/co_slave.h"
#include "host/canopen/co_source.h"
#include "host/canopen/co_sync.h"

typedef struct {
    can_bus_t *mbus, *peer;
    co_master_t m;
    cia402_drive_t d;
    drive_if_t di;
} rig_t;

static const cia402_scale_t scale = {
    .rated_torque_nm = 100.0f, .velocity_unit_radps = 0.0104719755f, .increments_per_rev = 4096.0f};

static void open_rig(rig_t *r, const char *name)
{
    char err[256];
    memset(r, 0, sizeof *r);
    assert_int_equal(can_bus_open(&r->mbus, name, NULL, err, sizeof err), 0);
    assert_int_equal(can_bus_open(&r->peer, name, NULL, err, sizeof err), 0);
    co_master_init(&r->m, r->mbus, 127);
    r->m.heartbeat_period_ms = 0;
    cia402_drive_init(&r->d, &r->m, 1, "DM drive", &scale);
    assert_int_equal(cia402_drive_bind(&r->d, NULL, &r->di), 0);
    r->m.running = true;
}

static void close_rig(rig_t *r)
{
    can_bus_close(r->peer);
    can_bus_close(r->mbus);
}

static void tpdo(rig_t *r, uint8_t n, const uint32_t *v)
{
    canopen_msg_t m = {.cob_id = canopen_cob_tpdo(n, 1)};
    canopen_pdo_pack(co_pdo_drive_tpdo(n), v, &m);
    assert_int_equal(co_send(r->peer, &m, 0), 0);
}

static int recv_rpdo(rig_t *r, uint8_t n, uint32_t *v)
{
    can_frame_t f;
    canopen_msg_t m;
    while (can_bus_recv(r->peer, &f) == CAN_BUS_OK) {
        co_msg_from_frame(&f, &m);
        if (m.cob_id == canopen_cob_rpdo(n, 1))
            return canopen_pdo_unpack(co_pdo_drive_rpdo(n), &m, v);
    }
    return -1;
}

static void test_tpdo_decode_and_timeout(void **st)
{
    (void)st;
    rig_t r;
    open_rig(&r, "mem:t1");
    cia402_drive_on_sync(&r.d, 1, 10000);
    uint32_t v1[3] = {0x0637, (uint16_t)(int16_t)-250, 10000};
    uint32_t v2[3] = {4096u * 3u, 0, CIA402_MODE_CSV};
    tpdo(&r, 1, v1);
    tpdo(&r, 2, v2);
    co_master_poll(&r.m, 10000);
    drive_feedback_t fb;
    assert_int_equal(r.di.read(r.di.ctx, 10000, &fb), DRIVE_OK);
    assert_int_equal(fb.state, DRIVE_STATE_ENABLED);
    assert_float_equal(fb.torque_nm, -25.0f, 1e-4f);
    assert_float_equal(fb.speed_radps, 104.719755f, 1e-3f);
    assert_true(cia402_drive_fresh(&r.d));
    /* the position increments wrap: -3 revolutions from 2^31 - 4096 counts later */
    v2[0] = 0x7FFFF000u;
    tpdo(&r, 2, v2);
    co_master_poll(&r.m, 10000);
    v2[0] = 0x80000FFFu; /* +8191 counts across the wrap */
    tpdo(&r, 2, v2);
    co_master_poll(&r.m, 10000);
    r.di.read(r.di.ctx, 10000, &fb);
    double revs = fb.position_rad / (2.0 * 3.14159265358979);
    assert_true(revs > 524287.0 && revs < 524290.0);
    /* two SYNCs without TPDO1: TPDO timeout, fault 0x8100, the master tripped */
    cia402_drive_on_sync(&r.d, 2, 20000);
    cia402_drive_on_sync(&r.d, 3, 30000);
    assert_false(r.m.tripped);
    cia402_drive_on_sync(&r.d, 4, 40000);
    assert_true(r.m.tripped);
    r.di.read(r.di.ctx, 40000, &fb);
    assert_int_equal(fb.state, DRIVE_STATE_FAULT);
    assert_int_equal(fb.fault_code, CIA402_DRIVE_FAULT_TPDO_TIMEOUT);
    /* whatever the supervisor asks now: quick stop at 0 N m */
    drive_command_t c = {.request = DRIVE_REQ_ENABLE,
                         .mode = DRIVE_MODE_TORQUE,
                         .reference = 50.0f,
                         .torque_min_nm = -100.0f,
                         .torque_max_nm = 100.0f};
    assert_int_equal(r.di.command(r.di.ctx, 40000, &c), DRIVE_OK);
    uint32_t out[3];
    assert_int_equal(recv_rpdo(&r, 1, out), 0);
    assert_int_equal(out[0], CIA402_CW_QUICK_STOP);
    assert_int_equal(out[1], 0);
    close_rig(&r);
}

static void test_rpdo_encode_and_edges(void **st)
{
    (void)st;
    rig_t r;
    open_rig(&r, "mem:t2");
    drive_command_t c = {.request = DRIVE_REQ_ENABLE,
                         .mode = DRIVE_MODE_SPEED,
                         .reference = 104.719755f,
                         .reference_rate = 1.0471976f,
                         .torque_ff_nm = 12.0f,
                         .torque_min_nm = -80.0f,
                         .torque_max_nm = 90.0f};
    assert_int_equal(r.di.command(r.di.ctx, 0, &c), DRIVE_OK);
    uint32_t v[3];
    assert_int_equal(recv_rpdo(&r, 3, v), 0); /* RPDO3 (limits) first, RPDO1 last */
    assert_int_equal(v[0], 900);
    assert_int_equal(v[1], 800);
    assert_int_equal(recv_rpdo(&r, 2, v), 0);
    assert_int_equal((int16_t)v[0], 120);
    assert_int_equal((int32_t)v[1], 100);
    assert_int_equal((int8_t)v[2], CIA402_MODE_CSV);
    assert_int_equal(recv_rpdo(&r, 1, v), 0);
    assert_int_equal(v[0], CIA402_CW_ENABLE_OPERATION);
    assert_int_equal((int32_t)v[2], 10000);
    /* fault reset held by the supervisor: bit 7 toggles so the drive sees rising edges */
    c.request = DRIVE_REQ_FAULT_RESET;
    uint16_t cw[3];
    for (int i = 0; i < 3; i++) {
        r.di.command(r.di.ctx, 0, &c);
        assert_int_equal(recv_rpdo(&r, 1, v), 0);
        cw[i] = (uint16_t)v[0];
    }
    assert_int_equal(cw[0], CIA402_CW_FAULT_RESET);
    assert_int_equal(cw[1], CIA402_CW_DISABLE_VOLTAGE);
    assert_int_equal(cw[2], CIA402_CW_FAULT_RESET);
    c.reference = 0.0f / 0.0f;
    assert_int_equal(r.di.command(r.di.ctx, 0, &c), DRIVE_ERR_INVALID);
    close_rig(&r);
}

static void test_emcy_and_overspeed_trip(void **st)
{
    (void)st;
    rig_t r;
    open_rig(&r, "mem:t3");
    r.d.speed_limit_radps = 400.0f;
    cia402_drive_on_sync(&r.d, 1, 10000);
    uint32_t v1[3] = {0x0637, 0, 40000}; /* 4000 rpm = 419 rad/s */
    tpdo(&r, 1, v1);
    co_master_poll(&r.m, 10000);
    assert_true(r.m.tripped);
    assert_int_equal(r.m.trip_code, CIA402_DRIVE_FAULT_OVERSPEED);
    assert_non_null(strstr(r.m.trip_cause, "overspeed: DM drive at 4000 rpm"));
    close_rig(&r);
    open_rig(&r, "mem:t4");
    canopen_emcy_t e = {.node_id = 1, .error_code = 0x3210, .error_register = 0x05};
    canopen_msg_t m;
    canopen_emcy_encode(&m, &e);
    co_send(r.peer, &m, 0);
    co_master_poll(&r.m, 5000);
    assert_true(r.m.tripped);
    assert_non_null(
        strstr(r.m.trip_cause, "EMCY from DM drive (node 1): 0x3210 DC link over-voltage"));
    drive_feedback_t fb;
    r.di.read(r.di.ctx, 5000, &fb);
    assert_int_equal(fb.state, DRIVE_STATE_FAULT);
    assert_int_equal(fb.fault_code, 0x3210);
    close_rig(&r);
}

static int16_t sent_torque(rig_t *r, float ref_nm, uint64_t now_us)
{
    drive_command_t c = {.request = DRIVE_REQ_ENABLE,
                         .mode = DRIVE_MODE_TORQUE,
                         .reference = ref_nm,
                         .torque_min_nm = -100.0f,
                         .torque_max_nm = 100.0f};
    assert_int_equal(r->di.command(r->di.ctx, now_us, &c), DRIVE_OK);
    uint32_t v[3];
    assert_int_equal(recv_rpdo(r, 1, v), 0);
    return (int16_t)v[1];
}

static void test_torque_limits(void **st)
{
    (void)st;
    rig_t r;
    open_rig(&r, "mem:t5");
    /* 1,000 N m/s from 0 N m (where the drives start): 10 N m per 10 ms tick towards 50 N m */
    r.d.torque_rate_nmps = 1000.0f;
    assert_int_equal(sent_torque(&r, 50.0f, 0), 0);
    assert_int_equal(sent_torque(&r, 50.0f, 10000), 100); /* per mille of 100 N m */
    assert_int_equal(sent_torque(&r, 50.0f, 20000), 200);
    assert_int_equal(sent_torque(&r, -50.0f, 30000), 100); /* down at the same slope */
    assert_int_equal(sent_torque(&r, 5.0f, 40000), 50);    /* within the step: as asked */
    assert_int_equal(r.d.torque_rate_limited, 4);
    /* the first-order hold's rate is held to the limit too */
    drive_command_t c = {.request = DRIVE_REQ_ENABLE,
                         .mode = DRIVE_MODE_TORQUE,
                         .reference = 5.0f,
                         .reference_rate = 5000.0f,
                         .torque_min_nm = -100.0f,
                         .torque_max_nm = 100.0f};
    assert_int_equal(r.di.command(r.di.ctx, 50000, &c), DRIVE_OK);
    uint32_t v[3];
    assert_int_equal(recv_rpdo(&r, 2, v), 0);
    assert_int_equal((int32_t)v[1], 10000); /* 1,000 N m/s = 10,000 per mille/s */
    assert_int_equal(recv_rpdo(&r, 1, v), 0);
    /* the torque limit: +-30 N m on the reference and on the window */
    r.d.torque_rate_nmps = 0.0f;
    r.d.torque_limit_nm = 30.0f;
    assert_int_equal(sent_torque(&r, 80.0f, 60000), 300);
    assert_int_equal(sent_torque(&r, -80.0f, 70000), -300);
    assert_int_equal(r.d.torque_clamped, 2);
    c.mode = DRIVE_MODE_SPEED;
    c.torque_ff_nm = 45.0f;
    c.torque_max_nm = 90.0f;
    c.torque_min_nm = -80.0f;
    r.d.ticks = 10; /* RPDO3 goes out on a change or every 10th tick */
    r.d.last_lim[0] = 0;
    assert_int_equal(r.di.command(r.di.ctx, 80000, &c), DRIVE_OK);
    assert_int_equal(recv_rpdo(&r, 3, v), 0);
    assert_int_equal(v[0], 300);
    assert_int_equal(v[1], 300);
    assert_int_equal(recv_rpdo(&r, 2, v), 0);
    assert_int_equal((int16_t)v[0], 300); /* the torque offset clamped */
    assert_int_equal(recv_rpdo(&r, 1, v), 0);
    /* torque actual beyond the limit plus its margin trips (0x8311) */
    r.d.torque_trip_nm = 33.0f;
    cia402_drive_on_sync(&r.d, 1, 90000);
    uint32_t v1[3] = {0x0637, 320, 0}; /* 32 N m: within */
    tpdo(&r, 1, v1);
    co_master_poll(&r.m, 90000);
    assert_false(r.m.tripped);
    cia402_drive_on_sync(&r.d, 2, 100000);
    v1[1] = (uint16_t)(int16_t)-340; /* -34 N m */
    tpdo(&r, 1, v1);
    co_master_poll(&r.m, 100000);
    assert_true(r.m.tripped);
    assert_int_equal(r.m.trip_code, CIA402_DRIVE_FAULT_EXCESS_TORQUE);
    assert_non_null(
        strstr(r.m.trip_cause, "excess torque: DM drive at -34.0 N m (limit 33.0 N m)"));
    /* the safe state is at once: no rate limit on the way to 0 N m */
    r.d.torque_rate_nmps = 1.0f;
    assert_int_equal(sent_torque(&r, 30.0f, 110000), 0);
    close_rig(&r);
}

static void tpdo_n_at(rig_t *r, uint8_t pdo, const uint32_t *v, int64_t stamp_ns)
{
    canopen_msg_t m = {.cob_id = canopen_cob_tpdo(pdo, 1)};
    canopen_pdo_pack(co_pdo_drive_tpdo(pdo), v, &m);
    assert_int_equal(co_send(r->peer, &m, stamp_ns), 0);
}

static void tpdo_at(rig_t *r, const uint32_t *v, int64_t stamp_ns)
{
    tpdo_n_at(r, 1, v, stamp_ns);
}

static void test_sync_window_and_timeout(void **st)
{
    (void)st;
    rig_t r;
    open_rig(&r, "mem:t6");
    r.d.tpdo_misses_max = 3;
    uint32_t v1[3] = {0x0637, 100, 0};
    /* a TPDO1 received after the window of its SYNC belongs to none: discarded */
    cia402_drive_on_sync(&r.d, 1, 10000);
    r.d.window_end_ns = 15000000;
    tpdo_at(&r, v1, 15000001);
    co_master_poll(&r.m, 10000);
    assert_false(cia402_drive_fresh(&r.d));
    assert_int_equal(r.d.tpdo_outside_window, 1);
    tpdo_at(&r, v1, 14999999);
    co_master_poll(&r.m, 10000);
    assert_false(cia402_drive_fresh(&r.d)); /* its TPDO2 (position) is still to come */
    uint32_t v2[3] = {4096, 0, 10};
    tpdo_n_at(&r, 2, v2, 14999999);
    co_master_poll(&r.m, 10000);
    assert_true(cia402_drive_fresh(&r.d));
    /* three SYNCs without TPDO1 (tpdo_timeout_syncs = 3): the third trips, not the second */
    cia402_drive_on_sync(&r.d, 2, 20000);
    cia402_drive_on_sync(&r.d, 3, 30000);
    cia402_drive_on_sync(&r.d, 4, 40000);
    assert_false(r.m.tripped);
    cia402_drive_on_sync(&r.d, 5, 50000);
    assert_true(r.m.tripped);
    assert_int_equal(r.d.misses_in_row_max, 3);
    assert_non_null(strstr(r.m.trip_cause, "for 3 SYNCs (1 TPDOs so far received outside"));
    close_rig(&r);
}

static void test_trace_miss_guard(void **st)
{
    (void)st;
    rig_t r;
    open_rig(&r, "mem:t7");
    cia402_drive_t dyno;
    drive_if_t dyno_if;
    co_source_t src;
    bench_meter_t meter;
    cia402_drive_init(&dyno, &r.m, 2, "dyno drive", &scale);
    assert_int_equal(cia402_drive_bind(&dyno, NULL, &dyno_if), 0);
    assert_int_equal(co_source_bind(&src, &r.m, 3, NULL, &meter), 0);
    co_sync_t s;
    bench_clock_t clk;
    /* real time at a 2 ms period, nobody answering: each tick waits its 1 ms window */
    assert_int_equal(co_sync_bind(&s, &r.m, &r.d, &dyno, &src, NULL, 2000, true, 8, &clk), 0);
    hil_limits_t l = hil_limits_defaults();
    l.tpdo_timeout_syncs = 10;
    l.trace_miss_max = 2;
    bench_plant_params_t pp;
    bench_plant_defaults(&pp);
    co_sync_set_limits(&s, &l, &pp);
    assert_int_equal(s.window_us, 1000);
    assert_float_equal(r.d.torque_limit_nm, 130.0f, 1e-3f);
    assert_float_equal(r.d.torque_trip_nm, 143.0f, 1e-3f);
    uint64_t dropped = 0;
    s.trace_dropped = &dropped;
    char err[128];
    assert_int_equal(clk.wait_until(clk.ctx, 0, err, sizeof err), 0);
    dropped = 2; /* as many as allowed */
    assert_int_equal(clk.wait_until(clk.ctx, 2000, err, sizeof err), 0);
    assert_false(r.m.tripped);
    dropped = 3;
    assert_int_equal(clk.wait_until(clk.ctx, 4000, err, sizeof err), 0);
    assert_true(r.m.tripped);
    assert_int_equal(r.m.trip_code, CO_SYNC_FAULT_TRACE_MISS);
    assert_non_null(strstr(r.m.trip_cause, "3 trace samples lost"));
    assert_int_equal(r.m.trip_us, 4000);
    co_sync_free(&s);
    close_rig(&r);
}

/* an SDO server (a simulated slave) on the other node, answering while the client waits */
static co_slave_t slave;
static can_bus_t *slave_bus;

static void pump_slave(void *ctx)
{
    (void)ctx;
    can_frame_t f;
    canopen_msg_t m;
    while (can_bus_recv(slave_bus, &f) == CAN_BUS_OK)
        if (!co_msg_from_frame(&f, &m))
            co_slave_handle(&slave, &m, 0);
}

static void heartbeat(rig_t *r, uint8_t n, canopen_nmt_state_t st)
{
    canopen_msg_t m;
    canopen_heartbeat_encode(&m, n, st);
    assert_int_equal(co_send(r->peer, &m, 0), 0);
}

/* After the NMT start a node's pre-operational heartbeats may still be in flight (a delaying
 * link): not a trip until the node has said operational, or the consumer time has passed. */
static void test_nmt_start_window(void **st)
{
    (void)st;
    rig_t r;
    open_rig(&r, "mem:t9");
    r.m.running = false;
    r.m.node[0].heartbeat_timeout_ms = 150;
    assert_int_equal(co_master_start(&r.m, 1000000), 0);
    heartbeat(&r, 1, CANOPEN_NMT_STATE_PRE_OPERATIONAL); /* sent before the start arrived */
    co_master_poll(&r.m, 1010000);
    assert_false(r.m.tripped);
    heartbeat(&r, 1, CANOPEN_NMT_STATE_OPERATIONAL);
    co_master_poll(&r.m, 1050000);
    assert_false(r.m.tripped);
    co_master_poll(&r.m, 1200000); /* past the window: operational, so no trip */
    assert_false(r.m.tripped);
    heartbeat(&r, 1, CANOPEN_NMT_STATE_PRE_OPERATIONAL); /* now it left operational */
    co_master_poll(&r.m, 1210000);
    assert_true(r.m.tripped);
    assert_non_null(strstr(r.m.trip_cause, "DM drive (node 1) left operational (NMT state 0x7F)"));
    close_rig(&r);

    open_rig(&r, "mem:t10"); /* a node that never enters operational */
    r.m.running = false;
    r.m.node[0].heartbeat_timeout_ms = 150;
    assert_int_equal(co_master_start(&r.m, 1000000), 0);
    heartbeat(&r, 1, CANOPEN_NMT_STATE_PRE_OPERATIONAL);
    co_master_poll(&r.m, 1100000);
    assert_false(r.m.tripped);
    heartbeat(&r, 1, CANOPEN_NMT_STATE_PRE_OPERATIONAL);
    co_master_poll(&r.m, 1151000);
    assert_true(r.m.tripped);
    assert_non_null(strstr(r.m.trip_cause,
                           "DM drive (node 1) not operational 150 ms after the NMT start (NMT "
                           "state 0x7F)"));
    close_rig(&r);
}

static void test_sdo_client_server(void **st)
{
    (void)st;
    char err[256];
    can_bus_t *mb;
    assert_int_equal(can_bus_open(&mb, "mem:sdo", NULL, err, sizeof err), 0);
    assert_int_equal(can_bus_open(&slave_bus, "mem:sdo", NULL, err, sizeof err), 0);
    co_slave_app_t app = {0};
    co_od_entry_t extra[] = {
        {.index = 0x2F00, .type = CO_T_STRING, .access = CO_RW, .name = "note"}};
    assert_int_equal(co_slave_init(&slave, slave_bus, 5, 0x00020192u, "a rather long device name",
                                   extra, 1, &app),
                     0);
    slave.nmt = CANOPEN_NMT_STATE_PRE_OPERATIONAL;
    co_sdo_client_t c;
    co_sdo_client_init(&c, mb);
    c.pump = pump_slave;
    uint32_t v = 0;
    assert_int_equal(co_sdo_read_u32(&c, 5, 0x1000, 0, &v, err, sizeof err), 0);
    assert_int_equal(v, 0x00020192u);
    char name[40];
    size_t n = 0;
    assert_int_equal(co_sdo_upload(&c, 5, 0x1008, 0, name, sizeof name, &n, err, sizeof err), 0);
    assert_int_equal(n, strlen("a rather long device name")); /* segmented: 25 bytes */
    assert_memory_equal(name, "a rather long device name", n);
    assert_int_equal(co_sdo_download(&c, 5, 0x2F00, 0, "sixteen bytes ok", 16, err, sizeof err), 0);
    assert_string_equal(co_od_find(&slave.od, 0x2F00, 0)->str, "sixteen bytes ok");
    assert_int_equal(co_sdo_write_u32(&c, 5, 0x1017, 0, 50, 2, err, sizeof err), 0);
    assert_int_equal(co_slave_get(&slave, 0x1017, 0), 50);
    /* aborts, in words */
    assert_int_equal(co_sdo_write_u32(&c, 5, 0x1000, 0, 1, 4, err, sizeof err), -1);
    assert_non_null(strstr(
        err,
        "SDO write 0x1000:00 of node 5: abort 0x06010002 (attempt to write a read-only object)"));
    assert_int_equal(co_sdo_read_u32(&c, 5, 0x6077, 0, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "0x06020000 (object does not exist"));
    assert_int_equal(co_sdo_read_u32(&c, 5, 0x1018, 9, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "0x06090011 (sub-index does not exist)"));
    assert_int_equal(co_sdo_write_u32(&c, 5, 0x1017, 0, 50, 4, err, sizeof err), -1);
    assert_non_null(strstr(err, "0x06070012"));
    /* a PDO map cannot change while the PDO is valid */
    co_slave_default_pdo(&slave, true, 1, 1, co_pdo_drive_tpdo(1));
    assert_int_equal(co_sdo_write_u32(&c, 5, 0x1A00, 0, 0, 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "0x08000022"));
    /* nobody at node 9: timeout, the abort sent */
    c.timeout_ms = 50;
    assert_int_equal(co_sdo_read_u32(&c, 9, 0x1000, 0, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "SDO read 0x1000:00 of node 9: no answer in 50 ms"));
    /* a malformed request at the server: a 5-byte SDO gets an abort naming the length */
    canopen_msg_t bad = {.cob_id = 0x605, .dlc = 5, .data = {0x40, 0x00, 0x10, 0x00, 0x00}};
    co_send(mb, &bad, 0);
    pump_slave(NULL);
    can_frame_t f;
    canopen_msg_t m;
    assert_int_equal(can_bus_recv(mb, &f), CAN_BUS_OK);
    co_msg_from_frame(&f, &m);
    canopen_sdo_t a;
    assert_int_equal(canopen_sdo_decode(&m, true, &a), 0);
    assert_int_equal(a.kind, CANOPEN_SDO_ABORT);
    assert_int_equal(a.abort_code, CANOPEN_SDO_ABORT_TYPE_LENGTH);
    can_bus_close(slave_bus);
    can_bus_close(mb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tpdo_decode_and_timeout),
        cmocka_unit_test(test_rpdo_encode_and_edges),
        cmocka_unit_test(test_emcy_and_overspeed_trip),
        cmocka_unit_test(test_sdo_client_server),
        cmocka_unit_test(test_torque_limits),
        cmocka_unit_test(test_sync_window_and_timeout),
        cmocka_unit_test(test_trace_miss_guard),
        cmocka_unit_test(test_nmt_start_window),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

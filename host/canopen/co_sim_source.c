/* The simulated DC source (battery emulator) as a CANopen node: voltage, current, energy meter. */
#include "host/canopen/co_sim_source.h"

#include <math.h>
#include <stdio.h>

#include "host/canopen/co_pdo_layout.h"

static const co_od_entry_t source_entries[] = {
    {.index = 0x2000,
     .type = CO_T_U16,
     .access = CO_RO,
     .mappable = true,
     .name = "DC voltage (10 mV)"},
    {.index = 0x2001,
     .type = CO_T_I16,
     .access = CO_RO,
     .mappable = true,
     .name = "DC current (10 mA)"},
    {.index = 0x2002,
     .type = CO_T_U32,
     .access = CO_RO,
     .mappable = true,
     .name = "Energy consumed (0.1 J)"},
    {.index = 0x2003,
     .type = CO_T_I32,
     .access = CO_RO,
     .mappable = true,
     .name = "Energy recovered (0.1 J)"},
    {.index = 0x2004, .type = CO_T_I32, .access = CO_RO, .mappable = true, .name = "DC power (W)"},
};

const co_od_entry_t *co_sim_source_entries(unsigned *n)
{
    *n = (unsigned)(sizeof source_entries / sizeof source_entries[0]);
    return source_entries;
}

static uint32_t counts(double x, double per_count, double lo, double hi)
{
    double c = round(x / per_count);
    return (uint32_t)(int64_t)fmin(fmax(c, lo), hi);
}

static void on_sync(void *ctx, co_slave_t *s, uint64_t now_us)
{
    co_sim_source_t *src = ctx;
    (void)now_us;
    bench_sample_t b = {0};
    src->meter->read(src->meter->ctx, &b);
    const bench_plant_outputs_t *o = &b.meter;
    co_slave_set(s, 0x2000, 0, counts(o->dc_voltage_v, CO_SOURCE_VOLTAGE_V_PER_COUNT, 0, 65535));
    co_slave_set(s, 0x2001, 0,
                 counts(o->dc_current_a, CO_SOURCE_CURRENT_A_PER_COUNT, -32768, 32767) & 0xFFFFu);
    co_slave_set(s, 0x2002, 0,
                 counts(o->dc_positive_j, CO_SOURCE_ENERGY_J_PER_COUNT, 0, 4294967295.0));
    co_slave_set(s, 0x2003, 0,
                 counts(o->dc_negative_j, CO_SOURCE_ENERGY_J_PER_COUNT, -2147483648.0, 0));
    co_slave_set(s, 0x2004, 0,
                 counts(o->dc_power_w, CO_SOURCE_POWER_W_PER_COUNT, -2147483648.0, 2147483647.0));
}

int co_sim_source_init(co_sim_source_t *src, can_bus_t *bus, uint8_t node_id,
                       const bench_meter_t *meter, char *err, size_t err_len)
{
    src->meter = meter;
    co_slave_app_t app = {.ctx = src, .on_sync = on_sync};
    unsigned n;
    const co_od_entry_t *e = co_sim_source_entries(&n);
    /* device type 0x1000: no standard profile (0), manufacturer-specific battery emulator */
    if (co_slave_init(&src->node, bus, node_id, 0x00000000u, "hevlab DC source", e, n, &app)) {
        snprintf(err, err_len, "simulated DC source: object dictionary too large");
        return -1;
    }
    for (uint8_t k = 1; k <= CO_PDO_SOURCE_TPDOS; k++)
        co_slave_default_pdo(&src->node, true, k, CANOPEN_PDO_TT_SYNC, co_pdo_source_tpdo(k));
    return 0;
}

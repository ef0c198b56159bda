/* The master's view of the DC source node: its TPDOs as the bench's meter. */
#include "host/canopen/co_source.h"

#include <string.h>

#include "common/link/canopen_pdo.h"
#include "host/canopen/co_pdo_layout.h"
#include "host/canopen/co_sim_source.h"

static void on_pdo(void *ctx, unsigned pdo, const canopen_msg_t *msg, uint64_t now_us)
{
    co_source_t *s = ctx;
    (void)now_us;
    uint32_t v[CANOPEN_PDO_ENTRIES_MAX];
    const canopen_pdo_map_t *map =
        pdo >= 1 && pdo <= CO_PDO_SOURCE_TPDOS ? &s->tpdo[pdo - 1] : NULL;
    if (!map || !map->count || canopen_pdo_unpack(map, msg, v)) {
        s->bad_pdos++;
        s->m->malformed++;
        return;
    }
    for (unsigned k = 0; k < map->count; k++) {
        switch (map->entry[k].index) {
        case 0x2000:
            s->voltage_v = (double)(uint16_t)v[k] * CO_SOURCE_VOLTAGE_V_PER_COUNT;
            break;
        case 0x2001:
            s->current_a = (double)(int16_t)v[k] * CO_SOURCE_CURRENT_A_PER_COUNT;
            break;
        case 0x2002:
            s->consumed_j = (double)v[k] * CO_SOURCE_ENERGY_J_PER_COUNT;
            break;
        case 0x2003:
            s->recovered_j = (double)(int32_t)v[k] * CO_SOURCE_ENERGY_J_PER_COUNT;
            break;
        case 0x2004:
            s->power_w = (double)(int32_t)v[k] * CO_SOURCE_POWER_W_PER_COUNT;
            break;
        default:
            break;
        }
    }
    if (pdo == 2)
        s->tpdo2_sync = s->sync_no;
    if (pdo == 1) {
        s->tpdo1_sync = s->sync_no;
        s->got = true;
    }
}

static void meter_read(void *ctx, bench_sample_t *b)
{
    const co_source_t *s = ctx;
    bench_plant_outputs_t *o = &b->meter;
    memset(o, 0, sizeof *o);
    o->t_s = (double)b->sup.t_us / 1e6;
    o->omega_dm_radps = b->sup.dm.speed_radps;
    o->omega_dyno_radps = b->sup.dyno.speed_radps;
    o->torque_dm_nm = b->sup.dm.torque_nm;
    o->torque_dyno_nm = b->sup.dyno.torque_nm;
    o->dc_voltage_v = s->voltage_v;
    o->dc_current_a = s->current_a;
    o->dc_power_w = s->power_w;
    o->dc_positive_j = s->consumed_j;
    o->dc_negative_j = s->recovered_j;
    o->angle_dm_rad = b->sup.dm.position_rad;
    b->has_meter = true;
}

int co_source_bind(co_source_t *src, co_master_t *m, uint8_t node, const co_net_node_t *net,
                   bench_meter_t *out)
{
    memset(src, 0, sizeof *src);
    src->m = m;
    src->node = net ? net->id : node;
    src->tpdo = net ? net->tpdo : co_pdo_source_tpdo(1);
    co_master_node_t *slot = co_master_add_node(m, src->node, "DC source", on_pdo, src);
    if (!slot)
        return -1;
    if (net)
        for (unsigned k = 1; k <= CO_NET_PDOS; k++)
            slot->tpdo_cob[k - 1] = co_net_cob(net, true, k);
    *out = (bench_meter_t){.ctx = src, .read = meter_read};
    return 0;
}

void co_source_on_sync(co_source_t *src, uint64_t sync_no)
{
    if (src->sync_no > 0 && src->tpdo1_sync != src->sync_no)
        src->missed++;
    src->sync_no = sync_no;
}

bool co_source_fresh(const co_source_t *src)
{
    /* both TPDOs of this SYNC: TPDO2 (the energy meter) comes last on the bus */
    return src->got && src->tpdo1_sync == src->sync_no &&
           (src->tpdo[1].count == 0 || src->tpdo2_sync == src->sync_no);
}

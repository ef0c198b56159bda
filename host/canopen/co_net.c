/* The bench's CANopen network: defaults, and the checks of PDO maps against a dictionary. */
#include "host/canopen/co_net.h"

#include <stdio.h>
#include <string.h>

#include "host/canopen/co_sim_cia402.h"
#include "host/canopen/co_sim_source.h"

void co_net_defaults(co_net_t *n)
{
    memset(n, 0, sizeof *n);
    n->master_id = 127;
    for (int r = 0; r < CO_NET_NODES; r++)
        n->node[r].id = (uint8_t)(r + 1);
    for (uint8_t k = 1; k <= CO_NET_PDOS; k++) {
        n->node[CO_NET_DM].rpdo[k - 1] = *co_pdo_drive_rpdo(k);
        n->node[CO_NET_DM].tpdo[k - 1] = *co_pdo_drive_tpdo(k);
    }
    for (uint8_t k = 1; k <= CO_PDO_SOURCE_TPDOS; k++)
        n->node[CO_NET_SOURCE].tpdo[k - 1] = *co_pdo_source_tpdo(k);
    memcpy(n->node[CO_NET_DYNO].rpdo, n->node[CO_NET_DM].rpdo, sizeof n->node[0].rpdo);
    memcpy(n->node[CO_NET_DYNO].tpdo, n->node[CO_NET_DM].tpdo, sizeof n->node[0].tpdo);
}

uint16_t co_net_cob(const co_net_node_t *n, bool tpdo, unsigned p)
{
    uint16_t cob = tpdo ? n->tpdo_cob[p - 1] : n->rpdo_cob[p - 1];
    if (cob)
        return cob;
    return tpdo ? canopen_cob_tpdo((uint8_t)p, n->id) : canopen_cob_rpdo((uint8_t)p, n->id);
}

bool co_net_cob_allowed(uint32_t cob)
{
    return (cob >= 0x181u && cob <= 0x57Fu) || (cob >= 0x680u && cob <= 0x6DFu);
}

int co_net_check_cobs(const co_net_t *n, char *why, size_t why_len)
{
    struct {
        uint16_t cob;
        co_net_role_t role;
        bool tpdo;
        unsigned p;
    } used[CO_NET_NODES * 2u * CO_NET_PDOS];
    unsigned count = 0;
    for (int r = 0; r < CO_NET_NODES; r++)
        for (int t = 0; t < 2; t++)
            for (unsigned p = 1; p <= CO_NET_PDOS; p++) {
                const canopen_pdo_map_t *m = t ? &n->node[r].tpdo[p - 1] : &n->node[r].rpdo[p - 1];
                if (!m->count)
                    continue;
                uint16_t cob = co_net_cob(&n->node[r], t == 1, p);
                for (unsigned k = 0; k < count; k++)
                    if (used[k].cob == cob) {
                        snprintf(why, why_len, "%s %sPDO%u 0x%03X is also %s %sPDO%u's",
                                 co_net_role_name((co_net_role_t)r), t ? "T" : "R", p, cob,
                                 co_net_role_name(used[k].role), used[k].tpdo ? "T" : "R",
                                 used[k].p);
                        return -1;
                    }
                used[count].cob = cob;
                used[count].role = (co_net_role_t)r;
                used[count].tpdo = t == 1;
                used[count++].p = p;
            }
    return 0;
}

const char *co_net_role_name(co_net_role_t role)
{
    return role == CO_NET_DM ? "dm" : role == CO_NET_DYNO ? "dyno" : "source";
}

co_net_obj_t co_net_lookup(const co_eds_t *e, co_net_role_t role, uint16_t index, uint8_t sub)
{
    co_net_obj_t r = {0};
    if (e) {
        const co_eds_obj_t *o = co_eds_find(e, index, sub);
        if (!o)
            return r;
        r.found = true;
        r.bits = co_eds_type_bits(o->data_type);
        r.readable = co_eds_readable(o->access);
        r.writable = co_eds_writable(o->access);
        r.mappable = o->pdo_mapping;
        return r;
    }
    unsigned n;
    const co_od_entry_t *t =
        role == CO_NET_SOURCE ? co_sim_source_entries(&n) : co_sim_cia402_entries(&n);
    for (unsigned i = 0; i < n; i++)
        if (t[i].index == index && t[i].sub == sub) {
            r.found = true;
            r.bits = 8u * co_type_size(t[i].type);
            r.readable = t[i].access != CO_WO;
            r.writable = t[i].access == CO_RW || t[i].access == CO_WO;
            r.mappable = t[i].mappable;
        }
    return r;
}

int co_net_check_map(const co_eds_t *e, co_net_role_t role, bool tpdo, const canopen_pdo_map_t *map,
                     char *why, size_t why_len)
{
    if (map->count > CANOPEN_PDO_ENTRIES_MAX) {
        snprintf(why, why_len, "more than %u objects in one PDO", CANOPEN_PDO_ENTRIES_MAX);
        return -1;
    }
    unsigned bits = 0;
    for (unsigned k = 0; k < map->count; k++) {
        const canopen_pdo_entry_t *m = &map->entry[k];
        co_net_obj_t o = co_net_lookup(e, role, m->index, m->sub);
        char obj[32];
        if (m->sub)
            snprintf(obj, sizeof obj, "object 0x%04X sub %u", m->index, m->sub);
        else
            snprintf(obj, sizeof obj, "object 0x%04X", m->index);
        if (!o.found) {
            snprintf(why, why_len, "%s is not in the dictionary", obj);
            return -1;
        }
        if (!o.mappable) {
            snprintf(why, why_len, "%s is not PDO-mappable", obj);
            return -1;
        }
        if (tpdo ? !o.readable : !o.writable) {
            snprintf(why, why_len, "%s is %s: it cannot go in a%s", obj,
                     tpdo ? "write-only" : "not writable", tpdo ? " TPDO" : "n RPDO");
            return -1;
        }
        if (m->bits != o.bits) {
            snprintf(why, why_len, "%s has %u bits, not %u", obj, o.bits, m->bits);
            return -1;
        }
        if (m->bits != 8u && m->bits != 16u && m->bits != 32u) {
            snprintf(why, why_len, "%s: hevlab maps 8, 16 or 32-bit objects only", obj);
            return -1;
        }
        bits += m->bits;
    }
    if (bits > 64u) {
        snprintf(why, why_len, "%u bytes mapped: a PDO carries 8 at most", bits / 8u);
        return -1;
    }
    return 0;
}

/* The PDO number (1..) mapping index, 0 if none; counts how many map it. */
static unsigned where(const canopen_pdo_map_t *maps, uint16_t index, unsigned *times)
{
    unsigned at = 0;
    *times = 0;
    for (unsigned p = 0; p < CO_NET_PDOS; p++)
        for (unsigned k = 0; k < maps[p].count; k++)
            if (maps[p].entry[k].index == index) {
                if (!at)
                    at = p + 1u;
                ++*times;
            }
    return at;
}

int co_net_check_roles(const co_net_node_t *n, co_net_role_t role, char *why, size_t why_len)
{
    unsigned times;
    if (role == CO_NET_SOURCE) {
        for (uint16_t idx = 0x2000; idx <= 0x2004; idx++)
            if (!where(n->tpdo, idx, &times) || where(n->tpdo, idx, &times) > 2u) {
                snprintf(why, why_len, "object 0x%04X (the energy meter) must be in tpdo1 or tpdo2",
                         idx);
                return -1;
            }
        if (n->tpdo[2].count || n->rpdo[0].count || n->rpdo[1].count || n->rpdo[2].count) {
            snprintf(why, why_len, "the DC source has tpdo1 and tpdo2 only");
            return -1;
        }
        return 0;
    }
    /* every RPDO object once (two PDOs writing it would race within the tick), and one the
     * master has a value for: anything else would be sent as 0 */
    static const uint16_t filled[] = {0x6040, 0x6071, 0x60FF, 0x60B2,
                                      0x2100, 0x6060, 0x60E0, 0x60E1};
    for (unsigned p = 0; p < CO_NET_PDOS; p++)
        for (unsigned k = 0; k < n->rpdo[p].count; k++) {
            bool known = false;
            for (unsigned i = 0; i < sizeof filled / sizeof filled[0]; i++)
                known = known || n->rpdo[p].entry[k].index == filled[i];
            if (!known || n->rpdo[p].entry[k].sub) {
                snprintf(why, why_len,
                         "object 0x%04X in rpdo%u: the master sends 0x6040, 0x6071, 0x60FF, "
                         "0x60B2, 0x2100, 0x6060, 0x60E0 and 0x60E1 only",
                         n->rpdo[p].entry[k].index, p + 1u);
                return -1;
            }
        }
    for (unsigned p = 0; p < CO_NET_PDOS; p++)
        for (unsigned k = 0; k < n->rpdo[p].count; k++)
            if (where(n->rpdo, n->rpdo[p].entry[k].index, &times) && times > 1u) {
                snprintf(why, why_len, "object 0x%04X is mapped in more than one RPDO",
                         n->rpdo[p].entry[k].index);
                return -1;
            }
    if (where(n->rpdo, 0x6040, &times) != 1u) {
        snprintf(why, why_len, "the controlword 0x6040 must be in rpdo1 (it commits the tick)");
        return -1;
    }
    if (!where(n->rpdo, 0x6071, &times) || !where(n->rpdo, 0x60FF, &times)) {
        snprintf(why, why_len,
                 "target torque 0x6071 and target velocity 0x60FF must be in an RPDO");
        return -1;
    }
    /* the statusword in TPDO1 (every SYNC) and in TPDO3 (on a change: the enable sequence runs
     * between SYNCs on it) */
    for (unsigned p = 0; p < CO_NET_PDOS; p += 2) {
        unsigned has = 0;
        for (unsigned k = 0; k < n->tpdo[p].count; k++)
            has += n->tpdo[p].entry[k].index == 0x6041;
        if (!has) {
            snprintf(why, why_len, "the statusword 0x6041 must be in tpdo%u (%s)", p + 1u,
                     p ? "on a change: the enable sequence waits on it" : "every SYNC");
            return -1;
        }
    }
    static const uint16_t sync_objs[] = {0x6077, 0x606C};
    for (unsigned i = 0; i < 2; i++) {
        unsigned at = where(n->tpdo, sync_objs[i], &times);
        if (at != 1u && at != 2u) {
            snprintf(why, why_len, "object 0x%04X must be in tpdo1 or tpdo2 (sent every SYNC)",
                     sync_objs[i]);
            return -1;
        }
    }
    return 0;
}

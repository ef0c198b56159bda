/* The master's view of the DC source node: its TPDOs as the bench's meter (bench_meter_t), so
 * the energy ledger comes from the DC source's own measurements, as the source measured it. */
#ifndef CO_SOURCE_H
#define CO_SOURCE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/canopen_pdo.h"
#include "host/bench/bench_sample.h"
#include "host/canopen/co_master.h"
#include "host/canopen/co_net.h"

typedef struct {
    co_master_t *m;
    uint8_t node;
    double voltage_v, current_a, power_w, consumed_j, recovered_j;
    uint64_t sync_no, tpdo1_sync, tpdo2_sync, missed, bad_pdos;
    bool got;
    const canopen_pdo_map_t *tpdo; /* its TPDO1/TPDO2 maps: co_pdo_layout's or the bench file's */
} co_source_t;

/* Registers the node with the master and fills the meter (src must outlive it). net: the bench
 * file's node (its id, TPDO maps and COB-ids), or NULL for node id `node` with co_pdo_layout's
 * maps on CiA 301's predefined set. */
int co_source_bind(co_source_t *src, co_master_t *m, uint8_t node, const co_net_node_t *net,
                   bench_meter_t *out);
void co_source_on_sync(co_source_t *src, uint64_t sync_no);
bool co_source_fresh(const co_source_t *src);

#endif

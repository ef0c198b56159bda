/* The simulated DC source (battery emulator) as a CANopen node: bus voltage, current, power and
 * its energy meter as manufacturer objects 0x2000-0x2004 (data/eds/hevlab_dc_source.eds). */
#ifndef CO_SIM_SOURCE_H
#define CO_SIM_SOURCE_H

#include "host/bench/bench_sample.h"
#include "host/canopen/co_slave.h"

/* Scales of the source's objects (defined once, here and in the EDS). */
#define CO_SOURCE_VOLTAGE_V_PER_COUNT 0.01 /* 0x2000 u16 */
#define CO_SOURCE_CURRENT_A_PER_COUNT 0.01 /* 0x2001 i16 */
#define CO_SOURCE_ENERGY_J_PER_COUNT 0.1   /* 0x2002 u32, 0x2003 i32 */
#define CO_SOURCE_POWER_W_PER_COUNT 1.0    /* 0x2004 i32 */

typedef struct {
    co_slave_t node;
    const bench_meter_t *meter; /* the plant's DC-link instruments */
} co_sim_source_t;

int co_sim_source_init(co_sim_source_t *src, can_bus_t *bus, uint8_t node_id,
                       const bench_meter_t *meter, char *err, size_t err_len);
const co_od_entry_t *co_sim_source_entries(unsigned *n);

#endif

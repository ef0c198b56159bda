/* A simulated CiA 402 drive on the bus: a CANopen slave whose application is one simulated
 * drive of the bench (host/bench/sim_drive behind the drive seam: its state machine is used,
 * not copied). Controlword/targets from RPDOs, statusword/actuals in TPDOs, quick stop and fault
 * reactions, abort connection option 0x6007 on a lost master. */
#ifndef CO_SIM_CIA402_H
#define CO_SIM_CIA402_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/cia402.h"
#include "host/bench/drive_if.h"
#include "host/canopen/co_slave.h"

/* hevlab's manufacturer objects of the simulated drives (documented in data/eds/):
 * 0x2100 reference rate (i32: per mille of rated torque per second in torque mode, velocity
 * units per second in velocity mode; the first-order hold of drive_command_t), 0x2101 velocity
 * unit (u32, micro-rad/s per count), 0x2102 position increments per revolution (u32). */
#define CO_SIM_OBJ_REFERENCE_RATE 0x2100u
#define CO_SIM_OBJ_VELOCITY_UNIT 0x2101u
#define CO_SIM_OBJ_INCREMENTS 0x2102u
/* The error code a "drive fault" injection reports (CiA 402: 0x2310 continuous over-current). */
#define CO_SIM_FAULT_INJECTED 0x2310u

typedef struct {
    co_slave_t node;
    const drive_if_t *drive;
    cia402_scale_t scale;
    uint16_t prev_cw;
    bool latched; /* a comm loss (0x6007 = 1) or an injected fault: reported as fault */
    uint16_t latched_code;
    drive_state_t last_state;
    uint16_t last_code, last_sw;
    uint64_t inject_fault_us; /* 0 = none: at this node time the drive faults */
    uint64_t emcys_sent, comm_losses;
} co_sim_cia402_t;

/* Builds the node (id, name) over a drive of the seam with its scaling and the default PDOs
 * (the ones the master configures; docs/hil.md). 0, or -1 with a message. */
int co_sim_cia402_init(co_sim_cia402_t *d, can_bus_t *bus, uint8_t node_id, const char *name,
                       const drive_if_t *drive, const cia402_scale_t *scale, char *err,
                       size_t err_len);

/* The dictionary entries of the drive application (for the EDS writer): count in *n. */
const co_od_entry_t *co_sim_cia402_entries(unsigned *n);

#endif

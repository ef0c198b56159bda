/* A simulated CiA 402 drive over one machine of sim/bench/bench_plant, behind the drive seam. */
#ifndef SIM_DRIVE_H
#define SIM_DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "host/bench/drive_if.h"
#include "sim/bench/bench_plant.h"

/* Dead-man time (project default, like a CiA 402 drive's RPDO timeout): no command for this
 * long while operation is enabled and the drive goes to quick stop, then to fault. */
#define SIM_DRIVE_DEADMAN_US 100000u
/* Quick stop / fault reaction: zero torque (the machine coasts) for this long, then the next
 * state (fault after a dead-man, switch on disabled after a requested quick stop). */
#define SIM_DRIVE_REACTION_US 50000u
/* EMCY / 0x603F error code of a dead-man trip (CiA 301: 0x8250 RPDO timeout). */
#define SIM_DRIVE_FAULT_RPDO_TIMEOUT 0x8250u

typedef struct {
    bench_plant_t *plant;
    plant_drive_id_t id;
    drive_state_t state; /* starts in switch on disabled */
    uint16_t fault_code;
    drive_command_t cmd;      /* the last command received */
    uint64_t last_command_us; /* when it arrived (plant time) */
    uint64_t reaction_end_us; /* quick stop / fault reaction: when it completes */
    bool fault_pending;       /* the reaction ends in FAULT (dead-man), else switch on disabled */
    bool powered;             /* the plant follows cmd (operation enabled), else 0 N m torque */
    uint32_t deadman_us;      /* SIM_DRIVE_DEADMAN_US unless changed after bind */
    uint32_t deadman_trips;
} sim_drive_t;

/* Binds d to one machine of the plant and fills the seam over it (d must outlive out). */
void sim_drive_bind(sim_drive_t *d, bench_plant_t *plant, plant_drive_id_t id, drive_if_t *out);

/* The drive's own timers at plant time t_us (dead-man, end of a quick stop or fault reaction);
 * called by whatever advances the plant (sim_bench's clock), never by the master. */
void sim_drive_watch(sim_drive_t *d, uint64_t t_us);

#endif

/* A CiA 402 drive on the CANopen bus behind the drive seam (host/bench/drive_if.h): the command
 * goes out as RPDOs, the feedback is the TPDOs of the last SYNC. The supervisor is unchanged. */
#ifndef CIA402_DRIVE_H
#define CIA402_DRIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/link/canopen_pdo.h"
#include "common/link/cia402.h"
#include "host/bench/drive_if.h"
#include "host/canopen/co_master.h"
#include "host/canopen/co_net.h"
#include "host/canopen/co_pdo_layout.h"

/* TPDO timeout: this many SYNCs in a row without the drive's TPDO1 and it is reported in fault
 * (both drives then go to their safe state through the supervisor: within two periods). The
 * default of tpdo_misses_max; the bench file's [hil] tpdo_timeout_syncs may set 1 to 10. */
#define CIA402_DRIVE_TPDO_MISSES_MAX 2u
/* Error code the feedback carries for a master-side TPDO timeout (CiA 301: communication). */
#define CIA402_DRIVE_FAULT_TPDO_TIMEOUT 0x8100u

typedef struct {
    co_master_t *m;
    uint8_t node;
    char name[24];
    cia402_scale_t scale;
    /* the TPDOs of the last SYNC */
    uint16_t statusword, error_code;
    int16_t torque_permille;
    int32_t velocity;
    int32_t position_inc, position_prev;
    bool position_init;
    double position_rad; /* unwrapped (the i32 increments wrap) */
    int8_t mode_display;
    uint64_t sync_no;    /* SYNCs sent (co_sync sets it) */
    uint64_t tpdo1_sync; /* the SYNC of the last TPDO1 */
    bool got_tpdo1;
    uint64_t tpdo2_sync; /* the SYNC of the last TPDO2 (position, error code, mode display) */
    uint64_t sample_us;  /* bench time of that SYNC */
    /* lost or late frames: TPDO1s that did not arrive for their SYNC */
    uint64_t tpdo_missed, tpdo_late, bad_pdos, rpdos_sent;
    uint32_t misses_in_row, misses_in_row_max; /* SYNCs in a row without TPDO1: now, longest */
    bool comm_fault;
    uint16_t comm_code;
    /* what went out last (RPDO3 on change, the controlword for the fault-reset edge) */
    uint16_t last_cw;
    uint16_t last_lim[2];
    canopen_msg_t last_rpdo3; /* sent again on a change of its contents, every 10th tick */
    /* the PDO maps (CO_PDO_DRIVE_RPDOS / TPDOS each): co_pdo_layout's, or the bench file's */
    const canopen_pdo_map_t *rpdo, *tpdo;
    uint16_t rpdo_cob[CO_PDO_DRIVE_RPDOS]; /* predefined for the node id, or the bench file's */
    uint32_t ticks;
    /* the limits of the bench file (co_sync_set_limits sets them; 0 = off) */
    float speed_limit_radps;  /* overspeed guard: |velocity actual| above it trips */
    float torque_limit_nm;    /* the commanded torque (and the torque window) clamped to +-it */
    float torque_trip_nm;     /* |torque actual| above it trips (the limit plus a margin) */
    float torque_rate_nmps;   /* the commanded torque moves at most this many N m per second */
    uint32_t tpdo_misses_max; /* TPDO timeout after this many SYNCs (init: the default 2) */
    /* the synchronous window (CiA 301 0x1007): in real time a TPDO1/TPDO2 received (kernel time
     * stamp, CLOCK_REALTIME ns) after window_end_ns belongs to no SYNC: discarded (0 = open) */
    int64_t window_end_ns;
    uint64_t tpdo_outside_window;
    /* the torque the master commanded last (target torque 0x6071 in torque mode, torque offset
     * 0x60B2 in speed mode) and when: the rate limit's state */
    float last_torque_nm;
    uint64_t last_command_us;
    bool commanded;
    uint64_t torque_clamped, torque_rate_limited; /* ticks on which the limits acted */
} cia402_drive_t;

/* Error code of an overspeed trip (CiA 402: 0x8400 velocity speed controller). */
#define CIA402_DRIVE_FAULT_OVERSPEED 0x8400u
/* Error code of a torque-actual trip (CiA 402: 0x8311 excess torque). */
#define CIA402_DRIVE_FAULT_EXCESS_TORQUE 0x8311u

void cia402_drive_init(cia402_drive_t *d, co_master_t *m, uint8_t node, const char *name,
                       const cia402_scale_t *scale);
/* Registers the drive with the master and fills the seam (d must outlive out). net: the bench
 * file's node (its PDO maps and COB-ids, the TPDOs dispatched on those), or NULL for
 * co_pdo_layout's maps on CiA 301's predefined set. */
int cia402_drive_bind(cia402_drive_t *d, const co_net_node_t *net, drive_if_t *out);

/* A new SYNC went out (sync number, bench time): the TPDOs that follow belong to it. Counts a
 * miss when the previous SYNC's TPDO1 never came. */
void cia402_drive_on_sync(cia402_drive_t *d, uint64_t sync_no, uint64_t t_us);
/* True when the TPDO1 of the last SYNC has arrived. */
bool cia402_drive_fresh(const cia402_drive_t *d);

/* The torque the master sends for a wanted torque `want_nm` at bench time now_us: clamped to
 * +-torque_limit_nm, then moved from the last commanded torque by at most torque_rate_nmps
 * times the time since the last command (each limit off when 0). Updates the rate limit's
 * state and the counters. */
float cia402_drive_limit_torque(cia402_drive_t *d, float want_nm, uint64_t now_us);

#endif

/* Scenarios of the FIL run: watchdog hang, STOP+START, speed-board reset or power loss, hostile
 * serial input, and what the PC saw of them. */
#ifndef FIL_SCENARIO_H
#define FIL_SCENARIO_H

#include <stdbool.h>
#include <stdint.h>

#include "sim/avr/fil_config.h"
#include "sim/avr/fil_pc.h"
#include "sim/avr/fil_sched.h"
#include "common/link/msg_serial.h"

typedef struct {
    const fil_config_t
        *cfg; /* the times: hang_at_s, restart_at_s, speed_reset_at_s/speed_off_s, garbage_at_s */
    fil_summary_t *sum;
    fil_sched_t *sched;             /* the run clock; the speed board's power */
    fil_pc_t *pc;                   /* injections go out through the PC */
    void (*speed_reset)(void *ctx); /* resets the speed core (its firmware boots) */
    void *ctx;
    uint32_t rng;
    bool hang_sent, restart_sent, restart_seen, garbage_done, speed_reset_done;
    double spd_on_at_s;  /* the speed board is back at this run time (< 0: done) */
    bool vcu_reset_seen; /* a watchdog boot INFO came: the next telemetry is the first after it */
} fil_scenario_t;

void fil_scenario_init(fil_scenario_t *sc, const fil_config_t *cfg, fil_summary_t *sum,
                       fil_sched_t *sched, fil_pc_t *pc, void (*speed_reset)(void *ctx), void *ctx);
/* Every 1 ms of VCU time (not with a pty): the injections that are due. */
void fil_scenario_tick(fil_scenario_t *sc);
/* Observations (fil_pc_hooks_t): resets and their causes, faults, the motor command after the
 * scenario. */
void fil_scenario_on_info(fil_scenario_t *sc, const msg_info_t *info, const msg_telemetry_t *last);
void fil_scenario_on_telemetry(fil_scenario_t *sc, const msg_telemetry_t *t);

#endif

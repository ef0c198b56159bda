/* Scenarios of the FIL run (see fil_scenario.h): injected through the PC side and the speed board's
 * reset line and power. */
#include "sim/avr/fil_scenario.h"

#include "common/link/frame.h"

void fil_scenario_init(fil_scenario_t *sc, const fil_config_t *cfg, fil_summary_t *sum,
                       fil_sched_t *sched, fil_pc_t *pc, void (*speed_reset)(void *ctx), void *ctx)
{
    sc->cfg = cfg;
    sc->sum = sum;
    sc->sched = sched;
    sc->pc = pc;
    sc->speed_reset = speed_reset;
    sc->ctx = ctx;
    sc->rng = 0x1234567u;
    sc->hang_sent = sc->restart_sent = sc->restart_seen = sc->garbage_done = sc->speed_reset_done =
        false;
    sc->spd_on_at_s = -1.0;
    sc->vcu_reset_seen = false;
}

static uint32_t rng_next(fil_scenario_t *sc)
{
    sc->rng ^= sc->rng << 13;
    sc->rng ^= sc->rng >> 17;
    sc->rng ^= sc->rng << 5;
    return sc->rng;
}

/* Hostile input: noise, false syncs with long lengths, frames with a bad CRC, unknown versions. */
static void garbage(fil_scenario_t *sc)
{
    uint32_t n = sc->cfg->garbage_bytes;
    uint8_t b[64];
    while (n > 0) {
        uint32_t kind = rng_next(sc) % 4u;
        size_t len = 0;
        if (kind == 0) {
            len = 1 + rng_next(sc) % 32u;
            for (size_t i = 0; i < len; i++)
                b[i] = (uint8_t)rng_next(sc);
        } else if (kind == 1) {
            b[0] = FRAME_SYNC0, b[1] = FRAME_SYNC1, b[2] = (uint8_t)(49 + rng_next(sc) % 200u);
            len = 3;
        } else {
            uint8_t pl[8] = {0};
            len = frame_encode(b, sizeof b, kind == 2 ? MSG_START : (uint8_t)(0x40u | MSG_STOP),
                               (uint8_t)rng_next(sc), pl, kind == 2 ? 0 : 8);
            if (kind == 2)
                b[len - 1] ^= 0x5A; /* bad CRC on a START: must never start the car */
        }
        if (len > n)
            len = n;
        fil_pc_queue(sc->pc, b, len);
        n -= (uint32_t)len;
        sc->sum->garbage_sent += (uint32_t)len;
    }
}

void fil_scenario_tick(fil_scenario_t *sc)
{
    const fil_config_t *c = sc->cfg;
    double ta = fil_sched_run_s(sc->sched, -1.0);
    if (c->hang_at_s >= 0 && !sc->hang_sent && ta >= c->hang_at_s) {
        uint8_t key = 0xA5;
        fil_pc_send(sc->pc, MSG_TEST_HANG, &key, 1);
        sc->hang_sent = true;
    }
    if (c->restart_at_s >= 0 && !sc->restart_sent && ta >= c->restart_at_s) {
        fil_pc_send(sc->pc, MSG_STOP, NULL, 0);
        fil_pc_send(sc->pc, MSG_START, NULL, 0);
        sc->restart_sent = true;
    }
    if (c->speed_reset_at_s >= 0 && !sc->speed_reset_done && ta >= c->speed_reset_at_s) {
        sc->sched->spd_off = c->speed_off_s > 0;
        sc->spd_on_at_s = ta + c->speed_off_s;
        sc->sum->speed_resets++;
        sc->speed_reset_done = true;
    }
    if (sc->speed_reset_done && sc->spd_on_at_s >= 0 && ta >= sc->spd_on_at_s) {
        sc->speed_reset(sc->ctx); /* power back, or the reset line released: the firmware boots */
        sc->sched->spd_off = false;
        sc->spd_on_at_s = -1.0;
    }
    if (c->garbage_at_s >= 0 && !sc->garbage_done && ta >= c->garbage_at_s) {
        garbage(sc);
        sc->garbage_done = true;
    }
}

void fil_scenario_on_info(fil_scenario_t *sc, const msg_info_t *info, const msg_telemetry_t *last)
{
    fil_summary_t *s = sc->sum;
    if (info->reset_cause & 0x08u) {
        s->watchdog_resets++;
        s->soc_before_reset_ppm = last ? (int32_t)last->soc_ppm : -1;
        s->watchdog_info_s = fil_sched_run_s(sc->sched, -1.0);
        sc->vcu_reset_seen = true;
    }
}

void fil_scenario_on_telemetry(fil_scenario_t *sc, const msg_telemetry_t *t)
{
    const fil_config_t *c = sc->cfg;
    fil_summary_t *s = sc->sum;
    if (sc->vcu_reset_seen) { /* the first telemetry after a watchdog reset */
        s->run_state_after_reset = t->run_state;
        s->soc_after_reset_ppm = (int32_t)t->soc_ppm;
        sc->vcu_reset_seen = false;
    }
    double ta = fil_sched_run_s(sc->sched, 0.0);
    if ((t->fault_flags & MSG_FAULT_DEADMAN) && s->deadman_fault_s < 0)
        s->deadman_fault_s = ta;
    if ((t->fault_flags & MSG_FAULT_SPEED_LINK) && s->speed_link_fault_s < 0)
        s->speed_link_fault_s = ta;
    if (sc->restart_sent && !sc->restart_seen) {
        s->i2c_errors_at_restart = t->i2c_errors;
        sc->restart_seen = true;
    }
    double scen = c->heartbeat_stop_s >= 0   ? c->heartbeat_stop_s
                  : c->speed_reset_at_s >= 0 ? c->speed_reset_at_s
                                             : c->io_stop_s;
    if (scen >= 0 && ta > scen && t->motor_speed_cmd_rpm == 0 && s->motor_zero_s < 0)
        s->motor_zero_s = ta;
}

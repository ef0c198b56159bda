/* Firmware-in-the-loop run (see fil_harness.h): wires the parts (scheduler, Hall source, front end,
 * PC side, scenarios, replay, profiler) to the two cores and the car. */
#include "sim/avr/fil_harness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <avr_eeprom.h>
#include <avr_ioport.h>
#include <sim_cycle_timers.h>

#include "sim/avr/fil_conform.h"
#include "sim/avr/fil_core.h"
#include "sim/avr/fil_front_end.h"
#include "sim/avr/fil_hall.h"
#include "sim/avr/fil_pc.h"
#include "sim/avr/fil_profiler.h"
#include "sim/avr/fil_scenario.h"
#include "sim/avr/fil_sched.h"
#include "sim/avr/fil_twi_bridge.h"
#include "boards/uno/pins.h"
#include "common/link/msg_trace.h"
#include "common/hev/settings_vcu.h"

#define PLANT_STEP_CYCLES 16000u /* 1 ms */

typedef struct {
    const fil_config_t *cfg;
    fil_summary_t *sum;
    hev_run_sample_fn on_sample;
    void *ctx;
    fil_core_t vcu, spd;
    fil_twi_bridge_t bridge;
    fil_sched_t sched;
    fil_hall_t hall;
    fil_front_end_t fe;
    fil_pc_t pc;
    fil_scenario_t scen;
    fil_conform_t conf;
    fil_profiler_t prof;
    hev_car_t *car;
    hev_car_locks_t locks;
    uint32_t last_step; /* the last step record read */
    int prev_engine_state;
    bool first_sample;
    avr_cycle_count_t
        plant_last; /* VCU cycle of the last plant step (simavr's reset cancels timers) */
    char *err;
    size_t err_len;
    int fail; /* 1: the sample callback stopped the run, 2: the plant failed */
} fil_t;

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- samples (one per VCU step after START) -------------------------------------------------- */
static void summary_add(fil_t *f, const hev_run_sample_t *x, double dt)
{
    hev_run_summary_t *s = &f->sum->run;
    hev_record_add(s, x, f->first_sample, dt);
    f->first_sample = false;
    if (x->engine_state == VCU_ENGINE_RUNNING && f->prev_engine_state != VCU_ENGINE_RUNNING)
        s->engine_starts++;
    f->prev_engine_state = x->engine_state;
}

static void emit_sample(fil_t *f, const vcu_outputs_t *vo, bool run)
{
    if (!run)
        return;
    fil_sched_mark_running(&f->sched);
    const hev_car_outputs_t *o = hev_car_outputs(f->car);
    hev_run_sample_t x;
    hev_record_fill(&x, fil_sched_run_s(&f->sched, 0.0), vo, o);
    if (f->cfg->mode == FIL_MODE_CYCLE) /* the step's instant: its sample is read 10 ms after it */
        x.cycle_mps =
            drive_cycle_speed_mps(&f->conf.cycle, (float)(x.t_s - 0.01 > 0.0 ? x.t_s - 0.01 : 0.0));
    summary_add(f, &x, 0.01);
    if (f->on_sample && f->on_sample(f->ctx, &x) != 0)
        f->fail = 1;
}

/* ---- test points -------------------------------------------------------------------------------
 */
/* The VCU's test point rises at the start of a step: the record of the previous step is complete.
 */
static void on_vcu_tp(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    fil_t *f = param;
    avr_t *avr = f->vcu.avr;
    if (!value) {
        fil_profiler_vcu_fall(&f->prof, avr->cycle);
        return;
    }
    fil_profiler_vcu_rise(&f->prof, avr->cycle);
    uint32_t step, dt_us;
    vcu_inputs_t in;
    vcu_outputs_t out;
    msg_trace_unpack(avr->data + f->conf.trace_addr, &step, &dt_us, &in, &out);
    bool fresh = step != 0 && step != f->last_step;
    fil_profiler_step(&f->prof, fresh && in.run, step, &out);
    if (fresh) {
        if (f->cfg->conformance && f->cfg->mode != FIL_MODE_IO)
            fil_conform_step(&f->conf, &f->cfg->settings, step, dt_us, &in, &out, f->sum);
        f->last_step = step;
        if (f->cfg->mode != FIL_MODE_IO)
            emit_sample(f, &out, in.run);
    }
}

static void on_spd_tp(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    fil_t *f = param;
    fil_profiler_speed_tp(&f->prof, value != 0, f->spd.avr->cycle);
}

/* ---- resets: what simavr's reset of a core forgets
 * ----------------------------------------------- */
/* The VCU: external pin levels and the extint polling mode. */
static void vcu_pins_after_reset(fil_t *f)
{
    fil_front_end_jumpers(&f->fe, &f->locks);
    fil_core_after_reset(&f->vcu);
}

/* The speed board: the extint polling mode, the Hall pins' external levels, the Hall edge timers
 * and the bridge's delivery timer (a reset cancels the core's cycle timers); a TWI transfer in
 * flight is lost. */
static void spd_reset(void *param)
{
    fil_t *f = param;
    avr_reset(f->spd.avr);
    fil_core_after_reset(&f->spd);
    fil_twi_bridge_slave_reset(&f->bridge);
    fil_hall_after_reset(&f->hall);
}

/* ---- PC-side hooks
 * ------------------------------------------------------------------------------- */
static void pc_on_boot(void *param)
{
    vcu_pins_after_reset(param); /* simavr's reset forgot the external pin levels */
}

static void pc_on_info(void *param, const msg_info_t *info, const msg_telemetry_t *last)
{
    fil_scenario_on_info(&((fil_t *)param)->scen, info, last);
}

static void pc_on_telemetry(void *param, const msg_telemetry_t *t)
{
    fil_scenario_on_telemetry(&((fil_t *)param)->scen, t);
}

static void pc_on_io_step(void *param, const vcu_outputs_t *out, bool run)
{
    emit_sample(param, out, run);
}

/* ---- plant: every 1 ms of VCU time
 * --------------------------------------------------------------- */
static avr_cycle_count_t plant_step(avr_t *avr, avr_cycle_count_t when, void *param)
{
    fil_t *f = param;
    f->plant_last = avr->cycle;
    hev_car_inputs_t u;
    memset(&u, 0, sizeof u);
    fil_front_end_actuators(&f->fe, &u);
    u.locks = f->locks;
    if (hev_car_advance(f->car, &u, 1e-3, f->err, f->err_len) != 0) {
        f->fail = 2;
        return 0;
    }
    const hev_car_outputs_t *o = hev_car_outputs(f->car);
    fil_front_end_sensors(&f->fe, o);
    if (f->cfg->mode == FIL_MODE_DRIVER) {
        float ta = (float)fil_sched_run_s(&f->sched, 0.0);
        fil_front_end_dial(&f->fe, drive_cycle_speed_mps(&f->conf.cycle, ta) / (10.0 * 0.44704));
    }
    double hz[FIL_HALL_CHANNELS] = {o->motor_hall_hz, o->engine_hall_hz, o->generator_hall_hz};
    fil_hall_set_hz(&f->hall, hz);
    fil_pc_tick(&f->pc);
    if (!f->cfg->pty)
        fil_scenario_tick(&f->scen);
    return when + PLANT_STEP_CYCLES;
}

/* ---- set-up
 * -------------------------------------------------------------------------------------- */
static void program_eeprom(fil_t *f)
{
    uint8_t img[SETTINGS_IMAGE_BYTES];
    settings_encode(&f->cfg->settings, img, sizeof img);
    avr_eeprom_desc_t ee = {img, 0, sizeof img};
    avr_ioctl(f->vcu.avr, AVR_IOCTL_EEPROM_SET, &ee);
    if (f->cfg->cycle_image) { /* over the ELF's cycle, as hev monitor --load-cycle writes it */
        avr_eeprom_desc_t cy = {(uint8_t *)(uintptr_t)f->cfg->cycle_image,
                                (uint16_t)f->conf.cycle_at, (uint16_t)f->cfg->cycle_image_bytes};
        avr_ioctl(f->vcu.avr, AVR_IOCTL_EEPROM_SET, &cy);
    }
}

void fil_defaults(fil_config_t *c, const char *build_dir)
{
    static char vcu[512], spd[512];
    memset(c, 0, sizeof *c);
    snprintf(vcu, sizeof vcu, "%s/avr/vcu.elf", build_dir);
    snprintf(spd, sizeof spd, "%s/avr/speed.elf", build_dir);
    c->vcu_elf = vcu;
    c->speed_elf = spd;
    c->config = VCU_CONFIG_SERIES;
    c->mode = FIL_MODE_CYCLE;
    c->seconds = 120.0;
    c->rest_s = 1.5;
    c->soc0_frac = 0.6;
    settings_defaults(&c->settings);
    hev_car_defaults(&c->car);
    c->heartbeat_stop_s = c->io_stop_s = c->hang_at_s = c->restart_at_s = c->garbage_at_s = -1.0;
    c->speed_reset_at_s = -1.0;
    c->speed_off_s = 0.0;
    c->garbage_bytes = 2000;
    c->conformance = true;
    c->profile_min_cycles = -1;
}

static int setup(fil_t *f, fil_config_t *cfg_rw)
{
    const fil_config_t *c = f->cfg;
    settings_t *s = &cfg_rw->settings;
    settings_set(s, SET_CONFIG, (int32_t)c->config);
    settings_set(s, SET_MODE, c->mode == FIL_MODE_IO ? 2 : (int32_t)c->mode);
    settings_set(s, SET_SOC_INIT_PERMILLE,
                 c->vcu_soc0_ocv ? -1 : (int32_t)lround(c->soc0_frac * 1000.0));
    settings_set(s, SET_MOTOR_EPR, (int32_t)lround(2.0 * c->car.motor_hall_ppr)); /* both edges */
    settings_set(s, SET_ENGINE_EPR, (int32_t)lround(2.0 * c->car.engine_hall_ppr));
    settings_set(s, SET_GEN_EPR, (int32_t)lround(2.0 * c->car.gen_hall_ppr));
    if (c->mode == FIL_MODE_IO)
        settings_set(s, SET_TELEM_PERIOD_MS, 10);
    if (settings_validate(s) != CORE_OK) {
        snprintf(f->err, (size_t)f->err_len, "invalid settings");
        return -1;
    }
    fil_quiet_logs();
    if (fil_core_load(&f->vcu, "vcu", c->vcu_elf, f->err, f->err_len) != 0 ||
        fil_core_load(&f->spd, "speed", c->speed_elf, f->err, f->err_len) != 0)
        return -1;
    if (fil_conform_load(&f->conf, c->vcu_elf, s, c->cycle_image, c->cycle_image_bytes, f->err,
                         f->err_len) != 0)
        return -1;
    fil_pc_io_init(&f->pc, &f->conf.coef, s->value[SET_SOC_INIT_PERMILLE] * 1000);
    if (fil_profiler_init(&f->prof, c, f->sum, f->err, f->err_len) != 0 ||
        fil_profiler_paint(&f->prof, &f->vcu, &f->spd, c->vcu_elf, c->speed_elf, f->err,
                           f->err_len) != 0)
        return -1;
    program_eeprom(f);
    if (fil_twi_bridge_init(&f->bridge, f->vcu.avr, f->spd.avr, f->err, f->err_len) != 0)
        return -1;
    fil_sched_init(&f->sched, f->vcu.avr, f->spd.avr, &f->bridge);
    f->locks = hev_run_locks(c->config);
    f->car = hev_car_create(&c->car, &f->locks, c->soc0_frac, f->err, f->err_len);
    if (!f->car)
        return -1;
    /* VCU core: front end, PC side on its UART, test points of both cores */
    static const fil_pc_hooks_t hooks_proto = {NULL, pc_on_boot, pc_on_info, pc_on_telemetry,
                                               pc_on_io_step};
    fil_pc_hooks_t hooks = hooks_proto;
    hooks.ctx = f;
    avr_irq_t *tp_vcu, *tp_spd;
    if (fil_front_end_init(&f->fe, &f->vcu, f->err, f->err_len) != 0 ||
        fil_pc_init(&f->pc, c, f->sum, &f->sched, &f->vcu, &hooks, f->err, f->err_len) != 0 ||
        !(tp_vcu = fil_core_irq(&f->vcu, AVR_IOCTL_IOPORT_GETIRQ(BOARD_PIN_TEST_POINT_PORT),
                                IOPORT_IRQ_PIN0 + BOARD_PIN_TEST_POINT_BIT, f->err, f->err_len)) ||
        !(tp_spd = fil_core_irq(&f->spd, AVR_IOCTL_IOPORT_GETIRQ(BOARD_PIN_TEST_POINT_PORT),
                                IOPORT_IRQ_PIN0 + BOARD_PIN_TEST_POINT_BIT, f->err, f->err_len)))
        return -1;
    vcu_pins_after_reset(f);
    avr_irq_register_notify(tp_vcu, on_vcu_tp, f);
    avr_irq_register_notify(tp_spd, on_spd_tp, f);
    fil_scenario_init(&f->scen, c, f->sum, &f->sched, &f->pc, spd_reset, f);
    /* speed core: Hall inputs */
    if (fil_hall_init(&f->hall, &f->spd, f->err, f->err_len) != 0)
        return -1;
    fil_front_end_rest(&f->fe, hev_car_outputs(f->car));
    avr_cycle_timer_register(f->vcu.avr, PLANT_STEP_CYCLES, plant_step, f);
    return fil_pc_start(&f->pc, f->err, f->err_len);
}

/* ---- the run
 * ------------------------------------------------------------------------------------- */
static void finish(fil_t *f, double wall0)
{
    fil_summary_t *sum = f->sum;
    sum->wall_s = wall_now() - wall0;
    sum->sim_s = f->vcu.avr ? (double)f->vcu.avr->cycle / FIL_F_CPU_HZ : 0.0;
    sum->realtime_ratio = sum->wall_s > 0 ? sum->sim_s / sum->wall_s : 0.0;
    fil_pc_finish(&f->pc);
    sum->twi_transactions = f->bridge.transactions;
    sum->twi_stalls = f->bridge.stalls;
    sum->twi_timeouts = f->bridge.timeouts;
    sum->twi_nacks = f->bridge.nacks;
    if (f->vcu.avr)
        sum->vcu_cycles = (long long)f->vcu.avr->cycle;
    if (f->spd.avr)
        sum->speed_cycles = (long long)f->spd.avr->cycle;
    fil_profiler_finish(&f->prof, &f->vcu, &f->spd);
    if (f->car) {
        const hev_car_outputs_t *o = hev_car_outputs(f->car);
        hev_run_summary_t *r = &sum->run;
        hev_record_finish(r);
        r->fuel_g = o->fuel_g;
        r->battery_j = o->battery_energy_j;
        r->motor_j = o->motor_energy_j;
        r->generator_j = o->generator_energy_j;
        r->engine_j = o->engine_energy_j;
        r->dyno_j = o->dyno_energy_j;
        r->rolling_j = o->rolling_energy_j;
        r->starter_j = o->starter_energy_j;
        hev_car_stats(f->car, &r->solver_steps, &r->solver_rhs, &r->solver_reinits);
        r->wall_s = sum->wall_s;
        r->realtime_ratio = sum->realtime_ratio;
        hev_car_destroy(f->car);
    }
    fil_core_free(&f->vcu);
    fil_core_free(&f->spd);
    fil_conform_free(&f->conf);
}

int fil_run(const fil_config_t *cfg_in, hev_run_sample_fn on_sample, void *ctx, fil_summary_t *sum,
            char *err, size_t err_len)
{
    fil_config_t cfg = *cfg_in;
    fil_t *f = calloc(1, sizeof *f);
    if (!f) {
        snprintf(err, (size_t)err_len, "out of memory");
        return -1;
    }
    memset(sum, 0, sizeof *sum);
    sum->deadman_fault_s = sum->motor_zero_s = sum->watchdog_info_s = sum->speed_link_fault_s =
        -1.0;
    sum->soc_before_reset_ppm = sum->soc_after_reset_ppm = -1;
    f->cfg = &cfg;
    f->sum = sum;
    f->on_sample = on_sample;
    f->ctx = ctx;
    f->err = err;
    f->err_len = err_len;
    f->first_sample = true;
    f->pc.pty_master = f->pc.pty_slave = -1;
    int rc = setup(f, &cfg);
    if (rc == 0 && cfg.seconds <= 0)
        cfg.seconds = drive_cycle_duration_s(&f->conf.cycle);
    double wall0 = wall_now();
    avr_cycle_count_t end = (avr_cycle_count_t)((cfg.rest_s + cfg.seconds + 0.05) * FIL_F_CPU_HZ);
    while (rc == 0 && !f->fail && !(cfg.stop && *cfg.stop)) {
        avr_t *a = f->vcu.avr;
        avr_t *next = fil_sched_next(&f->sched);
        if (!next)
            continue; /* the unpowered speed board's time passed */
        if (a->cycle > f->plant_last + 4u * PLANT_STEP_CYCLES) {
            /* the VCU was reset (watchdog): simavr's reset cancels every cycle timer and forgets
             * the external pin levels and the extint mode */
            f->plant_last = a->cycle;
            avr_cycle_timer_register(a, PLANT_STEP_CYCLES, plant_step, f);
            fil_pc_after_reset(&f->pc);
            fil_profiler_vcu_reset(&f->prof);
            vcu_pins_after_reset(f);
        }
        fil_insn_t insn;
        fil_profiler_before(&f->prof, next == a ? 0 : 1, next, &insn);
        int st = avr_run(next);
        fil_profiler_after(&f->prof, next, &insn);
        if (st == cpu_Crashed || st == cpu_Done) {
            snprintf(err, (size_t)err_len, "%s core stopped (state %d) at %.3f s",
                     next == a ? "vcu" : "speed", st, (double)next->cycle / FIL_F_CPU_HZ);
            rc = -1;
        }
        if (f->sched.running_seen && fil_sched_run_s(&f->sched, 0.0) >= cfg.seconds)
            break;
        if (a->cycle >= end && !f->sched.running_seen) {
            snprintf(err, (size_t)err_len,
                     "the VCU never started running (faults 0x%04x, run state %u)",
                     sum->faults_seen, sum->last_run_state);
            rc = -1;
        }
        if (cfg.pty &&
            ((a->cycle & 0x3FFFu) < 8u)) { /* pace to real time for a human at the other end */
            double ahead = fil_sched_s(&f->sched) - (wall_now() - wall0);
            if (ahead > 0.002)
                usleep((useconds_t)(ahead * 1e6));
        }
    }
    if (f->fail == 2)
        rc = -1;
    finish(f, wall0);
    free(f);
    return rc;
}

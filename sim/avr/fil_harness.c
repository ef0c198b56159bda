/* Firmware-in-the-loop run (see fil_harness.h): scheduler, plant coupling, serial PC side, replay. */
#include "sim/avr/fil_harness.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pty.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <avr_adc.h>
#include <avr_eeprom.h>
#include <avr_ioport.h>
#include <avr_uart.h>
#include <sim_cycle_timers.h>

#include "sim/avr/fil_core.h"
#include "sim/avr/fil_twi_bridge.h"
#include "common/link/frame.h"
#include "common/link/msg_serial.h"
#include "common/link/msg_trace.h"
#include "common/hev/settings_vcu.h"

/* ATmega328P data-space addresses of the registers the plant reads (datasheet register summary) */
#define REG_PORTB 0x25u
#define REG_PORTD 0x2Bu
#define REG_OCR1AL 0x88u
#define REG_OCR1BL 0x8Au
#define REG_OCR2A 0xB3u
#define RAM_END 0x8FFu

#define PLANT_STEP_CYCLES 16000u  /* 1 ms */
#define UART_BYTE_CYCLES 1500u    /* simavr 1.6 models 11 bits per byte at 115200: 1496 cycles */
#define PC_QUEUE 8192u
#define HEARTBEAT_MS 100u
#define FIL_PROF_WIN 20000u      /* instructions kept per step window (HEVLAB_FIL_PROFILE_MIN) */
#define STACK_PAINT 0xA5u

/* Analog front ends of boards/uno/board.h (the same numbers as the firmware) */
#define PACK_DIVIDER 2.0
#define CURRENT_ZERO_MV 2500.0
#define CURRENT_MV_PER_MA 0.066

typedef struct {
    avr_t *avr;     /* the speed core */
    avr_irq_t *pin; /* the Hall input pin IRQ on the speed core */
    char port;      /* 'B' or 'D' */
    uint8_t bit;
    uint8_t *ext;   /* the port's external level byte (shared by the channels of one port) */
    uint8_t ext_mask;
    double hz;      /* pulse frequency now */
    double phase;   /* progress to the next edge, 0..1 (half periods) */
    avr_cycle_count_t last; /* speed-core cycle of the last update */
    bool level;
} hall_ch_t;

typedef struct {
    const fil_config_t *cfg;
    fil_summary_t *sum;
    hev_run_sample_fn on_sample;
    void *ctx;
    fil_core_t vcu, spd;
    fil_twi_bridge_t bridge;
    hev_car_t *car;
    hev_car_locks_t locks;
    hall_ch_t hall[3];
    avr_irq_t *adc[3], *uart_in, *jumper[3];
    /* PC side */
    frame_decoder_t dec;
    int have_seq;
    uint8_t last_seq;
    uint8_t out_q[PC_QUEUE];
    uint32_t oq_head, oq_tail;
    uint8_t pc_seq;
    double next_hb_s;
    bool started, start_sent, stopped_sent, hang_sent, restart_sent, garbage_done, speed_reset_done;
    bool restart_seen;
    bool spd_off;     /* the speed board is without power until spd_on_at_s (s after START) */
    double spd_on_at_s;
    double start_s;   /* sim time START was sent */
    double run0_s;    /* sim time of the first running step */
    bool running_seen;
    uint32_t rng;
    int pty_master, pty_slave;
    double wall0;
    /* test points */
    avr_cycle_count_t tp_rise_vcu, tp_rise_spd;
    double cyc_sum;
    uint32_t tp_isr_cycles;     /* interrupt cycles inside the current step window */
    uint32_t pending_isr_cycles;
    /* trace/replay */
    uint32_t trace_addr;
    uint32_t last_step;
    vcu_coef_t host_coef; /* settings_to_vcu_coef(): what the firmware runs on */
    vcu_state_t host_vcu;
    bool host_init;
    drive_cycle_t cycle;
    vcu_ref_table_t ref_table;
    uint8_t *cycle_packed;
    /* I/O mode: the host strategy */
    vcu_state_t io_vcu;
    vcu_outputs_t io_out;
    msg_telemetry_t last_tm;
    bool have_tm;
    int prev_engine_state;
    bool first_sample;
    uint32_t heap_start_vcu, heap_start_spd;
    bool vcu_reset_seen;
    bool tp_high;
    avr_cycle_count_t plant_last; /* VCU cycle of the last plant step (simavr's reset cancels timers) */
    uint32_t pending_cycles;      /* the last control step's test-point time */
    bool uart_xoff; /* simavr's 64-byte RX FIFO is full: hold the PC's bytes (flow control) */
    FILE *steps_out;   /* HEVLAB_FIL_STEPS=FILE: one line per control step (timing) */
    uint32_t *pc_hist; /* HEVLAB_FIL_PROFILE=FILE: cycles per flash address inside the control step */
    uint32_t prof_min_cycles; /* HEVLAB_FIL_PROFILE_MIN=N: only the steps of N cycles or more */
    uint32_t (*prof_win)[2];  /* with it: the current window's (address, cycles), committed at its end */
    uint32_t prof_win_n, prof_steps;
    bool isr_timing;   /* HEVLAB_FIL_ISR=1: worst-case cycles per interrupt vector, both cores */
    int isr_vec[2];    /* per core: the vector being serviced, -1 = none */
    avr_cycle_count_t isr_t0[2];
    uint32_t isr_max[2][26];
    uint8_t hall_ext_b, hall_ext_d; /* external levels of the speed core's Hall pins */
    char *err;
    int err_len;
    int fail;
} fil_t;

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double sim_s(const fil_t *f)
{
    return (double)f->vcu.avr->cycle / FIL_F_CPU_HZ;
}

/* ---- the drive cycle as the firmware has it (read back from the ELF) ------------------------ */
#define FIL_MPS_PER_DECIMPH 0.044704f /* as firmware/vcu/cycle_pgm.c */

static uint16_t read_packed_raw(const void *ctx, uint32_t index)
{
    const uint8_t *g = (const uint8_t *)ctx + (index / 4u) * 5u;
    unsigned k = index % 4u;
    return (uint16_t)(((uint16_t)g[k + 1] << 8 | g[k]) >> (2u * k)) & 0x3FFu;
}

static float read_packed(const void *ctx, uint32_t index)
{
    return (float)read_packed_raw(ctx, index) * FIL_MPS_PER_DECIMPH;
}

static int load_cycle(fil_t *f)
{
    uint32_t addr, size, n_addr;
    uint8_t nb[2];
    if (fil_elf_symbol(f->cfg->vcu_elf, "fw_udds_packed", &addr, &size) != 0 ||
        fil_elf_symbol(f->cfg->vcu_elf, "fw_udds_samples", &n_addr, NULL) != 0 ||
        fil_elf_read_flash(f->cfg->vcu_elf, n_addr, nb, 2) != 0) {
        snprintf(f->err, (size_t)f->err_len, "vcu.elf: no fw_udds_packed/fw_udds_samples");
        return -1;
    }
    f->cycle_packed = calloc(1, size + 2);
    if (!f->cycle_packed || fil_elf_read_flash(f->cfg->vcu_elf, addr, f->cycle_packed, size) != 0) {
        snprintf(f->err, (size_t)f->err_len, "vcu.elf: cannot read the cycle table");
        return -1;
    }
    uint16_t n = (uint16_t)(nb[0] | nb[1] << 8);
    if (drive_cycle_init_reader(&f->cycle, read_packed, f->cycle_packed, n, 1.0f) != CORE_OK ||
        drive_cycle_scale_to_max(&f->cycle, 10.0f * 0.44704f) != CORE_OK) {
        snprintf(f->err, (size_t)f->err_len, "vcu.elf: bad cycle table");
        return -1;
    }
    /* the integer table the firmware's step reads, derived by the same integer operations */
    if (vcu_ref_table_init(&f->ref_table, read_packed_raw, f->cycle_packed, n, VCU_SCALED_UDDS_MAX_MMPS) != CORE_OK) {
        snprintf(f->err, (size_t)f->err_len, "vcu.elf: bad cycle table");
        return -1;
    }
    return 0;
}

/* ---- PC -> VCU bytes ------------------------------------------------------------------------- */
static void pc_queue(fil_t *f, const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint32_t next = (f->oq_head + 1u) % PC_QUEUE;
        if (next == f->oq_tail)
            return;
        f->out_q[f->oq_head] = b[i];
        f->oq_head = next;
    }
}

static void pc_send(fil_t *f, uint8_t id, const uint8_t *payload, uint8_t len)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, f->pc_seq++, payload, len);
    pc_queue(f, buf, n);
}

static uint32_t rng_next(fil_t *f)
{
    f->rng ^= f->rng << 13;
    f->rng ^= f->rng >> 17;
    f->rng ^= f->rng << 5;
    return f->rng;
}

/* Hostile input: noise, false syncs with long lengths, frames with a bad CRC, unknown versions. */
static void pc_garbage(fil_t *f)
{
    uint32_t n = f->cfg->garbage_bytes;
    uint8_t b[64];
    while (n > 0) {
        uint32_t kind = rng_next(f) % 4u;
        size_t len = 0;
        if (kind == 0) {
            len = 1 + rng_next(f) % 32u;
            for (size_t i = 0; i < len; i++)
                b[i] = (uint8_t)rng_next(f);
        } else if (kind == 1) {
            b[0] = FRAME_SYNC0, b[1] = FRAME_SYNC1, b[2] = (uint8_t)(49 + rng_next(f) % 200u);
            len = 3;
        } else {
            uint8_t pl[8] = {0};
            len = frame_encode(b, sizeof b, kind == 2 ? MSG_START : (uint8_t)(0x40u | MSG_STOP),
                               (uint8_t)rng_next(f), pl, kind == 2 ? 0 : 8);
            if (kind == 2)
                b[len - 1] ^= 0x5A; /* bad CRC on a START: must never start the car */
        }
        if (len > n)
            len = n;
        pc_queue(f, b, len);
        n -= (uint32_t)len;
        f->sum->garbage_sent += (uint32_t)len;
    }
}

static avr_cycle_count_t uart_feed(avr_t *avr, avr_cycle_count_t when, void *param)
{
    fil_t *f = param;
    (void)avr;
    if (f->oq_tail != f->oq_head && !f->uart_xoff) {
        avr_raise_irq(f->uart_in, f->out_q[f->oq_tail]);
        f->oq_tail = (f->oq_tail + 1u) % PC_QUEUE;
    }
    return when + UART_BYTE_CYCLES;
}

/* ---- VCU -> PC bytes --------------------------------------------------------------------------- */
static void io_strategy(fil_t *f, const msg_telemetry_t *t);
static void vcu_pins_after_reset(fil_t *f);
static void spd_after_reset(fil_t *f);

static void on_frame(fil_t *f, const frame_t *fr)
{
    fil_summary_t *s = f->sum;
    s->frames++;
    if (fr->id == MSG_INFO) {
        msg_info_t info;
        if (msg_unpack_info(fr->payload, fr->len, &info)) {
            s->infos++;
            if (s->infos > 1 && fr->seq == 0) { /* the boot INFO is the first frame after a reset */
                s->vcu_resets++;
                vcu_pins_after_reset(f); /* simavr's reset forgot the external pin levels */
            }
            if (info.reset_cause & 0x08u) {
                s->watchdog_resets++;
                s->soc_before_reset_ppm = s->telemetry ? (int32_t)f->last_tm.soc_ppm : -1;
                s->watchdog_info_s = f->running_seen ? sim_s(f) - f->run0_s : -1.0;
                f->vcu_reset_seen = true;
            }
        }
        f->have_seq = 1; /* a boot restarts the sequence */
        f->last_seq = fr->seq;
        return;
    }
    if (f->have_seq && (uint8_t)(f->last_seq + 1u) != fr->seq)
        s->seq_gaps++;
    f->have_seq = 1;
    f->last_seq = fr->seq;
    if (fr->id == MSG_ACK) {
        msg_ack_t a;
        s->acks++;
        if (!msg_unpack_ack(fr->payload, fr->len, &a) || a.status != MSG_ACK_OK)
            s->acks_error++;
    } else if (fr->id == MSG_TELEMETRY) {
        msg_telemetry_t t;
        if (!msg_unpack_telemetry(fr->payload, fr->len, &t))
            return;
        s->telemetry++;
        s->vcu_bad_frames = t.rx_bad_frames;
        s->vcu_i2c_errors = t.i2c_errors;
        s->faults_seen |= t.fault_flags;
        s->last_run_state = t.run_state;
        if (f->vcu_reset_seen) { /* the first telemetry after a watchdog reset */
            s->run_state_after_reset = t.run_state;
            s->soc_after_reset_ppm = (int32_t)t.soc_ppm;
            f->vcu_reset_seen = false;
        }
        double ta = f->running_seen ? sim_s(f) - f->run0_s : 0.0;
        if ((t.fault_flags & MSG_FAULT_DEADMAN) && s->deadman_fault_s < 0)
            s->deadman_fault_s = ta;
        if ((t.fault_flags & MSG_FAULT_SPEED_LINK) && s->speed_link_fault_s < 0)
            s->speed_link_fault_s = ta;
        if (f->restart_sent && !f->restart_seen) {
            s->i2c_errors_at_restart = t.i2c_errors;
            f->restart_seen = true;
        }
        double scen = f->cfg->heartbeat_stop_s >= 0   ? f->cfg->heartbeat_stop_s
                      : f->cfg->speed_reset_at_s >= 0 ? f->cfg->speed_reset_at_s
                                                      : f->cfg->io_stop_s;
        if (scen >= 0 && ta > scen && t.motor_speed_cmd_rpm == 0 && s->motor_zero_s < 0)
            s->motor_zero_s = ta;
        f->last_tm = t;
        f->have_tm = true;
        if (f->cfg->mode == FIL_MODE_IO)
            io_strategy(f, &t);
    }
}

static void on_uart_xoff(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    ((fil_t *)param)->uart_xoff = true;
}

static void on_uart_xon(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    ((fil_t *)param)->uart_xoff = false;
}

static void on_uart_out(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    fil_t *f = param;
    uint8_t b = (uint8_t)value;
    if (f->pty_master >= 0) {
        ssize_t w = write(f->pty_master, &b, 1);
        (void)w;
    }
    frame_decoder_push(&f->dec, b);
    frame_t fr;
    while (frame_decoder_poll(&f->dec, &fr))
        on_frame(f, &fr);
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
    if (!f->running_seen) {
        f->running_seen = true;
        f->run0_s = sim_s(f);
    }
    const hev_car_outputs_t *o = hev_car_outputs(f->car);
    hev_run_sample_t x;
    hev_record_fill(&x, sim_s(f) - f->run0_s, vo, o);
    if (f->cfg->mode == FIL_MODE_CYCLE) /* the step's instant: its sample is read 10 ms after it */
        x.cycle_mps = drive_cycle_speed_mps(&f->cycle, (float)(x.t_s - 0.01 > 0.0 ? x.t_s - 0.01 : 0.0));
    summary_add(f, &x, 0.01);
    if (f->on_sample && f->on_sample(f->ctx, &x) != 0)
        f->fail = 1;
}

/* Replays one AVR step on the host and compares (cross-target conformance). */
static void conform(fil_t *f, uint32_t step, uint32_t dt_us, const vcu_inputs_t *in, const vcu_outputs_t *avr_out)
{
    fil_summary_t *s = f->sum;
    if (step == 1 || !f->host_init) {
        settings_to_vcu_coef(&f->cfg->settings, &f->host_coef);
        f->host_coef.cycle = &f->cycle;
        f->host_coef.ref_table = &f->ref_table;
        /* SOC_0 from the rested voltage: the firmware takes its first tick's measurement too */
        vcu_init(&f->host_vcu, &f->host_coef, f->cfg->settings.value[SET_SOC_INIT_PERMILLE] * 1000,
                 in->pack_voltage_mv);
        f->host_init = true;
        if (step != 1)
            s->conf_gaps++;
    }
    vcu_outputs_t h;
    memset(&h, 0, sizeof h);
    vcu_step(&f->host_vcu, &f->host_coef, in, dt_us, &h);
    s->conf_steps++;
    bool discrete = h.motor_enable == avr_out->motor_enable && h.engine_ignition == avr_out->engine_ignition &&
                    h.starter_on == avr_out->starter_on && h.engine_state == avr_out->engine_state &&
                    h.strategy_phase == avr_out->strategy_phase && h.flags == avr_out->flags &&
                    h.soc_ppm == avr_out->soc_ppm;
    bool exact = discrete && h.motor_speed_cmd_rpm == avr_out->motor_speed_cmd_rpm &&
                 h.throttle_permille == avr_out->throttle_permille &&
                 h.generator_duty_permille == avr_out->generator_duty_permille &&
                 h.generator_current_cmd_ma == avr_out->generator_current_cmd_ma &&
                 h.ref_speed_mmps == avr_out->ref_speed_mmps;
    if (!discrete)
        s->conf_discrete_mismatch++;
    if (exact)
        s->conf_bitexact++;
    s->conf_max_motor_rpm = fmax(s->conf_max_motor_rpm, fabs((double)h.motor_speed_cmd_rpm - avr_out->motor_speed_cmd_rpm));
    s->conf_max_throttle = fmax(s->conf_max_throttle, fabs(((double)h.throttle_permille - avr_out->throttle_permille) * 1e-3));
    s->conf_max_duty = fmax(s->conf_max_duty, fabs(((double)h.generator_duty_permille - avr_out->generator_duty_permille) * 1e-3));
    s->conf_max_ref_mps = fmax(s->conf_max_ref_mps, fabs(((double)h.ref_speed_mmps - avr_out->ref_speed_mmps) * 1e-3));
    int32_t ds = h.soc_ppm - avr_out->soc_ppm;
    if (ds < 0)
        ds = -ds;
    if (ds > s->conf_max_soc_ppm)
        s->conf_max_soc_ppm = ds;
}

/* The VCU's test point rises at the start of a step: the record of the previous step is complete. */
static void on_vcu_tp(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    fil_t *f = param;
    avr_t *avr = f->vcu.avr;
    fil_summary_t *s = f->sum;
    f->tp_high = value != 0;
    if (value) {
        f->tp_rise_vcu = avr->cycle;
        f->tp_isr_cycles = 0;
        if (f->trace_addr) {
            uint32_t step, dt_us;
            vcu_inputs_t in;
            vcu_outputs_t out;
            msg_trace_unpack(avr->data + f->trace_addr, &step, &dt_us, &in, &out);
            if (step != 0 && step != f->last_step && in.run && f->pending_cycles) {
                uint32_t isr = f->pending_isr_cycles;
                uint32_t cyc = f->pending_cycles - isr;
                if (isr > s->step_isr_cycles_max)
                    s->step_isr_cycles_max = isr;
                if (f->pending_cycles > s->step_window_cycles_max)
                    s->step_window_cycles_max = f->pending_cycles;
                s->steps++;
                if (f->steps_out) /* HEVLAB_FIL_STEPS=file: step, cycles, interrupt cycles, phase */
                    fprintf(f->steps_out, "%lu %lu %lu %u %u\n", (unsigned long)step, (unsigned long)cyc,
                            (unsigned long)isr, out.engine_state, out.strategy_phase);
                f->cyc_sum += cyc;
                if (cyc > s->step_cycles_max)
                    s->step_cycles_max = cyc;
                if (s->step_cycles_min == 0 || cyc < s->step_cycles_min)
                    s->step_cycles_min = cyc;
            }
            f->pending_cycles = 0;
            if (step != 0 && step != f->last_step) {
                if (f->cfg->conformance && f->cfg->mode != FIL_MODE_IO)
                    conform(f, step, dt_us, &in, &out);
                f->last_step = step;
                if (f->cfg->mode != FIL_MODE_IO)
                    emit_sample(f, &out, in.run);
            }
        }
    } else if (f->tp_rise_vcu) {
        f->pending_cycles = (uint32_t)(avr->cycle - f->tp_rise_vcu); /* counted with its record */
        f->pending_isr_cycles = f->tp_isr_cycles < f->pending_cycles ? f->tp_isr_cycles : f->pending_cycles;
        if (f->prof_win) {
            bool keep = f->pending_cycles - f->pending_isr_cycles >= f->prof_min_cycles;
            for (uint32_t i = 0; keep && i < f->prof_win_n; i++)
                f->pc_hist[f->prof_win[i][0]] += f->prof_win[i][1];
            f->prof_steps += keep ? 1u : 0u;
            f->prof_win_n = 0;
        }
    }
}

static void on_spd_tp(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    fil_t *f = param;
    if (value)
        f->tp_rise_spd = f->spd.avr->cycle;
    else if (f->tp_rise_spd) {
        uint32_t c = (uint32_t)(f->spd.avr->cycle - f->tp_rise_spd);
        if (c > f->sum->speed_cycles_max)
            f->sum->speed_cycles_max = c;
    }
}

/* ---- I/O mode: the strategy runs here, on telemetry, and sends set-points ------------------- */
static void io_strategy(fil_t *f, const msg_telemetry_t *t)
{
    vcu_inputs_t in;
    memset(&in, 0, sizeof in);
    in.motor_speed_rpm = t->motor_rpm;
    in.engine_speed_rpm = t->engine_rpm;
    in.generator_speed_rpm = t->generator_rpm;
    in.pack_voltage_mv = t->pack_mv;
    in.pack_current_ma = t->pack_current_ma;
    in.run = t->run_state == MSG_RUN_RUNNING;
    vcu_step(&f->io_vcu, &f->host_coef, &in, 10000u, &f->io_out);
    emit_sample(f, &f->io_out, in.run);
    if (!in.run || (f->cfg->io_stop_s >= 0 && f->running_seen && sim_s(f) - f->run0_s > f->cfg->io_stop_s))
        return;
    msg_io_setpoint_t sp;
    uint16_t rpm = f->io_out.motor_speed_cmd_rpm;
    sp.motor_speed_cmd_rpm = rpm > 18000u ? 18000u : rpm;
    sp.throttle_permille = f->io_out.throttle_permille;
    sp.gen_duty_permille = f->io_out.generator_duty_permille;
    sp.flags = (uint8_t)((f->io_out.starter_on ? MSG_IO_STARTER : 0) | (f->io_out.engine_ignition ? MSG_IO_RUN : 0) |
                         (f->io_out.motor_enable ? MSG_IO_DRIVE : 0));
    uint8_t p[MSG_IO_SETPOINT_LEN];
    pc_send(f, MSG_IO_SETPOINT, p, msg_pack_io_setpoint(p, &sp));
}

/* The pin's external level (the port's declared external bits) and its IRQ at h->level. */
static void hall_drive(hall_ch_t *h)
{
    avr_ioport_external_t x;
    x.name = (unsigned)h->port & 0x7Fu;
    x.mask = h->ext_mask;
    x.value = *h->ext;
    avr_ioctl(h->avr, AVR_IOCTL_IOPORT_SET_EXTERNAL(h->port), &x);
    avr_raise_irq(h->pin, h->level ? 1 : 0);
}

/* ---- plant: every 1 ms of VCU time -------------------------------------------------------------- */
/* Hall pulse generator on the speed core: the phase advances with the plant's pulse frequency;
 * the timer lands exactly on each edge when the edge is within 1 ms, else it re-checks at 1 ms
 * (so a speed change is followed within 1 ms, and a start from rest is not missed). */
static avr_cycle_count_t hall_toggle(avr_t *avr, avr_cycle_count_t when, void *param)
{
    hall_ch_t *h = param;
    (void)avr;
    h->phase += 2.0 * h->hz * (double)(when - h->last) / FIL_F_CPU_HZ;
    h->last = when;
    if (h->phase < 1.0 - 1e-9) {
        double wait_s = h->hz > 1e-6 ? (1.0 - h->phase) / (2.0 * h->hz) : 1.0;
        if (wait_s > 1e-3)
            wait_s = 1e-3;
        avr_cycle_count_t w = (avr_cycle_count_t)llround(wait_s * FIL_F_CPU_HZ);
        return when + (w > 0 ? w : 1);
    }
    h->phase -= 1.0;
    if (h->phase > 1.0)
        h->phase = 0.0; /* more than one edge per update cannot happen below 8 kHz */
    h->level = !h->level;
    /* simavr 1.6 drives an input pin to its PORT bit (the pull-up) on every PORT write unless an
     * external level is declared: the speed board's test-point writes to PORTB made false Hall
     * edges at every tick. So the Hall level is declared external, then raised. */
    if (h->level)
        *h->ext |= (uint8_t)(1u << h->bit);
    else
        *h->ext &= (uint8_t)~(1u << h->bit);
    hall_drive(h);
    double wait_s = h->hz > 1e-6 ? (1.0 - h->phase) / (2.0 * h->hz) : 1.0;
    if (wait_s > 1e-3)
        wait_s = 1e-3;
    avr_cycle_count_t w = (avr_cycle_count_t)llround(wait_s * FIL_F_CPU_HZ);
    return when + (w > 0 ? w : 1);
}

/* Drives the pin at its level (through the opposite one: simavr filters an unchanged IRQ value)
 * and starts the edge timer (at set-up and after a reset of the speed core, which cancels it). */
static void hall_arm(hall_ch_t *h)
{
    avr_raise_irq(h->pin, !h->level);
    hall_drive(h);
    h->last = h->avr->cycle;
    avr_cycle_timer_register(h->avr, PLANT_STEP_CYCLES, hall_toggle, h);
}

static void pc_tick(fil_t *f)
{
    const fil_config_t *c = f->cfg;
    double t = sim_s(f);
    double ta = f->running_seen ? t - f->run0_s : -1.0;
    if (c->pty)
        return; /* the program on the pseudo-terminal is the PC */
    if (!f->stopped_sent && t >= 0.3) {
        pc_send(f, MSG_STOP, NULL, 0); /* acknowledges boot faults (settings defaults, watchdog) */
        pc_send(f, MSG_HELLO, NULL, 0);
        f->stopped_sent = true;
    }
    if (!f->start_sent && t >= c->rest_s) {
        pc_send(f, MSG_START, NULL, 0);
        f->start_sent = true;
        f->start_s = t;
    }
    bool hb_on = c->heartbeat_stop_s < 0 || ta < c->heartbeat_stop_s;
    if (hb_on && t >= f->next_hb_s) {
        pc_send(f, MSG_HEARTBEAT, NULL, 0);
        f->next_hb_s = t + HEARTBEAT_MS * 1e-3;
    }
    if (c->hang_at_s >= 0 && !f->hang_sent && ta >= c->hang_at_s) {
        uint8_t key = 0xA5;
        pc_send(f, MSG_TEST_HANG, &key, 1);
        f->hang_sent = true;
    }
    if (c->restart_at_s >= 0 && !f->restart_sent && ta >= c->restart_at_s) {
        pc_send(f, MSG_STOP, NULL, 0);
        pc_send(f, MSG_START, NULL, 0);
        f->restart_sent = true;
    }
    if (c->speed_reset_at_s >= 0 && !f->speed_reset_done && ta >= c->speed_reset_at_s) {
        f->spd_off = c->speed_off_s > 0;
        f->spd_on_at_s = ta + c->speed_off_s;
        f->sum->speed_resets++;
        f->speed_reset_done = true;
    }
    if (f->speed_reset_done && f->spd_on_at_s >= 0 && ta >= f->spd_on_at_s) {
        avr_reset(f->spd.avr); /* power back, or the reset line released: the firmware boots */
        spd_after_reset(f);
        f->spd_off = false;
        f->spd_on_at_s = -1.0;
    }
    if (c->garbage_at_s >= 0 && !f->garbage_done && ta >= c->garbage_at_s) {
        pc_garbage(f);
        f->garbage_done = true;
    }
}

static void pty_poll(fil_t *f)
{
    uint8_t buf[256];
    ssize_t n = read(f->pty_master, buf, sizeof buf);
    if (n > 0)
        pc_queue(f, buf, (size_t)n);
}

static avr_cycle_count_t plant_step(avr_t *avr, avr_cycle_count_t when, void *param)
{
    fil_t *f = param;
    const uint8_t *d = avr->data;
    f->plant_last = avr->cycle;
    hev_car_inputs_t u;
    memset(&u, 0, sizeof u);
    uint16_t ocr1a = (uint16_t)(d[REG_OCR1AL] | d[REG_OCR1AL + 1] << 8);
    uint16_t ocr1b = (uint16_t)(d[REG_OCR1BL] | d[REG_OCR1BL + 1] << 8);
    double motor_us = ocr1b / 2.0, throttle_us = ocr1a / 2.0;
    u.motor_speed_cmd_rpm = fmax(0.0, (motor_us - 1000.0) * 18.0);
    u.throttle_frac = fmin(1.0, fmax(0.0, (throttle_us - 1000.0) / 1000.0));
    u.generator_duty = d[REG_OCR2A] / 255.0; /* phase-correct: duty = OCR/255 */
    u.starter = (d[REG_PORTD] >> 4) & 1u;
    u.ignition = d[REG_PORTB] & 1u;
    u.drive_enable = (d[REG_PORTD] >> 2) & 1u;
    u.locks = f->locks;
    if (hev_car_advance(f->car, &u, 1e-3, f->err, f->err_len) != 0) {
        f->fail = 2;
        return 0;
    }
    const hev_car_outputs_t *o = hev_car_outputs(f->car);
    avr_raise_irq(f->adc[0], (uint32_t)lround(fmax(0.0, o->pack_voltage_sensor_mv / PACK_DIVIDER)));
    double cur_mv = CURRENT_ZERO_MV + o->current_sensor_ma * CURRENT_MV_PER_MA;
    avr_raise_irq(f->adc[1], (uint32_t)lround(fmin(5000.0, fmax(0.0, cur_mv))));
    if (f->cfg->mode == FIL_MODE_DRIVER) {
        double ta = f->running_seen ? sim_s(f) - f->run0_s : 0.0;
        double frac = drive_cycle_speed_mps(&f->cycle, (float)ta) / (10.0 * 0.44704);
        avr_raise_irq(f->adc[2], (uint32_t)lround(fmin(1.0, fmax(0.0, frac)) * 5000.0));
    }
    double hz[3] = {o->motor_hall_hz, o->engine_hall_hz, o->generator_hall_hz};
    for (int i = 0; i < 3; i++)
        f->hall[i].hz = hz[i];
    if (f->pty_master >= 0)
        pty_poll(f);
    pc_tick(f);
    return when + PLANT_STEP_CYCLES;
}

/* ---- set-up -------------------------------------------------------------------------------------- */
static int irq_or_fail(fil_t *f, avr_irq_t **out, fil_core_t *c, uint32_t ctl, int index)
{
    *out = fil_core_irq(c, ctl, index, f->err, f->err_len);
    return *out ? 0 : -1;
}

/* What simavr's reset of the VCU core forgets: external pin levels and the extint polling mode. */
static void vcu_pins_after_reset(fil_t *f)
{
    /* gear-lock jumpers: a fitted jumper pulls its pin to ground. simavr 1.6 copies PORT (the
     * pull-up) into PIN on every PORTD write, so a raised IRQ level does not last; the external
     * pin state (SET_EXTERNAL) is what its pull-up logic honours. */
    avr_ioport_external_t ext;
    ext.name = 'D';
    ext.mask = (1u << 5) | (1u << 6) | (1u << 7);
    ext.value = (uint8_t)((f->locks.ring_coupled ? 0 : 1u << 5) | (f->locks.ring_locked ? 0 : 1u << 6) |
                          (f->locks.sun_locked ? 0 : 1u << 7));
    avr_ioctl(f->vcu.avr, AVR_IOCTL_IOPORT_SET_EXTERNAL('D'), &ext);
    for (int i = 0; i < 3; i++) { /* through the opposite level: an unchanged IRQ value is filtered */
        uint32_t v = (ext.value >> (5 + i)) & 1u;
        avr_raise_irq(f->jumper[i], !v);
        avr_raise_irq(f->jumper[i], v);
    }
    fil_core_after_reset(&f->vcu);
}

/* What simavr's reset of the speed core forgets: the extint polling mode, the Hall pins' external
 * levels, the Hall edge timers and the bridge's delivery timer (a reset cancels the core's cycle
 * timers); a TWI transfer in flight is lost. */
static void spd_after_reset(fil_t *f)
{
    fil_core_after_reset(&f->spd);
    fil_twi_bridge_slave_reset(&f->bridge);
    for (int i = 0; i < 3; i++)
        hall_arm(&f->hall[i]);
}

static void paint_stack(fil_core_t *c, uint32_t from)
{
    for (uint32_t a = from; a < RAM_END - 8u; a++)
        c->avr->data[a] = STACK_PAINT;
}

static uint32_t stack_peak(const fil_core_t *c, uint32_t from)
{
    uint32_t a = from;
    while (a <= RAM_END && c->avr->data[a] == STACK_PAINT)
        a++;
    return RAM_END + 1u - a;
}

static void program_eeprom(fil_t *f)
{
    uint8_t img[SETTINGS_IMAGE_BYTES];
    settings_encode(&f->cfg->settings, img, sizeof img);
    avr_eeprom_desc_t ee = {img, 0, sizeof img};
    avr_ioctl(f->vcu.avr, AVR_IOCTL_EEPROM_SET, &ee);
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
}

static int setup(fil_t *f, fil_config_t *cfg_rw)
{
    const fil_config_t *c = f->cfg;
    settings_t *s = &cfg_rw->settings;
    settings_set(s, SET_CONFIG, (int32_t)c->config);
    settings_set(s, SET_MODE, c->mode == FIL_MODE_IO ? 2 : (int32_t)c->mode);
    settings_set(s, SET_SOC_INIT_PERMILLE, c->vcu_soc0_ocv ? -1 : (int32_t)lround(c->soc0_frac * 1000.0));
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
    if (load_cycle(f) != 0)
        return -1;
    if (settings_to_vcu_coef(s, &f->host_coef) != CORE_OK) {
        snprintf(f->err, (size_t)f->err_len, "settings do not give valid VCU parameters");
        return -1;
    }
    f->host_coef.cycle = &f->cycle;
    f->host_coef.ref_table = &f->ref_table;
    vcu_init(&f->io_vcu, &f->host_coef, s->value[SET_SOC_INIT_PERMILLE] * 1000, 7200);
    uint32_t size;
    if (fil_elf_symbol(c->vcu_elf, "fw_trace", &f->trace_addr, &size) != 0 || size != MSG_TRACE_BYTES) {
        snprintf(f->err, (size_t)f->err_len, "vcu.elf: no fw_trace[%u]", MSG_TRACE_BYTES);
        return -1;
    }
    if (fil_elf_symbol(c->vcu_elf, "_end", &f->heap_start_vcu, NULL) != 0 ||
        fil_elf_symbol(c->speed_elf, "_end", &f->heap_start_spd, NULL) != 0) {
        snprintf(f->err, (size_t)f->err_len, "no _end symbol in the ELF files");
        return -1;
    }
    f->sum->vcu_static_ram = f->heap_start_vcu - 0x100u;
    f->sum->speed_static_ram = f->heap_start_spd - 0x100u;
    paint_stack(&f->vcu, f->heap_start_vcu);
    paint_stack(&f->spd, f->heap_start_spd);
    program_eeprom(f);
    if (fil_twi_bridge_init(&f->bridge, f->vcu.avr, f->spd.avr, f->err, f->err_len) != 0)
        return -1;
    f->locks = hev_run_locks(c->config);
    f->car = hev_car_create(&c->car, &f->locks, c->soc0_frac, f->err, f->err_len);
    if (!f->car)
        return -1;
    /* VCU core parts */
    for (int i = 0; i < 3; i++)
        if (irq_or_fail(f, &f->adc[i], &f->vcu, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + i) != 0)
            return -1;
    avr_irq_t *uart_out, *tp_vcu, *tp_spd, **jumper = f->jumper;
    if (irq_or_fail(f, &f->uart_in, &f->vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT) != 0 ||
        irq_or_fail(f, &uart_out, &f->vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT) != 0 ||
        irq_or_fail(f, &tp_vcu, &f->vcu, AVR_IOCTL_IOPORT_GETIRQ('B'), IOPORT_IRQ_PIN4) != 0 ||
        irq_or_fail(f, &tp_spd, &f->spd, AVR_IOCTL_IOPORT_GETIRQ('B'), IOPORT_IRQ_PIN4) != 0)
        return -1;
    for (int i = 0; i < 3; i++)
        if (irq_or_fail(f, &jumper[i], &f->vcu, AVR_IOCTL_IOPORT_GETIRQ('D'), IOPORT_IRQ_PIN5 + i) != 0)
            return -1;
    vcu_pins_after_reset(f);
    avr_irq_t *xon, *xoff;
    if (irq_or_fail(f, &xon, &f->vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON) != 0 ||
        irq_or_fail(f, &xoff, &f->vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF) != 0)
        return -1;
    avr_irq_register_notify(xon, on_uart_xon, f);
    avr_irq_register_notify(xoff, on_uart_xoff, f);
    avr_irq_register_notify(uart_out, on_uart_out, f);
    avr_irq_register_notify(tp_vcu, on_vcu_tp, f);
    avr_irq_register_notify(tp_spd, on_spd_tp, f);
    /* speed core: Hall inputs (motor ICP1 = PB0, engine INT0 = PD2, generator INT1 = PD3) */
    if (irq_or_fail(f, &f->hall[0].pin, &f->spd, AVR_IOCTL_IOPORT_GETIRQ('B'), IOPORT_IRQ_PIN0) != 0 ||
        irq_or_fail(f, &f->hall[1].pin, &f->spd, AVR_IOCTL_IOPORT_GETIRQ('D'), IOPORT_IRQ_PIN2) != 0 ||
        irq_or_fail(f, &f->hall[2].pin, &f->spd, AVR_IOCTL_IOPORT_GETIRQ('D'), IOPORT_IRQ_PIN3) != 0)
        return -1;
    static const char ports[3] = {'B', 'D', 'D'};
    static const uint8_t bits[3] = {0, 2, 3};
    for (int i = 0; i < 3; i++) {
        hall_ch_t *h = &f->hall[i];
        h->avr = f->spd.avr;
        h->port = ports[i];
        h->bit = bits[i];
        h->ext = ports[i] == 'B' ? &f->hall_ext_b : &f->hall_ext_d;
        h->ext_mask = ports[i] == 'B' ? 0x01u : 0x0Cu;
        h->level = false; /* low, its external bit clear (*h->ext starts at 0) */
        hall_arm(h);
    }
    avr_raise_irq(f->adc[2], 0);
    const hev_car_outputs_t *o = hev_car_outputs(f->car);
    avr_raise_irq(f->adc[0], (uint32_t)lround(o->pack_voltage_sensor_mv / PACK_DIVIDER));
    avr_raise_irq(f->adc[1], (uint32_t)CURRENT_ZERO_MV);
    avr_cycle_timer_register(f->vcu.avr, PLANT_STEP_CYCLES, plant_step, f);
    avr_cycle_timer_register(f->vcu.avr, UART_BYTE_CYCLES, uart_feed, f);
    frame_decoder_init(&f->dec);
    f->pty_master = f->pty_slave = -1;
    if (c->pty) {
        char name[128];
        if (openpty(&f->pty_master, &f->pty_slave, name, NULL, NULL) != 0) {
            snprintf(f->err, (size_t)f->err_len, "openpty: %s", strerror(errno));
            return -1;
        }
        struct termios tio;
        tcgetattr(f->pty_slave, &tio);
        cfmakeraw(&tio);
        tcsetattr(f->pty_slave, TCSANOW, &tio);
        fcntl(f->pty_master, F_SETFL, O_NONBLOCK);
        printf("fil: VCU serial port on %s\n", name);
        fflush(stdout);
    }
    return 0;
}

int fil_run(const fil_config_t *cfg_in, hev_run_sample_fn on_sample, void *ctx, fil_summary_t *sum, char *err,
            int err_len)
{
    fil_config_t cfg = *cfg_in;
    fil_t *f = calloc(1, sizeof *f);
    if (!f) {
        snprintf(err, (size_t)err_len, "out of memory");
        return -1;
    }
    memset(sum, 0, sizeof *sum);
    sum->deadman_fault_s = sum->motor_zero_s = sum->watchdog_info_s = sum->speed_link_fault_s = -1.0;
    sum->soc_before_reset_ppm = sum->soc_after_reset_ppm = -1;
    f->cfg = &cfg;
    f->sum = sum;
    f->on_sample = on_sample;
    f->ctx = ctx;
    f->err = err;
    f->err_len = err_len;
    f->rng = 0x1234567u;
    f->first_sample = true;
    f->next_hb_s = 0.5;
    int rc = setup(f, &cfg);
    if (rc == 0 && cfg.seconds <= 0)
        cfg.seconds = drive_cycle_duration_s(&f->cycle);
    const char *prof = getenv("HEVLAB_FIL_PROFILE");
    const char *steps_path = getenv("HEVLAB_FIL_STEPS");
    if (steps_path)
        f->steps_out = fopen(steps_path, "w");
    f->isr_timing = getenv("HEVLAB_FIL_ISR") != NULL;
    f->isr_vec[0] = f->isr_vec[1] = -1;
    if (prof) {
        f->pc_hist = calloc(32768u, sizeof *f->pc_hist);
        const char *min = getenv("HEVLAB_FIL_PROFILE_MIN");
        f->prof_min_cycles = min ? (uint32_t)strtoul(min, NULL, 10) : 0u;
        if (min)
            f->prof_win = calloc(FIL_PROF_WIN, sizeof *f->prof_win);
    }
    double wall0 = wall_now();
    avr_cycle_count_t end = (avr_cycle_count_t)((cfg.rest_s + cfg.seconds + 0.05) * FIL_F_CPU_HZ);
    while (rc == 0 && !f->fail) {
        avr_t *a = f->vcu.avr, *b = f->spd.avr;
        bool stalled = fil_twi_bridge_master_stalled(&f->bridge);
        avr_t *next = (!stalled && a->cycle <= b->cycle) ? a : b;
        if (next == b && f->spd_off) { /* unpowered: its time passes, nothing runs (a stalled TWI
                                         * read of the VCU then times out in the bridge) */
            b->cycle = (a->cycle > b->cycle ? a->cycle : b->cycle) + 160u;
            continue;
        }
        uint32_t prof_pc = next == a && f->tp_high && a->pc < 32768u ? a->pc : UINT32_MAX;
        if (a->cycle > f->plant_last + 4u * PLANT_STEP_CYCLES) {
            /* the VCU was reset (watchdog): simavr's reset cancels every cycle timer and forgets
             * the external pin levels and the extint mode */
            f->plant_last = a->cycle;
            avr_cycle_timer_register(a, PLANT_STEP_CYCLES, plant_step, f);
            avr_cycle_timer_register(a, UART_BYTE_CYCLES, uart_feed, f);
            f->uart_xoff = false;
            f->isr_vec[0] = -1;
            vcu_pins_after_reset(f);
        }
        /* interrupts, on both cores: vector entry = pc at a vector slot, exit = RETI (0x9518)
         * executed (the firmware does not nest interrupts). The VCU's inside its step window are not
         * the step's cycles; with HEVLAB_FIL_ISR=1 each vector's worst case is kept. */
        int core = next == a ? 0 : 1;
        if (f->isr_vec[core] < 0 && next->pc > 0 && next->pc < 26u * 4u && (next->pc & 3u) == 0) {
            f->isr_vec[core] = (int)(next->pc / 4u);
            f->isr_t0[core] = next->cycle;
        }
        bool in_isr = f->isr_vec[core] >= 0;
        bool reti = in_isr && next->flash[next->pc] == 0x18 && next->flash[next->pc + 1] == 0x95;
        avr_cycle_count_t c0 = next->cycle;
        int st = avr_run(next);
        if (f->pc_hist && prof_pc != UINT32_MAX) { /* cycles spent at each flash address */
            uint32_t dc = (uint32_t)(next->cycle - c0);
            if (!f->prof_win)
                f->pc_hist[prof_pc] += dc;
            else if (f->prof_win_n < FIL_PROF_WIN) {
                f->prof_win[f->prof_win_n][0] = prof_pc;
                f->prof_win[f->prof_win_n++][1] = dc;
            }
        }
        if (core == 0 && in_isr && f->tp_high)
            f->tp_isr_cycles += (uint32_t)(next->cycle - c0);
        if (reti) {
            uint32_t dc = (uint32_t)(next->cycle - f->isr_t0[core]);
            if (f->isr_timing && dc > f->isr_max[core][f->isr_vec[core]])
                f->isr_max[core][f->isr_vec[core]] = dc;
            f->isr_vec[core] = -1;
        }
        if (st == cpu_Crashed || st == cpu_Done) {
            snprintf(err, (size_t)err_len, "%s core stopped (state %d) at %.3f s", next == a ? "vcu" : "speed", st,
                     (double)next->cycle / FIL_F_CPU_HZ);
            rc = -1;
        }
        if (f->running_seen && sim_s(f) - f->run0_s >= cfg.seconds)
            break;
        if (a->cycle >= end && !f->running_seen) {
            snprintf(err, (size_t)err_len, "the VCU never started running (faults 0x%04x, run state %u)",
                     sum->faults_seen, sum->last_run_state);
            rc = -1;
        }
        if (cfg.pty && ((a->cycle & 0x3FFFu) < 8u)) { /* pace to real time for a human at the other end */
            double ahead = sim_s(f) - (wall_now() - wall0);
            if (ahead > 0.002)
                usleep((useconds_t)(ahead * 1e6));
        }
    }
    if (f->fail == 2)
        rc = -1;
    if (f->fail == 1 && rc == 0)
        rc = 0;
    sum->wall_s = wall_now() - wall0;
    sum->sim_s = f->vcu.avr ? sim_s(f) : 0.0;
    sum->realtime_ratio = sum->wall_s > 0 ? sum->sim_s / sum->wall_s : 0.0;
    sum->step_cycles_mean = sum->steps ? f->cyc_sum / sum->steps : 0.0;
    sum->crc_errors = f->dec.stats.crc_errors;
    sum->length_errors = f->dec.stats.length_errors;
    sum->bytes_dropped = f->dec.stats.bytes_dropped;
    sum->twi_transactions = f->bridge.transactions;
    sum->twi_stalls = f->bridge.stalls;
    sum->twi_timeouts = f->bridge.timeouts;
    sum->twi_nacks = f->bridge.nacks;
    if (f->vcu.avr) {
        sum->vcu_cycles = (long long)f->vcu.avr->cycle;
        sum->vcu_stack_bytes = sum->vcu_resets ? 0 : stack_peak(&f->vcu, f->heap_start_vcu);
    }
    if (f->spd.avr) {
        sum->speed_cycles = (long long)f->spd.avr->cycle;
        sum->speed_stack_bytes = stack_peak(&f->spd, f->heap_start_spd);
    }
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
    for (int core = 0; f->isr_timing && core < 2; core++)
        for (int v = 1; v < 26; v++)
            if (f->isr_max[core][v])
                fprintf(stderr, "isr %s vector %d: worst %u cycles (entry to reti, incl. the 4-cycle jump)\n",
                        core ? "speed" : "vcu", v, f->isr_max[core][v]);
    if (f->pc_hist) {
        FILE *pf = fopen(prof, "w");
        if (pf && f->prof_win)
            fprintf(pf, "# steps of %u cycles or more: %u\n", f->prof_min_cycles, f->prof_steps);
        for (uint32_t i = 0; pf && i < 32768u; i++)
            if (f->pc_hist[i])
                fprintf(pf, "%u %u\n", i, f->pc_hist[i]);
        if (pf)
            fclose(pf);
        free(f->pc_hist);
        free(f->prof_win);
    }
    if (f->steps_out)
        fclose(f->steps_out);
    if (f->pty_master >= 0)
        close(f->pty_master);
    if (f->pty_slave >= 0)
        close(f->pty_slave);
    fil_core_free(&f->vcu);
    fil_core_free(&f->spd);
    free(f->cycle_packed);
    free(f);
    return rc;
}

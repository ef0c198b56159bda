/* PC side of the FIL run (see fil_pc.h): frames out through a paced byte queue, frames in with
 * sequence checks. */
#include "sim/avr/fil_pc.h"

#include <errno.h>
#include <fcntl.h>
#include <pty.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include <avr_uart.h>
#include <sim_cycle_timers.h>

#include "boards/uno/pins.h"

#define UART_BYTE_CYCLES 1500u /* simavr 1.6 models 11 bits per byte at 115200: 1496 cycles */
#define HEARTBEAT_MS 100u
#define BOOT_STOP_S                                                                                \
    0.3 /* STOP + HELLO after boot: acknowledges boot faults (settings defaults, watchdog) */

void fil_pc_queue(fil_pc_t *pc, const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint32_t next = (pc->oq_head + 1u) % FIL_PC_QUEUE;
        if (next == pc->oq_tail)
            return;
        pc->out_q[pc->oq_head] = b[i];
        pc->oq_head = next;
    }
}

void fil_pc_send(fil_pc_t *pc, uint8_t id, const uint8_t *payload, uint8_t len)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, pc->pc_seq++, payload, len);
    fil_pc_queue(pc, buf, n);
}

static avr_cycle_count_t uart_feed(avr_t *avr, avr_cycle_count_t when, void *param)
{
    fil_pc_t *pc = param;
    (void)avr;
    if (pc->oq_tail != pc->oq_head && !pc->uart_xoff) {
        avr_raise_irq(pc->uart_in, pc->out_q[pc->oq_tail]);
        pc->oq_tail = (pc->oq_tail + 1u) % FIL_PC_QUEUE;
    }
    return when + UART_BYTE_CYCLES;
}

/* I/O mode: the strategy runs here, on telemetry, and sends set-points. */
static void io_strategy(fil_pc_t *pc, const msg_telemetry_t *t)
{
    vcu_inputs_t in;
    memset(&in, 0, sizeof in);
    in.motor_speed_rpm = t->motor_rpm;
    in.engine_speed_rpm = t->engine_rpm;
    in.generator_speed_rpm = t->generator_rpm;
    in.pack_voltage_mv = t->pack_mv;
    in.pack_current_ma = t->pack_current_ma;
    in.run = t->run_state == MSG_RUN_RUNNING;
    vcu_step(&pc->io_vcu, pc->coef, &in, 10000u, &pc->io_out);
    pc->hooks.on_io_step(pc->hooks.ctx, &pc->io_out, in.run);
    double io_stop_s = pc->cfg->io_stop_s;
    if (!in.run ||
        (io_stop_s >= 0 && pc->clock->running_seen && fil_sched_run_s(pc->clock, 0.0) > io_stop_s))
        return;
    msg_io_setpoint_t sp;
    uint16_t rpm = pc->io_out.motor_speed_cmd_rpm;
    sp.motor_speed_cmd_rpm = rpm > BOARD_MOTOR_CMD_MAX_RPM ? BOARD_MOTOR_CMD_MAX_RPM : rpm;
    sp.throttle_permille = pc->io_out.throttle_permille;
    sp.gen_duty_permille = pc->io_out.generator_duty_permille;
    sp.flags = (uint8_t)((pc->io_out.starter_on ? MSG_IO_STARTER : 0) |
                         (pc->io_out.engine_ignition ? MSG_IO_RUN : 0) |
                         (pc->io_out.motor_enable ? MSG_IO_DRIVE : 0));
    uint8_t p[MSG_IO_SETPOINT_LEN];
    fil_pc_send(pc, MSG_IO_SETPOINT, p, msg_pack_io_setpoint(p, &sp));
}

static void on_frame(fil_pc_t *pc, const frame_t *fr)
{
    fil_summary_t *s = pc->sum;
    s->frames++;
    if (fr->id == MSG_INFO) {
        msg_info_t info;
        if (msg_unpack_info(fr->payload, fr->len, &info)) {
            s->infos++;
            if (s->infos > 1 && fr->seq == 0) { /* the boot INFO is the first frame after a reset */
                s->vcu_resets++;
                pc->hooks.on_boot(pc->hooks.ctx);
            }
            pc->hooks.on_info(pc->hooks.ctx, &info, s->telemetry ? &pc->last_tm : NULL);
        }
        pc->have_seq = 1; /* a boot restarts the sequence */
        pc->last_seq = fr->seq;
        return;
    }
    if (pc->have_seq && (uint8_t)(pc->last_seq + 1u) != fr->seq)
        s->seq_gaps++;
    pc->have_seq = 1;
    pc->last_seq = fr->seq;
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
        pc->hooks.on_telemetry(pc->hooks.ctx, &t);
        pc->last_tm = t;
        if (pc->cfg->mode == FIL_MODE_IO)
            io_strategy(pc, &t);
    }
}

static void on_uart_xoff(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    ((fil_pc_t *)param)->uart_xoff = true;
}

static void on_uart_xon(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    ((fil_pc_t *)param)->uart_xoff = false;
}

static void on_uart_out(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    fil_pc_t *pc = param;
    uint8_t b = (uint8_t)value;
    if (pc->pty_master >= 0) {
        ssize_t w = write(pc->pty_master, &b, 1);
        (void)w;
    }
    frame_decoder_push(&pc->dec, b);
    frame_t fr;
    while (frame_decoder_poll(&pc->dec, &fr))
        on_frame(pc, &fr);
}

int fil_pc_init(fil_pc_t *pc, const fil_config_t *cfg, fil_summary_t *sum, const fil_sched_t *clock,
                fil_core_t *vcu, const fil_pc_hooks_t *hooks, char *err, size_t err_len)
{
    pc->cfg = cfg;
    pc->sum = sum;
    pc->clock = clock;
    pc->hooks = *hooks;
    pc->avr = vcu->avr;
    pc->pty_master = pc->pty_slave = -1;
    pc->next_hb_s = 0.5;
    avr_irq_t *out, *xon, *xoff;
    if (!(pc->uart_in =
              fil_core_irq(vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT, err, err_len)) ||
        !(out = fil_core_irq(vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT, err, err_len)) ||
        !(xon = fil_core_irq(vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON, err, err_len)) ||
        !(xoff = fil_core_irq(vcu, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF, err, err_len)))
        return -1;
    avr_irq_register_notify(xon, on_uart_xon, pc);
    avr_irq_register_notify(xoff, on_uart_xoff, pc);
    avr_irq_register_notify(out, on_uart_out, pc);
    return 0;
}

void fil_pc_io_init(fil_pc_t *pc, const vcu_coef_t *coef, int32_t soc_init_ppm)
{
    pc->coef = coef;
    vcu_init(&pc->io_vcu, coef, soc_init_ppm, 7200);
}

int fil_pc_start(fil_pc_t *pc, char *err, size_t err_len)
{
    avr_cycle_timer_register(pc->avr, UART_BYTE_CYCLES, uart_feed, pc);
    frame_decoder_init(&pc->dec);
    if (!pc->cfg->pty)
        return 0;
    char name[128];
    if (openpty(&pc->pty_master, &pc->pty_slave, name, NULL, NULL) != 0) {
        snprintf(err, (size_t)err_len, "openpty: %s", strerror(errno));
        return -1;
    }
    struct termios tio;
    tcgetattr(pc->pty_slave, &tio);
    cfmakeraw(&tio);
    tcsetattr(pc->pty_slave, TCSANOW, &tio);
    fcntl(pc->pty_master, F_SETFL, O_NONBLOCK);
    printf("fil: VCU serial port on %s\n", name);
    fflush(stdout);
    return 0;
}

void fil_pc_after_reset(fil_pc_t *pc)
{
    avr_cycle_timer_register(pc->avr, UART_BYTE_CYCLES, uart_feed, pc);
    pc->uart_xoff = false;
}

void fil_pc_tick(fil_pc_t *pc)
{
    const fil_config_t *c = pc->cfg;
    if (pc->pty_master >= 0) {
        uint8_t buf[256];
        ssize_t n = read(pc->pty_master, buf, sizeof buf);
        if (n > 0)
            fil_pc_queue(pc, buf, (size_t)n);
    }
    if (c->pty)
        return; /* the program on the pseudo-terminal is the PC */
    double t = fil_sched_s(pc->clock);
    double ta = fil_sched_run_s(pc->clock, -1.0);
    if (!pc->stopped_sent && t >= BOOT_STOP_S) {
        fil_pc_send(pc, MSG_STOP, NULL, 0);
        fil_pc_send(pc, MSG_HELLO, NULL, 0);
        pc->stopped_sent = true;
    }
    if (!pc->start_sent && t >= c->rest_s) {
        fil_pc_send(pc, MSG_START, NULL, 0);
        pc->start_sent = true;
    }
    bool hb_on = c->heartbeat_stop_s < 0 || ta < c->heartbeat_stop_s;
    if (hb_on && t >= pc->next_hb_s) {
        fil_pc_send(pc, MSG_HEARTBEAT, NULL, 0);
        pc->next_hb_s = t + HEARTBEAT_MS * 1e-3;
    }
}

void fil_pc_finish(fil_pc_t *pc)
{
    pc->sum->crc_errors = pc->dec.stats.crc_errors;
    pc->sum->length_errors = pc->dec.stats.length_errors;
    pc->sum->bytes_dropped = pc->dec.stats.bytes_dropped;
    if (pc->pty_master >= 0)
        close(pc->pty_master);
    if (pc->pty_slave >= 0)
        close(pc->pty_slave);
    pc->pty_master = pc->pty_slave = -1;
}

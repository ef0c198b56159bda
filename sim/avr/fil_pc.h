/* PC side of the FIL run: the serial frames to and from the VCU's UART (boot, START, heartbeats,
 * telemetry, I/O-mode strategy), or a pty. */
#ifndef FIL_PC_H
#define FIL_PC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <sim_avr.h>
#include <sim_irq.h>

#include "sim/avr/fil_config.h"
#include "sim/avr/fil_core.h"
#include "sim/avr/fil_sched.h"
#include "common/link/frame.h"
#include "common/link/msg_serial.h"

#define FIL_PC_QUEUE 8192u /* bytes the PC may have queued for the VCU */

/* What the harness and the scenarios see of the link (called from inside the UART's output IRQ). */
typedef struct {
    void *ctx;
    void (*on_boot)(void *ctx); /* a boot INFO after the first one: the VCU was reset */
    /* every INFO; last = the previous telemetry (NULL before the first) */
    void (*on_info)(void *ctx, const msg_info_t *info, const msg_telemetry_t *last);
    void (*on_telemetry)(void *ctx, const msg_telemetry_t *t);
    /* I/O mode: the PC's strategy stepped on a telemetry frame */
    void (*on_io_step)(void *ctx, const vcu_outputs_t *out, bool run);
} fil_pc_hooks_t;

typedef struct {
    const fil_config_t *cfg;
    fil_summary_t *sum;
    const fil_sched_t *clock;
    fil_pc_hooks_t hooks;
    avr_t *avr;
    avr_irq_t *uart_in;
    frame_decoder_t dec;
    int have_seq;
    uint8_t last_seq;
    uint8_t out_q[FIL_PC_QUEUE];
    uint32_t oq_head, oq_tail;
    uint8_t pc_seq;
    double next_hb_s;
    bool stopped_sent, start_sent;
    bool uart_xoff; /* simavr's 64-byte RX FIFO is full: hold the PC's bytes (flow control) */
    int pty_master, pty_slave;
    /* I/O mode: the strategy runs on the PC */
    const vcu_coef_t *coef;
    vcu_state_t io_vcu;
    vcu_outputs_t io_out;
    msg_telemetry_t last_tm; /* the last telemetry frame */
} fil_pc_t;

/* Attaches to the VCU core's UART (IRQs and flow control). Returns 0, or -1 with a reason in err.
 */
int fil_pc_init(fil_pc_t *pc, const fil_config_t *cfg, fil_summary_t *sum, const fil_sched_t *clock,
                fil_core_t *vcu, const fil_pc_hooks_t *hooks, char *err, size_t err_len);
/* The I/O-mode strategy's coefficients (kept by the caller) and initial SOC. */
void fil_pc_io_init(fil_pc_t *pc, const vcu_coef_t *coef, int32_t soc_init_ppm);
/* Starts feeding bytes into the UART; with cfg->pty opens the pseudo-terminal (name printed). */
int fil_pc_start(fil_pc_t *pc, char *err, size_t err_len);
/* After a reset of the VCU core (which cancels its cycle timers). */
void fil_pc_after_reset(fil_pc_t *pc);
/* Every 1 ms of VCU time: bytes from the pty, or the PC's own frames (boot STOP/HELLO, START after
 * cfg->rest_s, heartbeats every 100 ms until cfg->heartbeat_stop_s). */
void fil_pc_tick(fil_pc_t *pc);
void fil_pc_send(fil_pc_t *pc, uint8_t id, const uint8_t *payload, uint8_t len);
/* Raw bytes to the VCU (dropped when the queue is full). */
void fil_pc_queue(fil_pc_t *pc, const uint8_t *b, size_t n);
/* Decoder statistics into the summary; closes the pty. */
void fil_pc_finish(fil_pc_t *pc);

#endif

/* The VCU image's command handler in simavr: a list of commands sent one every 20 ms from 0.1 s
 * after the reset (a HELLO or PARAM_GET whose reply the VCU had to drop, again), every reply
 * printed (telemetry frames counted only). */
/* usage: cmd_acks [--stack-from ADDR] VCU.ELF CMD...
 *   --stack-from ADDR: the ELF's _end (hex): the SRAM above it painted at the reset, and the peak
 *   stack of the run printed on stderr at the end ("stack N B").
 *   CMD: ID:PAYLOAD, the message id and the payload in hex ("29:6400" is TELEM_RATE 100 ms;
 *   "22:" an empty START). Prints one line per reply: "ACK id status", "VALUE param value",
 *   "INFO protocol role cause settings version", "OTHER id len", then "telemetry 1 faults 0xF" when
 *   telemetry came (0 when none did; F: the last one's fault flags). Exit 0 when the run went to
 * its end (the replies are the script's to judge), 1 when the simulated core stopped, 2 on bad
 * arguments. tests/cli/boards_cmds.sh runs it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/boards/vcu_sim.h"

#include "common/link/frame.h"
#include "common/link/msg_serial.h"

#define F_HZ VCU_SIM_F_HZ
#define MAX_CMDS 96

typedef struct {
    frame_decoder_t dec;
    int telemetry;
    uint16_t faults; /* the last telemetry's fault flags */
    int replies;
} vcu_uart_t;

static void on_uart_out(void *param, uint8_t byte)
{
    vcu_uart_t *u = param;
    frame_decoder_push(&u->dec, byte);
    frame_t f;
    while (frame_decoder_poll(&u->dec, &f)) {
        msg_ack_t a;
        msg_param_t prm;
        msg_info_t info;
        msg_telemetry_t t;
        if (f.id == MSG_TELEMETRY) {
            u->telemetry++;
            if (msg_unpack_telemetry(f.payload, f.len, &t))
                u->faults = t.fault_flags;
            continue;
        }
        u->replies++;
        if (f.id == MSG_ACK && msg_unpack_ack(f.payload, f.len, &a))
            printf("ACK %02x %d\n", a.acked_id, a.status);
        else if (f.id == MSG_PARAM_VALUE && msg_unpack_param(f.payload, f.len, &prm))
            printf("VALUE %u %ld\n", prm.param_id, (long)prm.value);
        else if (f.id == MSG_INFO && msg_unpack_info(f.payload, f.len, &info))
            printf("INFO %u %u 0x%02x %u %u\n", info.protocol_version, info.board_role,
                   info.reset_cause, info.settings_status, info.fw_version);
        else
            printf("OTHER %02x %u\n", f.id, f.len);
    }
}

typedef struct {
    uint8_t id, len;
    uint8_t payload[FRAME_MAX_PAYLOAD];
} cmd_t;

/* "ID:HEX" into c; 0 or -1 (with a message naming the argument) */
static int parse_cmd(const char *arg, int index, cmd_t *c)
{
    char *end = NULL;
    unsigned long id = strtoul(arg, &end, 16);
    if (end == arg || *end != ':' || id > 0xFF)
        return fprintf(stderr, "cmd_acks: command %d '%s': ID:PAYLOAD with a hex id\n", index, arg),
               -1;
    const char *h = end + 1;
    size_t n = strlen(h);
    if (n % 2 || n / 2 > FRAME_MAX_PAYLOAD)
        return fprintf(stderr,
                       "cmd_acks: command %d '%s': the payload is not whole hex bytes "
                       "(at most %d)\n",
                       index, arg, FRAME_MAX_PAYLOAD),
               -1;
    for (size_t i = 0; i < n / 2; i++) {
        unsigned v;
        char two[3] = {h[2 * i], h[2 * i + 1], 0};
        if (sscanf(two, "%2x", &v) != 1 || strspn(two, "0123456789abcdefABCDEF") != 2)
            return fprintf(stderr, "cmd_acks: command %d '%s': '%s' at byte %zu is not hex\n",
                           index, arg, two, i),
                   -1;
        c->payload[i] = (uint8_t)v;
    }
    c->id = (uint8_t)id;
    c->len = (uint8_t)(n / 2);
    return 0;
}

int main(int argc, char **argv)
{
    unsigned long stack_from = 0;
    if (argc > 2 && !strcmp(argv[1], "--stack-from")) {
        char *end = NULL;
        stack_from = strtoul(argv[2], &end, 16);
        if (end == argv[2] || *end || stack_from < 0x100u || stack_from >= 0x8F0u)
            return fprintf(stderr, "cmd_acks: --stack-from '%s': an SRAM address in hex\n",
                           argv[2]),
                   2;
        argv += 2, argc -= 2;
    }
    if (argc < 3 || argc - 2 > MAX_CMDS)
        return fprintf(stderr,
                       "usage: %s [--stack-from ADDR] VCU.ELF ID:PAYLOAD... (1 to %d commands)\n",
                       argv[0], MAX_CMDS),
               2;
    static cmd_t cmds[MAX_CMDS];
    int n = argc - 2;
    for (int i = 0; i < n; i++)
        if (parse_cmd(argv[i + 2], i + 1, &cmds[i]) != 0)
            return 2;
    static vcu_uart_t u;
    frame_decoder_init(&u.dec);
    avr_irq_t *rx = NULL;
    avr_t *avr = vcu_sim_load("cmd_acks", argv[1], &rx, on_uart_out, &u);
    if (!avr)
        return 2;
    if (stack_from)
        vcu_sim_paint_stack(avr, (uint16_t)stack_from);
    /* A HELLO's INFO (13 B) or a PARAM_GET's PARAM_VALUE (12 B) does not fit the VCU's 64 B
     * transmit ring beside a telemetry frame (53 B) still in it: the VCU drops it (its sequence
     * number counts only the frames queued, so no gap shows; docs/firmware.md). Those two change
     * nothing, so one without its reply 20 ms later is sent again (at most 4 times); every other
     * command once. */
    const avr_cycle_count_t gap = F_HZ / 50;
    avr_cycle_count_t next_at = F_HZ / 10;
    int sent = 0, tries = 0, replies_before = 0;
    for (;;) {
        if (avr->cycle >= next_at) {
            if (sent > 0 &&
                (cmds[sent - 1].id == MSG_HELLO || cmds[sent - 1].id == MSG_PARAM_GET) &&
                u.replies == replies_before && tries < 4) {
                sent--; /* its reply was dropped: again */
                tries++;
            } else {
                tries = 0;
            }
            if (sent == n)
                break;
            replies_before = u.replies;
            vcu_sim_send(rx, cmds[sent].id, (uint8_t)sent, cmds[sent].payload, cmds[sent].len);
            sent++;
            next_at = avr->cycle + gap;
        }
        int st = avr_run(avr);
        if (st == cpu_Done || st == cpu_Crashed)
            return fprintf(stderr, "cmd_acks: the core stopped (%d)\n", st), 1;
    }
    printf("telemetry %d faults 0x%04x\n", u.telemetry > 0, u.faults);
    if (stack_from)
        fprintf(stderr, "stack %u B\n", (unsigned)vcu_sim_stack_peak(avr, (uint16_t)stack_from));
    avr_terminate(avr);
    return 0;
}

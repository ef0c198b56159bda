/* The watchdog mark through a bootloader that clears MCUSR (as optiboot does): the VCU image in
 * simavr, its SOC moved off the default, hung by TEST_HANG. */
/* usage: wdt_behind_bootloader VCU.ELF VECTOR6_ADDR CAUSE_ADDR SOC_PERMILLE [clear]
 *   VECTOR6_ADDR: byte address of __vector_6 (WDT_vect); CAUSE_ADDR: SRAM address of hal_wdt_mcusr
 *   (both from avr-nm). SOC_PERMILLE: sent as PARAM_SET soc_init_permille (15) at 0.1 s, in RAM
 *   only (the settings a reset loads keep the default 600). With "clear", MCUSR is zeroed at every
 *   reset before the image's boot code runs, as optiboot does. Prints one line per reset, "before:
 *   soc N ppm" (the last telemetry before the hang at 1.0 s), "after: soc N ppm, faults 0xNNNN"
 *   (the first telemetry after the reset) and "cause 0xNN" at the end; exit 0 when the run went as
 *   planned (the parameter acknowledged, the WDT ISR ran before the one reset, telemetry on both
 *   sides of it). tests/cli/boards_wdt.sh runs it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/boards/vcu_sim.h"

#include "common/link/frame.h"
#include "common/link/msg_serial.h"

#define MCUSR_ADDR 0x54
#define F_HZ VCU_SIM_F_HZ
#define PARAM_SOC_INIT_PERMILLE 15 /* common/hev/settings.h SET_SOC_INIT_PERMILLE */

/* what the VCU sent: frames decoded as they come, the last telemetry and the ACK of PARAM_SET */
typedef struct {
    frame_decoder_t dec;
    int resets;    /* resets seen so far (telemetry after the reset is counted apart) */
    int param_ack; /* 0 none, 1 ok, -1 refused */
    int n_before, n_after;
    msg_telemetry_t before, after;
} vcu_uart_t;

static void on_uart_out(void *param, uint8_t byte)
{
    vcu_uart_t *u = param;
    frame_decoder_push(&u->dec, byte);
    frame_t f;
    while (frame_decoder_poll(&u->dec, &f)) {
        msg_telemetry_t t;
        msg_ack_t a;
        if (f.id == MSG_ACK && msg_unpack_ack(f.payload, f.len, &a) && a.acked_id == MSG_PARAM_SET)
            u->param_ack = a.status == MSG_ACK_OK ? 1 : -1;
        else if (f.id == MSG_TELEMETRY && msg_unpack_telemetry(f.payload, f.len, &t)) {
            if (u->resets == 0)
                u->before = t, u->n_before++;
            else if (u->n_after++ == 0)
                u->after = t;
        }
    }
}

int main(int argc, char **argv)
{
    if (argc < 5)
        return fprintf(stderr, "usage: %s VCU.ELF VECTOR6_ADDR CAUSE_ADDR SOC_PERMILLE [clear]\n",
                       argv[0]),
               2;
    unsigned long vec = strtoul(argv[2], NULL, 0), cause_addr = strtoul(argv[3], NULL, 0);
    char *end = NULL;
    long soc_permille = strtol(argv[4], &end, 10);
    int clear = argc > 5 && !strcmp(argv[5], "clear");
    if (vec == 0 || vec >= 0x8000 || cause_addr < 0x100 || cause_addr >= 0x900 || *end ||
        soc_permille < 0 || soc_permille > 1000)
        return fprintf(stderr,
                       "%s: VECTOR6_ADDR is a flash byte address, CAUSE_ADDR an SRAM address "
                       "(0x100..0x8ff), SOC_PERMILLE 0..1000\n",
                       argv[0]),
               2;
    static vcu_uart_t u;
    frame_decoder_init(&u.dec);
    avr_irq_t *rx = NULL;
    avr_t *avr = vcu_sim_load("wdt_behind_bootloader", argv[1], &rx, on_uart_out, &u);
    if (!avr)
        return 2;
    /* the parameter at 0.1 s; the hang 0.9 s later, after the 50 stopped steps (0.5 s) of the
     * current-offset calibration, so that the offset is part of what the reset must keep */
    const avr_cycle_count_t param_at = F_HZ / 10, hang_at = F_HZ, end_at = F_HZ * 2;
    int param_sent = 0, hung = 0, isr_seen = 0, resets = 0;
    avr_cycle_count_t isr_cycle = 0;
    uint16_t last_pc = 0;
    while (avr->cycle < end_at) {
        if (!param_sent && avr->cycle >= param_at) {
            uint8_t p[MSG_PARAM_LEN];
            msg_param_t prm = {PARAM_SOC_INIT_PERMILLE, (int32_t)soc_permille};
            vcu_sim_send(rx, MSG_PARAM_SET, 0, p, msg_pack_param(p, &prm));
            param_sent = 1;
        }
        if (!hung && avr->cycle >= hang_at) {
            uint8_t p[1] = {0xA5};
            vcu_sim_send(rx, MSG_TEST_HANG, 0, p, 1);
            hung = 1;
        }
        int st = avr_run(avr);
        if (st == cpu_Done || st == cpu_Crashed)
            return fprintf(stderr, "the core stopped (%d)\n", st), 1;
        if (avr->pc == vec && !isr_seen && hung) {
            isr_seen = 1;
            isr_cycle = avr->cycle;
            printf("WDT_vect at %.1f ms after the hang\n",
                   (double)(avr->cycle - hang_at) * 1e3 / F_HZ);
        }
        if (avr->pc == 0 && last_pc != 0) { /* a reset: the bootloader would run here */
            resets++;
            u.resets = resets;
            printf("reset at %.1f ms after the hang (%.1f ms after WDT_vect), MCUSR 0x%02x%s\n",
                   (double)(avr->cycle - hang_at) * 1e3 / F_HZ,
                   isr_seen ? (double)(avr->cycle - isr_cycle) * 1e3 / F_HZ : -1.0,
                   avr->data[MCUSR_ADDR], clear ? ", cleared (bootloader)" : "");
            if (clear)
                avr->data[MCUSR_ADDR] = 0;
        }
        last_pc = (uint16_t)avr->pc;
    }
    if (u.param_ack != 1)
        printf("PARAM_SET 15=%ld: %s\n", soc_permille, u.param_ack ? "refused" : "no ACK");
    if (u.n_before)
        printf("before: soc %lu ppm, current %d mA (%d telemetry frames before the reset)\n",
               (unsigned long)u.before.soc_ppm, u.before.pack_current_ma, u.n_before);
    if (u.n_after)
        printf(
            "after: soc %lu ppm, faults 0x%04x, t=%lu ms (%d telemetry frames after the reset)\n",
            (unsigned long)u.after.soc_ppm, u.after.fault_flags, (unsigned long)u.after.time_ms,
            u.n_after);
    printf("cause 0x%02x\n", avr->data[cause_addr]);
    avr_terminate(avr);
    return isr_seen && resets == 1 && u.param_ack == 1 && u.n_before && u.n_after ? 0 : 1;
}

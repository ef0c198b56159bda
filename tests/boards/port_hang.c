/* The watchdog scenario over a serial port, as a PC sees it: wait for the VCU after the port opens,
 * move its SOC away from the default, hang it with TEST_HANG, report the reset cause, faults and
 * SOC of the board that comes back. */
/* usage: port_hang PORT SOC_PERMILLE
 *   SOC_PERMILLE (0..1000): sets soc_init_permille (parameter 15) in RAM only, so the counter
 *   starts there while the EEPROM keeps the default a reset without the kept counter goes back to.
 *   Prints "boot: INFO ... reset cause 0xNN", "before: soc N ppm, current N mA" (the last telemetry
 *   of the 1 s before TEST_HANG), "hang: INFO after N ms, reset cause 0xNN", "faults 0xNNNN" and
 * "after: soc N ppm" (the first telemetry after that INFO). Exit 0 when the board came back within
 * 3 s of the hang, 1 when it did not (or never came up, or refused the parameter), 2 bad use or
 * port. tests/long/boards_bootloader.sh runs it against `hevlab uno sim` behind optiboot. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "common/link/msg_serial.h"
#include "host/link/serial_link.h"

#define PARAM_SOC_INIT_PERMILLE 15 /* common/hev/settings.h SET_SOC_INIT_PERMILLE */

static long now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static void on_boot_frame(void *ctx, const frame_t *f)
{
    if (f->id == MSG_INFO)
        msg_unpack_info(f->payload, f->len, ctx);
}

int main(int argc, char **argv)
{
    char *end = NULL;
    long soc_permille = argc == 3 ? strtol(argv[2], &end, 10) : -1;
    if (argc != 3 || *end || soc_permille < 0 || soc_permille > 1000)
        return fprintf(stderr, "usage: %s PORT SOC_PERMILLE (0..1000)\n", argv[0]), 2;
    serial_link_t l;
    char err[300];
    if (serial_link_open(&l, argv[1], 115200, err, sizeof err))
        return fprintf(stderr, "port_hang: %s\n", err), 2;
    long t0 = now_ms();
    frame_t f;
    msg_info_t info = {0};
    /* the INFO frame of the boot after the open: serial_link_wait_boot returns on it */
    int up = serial_link_wait_boot(&l, 5000, on_boot_frame, &info);
    if (up != SERIAL_LINK_BOOT_INFO)
        return fprintf(stderr, "port_hang: no INFO within 5 s of the open (%d)\n", up), 1;
    printf("boot: INFO %ld ms after the open, reset cause 0x%02x\n", now_ms() - t0,
           info.reset_cause);
    uint8_t prm[MSG_PARAM_LEN];
    msg_param_t p15 = {PARAM_SOC_INIT_PERMILLE, (int32_t)soc_permille};
    int st = serial_link_command_tries(&l, MSG_PARAM_SET, prm, msg_pack_param(prm, &p15), 1500, 3,
                                       NULL, NULL, NULL);
    if (st != MSG_ACK_OK)
        return fprintf(stderr, "port_hang: PARAM_SET 15=%ld: answer %d\n", soc_permille, st), 1;
    /* 1 s of telemetry at the new SOC (the current-offset calibration, 50 stopped steps, is over
     * by then, so the offset is part of what the reset must keep); the last frame is the board's
     * state before the hang */
    msg_telemetry_t t, last;
    int n_before = 0;
    long ts = now_ms();
    while (now_ms() - ts < 1000) {
        int r = serial_link_recv(&l, &f, 100);
        if (r < 0)
            return fprintf(stderr, "port_hang: %s\n", serial_link_io_error(&l)), 1;
        if (r == 1 && f.id == MSG_TELEMETRY && msg_unpack_telemetry(f.payload, f.len, &t))
            last = t, n_before++;
    }
    if (n_before == 0)
        return fprintf(stderr, "port_hang: no telemetry in the 1 s before the hang\n"), 1;
    printf("before: soc %lu ppm, current %d mA, t=%lu ms (%d telemetry frames in 1 s)\n",
           (unsigned long)last.soc_ppm, last.pack_current_ma, (unsigned long)last.time_ms,
           n_before);
    uint8_t key[1] = {0xA5};
    if (serial_link_send(&l, MSG_TEST_HANG, key, 1))
        return fprintf(stderr, "port_hang: %s\n", serial_link_io_error(&l)), 1;
    long th = now_ms();
    int got_info = 0;
    while (now_ms() - th < 3000) {
        int r = serial_link_recv(&l, &f, 100);
        if (r < 0)
            return fprintf(stderr, "port_hang: %s\n", serial_link_io_error(&l)), 1;
        if (r == 0)
            continue;
        if (f.id == MSG_INFO && msg_unpack_info(f.payload, f.len, &info)) {
            printf("hang: INFO after %ld ms, reset cause 0x%02x\n", now_ms() - th,
                   info.reset_cause);
            got_info = 1;
        }
        if (got_info && f.id == MSG_TELEMETRY && msg_unpack_telemetry(f.payload, f.len, &t)) {
            printf("faults 0x%04x\n", t.fault_flags);
            printf("after: soc %lu ppm, current %d mA, t=%lu ms\n", (unsigned long)t.soc_ppm,
                   t.pack_current_ma, (unsigned long)t.time_ms);
            serial_link_close(&l);
            return 0;
        }
    }
    fprintf(stderr, "port_hang: %s within 3 s of TEST_HANG\n",
            got_info ? "INFO but no telemetry" : "no INFO");
    serial_link_close(&l);
    return 1;
}

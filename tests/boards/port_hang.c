/* The watchdog scenario over a serial port, as a PC sees it: wait for the VCU after the port opens,
 * hang it with TEST_HANG, report the reset cause and faults of the board that comes back. */
/* usage: port_hang PORT
 *   Prints "boot: reset cause 0xNN", then "hang: INFO after N ms, reset cause 0xNN" and
 *   "faults 0xNNNN" (the first telemetry after that INFO). Exit 0 when the board came back within
 *   3 s of the hang, 1 when it did not (or never came up), 2 bad use or port.
 *   tests/long/boards_bootloader.sh runs it against `hevlab uno sim` behind optiboot. */
#include <stdio.h>
#include <time.h>

#include "common/link/msg_serial.h"
#include "host/link/serial_link.h"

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
    if (argc != 2)
        return fprintf(stderr, "usage: %s PORT\n", argv[0]), 2;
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
    uint8_t p[1] = {0xA5};
    if (serial_link_send(&l, MSG_TEST_HANG, p, 1))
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
        msg_telemetry_t t;
        if (got_info && f.id == MSG_TELEMETRY && msg_unpack_telemetry(f.payload, f.len, &t)) {
            printf("faults 0x%04x\n", t.fault_flags);
            serial_link_close(&l);
            return 0;
        }
    }
    fprintf(stderr, "port_hang: %s within 3 s of TEST_HANG\n",
            got_info ? "INFO but no telemetry" : "no INFO");
    serial_link_close(&l);
    return 1;
}

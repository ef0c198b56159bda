/* A simulated Arduino Uno behind its bootloader: an ATmega328P in simavr with BOOTRST set, the
 * bootloader image in its boot section, the UART on a pseudo-terminal, the auto-reset on port open.
 */
#ifndef UNO_BOOT_H
#define UNO_BOOT_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/* The Uno's fuses: high 0xDE = BOOTSZ 11 (a 256-word boot section) + BOOTRST (reset vector in it).
 */
#define UNO_FLASH_BYTES 0x8000u
#define UNO_BOOT_START 0x7E00u /* byte address; the boot section is 0x7E00-0x7FFF (512 B) */

typedef struct {
    const char *boot_hex;        /* the bootloader (Intel HEX), all of it inside the boot section */
    const char *link;            /* NULL, or a symbolic link made to the pty (removed at the end) */
    double seconds;              /* simulated seconds to run; <= 0: until *stop */
    volatile sig_atomic_t *stop; /* set by a signal handler: the run ends at the next 1 ms */
    FILE *log;                   /* one line per event (port open/close, resets, app start) */
} uno_boot_opts_t;

typedef struct {
    uint32_t boot_lo, boot_hi; /* where the bootloader lies (byte addresses, hi one past) */
    uint32_t opens;            /* times the port was opened */
    uint32_t dtr_resets;       /* resets by the emulated DTR capacitor (on open) */
    uint32_t watchdog_resets;  /* resets the chip's watchdog made (bootloader or application) */
    uint32_t app_starts;       /* jumps from the boot section into the application */
    uint64_t bytes_to_board;   /* bytes from the pty into the UART */
    uint64_t bytes_from_board; /* bytes from the UART out to the pty */
    uint64_t bytes_dropped;    /* UART output while the port was closed (no reader) */
    uint32_t app_bytes;        /* programmed application flash at the end (to the last non-0xFF) */
    double sim_s, wall_s;      /* simulated and wall-clock time of the run */
    double max_lag_ms;         /* the most the simulation fell behind the wall clock */
} uno_boot_stats_t;

/* Runs the simulated Uno, paced to the wall clock (the programs on the pty run in real time):
 * power-on, then the bootloader at every reset. The pty behaves as the Uno's USB-serial adapter:
 * opening it raises DTR, whose 100 nF capacitor resets the chip (MCUSR EXTRF, so optiboot waits
 * for avrdude); DTR drops at close unless the closer cleared HUPCL (as `hev monitor --no-reset`
 * does), and then the next open makes no reset edge. What the board sends while the port is closed
 * is dropped, as the adapter does. Flash written by SPM stays across resets (not across runs).
 * Returns 0 when the time is up or *stop was set, -1 with a reason in err (a bad image, no pty, the
 * core crashed). */
int uno_boot_run(const uno_boot_opts_t *o, uno_boot_stats_t *st, char *err, size_t err_len);

#endif

/* `hevlab uno sim`: a simulated Arduino Uno behind its bootloader on a pseudo-terminal, for make
 * flash and hev monitor without a board. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "host/cli/cli.h"
#include "host/util/host_error.h"
#include "sim/avr/uno_boot.h"

int cmd_uno(int argc, char **argv);

static const char uno_help[] =
    "usage: hevlab uno sim --boot BOOTLOADER.hex [--link PATH] [--seconds N]\n\n"
    "An ATmega328P at 16 MHz in simavr as an Uno has it: the reset vector in the 512-byte boot\n"
    "section (fuses BOOTSZ 11 + BOOTRST), BOOTLOADER.hex there (optiboot at 115200 baud, built "
    "from\n"
    "Debian's arduino-core-avr: docs/firmware.md), the application flash erased, the UART on a\n"
    "pseudo-terminal whose name is printed (--link PATH: also a symbolic link to it, removed at "
    "the\n"
    "end). Run in real time, so that avrdude (make flash BOARD=vcu PORT=PATH) and hevlab hev "
    "monitor\n"
    "--port PATH work against it as against a board:\n"
    "  opening the port resets the chip (the Uno's DTR capacitor: MCUSR EXTRF, the bootloader "
    "waits\n"
    "  for avrdude about 1 s, then its watchdog starts the application); closing it drops DTR,\n"
    "  unless the closer cleared HUPCL (hev monitor --no-reset): then the next open does not "
    "reset;\n"
    "  what the board sends while the port is closed is lost; avrdude's own DTR pulse cannot pass\n"
    "  a pseudo-terminal (the reset at open stands for it).\n"
    "Flash written through the bootloader stays across resets, not across runs. One line per "
    "event\n"
    "on stdout (port open/close, resets, application start), the totals at the end.\n"
    "  --boot FILE     the bootloader (Intel HEX), all of it in 0x7E00-0x7FFF\n"
    "  --link PATH     a symbolic link to the pseudo-terminal (replaced if it exists)\n"
    "  --seconds N     simulated seconds to run (default: until Ctrl-C or SIGTERM)\n"
    "Exit status: 0 stopped, 1 the simulation failed (the core crashed, no pty), 2 bad input (an\n"
    "option, a HEX file that is not Intel HEX or does not fit the boot section).\n";

static volatile sig_atomic_t uno_stop;

static void on_signal(int sig)
{
    (void)sig;
    uno_stop = 1;
}

int cmd_uno(int argc, char **argv)
{
    if (cli_wants_help(argc, argv) || argc < 2)
        return fputs(uno_help, stdout), argc < 2 ? EXIT_BAD_INPUT : EXIT_OK;
    if (strcmp(argv[1], "sim"))
        return cli_usage_error("uno: unknown subcommand '%s' (uno sim; hevlab uno --help)",
                               argv[1]);
    uno_boot_opts_t o = {.stop = &uno_stop, .log = stdout};
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--boot") && v)
            o.boot_hex = v, i++;
        else if (!strcmp(a, "--link") && v)
            o.link = v, i++;
        else if (!strcmp(a, "--seconds") && v) {
            if (!cli_parse_double(v, &o.seconds) || o.seconds <= 0 || o.seconds > 1e7)
                return cli_usage_error("uno sim: --seconds needs a number in (0, 1e7] (got '%s')",
                                       v);
            i++;
        } else
            return cli_usage_error("uno sim: unknown option or missing value '%s'", a);
    }
    if (!o.boot_hex)
        return cli_usage_error("uno sim: --boot BOOTLOADER.hex is required");
    struct sigaction sa = {.sa_handler = on_signal};
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    uno_boot_stats_t st;
    char err[400];
    int rc = uno_boot_run(&o, &st, err, sizeof err);
    if (rc != 0 && st.boot_hi == 0) /* the image was refused: nothing ran */
        return fprintf(stderr, "hevlab: uno sim: %s\n", err), EXIT_BAD_INPUT;
    printf("uno: %.1f s simulated in %.1f s (most behind the wall clock: %.1f ms); port opened %u "
           "times, %u DTR resets, %u watchdog resets, %u application starts; %llu B to the board, "
           "%llu B from it (%llu B lost while the port was closed); application flash %u B\n",
           st.sim_s, st.wall_s, st.max_lag_ms, st.opens, st.dtr_resets, st.watchdog_resets,
           st.app_starts, (unsigned long long)st.bytes_to_board,
           (unsigned long long)st.bytes_from_board, (unsigned long long)st.bytes_dropped,
           st.app_bytes);
    if (rc == 0)
        return EXIT_OK;
    fprintf(stderr, "hevlab: uno sim: %s\n", err);
    return EXIT_FAILURE_RUN;
}

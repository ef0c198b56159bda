/* A simulated Uno behind its bootloader, on a pseudo-terminal (see uno_boot.h). */
#include "sim/avr/uno_boot.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <stdbool.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_cycle_timers.h>
#include <sim_irq.h>

#include "sim/avr/fil_core.h"
#include "sim/avr/uno_boot_hex.h"

#define MCUSR_ADDR 0x54u /* MCUSR in data space: PORF 0x01, EXTRF 0x02, WDRF 0x08 */
#define MCUSR_PORF 0x01u
#define MCUSR_EXTRF 0x02u
#define UART_BYTE_CYCLES 1500u  /* simavr 1.6: 11 bits a byte at 115200 baud (1,496 cycles) */
#define SERVICE_CYCLES 16000u   /* the pty is polled and the run paced every 1 ms of AVR time */
#define PACE_SLACK_NS 2000000LL /* ahead of the wall clock by more than this: sleep */
#define QUEUE_BYTES 4096u

typedef struct {
    avr_t *avr;
    fil_core_t core;
    avr_irq_t *uart_in;
    uno_boot_stats_t *st;
    FILE *log;
    int master;
    bool port_open, dtr_held, uart_xoff;
    bool started; /* the application was entered since the last reset */
    bool parked;  /* ... and its flash is erased: nothing runs until a reset (see app_start) */
    uint8_t q[QUEUE_BYTES]; /* bytes from the pty waiting for the UART */
    uint32_t qh, qt;
    int64_t wall0_ns;
} uno_t;

static int64_t mono_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* simavr's own sleep paces each sleep of the core with usleep(); the run loop paces instead. */
static void no_sleep(avr_t *avr, avr_cycle_count_t how_long)
{
    (void)avr, (void)how_long;
}

static double sim_s(const uno_t *u)
{
    return (double)u->avr->cycle / FIL_F_CPU_HZ;
}

static void event(uno_t *u, const char *what)
{
    if (u->log) {
        fprintf(u->log, "uno: %9.3f s: %s\n", sim_s(u), what);
        fflush(u->log);
    }
}

/* One byte into the UART every byte time, held while simavr's RX FIFO is full. The timer also
 * bounds how far a sleeping core jumps, so the pty is served every 1 ms. */
static avr_cycle_count_t uart_feed(avr_t *avr, avr_cycle_count_t when, void *param)
{
    uno_t *u = param;
    (void)avr;
    if (u->qt != u->qh && !u->uart_xoff) {
        avr_raise_irq(u->uart_in, u->q[u->qt]);
        u->qt = (u->qt + 1u) % QUEUE_BYTES;
        u->st->bytes_to_board++;
    }
    return when + UART_BYTE_CYCLES;
}

static void on_uart_out(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    uno_t *u = param;
    uint8_t b = (uint8_t)value;
    if (!u->port_open || write(u->master, &b, 1) != 1)
        u->st->bytes_dropped++;
    else
        u->st->bytes_from_board++;
}

static void on_xoff(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq, (void)value;
    ((uno_t *)param)->uart_xoff = true;
}

static void on_xon(avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq, (void)value;
    ((uno_t *)param)->uart_xoff = false;
}

/* What simavr's reset forgets: its cycle timers (the UART feed) and the extint mode. */
static void after_reset(uno_t *u)
{
    fil_core_after_reset(&u->core);
    u->uart_xoff = false;
    avr_cycle_timer_register(u->avr, UART_BYTE_CYCLES, uart_feed, u);
}

/* The reset pin pulled low by the DTR capacitor: EXTRF, so the bootloader waits for a programmer.
 * Bytes still queued for the old session are lost with the chip's state. */
static void reset_external(uno_t *u)
{
    avr_reset(u->avr);
    u->avr->data[MCUSR_ADDR] |= MCUSR_EXTRF;
    u->qh = u->qt = 0;
    after_reset(u);
    u->started = u->parked = false;
    u->st->dtr_resets++;
}

static uint32_t app_bytes(const uno_t *u)
{
    uint32_t n = u->st->boot_lo;
    while (n > 0 && u->avr->flash[n - 1] == 0xFF)
        n--;
    return n;
}

/* The bootloader jumped to 0. An erased application (0xFFFF: SBRS r31,7) runs through to the
 * bootloader, which (MCUSR now 0) jumps to 0 again, for ever; optiboot's call into appStart never
 * returns, so each pass leaves 2 bytes on the stack: a real chip wraps SP around harmlessly,
 * simavr stops the core after 1,024 passes. Nothing observable happens, so the core is parked
 * (time goes on, no instruction runs) until the next reset. */
static void app_start(uno_t *u)
{
    u->started = true;
    u->st->app_starts++;
    uint32_t n = app_bytes(u);
    char what[128];
    if (n == 0) {
        u->parked = true;
        snprintf(what, sizeof what,
                 "the application flash is erased: the chip idles until a reset (flash it)");
    } else {
        snprintf(what, sizeof what, "application started (%lu B of flash programmed)",
                 (unsigned long)n);
    }
    event(u, what);
}

/* The pty: an open or a close of its other end (POLLHUP while nobody has it open), bytes in. */
static void serve_port(uno_t *u)
{
    struct pollfd p = {u->master, POLLIN, 0};
    if (poll(&p, 1, 0) < 0)
        return;
    bool open_now = !(p.revents & POLLHUP);
    if (open_now && !u->port_open) {
        u->port_open = true;
        u->st->opens++;
        if (u->dtr_held) {
            event(u, "port opened: DTR still high (HUPCL was cleared at the last close): no reset");
        } else {
            reset_external(u);
            event(u, "port opened: DTR reset (EXTRF): the bootloader runs");
        }
    } else if (!open_now && u->port_open) {
        struct termios t; /* on a pty master: the other end's settings */
        u->dtr_held = tcgetattr(u->master, &t) == 0 && !(t.c_cflag & HUPCL);
        u->port_open = false;
        event(u, u->dtr_held ? "port closed (HUPCL clear: DTR stays high)" : "port closed");
    }
    if (!u->port_open)
        return;
    for (;;) {
        uint8_t buf[256];
        ssize_t n = read(u->master, buf, sizeof buf);
        if (n <= 0)
            break;
        for (ssize_t i = 0; i < n; i++) {
            uint32_t next = (u->qh + 1u) % QUEUE_BYTES;
            if (next == u->qt)
                break; /* a real UART would overrun too */
            u->q[u->qh] = buf[i];
            u->qh = next;
        }
    }
}

static void pace(uno_t *u)
{
    int64_t sim_ns = (int64_t)((double)u->avr->cycle * 1e9 / FIL_F_CPU_HZ);
    int64_t ahead = sim_ns - (mono_ns() - u->wall0_ns);
    if (ahead > PACE_SLACK_NS) {
        struct timespec ts = {(time_t)(ahead / 1000000000LL), (long)(ahead % 1000000000LL)};
        nanosleep(&ts, NULL);
    } else if (-ahead * 1e-6 > u->st->max_lag_ms) {
        u->st->max_lag_ms = (double)-ahead * 1e-6;
    }
}

static int open_pty(uno_t *u, const char *link, char *err, size_t err_len)
{
    int slave;
    char name[128];
    if (openpty(&u->master, &slave, name, NULL, NULL) != 0)
        return snprintf(err, err_len, "openpty: %s", strerror(errno)), -1;
    struct termios t; /* raw from the start: no echo of the board's bytes back into its UART */
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    t.c_cflag |= HUPCL;
    tcsetattr(slave, TCSANOW, &t);
    close(slave);
    fcntl(u->master, F_SETFL, O_NONBLOCK);
    if (link) {
        unlink(link);
        if (symlink(name, link) != 0)
            return snprintf(err, err_len, "%s: cannot link to %s: %s", link, name, strerror(errno)),
                   -1;
    }
    if (u->log) {
        fprintf(u->log, "uno: serial port %s%s%s\n", name, link ? " = " : "", link ? link : "");
        fflush(u->log);
    }
    return 0;
}

static int load(uno_t *u, const char *boot_hex, char *err, size_t err_len)
{
    uint8_t image[UNO_FLASH_BYTES];
    memset(image, 0xFF, sizeof image);
    uno_hex_span_t span;
    if (uno_hex_read(boot_hex, image, UNO_FLASH_BYTES, &span, err, err_len))
        return -1;
    if (span.lo < UNO_BOOT_START)
        return snprintf(err, err_len,
                        "%s: the bootloader spans 0x%04lx-0x%04lx (%lu B) and does not fit the "
                        "512-byte boot section 0x%04x-0x7fff (BOOTSZ 11, the Uno's high fuse 0xDE)",
                        boot_hex, (unsigned long)span.lo, (unsigned long)span.hi - 1,
                        (unsigned long)(span.hi - span.lo), UNO_BOOT_START),
               -1;
    u->st->boot_lo = span.lo;
    u->st->boot_hi = span.hi;
    fil_quiet_logs();
    u->avr = avr_make_mcu_by_name("atmega328p");
    if (!u->avr)
        return snprintf(err, err_len, "simavr has no atmega328p"), -1;
    avr_init(u->avr);
    u->core = (fil_core_t){.avr = u->avr};
    u->avr->frequency = FIL_F_CPU_HZ;
    u->avr->vcc = u->avr->avcc = u->avr->aref = 5000;
    avr_loadcode(u->avr, image + UNO_BOOT_START, UNO_FLASH_BYTES - UNO_BOOT_START, UNO_BOOT_START);
    u->avr->codeend = UNO_FLASH_BYTES - 1u;
    u->avr->reset_pc = UNO_BOOT_START; /* BOOTRST */
    u->avr->sleep = no_sleep;
    uint32_t flags = 0; /* no poll-sleep, no stdio echo */
    avr_ioctl(u->avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_t *out, *xon, *xoff;
    if (!(u->uart_in =
              fil_core_irq(&u->core, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT, err, err_len)) ||
        !(out =
              fil_core_irq(&u->core, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT, err, err_len)) ||
        !(xon =
              fil_core_irq(&u->core, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON, err, err_len)) ||
        !(xoff =
              fil_core_irq(&u->core, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF, err, err_len)))
        return -1;
    avr_irq_register_notify(out, on_uart_out, u);
    avr_irq_register_notify(xon, on_xon, u);
    avr_irq_register_notify(xoff, on_xoff, u);
    avr_reset(u->avr); /* power-on: PORF, the bootloader starts the application at once */
    u->avr->data[MCUSR_ADDR] = MCUSR_PORF;
    after_reset(u);
    return 0;
}

static void finish(uno_t *u, const uno_boot_opts_t *o)
{
    if (u->avr) {
        u->st->app_bytes = app_bytes(u);
        u->st->sim_s = sim_s(u);
        u->core.avr = u->avr; /* no ELF image: fil_core_free frees the core and all its IRQs */
        fil_core_free(&u->core);
        u->avr = NULL;
    }
    u->st->wall_s = (double)(mono_ns() - u->wall0_ns) * 1e-9;
    if (u->master >= 0)
        close(u->master);
    if (o->link)
        unlink(o->link);
}

int uno_boot_run(const uno_boot_opts_t *o, uno_boot_stats_t *st, char *err, size_t err_len)
{
    memset(st, 0, sizeof *st);
    uno_t u;
    memset(&u, 0, sizeof u);
    u.st = st;
    u.log = o->log;
    u.master = -1;
    u.wall0_ns = mono_ns();
    int rc = load(&u, o->boot_hex, err, err_len);
    if (rc == 0)
        rc = open_pty(&u, o->link, err, err_len);
    avr_cycle_count_t end =
        o->seconds > 0 ? (avr_cycle_count_t)(o->seconds * FIL_F_CPU_HZ) : (avr_cycle_count_t)-1;
    avr_cycle_count_t next_service = 0;
    avr_flashaddr_t last_pc = rc == 0 ? u.avr->pc : 0;
    if (rc == 0) /* the wall clock starts at the chip's power-on time */
        u.wall0_ns = mono_ns() - (int64_t)(sim_s(&u) * 1e9);
    while (rc == 0 && !(o->stop && *o->stop) && u.avr->cycle < end) {
        if (u.parked) {
            u.avr->cycle += UART_BYTE_CYCLES; /* the chip spins through erased flash */
        } else {
            int state = avr_run(u.avr);
            if (state == cpu_Crashed || state == cpu_Done) {
                rc = snprintf(err, err_len, "the core stopped (state %d) at %.3f s, pc 0x%04lx",
                              state, sim_s(&u), (unsigned long)u.avr->pc);
                break;
            }
            avr_flashaddr_t pc = u.avr->pc;
            if (pc == u.avr->reset_pc && last_pc != pc && last_pc + 2u != pc) {
                /* a reset the harness did not make: the watchdog's (simavr sets WDRF) */
                st->watchdog_resets++;
                after_reset(&u);
                u.started = false;
                char what[96];
                snprintf(what, sizeof what, "watchdog reset (MCUSR 0x%02x)",
                         u.avr->data[MCUSR_ADDR]);
                event(&u, what);
            }
            if (pc < st->boot_lo && !u.started)
                app_start(&u);
            last_pc = pc;
        }
        if (u.avr->cycle >= next_service) {
            uint64_t resets = st->dtr_resets;
            serve_port(&u);
            if (st->dtr_resets != resets)
                last_pc = 0; /* our reset: not counted as the watchdog's */
            pace(&u);
            next_service = u.avr->cycle + SERVICE_CYCLES;
        }
    }
    finish(&u, o);
    return rc ? -1 : 0;
}

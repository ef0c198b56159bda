/* Host side of the PC <-> VCU serial link (see serial_link.h). */
#include "host/link/serial_link.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

static speed_t baud_code(uint32_t baud)
{
    switch (baud) {
    case 9600:
        return B9600;
    case 19200:
        return B19200;
    case 38400:
        return B38400;
    case 57600:
        return B57600;
    case 115200:
        return B115200;
    case 230400:
        return B230400;
    default:
        return B0;
    }
}

int serial_link_baud_supported(uint32_t baud)
{
    return baud_code(baud) != B0;
}

int serial_link_open(serial_link_t *l, const char *port, uint32_t baud, char *err, int err_len)
{
    memset(l, 0, sizeof *l);
    frame_decoder_init(&l->dec);
    l->rx_len = l->rx_pos = 0;
    l->fd = -1;
    if (!serial_link_baud_supported(baud)) {
        snprintf(err, (size_t)err_len,
                 "%s: unsupported baud rate %lu (9600, 19200, 38400, 57600, "
                 "115200 or 230400)",
                 port, (unsigned long)baud);
        return -1;
    }
    l->fd = open(port, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (l->fd < 0) {
        snprintf(err, (size_t)err_len, "%s: %s", port, strerror(errno));
        return -1;
    }
    /* A regular file or a pipe would take the frames and answer nothing (or old bytes). */
    struct termios t;
    if (!isatty(l->fd) || tcgetattr(l->fd, &t) != 0) {
        snprintf(err, (size_t)err_len, "%s: not a serial port (a terminal or pseudo-terminal)",
                 port);
        serial_link_close(l);
        return -1;
    }
    cfmakeraw(&t);
    cfsetispeed(&t, baud_code(baud));
    cfsetospeed(&t, baud_code(baud));
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= (tcflag_t)~CRTSCTS;
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (tcsetattr(l->fd, TCSANOW, &t) != 0) {
        snprintf(err, (size_t)err_len, "%s: cannot set raw mode: %s", port, strerror(errno));
        serial_link_close(l);
        return -1;
    }
    /* What the board sent before we opened the port is old: a monitor prints only fresh frames. */
    tcflush(l->fd, TCIFLUSH);
    return 0;
}

const char *serial_link_io_error(const serial_link_t *l)
{
    return l->io_errno ? strerror(l->io_errno) : "port closed";
}

void serial_link_close(serial_link_t *l)
{
    if (l->fd >= 0)
        close(l->fd);
    l->fd = -1;
}

static int send_bytes(serial_link_t *l, const uint8_t *buf, size_t n);

int serial_link_send(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, l->tx_seq++, payload, len);
    return send_bytes(l, buf, n);
}

static long now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (long)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

int serial_link_recv(serial_link_t *l, frame_t *out, int timeout_ms)
{
    long end = now_ms() + timeout_ms;
    for (;;) {
        bool got = frame_decoder_poll(&l->dec, out);
        while (!got && l->rx_pos < l->rx_len) { /* one byte, then poll: no frame is pushed out */
            frame_decoder_push(&l->dec, l->rx[l->rx_pos++]);
            got = frame_decoder_poll(&l->dec, out);
        }
        if (got) {
            if (out->id == MSG_INFO)
                l->have_seq = 0; /* the board (re)booted */
            if (l->have_seq && (uint8_t)(l->last_seq + 1u) != out->seq)
                l->seq_gaps++;
            l->have_seq = 1;
            l->last_seq = out->seq;
            return 1;
        }
        long left = end - now_ms();
        if (left <= 0)
            return 0;
        struct pollfd p = {l->fd, POLLIN, 0};
        int r = poll(&p, 1, (int)left);
        if (r < 0 && errno != EINTR) {
            l->io_errno = errno;
            return -1;
        }
        if (r <= 0)
            continue;
        ssize_t n = read(l->fd, l->rx, sizeof l->rx);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
            l->io_errno = n == 0 ? 0 : errno;
            return -1;
        }
        l->rx_pos = 0;
        l->rx_len = n > 0 ? (size_t)n : 0u;
    }
}

static int send_bytes(serial_link_t *l, const uint8_t *buf, size_t n)
{
    size_t off = 0;
    while (off < n) {
        ssize_t w = write(l->fd, buf + off, n - off);
        if (w < 0 && errno != EAGAIN && errno != EINTR) {
            l->io_errno = errno;
            return -1;
        }
        if (w < 0) {
            struct pollfd p = {l->fd, POLLOUT, 0};
            poll(&p, 1, 100);
            continue;
        }
        off += (size_t)w;
    }
    return 0;
}

int serial_link_command(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len,
                        int timeout_ms, void (*on_other)(void *ctx, const frame_t *f), void *ctx)
{
    return serial_link_command_tries(l, id, payload, len, timeout_ms, 1, NULL, on_other, ctx);
}

int serial_link_command_tries(serial_link_t *l, uint8_t id, const uint8_t *payload, uint8_t len,
                              int attempt_ms, int tries, int *sent,
                              void (*on_other)(void *ctx, const frame_t *f), void *ctx)
{
    uint8_t buf[FRAME_MAX_BYTES];
    size_t n = frame_encode(buf, sizeof buf, id, l->tx_seq++, payload, len);
    if (sent)
        *sent = 0;
    for (int k = 0; k < tries; k++) {
        if (send_bytes(l, buf, n) != 0)
            return SERIAL_LINK_IO_ERROR;
        if (sent)
            (*sent)++;
        long end = now_ms() + attempt_ms;
        for (;;) {
            long left = end - now_ms();
            if (left <= 0)
                break;
            frame_t f;
            int r = serial_link_recv(l, &f, (int)left);
            if (r < 0)
                return SERIAL_LINK_IO_ERROR;
            if (r == 0)
                break;
            msg_ack_t a;
            if (f.id == MSG_ACK && msg_unpack_ack(f.payload, f.len, &a) && a.acked_id == id)
                return a.status;
            if (on_other)
                on_other(ctx, &f);
        }
    }
    return SERIAL_LINK_TIMEOUT;
}

int serial_link_wait_boot(serial_link_t *l, int timeout_ms,
                          void (*on_other)(void *ctx, const frame_t *f), void *ctx)
{
    long end = now_ms() + timeout_ms, first_telemetry = -1;
    for (;;) {
        long left = end - now_ms();
        if (left <= 0)
            return 0;
        frame_t f;
        int r = serial_link_recv(l, &f, (int)left);
        if (r < 0)
            return -1;
        if (r == 0)
            return 0;
        if (on_other)
            on_other(ctx, &f);
        if (f.id == MSG_INFO)
            return SERIAL_LINK_BOOT_INFO;
        if (f.id ==
            MSG_TELEMETRY) { /* one frame could still be in the adapter from before the reset */
            long t = now_ms();
            if (first_telemetry < 0)
                first_telemetry = t;
            else if (t - first_telemetry >= SERIAL_LINK_RUNNING_MS)
                return SERIAL_LINK_BOOT_RUNNING;
        }
    }
}

int serial_link_keep_dtr(serial_link_t *l)
{
    struct termios t;
    if (tcgetattr(l->fd, &t) != 0)
        return -1;
    t.c_cflag &= (tcflag_t)~HUPCL;
    return tcsetattr(l->fd, TCSANOW, &t);
}

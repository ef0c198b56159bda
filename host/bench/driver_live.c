/* Live driver input: a reader thread (stream lines or terminal keys) -> queue -> the tick. */
#include "host/bench/driver_live.h"

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/util/decimal.h"

#define READER_POLL_MS 50

/* ---- the terminal: raw mode, restored on every way out ---- */

static const struct termios *restore_termios; /* the one terminal in raw mode, or NULL */
static int restore_fd = -1;

static void restore_terminal(void)
{
    if (restore_termios)
        tcsetattr(restore_fd, TCSANOW, restore_termios); /* async-signal-safe */
}

static void on_fatal(int sig)
{
    restore_terminal();
    signal(sig, SIG_DFL);
    raise(sig);
}

static int raw_mode(driver_live_t *d, char *err, size_t err_len)
{
    if (!isatty(d->fd)) {
        snprintf(err, err_len,
                 "--driver keys needs a terminal on stdin (use --driver stdin for "
                 "a stream of lines)");
        return -1;
    }
    if (tcgetattr(d->fd, &d->saved)) {
        snprintf(err, err_len, "--driver keys: cannot read the terminal's mode (%s)",
                 strerror(errno));
        return -1;
    }
    struct termios t = d->saved;
    t.c_lflag &= ~(tcflag_t)(ICANON | ECHO); /* ISIG kept: Ctrl-C is SIGINT, an E-stop */
    t.c_cc[VMIN] = 1;
    t.c_cc[VTIME] = 0;
    if (tcsetattr(d->fd, TCSANOW, &t)) {
        snprintf(err, err_len, "--driver keys: cannot set the terminal's mode (%s)",
                 strerror(errno));
        return -1;
    }
    d->raw = true;
    restore_fd = d->fd;
    restore_termios = &d->saved;
    static bool hooked;
    if (!hooked) {
        hooked = true;
        atexit(restore_terminal);
        static const int fatal[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGQUIT};
        for (size_t i = 0; i < sizeof fatal / sizeof fatal[0]; i++) {
            struct sigaction sa = {.sa_handler = on_fatal};
            sigemptyset(&sa.sa_mask);
            sigaction(fatal[i], &sa, NULL);
        }
        /* Ctrl-Z would stop the loop with the terminal raw; the drives' timeouts stop them
         * anyway, so the stop key is ignored for the run */
        signal(SIGTSTP, SIG_IGN);
    }
    return 0;
}

/* ---- reader side ---- */

static void nap_us(long us)
{
    struct timespec ts = {.tv_sec = 0, .tv_nsec = us * 1000};
    nanosleep(&ts, NULL);
}

/* Waits while the queue is full (the reader may wait: a timed script ahead of the run fills it). */
static void push(driver_live_t *d, const driver_live_update_t *u)
{
    uint32_t head = d->head;
    while (head - __atomic_load_n(&d->tail, __ATOMIC_ACQUIRE) >= DRIVER_LIVE_QUEUE)
        if (__atomic_load_n(&d->done, __ATOMIC_ACQUIRE))
            return;
        else
            nap_us(1000);
    d->q[head % DRIVER_LIVE_QUEUE] = *u;
    __atomic_store_n(&d->head, head + 1, __ATOMIC_RELEASE);
}

static void bad_input(driver_live_t *d, const char *what)
{
    bench_estop_request(d->estop, "live input: stdin line %lu: %s", d->line, what);
    __atomic_store_n(&d->eof, 1, __ATOMIC_RELEASE);
}

static const char *skip_blanks(const char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r')
        s++;
    return s;
}

/* A pedal value 0..1 after the command word; the rest of the line must be blank. */
static int pedal_value(const char *cmd, const char *s, float *out, char *err, size_t err_len)
{
    double x;
    const char *end = decimal_parse(s, &x);
    if (!end) {
        snprintf(err, err_len, "%s needs a value from 0 to 1 ('%s X')", cmd, cmd);
        return -1;
    }
    end = skip_blanks(end);
    if (*end && *end != '#') {
        snprintf(err, err_len, "unexpected '%.40s' after %s's value", end, cmd);
        return -1;
    }
    if (!(x >= 0.0 && x <= 1.0)) {
        snprintf(err, err_len, "%s %g is outside 0 to 1 (the pedal's travel)", cmd, x);
        return -1;
    }
    *out = (float)x;
    return 0;
}

int driver_live_parse_line(const char *line, driver_live_update_t *u, char *err, size_t err_len)
{
    *u = (driver_live_update_t){.t_s = -1.0, .accel = -1.0f, .brake = -1.0f};
    const char *s = skip_blanks(line);
    if (!*s || *s == '#')
        return 1;
    double t;
    const char *after = decimal_parse(s, &t);
    if (after && (*after == ' ' || *after == '\t')) {
        if (!(t >= 0.0) || t > 1e6) {
            snprintf(err, err_len, "time %g s is outside 0 to 1e6", t);
            return -1;
        }
        u->t_s = t;
        s = skip_blanks(after);
    }
    size_t n = strcspn(s, " \t\r#");
    const char *rest = skip_blanks(s + n);
    if (n == 5 && !strncmp(s, "accel", 5))
        return pedal_value("accel", rest, &u->accel, err, err_len);
    if (n == 5 && !strncmp(s, "brake", 5))
        return pedal_value("brake", rest, &u->brake, err, err_len);
    bool release = n == 7 && !strncmp(s, "release", 7);
    bool estop = n == 5 && !strncmp(s, "estop", 5);
    if (!release && !estop) {
        char word[41];
        size_t k = 0;
        for (size_t i = 0; i < n && k < sizeof word - 1; i++)
            word[k++] = s[i] >= ' ' && s[i] < 127 ? s[i] : '?';
        word[k] = '\0';
        if (!n)
            snprintf(err, err_len, "a time alone, no command (accel X, brake X, release, estop)");
        else
            snprintf(err, err_len, "unknown command '%s' (accel X, brake X, release, estop)", word);
        return -1;
    }
    if (*rest && *rest != '#') {
        snprintf(err, err_len, "unexpected '%.40s' after %s", rest, release ? "release" : "estop");
        return -1;
    }
    if (release)
        u->accel = u->brake = 0.0f;
    u->estop = estop;
    return 0;
}

/* One whole stream line: parsed, checked against the run, queued. false: the reader stops. */
static bool stream_line(driver_live_t *d, const char *text)
{
    d->line++;
    char err[200];
    driver_live_update_t u;
    int rc = driver_live_parse_line(text, &u, err, sizeof err);
    if (rc == 1)
        return true;
    if (rc < 0) {
        bad_input(d, err);
        return false;
    }
    if (d->lockstep && u.t_s < 0.0) {
        bad_input(d, "a lockstep run needs a time on every line ('T accel X': T in s of bench "
                     "time)");
        return false;
    }
    if (u.t_s >= 0.0) {
        if (u.t_s < d->line_t_s) {
            snprintf(err, sizeof err, "time %g s is before the previous line's %g s", u.t_s,
                     d->line_t_s);
            bad_input(d, err);
            return false;
        }
        d->line_t_s = u.t_s;
    }
    u.line = d->line;
    push(d, &u);
    return true;
}

static void say_silences(driver_live_t *d)
{
    int n = __atomic_load_n(&d->silences, __ATOMIC_ACQUIRE);
    for (; d->said < n; d->said++) {
        fprintf(d->msg,
                "%shevlab: bench run: live input silent for %.1f s at t = %.2f s: accelerator "
                "released, braking gently to a standstill (%.0f %% brake pedal) until the input "
                "is back\n",
                d->kind == DRIVER_LIVE_KEYS ? "\r\n" : "", d->deadman_s, d->silent_t_s[d->said % 8],
                100.0 * DRIVER_LIVE_DEADMAN_BRAKE);
        fflush(d->msg);
    }
}

static void key_status(driver_live_t *d)
{
    fprintf(d->msg, "\r  live: accelerator %3.0f %%, brake %3.0f %%  ", 100.0 * d->key_accel,
            100.0 * d->key_brake);
    fflush(d->msg);
}

/* Keys: up/w/+ accelerator +10 % (brake off), down/s/- brake +10 % (accelerator off), 0-9
 * accelerator 0-90 %, space releases both, '.' keeps them (for the dead-man), e/q E-stop. */
static bool key(driver_live_t *d, const unsigned char *b, size_t n, size_t *used)
{
    *used = 1;
    int k = b[0];
    if (k == 0x1b) { /* ESC [ A / ESC O A: the arrows */
        if (n < 3 || (b[1] != '[' && b[1] != 'O'))
            return true;
        *used = 3;
        k = b[2] == 'A' ? 'w' : b[2] == 'B' ? 's' : 0;
    }
    float a = d->key_accel, br = d->key_brake;
    if (k == 'w' || k == '+') {
        a = a + DRIVER_LIVE_KEY_STEP > 1.0f ? 1.0f : a + DRIVER_LIVE_KEY_STEP;
        br = 0.0f;
    } else if (k == 's' || k == '-') {
        br = br + DRIVER_LIVE_KEY_STEP > 1.0f ? 1.0f : br + DRIVER_LIVE_KEY_STEP;
        a = 0.0f;
    } else if (k >= '0' && k <= '9') {
        a = (float)(k - '0') / 10.0f;
        br = 0.0f;
    } else if (k == ' ') {
        a = br = 0.0f;
    } else if (k == 'e' || k == 'E' || k == 'q' || k == 'Q') {
        bench_estop_request(d->estop, "key '%c'", k);
        fprintf(d->msg, "\r\nhevlab: bench run: E-stop key '%c'\n", k);
        return false;
    } else if (k != '.') {
        return true; /* not a key of the run */
    }
    d->key_accel = a;
    d->key_brake = br;
    push(d, &(driver_live_update_t){.t_s = -1.0, .accel = a, .brake = br});
    key_status(d);
    return true;
}

static void *reader(void *arg)
{
    driver_live_t *d = arg;
    char buf[DRIVER_LIVE_LINE_MAX + 1];
    size_t len = 0;
    bool reading = true;
    if (d->kind == DRIVER_LIVE_KEYS) {
        fprintf(d->msg, "live keys: up/down (w/s) accelerator/brake 10 %% steps, 0-9 "
                        "accelerator 0-90 %%, space release, '.' hold, e E-stop\n");
        key_status(d);
    }
    while (!__atomic_load_n(&d->done, __ATOMIC_ACQUIRE)) {
        say_silences(d);
        if (!reading) {
            nap_us(READER_POLL_MS * 1000);
            continue;
        }
        struct pollfd p = {.fd = d->fd, .events = POLLIN};
        int pr = poll(&p, 1, READER_POLL_MS);
        if (pr < 0 && errno == EINTR)
            continue;
        if (pr == 0)
            continue;
        ssize_t got = pr < 0 ? -1 : read(d->fd, buf + len, sizeof buf - 1 - len);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0) {
            if (got < 0 || pr < 0) {
                char why[120];
                snprintf(why, sizeof why, "read failed (%s)", strerror(errno));
                bad_input(d, why);
            } else if (d->kind == DRIVER_LIVE_STREAM && len) {
                buf[len] = '\0'; /* a last line without its newline */
                stream_line(d, buf);
            }
            __atomic_store_n(&d->eof, 1, __ATOMIC_RELEASE);
            reading = false;
            continue;
        }
        len += (size_t)got;
        if (d->kind == DRIVER_LIVE_KEYS) {
            size_t i = 0, used;
            while (i < len && reading) {
                reading = key(d, (unsigned char *)buf + i, len - i, &used);
                i += used;
            }
            len = 0;
            if (!reading)
                __atomic_store_n(&d->eof, 1, __ATOMIC_RELEASE);
            continue;
        }
        char *start = buf, *nl;
        while (reading && (nl = memchr(start, '\n', (size_t)(buf + len - start)))) {
            *nl = '\0';
            reading = stream_line(d, start);
            start = nl + 1;
        }
        len = (size_t)(buf + len - start);
        memmove(buf, start, len);
        if (reading && len >= DRIVER_LIVE_LINE_MAX) {
            d->line++;
            char why[80];
            snprintf(why, sizeof why, "longer than %u characters", DRIVER_LIVE_LINE_MAX);
            bad_input(d, why);
            reading = false;
        }
    }
    say_silences(d);
    return NULL;
}

/* ---- the tick side ---- */

static void apply(driver_live_t *d, const driver_live_update_t *u, double t_s)
{
    if (u->accel >= 0.0f)
        d->accel = u->accel;
    if (u->brake >= 0.0f)
        d->brake = u->brake;
    if (u->estop)
        bench_estop_request(d->estop, "estop on stdin line %lu (bench time %.3f s)", u->line, t_s);
    d->last_s = u->t_s >= 0.0 ? u->t_s : t_s;
    d->silent = false;
}

/* Applies the queued updates due by t; true when the queue still holds a later one. */
static bool take_due(driver_live_t *d, double t_s)
{
    uint32_t tail = d->tail;
    uint32_t head = __atomic_load_n(&d->head, __ATOMIC_ACQUIRE);
    for (; tail != head; tail++) {
        const driver_live_update_t *u = &d->q[tail % DRIVER_LIVE_QUEUE];
        if (u->t_s > t_s + 1e-9)
            break;
        apply(d, u, t_s);
    }
    __atomic_store_n(&d->tail, tail, __ATOMIC_RELEASE);
    return tail != head;
}

float driver_live_demand_nm(void *ctx, float t_s, float dt_s, float speed_mps)
{
    driver_live_t *d = ctx;
    (void)dt_s;
    double t = (double)t_s;
    for (;;) {
        bool later = take_due(d, t);
        if (!d->lockstep || later)
            break;
        /* an E-stop (or a signal's) is taken at the next tick: do not wait for the stream */
        if (bench_estop_cause(d->estop) || (d->signal && *d->signal))
            break;
        if (__atomic_load_n(&d->eof, __ATOMIC_ACQUIRE)) {
            take_due(d, t); /* what the reader queued before it stopped */
            break;
        }
        nap_us(50); /* lockstep: the stream is the pace */
    }
    if (!d->silent && t - d->last_s > d->deadman_s + 1e-9) {
        d->silent = true;
        d->silent_t_s[d->silences % 8] = t;
        if (!d->silences)
            d->first_silent_t_s = t;
        d->accel = 0.0f;
        d->brake = 0.0f;
        __atomic_add_fetch(&d->silences, 1, __ATOMIC_RELEASE);
    }
    if (d->silent) /* brake gently while the car moves; at a standstill there is nothing to stop */
        return speed_mps > DRIVER_LIVE_DEADMAN_MOVING_MPS
                   ? -DRIVER_LIVE_DEADMAN_BRAKE * d->brake_max_nm
                   : 0.0f;
    return d->accel * d->accel_max_nm - d->brake * d->brake_max_nm;
}

int driver_live_start(driver_live_t *d, driver_live_kind_t kind, int fd, bool lockstep,
                      float torque_max_nm, uint32_t deadman_ms, bench_estop_t *estop, FILE *msg,
                      char *err, size_t err_len)
{
    memset(d, 0, sizeof *d);
    d->kind = kind;
    d->fd = fd;
    d->lockstep = lockstep;
    d->accel_max_nm = torque_max_nm;
    d->brake_max_nm = 4.0f * torque_max_nm;
    if (!deadman_ms)
        deadman_ms =
            kind == DRIVER_LIVE_KEYS ? DRIVER_LIVE_DEADMAN_MS_KEYS : DRIVER_LIVE_DEADMAN_MS_STREAM;
    d->deadman_s = deadman_ms / 1000.0;
    d->estop = estop;
    d->msg = msg;
    if (kind == DRIVER_LIVE_KEYS) {
        if (lockstep) {
            snprintf(err, err_len,
                     "--driver keys needs a real-time run (--realtime with "
                     "--drives sim, or drives on a bus)");
            return -1;
        }
        if (raw_mode(d, err, err_len))
            return -1;
    }
    int rc = pthread_create(&d->thread, NULL, reader, d);
    if (rc) {
        snprintf(err, err_len, "live input: cannot start its thread (%s)", strerror(rc));
        driver_live_stop(d);
        return -1;
    }
    d->running = true;
    return 0;
}

void driver_live_bind(driver_live_t *d, driver_if_t *out)
{
    *out = (driver_if_t){.ctx = d,
                         .name = d->kind == DRIVER_LIVE_KEYS ? "keys" : "stdin",
                         .demand_nm = driver_live_demand_nm};
}

void driver_live_stop(driver_live_t *d)
{
    if (d->running) {
        __atomic_store_n(&d->done, 1, __ATOMIC_RELEASE);
        pthread_join(d->thread, NULL);
        d->running = false;
    }
    if (d->raw) {
        if (d->kind == DRIVER_LIVE_KEYS)
            fputs("\r\n", d->msg);
        tcsetattr(d->fd, TCSANOW, &d->saved);
        restore_termios = NULL;
        d->raw = false;
    }
}

/* Benchmark: CAN seam cost per frame sent and received (mem:, udp:, socketcan: when there is one),
 * the udp codec alone, and frames/s carried between two processes on udp: without loss. Wall
 * clock figures for docs/performance.md; nothing here is a pass/fail gate. udp: runs inside a
 * private network namespace (re-executed under `unshare -n` when root), so nothing leaves. */
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "host/can/can_bus.h"
#include "host/can/can_udp_codec.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static can_bus_t *open_or_die(const char *uri, int rcvbuf, unsigned mem_queue)
{
    can_bus_options_t o = can_bus_options_default();
    o.rcvbuf_bytes = rcvbuf;
    if (mem_queue)
        o.mem_queue_frames = mem_queue;
    can_bus_t *b;
    char err[256];
    if (can_bus_open(&b, uri, &o, err, sizeof err) != 0) {
        fprintf(stderr, "bench_can: %s\n", err);
        return NULL;
    }
    return b;
}

static can_frame_t seq_frame(unsigned i)
{
    can_frame_t f = {.id = 0x181, .dlc = 8};
    memcpy(f.data, &i, sizeof i);
    return f;
}

/* Send `batch` frames from a, receive them at b, best of several rounds: ns per send, per recv. */
static int per_frame(const char *label, const char *uri, unsigned batch, int rounds)
{
    can_bus_t *a = open_or_die(uri, 1 << 22, batch), *b = open_or_die(uri, 1 << 22, batch);
    if (!a || !b)
        return 1;
    double best_send = 1e9, best_recv = 1e9;
    unsigned lost = 0;
    for (int r = 0; r < rounds; r++) {
        double t0 = now_s();
        for (unsigned i = 0; i < batch; i++) {
            can_frame_t f = seq_frame(i);
            while (can_bus_send(a, &f) == CAN_BUS_AGAIN)
                ;
        }
        double t1 = now_s();
        unsigned got = 0;
        double idle_since = now_s();
        double recv_s = 0;
        while (got < batch && now_s() - idle_since < 0.2) {
            can_frame_t f;
            double u0 = now_s();
            int rc = can_bus_recv(b, &f);
            if (rc == CAN_BUS_OK) {
                recv_s += now_s() - u0;
                got++;
                idle_since = now_s();
            } else {
                struct pollfd p = {can_bus_fd(b), POLLIN, 0};
                poll(&p, 1, 10);
            }
        }
        lost += batch - got;
        double s = (t1 - t0) / batch, v = got ? recv_s / got : 0;
        if (s < best_send)
            best_send = s;
        if (got && v < best_recv)
            best_recv = v;
    }
    printf("%-10s send %7.0f ns/frame, recv %7.0f ns/frame (best of %d rounds of %u; %u lost)\n",
           label, best_send * 1e9, best_recv * 1e9, rounds, batch, lost);
    can_bus_close(a);
    can_bus_close(b);
    return 0;
}

static void codec(void)
{
    can_udp_decoder_t *d = can_udp_decoder_new();
    uint8_t buf[CAN_UDP_DATAGRAM_MAX];
    can_frame_t f = seq_frame(7), g;
    size_t n = 0;
    const int N = 200000;
    double t0 = now_s();
    for (int i = 0; i < N; i++) {
        f.data[0] = (uint8_t)i;
        n = can_udp_encode(&f, 1.0, buf, sizeof buf);
    }
    double t1 = now_s();
    char err[160];
    unsigned ok = 0;
    for (int i = 0; i < N; i++)
        ok += can_udp_decode(d, buf, n, &g, err, sizeof err) == 0;
    double t2 = now_s();
    printf(
        "udp codec  encode %5.0f ns, decode %5.0f ns per frame (%zu-byte datagram, %u decoded)\n",
        (t1 - t0) / N * 1e9, (t2 - t1) / N * 1e9, n, ok);
    can_udp_decoder_free(d);
}

/* One paced run: a child process receives, this one sends `rate` frames/s for `seconds`. Returns
 * the frames lost (sent - received), -1 on a set-up failure; *achieved the send rate reached. */
static long two_process_run(const char *uri, double rate, double seconds, double *achieved)
{
    int to_parent[2];
    if (pipe(to_parent) != 0)
        return -1;
    pid_t pid = fork();
    if (pid == 0) {
        close(to_parent[0]);
        can_bus_t *b = open_or_die(uri, 1 << 22, 0);
        if (!b)
            _exit(1);
        long got = 0, bad_order = 0;
        unsigned expect = 0;
        if (write(to_parent[1], "R", 1) != 1)
            _exit(1);
        double idle_since = now_s();
        while (now_s() - idle_since < 0.5 || got == 0) {
            struct pollfd p = {can_bus_fd(b), POLLIN, 0};
            poll(&p, 1, 50);
            can_frame_t f;
            while (can_bus_recv(b, &f) == CAN_BUS_OK) {
                unsigned i;
                memcpy(&i, f.data, sizeof i);
                bad_order += i != expect;
                expect = i + 1;
                got++;
                idle_since = now_s();
            }
            if (now_s() - idle_since > 5)
                break;
        }
        long r[2] = {got, bad_order};
        if (write(to_parent[1], r, sizeof r) != (ssize_t)sizeof r)
            _exit(1);
        can_bus_close(b);
        _exit(0);
    }
    close(to_parent[1]);
    char c;
    if (read(to_parent[0], &c, 1) != 1)
        return -1;
    usleep(50000);
    can_bus_t *a = open_or_die(uri, 0, 0);
    if (!a)
        return -1;
    unsigned total = (unsigned)(rate * seconds + 0.5);
    double t0 = now_s();
    for (unsigned i = 0; i < total; i++) {
        if (rate < 1e12) {
            double due = t0 + i / rate;
            while (now_s() < due)
                ;
        }
        can_frame_t f = seq_frame(i);
        while (can_bus_send(a, &f) == CAN_BUS_AGAIN)
            ;
    }
    *achieved = total / (now_s() - t0);
    long r[2] = {0, 0};
    ssize_t n = read(to_parent[0], r, sizeof r);
    close(to_parent[0]);
    int st;
    waitpid(pid, &st, 0);
    can_bus_close(a);
    if (n != (ssize_t)sizeof r)
        return -1;
    return (long)total - r[0];
}

static void two_process(const char *uri)
{
    static const double rates[] = {1000, 5000, 10000, 20000, 50000, 1e12};
    double best = 0;
    long lost_total = 0;
    for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++) {
        double achieved = 0;
        bool unpaced = rates[i] >= 1e12;
        /* paced runs last 1 s; the unpaced one sends 30,000 frames as fast as it can */
        long lost =
            two_process_run(uri, unpaced ? 1e12 : rates[i], unpaced ? 3e-8 : 1.0, &achieved);
        if (unpaced)
            printf("two processes on %s: unpaced burst of 30000: %6.0f frames/s sent, %ld lost\n",
                   uri, achieved, lost);
        else
            printf("two processes on %s: %6.0f frames/s asked, %6.0f sent, %ld lost\n", uri,
                   rates[i], achieved, lost);
        if (lost == 0 && achieved > best)
            best = achieved;
        lost_total += lost != 0;
    }
    printf(
        "two processes on %s: loss-free at every rate tried up to %.0f frames/s%s (4 MiB receive "
        "buffer; the sender's own cost is the limit)\n",
        uri, best, lost_total ? " (some runs lost frames: see above)" : "");
}

static int udp_inside_namespace(void)
{
    if (system("ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev "
               "lo") != 0) {
        fprintf(stderr, "bench_can: could not set up multicast on lo\n");
        return 1;
    }
    int rc = per_frame("udp", "udp:ipv4", 200, 20);
    codec();
    two_process("udp:ipv4");
    return rc;
}

int main(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "--udp-in-netns"))
        return udp_inside_namespace();
    int rc = per_frame("mem", "mem:bench", 1000, 50);
    can_bus_t *sc = NULL;
    char err[256];
    if (can_bus_open(&sc, "socketcan:vcan0", NULL, err, sizeof err) == 0) {
        can_bus_close(sc);
        rc |= per_frame("socketcan", "socketcan:vcan0", 200, 20);
    } else {
        printf("socketcan  not measured here: %s (tests/socketcan measures it in qemu)\n", err);
    }
    if (geteuid() != 0) {
        printf(
            "udp        not measured: needs root for a private network namespace (unshare -n)\n");
        return rc;
    }
    fflush(stdout);
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "unshare -n %s --udp-in-netns", argv[0]);
    if (system(cmd) != 0) {
        printf("udp        failed inside `unshare -n`\n");
        rc = 1;
    }
    return rc;
}

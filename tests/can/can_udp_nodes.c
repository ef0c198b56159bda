/* Checks of the udp: bus that need two nodes in one process (own-frame filter, receive-own, kernel
 * drop counts): run by tests/cli/can_bus.sh inside its private network namespace; prints
 * "ok - name" / "not ok - name" lines. Usage: can_udp_nodes URI */
#include <poll.h>
#include <stdio.h>
#include <string.h>

#include "host/can/can_bus.h"

static int failures;

static void check(bool cond, const char *name, const char *detail)
{
    printf("%s - udp nodes: %s%s%s\n", cond ? "ok" : "not ok", name, cond ? "" : ": ",
           cond ? "" : detail);
    failures += !cond;
}

static can_bus_t *node(const char *uri, bool own, int rcvbuf)
{
    can_bus_options_t o = can_bus_options_default();
    o.receive_own = own;
    o.rcvbuf_bytes = rcvbuf;
    can_bus_t *b = NULL;
    char err[256];
    if (can_bus_open(&b, uri, &o, err, sizeof err) != 0) {
        printf("not ok - udp nodes: open %s: %s\n", uri, err);
        failures++;
    }
    return b;
}

/* Reads every frame that arrives within wait_ms of the last one. */
static unsigned drain(can_bus_t *b, int wait_ms, can_frame_t *first, unsigned *in_order)
{
    unsigned n = 0;
    *in_order = 1;
    struct pollfd p = {can_bus_fd(b), POLLIN, 0};
    while (poll(&p, 1, wait_ms) == 1) {
        can_frame_t f;
        while (can_bus_recv(b, &f) == CAN_BUS_OK) {
            if (n == 0 && first)
                *first = f;
            if (f.dlc != 4 || f.data[0] != (uint8_t)n || f.data[1] != (uint8_t)(n >> 8))
                *in_order = 0;
            n++;
        }
    }
    return n;
}

static void send_n(can_bus_t *b, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        can_frame_t f = {
            .id = 0x321, .dlc = 4, .data = {(uint8_t)i, (uint8_t)(i >> 8), 0xCA, 0xFE}};
        while (can_bus_send(b, &f) == CAN_BUS_AGAIN)
            ;
    }
}

int main(int argc, char **argv)
{
    const char *uri = argc > 1 ? argv[1] : "udp:ipv4";
    can_bus_t *a = node(uri, false, 0), *b = node(uri, false, 1 << 20),
              *c = node(uri, true, 1 << 20);
    if (!a || !b || !c)
        return 1;
    char d[160];
    send_n(a, 200);
    unsigned ordered;
    can_frame_t first;
    unsigned nb = drain(b, 300, &first, &ordered);
    snprintf(d, sizeof d, "%u of 200, in order %u", nb, ordered);
    check(nb == 200 && ordered, "another node gets every frame in order", d);
    check(first.timestamp_ns > 1600000000000000000LL, "frames carry a kernel receive time",
          "no timestamp");
    unsigned na = drain(a, 50, NULL, &ordered);
    can_stats_t s;
    can_bus_stats(a, &s);
    snprintf(d, sizeof d, "received %u, own_filtered %llu", na, (unsigned long long)s.own_filtered);
    check(na == 0 && s.own_filtered == 200, "the sender does not receive its own frames", d);
    unsigned nc = drain(c, 50, NULL, &ordered);
    snprintf(d, sizeof d, "%u of 200", nc);
    check(nc == 200, "a node that sees others' frames with receive_own", d);
    send_n(c, 10);
    nc = drain(c, 200, NULL, &ordered);
    snprintf(d, sizeof d, "%u of 10", nc);
    check(nc == 10, "receive_own: a node gets its own frames back", d);
    nb = drain(b, 200, NULL, &ordered);
    check(nb == 10, "receive_own: others get them once", "");
    /* a node that does not read: the kernel drops past its receive buffer, and says how many */
    can_bus_t *slow = node(uri, false, 4096);
    if (!slow)
        return 1;
    drain(b, 10, NULL, &ordered);
    send_n(a, 2000);
    unsigned ns = drain(slow, 300, NULL, &ordered);
    send_n(a, 1); /* the kernel reports a loss with the next frame queued after it */
    ns += drain(slow, 300, NULL, &ordered);
    can_stats_t ss;
    can_bus_stats(slow, &ss);
    nb = drain(b, 300, NULL, &ordered);
    snprintf(d, sizeof d, "received %u + dropped %llu of 2001 (the reader with 1 MiB got %u)", ns,
             (unsigned long long)ss.drops, nb);
    check(ss.drops > 0 && ns + ss.drops == 2001, "SO_RXQ_OVFL: frames received + dropped = sent",
          d);
    can_bus_close(a);
    can_bus_close(b);
    can_bus_close(c);
    can_bus_close(slow);
    return failures ? 1 : 0;
}

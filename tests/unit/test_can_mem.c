/* Unit tests of host/can/can_mem through the seam: nodes, order, own frames, overflow, fd. */
#include <poll.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "host/can/can_bus.h"
#include "host/can/can_mem.h"

static can_bus_t *open_node(const char *uri, const can_bus_options_t *o)
{
    can_bus_t *b = NULL;
    char err[160];
    int rc = can_bus_open(&b, uri, o, err, sizeof err);
    if (rc)
        fail_msg("%s: %s", uri, err);
    return b;
}

static bool readable(const can_bus_t *b)
{
    struct pollfd p = {can_bus_fd(b), POLLIN, 0};
    return poll(&p, 1, 0) == 1 && (p.revents & POLLIN);
}

static void test_three_nodes_in_order(void **st)
{
    (void)st;
    can_bus_t *a = open_node("mem:t1", NULL), *b = open_node("mem:t1", NULL),
              *c = open_node("mem:t1", NULL), *other = open_node("mem:t2", NULL);
    can_frame_t f, g;
    assert_false(readable(b));
    assert_int_equal(can_bus_recv(b, &g), CAN_BUS_AGAIN);
    for (unsigned i = 0; i < 10; i++) {
        f = (can_frame_t){
            .id = 0x100 + i, .dlc = 1, .data = {(uint8_t)i}, .timestamp_ns = 1000 * i};
        assert_int_equal(can_bus_send(a, &f), CAN_BUS_OK);
    }
    assert_true(readable(b));
    assert_int_equal(can_mem_pending(b), 10);
    for (unsigned i = 0; i < 10; i++) {
        assert_int_equal(can_bus_recv(b, &g), CAN_BUS_OK);
        assert_int_equal(g.id, 0x100 + i);
        assert_int_equal(g.data[0], i);
        assert_int_equal(g.timestamp_ns, 1000 * i); /* the sender's stamp: deterministic */
        assert_int_equal(can_bus_recv(c, &g), CAN_BUS_OK);
        assert_int_equal(g.id, 0x100 + i);
    }
    assert_false(readable(b));
    assert_int_equal(can_bus_recv(b, &g), CAN_BUS_AGAIN);
    assert_int_equal(can_bus_recv(a, &g), CAN_BUS_AGAIN);     /* no own frames by default */
    assert_int_equal(can_bus_recv(other, &g), CAN_BUS_AGAIN); /* another bus */
    can_stats_t s;
    can_bus_stats(a, &s);
    assert_int_equal(s.frames_out, 10);
    can_bus_stats(b, &s);
    assert_int_equal(s.frames_in, 10);
    assert_int_equal(s.drops, 0);
    assert_string_equal(can_bus_uri(b), "mem:t1");
    assert_string_equal(can_bus_channel(b), "t1");
    can_bus_close(a);
    can_bus_close(b);
    can_bus_close(c);
    can_bus_close(other);
}

static void test_receive_own_and_error_frames(void **st)
{
    (void)st;
    can_bus_options_t o = can_bus_options_default();
    o.receive_own = true;
    can_bus_t *a = open_node("mem:own", &o), *b = open_node("mem:own", NULL);
    can_frame_t f = {.id = 0x40, .error = true, .dlc = 8}, g;
    assert_int_equal(can_bus_send(a, &f), CAN_BUS_OK);
    assert_int_equal(can_bus_recv(a, &g), CAN_BUS_OK);
    assert_true(can_frame_equal(&f, &g));
    assert_int_equal(can_bus_recv(b, &g), CAN_BUS_OK);
    assert_true(g.error);
    can_stats_t s;
    can_bus_stats(b, &s);
    assert_int_equal(s.error_frames, 1);
    can_bus_close(a);
    can_bus_close(b);
}

static void test_full_queue_drops_and_counts(void **st)
{
    (void)st;
    can_bus_options_t o = can_bus_options_default();
    o.mem_queue_frames = 4;
    can_bus_t *a = open_node("mem:q", NULL), *b = open_node("mem:q", &o);
    can_frame_t f = {.id = 1}, g;
    for (int i = 0; i < 7; i++) {
        f.data[0] = (uint8_t)i;
        f.dlc = 1;
        assert_int_equal(can_bus_send(a, &f), CAN_BUS_OK); /* the sender never blocks */
    }
    can_stats_t s;
    can_bus_stats(b, &s);
    assert_int_equal(s.drops, 3);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(can_bus_recv(b, &g), CAN_BUS_OK);
        assert_int_equal(g.data[0], i); /* the oldest are kept */
    }
    assert_int_equal(can_bus_recv(b, &g), CAN_BUS_AGAIN);
    can_bus_close(a);
    can_bus_close(b);
}

static void test_bus_lives_while_a_node_is_open(void **st)
{
    (void)st;
    can_bus_t *a = open_node("mem:life", NULL);
    can_bus_t *b = open_node("mem:life", NULL);
    can_bus_close(a);
    a = open_node("mem:life", NULL);
    can_frame_t f = {.id = 7}, g;
    assert_int_equal(can_bus_send(a, &f), CAN_BUS_OK);
    assert_int_equal(can_bus_recv(b, &g), CAN_BUS_OK);
    can_bus_close(a);
    can_bus_close(b);
    a = open_node("mem:life", NULL); /* a fresh bus: nothing left over */
    assert_int_equal(can_bus_recv(a, &g), CAN_BUS_AGAIN);
    can_bus_close(a);
}

static void test_bad_uris_and_frames(void **st)
{
    (void)st;
    can_bus_t *b = NULL;
    char err[160];
    assert_int_equal(can_bus_open(&b, "mem:", NULL, err, sizeof err), CAN_BUS_INVALID);
    assert_non_null(strstr(err, "1..63 characters"));
    assert_int_equal(can_bus_open(&b, "mem:a b", NULL, err, sizeof err), CAN_BUS_INVALID);
    assert_non_null(strstr(err, "character 2"));
    assert_int_equal(can_bus_open(&b, "serial:x", NULL, err, sizeof err), CAN_BUS_INVALID);
    assert_non_null(strstr(err, "unknown kind"));
    assert_int_equal(can_bus_open(&b, "", NULL, err, sizeof err), CAN_BUS_INVALID);
    assert_null(b);
    can_bus_options_t o = can_bus_options_default();
    o.mem_queue_frames = 0;
    assert_int_equal(can_bus_open(&b, "mem:x", &o, err, sizeof err), CAN_BUS_INVALID);
    b = open_node("mem:x", NULL);
    can_frame_t f = {.id = 0x800};
    assert_int_equal(can_bus_send(b, &f), CAN_BUS_INVALID);
    f = (can_frame_t){.id = 1, .dlc = 9};
    assert_int_equal(can_bus_send(b, &f), CAN_BUS_INVALID);
    can_bus_close(b);
    can_bus_close(NULL);
    assert_string_equal(can_bus_strerror(CAN_BUS_AGAIN),
                        "would block (try again when the bus is ready)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_nodes_in_order),
        cmocka_unit_test(test_receive_own_and_error_frames),
        cmocka_unit_test(test_full_queue_drops_and_counts),
        cmocka_unit_test(test_bus_lives_while_a_node_is_open),
        cmocka_unit_test(test_bad_uris_and_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

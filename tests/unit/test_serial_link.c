/* Unit tests of host/link/serial_link: several frames arriving in one read are all delivered, in
 * order. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "common/link/frame.h"
#include "host/link/serial_link.h"

/* The link on the read end of a pipe (serial_link_open() is for tty devices). */
static void link_on_pipe(serial_link_t *l, int fd)
{
    memset(l, 0, sizeof *l);
    l->fd = fd;
    frame_decoder_init(&l->dec);
}

static void frames_in_one_read_are_all_received(void **state)
{
    (void)state;
    int p[2];
    assert_int_equal(pipe(p), 0);
    uint8_t stream[256], payload[40];
    size_t n = 0;
    for (uint8_t k = 0; k < 5; k++) { /* 5 x 46 bytes: one read of up to 256 holds them all */
        memset(payload, 0x30 + k, sizeof payload);
        n += frame_encode(stream + n, sizeof stream - n, 0x21, (uint8_t)(200u + k), payload,
                          sizeof payload);
    }
    assert_true(n > 3 * FRAME_MAX_BYTES / 2); /* more than the decoder's window */
    assert_int_equal(write(p[1], stream, n), (ssize_t)n);
    serial_link_t l;
    link_on_pipe(&l, p[0]);
    frame_t f;
    for (uint8_t k = 0; k < 5; k++) {
        assert_int_equal(serial_link_recv(&l, &f, 200), 1);
        assert_int_equal(f.seq, 200u + k);
        assert_int_equal(f.len, sizeof payload);
        assert_int_equal(f.payload[0], 0x30 + k);
    }
    assert_int_equal(l.seq_gaps, 0);
    assert_int_equal(l.dec.stats.bytes_dropped, 0);
    assert_int_equal(serial_link_recv(&l, &f, 20), 0); /* nothing more: a timeout */
    close(p[0]);
    close(p[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(frames_in_one_read_are_all_received),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* Unit tests of host/hev/hev_cycle_load: the drive-cycle image the PC builds for the VCU's EEPROM
 * (the firmware's own bytes for the UDDS, a scale when the code needs one, the refusals) and its
 * upload to a board that stores and acknowledges the writes as the firmware does. */
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>
#include <cmocka.h>

#include "tests/unit/udds_decimph.h"

#include "common/link/frame.h"
#include "common/link/msg_serial.h"
#include "common/link/msg_wire.h"
#include "common/vehicle/cycle_code.h"
#include "common/vehicle/cycle_image.h"
#include "host/hev/hev_cycle_load.h"

static uint8_t img[HEV_CYCLE_IMAGE_MAX_BYTES];

static void udds_is_the_firmware_image(void **state)
{
    (void)state;
    static uint16_t v[2000]; /* firmware/tools/cycle_pack's samples */
    uint16_t n = udds_decimph(v, 2000);
    static uint8_t want[HEV_CYCLE_IMAGE_MAX_BYTES];
    size_t want_len, len;
    uint16_t bad;
    assert_int_equal(cycle_image_build(v, n, want, sizeof want, &want_len, &bad), CORE_OK);
    cycle_data_t cd;
    char err[300];
    assert_int_equal(cycle_load("udds", &cd, err, sizeof err), 0);
    double scale = 0;
    assert_int_equal(hev_cycle_image(&cd, img, sizeof img, &len, &scale, err, sizeof err), 0);
    cycle_free(&cd);
    assert_true(scale == 1.0);
    assert_int_equal(len, want_len);
    assert_memory_equal(img, want, len); /* the bytes of vcu.elf's EEPROM image */
}

static void us06_is_scaled_to_fit_the_code(void **state)
{
    (void)state;
    cycle_data_t cd;
    char err[300];
    assert_int_equal(cycle_load("us06", &cd, err, sizeof err), 0);
    size_t len;
    double scale = 0;
    assert_int_equal(hev_cycle_image(&cd, img, sizeof img, &len, &scale, err, sizeof err), 0);
    /* a second difference of US06 is beyond the code at whole 0.1 mph: 0.95^4 */
    assert_true(scale < 0.82 && scale > 0.81);
    cycle_image_header_t h;
    assert_int_equal(cycle_image_header_read(img, sizeof img, &h), CORE_OK);
    assert_int_equal(h.samples, cd.count);
    cycle_code_t c;
    cycle_code_init(&c, img + CYCLE_IMAGE_HEADER_BYTES, h.samples);
    uint16_t max = 0;
    for (uint16_t i = 0; i < h.samples; i++) { /* each sample the scaled speed, rounded */
        double want = scale * (double)cd.speed_mps[i] / CYCLE_IMAGE_MPS_PER_RAW;
        uint16_t got = cycle_code_sample(&c, i);
        assert_true(got >= want - 0.5 && got <= want + 0.5);
        max = got > max ? got : max;
    }
    assert_int_equal(h.max_raw, max);
    assert_true(max >= HEV_CYCLE_MIN_MAX_RAW);
    cycle_free(&cd);
}

/* hev_cycle_image() of a cycle file's text: 0 or -1, the message in err */
static int image_of(const char *text, char *err, size_t err_len)
{
    cycle_data_t cd;
    if (cycle_parse("t.csv", text, strlen(text), &cd, err, err_len) != 0)
        return -2;
    size_t len;
    double scale;
    int rc = hev_cycle_image(&cd, img, sizeof img, &len, &scale, err, err_len);
    cycle_free(&cd);
    return rc;
}

static void refusals_name_the_cycle_and_the_problem(void **state)
{
    (void)state;
    char err[300];
    assert_int_equal(image_of("time_s,speed_mps\n0,0\n2,1\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "sample 2 is at 2 s, not 1 s: the VCU takes 1 Hz samples"));
    assert_int_equal(image_of("time_s,speed_mps\n0,0\n0.5,1\n1,0\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "sample 2 is at 0.5 s, not 1 s"));
    assert_int_equal(image_of("time_s,speed_mps\n0,0\n1,0\n2,0\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "every speed is 0"));
    assert_int_equal(image_of("time_s,speed_mps\n0,0\n1,46\n", err, sizeof err), -2); /* too fast */
    /* 3,000 s: at least 3 bits a sample, 1,125 B, at every scale */
    static char text[60000];
    size_t n = (size_t)snprintf(text, sizeof text, "time_s,speed_mps\n");
    for (int i = 0; i < 3000; i++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%d,%d\n", i, i > 100 && i < 120);
    assert_int_equal(image_of(text, err, sizeof err), -1);
    assert_non_null(strstr(err, "take more than the VCU's 896 B cycle area"));
}

/* ---- the upload, to a board on the other end of a socket pair ---- */
typedef struct {
    int fd;
    uint8_t area[HEV_CYCLE_IMAGE_MAX_BYTES];
    int writes, header_writes, drop_first; /* drop_first: no ACK to the first write (a retry) */
    int8_t refuse;                         /* != 0: every write answered with this status */
    int order_ok;                          /* the header came after every code byte */
    size_t code_end;                       /* highest code byte written + 1 */
} board_t;

static void *board_run(void *arg)
{
    board_t *b = arg;
    frame_decoder_t dec;
    frame_decoder_init(&dec);
    uint8_t byte, seq = 0;
    b->order_ok = 1;
    while (read(b->fd, &byte, 1) == 1) {
        frame_decoder_push(&dec, byte);
        frame_t f;
        while (frame_decoder_poll(&dec, &f)) {
            msg_cycle_write_t w;
            int8_t st = MSG_ACK_OK;
            if (f.id != MSG_CYCLE_WRITE || !msg_unpack_cycle_write(f.payload, f.len, &w))
                st = MSG_ACK_BAD_LENGTH;
            else if (b->refuse)
                st = b->refuse;
            else if (w.offset + w.n <= sizeof b->area) {
                memcpy(b->area + w.offset, w.data, w.n);
                if (w.offset == 0)
                    b->header_writes++;
                else if (b->header_writes)
                    b->order_ok = 0;
                if (w.offset + w.n > b->code_end)
                    b->code_end = w.offset + w.n;
            }
            b->writes++;
            if (b->drop_first && b->writes == 1)
                continue;
            uint8_t p[MSG_ACK_LEN], out[FRAME_MAX_BYTES];
            msg_ack_t a = {f.id, st};
            size_t n = frame_encode(out, sizeof out, MSG_ACK, seq++, p, msg_pack_ack(p, &a));
            if (write(b->fd, out, n) != (ssize_t)n)
                return NULL;
        }
    }
    return NULL;
}

/* Uploads the UDDS image to a board; the upload's status */
static int upload(board_t *b, int *writes, unsigned *failed_at, size_t *len)
{
    cycle_data_t cd;
    char err[300];
    assert_int_equal(cycle_load("udds", &cd, err, sizeof err), 0);
    double scale;
    assert_int_equal(hev_cycle_image(&cd, img, sizeof img, len, &scale, err, sizeof err), 0);
    cycle_free(&cd);
    int sv[2];
    assert_int_equal(socketpair(AF_UNIX, SOCK_STREAM, 0, sv), 0);
    b->fd = sv[1];
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, board_run, b), 0);
    serial_link_t l;
    memset(&l, 0, sizeof l);
    l.fd = sv[0];
    frame_decoder_init(&l.dec);
    int st = hev_cycle_upload(&l, img, *len, 200, 3, NULL, NULL, writes, failed_at);
    shutdown(sv[0], SHUT_RDWR);
    pthread_join(th, NULL);
    close(sv[0]);
    close(sv[1]);
    return st;
}

static void upload_writes_code_then_header(void **state)
{
    (void)state;
    static board_t b;
    memset(&b, 0, sizeof b);
    b.drop_first = 1; /* the first write's ACK is lost: sent again, the same bytes */
    int writes = 0;
    unsigned at = 99;
    size_t len;
    assert_int_equal(upload(&b, &writes, &at, &len), MSG_ACK_OK);
    assert_int_equal(len, 774);
    assert_int_equal(writes, 48 + 1);       /* 766 B in 16 B pieces, then the 8 B header */
    assert_int_equal(b.writes, 48 + 1 + 1); /* and the one sent again */
    assert_int_equal(b.header_writes, 1);
    assert_true(b.order_ok);
    assert_int_equal(b.code_end, len);
    assert_memory_equal(b.area, img, len);
}

static void upload_stops_at_a_refusal(void **state)
{
    (void)state;
    static board_t b;
    memset(&b, 0, sizeof b);
    b.refuse = MSG_ACK_BAD_STATE; /* a running board */
    int writes = 5;
    unsigned at = 99;
    size_t len;
    assert_int_equal(upload(&b, &writes, &at, &len), MSG_ACK_BAD_STATE);
    assert_int_equal(writes, 0);
    assert_int_equal(at, CYCLE_IMAGE_HEADER_BYTES); /* the first write: the code's first byte */
    assert_int_equal(b.writes, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(udds_is_the_firmware_image),
        cmocka_unit_test(us06_is_scaled_to_fit_the_code),
        cmocka_unit_test(refusals_name_the_cycle_and_the_problem),
        cmocka_unit_test(upload_writes_code_then_header),
        cmocka_unit_test(upload_stops_at_a_refusal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

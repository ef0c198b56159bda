/* Writes the binary seed corpora of the wire fuzz targets, made by hevlab's own encoders (make
 * fuzz-seeds). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "common/link/frame.h"
#include "common/link/i2c_regmap.h"
#include "common/link/msg_serial.h"
#include "host/can/can_frame.h"
#include "host/can/can_udp_codec.h"

/* Generated seeds: tests/fuzz/corpus/{frame_decode,frame_encode,msg_serial,serial_link,i2c_regmap}/
 * and can_udp_codec/: gen_*.bin. Rerun after a protocol change; the files are not for hand edits.
 */

static const char *root;
static int failed;

static void put(const char *target, const char *name, const uint8_t *b, size_t n)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", root, target);
    if (mkdir(path, 0777) != 0 && errno != EEXIST)
        failed = 1;
    snprintf(path, sizeof path, "%s/%s/gen_%s.bin", root, target, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(b, 1, n, f) != n || fclose(f) != 0) {
        fprintf(stderr, "seed_gen: cannot write %s\n", path);
        failed = 1;
    }
}

typedef struct {
    uint8_t b[4096];
    size_t n;
} buf_t;

static void add(buf_t *o, const uint8_t *b, size_t n)
{
    if (o->n + n <= sizeof o->b) {
        memcpy(o->b + o->n, b, n);
        o->n += n;
    }
}

static void add_frame(buf_t *o, uint8_t id, uint8_t seq, const uint8_t *p, uint8_t len)
{
    uint8_t f[FRAME_MAX_BYTES];
    add(o, f, frame_encode(f, sizeof f, id, seq, p, len));
}

static msg_telemetry_t telemetry(void)
{
    return (msg_telemetry_t){.time_ms = 123456,
                             .run_time_ms = 45000,
                             .mode = MSG_MODE_CYCLE,
                             .run_state = MSG_RUN_RUNNING,
                             .config = MSG_CONFIG_SPLIT,
                             .outputs = MSG_OUT_IGNITION | MSG_OUT_ENGINE_ON,
                             .fault_flags = 0,
                             .ref_speed_mmps = 2100,
                             .speed_mmps = 2050,
                             .motor_rpm = 5200,
                             .engine_rpm = 9800,
                             .generator_rpm = 3100,
                             .pack_mv = 7350,
                             .pack_current_ma = -1800,
                             .soc_ppm = 612000,
                             .motor_speed_cmd_rpm = 5300,
                             .throttle_permille = 420,
                             .gen_duty_permille = 350,
                             .step_cycles = 1650,
                             .step_cycles_max = 1950,
                             .rx_bad_frames = 1,
                             .i2c_errors = 0};
}

static void wire_seeds(void)
{
    uint8_t p[FRAME_MAX_PAYLOAD];
    msg_telemetry_t t = telemetry();
    msg_ack_t ack = {.acked_id = MSG_START, .status = MSG_ACK_OK};
    msg_ack_t nak = {.acked_id = MSG_SET_MODE, .status = MSG_ACK_BAD_STATE};
    msg_info_t info = {.protocol_version = MSG_PROTOCOL_VERSION,
                       .board_role = 1,
                       .reset_cause = 8,
                       .settings_status = 1,
                       .fw_version = 0x0102};
    msg_param_t par = {.param_id = 4, .value = -200000};
    msg_soc_window_t win = {.soc_low_permille = 550, .soc_high_permille = 650};
    msg_driver_speed_t drv = {.speed_mmps = 2500};
    msg_telem_rate_t rate = {.period_ms = 100};
    msg_io_setpoint_t io = {.motor_speed_cmd_rpm = 9000,
                            .throttle_permille = 300,
                            .gen_duty_permille = 500,
                            .flags = MSG_IO_RUN | MSG_IO_DRIVE};
    msg_u8_t mode = {.value = MSG_MODE_DRIVER};
    msg_cycle_write_t chunk = {.offset = 8, .n = 5, .data = {0x12, 0x34, 0x56, 0x78, 0x9A}};

    /* msg_serial: KIND byte (the target's order) + payload */
    static const char *const kinds[] = {"telemetry", "soc_window",  "driver_speed", "telem_rate",
                                        "param",     "io_setpoint", "ack",          "info",
                                        "u8",        "cycle_write"};
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        uint8_t m[1 + FRAME_MAX_PAYLOAD];
        uint8_t n = 0;
        switch (i) {
        case 0:
            n = msg_pack_telemetry(m + 1, &t);
            break;
        case 1:
            n = msg_pack_soc_window(m + 1, &win);
            break;
        case 2:
            n = msg_pack_driver_speed(m + 1, &drv);
            break;
        case 3:
            n = msg_pack_telem_rate(m + 1, &rate);
            break;
        case 4:
            n = msg_pack_param(m + 1, &par);
            break;
        case 5:
            n = msg_pack_io_setpoint(m + 1, &io);
            break;
        case 6:
            n = msg_pack_ack(m + 1, &nak);
            break;
        case 7:
            n = msg_pack_info(m + 1, &info);
            break;
        case 8:
            m[1] = mode.value;
            n = MSG_U8_LEN;
            break;
        default:
            n = msg_pack_cycle_write(m + 1, &chunk);
            break;
        }
        m[0] = (uint8_t)i;
        put("msg_serial", kinds[i], m, (size_t)n + 1u);
    }

    /* frame_decode: what the VCU sends (boot, telemetry, ACKs), what the PC sends, noise */
    buf_t vcu = {.n = 0}, pc = {.n = 0}, noisy = {.n = 0};
    add_frame(&vcu, MSG_INFO, 0, p, msg_pack_info(p, &info));
    add_frame(&vcu, MSG_ACK, 1, p, msg_pack_ack(p, &ack));
    for (uint8_t s = 2; s < 6; s++) {
        t.time_ms += 100;
        add_frame(&vcu, MSG_TELEMETRY, s, p, msg_pack_telemetry(p, &t));
    }
    add_frame(&vcu, MSG_PARAM_VALUE, 6, p, msg_pack_param(p, &par));
    put("frame_decode", "vcu_stream", vcu.b, vcu.n);
    add_frame(&pc, MSG_HELLO, 0, NULL, 0);
    add_frame(&pc, MSG_SET_MODE, 1, p, (p[0] = MSG_MODE_IO, 1));
    add_frame(&pc, MSG_IO_SETPOINT, 2, p, msg_pack_io_setpoint(p, &io));
    add_frame(&pc, MSG_SET_SOC_WINDOW, 3, p, msg_pack_soc_window(p, &win));
    add_frame(&pc, MSG_START, 4, NULL, 0);
    add_frame(&pc, MSG_HEARTBEAT, 5, NULL, 0);
    put("frame_decode", "pc_stream", pc.b, pc.n);
    const uint8_t junk[] = {0x00, 0xA5, 0x13, 0xA5,
                            0x5A, 0xFF, 0x01, 0x02}; /* a false sync, LEN 255 */
    add(&noisy, junk, sizeof junk);
    uint8_t f[FRAME_MAX_BYTES];
    size_t n = frame_encode(f, sizeof f, MSG_ACK, 9, p, msg_pack_ack(p, &ack));
    f[n - 1] ^= 0x40u; /* a CRC error */
    add(&noisy, f, n);
    add_frame(&noisy, MSG_TELEMETRY, 10, p, msg_pack_telemetry(p, &t));
    put("frame_decode", "noise_crc_resync", noisy.b, noisy.n);

    /* frame_encode: NOISE_LEN, noise, then ID SEQ LEN PAYLOAD... */
    buf_t e = {.n = 0};
    const uint8_t enc_head[] = {3, 0x11, 0x22, 0x33};
    add(&e, enc_head, sizeof enc_head);
    const uint8_t spec[] = {MSG_HEARTBEAT, 7, 0};
    add(&e, spec, sizeof spec);
    const uint8_t spec2[] = {MSG_TELEMETRY, 8, MSG_TELEMETRY_LEN};
    add(&e, spec2, sizeof spec2);
    add(&e, p, msg_pack_telemetry(p, &t));
    put("frame_encode", "heartbeat_telemetry", e.b, e.n);

    /* serial_link: MODE, then the board's bytes. Odd MODE: receive all; even: a command whose
     * id is MODE >> 1 waits for its ACK */
    buf_t s1 = {.n = 0}, s2 = {.n = 0};
    const uint8_t recv_mode = 1, start_cmd = (uint8_t)(MSG_START << 1);
    add(&s1, &recv_mode, 1);
    add(&s1, vcu.b, vcu.n);
    add(&s1, noisy.b, noisy.n);
    put("serial_link", "recv_all", s1.b, s1.n);
    add(&s2, &start_cmd, 1);
    t.time_ms += 100;
    add_frame(&s2, MSG_TELEMETRY, 20, p, msg_pack_telemetry(p, &t));
    add_frame(&s2, MSG_ACK, 22, p, msg_pack_ack(p, &nak));
    add_frame(&s2, MSG_ACK, 23, p, msg_pack_ack(p, &ack));
    put("serial_link", "command_start_ack", s2.b, s2.n);
}

static void i2c_seeds(void)
{
    /* REPORT (3 + 11 bytes), START, WRITE 0x00 (pointer, snapshot), 16 READs: the VCU's tick */
    uint8_t b[256];
    size_t n = 0;
    b[n++] = 3;
    const uint8_t rep[11] = {I2C_STATUS_RUNNING, 17, 0x50, 0x14, 0x48, 0x26, 0x10, 0x0C, 3, 0, 1};
    memcpy(b + n, rep, sizeof rep);
    n += sizeof rep;
    b[n++] = 0;
    b[n++] = 1;
    b[n++] = 0;
    for (int i = 0; i < I2C_BLOCK_LEN; i++)
        b[n++] = 2;
    put("i2c_regmap", "report_block_read", b, n);
    /* configuration: START, WRITE 0x10 then 4 values (one out of range), then read them back */
    n = 0;
    const uint8_t cfg[] = {0, 1, 0x10, 1, 4, 1, 0, 1, 2, 1, 100, 0, 1, 0x10, 2, 2, 2, 2, 2};
    memcpy(b, cfg, sizeof cfg);
    n = sizeof cfg;
    put("i2c_regmap", "config_write_read", b, n);
    /* a master-side block as the slave encodes it */
    i2c_speed_report_t r = {.status = I2C_STATUS_RUNNING | I2C_STATUS_CFG_DEFAULT,
                            .seq = 200,
                            .motor_rpm = 12000,
                            .engine_rpm = 0,
                            .generator_rpm = 450,
                            .age_ms = 9,
                            .errors = 2,
                            .reset_cause = 1};
    i2c_speed_encode_block(b, &r);
    put("i2c_regmap", "encoded_block", b, I2C_BLOCK_LEN);
}

static void can_seeds(void)
{
    /* the virtual bus's datagrams as hevlab (and python-can) send them */
    const can_frame_t frames[] = {
        {.id = 0x181,
         .dlc = 8,
         .data = {0x37, 0x02, 0x10, 0x27, 0x00, 0x00, 0xE8, 0x03}}, /* a TPDO */
        {.id = 0x080, .dlc = 0},                                    /* SYNC */
        {.id = 0x601, .dlc = 8, .data = {0x40, 0x41, 0x60, 0x00}},  /* SDO read */
        {.id = 0x1F334455, .extended = true, .dlc = 2, .data = {0xAB, 0xCD}},
        {.id = 0x123, .rtr = true, .dlc = 5},
        {.id = 0x40, .error = true, .dlc = 8}, /* bus-off */
    };
    static const char *const names[] = {"tpdo", "sync", "sdo_read", "extended", "remote", "error"};
    for (size_t i = 0; i < sizeof frames / sizeof frames[0]; i++) {
        uint8_t b[CAN_UDP_DATAGRAM_MAX];
        size_t n = can_udp_encode(&frames[i], 1700000000.25 + (double)i, b, sizeof b);
        if (n == 0)
            failed = 1;
        put("can_udp_codec", names[i], b, n);
    }
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: seed_gen CORPUS_DIR\n");
        return 2;
    }
    root = argv[1];
    wire_seeds();
    i2c_seeds();
    can_seeds();
    return failed;
}

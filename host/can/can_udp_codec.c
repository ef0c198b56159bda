/* python-can udp_multicast wire format over msgpack-c: fixed-buffer encoder, strict decoder. */
#include "host/can/can_udp_codec.h"

#include <math.h>
#include <msgpack.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/can/can_bus.h"

/* ---- encoder ----------------------------------------------------------------------------------
 */

typedef struct {
    uint8_t *buf;
    size_t cap, len;
    bool overflow;
} fixed_buf_t;

static int fixed_write(void *data, const char *p, size_t n)
{
    fixed_buf_t *fb = data;
    if (fb->overflow || n > fb->cap - fb->len) {
        fb->overflow = true;
        return -1;
    }
    memcpy(fb->buf + fb->len, p, n);
    fb->len += n;
    return 0;
}

static void pack_key(msgpack_packer *pk, const char *k)
{
    size_t n = strlen(k);
    msgpack_pack_str(pk, n);
    msgpack_pack_str_body(pk, k, n);
}

static void pack_bool(msgpack_packer *pk, const char *k, bool v)
{
    pack_key(pk, k);
    if (v)
        msgpack_pack_true(pk);
    else
        msgpack_pack_false(pk);
}

size_t can_udp_encode(const can_frame_t *f, double timestamp_s, uint8_t *buf, size_t cap)
{
    if (can_frame_check(f, NULL, 0) != 0)
        return 0;
    fixed_buf_t fb = {buf, cap, 0, false};
    msgpack_packer pk;
    msgpack_packer_init(&pk, &fb, fixed_write);
    bool ext = f->extended || (f->error && f->id > CAN_FRAME_STD_ID_MAX);
    unsigned ndata = f->rtr ? 0u : f->dlc;
    msgpack_pack_map(&pk, 11);
    pack_key(&pk, "timestamp");
    msgpack_pack_double(&pk, timestamp_s);
    pack_key(&pk, "arbitration_id");
    msgpack_pack_uint32(&pk, f->id);
    pack_bool(&pk, "is_extended_id", ext);
    pack_bool(&pk, "is_remote_frame", f->rtr);
    pack_bool(&pk, "is_error_frame", f->error);
    pack_key(&pk, "channel");
    msgpack_pack_nil(&pk);
    pack_key(&pk, "dlc");
    msgpack_pack_uint8(&pk, f->dlc);
    pack_key(&pk, "data");
    msgpack_pack_bin(&pk, ndata);
    msgpack_pack_bin_body(&pk, f->data, ndata);
    pack_bool(&pk, "is_fd", false);
    pack_bool(&pk, "bitrate_switch", false);
    pack_bool(&pk, "error_state_indicator", false);
    return fb.overflow ? 0 : fb.len;
}

/* ---- decoder ----------------------------------------------------------------------------------
 */

struct can_udp_decoder {
    msgpack_zone zone;
};

can_udp_decoder_t *can_udp_decoder_new(void)
{
    can_udp_decoder_t *d = malloc(sizeof *d);
    if (d && !msgpack_zone_init(&d->zone, 2048)) {
        free(d);
        return NULL;
    }
    return d;
}

void can_udp_decoder_free(can_udp_decoder_t *d)
{
    if (!d)
        return;
    msgpack_zone_destroy(&d->zone);
    free(d);
}

enum {
    K_TIMESTAMP,
    K_ID,
    K_EXT,
    K_RTR,
    K_ERR,
    K_CHANNEL,
    K_DLC,
    K_DATA,
    K_FD,
    K_BRS,
    K_ESI,
    K_COUNT
};

static const char *const key_names[K_COUNT] = {
    "timestamp",
    "arbitration_id",
    "is_extended_id",
    "is_remote_frame",
    "is_error_frame",
    "channel",
    "dlc",
    "data",
    "is_fd",
    "bitrate_switch",
    "error_state_indicator",
};

static int bad(char *err, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int bad(char *err, size_t n, const char *fmt, ...)
{
    if (err && n) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, n, fmt, ap);
        va_end(ap);
    }
    return CAN_BUS_INVALID;
}

static const char *type_name(msgpack_object_type t)
{
    switch (t) {
    case MSGPACK_OBJECT_NIL:
        return "nil";
    case MSGPACK_OBJECT_BOOLEAN:
        return "a boolean";
    case MSGPACK_OBJECT_POSITIVE_INTEGER:
        return "an integer";
    case MSGPACK_OBJECT_NEGATIVE_INTEGER:
        return "a negative integer";
    case MSGPACK_OBJECT_FLOAT32:
    case MSGPACK_OBJECT_FLOAT64:
        return "a float";
    case MSGPACK_OBJECT_STR:
        return "a string";
    case MSGPACK_OBJECT_ARRAY:
        return "an array";
    case MSGPACK_OBJECT_MAP:
        return "a map";
    case MSGPACK_OBJECT_BIN:
        return "binary";
    case MSGPACK_OBJECT_EXT:
        return "an extension";
    default:
        return "an unknown type";
    }
}

/* Checks one value against its key's type; returns 0 or CAN_BUS_INVALID. */
static int check_type(int k, const msgpack_object *v, char *err, size_t n)
{
    msgpack_object_type t = v->type;
    bool okay;
    const char *want;
    switch (k) {
    case K_TIMESTAMP:
        okay = t == MSGPACK_OBJECT_FLOAT64 || t == MSGPACK_OBJECT_FLOAT32 ||
               t == MSGPACK_OBJECT_POSITIVE_INTEGER || t == MSGPACK_OBJECT_NEGATIVE_INTEGER;
        want = "a number";
        break;
    case K_ID:
    case K_DLC:
        okay = t == MSGPACK_OBJECT_POSITIVE_INTEGER;
        want = "a non-negative integer";
        break;
    case K_CHANNEL:
        okay = t == MSGPACK_OBJECT_NIL || t == MSGPACK_OBJECT_STR;
        want = "nil or a string";
        break;
    case K_DATA:
        okay = t == MSGPACK_OBJECT_BIN;
        want = "binary";
        break;
    default:
        okay = t == MSGPACK_OBJECT_BOOLEAN;
        want = "a boolean";
        break;
    }
    if (!okay)
        return bad(err, n, "key '%s': %s, not %s", key_names[k], type_name(t), want);
    return 0;
}

#define PAST_END ((size_t)-1)

/* Length of the scalar starting at buf[i] (its header and body); 0 if it is a container, an
 * extension or a reserved byte; PAST_END if it runs past len. */
static size_t scalar_len(const uint8_t *buf, size_t len, size_t i)
{
    uint8_t t = buf[i];
    size_t left = len - i, head, body = 0;
    if (t <= 0x7f || t >= 0xe0 || t == 0xc0 || t == 0xc2 || t == 0xc3) /* fixint, nil, bools */
        return 1;
    if (t >= 0xa0 && t <= 0xbf) { /* fixstr */
        head = 1, body = t & 0x1f;
    } else {
        switch (t) {
        case 0xcc:
        case 0xd0:
            return left >= 2 ? 2 : PAST_END;
        case 0xcd:
        case 0xd1:
            return left >= 3 ? 3 : PAST_END;
        case 0xce:
        case 0xd2:
        case 0xca:
            return left >= 5 ? 5 : PAST_END;
        case 0xcf:
        case 0xd3:
        case 0xcb:
            return left >= 9 ? 9 : PAST_END;
        case 0xd9:
        case 0xc4: /* str8, bin8 */
            if (left < 2)
                return PAST_END;
            head = 2, body = buf[i + 1];
            break;
        case 0xda:
        case 0xc5: /* str16, bin16 */
            if (left < 3)
                return PAST_END;
            head = 3, body = (size_t)buf[i + 1] << 8 | buf[i + 2];
            break;
        case 0xdb:
        case 0xc6: /* str32, bin32 */
            if (left < 5)
                return PAST_END;
            head = 5, body = (size_t)buf[i + 1] << 24 | (size_t)buf[i + 2] << 16 |
                             (size_t)buf[i + 3] << 8 | buf[i + 4];
            break;
        default:
            return 0; /* arrays, maps, ext, 0xc1 */
        }
    }
    return body <= left - head ? head + body : PAST_END;
}

/* The datagram must be one map of at most 15 (fixmap) scalar keys and values: checked before
 * msgpack-c allocates anything, so no header can make it reserve memory for elements that the
 * datagram does not hold. */
static int flat_map_scan(const uint8_t *buf, size_t len, char *err, size_t errlen)
{
    if (buf[0] < 0x80 || buf[0] > 0x8f) {
        if (buf[0] == 0xde || buf[0] == 0xdf)
            return bad(err, errlen, "map with a 16/32-bit length (python-can sends a fixmap)");
        return bad(err, errlen, "not a map (first byte 0x%02X)", (unsigned)buf[0]);
    }
    size_t i = 1, items = 2u * (buf[0] & 0x0f);
    for (size_t k = 0; k < items; k++) {
        if (i >= len)
            return bad(err, errlen, "msgpack ends early (%zu bytes, %zu of %zu keys and values)",
                       len, k, items);
        size_t n = scalar_len(buf, len, i);
        if (n == PAST_END)
            return bad(err, errlen, "msgpack ends early (%zu bytes) inside the value at byte %zu",
                       len, i);
        if (!n)
            return bad(err, errlen, "byte %zu (0x%02X): %s", i, (unsigned)buf[i],
                       (buf[i] >= 0x80 && buf[i] <= 0x9f) || (buf[i] >= 0xdc && buf[i] <= 0xdf)
                           ? "a nested array or map"
                           : "an extension or a reserved byte");
        i += n;
    }
    if (i != len)
        return bad(err, errlen, "%zu bytes after the map at byte %zu", len - i, i);
    return 0;
}

int can_udp_decode(can_udp_decoder_t *d, const uint8_t *buf, size_t len, can_frame_t *out,
                   char *err, size_t errlen)
{
    if (len == 0)
        return bad(err, errlen, "empty datagram");
    int rc = flat_map_scan(buf, len, err, errlen);
    if (rc)
        return rc;
    msgpack_zone_clear(&d->zone);
    msgpack_object root;
    size_t off = 0;
    msgpack_unpack_return ur = msgpack_unpack((const char *)buf, len, &off, &d->zone, &root);
    switch (ur) {
    case MSGPACK_UNPACK_SUCCESS:
        break;
    case MSGPACK_UNPACK_EXTRA_BYTES:
        return bad(err, errlen, "%zu bytes after the map at byte %zu", len - off, off);
    case MSGPACK_UNPACK_CONTINUE:
        return bad(err, errlen, "msgpack ends early (%zu bytes)", len);
    case MSGPACK_UNPACK_NOMEM_ERROR:
        return bad(err, errlen, "out of memory decoding msgpack");
    default:
        return bad(err, errlen, "not msgpack (parse error)");
    }
    if (root.type != MSGPACK_OBJECT_MAP)
        return bad(err, errlen, "%s, not a map", type_name(root.type));
    const msgpack_object *val[K_COUNT] = {0};
    for (uint32_t i = 0; i < root.via.map.size; i++) {
        const msgpack_object *key = &root.via.map.ptr[i].key;
        if (key->type != MSGPACK_OBJECT_STR)
            return bad(err, errlen, "key %u is %s, not a string", (unsigned)i + 1,
                       type_name(key->type));
        int k = 0;
        while (k < K_COUNT && !(strlen(key_names[k]) == key->via.str.size &&
                                !memcmp(key_names[k], key->via.str.ptr, key->via.str.size)))
            k++;
        if (k == K_COUNT) {
            char shown[40];
            size_t m = key->via.str.size < 32 ? key->via.str.size : 32;
            for (size_t j = 0; j < m; j++) {
                char c = key->via.str.ptr[j];
                shown[j] = (c >= 0x20 && c < 0x7F) ? c : '?';
            }
            shown[m] = '\0';
            return bad(err, errlen, "unknown key '%s%s'", shown,
                       key->via.str.size > 32 ? "..." : "");
        }
        if (val[k])
            return bad(err, errlen, "key '%s' twice", key_names[k]);
        rc = check_type(k, &root.via.map.ptr[i].val, err, errlen);
        if (rc)
            return rc;
        val[k] = &root.via.map.ptr[i].val;
    }
    static const int required[] = {K_ID, K_EXT, K_DLC, K_DATA};
    for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
        if (!val[required[i]])
            return bad(err, errlen, "key '%s' missing", key_names[required[i]]);
    bool flag[K_COUNT] = {false};
    for (int k = K_EXT; k < K_COUNT; k++)
        if (val[k] && val[k]->type == MSGPACK_OBJECT_BOOLEAN)
            flag[k] = val[k]->via.boolean;
    uint64_t id = val[K_ID]->via.u64, dlc = val[K_DLC]->via.u64;
    uint32_t ndata = val[K_DATA]->via.bin.size;
    if (flag[K_RTR] && flag[K_ERR])
        return bad(err, errlen, "a remote and an error frame at once");
    if (flag[K_EXT] ? id > CAN_FRAME_EXT_ID_MAX : id > CAN_FRAME_STD_ID_MAX)
        return bad(err, errlen, "key 'arbitration_id': %s id 0x%llX is above 0x%X",
                   flag[K_EXT] ? "extended" : "standard", (unsigned long long)id,
                   flag[K_EXT] ? CAN_FRAME_EXT_ID_MAX : CAN_FRAME_STD_ID_MAX);
    unsigned dlc_max = flag[K_FD] ? 64u : CAN_FRAME_DLC_MAX;
    if (dlc > dlc_max)
        return bad(err, errlen, "key 'dlc': %llu is above %u", (unsigned long long)dlc, dlc_max);
    if (flag[K_RTR] && ndata)
        return bad(err, errlen, "a remote frame with %u data bytes", (unsigned)ndata);
    if (!flag[K_RTR] && ndata != dlc)
        return bad(err, errlen, "key 'dlc' is %llu but 'data' has %u bytes",
                   (unsigned long long)dlc, (unsigned)ndata);
    if (flag[K_FD]) {
        if (flag[K_RTR])
            return bad(err, errlen, "a CAN FD remote frame");
        return CAN_BUS_UNSUPPORTED;
    }
    if (flag[K_BRS] || flag[K_ESI])
        return bad(err, errlen, "key '%s' set on a classic frame",
                   flag[K_BRS] ? "bitrate_switch" : "error_state_indicator");
    if (val[K_TIMESTAMP] &&
        (val[K_TIMESTAMP]->type == MSGPACK_OBJECT_FLOAT64 ||
         val[K_TIMESTAMP]->type == MSGPACK_OBJECT_FLOAT32) &&
        !isfinite(val[K_TIMESTAMP]->via.f64))
        return bad(err, errlen, "key 'timestamp': not a finite number");
    memset(out, 0, sizeof *out);
    out->id = (uint32_t)id;
    out->extended = flag[K_EXT];
    out->rtr = flag[K_RTR];
    out->error = flag[K_ERR];
    out->dlc = (uint8_t)dlc;
    if (!out->rtr)
        memcpy(out->data, val[K_DATA]->via.bin.ptr, ndata);
    return 0;
}

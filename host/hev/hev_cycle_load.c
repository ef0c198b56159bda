/* A drive cycle into the VCU's EEPROM (see hev_cycle_load.h). */
#include "host/hev/hev_cycle_load.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "common/vehicle/cycle_code.h"
#include "common/vehicle/cycle_image.h"

/* The samples of cd in whole 0.1 mph x scale; 0, or -1 with the message in err. */
static int quantize(const cycle_data_t *cd, double scale, uint16_t *v, char *err, size_t err_len)
{
    for (uint32_t i = 0; i < cd->count; i++) {
        if (fabs((double)cd->time_s[i] - (double)i) > 1e-3) {
            snprintf(err, err_len,
                     "%s: sample %u is at %g s, not %u s: the VCU takes 1 Hz samples from 0 s",
                     cd->path, (unsigned)i + 1u, (double)cd->time_s[i], (unsigned)i);
            return -1;
        }
        double d = scale * (double)cd->speed_mps[i] / CYCLE_IMAGE_MPS_PER_RAW;
        if (!(d >= 0.0) || d + 0.5 >= (double)CYCLE_CODE_VALUE_MAX + 1.0) {
            snprintf(err, err_len, "%s: %u s: speed %g m/s outside 0..%.4f m/s", cd->path,
                     (unsigned)i, (double)cd->speed_mps[i],
                     CYCLE_CODE_VALUE_MAX * CYCLE_IMAGE_MPS_PER_RAW);
            return -1;
        }
        v[i] = (uint16_t)(d + 0.5); /* at scale 1 as firmware/tools/cycle_pack_read.c */
    }
    return 0;
}

int hev_cycle_image(const cycle_data_t *cd, uint8_t *img, size_t cap, size_t *len, double *scale,
                    char *err, size_t err_len)
{
    static uint16_t v[CYCLE_CODE_NONE];
    if (cd->count < 2 || cd->count >= CYCLE_CODE_NONE) {
        snprintf(err, err_len, "%s: %u samples (2..%u for the VCU)", cd->path, (unsigned)cd->count,
                 (unsigned)CYCLE_CODE_NONE - 1u);
        return -1;
    }
    /* whole 0.1 mph; when the code cannot hold a speed change or the image does not fit, the
     * speeds scaled down by 5 % at a time while the largest keeps HEV_CYCLE_MIN_MAX_RAW steps: the
     * VCU scales its reference by the largest sample, so only the resolution changes */
    core_err_t e = CORE_OK;
    uint16_t bad = 0, max_raw = 0;
    for (int step = 0;; step++) {
        double k = pow(0.95, step);
        if (quantize(cd, k, v, err, err_len) != 0)
            return -1;
        max_raw = 0;
        for (uint32_t i = 0; i < cd->count; i++)
            max_raw = v[i] > max_raw ? v[i] : max_raw;
        if (k < 1.0 && max_raw < HEV_CYCLE_MIN_MAX_RAW)
            break; /* e from the scale before */
        e = cycle_image_build(v, (uint16_t)cd->count, img, cap, len, &bad);
        if (e == CORE_OK) {
            *scale = k;
            return 0;
        }
        if (e != CORE_ERR_RANGE && e != CORE_ERR_OVERFLOW)
            break;
    }
    if (e == CORE_ERR_RANGE)
        snprintf(err, err_len,
                 "%s: %u s: speed change (second difference) outside the code's %d..%d steps/s^2 "
                 "even with the speeds scaled down to %u steps",
                 cd->path, (unsigned)bad, CYCLE_CODE_D2_MIN, CYCLE_CODE_D2_MAX,
                 (unsigned)HEV_CYCLE_MIN_MAX_RAW);
    else if (e == CORE_ERR_OVERFLOW)
        snprintf(err, err_len,
                 "%s: %u samples take more than the VCU's %u B cycle area, even with the speeds "
                 "scaled down to %u steps",
                 cd->path, (unsigned)cd->count, (unsigned)cap, (unsigned)HEV_CYCLE_MIN_MAX_RAW);
    else if (e == CORE_ERR_PARAM)
        snprintf(err, err_len, "%s: every speed is 0 (nothing to scale the reference by)",
                 cd->path);
    else
        snprintf(err, err_len, "%s: cannot code the samples (%d)", cd->path, (int)e);
    return -1;
}

/* One write of img[at, at + n) */
static int write_chunk(serial_link_t *l, const uint8_t *img, unsigned at, unsigned n,
                       int attempt_ms, int tries, void (*on_other)(void *ctx, const frame_t *f),
                       void *ctx)
{
    msg_cycle_write_t w = {.offset = (uint16_t)at, .n = (uint8_t)n};
    memcpy(w.data, img + at, n);
    uint8_t p[FRAME_MAX_PAYLOAD];
    uint8_t plen = msg_pack_cycle_write(p, &w);
    return serial_link_command_tries(l, MSG_CYCLE_WRITE, p, plen, attempt_ms, tries, NULL, on_other,
                                     ctx);
}

int hev_cycle_upload(serial_link_t *l, const uint8_t *img, size_t len, int attempt_ms, int tries,
                     void (*on_other)(void *ctx, const frame_t *f), void *ctx, int *writes,
                     unsigned *failed_offset)
{
    *writes = 0;
    /* the code, then the header: the board's image is whole only after the last write */
    size_t at = CYCLE_IMAGE_HEADER_BYTES;
    for (;;) {
        bool header = at >= len;
        size_t n = header ? CYCLE_IMAGE_HEADER_BYTES
                          : (len - at < MSG_CYCLE_CHUNK_MAX ? len - at : MSG_CYCLE_CHUNK_MAX);
        unsigned off = header ? 0u : (unsigned)at;
        int st = write_chunk(l, img, off, (unsigned)n, attempt_ms, tries, on_other, ctx);
        if (st != MSG_ACK_OK) {
            *failed_offset = off;
            return st;
        }
        ++*writes;
        if (header)
            break;
        at += n;
    }
    return MSG_ACK_OK;
}

/* A drive cycle into the VCU's EEPROM over the serial link (MSG_CYCLE_WRITE): the image of
 * common/vehicle/cycle_image.h built from a cycle file, and its upload in chunks, header last. */
#ifndef HEV_CYCLE_LOAD_H
#define HEV_CYCLE_LOAD_H

#include <stddef.h>
#include <stdint.h>

#include "host/files/cycle_file.h"
#include "host/link/serial_link.h"

/* the VCU's cycle area (common/link/msg_serial.h): the largest image */
#define HEV_CYCLE_IMAGE_MAX_BYTES MSG_CYCLE_AREA_BYTES

/* the coarsest scale the loader goes to: the largest sample in this many steps (1 %) */
#define HEV_CYCLE_MIN_MAX_RAW 100u

/* The image of a cycle sampled at 1 Hz from t = 0 into img[0..cap): each speed rounded to whole
 * 0.1 mph (as the firmware's build tool firmware/tools/cycle_pack does: the same bytes), or, when
 * the code cannot hold a speed change or the image does not fit cap, to 0.1 mph x *scale, the
 * largest scale of 0.95^k that works while the largest sample keeps HEV_CYCLE_MIN_MAX_RAW steps
 * (the VCU scales the reference by the largest sample: the shape is kept, the resolution drops).
 * 0, or -1 with one line naming the cycle and what is wrong in err. */
int hev_cycle_image(const cycle_data_t *cd, uint8_t *img, size_t cap, size_t *len, double *scale,
                    char *err, size_t err_len);
/* Sends img[0..len) in MSG_CYCLE_CHUNK_MAX-byte writes, the code first and the header last, each
 * waiting for its ACK (attempt_ms, tries as serial_link_command_tries). Returns MSG_ACK_OK, or the
 * first failing write's status (an ACK status, SERIAL_LINK_TIMEOUT, SERIAL_LINK_IO_ERROR) with
 * *failed_offset = its offset. *writes = writes that were acknowledged. */
int hev_cycle_upload(serial_link_t *l, const uint8_t *img, size_t len, int attempt_ms, int tries,
                     void (*on_other)(void *ctx, const frame_t *f), void *ctx, int *writes,
                     unsigned *failed_offset);

#endif
